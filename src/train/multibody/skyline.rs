//! Skyline (variable-band) LDLᵀ factorisation of a symmetric matrix: factor once, solve
//! every step without allocation. DOFs numbered body by body along the train keep the
//! profile narrow (each row reaches back only to its vehicle's car body).

use crate::train::error::{TrainError, TrainResult};
use nalgebra::DMatrix;

#[derive(Debug, Clone)]
pub struct Skyline {
    n: usize,
    /// first[i]: first column with a stored entry in row i (lower triangle).
    first: Vec<usize>,
    /// start[i]: offset of row i's entries (columns first[i]..=i) in `vals`.
    start: Vec<usize>,
    /// L (unit lower, strictly below the diagonal) and D (on the diagonal).
    vals: Vec<f64>,
}

impl Skyline {
    /// Factor the symmetric matrix `a` (lower triangle read). Fails if a pivot is not
    /// positive (the matrix is meant to be positive definite).
    pub fn factor(a: &DMatrix<f64>) -> TrainResult<Self> {
        let n = a.nrows();
        let mut first = vec![0; n];
        let mut start = vec![0; n + 1];
        for i in 0..n {
            first[i] = (0..=i).find(|&j| a[(i, j)] != 0.0).unwrap_or(i);
            start[i + 1] = start[i] + (i - first[i] + 1);
        }
        let mut vals = vec![0.0; start[n]];
        for i in 0..n {
            for j in first[i]..=i {
                vals[start[i] + j - first[i]] = a[(i, j)];
            }
        }
        let mut s = Skyline {
            n,
            first,
            start,
            vals,
        };
        s.decompose()?;
        Ok(s)
    }

    fn at(&self, i: usize, j: usize) -> f64 {
        if j < self.first[i] {
            0.0
        } else {
            self.vals[self.start[i] + j - self.first[i]]
        }
    }

    fn decompose(&mut self) -> TrainResult<()> {
        // Row-wise: for j in row i, g_ij = a_ij − Σ_k l_ik d_k l_jk; l_ij = g_ij / d_j.
        for i in 0..self.n {
            let fi = self.first[i];
            for j in fi..i {
                let fj = self.first[j];
                let k0 = fi.max(fj);
                let mut sum = 0.0;
                for k in k0..j {
                    sum += self.at(i, k) * self.at(k, k) * self.at(j, k);
                }
                let idx = self.start[i] + j - fi;
                self.vals[idx] = (self.vals[idx] - sum) / self.at(j, j);
            }
            let mut sum = 0.0;
            for k in fi..i {
                let l = self.at(i, k);
                sum += l * l * self.at(k, k);
            }
            let idx = self.start[i] + i - fi;
            let d = self.vals[idx] - sum;
            if !(d > 0.0 && d.is_finite()) {
                return Err(TrainError::Numerical(format!(
                    "matrix not positive definite (pivot {d:e} at row {i})"
                )));
            }
            self.vals[idx] = d;
        }
        Ok(())
    }

    /// Solve A x = b in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let n = self.n;
        for i in 0..n {
            let fi = self.first[i];
            let row = &self.vals[self.start[i]..self.start[i] + i - fi];
            let s: f64 = row.iter().zip(&x[fi..i]).map(|(l, v)| l * v).sum();
            x[i] -= s;
        }
        for (i, xi) in x.iter_mut().enumerate().take(n) {
            *xi /= self.vals[self.start[i] + i - self.first[i]];
        }
        for i in (0..n).rev() {
            let fi = self.first[i];
            let xi = x[i];
            let row = &self.vals[self.start[i]..self.start[i] + i - fi];
            for (l, v) in row.iter().zip(&mut x[fi..i]) {
                *v -= l * xi;
            }
        }
    }

    /// Number of stored entries (profile size).
    pub fn profile(&self) -> usize {
        self.vals.len()
    }
}
