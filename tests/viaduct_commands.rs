//! `modes`: natural frequencies of a viaduct through the session, against the closed
//! forms of a simply supported span, plus the plot, dry-run and error behaviour.

use guideway::session::{Fail, Session};
use guideway::viaduct::BeamSection;
use std::f64::consts::PI;
mod common;
use common::run;

/// (frequency Hz, kind) of every `mode[i].freq = f Hz (kind)` line, in order.
fn modes(lines: &[String]) -> Vec<(f64, String)> {
    lines
        .iter()
        .filter(|l| l.starts_with("mode["))
        .map(|l| {
            let rest = l.split(" = ").nth(1).unwrap();
            let mut w = rest.split(' ');
            let f: f64 = w.next().unwrap().parse().unwrap();
            assert_eq!(w.next(), Some("Hz"), "{l}");
            let kind = w.next().unwrap().trim_matches(|c| c == '(' || c == ')');
            (f, kind.to_string())
        })
        .collect()
}

fn of_kind(m: &[(f64, String)], kind: &str) -> Vec<f64> {
    m.iter()
        .filter(|(_, k)| k == kind)
        .map(|(f, _)| *f)
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Timoshenko pinned-pinned beam, mode n (lower branch): with w = W sin kx, φ = Φ cos kx,
/// (ρAω² − κGAk²)(ρIω² − EIk² − κGA) = (κGAk)², k = nπ/L.
fn timoshenko(sec: &BeamSection, i: f64, kappa: f64, l: f64, n: f64) -> f64 {
    let (ra, ri) = (sec.rho * sec.area, sec.rho * i);
    let kga = kappa * sec.g * sec.area;
    let ei = sec.e * i;
    let k = n * PI / l;
    let a = ra * ri;
    let b = -(ra * (ei * k * k + kga) + kga * k * k * ri);
    let c = kga * k * k * (ei * k * k + kga) - (kga * k).powi(2);
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * PI)
}

#[test]
fn simply_supported_span_matches_the_beam_closed_forms() {
    let mut s = Session::new();
    let lines = run(
        &mut s,
        "viaduct V spans=1 model=simply-supported girder=sml\nmodes V count=6",
    );
    let m = modes(&lines);
    assert_eq!(m.len(), 6, "{lines:?}");
    let sec = BeamSection::sml_girder();
    let l = 24.768;
    let vertical = of_kind(&m, "vertical");
    let f1 = vertical[0];
    // SML: f1 ≈ 6.0 Hz (physics.md §3), within 2 %.
    assert!(rel(f1, 6.0) < 0.02, "f1 = {f1}");
    // Euler–Bernoulli f1 = (π / 2L²) sqrt(EI/m) = 6.078 Hz. The model girder has shear
    // flexibility (κ = 0.5) and rotary inertia, which lower f1 by 1.7 %: so f1 is below
    // the EB value and within 2 % of it, and within 0.5 % of the Timoshenko closed form.
    let eb = PI / (2.0 * l * l) * (sec.e * sec.iy / (sec.rho * sec.area)).sqrt();
    assert!(f1 < eb && rel(f1, eb) < 0.02, "f1 = {f1}, EB = {eb}");
    let kz = sec.shear_factor_z.unwrap();
    let t1 = timoshenko(&sec, sec.iy, kz, l, 1.0);
    assert!(rel(f1, t1) < 0.005, "f1 = {f1}, Timoshenko = {t1}");
    // Second vertical bending mode.
    let t2 = timoshenko(&sec, sec.iy, kz, l, 2.0);
    assert!(
        rel(vertical[1], t2) < 0.005,
        "f2 = {}, Timoshenko = {t2}",
        vertical[1]
    );
    // First lateral bending (Iz, κ_y).
    let fl = of_kind(&m, "lateral")[0];
    let tl = timoshenko(&sec, sec.iz, sec.shear_factor_y.unwrap(), l, 1.0);
    assert!(rel(fl, tl) < 0.005, "lateral {fl}, Timoshenko {tl}");
    // Torsion, both ends held: f = (1/2L) sqrt(GJ / (ρ Ip)), Ip = Iy + Iz.
    let ft = of_kind(&m, "torsion")[0];
    let tt = (sec.g * sec.j / (sec.rho * (sec.iy + sec.iz))).sqrt() / (2.0 * l);
    assert!(rel(ft, tt) < 0.005, "torsion {ft}, closed form {tt}");
    // Axial, pinned at one end and on a roller at the other: f = (1/4L) sqrt(E/ρ).
    let fx = of_kind(&m, "longitudinal")[0];
    let tx = (sec.e / sec.rho).sqrt() / (4.0 * l);
    assert!(rel(fx, tx) < 0.005, "longitudinal {fx}, closed form {tx}");
    // Sorted ascending.
    assert!(m.windows(2).all(|w| w[0].0 <= w[1].0));
}

#[test]
fn below_lists_every_mode_under_the_cut_off() {
    let mut s = Session::new();
    run(&mut s, "preset sml");
    let below = modes(&run(&mut s, "modes below=7 Hz"));
    assert!(!below.is_empty());
    assert!(below.iter().all(|(f, _)| *f < 7.0), "{below:?}");
    // One mode more by count: the same frequencies, and the extra one is above the cut-off.
    let counted = modes(&run(&mut s, &format!("modes count={}", below.len() + 1)));
    for ((a, _), (b, _)) in below.iter().zip(&counted) {
        assert!(rel(*a, *b) < 1e-6, "{a} vs {b}");
    }
    assert!(counted.last().unwrap().0 >= 7.0, "{counted:?}");
    // Five simply supported SML spans on elastic bearings and piers: vertical bending
    // near (slightly under) the single-span 6 Hz.
    let v = of_kind(&below, "vertical");
    assert!(
        !v.is_empty() && v.iter().all(|f| *f > 5.0 && *f < 6.1),
        "{below:?}"
    );
}

#[test]
fn plot_writes_the_mode_shape_and_dry_run_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("gw-modes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("mode_1.svg");
    let mut s = Session::new();
    run(&mut s, "viaduct V spans=2 model=simply-supported");
    s.dry_run = true;
    let cmd = format!("modes V count=3 plot=1 to \"{}\"", file.display());
    let lines = run(&mut s, &cmd);
    assert!(lines.is_empty() && !file.exists(), "dry run: {lines:?}");
    s.dry_run = false;
    let lines = run(&mut s, &cmd);
    assert_eq!(modes(&lines).len(), 3);
    let svg = std::fs::read_to_string(&file).unwrap();
    assert!(svg.contains("<svg") && svg.contains("mode 1"));
}

#[test]
fn bad_input_is_an_error_with_a_location_and_changes_nothing() {
    let mut s = Session::new();
    let mut out = Vec::new();
    match s.execute("modes", &mut out) {
        Err(Fail::Cmd(e)) => assert!(e.message.contains("no viaduct"), "{e:?}"),
        other => panic!("{other:?}"),
    }
    run(
        &mut s,
        "viaduct V spans=1 model=simply-supported\ncontroller pd",
    );
    let before = s.state.clone();
    for (bad, needle) in [
        ("modes W", "no object named 'W'"),
        ("modes pd", "not a viaduct"),
        ("modes V count=0", "count"),
        ("modes V count=3 below=10 Hz", "not both"),
        ("modes V below=-1 Hz", "positive"),
        ("modes V below=10", "below"),
        ("modes V count=3 plot=4", "plot=4"),
        ("modes V colour=red", "unknown option"),
        ("modes V V", "unexpected"),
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
    // Without the plot, 'to' has nothing to write; a route shorter than the viaduct fails.
    for bad in ["modes V to \"x.svg\"", "route R straight 10 m\nmodes V"] {
        let r = s.run_script(bad, "t.gw", &mut |_| {});
        assert!(r.is_err(), "'{bad}' should fail");
    }
}

/// `method=modal` on a viaduct with thousands of modes below its cut-off is refused at
/// once, by `check` and by `run`, from a Sturm count (the mode solve itself would run for
/// hours), with the count and the way out; a viaduct with few modes below its cut-off
/// runs.
#[test]
fn a_modal_run_beyond_its_mode_budget_is_refused_before_the_solve() {
    let text = "preset sml-transition\nset V method=modal\nrun for 3e-4 s\n";
    // `check` (a dry run) refuses it as `run` does: the count needs only the viaduct.
    let mut s = Session::new();
    s.dry_run = true;
    let e = s
        .run_script(text, "test.gw", &mut |_| {})
        .expect_err("check: thousands of modes below 1000 Hz on 17 SML spans");
    assert!(e.to_string().contains("method=modal would need"), "{e}");
    let mut s = Session::new();
    let e = s
        .run_script(text, "test.gw", &mut |_| {})
        .expect_err("thousands of modes below 1000 Hz on 17 SML spans");
    let msg = e.to_string();
    assert!(
        msg.contains("method=modal would need") && msg.contains("method=direct"),
        "{msg}"
    );
    // The number quoted is the Sturm count: 17 spans hold far more than the budget.
    let n: usize = msg
        .split("would need ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|w| w.parse().ok())
        .expect("a mode count in the message");
    assert!(n > 1500, "{msg}");
    let mut s = Session::new();
    let small = "preset sml\nset V method=modal cutoff=30 Hz\nrun for 4e-4 s\n";
    let r = s.run_script(small, "t.gw", &mut |_| {});
    assert!(r.is_ok(), "{r:?}");
}

/// A modal run's mode solve (minutes on 5 SML spans) stops on Ctrl-C with a message that
/// says so, and the session takes the next command.
#[test]
fn a_modal_runs_mode_solve_stops_when_cancelled() {
    let mut s = Session::new();
    run(&mut s, "preset sml\nset V method=modal");
    let cancel = s.cancel.clone();
    let stopper = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(1500));
        cancel.cancel();
    });
    let r = s.run_script("run for 2e-4 s", "test.gw", &mut |_| {});
    stopper.join().unwrap();
    let e = r.expect_err("cancelled during the mode solve");
    assert!(e.to_string().contains("cancelled"), "{e}");
    run(&mut s, "set V method=direct\nrun for 2e-4 s");
}
