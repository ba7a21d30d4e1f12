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

    /// y1 = A x1 and y2 = A x2 in one pass over A (each sum in [`Self::mul_into`]'s
    /// order, so bit for bit its results): the pole gaps and rates read G once.
    pub fn mul2_into(&self, x1: &[f64], x2: &[f64], y1: &mut [f64], y2: &mut [f64]) {
        for (i, (o1, o2)) in y1
            .iter_mut()
            .zip(y2.iter_mut())
            .enumerate()
            .take(self.n_rows)
        {
            let (a, b) = (self.row_ptr[i], self.row_ptr[i + 1]);
            // −0.0: where f64's `sum` starts.
            let (mut s1, mut s2) = (-0.0_f64, -0.0_f64);
            for (&j, &v) in self.cols[a..b].iter().zip(&self.vals[a..b]) {
                s1 += v * x1[j];
                s2 += v * x2[j];
            }
            *o1 = s1;
            *o2 = s2;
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paired_product_is_two_products_bit_for_bit() {
        let m = DMatrix::from_fn(37, 23, |i, j| {
            if (i * 7 + j * 3) % 5 < 2 {
                ((i + 1) as f64 * 0.37 - j as f64 * 1.13).sin() * 1e3
            } else {
                0.0
            }
        });
        let a = Csr::from_dense(&m);
        let x1: Vec<f64> = (0..23).map(|j| (j as f64 * 0.7).cos()).collect();
        let x2: Vec<f64> = (0..23).map(|j| 1e-3 * (j as f64).sqrt() - 0.01).collect();
        let (mut y1, mut y2) = (vec![0.0; 37], vec![0.0; 37]);
        let (mut z1, mut z2) = (vec![f64::NAN; 37], vec![f64::NAN; 37]);
        a.mul_into(&x1, &mut y1);
        a.mul_into(&x2, &mut y2);
        a.mul2_into(&x1, &x2, &mut z1, &mut z2);
        for i in 0..37 {
            assert_eq!(y1[i].to_bits(), z1[i].to_bits());
            assert_eq!(y2[i].to_bits(), z2[i].to_bits());
        }
        // Not a vacuous comparison.
        assert!(y1.iter().chain(&y2).any(|v| *v != 0.0));
    }
}
