//! Dense block products of the Krylov mode solvers (global [`super::modal`] and the
//! span windows of [`super::substructure`]), through faer's gemm on column-major slices.

use nalgebra::DMatrix;

/// aᵀ b for column-major a (n × p) and b (n × q), through faer's gemm.
pub(crate) fn gemm_tn(a: &[f64], b: &[f64], n: usize) -> DMatrix<f64> {
    let (p, q) = (a.len() / n, b.len() / n);
    let mut c = DMatrix::zeros(p, q);
    let ar = faer::MatRef::from_column_major_slice(a, n, p);
    let br = faer::MatRef::from_column_major_slice(b, n, q);
    let cm = faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), p, q);
    faer::linalg::matmul::matmul(
        cm,
        faer::Accum::Replace,
        ar.transpose(),
        br,
        1.0,
        faer::Par::Seq,
    );
    c
}

/// a y for column-major a (n × d) and y (d × q).
pub(crate) fn gemm_nn(a: &[f64], y: &[f64], n: usize, q: usize) -> DMatrix<f64> {
    let d = a.len() / n;
    let mut c = DMatrix::zeros(n, q);
    let ar = faer::MatRef::from_column_major_slice(a, n, d);
    let yr = faer::MatRef::from_column_major_slice(y, d, q);
    let cm = faer::MatMut::from_column_major_slice_mut(c.as_mut_slice(), n, q);
    faer::linalg::matmul::matmul(cm, faer::Accum::Replace, ar, yr, 1.0, faer::Par::Seq);
    c
}

/// w −= a c for column-major w (n × q), a (n × p), c (p × q).
pub(crate) fn gemm_sub(w: &mut [f64], a: &[f64], c: &[f64], n: usize) {
    let p = a.len() / n;
    let q = w.len() / n;
    let ar = faer::MatRef::from_column_major_slice(a, n, p);
    let cr = faer::MatRef::from_column_major_slice(c, p, q);
    let wm = faer::MatMut::from_column_major_slice_mut(w, n, q);
    faer::linalg::matmul::matmul(wm, faer::Accum::Add, ar, cr, -1.0, faer::Par::Seq);
}
