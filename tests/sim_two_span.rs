//! The coupled solver on a two-span continuous beam (issue 6 item 4), against an
//! independent solution derived here.
//!
//! Two equal spans L, pinned at x = 0, L, 2L (x from the first support), one
//! Euler–Bernoulli girder continuous over the middle support. Its modes in closed form:
//! - antisymmetric about the middle support (zero moment there): each span is a simply
//!   supported span, φ = sin(nπx/L) over both spans, βL = nπ;
//! - symmetric (zero slope there): each span is pinned–clamped,
//!   φ = sin βx − (sin βL / sinh βL) sinh βx on span 1, mirrored on span 2, with
//!   tan βL = tanh βL (βL = 3.9266, 7.0686, …);
//!   ω = β² √(EI/m) for both families.
//!
//! Checks (tolerances stated at each assertion):
//! - the FE model's first six vertical bending frequencies vs the closed form (0.1 %);
//! - moving-force mode vs the closed-form modal series of a constant force crossing both
//!   spans (piecewise sin/sinh forcing, exact Duhamel solution per mode, 24 modes): max
//!   error over the whole history < 0.5 % of the peak, at both midspans;
//! - a sprung mass and a train of three sprung masses, fully coupled, vs an RK4
//!   integration of the closed-form modes + vehicle masses at a step 10× smaller: max
//!   midspan error over the history < 0.5 % of each span's peak, peak body acceleration
//!   within 1 % (so the peak midspan deflection of each span is within 0.5 % too);
//! - the language's VIADUCT `continuity=continuous`: the second vertical mode is the
//!   pinned–clamped one (f2/f1 within 5 % under the Euler–Bernoulli 1.562, the SML
//!   girder's shear flexibility lowering it), `continuity=simple` two equal spans.
//! (Measured: 0.01–0.02 % on the midspans, 0.1 % on the body; the same runs on two
//! simply supported spans miss by ~58 %, so the checks see the continuity.)

mod common;

use guideway::sim::{Coupling, SimOptions, Simulation};
use guideway::track::StraightAlignment;
use guideway::train::multibody::VehicleSpec;
use guideway::train::train::{MagnetSystemSpec, Train};
use guideway::viaduct::modal::ModeTarget;
use guideway::viaduct::newmark_direct::DirectNewmark;
use guideway::viaduct::spec::{Continuity, GirderSpec};
use guideway::viaduct::stepper::StepOptions;
use guideway::viaduct::{DampingSpec, Viaduct, ViaductSpec};
use std::f64::consts::PI;
use std::sync::Arc;

use common::beam_vehicle::{
    body_az, girder_mid, peak_abs, run_to_end, section, train_length, vehicle, G, L, START,
};
/// Modes of each family in the reference solutions (up to βL ≈ 12.25π).
const MODES_PER_FAMILY: usize = 12;

fn ei_m() -> (f64, f64) {
    let s = section();
    (s.e * s.iy, s.rho * s.area)
}

fn beam() -> Arc<Viaduct> {
    let mut spec = ViaductSpec::simply_supported(2, L, GirderSpec::Section(section()));
    spec.continuity = Continuity::Continuous;
    spec.start = START;
    spec.girder_elements = 24;
    spec.damping = DampingSpec::None;
    let route = StraightAlignment {
        length: 90.0,
        gauge: 2.24,
    };
    Arc::new(Viaduct::build(&spec, &route).unwrap())
}

// ---------------------------------------------------------------- closed-form modes

/// One mode of the two-span beam.
#[derive(Clone, Copy)]
enum Family {
    /// sin(nπx/L) over both spans.
    Antisymmetric,
    /// Pinned–clamped span shape, mirrored.
    Symmetric,
}

#[derive(Clone, Copy)]
struct Mode {
    family: Family,
    beta: f64,
    omega: f64,
    /// Modal mass m ∫₀²ᴸ φ² dx, kg.
    mass: f64,
}

/// sinh(βx)/sinh(βL) without overflow for large βL.
fn sinh_ratio(beta: f64, x: f64) -> f64 {
    (beta * (x - L)).exp() * (1.0 - (-2.0 * beta * x).exp()) / (1.0 - (-2.0 * beta * L).exp())
}

impl Mode {
    /// Shape at x ∈ [0, 2L]; zero outside.
    fn shape(&self, x: f64) -> f64 {
        if !(0.0..=2.0 * L).contains(&x) {
            return 0.0;
        }
        match self.family {
            Family::Antisymmetric => (self.beta * x).sin(),
            Family::Symmetric => {
                let xi = if x <= L { x } else { 2.0 * L - x };
                (self.beta * xi).sin() - (self.beta * L).sin() * sinh_ratio(self.beta, xi)
            }
        }
    }
}

/// Root of tan z = tanh z near (k + 1/4)π (Newton on sin z − tanh z cos z).
fn pinned_clamped_root(k: usize) -> f64 {
    let mut z = (k as f64 + 0.25) * PI;
    for _ in 0..50 {
        let (s, c, t) = (z.sin(), z.cos(), z.tanh());
        let f = s - t * c;
        let df = c - c / z.cosh().powi(2) + t * s;
        let dz = f / df;
        z -= dz;
        if dz.abs() < 1e-14 {
            break;
        }
    }
    z
}

/// Simpson's rule of f over [a, b] with n (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n)
        .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (f(a) + f(b) + inner) * h / 3.0
}

/// The closed-form modes, both families, sorted by frequency.
fn modes(per_family: usize) -> Vec<Mode> {
    let (ei, m) = ei_m();
    let c = (ei / m).sqrt();
    let mut v = Vec::new();
    for k in 1..=per_family {
        let beta = k as f64 * PI / L;
        v.push(Mode {
            family: Family::Antisymmetric,
            beta,
            omega: beta * beta * c,
            mass: m * L,
        });
        let beta = pinned_clamped_root(k) / L;
        let mut mode = Mode {
            family: Family::Symmetric,
            beta,
            omega: beta * beta * c,
            mass: 0.0,
        };
        mode.mass = 2.0 * m * simpson(|x| mode.shape(x).powi(2), 0.0, L, 4000);
        v.push(mode);
    }
    v.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    v
}

#[test]
fn pinned_clamped_roots_solve_tan_equals_tanh() {
    // The tabulated values (Blevins): 3.9266, 7.0686, 10.2102.
    for (k, want) in [(1, 3.926602), (2, 7.068583), (3, 10.210176)] {
        let z = pinned_clamped_root(k);
        assert!((z - want).abs() < 1e-5, "root {k}: {z} vs {want}");
        assert!((z.tan() - z.tanh()).abs() < 1e-9);
    }
}

#[test]
fn fe_frequencies_match_the_closed_form() {
    let v = beam();
    let fe = v.modes(ModeTarget::Count(16)).unwrap();
    // The vertical bending modes: uz dominates the girder's translations and torsion.
    let mut vertical = Vec::new();
    for i in 0..fe.len() {
        let (mut uz, mut other) = (0.0f64, 0.0f64);
        for span in 1..=2 {
            for (_, d) in fe.girder_shape(&v, i, span).unwrap() {
                uz = uz.max(d[2].abs());
                // torsion times the half gauge: the rail's vertical motion from it
                other = other.max(d[0].abs()).max(d[1].abs()).max(d[3].abs() * 1.12);
            }
        }
        if uz > 10.0 * other {
            vertical.push(fe.omega[i]);
        }
    }
    let exact = modes(3);
    assert!(
        vertical.len() >= 6,
        "only {} vertical modes",
        vertical.len()
    );
    for (k, (w, m)) in vertical.iter().zip(&exact).enumerate() {
        assert!(
            (w - m.omega).abs() < 0.001 * m.omega,
            "vertical mode {}: FE {:.4} Hz vs closed form {:.4} Hz",
            k + 1,
            w / (2.0 * PI),
            m.omega / (2.0 * PI)
        );
    }
}

#[test]
fn the_language_builds_a_continuous_viaduct() {
    // continuity=continuous joins the spans: the second vertical mode is the
    // pinned-clamped span's, (3.9266/π)² = 1.562 × the first in Euler–Bernoulli theory
    // (the SML girder's shear flexibility lowers it a few per cent); continuity=simple
    // gives two independent spans, the first frequency twice over.
    let mut s = guideway::session::Session::new();
    let cont = common::run(
        &mut s,
        "viaduct V spans=2 model=simply-supported continuity=continuous\nmodes V count=4",
    );
    let vert: Vec<f64> = cont
        .iter()
        .filter(|l| l.ends_with("(vertical)"))
        .map(|l| common::number(l))
        .collect();
    let ratio = vert[1] / vert[0];
    let eb = (pinned_clamped_root(1) / PI).powi(2);
    assert!(
        ratio < eb && ratio > 0.95 * eb,
        "f2/f1 = {ratio:.4} vs Euler–Bernoulli {eb:.4}"
    );
    let simple = common::run(&mut s, "set V continuity=simple\nmodes V count=2");
    let (f1, f2) = (
        common::value(&simple, "mode[1].freq"),
        common::value(&simple, "mode[2].freq"),
    );
    assert!((f1 - vert[0]).abs() < 1e-4 * f1 && (f2 - f1).abs() < 1e-4 * f1);
}

// ------------------------------------------------------- moving force, closed form

/// A forcing term c·sin(a + bτ) or c·sinh(a + bτ) on one modal oscillator.
#[derive(Clone, Copy)]
struct Term {
    hyperbolic: bool,
    c: f64,
    a: f64,
    b: f64,
}

impl Term {
    /// The particular solution of q'' + ω² q = term, and its rate, at τ.
    fn particular(&self, omega: f64, tau: f64) -> (f64, f64) {
        let z = self.a + self.b * tau;
        if self.hyperbolic {
            let k = self.c / (omega * omega + self.b * self.b);
            (k * z.sinh(), k * self.b * z.cosh())
        } else {
            let k = self.c / (omega * omega - self.b * self.b);
            (k * z.sin(), k * self.b * z.cos())
        }
    }
}

/// Modal coordinate (positive up) of mode `md` under a force P (down) entering the
/// beam at τ = 0 with speed v: exact per piece (span 1, span 2, free vibration).
fn moving_force_modal(md: &Mode, p: f64, v: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        return 0.0;
    }
    let f = -p / md.mass;
    let bv = md.beta * v;
    let r = (md.beta * L).sin() / (md.beta * L).sinh();
    let sin = |c, a, b| Term {
        hyperbolic: false,
        c,
        a,
        b,
    };
    let sinh = |c, a, b| Term {
        hyperbolic: true,
        c,
        a,
        b,
    };
    // φ(vτ) on each span as sums of sin/sinh of linear functions of τ.
    let pieces: [Vec<Term>; 2] = match md.family {
        Family::Antisymmetric => [vec![sin(f, 0.0, bv)], vec![sin(f, 0.0, bv)]],
        Family::Symmetric => {
            let a2 = 2.0 * md.beta * L;
            [
                vec![sin(f, 0.0, bv), sinh(-f * r, 0.0, bv)],
                vec![sin(f, a2, -bv), sinh(-f * r, a2, -bv)],
            ]
        }
    };
    let w = md.omega;
    let (mut q0, mut v0, mut t0) = (0.0, 0.0, 0.0);
    for (k, terms) in pieces.iter().enumerate() {
        let t1 = (k + 1) as f64 * L / v;
        let part = |t: f64| {
            terms.iter().fold((0.0, 0.0), |(a, b), tm| {
                let (x, y) = tm.particular(w, t);
                (a + x, b + y)
            })
        };
        let (p0, pd0) = part(t0);
        let (ca, cb) = (q0 - p0, (v0 - pd0) / w);
        let at = |t: f64| {
            let (pt, pdt) = part(t);
            let s = w * (t - t0);
            (
                pt + ca * s.cos() + cb * s.sin(),
                pdt - ca * w * s.sin() + cb * w * s.cos(),
            )
        };
        if tau <= t1 {
            return at(tau).0;
        }
        (q0, v0) = at(t1);
        t0 = t1;
    }
    let s = w * (tau - t0);
    q0 * s.cos() + v0 / w * s.sin()
}

// ---------------------------------------------------------------- coupled solver

struct Run {
    t: Vec<f64>,
    /// Midspan vertical displacement of span 1 and span 2, m (up).
    mid: [Vec<f64>; 2],
    body_acc: Vec<f64>,
}

fn simulate(v: &VehicleSpec, body_name: &str, speed: f64, dt: f64, coupling: Coupling) -> Run {
    let train = Train::build(v, &MagnetSystemSpec::default()).unwrap();
    let viaduct = beam();
    let stepper = Box::new(DirectNewmark::new(viaduct.clone(), StepOptions::new(dt)).unwrap());
    let opts = SimOptions {
        dt,
        speed,
        s_start: START - 1.0,
        coupling,
        tolerance: 1e-12,
        ..SimOptions::default()
    };
    let channels = vec![
        girder_mid(&train, &viaduct, 1),
        girder_mid(&train, &viaduct, 2),
        body_az(&train, body_name),
    ];
    let sim = Simulation::new(train, Some(stepper), None, opts, channels).unwrap();
    let t_end = (2.0 * L + 1.0 + train_length(v)) / speed + 0.3;
    let g = run_to_end(sim, t_end);
    Run {
        t: g.time.to_vec(),
        mid: [
            g.series["girder[1].mid.uz"].values.to_vec(),
            g.series["girder[2].mid.uz"].values.to_vec(),
        ],
        body_acc: g.series["body.az"].values.to_vec(),
    }
}

/// Max |a − b| over the history, with b sampled at a's times (b on a finer grid).
fn max_error(ta: &[f64], a: &[f64], tb: &[f64], b: &[f64]) -> f64 {
    ta.iter().zip(a).fold(0.0f64, |e, (t, y)| {
        let i = tb.partition_point(|x| *x < *t - 1e-12).min(tb.len() - 1);
        e.max((y - b[i]).abs())
    })
}

#[test]
fn moving_force_mode_follows_the_closed_form_series() {
    let (ms, mu) = (20_000.0, 2_000.0);
    let v = 60.0;
    let run = simulate(
        &vehicle(ms, mu, 1e6, 1e4, 2e9),
        "body",
        v,
        1e-4,
        Coupling::MovingForce,
    );
    let p = (ms + mu) * G;
    let t_in = 1.0 / v; // the force starts 1 m before the first support
    let md = modes(MODES_PER_FAMILY);
    for (span, xm) in [(0, 0.5 * L), (1, 1.5 * L)] {
        let exact: Vec<f64> = run
            .t
            .iter()
            .map(|t| {
                md.iter()
                    .map(|m| moving_force_modal(m, p, v, t - t_in) * m.shape(xm))
                    .sum()
            })
            .collect();
        let scale = peak_abs(&exact);
        let err = max_error(&run.t, &run.mid[span], &run.t, &exact);
        eprintln!(
            "moving force, span {}: max error {:.3} % of the peak {scale:.4e} m",
            span + 1,
            100.0 * err / scale
        );
        assert!(
            err < 0.005 * scale,
            "span {}: max error {err:.3e} m vs peak {scale:.3e} m",
            span + 1
        );
    }
    // The continuity shows: the peak midspan deflection of a span is well below the
    // simply supported span's static P L³/48EI (0.70 of it for a static load on a
    // two-span beam), and above 0.6 of it with the dynamic amplification at 60 m/s.
    let (ei, _) = ei_m();
    let ss = p * L.powi(3) / (48.0 * ei);
    let peak = peak_abs(&run.mid[0]);
    assert!(
        peak < 0.9 * ss && peak > 0.6 * ss,
        "peak {peak:.3e} vs SS {ss:.3e}"
    );
}

/// Reference: closed-form modes + one wheel (unsprung mass on the contact spring) and
/// one body per vehicle, vehicles `d` apart, RK4 at `dt`. Midspan histories of both
/// spans and the first vehicle's body acceleration; motion about the static
/// equilibrium on rigid track, as the coupled solver starts.
fn reference(
    n_veh: usize,
    d: f64,
    p: (f64, f64, f64, f64, f64),
    v: f64,
    t_end: f64,
    dt: f64,
) -> Run {
    let (ms, mu, k, c, kc) = p;
    let md = modes(MODES_PER_FAMILY);
    let n = md.len();
    let t_in = 1.0 / v;
    let delta0 = (ms + mu) * G / kc;
    let size = 2 * n + 4 * n_veh;
    let deriv = |t: f64, y: &[f64], out: &mut [f64]| {
        for i in 0..n {
            out[i] = y[n + i];
            out[n + i] = -md[i].omega.powi(2) * y[i];
        }
        for j in 0..n_veh {
            let x = v * (t - t_in) - j as f64 * d;
            let phi: Vec<f64> = md.iter().map(|m| m.shape(x)).collect();
            let w: f64 = (0..n).map(|i| y[i] * phi[i]).sum();
            let o = 2 * n + 4 * j;
            let (zu, zud, zs, zsd) = (y[o], y[o + 1], y[o + 2], y[o + 3]);
            let fc = kc * (w - zu + delta0); // on the wheel, up
            let fs = k * (zs - zu) + c * (zsd - zud);
            out[o] = zud;
            out[o + 1] = (fc - (ms * G - fs) - mu * G) / mu;
            out[o + 2] = zsd;
            out[o + 3] = -fs / ms;
            for i in 0..n {
                out[n + i] -= fc * phi[i] / md[i].mass;
            }
        }
    };
    let at = |y: &[f64], x: f64| (0..n).map(|i| y[i] * md[i].shape(x)).sum::<f64>();
    let mut y = vec![0.0; size];
    let mut work: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; size]);
    let mut acc = vec![0.0; size];
    let mut out = Run {
        t: Vec::new(),
        mid: [Vec::new(), Vec::new()],
        body_acc: Vec::new(),
    };
    let steps = (t_end / dt).round() as usize;
    for i in 0..=steps {
        let t = i as f64 * dt;
        deriv(t, &y, &mut acc);
        out.t.push(t);
        out.mid[0].push(at(&y, 0.5 * L));
        out.mid[1].push(at(&y, 1.5 * L));
        out.body_acc.push(acc[2 * n + 3]);
        common::rk4_step(&deriv, t, dt, &mut y, &mut work);
    }
    out
}

fn compare_with_reference(run: &Run, reference: &Run, what: &str) {
    for span in 0..2 {
        let scale = peak_abs(&reference.mid[span]);
        let err = max_error(&run.t, &run.mid[span], &reference.t, &reference.mid[span]);
        eprintln!(
            "{what}, span {}: max error {:.3} % of the peak {scale:.4e} m",
            span + 1,
            100.0 * err / scale
        );
        assert!(
            err < 0.005 * scale,
            "{what}, span {}: max midspan error {err:.3e} m vs peak {scale:.3e} m",
            span + 1
        );
    }
    let (pa, pr) = (peak_abs(&run.body_acc), peak_abs(&reference.body_acc));
    eprintln!("{what}: body acceleration peak {pa:.4} vs {pr:.4} m/s^2");
    assert!(
        (pa - pr).abs() < 0.01 * pr,
        "{what}: body acceleration peak {pa:.4} vs reference {pr:.4} m/s^2"
    );
}

#[test]
fn sprung_mass_crossing_matches_the_modal_reference() {
    // A stiff contact (wheel on rail) and a soft suspension, as a rail vehicle.
    let p = (20_000.0, 2_000.0, 2e6, 2e4, 2e9);
    let v = 60.0;
    let run = simulate(
        &vehicle(p.0, p.1, p.2, p.3, p.4),
        "body",
        v,
        5e-5,
        Coupling::Flexible,
    );
    let t_end = *run.t.last().unwrap();
    let r = reference(1, 0.0, p, v, t_end, 5e-6);
    compare_with_reference(&run, &r, "sprung mass");
}

#[test]
fn a_train_of_sprung_masses_matches_the_modal_reference() {
    let p = (20_000.0, 2_000.0, 2e6, 2e4, 2e9);
    let (n_veh, d, v) = (3, 10.0, 50.0);
    let veh = vehicle(p.0, p.1, p.2, p.3, p.4).repeat(n_veh, d);
    let run = simulate(&veh, "v1.body", v, 5e-5, Coupling::Flexible);
    let t_end = *run.t.last().unwrap();
    let r = reference(n_veh, d, p, v, t_end, 5e-6);
    compare_with_reference(&run, &r, "train of 3");
}
