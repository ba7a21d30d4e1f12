//! Moving loads on a simply supported beam against Frýba's closed form (validation.md
//! items 1 and 2), modal vs direct integration, and time-step / cut-off convergence.

use guideway::track::{Side, StraightAlignment};
use guideway::viaduct::modal::ModeTarget;
use guideway::viaduct::modal_stepper::{ModalOptions, ModalStepper};
use guideway::viaduct::probe::Probe;
use guideway::viaduct::stepper::{StepOptions, Stepper};
use guideway::viaduct::*;
use std::f64::consts::PI;
use std::sync::Arc;

const L: f64 = 24.768;
const MASS: f64 = 12_600.0;
const EI: f64 = 7.1e10;
const P: f64 = 1.0e5;

/// Euler–Bernoulli version of the SML girder (no shear deformation, no rotary inertia).
fn eb_section() -> BeamSection {
    BeamSection {
        shear_factor_y: None,
        shear_factor_z: None,
        rotary_inertia: false,
        ..BeamSection::sml_girder()
    }
}

fn eb_beam(spans: usize) -> Arc<Viaduct> {
    eb_beam_mesh(spans, 16)
}

fn eb_beam_mesh(spans: usize, elements: usize) -> Arc<Viaduct> {
    let mut spec = ViaductSpec::simply_supported(spans, L, GirderSpec::Section(eb_section()));
    spec.girder_elements = elements;
    spec.damping = DampingSpec::None;
    let route = StraightAlignment {
        length: spans as f64 * L,
        gauge: 2.24,
    };
    Arc::new(Viaduct::build(&spec, &route).unwrap())
}

fn omega1() -> f64 {
    (PI / L).powi(2) * (EI / MASS).sqrt()
}

/// Frýba: midspan deflection (positive down) of an undamped SS beam under a force P
/// entering at t = 0 with speed v, including the free vibration after it leaves.
fn fryba(t: f64, v: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    let w1 = omega1();
    let omega = PI * v / L;
    let alpha = omega / w1;
    let t_exit = L / v;
    let c = 2.0 * P * L.powi(3) / (PI.powi(4) * EI);
    let mut w = 0.0;
    for n in (1..=41).step_by(2) {
        let nf = n as f64;
        let a = c * (nf * PI / 2.0).sin() / nf.powi(4) / (1.0 - alpha * alpha / (nf * nf));
        let wn = nf * nf * w1;
        let f = |t: f64| a * ((nf * omega * t).sin() - alpha / nf * (wn * t).sin());
        let fd =
            |t: f64| a * (nf * omega * (nf * omega * t).cos() - alpha / nf * wn * (wn * t).cos());
        w += if t <= t_exit {
            f(t)
        } else {
            let tau = t - t_exit;
            f(t_exit) * (wn * tau).cos() + fd(t_exit) / wn * (wn * tau).sin()
        };
    }
    w
}

/// A train of `count` forces P spaced `d`, the first entering at t = 0.
fn fryba_train(t: f64, v: f64, d: f64, count: usize) -> f64 {
    (0..count).map(|k| fryba(t - k as f64 * d / v, v)).sum()
}

/// The force pair (P/2 on each rail position, downward) of load `k` at time t, if on the span.
fn loads_at(t: f64, v: f64, d: f64, count: usize, len: f64) -> Vec<RailLoad> {
    let mut out = Vec::new();
    for k in 0..count {
        let s = v * t - k as f64 * d;
        if (0.0..=len).contains(&s) {
            for side in [Side::Left, Side::Right] {
                out.push(RailLoad {
                    side,
                    s,
                    fy: 0.0,
                    fz: -0.5 * P,
                });
            }
        }
    }
    out
}

/// Run a stepper; returns (t, −uz, az) at midspan of span 1.
fn run(
    stepper: &mut dyn Stepper,
    v: &Viaduct,
    speed: f64,
    d: f64,
    count: usize,
    t_end: f64,
) -> Vec<(f64, f64, f64)> {
    let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
    let steps = (t_end / stepper.dt()).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for _ in 0..steps {
        let t1 = stepper.time() + stepper.dt();
        let loads = loads_at(t1, speed, d, count, v.spec.length());
        stepper.trial(&loads).unwrap();
        stepper.commit();
        let st = stepper.probe(&rows);
        out.push((stepper.time(), -st.disp[2], st.acc[2]));
    }
    out
}

fn modal(v: &Arc<Viaduct>, dt: f64, cutoff: f64, correction: bool) -> ModalStepper {
    let opts = ModalOptions {
        step: StepOptions::new(dt),
        cutoff: ModeTarget::Below(cutoff),
        static_correction: correction,
    };
    ModalStepper::new(v.clone(), opts).unwrap()
}

/// Peak |w| of the closed form and the worst FE − closed-form difference.
fn compare(hist: &[(f64, f64, f64)], exact: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let mut peak_fe: f64 = 0.0;
    let mut peak_cf: f64 = 0.0;
    let mut err: f64 = 0.0;
    for &(t, w, _) in hist {
        let e = exact(t);
        peak_fe = peak_fe.max(w.abs());
        peak_cf = peak_cf.max(e.abs());
        err = err.max((w - e).abs());
    }
    (peak_fe, peak_cf, err)
}

#[test]
fn single_moving_force_follows_fryba_history() {
    // FE (modal to 400 Hz + static correction) vs the closed form: the whole midspan history
    // within 1 % of the peak, at a slow and a fast speed.
    let v = eb_beam(1);
    for alpha in [0.15, 0.5] {
        let speed = alpha * 2.0 * (omega1() / (2.0 * PI)) * L;
        let t_end = L / speed + 0.4;
        let mut st = modal(&v, 5e-4, 400.0, true);
        let hist = run(&mut st, &v, speed, 0.0, 1, t_end);
        let (_, peak, err) = compare(&hist, |t| fryba(t, speed));
        eprintln!("hist alpha {alpha} err {err:e} peak {peak:e}");
        assert!(
            err < 0.01 * peak,
            "alpha {alpha}: error {err:e} vs peak {peak:e}"
        );
    }
}

#[test]
fn dynamic_amplification_curve_peaks_near_1_73() {
    // Closed form: DAF(α) max over α in [0.3, 0.95] ≈ 1.73 near α ≈ 0.62 (validation item 1).
    let w_static = P * L.powi(3) / (48.0 * EI);
    let daf_cf = |alpha: f64| {
        let speed = alpha * 2.0 * (omega1() / (2.0 * PI)) * L;
        let t_end = L / speed + 1.2 * 2.0 * PI / omega1();
        let n = 4000;
        (0..=n)
            .map(|i| fryba(t_end * i as f64 / n as f64, speed).abs())
            .fold(0.0, f64::max)
            / w_static
    };
    let (mut best_a, mut best) = (0.0, 0.0);
    for i in 0..=65 {
        let a = 0.3 + 0.01 * i as f64;
        let d = daf_cf(a);
        if d > best {
            best = d;
            best_a = a;
        }
    }
    eprintln!("DAF max {best} at {best_a}");
    assert!((1.70..=1.76).contains(&best), "max DAF {best}");
    assert!((0.55..=0.70).contains(&best_a), "at alpha {best_a}");
    // FE follows the curve within 1 %.
    let v = eb_beam(1);
    for alpha in [0.2, 0.4, 0.62, 0.9] {
        let speed = alpha * 2.0 * (omega1() / (2.0 * PI)) * L;
        let t_end = L / speed + 1.2 * 2.0 * PI / omega1();
        let mut st = modal(&v, 5e-4, 400.0, true);
        let hist = run(&mut st, &v, speed, 0.0, 1, t_end);
        let fe = hist.iter().map(|h| h.1.abs()).fold(0.0, f64::max) / w_static;
        let cf = daf_cf(alpha);
        eprintln!("DAF alpha {alpha} FE {fe} CF {cf}");
        assert!(
            (fe - cf).abs() < 0.01 * cf,
            "alpha {alpha}: FE {fe} vs closed form {cf}"
        );
    }
}

#[test]
fn train_of_loads_resonance_and_cancellation() {
    // 10 equal forces at spacing d and speed v = f1·d (resonance, i = 1). With L/d = 3.096
    // the free vibrations add up; with L/d = 2.5 (= i − ½) each force leaves no free
    // vibration and the resonance is cancelled. FE vs the superposed closed form: 2 %.
    let v = eb_beam(1);
    let f1 = omega1() / (2.0 * PI);
    let count = 10;
    let mut peaks = Vec::new();
    for d in [L / 3.096, L / 2.5] {
        let speed = f1 * d;
        let t_end = (L + (count - 1) as f64 * d) / speed + 0.3;
        let mut st = modal(&v, 5e-4, 400.0, true);
        let hist = run(&mut st, &v, speed, d, count, t_end);
        let (_, peak, err) = compare(&hist, |t| fryba_train(t, speed, d, count));
        eprintln!("train d {d} err {err:e} peak {peak:e}");
        assert!(err < 0.02 * peak, "d = {d}: error {err:e} vs peak {peak:e}");
        // Free vibration left after the train: the last 0.3 s.
        let t_gone = (L + (count - 1) as f64 * d) / speed;
        let residual = hist
            .iter()
            .filter(|h| h.0 > t_gone)
            .map(|h| h.1.abs())
            .fold(0.0, f64::max);
        peaks.push((peak, residual));
    }
    let w_static = P * L.powi(3) / (48.0 * EI);
    eprintln!("train peaks {peaks:?} static {w_static}");
    assert!(
        peaks[0].1 > 1.0 * w_static,
        "resonance builds up: {:?}",
        peaks[0]
    );
    assert!(
        peaks[1].1 < 0.1 * peaks[0].1,
        "cancellation: {:?} vs {:?}",
        peaks[1],
        peaks[0]
    );
}

#[test]
fn time_step_halving_converges() {
    // Peak midspan deflection at α = 0.3 changes by < 0.5 % from dt = 2 ms to 1 ms.
    let v = eb_beam(1);
    let speed = 0.3 * 2.0 * (omega1() / (2.0 * PI)) * L;
    let t_end = L / speed + 0.3;
    let peak = |dt: f64| {
        let mut st = modal(&v, dt, 400.0, true);
        run(&mut st, &v, speed, 0.0, 1, t_end)
            .iter()
            .map(|h| h.1.abs())
            .fold(0.0, f64::max)
    };
    let (a, b, c) = (peak(4e-3), peak(2e-3), peak(1e-3));
    eprintln!("dt peaks {a} {b} {c}");
    assert!((b - c).abs() < 0.005 * c, "{a} {b} {c}");
    assert!((b - c).abs() <= (a - b).abs() + 1e-12, "{a} {b} {c}");
}

#[test]
fn mesh_refinement_converges() {
    // Peak midspan deflection at α = 0.3 with 4, 8, 16 girder elements: the change from 8
    // to 16 is below 0.2 % and smaller than from 4 to 8.
    let speed = 0.3 * 2.0 * (omega1() / (2.0 * PI)) * L;
    let t_end = L / speed + 0.3;
    let peak = |n: usize| {
        let v = eb_beam_mesh(1, n);
        let mut st = modal(&v, 1e-3, 400.0, true);
        run(&mut st, &v, speed, 0.0, 1, t_end)
            .iter()
            .map(|h| h.1.abs())
            .fold(0.0, f64::max)
    };
    let (a, b, c) = (peak(4), peak(8), peak(16));
    assert!((b - c).abs() < 0.002 * c, "{a} {b} {c}");
    assert!((b - c).abs() <= (a - b).abs() + 1e-12, "{a} {b} {c}");
}
