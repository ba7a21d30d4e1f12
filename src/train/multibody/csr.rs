//! Compressed sparse row matrix for allocation-free products in the time step.

use nalgebra::DMatrix;

#[derive(Debug, Clone, Default)]
pub struct Csr {
    pub n_rows: usize,
    pub row_ptr: Vec<usize>,
    pub cols: Vec<usize>,
    pub vals: Vec<f64>,
}

impl Csr {
    /// The non-zeros of a dense matrix.
    pub fn from_dense(m: &DMatrix<f64>) -> Self {
        let mut out = Csr {
            n_rows: m.nrows(),
            row_ptr: vec![0],
            ..Default::default()
        };
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                let v = m[(i, j)];
                if v != 0.0 {
                    out.cols.push(j);
                    out.vals.push(v);
                }
            }
            out.row_ptr.push(out.cols.len());
        }
        out
    }

    /// y = A x.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n_rows) {
            let (a, b) = (self.row_ptr[i], self.row_ptr[i + 1]);
            *yi = self.cols[a..b]
                .iter()
                .zip(&self.vals[a..b])
                .map(|(&j, &v)| v * x[j])
                .sum();
        }
    }

    /// y += A x.
    pub fn mul_add_into(&self, x: &[f64], y: &mut [f64]) {
        for (i, yi) in y.iter_mut().enumerate().take(self.n_rows) {
            let (a, b) = (self.row_ptr[i], self.row_ptr[i + 1]);
            *yi += self.cols[a..b]
                .iter()
                .zip(&self.vals[a..b])
                .map(|(&j, &v)| v * x[j])
                .sum::<f64>();
        }
    }

    pub fn nnz(&self) -> usize {
        self.vals.len()
    }
}
