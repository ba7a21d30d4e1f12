//! Iteration convergence of the coupled solver (issue 6 item 4): the default coupling
//! tolerance (1e-5 × h0 = 0.1 µm) against a much tighter one (1e-8 × h0) and a looser one
//! (1e-4 × h0) on an SML car crossing two flexible spans with irregularities. The peaks
//! must agree within 0.05 % (default) and 0.5 % (loose): the tolerance sits well below
//! the time-discretisation error (≈ 1 % when halving dt, tests/sim_validation.rs).

mod common;
use common::{run, value};
use guideway::session::Session;

const MODEL: &str = "preset sml\nset T cars=1\nset V spans=2\n\
                     solver dt=2e-4 s duration=0.45 s\n\
                     probe girder[1].mid.uz girder[1].mid.az magnet[4].lev.left.gap car[1].az\n";

fn peaks(tol: &str) -> [f64; 4] {
    let mut s = Session::new();
    let out = run(
        &mut s,
        &format!(
            "{MODEL}set solver tol={tol}\nrun\nprint max abs girder[1].mid.uz\n\
             print max abs girder[1].mid.az\nprint min magnet[4].lev.left.gap\n\
             print max abs car[1].az"
        ),
    );
    [
        value(&out, "max abs girder[1].mid.uz"),
        value(&out, "max abs girder[1].mid.az"),
        value(&out, "min magnet[4].lev.left.gap"),
        value(&out, "max abs car[1].az"),
    ]
}

fn worst_relative(a: [f64; 4], b: [f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn default_tolerance_matches_a_tight_one() {
    let tight = peaks("1e-8");
    let default = peaks("1e-5");
    let loose = peaks("1e-4");
    assert!(tight.iter().all(|v| v.is_finite() && *v > 0.0), "{tight:?}");
    let d = worst_relative(default, tight);
    let l = worst_relative(loose, tight);
    assert!(
        d < 5e-4,
        "default vs tight: {d:e} ({default:?} vs {tight:?})"
    );
    assert!(l < 5e-3, "loose vs tight: {l:e} ({loose:?} vs {tight:?})");
}
