//! The M-orthonormal block Krylov basis shared by the mode solvers (the global
//! [`super::modal`] and the span windows of [`super::substructure`]): each block is
//! M-orthogonalised against the basis and itself, with its M image (and its K image if
//! asked) and the projected stiffness Qᵀ K Q kept up to date for Rayleigh–Ritz.

use super::block_products::{gemm_sub, gemm_tn};
use super::sparse::SymCsc;
use nalgebra::{DMatrix, DVector};

/// M-orthonormal basis with its M image, its K image (unless built
/// [`Basis::without_k_images`]) and the projected stiffness.
pub(crate) struct Basis {
    pub q: DMatrix<f64>,
    pub mq: DMatrix<f64>,
    pub kq: DMatrix<f64>,
    /// Projected stiffness Qᵀ K Q.
    pub kr: DMatrix<f64>,
    pub dim: usize,
    pub last: (usize, usize),
    pub stalled: bool,
    /// Whether `kq` is kept (see [`Basis::without_k_images`]).
    keeps_kq: bool,
    /// Most vectors held (the storage may have room for more: [`Basis::reused`]).
    limit: usize,
}

impl Basis {
    pub fn new(n: usize, cap: usize) -> Self {
        Self {
            q: untouched_zeros(n, cap),
            mq: untouched_zeros(n, cap),
            kq: untouched_zeros(n, cap),
            kr: untouched_zeros(cap, cap),
            dim: 0,
            last: (0, 0),
            stalled: false,
            keeps_kq: true,
            limit: cap,
        }
    }

    /// A basis that does not keep K Q (`kq` stays empty): for callers whose residuals
    /// apply the sparse K to the Ritz vectors, which costs less than reading K Q.
    pub fn without_k_images(n: usize, cap: usize) -> Self {
        Self {
            q: untouched_zeros(n, cap),
            mq: untouched_zeros(n, cap),
            kq: DMatrix::zeros(n, 0),
            kr: untouched_zeros(cap, cap),
            dim: 0,
            last: (0, 0),
            stalled: false,
            keeps_kq: false,
            limit: cap,
        }
    }

    /// Most vectors the basis holds.
    pub fn limit(&self) -> usize {
        self.limit
    }

    /// An empty basis of at most `cap` vectors in this one's storage (grown if needed): a
    /// worker solving window after window keeps its pages, where fresh storage pays a
    /// page fault per 4 kB written (up to 2 × 23 MB per window of the SML shell span). Entries
    /// beyond the new basis are stale but never read: every product reads the first
    /// `dim` columns, and `append` writes each entry of Qᵀ K Q it extends.
    pub fn reused(mut self, cap: usize) -> Self {
        if cap > self.q.ncols() {
            self.grow(cap);
        }
        self.dim = 0;
        self.last = (0, 0);
        self.stalled = false;
        self.limit = cap;
        self
    }

    /// M-orthogonalise `w` against the basis (block Gram–Schmidt twice, then within the
    /// block with deflation) and append it, extending Qᵀ K Q. M and K are applied to whole
    /// blocks (one pass over the matrix each); M w is carried through the within-block
    /// step and recomputed where it cancels.
    pub fn append(&mut self, k: &SymCsc, m: &SymCsc, w: &mut DMatrix<f64>) {
        if self.kr.nrows() < self.q.ncols() {
            let cap = self.q.ncols();
            let old = std::mem::replace(&mut self.kr, DMatrix::zeros(0, 0));
            self.kr = old.resize(cap, cap, 0.0);
        }
        let n = w.nrows();
        let start = self.dim;
        // ‖w‖²_M before the block step, as ‖Qᵀ M w‖² (the coefficients of both passes)
        // plus the M-norm² of the remainder (Pythagoras: Q is M-orthonormal), which
        // saves applying M to w before the step.
        let mut proj2 = vec![0.0; w.ncols()];
        for _ in 0..2 {
            if self.dim > 0 {
                let d = self.dim;
                let c = gemm_tn(&self.mq.as_slice()[..n * d], w.as_slice(), n);
                for (j, p) in proj2.iter_mut().enumerate() {
                    *p += c.column(j).norm_squared();
                }
                gemm_sub(
                    w.as_mut_slice(),
                    &self.q.as_slice()[..n * d],
                    c.as_slice(),
                    n,
                );
            }
        }
        // M w of the orthogonalised block, not carried through the subtraction: the
        // block is a small remainder of w, and the carried image would lose its accuracy.
        let mut mw = DMatrix::zeros(n, w.ncols());
        mul_block(m, w, &mut mw);
        let norms0: Vec<f64> = (0..w.ncols())
            .map(|j| (proj2[j] + w.column(j).dot(&mw.column(j)).max(0.0)).sqrt())
            .collect();
        let mut mv = DVector::zeros(n);
        for (j, &norm0) in norms0.iter().enumerate() {
            if self.dim >= self.limit {
                break;
            }
            // Slice copies: nalgebra's generic column iterators copy one strided entry
            // at a time (several % of a shell span's set-up, over all blocks).
            let col = j * n..(j + 1) * n;
            let mut v = DVector::from_column_slice(&w.as_slice()[col.clone()]);
            let mut mvj = DVector::from_column_slice(&mw.as_slice()[col]);
            for _ in 0..2 {
                for i in start..self.dim {
                    let c = self.mq.column(i).dot(&v);
                    v.axpy(-c, &self.q.column(i), 1.0);
                    mvj.axpy(-c, &self.mq.column(i), 1.0);
                }
            }
            let mut norm = v.dot(&mvj).max(0.0).sqrt();
            if norm < 1e-4 * norm0 {
                // Heavy cancellation: recompute M v rather than trust the carried one.
                m.mul_vec(v.as_slice(), mv.as_mut_slice());
                mvj.copy_from(&mv);
                norm = v.dot(&mvj).max(0.0).sqrt();
            }
            if norm0 == 0.0 || norm.is_nan() || norm <= 1e-10 * norm0 {
                continue;
            }
            let d = self.dim;
            let at = d * n..(d + 1) * n;
            for (q, x) in self.q.as_mut_slice()[at.clone()].iter_mut().zip(v.iter()) {
                *q = x / norm;
            }
            for (q, x) in self.mq.as_mut_slice()[at].iter_mut().zip(mvj.iter()) {
                *q = x / norm;
            }
            self.dim += 1;
        }
        if self.dim > start {
            let qn = DMatrix::from_column_slice(
                n,
                self.dim - start,
                &self.q.as_slice()[start * n..self.dim * n],
            );
            let mut kn = DMatrix::zeros(n, qn.ncols());
            mul_block(k, &qn, &mut kn);
            let block = gemm_tn(&self.q.as_slice()[..n * self.dim], kn.as_slice(), n);
            if self.keeps_kq {
                self.kq.columns_mut(start, kn.ncols()).copy_from(&kn);
            }
            let e = self.dim;
            for c in 0..(e - start) {
                for r in 0..e {
                    self.kr[(r, start + c)] = block[(r, c)];
                    self.kr[(start + c, r)] = block[(r, c)];
                }
            }
        }
        self.stalled = self.dim == start;
        self.last = (start, self.dim - start);
    }

    /// Room for `cap` vectors (the projected stiffness follows at the next append).
    pub fn grow(&mut self, cap: usize) {
        let n = self.q.nrows();
        let mut mats = vec![&mut self.q, &mut self.mq];
        if self.keeps_kq {
            mats.push(&mut self.kq);
        }
        for mat in mats {
            let old = std::mem::replace(mat, DMatrix::zeros(0, 0));
            *mat = old.resize(n, cap, 0.0);
        }
        self.limit = cap;
    }
}

/// A zero matrix whose memory is only touched where written: `vec![0.0; _]` takes zeroed
/// pages from the allocator, where `DMatrix::zeros` writes every entry (a basis reserves
/// room for far more vectors than most windows use).
fn untouched_zeros(r: usize, c: usize) -> DMatrix<f64> {
    DMatrix::from_vec(r, c, vec![0.0; r * c])
}

/// Y = A X for a block X (n × b), A stored with both triangles: row c of Y is column c
/// of A (= row c, by symmetry) against the rows of X, summed in registers (a gather: no
/// scattered read-modify-write of Y per entry, unlike the column-wise scatter), X
/// transposed to row-major so one of its rows is contiguous.
pub(crate) fn mul_block(a: &SymCsc, x: &DMatrix<f64>, y: &mut DMatrix<f64>) {
    let (n, b) = (x.nrows(), x.ncols());
    // Transposed row by row (the b columns read as b sequential streams).
    let xs = x.as_slice();
    let mut xt = vec![0.0; n * b];
    for (r, xr) in xt.chunks_exact_mut(b.max(1)).enumerate() {
        for (j, v) in xr.iter_mut().enumerate() {
            *v = xs[j * n + r];
        }
    }
    let xt = &xt[..];
    let mut yt = vec![0.0; n * b];
    match b {
        8 => gather_rows::<8>(a, xt, &mut yt),
        4 => gather_rows::<4>(a, xt, &mut yt),
        _ => {
            for (c, yc) in yt.chunks_exact_mut(b.max(1)).enumerate() {
                for p in a.col_ptr[c]..a.col_ptr[c + 1] {
                    let (r, v) = (a.rows[p], a.vals[p]);
                    for (yy, xx) in yc.iter_mut().zip(&xt[r * b..(r + 1) * b]) {
                        *yy += v * xx;
                    }
                }
            }
        }
    }
    let ys = y.as_mut_slice();
    for (r, yr) in yt.chunks_exact(b.max(1)).enumerate() {
        for (j, v) in yr.iter().enumerate() {
            ys[j * n + r] = *v;
        }
    }
}

/// The gather of [`mul_block`] for a block of `B` columns (a fixed-size accumulator).
fn gather_rows<const B: usize>(a: &SymCsc, xt: &[f64], yt: &mut [f64]) {
    for (c, yc) in yt.chunks_exact_mut(B).enumerate() {
        let range = a.col_ptr[c]..a.col_ptr[c + 1];
        let mut acc = [0.0; B];
        for (&r, &v) in a.rows[range.clone()].iter().zip(&a.vals[range]) {
            let xr = &xt[r * B..(r + 1) * B];
            for (s, x) in acc.iter_mut().zip(xr) {
                *s += v * x;
            }
        }
        yc.copy_from_slice(&acc);
    }
}

/// Deterministic pseudo-random start vectors (splitmix64; `seed` 0 for the global solver).
pub(crate) fn start_block(n: usize, b: usize, seed: u64) -> DMatrix<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15 ^ seed;
    DMatrix::from_fn(n, b, |_, _| {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::viaduct::sparse::TripletBuilder;

    #[test]
    fn block_product_is_the_matrix_applied_to_each_column() {
        // A symmetric band matrix (both triangles stored) against the column-by-column
        // product, for the 8-column block (vector path), 4 and another width.
        let n = 37;
        let mut t = TripletBuilder::default();
        for c in 0..n {
            for r in c..(c + 4).min(n) {
                let v = 1.0 + ((r * 31 + c * 17) % 11) as f64 / 7.0;
                t.push(r, c, v);
                if r != c {
                    t.push(c, r, v);
                }
            }
        }
        let a = t.build(n);
        for b in [8, 4, 3] {
            let x = start_block(n, b, 7);
            let mut y = DMatrix::zeros(n, b);
            mul_block(&a, &x, &mut y);
            let mut yj = vec![0.0; n];
            for j in 0..b {
                a.mul_vec(x.column(j).as_slice(), &mut yj);
                for r in 0..n {
                    assert!((y[(r, j)] - yj[r]).abs() <= 1e-14 * 8.0, "b {b} ({r}, {j})");
                }
            }
        }
    }
}
