//! Modal analysis: SML span frequency and mesh convergence, two-span continuous beam vs
//! the analytical frequencies, Krylov solver vs dense reduction, residuals.

use guideway::track::StraightAlignment;
use guideway::viaduct::modal::{dense_modes, ModeTarget};
use guideway::viaduct::probe::Probe;
use guideway::viaduct::*;
use std::f64::consts::PI;

const L: f64 = 24.768;

fn route(spans: usize) -> StraightAlignment {
    StraightAlignment {
        length: spans as f64 * L,
        gauge: 2.24,
    }
}

fn eb(section: BeamSection) -> BeamSection {
    BeamSection {
        shear_factor_y: None,
        shear_factor_z: None,
        rotary_inertia: false,
        ..section
    }
}

/// Whether the girder motion of a mode is mostly vertical (uz carries > 90 % of Σu², and
/// the axis moves at all — a torsion mode leaves it still).
fn is_vertical(v: &Viaduct, x: &[f64]) -> bool {
    let (mut vert, mut all) = (0.0, 0.0);
    for nodes in &v.girder_nodes {
        for &(_, n) in nodes {
            let u: Vec<f64> = (0..3).map(|d| v.dofs.node_value(x, n, d)).collect();
            vert += u[2] * u[2];
            all += u.iter().map(|a| a * a).sum::<f64>();
        }
    }
    vert > 0.9 * all && all > 1e-9
}

/// Index of the first mode dominated by vertical motion at midspan of span 1.
fn first_vertical(v: &Viaduct, modes: &modal::Modes) -> usize {
    let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
    (0..modes.len())
        .find(|&i| {
            let d = rows.eval(modes.shape(i));
            d[2].abs() > 3.0 * d[1].abs().max(d[0].abs()) && d[2].abs() > 1e-4
        })
        .expect("a vertical mode")
}

#[test]
fn euler_bernoulli_span_matches_the_closed_form() {
    // f_n = (n² π / 2L²) √(EI/m): the first three vertical modes within 0.1 %.
    let sec = eb(BeamSection::sml_girder());
    let mut spec = ViaductSpec::simply_supported(
        1,
        L,
        GirderSpec::Section(BeamSection {
            iz: 100.0 * sec.iy,
            j: 100.0 * sec.iy,
            ..sec
        }),
    );
    spec.girder_elements = 16;
    let v = Viaduct::build(&spec, &route(1)).unwrap();
    let modes = v.modes(ModeTarget::Count(8)).unwrap();
    let vertical: Vec<usize> = (0..modes.len())
        .filter(|&i| is_vertical(&v, modes.shape(i)))
        .collect();
    let base = PI / (2.0 * L * L) * (sec.e * sec.iy / sec.mass_per_length()).sqrt();
    for (i, n) in [1.0, 2.0, 3.0].iter().enumerate() {
        let exact = n * n * base;
        let f = modes.frequency(vertical[i]);
        assert!(
            (f - exact).abs() < 1e-3 * exact,
            "mode {}: {f} vs {exact}",
            i + 1
        );
    }
}

#[test]
fn sml_girder_is_six_hertz_and_converged_with_the_mesh() {
    // Simply supported SML girder (Timoshenko, rotary inertia): f1 ≈ 6.0 Hz (±1.5 %), and the
    // change from 16 to 32 elements is below 0.05 % with monotone convergence.
    let f1 = |n: usize| {
        let mut spec = ViaductSpec::simply_supported(1, L, GirderSpec::Sml);
        spec.girder_elements = n;
        let v = Viaduct::build(&spec, &route(1)).unwrap();
        let modes = v.modes(ModeTarget::Count(4)).unwrap();
        modes.frequency(first_vertical(&v, &modes))
    };
    let f: Vec<f64> = [4, 8, 16, 32].iter().map(|&n| f1(n)).collect();
    assert!((f[3] - 6.0).abs() < 0.09, "f1 = {}", f[3]);
    assert!((f[2] - f[3]).abs() < 5e-4 * f[3], "{f:?}");
    for w in f.windows(3) {
        assert!((w[1] - w[2]).abs() <= (w[0] - w[1]).abs() + 1e-9, "{f:?}");
    }
}

#[test]
fn full_sml_span_first_vertical_bending() {
    // Rails on brackets, elastic bearings, piers: the first vertical bending mode is
    // 5.7–6.1 Hz (the rails add ≈ 3 % mass; measured 5.88 Hz) and mesh-converged (0.3 %).
    let f = |n: usize| {
        let mut spec = ViaductSpec::sml(1);
        spec.girder_elements = n;
        let v = Viaduct::build(&spec, &route(1)).unwrap();
        let modes = v.modes(ModeTarget::Count(8)).unwrap();
        modes.frequency(first_vertical(&v, &modes))
    };
    let (a, b) = (f(8), f(32));
    assert!((5.7..6.1).contains(&b), "f1 = {b}");
    assert!((a - b).abs() < 3e-3 * b, "{a} vs {b}");
}

#[test]
fn two_span_continuous_beam() {
    // First mode = simply supported span frequency (antisymmetric); second from the
    // clamped–pinned condition tan βL = tanh βL, βL = 3.92660: within 0.3 %.
    let sec = eb(BeamSection::sml_girder());
    let sec = BeamSection {
        iz: 100.0 * sec.iy,
        j: 100.0 * sec.iy,
        ..sec
    };
    let mut spec = ViaductSpec::simply_supported(2, L, GirderSpec::Section(sec));
    spec.continuity = Continuity::Continuous;
    let v = Viaduct::build(&spec, &route(2)).unwrap();
    let modes = v.modes(ModeTarget::Count(2)).unwrap();
    let c = (sec.e * sec.iy / sec.mass_per_length()).sqrt() / (2.0 * PI * L * L);
    // Solve tan x = tanh x near 3.9266 by Newton.
    let mut x: f64 = 3.9;
    for _ in 0..50 {
        let g = x.tan() - x.tanh();
        let dg = 1.0 / x.cos().powi(2) - 1.0 / x.cosh().powi(2);
        x -= g / dg;
    }
    assert!((x - 3.9266).abs() < 1e-4);
    let f1 = PI * PI * c;
    let f2 = x * x * c;
    assert!(
        (modes.frequency(0) - f1).abs() < 3e-3 * f1,
        "{} vs {f1}",
        modes.frequency(0)
    );
    assert!(
        (modes.frequency(1) - f2).abs() < 3e-3 * f2,
        "{} vs {f2}",
        modes.frequency(1)
    );
}

#[test]
fn krylov_matches_dense_and_residuals_are_small() {
    // A 6-span SML model without rail beams (n > dense limit, clusters of 6 span modes): the block Krylov modes equal the dense
    // reduction's lowest 30 to 1e-8 relative — every mode found, none skipped (the dense
    // solution is the complete spectrum, so this is the Sturm-count check) — and every
    // residual ‖Kx − λMx‖/‖Kx‖ < 1e-6, xᵀMx = 1.
    let mut spec = ViaductSpec::sml(6);
    spec.rails = RailSpec::None;
    let v = Viaduct::build(&spec, &route(6)).unwrap();
    assert!(v.n_dofs() > modal::DENSE_LIMIT);
    let kry = v.modes(ModeTarget::Count(30)).unwrap();
    let dense = dense_modes(&v.k, &v.m).unwrap();
    for i in 0..30 {
        let (a, b) = (kry.omega[i], dense.omega[i]);
        assert!((a - b).abs() < 1e-8 * b, "mode {i}: {a} vs {b}");
        assert!(kry.residuals[i] < 1e-6);
        let phi = kry.shape(i);
        assert!((v.m.quad(phi, phi) - 1.0).abs() < 1e-8);
    }
    // The Sturm count (negative pivots of LDLᵀ of K − λM) equals the dense count at shifts
    // placed between modes.
    for i in [0, 5, 17, 29] {
        let lam = 0.5 * (dense.omega[i].powi(2) + dense.omega[i + 1].powi(2));
        assert_eq!(sturm::eigenvalues_below(&v.k, &v.m, lam).unwrap(), i + 1);
    }
    // Cut-off by frequency returns exactly the modes below it.
    let below = v.modes(ModeTarget::Below(40.0)).unwrap();
    let count = dense
        .omega
        .iter()
        .filter(|w| **w <= 2.0 * PI * 40.0)
        .count();
    assert_eq!(below.len(), count);
}

#[test]
fn mode_shape_sampling_along_girder_and_rail() {
    // The first vertical mode of a simply supported EB span sampled along the girder is
    // sin(πx/L) (to 1 % of the peak); the rail sample at the same s follows the girder.
    let sec = eb(BeamSection::sml_girder());
    let sec = BeamSection {
        iz: 100.0 * sec.iy,
        j: 100.0 * sec.iy,
        ..sec
    };
    let spec = ViaductSpec::simply_supported(1, L, GirderSpec::Section(sec));
    let v = Viaduct::build(&spec, &route(1)).unwrap();
    let modes = v.modes(ModeTarget::Count(1)).unwrap();
    let g = modes.girder_shape(&v, 0, 1).unwrap();
    let peak = g
        .iter()
        .map(|p| p.1[2])
        .fold(0.0_f64, |m, x| if x.abs() > m.abs() { x } else { m });
    for (s, d) in &g {
        let exact = peak * (PI * s / L).sin();
        assert!((d[2] - exact).abs() < 0.01 * peak.abs(), "s = {s}");
    }
    let s: Vec<f64> = g.iter().map(|p| p.0).collect();
    let rail = modes.rail_shape(&v, 0, guideway::track::Side::Left, &s);
    for ((_, d), r) in g.iter().zip(&rail) {
        assert!((d[2] - r[1]).abs() < 1e-9 * peak.abs());
    }
    assert!(modes.girder_shape(&v, 0, 2).is_err());
}
