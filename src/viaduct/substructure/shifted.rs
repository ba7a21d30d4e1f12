//! A sparse LDLᵀ factor of K − σM (indefinite for σ inside the spectrum): solves for
//! shift-invert iterations and, from the signs of D, the Sturm count of eigenvalues
//! below σ (Sylvester's law of inertia). The symbolic analysis (AMD ordering, supernodes)
//! is done once per pattern and shared by every shift.

use super::super::error::ViaductError;
use super::super::sparse::SymCsc;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::supernodal::{SupernodalLdltRef, SymbolicSupernodalCholesky};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};
use std::cell::RefCell;
use std::sync::Arc;

/// The pencil (K, M) of one substructure with its shared symbolic factorisation and the
/// values of K and M on the lower triangle of their union pattern (so a shift costs one
/// pass over the values, no re-assembly).
pub struct Pencil<'a> {
    pub k: &'a SymCsc,
    pub m: &'a SymCsc,
    symbolic: Arc<SymbolicCholesky<usize>>,
    pattern: SymbolicSparseColMat<usize>,
    k_vals: Vec<f64>,
    m_vals: Vec<f64>,
}

/// LDLᵀ of K − σM.
pub struct ShiftedFactor {
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Vec<f64>,
    n: usize,
    /// The shift σ.
    pub sigma: f64,
    /// Number of negative pivots = eigenvalues below σ.
    pub below: usize,
}

thread_local! {
    /// Factor storage given back by dropped factors, and the numeric factorisation's
    /// scratch, kept per thread: a fine shell span's factor is 15 MB, and fresh memory
    /// costs a page fault per 4 kB on first touch (34 factorisations per SML shell span).
    static SPARE_VALUES: RefCell<Vec<Vec<f64>>> = const { RefCell::new(Vec::new()) };
    static SCRATCH: RefCell<Option<(StackReq, MemBuffer)>> = const { RefCell::new(None) };
}

/// Spare factor storages kept per thread (a worker holds one window factor at a time
/// and takes Sturm counts between windows).
const KEEP_SPARE: usize = 2;

impl<'a> Pencil<'a> {
    pub fn new(k: &'a SymCsc, m: &'a SymCsc) -> Result<Self, ViaductError> {
        let (pattern, k_vals, m_vals) = match lower_union(k, m) {
            Some(parts) => parts,
            None => lower_union_by_triplets(k, m)?,
        };
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|_| ViaductError::InvalidStep("symbolic LDLᵀ analysis failed".into()))?;
        Ok(Self {
            k,
            m,
            symbolic: Arc::new(symbolic),
            pattern,
            k_vals,
            m_vals,
        })
    }

    /// Factor K − σM. A zero pivot (σ an eigenvalue to rounding) is an error: shift again.
    pub fn factor(&self, sigma: f64) -> Result<ShiftedFactor, ViaductError> {
        let vals: Vec<f64> = self
            .k_vals
            .iter()
            .zip(&self.m_vals)
            .map(|(k, m)| k - sigma * m)
            .collect();
        let shifted = SparseColMatRef::new(self.pattern.as_ref(), &vals);
        let sym = &*self.symbolic;
        let mut values = SPARE_VALUES
            .with_borrow_mut(|spare| spare.pop())
            .unwrap_or_default();
        // Every entry is overwritten (faer clears the factor storage first).
        values.resize(sym.len_val(), 0.0);
        let req = sym.factorize_numeric_ldlt_scratch::<f64>(Par::Seq, Default::default());
        let done = SCRATCH.with_borrow_mut(|kept| {
            let fits = |r: &StackReq| {
                r.size_bytes() >= req.size_bytes() && r.align_bytes() >= req.align_bytes()
            };
            if !kept.as_ref().is_some_and(|(r, _)| fits(r)) {
                *kept = Some((req, MemBuffer::new(req)));
            }
            let (_, buf) = kept.as_mut().expect("scratch was just made");
            sym.factorize_numeric_ldlt(
                &mut values,
                shifted,
                Side::Lower,
                LdltRegularization::default(),
                Par::Seq,
                MemStack::new(buf),
                Default::default(),
            )
            .map(|_| ())
            .map_err(|_| ())
        });
        let factor = ShiftedFactor {
            symbolic: self.symbolic.clone(),
            below: negative_pivots(sym, &values),
            values,
            n: self.k.n,
            sigma,
        };
        done.map_err(|_| {
            ViaductError::InvalidStep(format!("LDLᵀ of K − σM failed at σ = {sigma:e}"))
        })?;
        Ok(factor)
    }
}

impl Drop for ShiftedFactor {
    fn drop(&mut self) {
        let values = std::mem::take(&mut self.values);
        SPARE_VALUES.with_borrow_mut(|spare| {
            if spare.len() < KEEP_SPARE {
                spare.push(values);
            }
        });
    }
}

/// The lower triangles of K and M on their union pattern (every entry of either,
/// zero sums included), merged column by column: (pattern, K values, M values). `None`
/// when a column's rows are not strictly increasing (then the triplet path sorts).
#[allow(clippy::type_complexity)]
fn lower_union(
    k: &SymCsc,
    m: &SymCsc,
) -> Option<(SymbolicSparseColMat<usize>, Vec<f64>, Vec<f64>)> {
    let n = k.n;
    if m.n != n || !k.has_sorted_columns() || !m.has_sorted_columns() {
        return None;
    }
    let cap = k.rows.len().max(m.rows.len());
    let (mut col_ptr, mut rows) = (Vec::with_capacity(n + 1), Vec::with_capacity(cap));
    let (mut kv, mut mv) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
    col_ptr.push(0);
    for c in 0..n {
        // The lower part of each column: rows ≥ c (sorted, so a suffix).
        let lower = |a: &SymCsc| {
            let range = a.col_ptr[c]..a.col_ptr[c + 1];
            let skip = a.rows[range.clone()].partition_point(|&r| r < c);
            range.start + skip..range.end
        };
        let (mut p, pe) = (lower(k).start, lower(k).end);
        let (mut q, qe) = (lower(m).start, lower(m).end);
        while p < pe || q < qe {
            let rk = if p < pe { k.rows[p] } else { usize::MAX };
            let rm = if q < qe { m.rows[q] } else { usize::MAX };
            let r = rk.min(rm);
            rows.push(r);
            kv.push(if rk == r { k.vals[p] } else { 0.0 });
            mv.push(if rm == r { m.vals[q] } else { 0.0 });
            p += usize::from(rk == r);
            q += usize::from(rm == r);
        }
        col_ptr.push(rows.len());
    }
    Some((
        SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows),
        kv,
        mv,
    ))
}

/// [`lower_union`] through triplet assembly, for matrices whose columns are not sorted.
#[allow(clippy::type_complexity)]
fn lower_union_by_triplets(
    k: &SymCsc,
    m: &SymCsc,
) -> Result<(SymbolicSparseColMat<usize>, Vec<f64>, Vec<f64>), ViaductError> {
    // `combine` keeps every entry of either matrix (zero sums included), so the three
    // share one pattern.
    let a = SymCsc::combine(&[(k, 1.0), (m, 1.0)]).lower_faer()?;
    let kl = SymCsc::combine(&[(k, 1.0), (m, 0.0)]).lower_faer()?;
    let ml = SymCsc::combine(&[(k, 0.0), (m, 1.0)]).lower_faer()?;
    if kl.compute_nnz() != a.compute_nnz() || ml.compute_nnz() != a.compute_nnz() {
        return Err(ViaductError::InvalidStep(
            "inconsistent sparsity patterns of K and M".into(),
        ));
    }
    let (k_vals, m_vals) = (kl.val().to_vec(), ml.val().to_vec());
    Ok((
        a.symbolic()
            .to_owned()
            .map_err(|_| ViaductError::InvalidStep("sparse pattern copy failed".into()))?,
        k_vals,
        m_vals,
    ))
}

fn negative_pivots(sym: &SymbolicCholesky<usize>, values: &[f64]) -> usize {
    match sym.raw() {
        SymbolicCholeskyRaw::Simplicial(s) => {
            let (cp, ri) = (s.col_ptr(), s.row_idx());
            (0..s.nrows())
                .filter(|&j| (cp[j]..cp[j + 1]).any(|p| ri[p] == j && values[p] < 0.0))
                .count()
        }
        SymbolicCholeskyRaw::Supernodal(s) => {
            let f = SupernodalLdltRef::new(s, values);
            (0..s.n_supernodes())
                .map(|k| {
                    let l = f.supernode(k).val();
                    (0..l.ncols()).filter(|&j| l[(j, j)] < 0.0).count()
                })
                .sum()
        }
    }
}

impl ShiftedFactor {
    /// Solve (K − σM) X = B for `k` columns stored column-major in `b`.
    pub fn solve_many_in_place(&self, b: &mut [f64], k: usize) {
        #[cfg(target_arch = "x86_64")]
        if let SymbolicCholeskyRaw::Supernodal(s) = self.symbolic.raw() {
            if k == 8 && b.len() == 8 * self.n && crate::viaduct::kernels::avx512_available() {
                let n = self.n;
                let identity: Vec<usize>;
                let (fwd, inv) = match self.symbolic.perm() {
                    Some(p) => p.arrays(),
                    None => {
                        identity = (0..n).collect();
                        (&identity[..], &identity[..])
                    }
                };
                // SAFETY: AVX-512F is present; the symbolic factor, its values and its
                // permutation describe one n × n matrix, and b holds n × 8 values.
                unsafe { solve8_avx512(s, fwd, inv, &self.values, b, n) };
                return;
            }
        }
        let f = LdltRef::new(&self.symbolic, &self.values);
        let mut buf = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(k, Par::Seq));
        f.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(b, self.n, k),
            Par::Seq,
            MemStack::new(&mut buf),
        );
    }
}

/// P⁻¹ L⁻ᵀ D⁻¹ L⁻¹ P b for a block of 8 right-hand sides (the Krylov block) on a
/// supernodal LDLᵀ factor: the block is held row-interleaved, so each row of it is one
/// AVX-512 register, and each supernode is one pass over its columns with no temporary
/// and no library call. faer's general solve runs a matrix product and a scatter per
/// supernode, whose fixed cost dominates on the SML shell span (1189 supernodes, 734
/// narrower than 8 columns). The rows below a supernode are updated, and its columns
/// reduced, in groups of up to 8 ([`below_rows`], [`below_columns`]): one chain of
/// fused multiply-adds per row or column would wait on the FMA latency.
///
/// # Safety
/// AVX-512F must be available; `values` is the factor of `s` (faer's supernodal LDLᵀ
/// layout: per supernode its columns, column-major, the unit-lower diagonal block with D
/// on its diagonal above the rows of its pattern), `fwd`/`inv` its permutation of 0..n,
/// and `b` holds n × 8 values column-major.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn solve8_avx512(
    s: &SymbolicSupernodalCholesky<usize>,
    fwd: &[usize],
    inv: &[usize],
    values: &[f64],
    b: &mut [f64],
    n: usize,
) {
    use std::arch::x86_64::*;
    let mut x = vec![0.0f64; n * 8];
    let xp = x.as_mut_ptr();
    for (i, &src) in fwd.iter().enumerate() {
        for j in 0..8 {
            *xp.add(i * 8 + j) = b[j * n + src];
        }
    }
    let row = |i: usize| xp.add(i * 8);
    let lv = values.as_ptr();
    let begin = s.supernode_begin();
    let end = s.supernode_end();
    let ptr_val = s.col_ptr_for_val();
    // L y = P b, then D⁻¹ y (a supernode's rows are final once its own step is done).
    for sn in 0..s.n_supernodes() {
        let (start, w) = (begin[sn], end[sn] - begin[sn]);
        let pattern = s.supernode(sn).pattern();
        let ld = w + pattern.len();
        let l = lv.add(ptr_val[sn]);
        // The unit-lower diagonal block in row groups of 8: the columns left of the group
        // as for rows below (left-looking), then the group's own small triangle.
        let mut i0 = 0;
        while i0 < w {
            let g = (w - i0).min(8);
            if g == 8 {
                below_rows::<8>(xp, l.add(i0), ld, start, i0, |k| start + i0 + k);
            } else {
                for k in 0..g {
                    below_rows::<1>(xp, l.add(i0 + k), ld, start, i0, |_| start + i0 + k);
                }
            }
            for c in i0..i0 + g {
                let xc = _mm512_loadu_pd(row(start + c));
                for i in c + 1..i0 + g {
                    let p = row(start + i);
                    let li = _mm512_set1_pd(*l.add(c * ld + i));
                    _mm512_storeu_pd(p, _mm512_fnmadd_pd(li, xc, _mm512_loadu_pd(p)));
                }
            }
            i0 += g;
        }
        let mut idx = 0;
        while idx + 8 <= pattern.len() {
            below_rows::<8>(xp, l.add(w + idx), ld, start, w, |k| pattern[idx + k]);
            idx += 8;
        }
        while idx + 4 <= pattern.len() {
            below_rows::<4>(xp, l.add(w + idx), ld, start, w, |k| pattern[idx + k]);
            idx += 4;
        }
        while idx < pattern.len() {
            below_rows::<1>(xp, l.add(w + idx), ld, start, w, |k| pattern[idx + k]);
            idx += 1;
        }
        for c in 0..w {
            let p = row(start + c);
            let d_inv = _mm512_set1_pd(1.0 / *l.add(c * ld + c));
            _mm512_storeu_pd(p, _mm512_mul_pd(_mm512_loadu_pd(p), d_inv));
        }
    }
    // Lᵀ x = y, last supernode first.
    for sn in (0..s.n_supernodes()).rev() {
        let (start, w) = (begin[sn], end[sn] - begin[sn]);
        let pattern = s.supernode(sn).pattern();
        let ld = w + pattern.len();
        let l = lv.add(ptr_val[sn]);
        let mut c = 0;
        while c + 8 <= w {
            below_columns::<8>(xp, l.add(c * ld + w), ld, start + c, pattern.len(), |i| {
                pattern[i]
            });
            c += 8;
        }
        while c + 4 <= w {
            below_columns::<4>(xp, l.add(c * ld + w), ld, start + c, pattern.len(), |i| {
                pattern[i]
            });
            c += 4;
        }
        while c < w {
            below_columns::<1>(xp, l.add(c * ld + w), ld, start + c, pattern.len(), |i| {
                pattern[i]
            });
            c += 1;
        }
        // The transposed diagonal block in column groups of 8, last first: the rows
        // below the group as for the pattern rows, then the group's own small triangle.
        let mut c1 = w;
        while c1 > 0 {
            let g = c1.min(8);
            let c0 = c1 - g;
            if g == 8 {
                let lg = l.add(c0 * ld + c1);
                below_columns::<8>(xp, lg, ld, start + c0, w - c1, |i| start + c1 + i);
            } else {
                for k in 0..g {
                    let (c, lk) = (c0 + k, l.add((c0 + k) * ld + c1));
                    below_columns::<1>(xp, lk, ld, start + c, w - c1, |i| start + c1 + i);
                }
            }
            for c in (c0..c1).rev() {
                let mut acc = _mm512_setzero_pd();
                for i in c + 1..c1 {
                    let li = _mm512_set1_pd(*l.add(c * ld + i));
                    acc = _mm512_fmadd_pd(li, _mm512_loadu_pd(row(start + i)), acc);
                }
                let p = row(start + c);
                _mm512_storeu_pd(p, _mm512_sub_pd(_mm512_loadu_pd(p), acc));
            }
            c1 = c0;
        }
    }
    for (i, &dst) in inv.iter().enumerate() {
        for j in 0..8 {
            b[j * n + i] = *xp.add(dst * 8 + j);
        }
    }
}

/// Forward step below one supernode for `G` rows: x[row(k)] −= Σ_c L[k, c] x[start + c],
/// with `l` at the first of these rows in column 0 (column stride `ld`), one accumulator
/// per row. The rows are pattern rows below the supernode, or rows of its own diagonal
/// block (left of which the `w` columns lie).
///
/// # Safety
/// As [`solve8_avx512`]; `row(k)` for k < `G` are rows not among the `w` columns.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn below_rows<const G: usize>(
    xp: *mut f64,
    l: *const f64,
    ld: usize,
    start: usize,
    w: usize,
    row: impl Fn(usize) -> usize,
) {
    use std::arch::x86_64::*;
    let mut acc = [_mm512_setzero_pd(); G];
    for c in 0..w {
        let xc = _mm512_loadu_pd(xp.add((start + c) * 8));
        let lc = l.add(c * ld);
        for (k, a) in acc.iter_mut().enumerate() {
            *a = _mm512_fmadd_pd(_mm512_set1_pd(*lc.add(k)), xc, *a);
        }
    }
    for (k, a) in acc.iter().enumerate() {
        let p = xp.add(row(k) * 8);
        _mm512_storeu_pd(p, _mm512_sub_pd(_mm512_loadu_pd(p), *a));
    }
}

/// Backward step of `G` columns of one supernode: x[col + k] −= Σ_i L[i, k] x[row(i)]
/// over `len` rows (its pattern rows, or rows of its diagonal block below the group),
/// with `l` at column `k = 0`'s first such row (column stride `ld`), one accumulator per
/// column.
///
/// # Safety
/// As [`solve8_avx512`]; the supernode has at least `G` columns from `col`, and `row(i)`
/// for i < `len` are rows below them.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
unsafe fn below_columns<const G: usize>(
    xp: *mut f64,
    l: *const f64,
    ld: usize,
    col: usize,
    len: usize,
    row: impl Fn(usize) -> usize,
) {
    use std::arch::x86_64::*;
    let mut acc = [_mm512_setzero_pd(); G];
    for i in 0..len {
        let xr = _mm512_loadu_pd(xp.add(row(i) * 8));
        for (k, a) in acc.iter_mut().enumerate() {
            *a = _mm512_fmadd_pd(_mm512_set1_pd(*l.add(k * ld + i)), xr, *a);
        }
    }
    for (k, a) in acc.iter().enumerate() {
        let p = xp.add((col + k) * 8);
        _mm512_storeu_pd(p, _mm512_sub_pd(_mm512_loadu_pd(p), *a));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::StraightAlignment;
    use crate::viaduct::{Viaduct, ViaductSpec};
    use std::f64::consts::PI;

    #[test]
    fn inertia_is_the_sturm_count_and_solves_are_exact() {
        let route = StraightAlignment {
            length: 2.0 * 24.768,
            gauge: 2.24,
        };
        let v = Viaduct::build(&ViaductSpec::sml(2), &route).unwrap();
        let p = Pencil::new(&v.k, &v.m).unwrap();
        for f in [3.0, 40.0, 455.0, 1300.0] {
            let lam = (2.0 * PI * f).powi(2);
            let fac = p.factor(lam).unwrap();
            let sturm = crate::viaduct::sturm::eigenvalues_below(&v.k, &v.m, lam).unwrap();
            assert_eq!(fac.below, sturm, "{f} Hz");
            // (K − λM) x = b solved to rounding.
            let n = v.n_dofs();
            let b: Vec<f64> = (0..n).map(crate::viaduct::probe_load::probe_load).collect();
            let mut x = b.clone();
            fac.solve_many_in_place(&mut x, 1);
            let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
            v.k.mul_vec(&x, &mut kx);
            v.m.mul_vec(&x, &mut mx);
            let r: f64 = (0..n).map(|i| (kx[i] - lam * mx[i] - b[i]).powi(2)).sum();
            let nb: f64 = b.iter().map(|v| v * v).sum();
            assert!(r.sqrt() < 1e-6 * nb.sqrt(), "{f} Hz: residual {}", r.sqrt());
        }
    }

    #[test]
    fn block_of_eight_solves_like_one_column_at_a_time() {
        // A 25-point grid stencil (80 × 80, couplings two nodes away: filled enough for
        // a supernodal factor) shifted into its spectrum (indefinite): the 8-column block
        // solve against the residual of the system and against faer's one-column solves.
        let g = 80;
        let n = g * g;
        let mut kt = crate::viaduct::sparse::TripletBuilder::default();
        let mut mt = crate::viaduct::sparse::TripletBuilder::default();
        for i in 0..g {
            for j in 0..g {
                let a = i * g + j;
                mt.push(a, a, 1.0 + (a % 3) as f64 * 0.25);
                kt.push(a, a, 30.0);
                for di in 0..=2i64 {
                    for dj in -2..=2i64 {
                        let (ii, jj) = (i as i64 + di, j as i64 + dj);
                        if (di == 0 && dj <= 0) || jj < 0 || ii >= g as i64 || jj >= g as i64 {
                            continue;
                        }
                        let b = ii as usize * g + jj as usize;
                        let v = -1.0 / (di * di + dj * dj) as f64;
                        kt.push(a, b, v);
                        kt.push(b, a, v);
                    }
                }
            }
        }
        let (k, m) = (kt.build(n), mt.build(n));
        let p = Pencil::new(&k, &m).unwrap();
        assert!(matches!(
            p.symbolic.raw(),
            SymbolicCholeskyRaw::Supernodal(_)
        ));
        let sigma = 25.0;
        let fac = p.factor(sigma).unwrap();
        assert!(fac.below > 0 && fac.below < n, "indefinite: {}", fac.below);
        let b: Vec<f64> = (0..8 * n)
            .map(crate::viaduct::probe_load::probe_load)
            .collect();
        let mut x = b.clone();
        fac.solve_many_in_place(&mut x, 8);
        let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
        for c in 0..8 {
            let (xc, bc) = (&x[c * n..(c + 1) * n], &b[c * n..(c + 1) * n]);
            k.mul_vec(xc, &mut kx);
            m.mul_vec(xc, &mut mx);
            let r: f64 = (0..n)
                .map(|i| (kx[i] - sigma * mx[i] - bc[i]).powi(2))
                .sum();
            let nb: f64 = bc.iter().map(|v| v * v).sum();
            assert!(
                r.sqrt() < 1e-10 * nb.sqrt(),
                "column {c}: residual {}",
                r.sqrt()
            );
            let mut one = bc.to_vec();
            fac.solve_many_in_place(&mut one, 1);
            let (d, big) = one
                .iter()
                .zip(xc)
                .fold((0.0f64, 0.0f64), |(d, big), (a, b)| {
                    (d.max((a - b).abs()), big.max(a.abs()))
                });
            assert!(d <= 1e-10 * big, "column {c}: {d:e} of {big:e}");
        }
    }
}
