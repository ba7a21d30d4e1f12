//! The shell deck through the language: `girder=shell`, the `deck[n].*` channels and
//! the per-span `check deck-acceleration`, against the equivalent beam of the same box
//! section, the closed-form static deflection and `print max abs`.

mod common;
use common::value;
use guideway::session::{OutLine, Session};
use guideway::viaduct::shell::BoxSection;

fn run(s: &mut Session, text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    s.run_script(text, "test.gw", &mut |l| {
        if let OutLine::Result(r) = l {
            lines.push(r.clone())
        }
    })
    .unwrap_or_else(|d| panic!("{d}"));
    lines
}

/// The SI value of the line `NAME = v unit`.

/// Lines of the per-span check: (span, peak m/s², passes).
fn spans(lines: &[String]) -> Vec<(usize, f64, bool)> {
    lines
        .iter()
        .filter(|l| l.starts_with("span["))
        .map(|l| {
            let n = l[5..l.find(']').unwrap()].parse().unwrap();
            let peak = l
                .split("peak = ")
                .nth(1)
                .unwrap()
                .split(' ')
                .next()
                .unwrap();
            (n, peak.parse().unwrap(), l.ends_with("pass"))
        })
        .collect()
}

const SETUP: &str = "preset sml\nset T cars=1\nsolver dt=2e-4 s duration=0.7 s\n";

/// The equivalent beam of BoxSection::sml() as a user girder.
fn beam_girder() -> String {
    let b = BoxSection::sml().equivalent_beam();
    format!(
        "set V spans=2 girder=user area={} m^2 iy={} m^4 iz={} m^4 j={} m^4\n",
        b.area, b.iy, b.iz, b.j
    )
}

#[test]
fn shell_deck_channels_against_beam_closed_form_and_per_span_check() {
    let mut s = Session::new();
    let shell = run(
        &mut s,
        &format!(
            "{SETUP}set V spans=2 girder=shell mesh=coarse\n\
             probe deck[1].mid.uz deck[1].at(12.384 m).uz deck[1].mid.az deck[2].mid.az deck[1].bracket.az girder[1].mid.uz\n\
             run\n\
             print max abs deck[1].mid.uz\nprint max abs deck[1].at(12.384 m).uz\nprint max abs girder[1].mid.uz\n\
             print max abs deck[1].mid.az\nprint max abs deck[2].mid.az\nprint max abs deck[1].bracket.az\n\
             check deck-acceleration V limit=3.5 m/s^2 cutoff=1e6 Hz\n"
        ),
    );
    let deck_uz = value(&shell, "max abs deck[1].mid.uz");
    // deck[1].at(L/2) is the same top-slab point as deck[1].mid.
    assert_eq!(deck_uz, value(&shell, "max abs deck[1].at(12.384 m).uz"));
    // Top and bottom slab at midspan move together within 1 % (no section squash).
    let bottom_uz = value(&shell, "max abs girder[1].mid.uz");
    assert!(
        (deck_uz - bottom_uz).abs() < 0.01 * bottom_uz,
        "{deck_uz} vs {bottom_uz}"
    );

    // Closed form: one car (192 P0 over 24.768 m, a full span) on the box's EI; the
    // peak at 430 km/h lies between the static value and a dynamic factor of 1.3.
    let b = BoxSection::sml().equivalent_beam();
    let (l, q): (f64, f64) = (24.768, 192.0 * 2809.7 / 24.768);
    let w_static = 5.0 * q * l.powi(4) / (384.0 * b.e * b.iy);
    assert!(
        deck_uz > w_static && deck_uz < 1.3 * w_static,
        "deck {deck_uz} m vs static closed form {w_static} m"
    );

    // Per span, unfiltered (cut-off above Nyquist): the peak is print max abs.
    let unfiltered = spans(&shell);
    assert_eq!(unfiltered.len(), 2, "one line per span: {shell:?}");
    for (n, peak, _) in &unfiltered {
        let m = value(&shell, &format!("max abs deck[{n}].mid.az"));
        assert!((peak - m).abs() < 1e-9 * m, "span {n}: {peak} vs {m}");
    }
    // A limit between the two spans' peaks passes the lower one and fails the other.
    let (p1, p2) = (unfiltered[0].1, unfiltered[1].1);
    let limit = (p1 * p2).sqrt();
    let lines = run(
        &mut s,
        &format!("check deck-acceleration limit={limit} m/s^2 cutoff=1e6 Hz\ncheck deck-acceleration V\n"),
    );
    let split = spans(&lines);
    assert_eq!(split.len(), 4);
    assert_eq!(split[0].2, p1 < limit);
    assert_eq!(split[1].2, p2 < limit);
    assert_ne!(split[0].2, split[1].2);
    // At 30 Hz the filtered peaks are below the unfiltered ones (the 463 Hz line is gone).
    for k in 0..2 {
        assert!(split[2 + k].1 < unfiltered[k].1, "{lines:?}");
    }
    let bracket = value(&shell, "max abs deck[1].bracket.az");

    // The same girder as a beam: same load, same EI and mass → same midspan peak (2 %).
    let beam = run(
        &mut s,
        &format!(
            "{}probe clear\nprobe girder[1].mid.uz girder[1].mid.az\nrun\n\
             print max abs girder[1].mid.uz\nprint max abs girder[1].mid.az\n",
            beam_girder()
        ),
    );
    let beam_uz = value(&beam, "max abs girder[1].mid.uz");
    assert!(
        (deck_uz - beam_uz).abs() < 0.02 * beam_uz,
        "shell {deck_uz} vs beam {beam_uz}"
    );
    // The deck next to a bracket adds the local plate response: above the beam's.
    let beam_az = value(&beam, "max abs girder[1].mid.az");
    assert!(bracket > beam_az, "bracket {bracket} vs beam {beam_az}");
}

#[test]
fn beam_girder_rejects_deck_channels() {
    let mut s = Session::new();
    let text = format!("{SETUP}set V spans=2\nprobe deck[1].mid.az\nrun\n");
    let e = s
        .run_script(&text, "test.gw", &mut |_| {})
        .expect_err("a beam girder has no deck");
    assert!(
        e.to_string().contains("deck channels need girder=shell"),
        "{e}"
    );
}

#[test]
fn shell_refuses_the_modal_stepper_by_name() {
    let mut s = Session::new();
    let text = format!(
        "{SETUP}set V spans=1 girder=shell mesh=coarse method=modal\nprobe deck[1].mid.az\nrun\n"
    );
    let e = s
        .run_script(&text, "test.gw", &mut |_| {})
        .expect_err("modal on a shell");
    assert!(e.to_string().contains("method=direct"), "{e}");
}
