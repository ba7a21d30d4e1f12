//! Sturm (inertia) count: the number of eigenvalues of (K, M) below a shift λ equals the
//! number of negative pivots of an LDLᵀ factorisation of K − λM (Sylvester's law of
//! inertia). Used to prove that the Krylov solver skipped no mode below its highest one.

use super::error::ViaductError;
use super::sparse::SymCsc;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::simplicial;
use faer::sparse::{SparseColMat, Triplet};

/// Number of eigenvalues λᵢ < `lambda` of K x = λ M x.
pub fn eigenvalues_below(k: &SymCsc, m: &SymCsc, lambda: f64) -> Result<usize, ViaductError> {
    let a = SymCsc::combine(&[(k, 1.0), (m, -lambda)]);
    let n = a.n;
    let nnz = a.vals.len();
    let fail = |_| ViaductError::InvalidStep("the Sturm count factorisation failed".into());
    let full: Vec<Triplet<usize, usize, f64>> = (0..n)
        .flat_map(|c| (a.col_ptr[c]..a.col_ptr[c + 1]).map(move |p| (c, p)))
        .map(|(c, p)| Triplet::new(a.rows[p], c, a.vals[p]))
        .collect();
    let pattern = SparseColMat::try_new_from_triplets(n, n, &full)
        .map_err(|_| ViaductError::InvalidStep("sparse pattern".into()))?;
    let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
    let mut buf = MemBuffer::new(amd::order_scratch::<usize>(n, nnz));
    amd::order(
        &mut perm,
        &mut perm_inv,
        pattern.symbolic(),
        amd::Control::default(),
        MemStack::new(&mut buf),
    )
    .map_err(fail)?;
    // Upper triangle of P A Pᵀ.
    let upper: Vec<Triplet<usize, usize, f64>> = full
        .iter()
        .map(|t| (perm_inv[t.row], perm_inv[t.col], t.val))
        .filter(|(r, c, _)| r <= c)
        .map(|(r, c, v)| Triplet::new(r, c, v))
        .collect();
    let b = SparseColMat::try_new_from_triplets(n, n, &upper)
        .map_err(|_| ViaductError::InvalidStep("sparse pattern".into()))?;
    let mut etree = vec![0isize; n];
    let mut counts = vec![0usize; n];
    let mut buf = MemBuffer::new(simplicial::prefactorize_symbolic_cholesky_scratch::<usize>(
        n, nnz,
    ));
    let tree = simplicial::prefactorize_symbolic_cholesky(
        &mut etree,
        &mut counts,
        b.symbolic(),
        MemStack::new(&mut buf),
    );
    let mut buf =
        MemBuffer::new(simplicial::factorize_simplicial_symbolic_cholesky_scratch::<usize>(n));
    let symbolic = simplicial::factorize_simplicial_symbolic_cholesky(
        b.symbolic(),
        tree,
        &counts,
        MemStack::new(&mut buf),
    )
    .map_err(fail)?;
    let mut values = vec![0.0; symbolic.len_val()];
    let mut buf = MemBuffer::new(simplicial::factorize_simplicial_numeric_ldlt_scratch::<
        usize,
        f64,
    >(n));
    simplicial::factorize_simplicial_numeric_ldlt(
        &mut values,
        b.as_ref(),
        Default::default(),
        &symbolic,
        MemStack::new(&mut buf),
    )
    .map_err(|_| {
        ViaductError::InvalidStep(
            "zero pivot in the Sturm count: the shift is an eigenvalue".into(),
        )
    })?;
    let (col_ptr, row_idx) = (symbolic.col_ptr(), symbolic.row_idx());
    let mut negative = 0;
    for j in 0..n {
        for p in col_ptr[j]..col_ptr[j + 1] {
            if row_idx[p] == j && values[p] < 0.0 {
                negative += 1;
            }
        }
    }
    Ok(negative)
}
