//! Sparse symmetric matrices: triplet assembly through the DOF map, CSC storage (both
//! triangles, so products are plain), and their Cholesky factor ([`Factor`]).

use super::dofs::DofMap;
use super::error::ViaductError;
use super::factor::Factor;
use faer::sparse::{SparseColMat, Triplet};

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

    /// xᵀ A y.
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

    /// The lower triangle as a faer matrix (what its factorisations read).
    pub(crate) fn lower_faer(&self) -> Result<SparseColMat<usize, f64>, ViaductError> {
        let trip: Vec<Triplet<usize, usize, f64>> = (0..self.n)
            .flat_map(|c| (self.col_ptr[c]..self.col_ptr[c + 1]).map(move |k| (c, k)))
            .filter(|&(c, k)| self.rows[k] >= c)
            .map(|(c, k)| Triplet::new(self.rows[k], c, self.vals[k]))
            .collect();
        SparseColMat::try_new_from_triplets(self.n, self.n, &trip)
            .map_err(|_| ViaductError::InvalidStep("sparse matrix creation failed".into()))
    }

    /// Sparse Cholesky factor, reusable for any number of solves.
    pub fn cholesky(&self, what: &'static str) -> Result<Factor, ViaductError> {
        Factor::new(&self.lower_faer()?, what)
    }
}
