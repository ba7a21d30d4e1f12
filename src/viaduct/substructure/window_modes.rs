//! Every mode of a substructure below a cut-off, by spectrum slicing: the interval
//! [0, λ_cut] is cut into windows holding at most 1.5 × `WINDOW` eigenvalues each (Sturm
//! counts from LDLᵀ inertia at the window edges, so the count per window is exact), and
//! each window is solved by a block shift-invert Krylov method shifted to its middle
//! (M-orthonormal basis with full reorthogonalisation, Rayleigh–Ritz on (K, M)) until as
//! many Ritz pairs inside the window have converged (relative residual ≤ 1e-6) as the
//! window holds. Windows are independent, so the basis stays small (≈ 3–4 × window)
//! however many local deck modes lie below the cut-off — the single-shift solver of
//! [`super::super::modal`] needs a basis of ≈ 2.5 × all modes and stalls on shell spans.

use super::super::block_products::gemm_nn;
use super::super::error::ViaductError;
use super::super::krylov_basis::{mul_block, start_block, Basis};
use super::super::modal::{dense_modes, Modes, DENSE_LIMIT};
use super::super::sparse::SymCsc;
use super::shifted::{Pencil, ShiftedFactor};
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::f64::consts::PI;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Most eigenvalues solved per window (before the split at 1.5 ×). Each window costs two
/// factorisations and a basis of about 60 vectors beyond what its own modes need, so a
/// wide window is cheaper per mode until the basis grows large enough for the
/// orthogonalisation (quadratic in its size) to dominate: 60 needs 3.7 k Krylov vectors for
/// the 914 modes of the SML shell span, 40 needed 5.0 k, 80 3.4 k but at a higher cost.
const WINDOW: usize = 60;
/// Krylov block size.
const BLOCK: usize = 8;
/// Ritz pairs per residual product in a convergence check.
const CHECK_CHUNK: usize = 8;
/// Accepted relative residual ‖Kx − λMx‖ / ‖Kx‖ (as in [`super::super::modal`]).
const TOLERANCE: f64 = 1e-6;

/// (ω, mass-normalised shape, residual) of the modes found in one window.
type WindowModes = Vec<(f64, Vec<f64>, f64)>;

/// One window's modes and work counters.
type WindowResult = Result<(WindowModes, SolveStats), ViaductError>;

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
    // Sturm counts at several shifts: independent factorisations, done in parallel and
    // collected in shift order.
    let counts_at = |lams: &[f64], stats: &mut SolveStats| -> Result<Vec<usize>, ViaductError> {
        stats.factorisations += lams.len();
        lams.par_iter()
            .map(|&lam| Ok(pencil.factor(lam)?.below))
            .collect()
    };
    let total = counts_at(&[lam_cut], &mut stats)?[0];
    // Windows (λa, λb, count): uniform in frequency (the density of plate modes is about
    // uniform there), each split in two while it holds more than 1.5 × WINDOW.
    let first = total.div_ceil(WINDOW).max(1);
    let lams: Vec<f64> = (1..first)
        .map(|i| lam_cut * (i as f64 / first as f64).powi(2))
        .collect();
    let mut edges = vec![(0.0_f64, 0usize)];
    edges.extend(lams.iter().copied().zip(counts_at(&lams, &mut stats)?));
    edges.push((lam_cut, total));
    let mut todo: Vec<(f64, f64, usize, usize)> = edges
        .windows(2)
        .map(|e| (e[0].0, e[1].0, e[0].1, e[1].1))
        .collect();
    // Split in rounds, every window of a round at once (the same windows as splitting one
    // at a time).
    let mut windows = Vec::new();
    while !todo.is_empty() {
        let mut split = Vec::new();
        for (a, b, na, nb) in todo.drain(..) {
            if nb == na {
                continue;
            }
            if 2 * (nb - na) <= 3 * WINDOW {
                windows.push((a, b, nb - na));
            } else {
                split.push((a, b, na, nb));
            }
        }
        let mids: Vec<f64> = split
            .iter()
            .map(|&(a, b, _, _)| (0.5 * (a.sqrt() + b.sqrt())).powi(2))
            .collect();
        let counts = counts_at(&mids, &mut stats)?;
        for ((&(a, b, na, nb), &mid), nm) in split.iter().zip(&mids).zip(counts) {
            todo.push((a, mid, na, nm));
            todo.push((mid, b, nm, nb));
        }
    }
    windows.sort_by(|x, y| x.0.total_cmp(&y.0));
    // Neighbours that hold at most WINDOW together are solved as one (the sparse low
    // end of a shell span: 11, 5 and 4 modes below 190 Hz): a window's fixed cost, its
    // own factorisation and the vectors it spends near its edges, is paid once. The
    // counts stay exact: the merged window's count is the sum of its parts'.
    let mut merged: Vec<(f64, f64, usize)> = Vec::with_capacity(windows.len());
    for w in windows {
        match merged.last_mut() {
            Some(last) if last.2 + w.2 <= WINDOW => {
                last.1 = w.1;
                last.2 += w.2;
            }
            _ => merged.push(w),
        }
    }
    let windows = merged;
    let mut omega = Vec::with_capacity(total);
    let mut shapes = Vec::with_capacity(total * n);
    let mut residuals = Vec::with_capacity(total);
    // The windows are independent (own shift, own start block): solved in parallel and
    // collected in window order, so the modes do not depend on the thread count. Each
    // worker takes the next window in order of decreasing mode count (their cost grows
    // with it, 4 to 89 modes on the SML shell span), so the last windows to finish are
    // small ones and no core idles long at the end (with the list split in halves, the
    // largest windows came last and finished on one core alone).
    let mut by_cost: Vec<usize> = (0..windows.len()).collect();
    by_cost.sort_by_key(|&i| std::cmp::Reverse(windows[i].2));
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<WindowResult>>> =
        windows.iter().map(|_| Mutex::new(None)).collect();
    (0..rayon::current_num_threads().min(windows.len()))
        .into_par_iter()
        .for_each(|_| {
            // One basis storage per worker, reused window after window.
            let mut storage: Option<Basis> = None;
            while let Some(&i) = by_cost.get(next.fetch_add(1, Ordering::Relaxed)) {
                let (a, b, count) = windows[i];
                let mut solve = || {
                    let mut st = SolveStats {
                        factorisations: 1,
                        ..SolveStats::default()
                    };
                    let sigma = (0.5 * (a.sqrt() + b.sqrt())).powi(2);
                    let factor = pencil.factor(sigma)?;
                    let cap = (6 * count + 16 * BLOCK).max(400).min(n);
                    let mut basis = match storage.take() {
                        Some(old) => old.reused(cap),
                        None => Basis::without_k_images(n, cap),
                    };
                    let found = solve_window(k, m, &factor, &mut basis, (a, b), count, &mut st);
                    storage = Some(basis);
                    Ok((found?, st))
                };
                *slots[i].lock().unwrap_or_else(|e| e.into_inner()) = Some(solve());
            }
        });
    let solved = slots.into_iter().map(|s| {
        s.into_inner()
            .unwrap_or_else(|e| e.into_inner())
            .expect("every window is taken by a worker")
    });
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

/// The `count` eigenpairs in (a, b]: (ω, mass-normalised shape, residual), sorted, in
/// `basis` (empty, of at most `cap` vectors).
fn solve_window(
    k: &SymCsc,
    m: &SymCsc,
    factor: &ShiftedFactor,
    basis: &mut Basis,
    (a, b): (f64, f64),
    count: usize,
    stats: &mut SolveStats,
) -> Result<WindowModes, ViaductError> {
    let n = k.n;
    let cap = basis.limit();
    let mut w = start_block(n, BLOCK, a.to_bits() ^ b.to_bits());
    // The first check at 3 × count: on the SML shell span the windows converged at 2.7
    // to 4.5 × their count, and each check that fails costs about half a block (the
    // projected eigenproblem and one chunk of residuals); starting at 2 × count spent 86
    // failed checks there, at 3 × count 36 (for 32 more vectors in all).
    let mut next_check = (3 * count + BLOCK).min(cap);
    loop {
        basis.append(k, m, &mut w);
        stats.krylov_vectors = stats.krylov_vectors.max(basis.dim);
        // Next block: (K − σM)⁻¹ M × last block.
        let (s, c) = basis.last;
        let mut next = DMatrix::from_column_slice(n, c, &basis.mq.as_slice()[s * n..(s + c) * n]);
        factor.solve_many_in_place(next.as_mut_slice(), c);
        let full = basis.dim >= cap || basis.stalled;
        if basis.dim >= next_check || full {
            // A check costs far less than the vectors a late one wastes (the early
            // exit of `ritz_in`): check after every tenth more.
            next_check = basis.dim + BLOCK.max(basis.dim / 10);
            if let Some(found) = basis.ritz_in(k, m, (a, b), count) {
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
    fn ritz_in(
        &self,
        k: &SymCsc,
        m: &SymCsc,
        (a, b): (f64, f64),
        count: usize,
    ) -> Option<WindowModes> {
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
        // Residuals in chunks, the pairs farthest from the window's middle (the last to
        // converge) first: the check gives up as soon as more pairs failed than the window
        // can spare, so a check that fails costs a few columns, not all of them. Each
        // chunk's Ritz vectors x = Q y are formed first and K, M applied to them sparse:
        // one pass over Q instead of two over K Q and M Q, and x is the mode shape kept.
        let mid = 0.5 * (a + b);
        let lam = |c: usize| eig.eigenvalues[inside[c]];
        let mut order: Vec<usize> = (0..p).collect();
        order.sort_by(|&i, &j| {
            (lam(j) - mid)
                .abs()
                .total_cmp(&(lam(i) - mid).abs())
                .then(i.cmp(&j))
        });
        let spare = p - count;
        let mut failed = 0;
        let mut found: Vec<Option<(f64, Vec<f64>, f64)>> = vec![None; p];
        for chunk in order.chunks(CHECK_CHUNK) {
            let yc = DMatrix::from_fn(d, chunk.len(), |r, c| {
                eig.eigenvectors[(r, inside[chunk[c]])]
            });
            let x = gemm_nn(&self.q.as_slice()[..n * d], yc.as_slice(), n, chunk.len());
            let mut kx = DMatrix::zeros(n, chunk.len());
            let mut mx = DMatrix::zeros(n, chunk.len());
            mul_block(k, &x, &mut kx);
            mul_block(m, &x, &mut mx);
            for (c, &col) in chunk.iter().enumerate() {
                let r = (kx.column(c) - mx.column(c) * lam(col)).norm()
                    / kx.column(c).norm().max(f64::MIN_POSITIVE);
                if r > TOLERANCE {
                    failed += 1;
                } else {
                    // Q is M-orthonormal and y has unit length: x is mass-normalised.
                    let shape = x.as_slice()[c * n..(c + 1) * n].to_vec();
                    found[col] = Some((lam(col).max(0.0).sqrt(), shape, r));
                }
            }
            if failed > spare {
                return None;
            }
        }
        let good: WindowModes = found.into_iter().flatten().collect();
        (good.len() == count).then_some(good)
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
