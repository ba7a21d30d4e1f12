//! Helpers shared by the integration tests that drive a session.
#![allow(dead_code)]

pub mod beam_vehicle;
pub mod free_decay;

use guideway::session::channel_names::{resolve, PathSeg};
use guideway::session::{OutLine, Session};
use guideway::sim::ChannelDef;
use guideway::train::train::Train;

/// The SML preset's guidance reading as a library spec: the source's PD gains plus a
/// leaky integral (ki = 50 000 V/(m·s), τ = 1 s).
pub fn sml_guidance_system() -> guideway::train::train::MagnetSystemSpec {
    guideway::train::train::MagnetSystemSpec {
        guidance: guideway::train::ControllerSpec::VoltagePidLeaky {
            kp: 4000.0,
            ki: 50000.0,
            kd: 2000.0,
            tau: 1.0,
        },
        ..Default::default()
    }
}

/// A channel definition from a plain name like `car[1].guid_force` (no `at(…)`
/// arguments), resolved against a built train.
pub fn train_channel(t: &Train, name: &str) -> Result<ChannelDef, String> {
    let segs: Vec<PathSeg> = name
        .split('.')
        .map(|p| {
            let (n, index) = match p.find('[') {
                Some(i) => (&p[..i], vec![p[i + 1..p.len() - 1].parse().unwrap()]),
                None => (p, vec![]),
            };
            PathSeg {
                name: n.into(),
                index,
                arg: None,
            }
        })
        .collect();
    resolve(name, &segs, t, None)
}

/// One 10 t single pole crossing a 25 m simply supported user beam under its static
/// force (f1 = 3.55 Hz), probed at midspan: the quick model the sweep tests run.
pub const SINGLE_POLE_BEAM: &str = "\
vehicle P type=single-pole mass=10 t
controller C pd
train T vehicle=P cars=1 speed=40 m/s controller=C
viaduct B spans=1 span=25 m model=simply-supported girder=user mass=10 t/m ei=2e10 N*m^2 zeta=0
solver coupling=moving-force dt=1e-4 s
probe girder[1].mid.uz
";

/// Run a script, panicking with the diagnostic on error; the query results.
pub fn run(s: &mut Session, text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    s.run_script(text, "test.gw", &mut |l| {
        if let OutLine::Result(r) = l {
            lines.push(r.clone())
        }
    })
    .unwrap_or_else(|d| panic!("{d}"));
    lines
}

/// Run a script; every line it prints (results, warnings, notes), or the diagnostic.
pub fn run_all(s: &mut Session, text: &str) -> Result<Vec<String>, guideway::lang::Diagnostic> {
    let mut lines = Vec::new();
    s.run_script(text, "t.gw", &mut |l| match l {
        OutLine::Result(r) | OutLine::Warning(r) | OutLine::Note(r) | OutLine::Info(r) => {
            lines.push(r.clone())
        }
    })?;
    Ok(lines)
}

/// Run a script that must fail; the rendered diagnostic.
pub fn fails(s: &mut Session, text: &str) -> String {
    match s.run_script(text, "test.gw", &mut |_| {}) {
        Ok(()) => panic!("expected an error from {text}"),
        Err(d) => d.to_string(),
    }
}

/// The number of a `name = value unit` line, in the printed unit.
pub fn value(lines: &[String], name: &str) -> f64 {
    let l = lines
        .iter()
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no {name} in {lines:?}"));
    number(l)
}

/// The number of one `name = value unit` line.
pub fn number(line: &str) -> f64 {
    line.split(" = ")
        .nth(1)
        .and_then(|v| v.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no number in '{line}'"))
}

/// One classical Runge–Kutta step of y' = f(t, y); `work` holds four stage vectors and
/// a temporary of the size of y.
pub fn rk4_step(
    f: &dyn Fn(f64, &[f64], &mut [f64]),
    t: f64,
    dt: f64,
    y: &mut [f64],
    work: &mut [Vec<f64>; 5],
) {
    let n = y.len();
    let [k1, k2, k3, k4, tmp] = work;
    f(t, y, k1);
    for j in 0..n {
        tmp[j] = y[j] + 0.5 * dt * k1[j];
    }
    f(t + 0.5 * dt, tmp, k2);
    for j in 0..n {
        tmp[j] = y[j] + 0.5 * dt * k2[j];
    }
    f(t + 0.5 * dt, tmp, k3);
    for j in 0..n {
        tmp[j] = y[j] + dt * k3[j];
    }
    f(t + dt, tmp, k4);
    for j in 0..n {
        y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    }
}
