//! One-dimensional searches used by the alignment optimiser.

/// Golden-section search for the minimum of a unimodal `f` on [lo, hi]; returns (x, f(x)).
///
/// Stops when the bracket is below `tol` (absolute) or after 200 iterations.
pub(crate) fn golden_min(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (lo, hi);
    let mut x1 = b - r * (b - a);
    let mut x2 = a + r * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..200 {
        if (b - a).abs() <= tol {
            break;
        }
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = f(x2);
        }
    }
    // Also compare the ends: the minimum of a monotone function sits on a bound.
    [(x1, f1), (x2, f2), (lo, f(lo)), (hi, f(hi))]
        .into_iter()
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .unwrap_or((x1, f1))
}

/// Minimum of `f` on [lo, hi] by a scan of `n` points (optionally log-spaced, lo > 0)
/// followed by golden refinement between the neighbours of the best point. Robust to
/// kinks and to functions that are infinite where infeasible.
pub(crate) fn scan_then_golden(
    f: impl Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    n: usize,
    log_spaced: bool,
    tol: f64,
) -> (f64, f64) {
    let n = n.max(3);
    let point = |i: usize| {
        let u = i as f64 / (n - 1) as f64;
        if log_spaced {
            lo * (hi / lo).powf(u)
        } else {
            lo + (hi - lo) * u
        }
    };
    let values: Vec<f64> = (0..n).map(|i| f(point(i))).collect();
    let best = values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .unwrap_or(0);
    let a = point(best.saturating_sub(1));
    let b = point((best + 1).min(n - 1));
    let refined = golden_min(&f, a, b, tol);
    if refined.1 <= values[best] {
        refined
    } else {
        (point(best), values[best])
    }
}

/// Bisection for a root of an increasing or decreasing `f` with a sign change on [lo, hi].
pub(crate) fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, tol: f64) -> Option<f64> {
    let (mut flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if fhi == 0.0 {
        return Some(hi);
    }
    if flo.signum() == fhi.signum() || !flo.is_finite() || !fhi.is_finite() {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let fm = f(mid);
        if fm.signum() == flo.signum() {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
        if (hi - lo).abs() <= tol {
            break;
        }
    }
    Some(0.5 * (lo + hi))
}
