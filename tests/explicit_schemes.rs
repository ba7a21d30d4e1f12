//! The explicit central-difference schemes (the source's ABAQUS/Explicit approach) for
//! the viaduct and the train, against the closed form and the implicit integrators.

use guideway::track::{Side, StraightAlignment};
use guideway::train::presets::sprung_mass;
use guideway::train::train::{MagnetSystemSpec, Train};
use guideway::viaduct::central_difference::CentralDifference;
use guideway::viaduct::newmark_direct::DirectNewmark;
use guideway::viaduct::probe::Probe;
use guideway::viaduct::spec::GirderSpec;
use guideway::viaduct::stepper::{StepOptions, Stepper};
use guideway::viaduct::{BeamSection, DampingSpec, RailLoad, Viaduct, ViaductSpec};
use std::f64::consts::PI;
use std::sync::Arc;

const L: f64 = 24.768;

fn beam() -> Arc<Viaduct> {
    let section = BeamSection {
        shear_factor_y: None,
        shear_factor_z: None,
        rotary_inertia: false,
        ..BeamSection::sml_girder()
    };
    let mut spec = ViaductSpec::simply_supported(1, L, GirderSpec::Section(section));
    spec.girder_elements = 12;
    spec.damping = DampingSpec::None;
    Arc::new(
        Viaduct::build(
            &spec,
            &StraightAlignment {
                length: 30.0,
                gauge: 2.24,
            },
        )
        .unwrap(),
    )
}

/// Midspan deflection (down) under a force P crossing at v, modal closed form.
fn closed_form(p: f64, v: f64, t: f64) -> f64 {
    let s = BeamSection::sml_girder();
    let (ei, m) = (s.e * s.iy, s.rho * s.area);
    (1..=15)
        .map(|n| {
            let nf = n as f64;
            let w = (nf * PI / L).powi(2) * (ei / m).sqrt();
            let big = nf * PI * v / L;
            2.0 * p / (m * L) / (w * w - big * big)
                * ((big * t).sin() - big / w * (w * t).sin())
                * (nf * PI / 2.0).sin()
        })
        .sum()
}

fn crossing(stepper: &mut dyn Stepper, v: &Viaduct, p: f64, speed: f64) -> (Vec<f64>, Vec<f64>) {
    let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
    let (mut t, mut w) = (Vec::new(), Vec::new());
    let dt = stepper.dt();
    let steps = (L / speed / dt).floor() as usize;
    for k in 1..=steps {
        let time = k as f64 * dt;
        let s = speed * time;
        let loads = [Side::Left, Side::Right].map(|side| RailLoad {
            side,
            s,
            fy: 0.0,
            fz: -p / 2.0,
        });
        stepper.trial(&loads).unwrap();
        stepper.commit();
        t.push(time);
        w.push(stepper.probe(&rows).disp[2]);
    }
    (t, w)
}

#[test]
fn explicit_viaduct_follows_the_moving_force_closed_form_and_the_implicit_scheme() {
    let v = beam();
    let (p, speed) = (2e5, 60.0);
    let mut explicit = CentralDifference::new(v.clone(), StepOptions::new(4e-6)).unwrap();
    let (te, we) = crossing(&mut explicit, &v, p, speed);
    let mut implicit = DirectNewmark::new(v.clone(), StepOptions::new(1e-4)).unwrap();
    let (ti, wi) = crossing(&mut implicit, &v, p, speed);
    let peak = te
        .iter()
        .map(|t| closed_form(p, speed, *t))
        .fold(0.0, f64::max);
    let err_e = te
        .iter()
        .zip(&we)
        .map(|(t, w)| (w + closed_form(p, speed, *t)).abs())
        .fold(0.0, f64::max);
    let err_i = ti
        .iter()
        .zip(&wi)
        .map(|(t, w)| (w + closed_form(p, speed, *t)).abs())
        .fold(0.0, f64::max);
    assert!(
        err_e < 0.01 * peak,
        "explicit: {err_e:.3e} vs peak {peak:.3e}"
    );
    assert!(
        err_i < 0.01 * peak,
        "implicit: {err_i:.3e} vs peak {peak:.3e}"
    );
    let (pe, pi) = (
        we.iter().fold(0.0f64, |a, b| a.max(b.abs())),
        wi.iter().fold(0.0f64, |a, b| a.max(b.abs())),
    );
    assert!(
        (pe - pi).abs() < 0.005 * pi,
        "peaks: explicit {pe:.5e}, implicit {pi:.5e}"
    );
}

#[test]
fn explicit_viaduct_refuses_an_unstable_step() {
    let err = CentralDifference::new(beam(), StepOptions::new(1e-3)).unwrap_err();
    assert!(err.to_string().contains("stability limit"), "{err}");
}

/// Free vibration of a sprung mass on its wheel contact (rigid ground): explicit and
/// implicit body motion against the undamped two-mass closed form.
#[test]
fn explicit_train_matches_the_two_mass_natural_motion() {
    let (ms, mu, k, kc) = (20_000.0, 2_000.0, 2e6, 2e8);
    let veh = sprung_mass(ms, mu, k, 0.0, kc);
    let run = |explicit: bool, dt: f64, t_end: f64| -> Vec<f64> {
        let mut tr = Train::build(&veh, &MagnetSystemSpec::default()).unwrap();
        if explicit {
            tr.set_explicit_time_step(dt).unwrap();
        } else {
            tr.set_time_step(dt).unwrap();
        }
        let n = tr.n_dofs();
        let body = tr
            .model
            .dof_index(tr.body("body").unwrap(), guideway::train::multibody::Dof::Z)
            .unwrap();
        let mut u = vec![0.0; n];
        u[body] = 1e-3;
        let np = tr.n_poles();
        let zero = vec![0.0; np];
        tr.set_state(&u, &vec![0.0; n], &zero, &zero).unwrap();
        let (mut gaps, mut rates) = (vec![0.0; np], vec![0.0; np]);
        let mut forces = tr.forces().to_vec();
        let mut out = Vec::new();
        for _ in 0..(t_end / dt).round() as usize {
            tr.begin_step().unwrap();
            for _ in 0..4 {
                tr.solve_bodies(&forces).unwrap();
                forces = tr
                    .evaluate_poles(dt, &zero, &zero, &mut gaps, &mut rates)
                    .unwrap()
                    .to_vec();
            }
            tr.solve_bodies(&forces).unwrap();
            tr.commit_step();
            out.push(tr.state().u[body]);
        }
        out
    };
    let t_end = 0.5;
    let (dte, dti) = (4e-6, 1e-4);
    let e = run(true, dte, t_end);
    let i = run(false, dti, t_end);
    // Closed form: modes of [ms 0; 0 mu] with K = [k −k; −k k + kc].
    let (a, b, c) = (ms * mu, -(ms * (k + kc) + mu * k), k * kc);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let w2 = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
    // Mode shapes (zs, zu) = (1, r): r = 1 − ms w²/k. Initial zs = 1 mm, zu = 0, at rest.
    let r: Vec<f64> = w2.iter().map(|w| 1.0 - ms * w / k).collect();
    let (c1, c2) = {
        let det = r[1] - r[0];
        (1e-3 * r[1] / det, -1e-3 * r[0] / det)
    };
    let exact = |t: f64| c1 * (w2[0].sqrt() * t).cos() + c2 * (w2[1].sqrt() * t).cos();
    let err_e = e
        .iter()
        .enumerate()
        .map(|(k, z)| (z - exact((k + 1) as f64 * dte)).abs())
        .fold(0.0, f64::max);
    let err_i = i
        .iter()
        .enumerate()
        .map(|(k, z)| (z - exact((k + 1) as f64 * dti)).abs())
        .fold(0.0, f64::max);
    assert!(err_e < 2e-5, "explicit error {err_e:.3e} m on 1 mm");
    assert!(err_i < 2e-5, "implicit error {err_i:.3e} m on 1 mm");
}
