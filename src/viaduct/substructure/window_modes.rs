//! Every mode of a substructure below a cut-off, by spectrum slicing: the interval
//! [0, λ_cut] is cut into windows holding at most `WINDOW` eigenvalues each (Sturm counts
//! from LDLᵀ inertia at the window edges, so the count per window is exact), and each
//! window is solved by a block shift-invert Krylov method shifted to its middle
//! (M-orthonormal basis with full reorthogonalisation, Rayleigh–Ritz on (K, M)) until as
//! many Ritz pairs inside the window have converged (relative residual ≤ 1e-6) as the
//! window holds. Windows are independent, so the basis stays small (≈ 3 × window) however
//! many local deck modes lie below the cut-off — the single-shift solver of
//! [`super::super::modal`] needs a basis of ≈ 2.5 × all modes and stalls on shell spans.

use super::super::block_products::gemm_nn;
use super::super::error::ViaductError;
use super::super::krylov_basis::{start_block, Basis};
use super::super::modal::{dense_modes, Modes, DENSE_LIMIT};
use super::super::sparse::SymCsc;
use super::shifted::{Pencil, ShiftedFactor};
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Most eigenvalues solved per window.
const WINDOW: usize = 40;
/// Krylov block size.
const BLOCK: usize = 8;
/// Accepted relative residual ‖Kx − λMx‖ / ‖Kx‖ (as in [`super::super::modal`]).
const TOLERANCE: f64 = 1e-6;

/// (ω, mass-normalised shape, residual) of the modes found in one window.
type WindowModes = Vec<(f64, Vec<f64>, f64)>;

/// Work counters of one solve (for reports and benchmarks).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveStats {
    pub windows: usize,
    pub factorisations: usize,
    pub krylov_vectors: usize,
}

/// Every mode with frequency ≤ `f_cut` Hz, mass-normalised, sorted.
pub fn modes_below(
    k: &SymCsc,
    m: &SymCsc,
    f_cut: f64,
) -> Result<(Modes, SolveStats), ViaductError> {
    let n = k.n;
    let lam_cut = (2.0 * PI * f_cut).powi(2);
    let mut stats = SolveStats::default();
    if n <= DENSE_LIMIT {
        let all = dense_modes(k, m)?;
        let keep = all
            .omega
            .iter()
            .take_while(|w| **w * **w <= lam_cut)
            .count();
        return Ok((truncate(all, keep), stats));
    }
    let pencil = Pencil::new(k, m)?;
    let count_at = |lam: f64, stats: &mut SolveStats| -> Result<usize, ViaductError> {
        stats.factorisations += 1;
        Ok(pencil.factor(lam)?.below)
    };
    let total = count_at(lam_cut, &mut stats)?;
    // Windows (λa, λb, count): uniform in frequency (the density of plate modes is about
    // uniform there), each split in two while it holds more than 1.5 × WINDOW.
    let first = total.div_ceil(WINDOW).max(1);
    let mut edges = vec![(0.0_f64, 0usize)];
    for i in 1..first {
        let lam = lam_cut * (i as f64 / first as f64).powi(2);
        edges.push((lam, count_at(lam, &mut stats)?));
    }
    edges.push((lam_cut, total));
    let mut todo: Vec<(f64, f64, usize, usize)> = edges
        .windows(2)
        .map(|e| (e[0].0, e[1].0, e[0].1, e[1].1))
        .collect();
    let mut windows = Vec::new();
    while let Some((a, b, na, nb)) = todo.pop() {
        if nb == na {
            continue;
        }
        if 2 * (nb - na) <= 3 * WINDOW {
            windows.push((a, b, nb - na));
            continue;
        }
        let mid = (0.5 * (a.sqrt() + b.sqrt())).powi(2);
        let nm = count_at(mid, &mut stats)?;
        todo.push((mid, b, nm, nb));
        todo.push((a, mid, na, nm));
    }
    windows.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut omega = Vec::with_capacity(total);
    let mut shapes = Vec::with_capacity(total * n);
    let mut residuals = Vec::with_capacity(total);
    // The windows are independent (own shift, own start block): solved in parallel and
    // collected in window order, so the modes do not depend on the thread count.
    let solved: Vec<Result<(WindowModes, SolveStats), ViaductError>> = windows
        .par_iter()
        .map(|&(a, b, count)| {
            let mut st = SolveStats {
                factorisations: 1,
                ..SolveStats::default()
            };
            let sigma = (0.5 * (a.sqrt() + b.sqrt())).powi(2);
            let factor = pencil.factor(sigma)?;
            let found = solve_window(k, m, &factor, (a, b), count, &mut st)?;
            Ok((found, st))
        })
        .collect();
    for r in solved {
        let (found, st) = r?;
        stats.factorisations += st.factorisations;
        stats.krylov_vectors = stats.krylov_vectors.max(st.krylov_vectors);
        for (w, x, r) in found {
            omega.push(w);
            shapes.extend_from_slice(&x);
            residuals.push(r);
        }
    }
    stats.windows = windows.len();
    Ok((
        Modes {
            n,
            omega,
            shapes,
            residuals,
        },
        stats,
    ))
}

fn truncate(all: Modes, keep: usize) -> Modes {
    Modes {
        n: all.n,
        omega: all.omega[..keep].to_vec(),
        shapes: all.shapes[..keep * all.n].to_vec(),
        residuals: all.residuals[..keep].to_vec(),
    }
}

/// The `count` eigenpairs in (a, b]: (ω, mass-normalised shape, residual), sorted.
fn solve_window(
    k: &SymCsc,
    m: &SymCsc,
    factor: &ShiftedFactor,
    (a, b): (f64, f64),
    count: usize,
    stats: &mut SolveStats,
) -> Result<WindowModes, ViaductError> {
    let n = k.n;
    let cap = (6 * count + 16 * BLOCK).max(400).min(n);
    let mut basis = Basis::new(n, cap);
    let mut w = start_block(n, BLOCK, a.to_bits() ^ b.to_bits());
    let mut next_check = (2 * count + BLOCK).min(cap);
    loop {
        basis.append(k, m, &mut w);
        stats.krylov_vectors = stats.krylov_vectors.max(basis.dim);
        // Next block: (K − σM)⁻¹ M × last block.
        let (s, c) = basis.last;
        let mut next = basis.mq.columns(s, c).into_owned();
        factor.solve_many_in_place(next.as_mut_slice(), c);
        let full = basis.dim >= cap || basis.stalled;
        if basis.dim >= next_check || full {
            next_check = basis.dim + BLOCK.max(basis.dim / 5);
            if let Some(found) = basis.ritz_in((a, b), count) {
                return Ok(found);
            }
            if full {
                return Err(ViaductError::EigenNotConverged {
                    requested: count,
                    converged: 0,
                    tolerance: TOLERANCE,
                });
            }
        }
        w = next;
    }
}

impl Basis {
    /// Rayleigh–Ritz: `Some` when exactly `count` converged pairs lie in (a, b].
    fn ritz_in(&self, (a, b): (f64, f64), count: usize) -> Option<Vec<(f64, Vec<f64>, f64)>> {
        let d = self.dim;
        let n = self.q.nrows();
        let kr = self.kr.view((0, 0), (d, d)).into_owned();
        let eig = ((&kr + kr.transpose()) * 0.5).symmetric_eigen();
        let mut inside: Vec<usize> = (0..d)
            .filter(|&i| eig.eigenvalues[i] > a && eig.eigenvalues[i] <= b)
            .collect();
        if inside.len() < count {
            return None;
        }
        inside.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let p = inside.len();
        let y = DMatrix::from_fn(d, p, |r, c| eig.eigenvectors[(r, inside[c])]);
        let kx = gemm_nn(&self.kq.as_slice()[..n * d], y.as_slice(), n, p);
        let mx = gemm_nn(&self.mq.as_slice()[..n * d], y.as_slice(), n, p);
        let good: Vec<(usize, f64, f64)> = inside
            .iter()
            .enumerate()
            .map(|(c, &i)| {
                let l = eig.eigenvalues[i];
                let r = (kx.column(c) - mx.column(c) * l).norm()
                    / kx.column(c).norm().max(f64::MIN_POSITIVE);
                (c, l, r)
            })
            .filter(|g| g.2 <= TOLERANCE)
            .collect();
        if good.len() != count {
            return None;
        }
        let x = gemm_nn(&self.q.as_slice()[..n * d], y.as_slice(), n, p);
        // Q is M-orthonormal and y has unit length: x is mass-normalised.
        Some(
            good.into_iter()
                .map(|(c, l, r)| (l.max(0.0).sqrt(), x.column(c).iter().copied().collect(), r))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::StraightAlignment;
    use crate::viaduct::{Viaduct, ViaductSpec};

    #[test]
    fn sliced_solve_matches_the_dense_eigensolver() {
        // One SML span (beam girder, rail units, bearings, pier): every mode below 1 kHz
        // from the windows against the dense Cholesky reduction of the same pencil.
        let route = StraightAlignment {
            length: 24.768,
            gauge: 2.24,
        };
        let v = Viaduct::build(&ViaductSpec::sml(1), &route).unwrap();
        assert!(v.n_dofs() > DENSE_LIMIT, "the sliced path is exercised");
        let (modes, stats) = modes_below(&v.k, &v.m, 1000.0).unwrap();
        let all = dense_modes(&v.k, &v.m).unwrap();
        let expected = all
            .omega
            .iter()
            .filter(|w| **w <= 2.0 * PI * 1000.0)
            .count();
        assert_eq!(modes.len(), expected, "{stats:?}");
        assert!(stats.windows >= 2, "{stats:?}");
        for (a, b) in modes.omega.iter().zip(&all.omega) {
            assert!((a - b).abs() <= 1e-8 * b, "{a} vs {b}");
        }
        // Mass-normalised and mutually M-orthogonal.
        let n = modes.n;
        let mut mx = vec![0.0; n];
        for i in [0, modes.len() / 2, modes.len() - 1] {
            v.m.mul_vec(modes.shape(i), &mut mx);
            for j in [0, modes.len() / 2, modes.len() - 1] {
                let p: f64 = modes.shape(j).iter().zip(&mx).map(|(a, b)| a * b).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-6, "({i}, {j}): {p}");
            }
        }
    }
}
