//! Iteration convergence of the coupled solver (issue 6 item 4, issue 20): the default
//! coupling tolerance (1e-4 × h0 = 1 µm, left unset here so that the real default is
//! what is checked) against a much tighter one (1e-8 × h0), a tighter one (1e-5 × h0) and
//! the time-discretisation error (the tight run at half the step), on an SML car crossing
//! two flexible spans with irregularities. Each peak of the default must sit within
//! 0.05 % of the tight run and within a quarter of what halving dt changes it by: the
//! tolerance may not be what decides a result.

mod common;
use common::{run, value};
use guideway::session::Session;

const MODEL: &str = "preset sml\nset T cars=1\nset V spans=2\n\
                     probe girder[1].mid.uz girder[1].mid.az magnet[4].lev.left.gap car[1].az\n";

const NAMES: [&str; 4] = [
    "max abs girder[1].mid.uz",
    "max abs girder[1].mid.az",
    "min magnet[4].lev.left.gap",
    "max abs car[1].az",
];

/// The four peaks with `solver` settings `settings` (dt, duration and tol).
fn peaks(settings: &str) -> [f64; 4] {
    let mut s = Session::new();
    let prints: String = NAMES.iter().map(|n| format!("print {n}\n")).collect();
    let out = run(&mut s, &format!("{MODEL}solver {settings}\nrun\n{prints}"));
    NAMES.map(|n| value(&out, n))
}

fn relative(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn default_tolerance_sits_below_the_time_step_error() {
    let span = "duration=0.45 s";
    let tight = peaks(&format!("dt=2e-4 s {span} tol=1e-8"));
    let default = peaks(&format!("dt=2e-4 s {span}"));
    let tighter = peaks(&format!("dt=2e-4 s {span} tol=1e-5"));
    let half_dt = peaks(&format!("dt=1e-4 s {span} tol=1e-8"));
    assert!(tight.iter().all(|v| v.is_finite() && *v > 0.0), "{tight:?}");
    for k in 0..4 {
        let (d, t) = (
            relative(default[k], tight[k]),
            relative(tighter[k], tight[k]),
        );
        let dt_error = relative(half_dt[k], tight[k]);
        let what = NAMES[k];
        assert!(
            d < 5e-4,
            "{what}: default vs tight {d:e} ({default:?} vs {tight:?})"
        );
        assert!(
            t < 5e-4,
            "{what}: 1e-5 vs tight {t:e} ({tighter:?} vs {tight:?})"
        );
        // 1e-6 of slack: a peak the step barely moves (the deflection, 2e-5) may
        // still differ by a few rounding-level iterations.
        assert!(
            d <= 0.25 * dt_error + 1e-6,
            "{what}: the tolerance's change {d:e} is not well below the step's {dt_error:e}"
        );
    }
}
