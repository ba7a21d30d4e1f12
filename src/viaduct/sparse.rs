//! Sparse symmetric matrices: triplet assembly through the DOF map, CSC storage (both
//! triangles, so products are plain), and a reusable sparse Cholesky factor (faer).

use super::dofs::DofMap;
use super::error::ViaductError;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::Llt;
use faer::sparse::{SparseColMat, Triplet};
use faer::{MatMut, Side};

/// Collects (row, col, value) contributions in reduced DOFs.
#[derive(Debug, Clone, Default)]
pub struct TripletBuilder {
    entries: Vec<(usize, usize, f64)>,
}

impl TripletBuilder {
    /// Add a dense element matrix `mat` (n×n, row-major closure) acting on node DOFs
    /// `dofs` (each `(node, local dof)`), expanded through the DOF map.
    pub fn add_element(
        &mut self,
        map: &DofMap,
        dofs: &[(usize, usize)],
        mat: impl Fn(usize, usize) -> f64,
    ) {
        for (a, &(na, da)) in dofs.iter().enumerate() {
            let ea = map.expansion(na, da);
            if ea.is_empty() {
                continue;
            }
            for (b, &(nb, db)) in dofs.iter().enumerate() {
                let v = mat(a, b);
                if v == 0.0 {
                    continue;
                }
                for &(rb, cb) in map.expansion(nb, db) {
                    for &(ra, ca) in ea {
                        self.entries.push((ra, rb, ca * cb * v));
                    }
                }
            }
        }
    }

    /// Add one entry (row, col, value) in reduced DOFs.
    pub fn push(&mut self, r: usize, c: usize, v: f64) {
        self.entries.push((r, c, v));
    }

    /// Sum duplicates and store as CSC.
    pub fn build(mut self, n: usize) -> SymCsc {
        self.entries.sort_unstable_by_key(|&(r, c, _)| (c, r));
        let mut col_ptr = vec![0usize; n + 1];
        let mut rows = Vec::with_capacity(self.entries.len());
        let mut vals: Vec<f64> = Vec::with_capacity(self.entries.len());
        let mut last: Option<(usize, usize)> = None;
        for &(r, c, v) in &self.entries {
            if last == Some((r, c)) {
                *vals.last_mut().expect("an entry exists") += v;
            } else {
                rows.push(r);
                vals.push(v);
                col_ptr[c + 1] += 1;
                last = Some((r, c));
            }
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        SymCsc {
            n,
            col_ptr,
            rows,
            vals,
        }
    }
}

/// A symmetric sparse matrix stored with both triangles (CSC).
#[derive(Debug, Clone, PartialEq)]
pub struct SymCsc {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub rows: Vec<usize>,
    pub vals: Vec<f64>,
}

impl SymCsc {
    /// y = A x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for (c, &xc) in x.iter().enumerate().take(self.n) {
            if xc == 0.0 {
                continue;
            }
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                y[self.rows[k]] += self.vals[k] * xc;
            }
        }
    }

    /// x·(A x) without allocating twice.
    /// y = A x + B z for two symmetric matrices on one pattern (see
    /// [`SymCsc::on_union`]): one pass over the indices instead of two.
    pub fn mul_pair(a: &SymCsc, b: &SymCsc, x: &[f64], z: &[f64], y: &mut [f64]) {
        debug_assert!(a.col_ptr == b.col_ptr && a.rows == b.rows);
        // Symmetric: row r is column r, so each output is an independent gather and the
        // rows split over two threads (large systems only: a join costs a few µs).
        let n = a.n.min(y.len());
        if a.rows.len() < 200_000 {
            Self::gather_pair(a, b, x, z, 0, &mut y[..n]);
            return;
        }
        let half = a.col_ptr[n] / 2;
        let mid = a.col_ptr.partition_point(|&p| p < half).min(n);
        let (lo, hi) = y[..n].split_at_mut(mid);
        rayon::join(
            || Self::gather_pair(a, b, x, z, 0, lo),
            || Self::gather_pair(a, b, x, z, mid, hi),
        );
    }

    /// Rows `first..first + y.len()` of A x + B z (symmetric A, B on one pattern).
    fn gather_pair(a: &SymCsc, b: &SymCsc, x: &[f64], z: &[f64], first: usize, y: &mut [f64]) {
        for (j, out) in y.iter_mut().enumerate() {
            let r = first + j;
            let mut s = 0.0;
            for k in a.col_ptr[r]..a.col_ptr[r + 1] {
                let i = a.rows[k];
                s += a.vals[k] * x[i] + b.vals[k] * z[i];
            }
            *out = s;
        }
    }

    /// `a` and `b` rewritten on the union of their patterns (explicit zeros where one
    /// has no entry), for [`SymCsc::mul_pair`].
    pub fn on_union(a: &SymCsc, b: &SymCsc) -> (SymCsc, SymCsc) {
        (
            SymCsc::combine(&[(a, 1.0), (b, 0.0)]),
            SymCsc::combine(&[(a, 0.0), (b, 1.0)]),
        )
    }

    pub fn quad(&self, x: &[f64], y: &[f64]) -> f64 {
        let mut s = 0.0;
        for (c, &yc) in y.iter().enumerate().take(self.n) {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                s += x[self.rows[k]] * self.vals[k] * yc;
            }
        }
        s
    }

    /// Entry (r, c), zero when not stored (binary search in the column).
    pub fn get(&self, r: usize, c: usize) -> f64 {
        let range = self.col_ptr[c]..self.col_ptr[c + 1];
        match self.rows[range.clone()].binary_search(&r) {
            Ok(k) => self.vals[range.start + k],
            Err(_) => 0.0,
        }
    }

    /// Σ wᵢ Aᵢ over matrices of the same size.
    pub fn combine(parts: &[(&SymCsc, f64)]) -> SymCsc {
        let n = parts.first().map_or(0, |p| p.0.n);
        let mut b = TripletBuilder::default();
        for (m, w) in parts {
            for c in 0..m.n {
                for k in m.col_ptr[c]..m.col_ptr[c + 1] {
                    b.entries.push((m.rows[k], c, w * m.vals[k]));
                }
            }
        }
        b.build(n)
    }

    /// Largest |A − Aᵀ| entry relative to the largest |A| entry.
    pub fn asymmetry(&self) -> f64 {
        let mut worst: f64 = 0.0;
        let mut big: f64 = 0.0;
        for c in 0..self.n {
            for k in self.col_ptr[c]..self.col_ptr[c + 1] {
                let r = self.rows[k];
                big = big.max(self.vals[k].abs());
                worst = worst.max((self.vals[k] - self.get(c, r)).abs());
            }
        }
        if big > 0.0 {
            worst / big
        } else {
            0.0
        }
    }

    /// Diagonal.
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n).map(|i| self.get(i, i)).collect()
    }

    fn to_faer(&self) -> Result<SparseColMat<usize, f64>, ViaductError> {
        let trip: Vec<Triplet<usize, usize, f64>> = (0..self.n)
            .flat_map(|c| (self.col_ptr[c]..self.col_ptr[c + 1]).map(move |k| (c, k)))
            .filter(|&(c, k)| self.rows[k] >= c)
            .map(|(c, k)| Triplet::new(self.rows[k], c, self.vals[k]))
            .collect();
        SparseColMat::try_new_from_triplets(self.n, self.n, &trip)
            .map_err(|_| ViaductError::InvalidStep("sparse matrix creation failed".into()))
    }

    /// Sparse Cholesky factor (lower triangle), reusable for any number of solves.
    pub fn cholesky(&self, what: &'static str) -> Result<Factor, ViaductError> {
        let a = self.to_faer()?;
        let llt = a
            .sp_cholesky(Side::Lower)
            .map_err(|_| ViaductError::NotPositiveDefinite { what })?;
        Ok(Factor { llt, n: self.n })
    }
}

/// A sparse LLᵀ factor.
#[derive(Debug, Clone)]
pub struct Factor {
    llt: Llt<usize, f64>,
    n: usize,
}

impl Factor {
    /// Solve A x = b in place (b → x).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let m = MatMut::from_column_major_slice_mut(b, self.n, 1);
        self.llt.solve_in_place(m);
    }

    /// Solve for `k` right-hand sides stored column-major in `b`.
    pub fn solve_many_in_place(&self, b: &mut [f64], k: usize) {
        let m = MatMut::from_column_major_slice_mut(b, self.n, k);
        self.llt.solve_in_place(m);
    }
}
