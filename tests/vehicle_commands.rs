//! `bodies`, `eigen` and `step-response` through the session: model counts of the SML
//! vehicle, the single-pole closed loop of validation item 4, stability warnings, and
//! the nonlinear gap step response against the linear slow pole.

use guideway::session::{Fail, OutLine, Session};
mod common;
use common::value;

/// Results and warnings of a script.
fn run(s: &mut Session, text: &str) -> (Vec<String>, Vec<String>) {
    let (mut lines, mut warnings) = (Vec::new(), Vec::new());
    s.run_script(text, "test.gw", &mut |l| match l {
        OutLine::Result(r) => lines.push(r.clone()),
        OutLine::Warning(w) => warnings.push(w.clone()),
        OutLine::Info(_) | OutLine::Note(_) => {}
    })
    .unwrap_or_else(|d| panic!("{d}"));
    (lines, warnings)
}

/// Eigenvalues (re, im ≥ 0) of the `eig[i] = re [±im j] 1/s, …` lines.
fn eigenvalues(lines: &[String]) -> Vec<(f64, f64)> {
    lines
        .iter()
        .filter(|l| l.starts_with("eig["))
        .map(|l| {
            let w: Vec<&str> = l.split(" = ").nth(1).unwrap().split(' ').collect();
            let re = w[0].parse().unwrap();
            let im = match w[1].strip_prefix('±') {
                Some(x) => x.trim_end_matches('j').parse().unwrap(),
                None => 0.0,
            };
            (re, im)
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn sml_vehicle_has_109_dofs_and_its_documented_poles() {
    let mut s = Session::new();
    for cars in [1.0, 2.0] {
        let (lines, _) = run(
            &mut s,
            &format!("vehicle sml type=sml\ntrain T vehicle=sml cars={cars}\nbodies T"),
        );
        // src/train/sml.rs: 45 vehicle DOFs + 64 magnet DOFs per vehicle; 192 levitation
        // poles per vehicle. Guidance: per side the magnets sit between the 8 c C-frames,
        // with a half magnet at each end of the train: 16 c - 2 full and 4 half magnets.
        // The default spreads 12 poles over a full magnet and 6 over a half one:
        // 12 (16 c - 2) + 6 * 4 = 192 c.
        assert_eq!(value(&lines, "dofs"), 109.0 * cars);
        assert_eq!(value(&lines, "lev_poles"), 192.0 * cars);
        assert_eq!(value(&lines, "guid_poles"), 192.0 * cars);
        assert_eq!(value(&lines, "poles"), 384.0 * cars);
        // The source's 3 equivalent poles: 3 per full magnet, 2 per half one,
        // 3 (16 c - 2) + 2 * 4 = 48 c + 2.
        let (lumped, _) = run(
            &mut s,
            &format!(
                "vehicle sml type=sml guidance_poles=3\ntrain T vehicle=sml cars={cars}\nbodies T"
            ),
        );
        assert_eq!(value(&lumped, "guid_poles"), 48.0 * cars + 2.0);
        assert_eq!(value(&lumped, "poles"), 240.0 * cars + 2.0);
        // The per-body lines add up to the totals.
        let body_lines: Vec<&String> = lines.iter().filter(|l| l.contains(".mass = ")).collect();
        assert_eq!(body_lines.len() as f64, value(&lines, "bodies"));
        let own_dofs: usize = body_lines
            .iter()
            .map(|l| {
                let d = l.split("dofs ").nth(1).unwrap().trim_end_matches(')');
                if d == "none" {
                    0
                } else {
                    d.split(' ').count()
                }
            })
            .sum();
        assert_eq!(own_dofs as f64, value(&lines, "dofs"));
        // Mass per vehicle from table B1: m_c + 4 m_b + 16 (m_t + m_s + m_g).
        let per_car = 39000.0 + 4.0 * 1320.0 + 16.0 * (80.0 + 603.0 + 387.0);
        assert!(rel(value(&lines, "mass"), per_car * cars) < 1e-9);
    }
}

#[test]
fn single_pole_eigenvalues_are_those_of_validation_item_4() {
    let mut s = Session::new();
    let (lines, warnings) = run(&mut s, "controller pd kp=4000 V/m kd=2000 V*s/m\neigen pd");
    assert!(warnings.is_empty(), "{warnings:?}");
    let lam = eigenvalues(&lines);
    assert_eq!(lam.len(), 2, "{lines:?}");
    let real = lam.iter().find(|l| l.1 == 0.0).unwrap();
    let osc = lam.iter().find(|l| l.1 > 0.0).unwrap();
    // validation.md item 4: −1.13 and −2.17 ± 110.6j 1/s, within 2 %.
    assert!(rel(real.0, -1.13) < 0.02, "{real:?}");
    assert!(
        rel(osc.0, -2.17) < 0.02 && rel(osc.1, 110.6) < 0.02,
        "{osc:?}"
    );
    // Independently: roots of m L0 s³ + m R0 s² + ki kd s + (ki kp − kh R0) with the
    // controller's constants (K0, h0, i0, R0 defaults), F0 = K0 (i0/h0)², m = F0/g.
    let (k0, h0, i0, r0, kp, kd) = (9.161e-4, 0.010, 17.51, 1.0, 4000.0, 2000.0);
    let f0 = k0 * (i0 / h0) * (i0 / h0);
    let (m, l0, ki, kh) = (f0 / 9.81, 2.0 * k0 / h0, 2.0 * f0 / i0, 2.0 * f0 / h0);
    let c = [m * l0, m * r0, ki * kd, ki * kp - kh * r0];
    for &(re, im) in [*real, *osc].iter() {
        let s = nalgebra::Complex::new(re, im);
        let p = ((s * c[0] + c[1]) * s + c[2]) * s + c[3];
        let n = s.norm();
        let scale = c[0] * n.powi(3) + c[1] * n * n + c[2] * n + c[3];
        // The printed values carry 6 significant digits.
        assert!(
            p.norm() < 1e-4 * scale,
            "residual {} at {s}",
            p.norm() / scale
        );
    }
    assert!(value(&lines, "max_real_part") < 0.0);
}

#[test]
fn unstable_controllers_are_warned_about() {
    let mut s = Session::new();
    for def in [
        "controller bad kp=-4000 V/m kd=-2000 V*s/m",
        "controller bad r0=0.001 ohm",
    ] {
        let (lines, warnings) = run(&mut s, &format!("{def}\neigen bad"));
        let worst = eigenvalues(&lines)
            .iter()
            .map(|l| l.0)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst > 0.0, "{def}: {lines:?}");
        assert!(value(&lines, "max_real_part") > 0.0);
        assert!(
            warnings.len() == 1 && warnings[0].contains("unstable"),
            "{def}: {warnings:?}"
        );
    }
}

#[test]
fn gap_step_response_settles_at_h0_at_the_slow_pole_rate() {
    let dir = std::env::temp_dir().join(format!("gw-step-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("step.svg");
    let mut s = Session::new();
    let (lines, warnings) = run(
        &mut s,
        &format!(
            "controller pd\nstep-response pd step=1 mm duration=5 s to \"{}\"\neigen pd",
            file.display()
        ),
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let (h0, step) = (0.010, 0.001);
    assert!((value(&lines, "gap.initial") - (h0 + step)).abs() < 1e-9);
    // Stable and back at h0: within 2 % of the step after 5 s (slow pole −1.13 1/s).
    let last = value(&lines, "gap.final");
    assert!((last - h0).abs() < 0.02 * step, "final gap {last}");
    assert!(value(&lines, "settling_time") < 5.0);
    // The recorded channel: late in the response the oscillatory pair (−2.17 1/s) has
    // died out and the gap error decays at the real pole of the linearisation.
    let ch = s.state.channels.get("step.gap").expect("step.gap recorded");
    let at = |t: f64| {
        let k = ch.group.time.partition_point(|x| *x < t - 1e-9);
        ch.series.values[k] - h0
    };
    let (e3, e45) = (at(3.0), at(4.5));
    let rate = (e45 / e3).ln() / 1.5;
    let slow = eigenvalues(&lines).iter().find(|l| l.1 == 0.0).unwrap().0;
    assert!(rel(rate, slow) < 0.01, "decay {rate} vs pole {slow}");
    let (mx, _) = run(&mut s, "print max step.gap");
    assert!((value(&mx, "max step.gap") - value(&lines, "gap.max")).abs() < 1e-12);
    assert!(std::fs::read_to_string(&file).unwrap().contains("<svg"));
}

#[test]
fn bad_input_is_an_error_with_a_location_and_changes_nothing() {
    let mut s = Session::new();
    let mut out = Vec::new();
    for (bad, needle) in [("bodies", "no train"), ("eigen", "no train")] {
        match s.execute(bad, &mut out) {
            Err(Fail::Cmd(e)) => assert!(e.message.contains(needle), "'{bad}': {e:?}"),
            other => panic!("'{bad}': {other:?}"),
        }
    }
    run(&mut s, "controller pd\nviaduct V spans=1\ntrain T cars=1");
    let before = s.state.clone();
    for (bad, needle) in [
        ("bodies pd", "not a train"),
        ("bodies T T", "unexpected"),
        ("eigen V", "not a train or controller"),
        ("eigen pd count=0", "count"),
        ("eigen pd speed=3 m/s", "unknown option"),
        ("step-response V", "not a controller"),
        ("step-response pd step=0 mm", "non-zero"),
        ("step-response pd step=-10 mm", "inside"),
        ("step-response pd step=1", "step"),
        ("step-response pd duration=0 s", "positive"),
        ("step-response pd dt=1e-9 s duration=100 s", "too many"),
    ] {
        out.clear();
        match s.execute(bad, &mut out) {
            Err(Fail::Cmd(e)) => {
                assert!(e.message.contains(needle), "'{bad}': {e:?}");
                assert!(e.span.is_some(), "'{bad}' has no location");
            }
            other => panic!("'{bad}' should fail, got {other:?}"),
        }
        assert_eq!(s.state, before, "'{bad}' changed the session");
    }
    // A dry run validates but records nothing and writes nothing.
    let file = std::env::temp_dir().join(format!("gw-step-dry-{}.svg", std::process::id()));
    s.dry_run = true;
    let (lines, _) = run(
        &mut s,
        &format!("step-response pd to \"{}\"\neigen T", file.display()),
    );
    assert!(lines.is_empty() && !file.exists());
    assert!(s.state.channels.get("step.gap").is_none());
}

#[test]
fn current_controlled_pole_is_the_second_order_closed_form() {
    // Ideal current source i = i0 + kp e + kd ė: the linearised pole is
    // m s² + ki kd s + (ki kp − kh) = 0 (no coil dynamics), F0 = K0 (i0/h0)², m = F0/g.
    let (k0, h0, i0, kp, kd): (f64, f64, f64, f64, f64) = (9.161e-4, 0.010, 17.51, 3000.0, 50.0);
    let f0 = k0 * (i0 / h0) * (i0 / h0);
    let (m, ki, kh) = (f0 / 9.81, 2.0 * f0 / i0, 2.0 * f0 / h0);
    let wn = ((ki * kp - kh) / m).sqrt();
    let zeta = ki * kd / (2.0 * m * wn);
    assert!(zeta > 0.0 && zeta < 1.0);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let file = std::env::temp_dir().join(format!("gw-step-current-{}.svg", std::process::id()));
    let mut s = Session::new();
    let (lines, warnings) = run(
        &mut s,
        &format!(
            "controller C type=pd-current kp=3000 A/m kd=50 A*s/m\neigen C\n\
             step-response C step=0.05 mm duration=1 s dt=0.1 ms to \"{}\"",
            file.display()
        ),
    );
    assert!(warnings.is_empty(), "{warnings:?}");
    let lam = eigenvalues(&lines);
    assert_eq!(lam.len(), 1, "{lines:?}");
    assert!(
        rel(lam[0].0, -zeta * wn) < 1e-4 && rel(lam[0].1, wd) < 1e-4,
        "{lam:?}"
    );
    // Released from an offset x0 at rest: x = x0 e^{−ζωn t}(cos ωd t + ζ/√(1−ζ²) sin ωd t),
    // whose first swing past h0 is x0 exp(−ζπ/√(1−ζ²)). The nonlinearity is ~ step/h0.
    let expected = 100.0 * (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let overshoot = value(&lines, "overshoot");
    assert!(
        rel(overshoot, expected) < 0.03,
        "overshoot {overshoot} % vs {expected} %"
    );
}

#[test]
fn rigid_magnet_control_is_reachable_and_is_the_physics_mode() {
    use guideway::train::control::{ControlMode, ControllerSpec};
    use guideway::train::modes::stability;
    use guideway::train::presets::{car_with_four_magnets, FourMagnetCar};
    use guideway::train::train::{MagnetSystemSpec, Train};
    let session_max = |mode: &str| {
        let mut s = Session::new();
        let (lines, _) = run(
            &mut s,
            &format!(
                "vehicle F type=four-magnet\ncontroller C mode={mode}\n\
                 train T vehicle=F cars=1 controller=C\neigen T list=all"
            ),
        );
        value(&lines, "max_real_part")
    };
    let physics_max = |mode| {
        let sys = MagnetSystemSpec {
            levitation: ControllerSpec::sml(),
            guidance: ControllerSpec::sml(),
            mode,
            ..Default::default()
        };
        let t = Train::build(&car_with_four_magnets(&FourMagnetCar::default()), &sys).unwrap();
        stability(&t).unwrap().max_real_part
    };
    let rigid = session_max("rigid-magnet");
    let expected = physics_max(ControlMode::RigidMagnet);
    // The session's controller keys give P0 = K0 (i0/h0)^2, 0.035 % off the physics
    // default's printed P0: the eigenvalues agree to well within 1 %.
    assert!(rel(rigid, expected) < 1e-2, "{rigid} vs {expected}");
    assert!(rigid < 0.0, "rigid-magnet control is stable: {rigid}");
    // It is a different law from per-magnet control (whose magnet pitch is free).
    let per_magnet = session_max("per-magnet");
    assert!(rel(per_magnet, rigid) > 1e-3, "{per_magnet} vs {rigid}");
}
