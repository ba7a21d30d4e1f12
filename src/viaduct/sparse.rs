//! Sparse symmetric matrices: triplet assembly through the DOF map, CSC storage (both
//! triangles, so products are plain), and their Cholesky factor ([`Factor`]).

use super::dofs::DofMap;
use super::error::ViaductError;
use super::factor::Factor;
use faer::sparse::{SparseColMat, Triplet};
use rayon::prelude::*;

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

    /// An empty builder with room for `entries` entries.
    pub fn with_capacity(entries: usize) -> Self {
        Self {
            entries: Vec::with_capacity(entries),
        }
    }

    /// Add one entry (row, col, value) in reduced DOFs.
    pub fn push(&mut self, r: usize, c: usize, v: f64) {
        self.entries.push((r, c, v));
    }

    /// Sum duplicates and store as CSC. Entries are bucketed by column (a counting sort,
    /// one pass) and each column sorted by row, both stable: duplicates are summed in the
    /// order they were added. One comparison sort of all entries by (column, row) cost
    /// several times more (a fine shell viaduct assembles millions, on the serial path
    /// before any span reduction).
    pub fn build(self, n: usize) -> SymCsc {
        let mut start = vec![0usize; n + 1];
        for &(_, c, _) in &self.entries {
            start[c + 1] += 1;
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut by_col = vec![(0usize, 0.0f64); self.entries.len()];
        for &(r, c, v) in &self.entries {
            by_col[next[c]] = (r, v);
            next[c] += 1;
        }
        drop(self.entries);
        // Columns sorted and summed in parallel chunks (each column on its own, so the
        // result does not depend on the split), then concatenated.
        let chunk = n.div_ceil(8).max(1024);
        let mut pieces = Vec::with_capacity(n.div_ceil(chunk));
        let mut rest = &mut by_col[..];
        for c0 in (0..n).step_by(chunk) {
            let c1 = (c0 + chunk).min(n);
            let (piece, tail) = rest.split_at_mut(start[c1] - start[c0]);
            pieces.push((c0, c1, piece));
            rest = tail;
        }
        let parts: Vec<(Vec<usize>, Vec<usize>, Vec<f64>)> = pieces
            .into_par_iter()
            .map(|(c0, c1, piece)| {
                let len = piece.len();
                let mut ends = Vec::with_capacity(c1 - c0);
                let (mut rows, mut vals) = (Vec::with_capacity(len), Vec::with_capacity(len));
                for c in c0..c1 {
                    let column = &mut piece[start[c] - start[c0]..start[c + 1] - start[c0]];
                    column.sort_by_key(|e| e.0);
                    let mut last = None;
                    for &(r, v) in column.iter() {
                        if last == Some(r) {
                            *vals.last_mut().expect("an entry exists") += v;
                        } else {
                            rows.push(r);
                            vals.push(v);
                            last = Some(r);
                        }
                    }
                    ends.push(rows.len());
                }
                (ends, rows, vals)
            })
            .collect();
        let total: usize = parts.iter().map(|p| p.1.len()).sum();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let (mut rows, mut vals) = (Vec::with_capacity(total), Vec::with_capacity(total));
        for (ends, r, v) in parts {
            let base = rows.len();
            col_ptr.extend(ends.iter().map(|e| base + e));
            rows.extend_from_slice(&r);
            vals.extend_from_slice(&v);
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

    /// Σ wᵢ Aᵢ over matrices of the same size (every stored entry of each kept, zero sums
    /// included). Columns with strictly increasing rows (as [`TripletBuilder::build`]
    /// makes them) are merged directly, each entry summed in the order of `parts` (the
    /// order in which the triplet path, whose sort is stable, would add them); others go
    /// through the triplet path.
    pub fn combine(parts: &[(&SymCsc, f64)]) -> SymCsc {
        let n = parts.first().map_or(0, |p| p.0.n);
        if !parts
            .iter()
            .all(|(m, _)| m.n == n && m.has_sorted_columns())
        {
            let mut b = TripletBuilder::default();
            for (m, w) in parts {
                for c in 0..m.n {
                    for k in m.col_ptr[c]..m.col_ptr[c + 1] {
                        b.entries.push((m.rows[k], c, w * m.vals[k]));
                    }
                }
            }
            return b.build(n);
        }
        let cap: usize = parts.iter().map(|(m, _)| m.rows.len()).sum();
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0);
        let (mut rows, mut vals) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
        let mut at: Vec<usize> = vec![0; parts.len()];
        for c in 0..n {
            for (p, (m, _)) in at.iter_mut().zip(parts) {
                *p = m.col_ptr[c];
            }
            let row = |i: usize, at: &[usize]| {
                let m = parts[i].0;
                (at[i] < m.col_ptr[c + 1]).then(|| m.rows[at[i]])
            };
            loop {
                let Some(r) = (0..parts.len()).filter_map(|i| row(i, &at)).min() else {
                    break;
                };
                let mut sum: Option<f64> = None;
                for (i, (m, w)) in parts.iter().enumerate() {
                    if row(i, &at) == Some(r) {
                        let v = w * m.vals[at[i]];
                        sum = Some(sum.map_or(v, |s| s + v));
                        at[i] += 1;
                    }
                }
                rows.push(r);
                vals.push(sum.expect("a part holds row r"));
            }
            col_ptr.push(rows.len());
        }
        SymCsc {
            n,
            col_ptr,
            rows,
            vals,
        }
    }

    /// Whether every column's rows are strictly increasing (as [`TripletBuilder::build`]
    /// makes them): sorted, no duplicates.
    pub fn has_sorted_columns(&self) -> bool {
        (0..self.n).all(|c| {
            let rows = &self.rows[self.col_ptr[c]..self.col_ptr[c + 1]];
            rows.windows(2).all(|w| w[0] < w[1])
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn build_sums_duplicates_into_sorted_columns() {
        // Small, and large enough for several column chunks.
        for n in [23, 3001] {
            build_matches_dense(n);
        }
    }

    /// Entries in scrambled order with duplicates and empty columns, against a dense
    /// accumulation of the same entries.
    fn build_matches_dense(n: usize) {
        let mut t = TripletBuilder::default();
        let mut dense = vec![0.0; n * n];
        for k in 0..20 * n {
            let (r, c) = ((k * 7919) % n, (k * 104_729 / 3) % n);
            if c % 5 == 4 {
                continue;
            }
            let v = ((k * 31) % 17) as f64 - 8.0;
            t.push(r, c, v);
            dense[c * n + r] += v;
        }
        let a = t.build(n);
        assert_eq!(a.col_ptr.len(), n + 1);
        for c in 0..n {
            let rows = &a.rows[a.col_ptr[c]..a.col_ptr[c + 1]];
            assert!(
                rows.windows(2).all(|w| w[0] < w[1]),
                "column {c} sorted, unique"
            );
            if c % 5 == 4 {
                assert!(rows.is_empty(), "column {c} empty");
            }
            for r in 0..n {
                assert_eq!(a.get(r, c), dense[c * n + r], "({r}, {c})");
            }
        }
    }

    #[test]
    fn combine_sums_on_the_union_pattern() {
        // A and B overlap in part; 2A − 3B against the dense sum, every stored entry of
        // either kept (one that cancels to zero included), and the same from columns
        // stored out of order (the triplet path).
        let n = 9;
        let (mut ta, mut tb) = (TripletBuilder::default(), TripletBuilder::default());
        let mut dense = vec![0.0; n * n];
        let mut stored = vec![false; n * n];
        let mut add = |t: &mut TripletBuilder, w: f64, r: usize, c: usize, v: f64| {
            t.push(r, c, v);
            dense[c * n + r] += w * v;
            stored[c * n + r] = true;
        };
        for c in 0..n {
            for r in (c % 3..n).step_by(2) {
                add(&mut ta, 2.0, r, c, (r * 3 + c + 1) as f64);
            }
            for r in (0..n).step_by(3) {
                add(&mut tb, -3.0, r, c, (r + 2 * c + 1) as f64 / 3.0);
            }
        }
        // B(3, 3) = 10 / 3: 2 · 5 − 3 · 10 / 3 = 0, still stored.
        add(&mut ta, 2.0, 3, 3, 5.0);
        let (a, b) = (ta.build(n), tb.build(n));
        let sum = SymCsc::combine(&[(&a, 2.0), (&b, -3.0)]);
        let mut reversed = b.clone();
        for c in 0..n {
            let range = reversed.col_ptr[c]..reversed.col_ptr[c + 1];
            reversed.rows[range.clone()].reverse();
            reversed.vals[range].reverse();
        }
        let slow = SymCsc::combine(&[(&a, 2.0), (&reversed, -3.0)]);
        assert_eq!(sum, slow);
        assert_eq!(sum.get(3, 3), 0.0);
        for c in 0..n {
            let rows = &sum.rows[sum.col_ptr[c]..sum.col_ptr[c + 1]];
            for r in 0..n {
                assert_eq!(rows.contains(&r), stored[c * n + r], "({r}, {c}) stored");
                assert!(
                    (sum.get(r, c) - dense[c * n + r]).abs() < 1e-12,
                    "({r}, {c})"
                );
            }
        }
    }
}
