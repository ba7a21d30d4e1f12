//! A sparse LDLᵀ factor of K − σM (indefinite for σ inside the spectrum): solves for
//! shift-invert iterations and, from the signs of D, the Sturm count of eigenvalues
//! below σ (Sylvester's law of inertia). The symbolic analysis (AMD ordering, supernodes)
//! is done once per pattern and shared by every shift.

use super::super::error::ViaductError;
use super::super::sparse::SymCsc;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLdltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LdltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMat};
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
    /// costs a page fault per 4 kB on first touch (36 factorisations per SML shell span).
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
    let increasing = |a: &SymCsc| {
        a.n == n
            && (0..n).all(|c| {
                let rows = &a.rows[a.col_ptr[c]..a.col_ptr[c + 1]];
                rows.windows(2).all(|w| w[0] < w[1]) && rows.last().is_none_or(|&r| r < n)
            })
    };
    if !increasing(k) || !increasing(m) {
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
    let pattern: SparseColMat<usize, f64> = a;
    Ok((
        pattern
            .symbolic()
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
}
