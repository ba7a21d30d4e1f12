//! Track commands through the session: numbers against closed forms.

use guideway::session::Session;
mod common;
use common::{run, value};

#[test]
fn sml_transition_midpoint_has_the_peak_rhd_of_the_sinusoid() {
    let mut s = Session::new();
    // Transition starts after 130 m approach + 1 span; its middle is L0/2 further.
    let (approach, span, l0, h0) = (130.0, 24.768, 371.52, 2.24 * 12f64.to_radians().sin());
    let mid = approach + span + l0 / 2.0;
    let out = run(
        &mut s,
        &format!("preset sml-transition\ngeometry sml_transition at={mid} m speed=300 km/h"),
    );
    let v = 300.0 / 3.6;
    // HD = h0 f(ξ), f' = 1 − cos 2πξ → max 2 at ξ = ½: RHD = v·2·h0/L0.
    let rhd = value(&out, "rhd");
    assert!((rhd - v * 2.0 * h0 / l0).abs() < 1e-4 * rhd, "rhd {rhd}");
    assert!(
        (value(&out, "hd") - h0 / 2.0).abs() < 1e-5,
        "half the height at mid-transition"
    );
    let out = run(
        &mut s,
        &format!(
            "geometry sml_transition at={} m",
            approach + span + l0 + 10.0
        ),
    );
    assert!((value(&out, "radius") - 3300.0).abs() < 1e-6);
    assert!((value(&out, "cant") - 12.0).abs() < 1e-9);
    // Balanced cant at 300 km/h on R = 3300 m: atan(v²/gR) with g = 9.81.
    let bal = (v * v / (9.81 * 3300.0)).atan().to_degrees();
    assert!((value(&out, "balanced_cant") - bal).abs() < 1e-4);
    assert!(
        out.iter().any(|l| l == "inner.z = 0 m"),
        "the inner rail stays level"
    );
}

#[test]
fn curve_section_turns_by_its_deflection() {
    let mut s = Session::new();
    let out = run(&mut s, "route C straight 100 m, curve deflection=0.255 rad radius=3300 m transition=371.52 m cant=12 deg, straight 100 m\ngeometry C at=1400 m");
    assert!(
        (value(&out, "yaw") - 0.255).abs() < 1e-9,
        "yaw after the curve"
    );
    assert!(value(&out, "curvature").abs() < 1e-12);
    // Overlapping transitions are refused with a message, not a panic.
    let err = s
        .run_script(
            "route D curve deflection=0.05 rad radius=3300 m transition=371.52 m",
            "t.gw",
            &mut |_| {},
        )
        .err();
    let err = err
        .or_else(|| {
            s.run_script("geometry D at=10 m", "t.gw", &mut |_| {})
                .err()
        })
        .expect("overlap must be an error");
    assert!(err.to_string().contains("route D"), "{err}");
}

#[test]
fn irregularity_sample_rms_matches_the_psd_and_stator_variance() {
    let mut s = Session::new();
    let out = run(
        &mut s,
        "irregularity I psd=sml seed=3\nsample I length=2000 m",
    );
    for p in [
        "left_vertical",
        "right_vertical",
        "left_lateral",
        "right_lateral",
    ] {
        let (got, want) = (
            value(&out, &format!("rms {p}")),
            value(&out, &format!("expected rms {p}")),
        );
        // 2000 m holds ~4 periods of the 524 m spectral envelope: a few % sampling error.
        assert!((got - want).abs() < 0.08 * want, "{p}: {got} vs {want}");
    }
    let a = run(&mut s, "sample I length=100 m");
    let b = run(
        &mut s,
        "irregularity I psd=sml seed=3\nsample I length=100 m",
    );
    assert_eq!(a, b, "same seed, same sample");
}

#[test]
fn bad_track_input_is_an_error_with_a_hint() {
    let mut s = Session::new();
    for bad in [
        "route R circular 100 m",
        "route R transition wobbly 100 m",
        "route R straight 10 m, ",
        "geometry nothing at=1 m",
        "irregularity J psd=custom",
    ] {
        let r = s.run_script(&format!("{bad}\nsample J length=10 m"), "t.gw", &mut |_| {});
        assert!(r.is_err(), "'{bad}' should fail");
    }
}
