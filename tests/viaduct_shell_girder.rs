//! The SML shell box girder: mass and frequencies against its equivalent beam and the
//! calibrated beam preset, statics against beam theory, curved/canted spans, deck probes
//! and the local response next to a bracket.

use guideway::track::{Alignment, Side, StraightAlignment};
use guideway::viaduct::modal::{ModeTarget, Modes};
use guideway::viaduct::shell::BoxSection;
use guideway::viaduct::*;
use nalgebra::{Matrix3, Rotation3, Vector3};
use std::f64::consts::PI;

const L: f64 = 24.768;

fn straight(spans: usize) -> StraightAlignment {
    StraightAlignment {
        length: spans as f64 * L,
        gauge: 2.24,
    }
}

/// Coarse mesh for fast tests: ≈ 0.7 m across, one element per bracket pitch.
fn coarse() -> BoxSection {
    BoxSection {
        element_size: 0.7,
        elements_per_pitch: 1,
        ..BoxSection::sml()
    }
}

fn shell_spec(spans: usize, b: BoxSection) -> ViaductSpec {
    let mut spec = ViaductSpec::sml(spans);
    spec.girder = GirderSpec::Shell(b);
    spec.bearings = BearingSpec::Rigid;
    spec.piers = PierSpec::None;
    spec
}

/// Index of the first mode whose girder midspan moves mostly vertically.
fn first_vertical(v: &Viaduct, modes: &Modes) -> usize {
    let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
    (0..modes.len())
        .find(|&i| {
            let d = rows.eval(modes.shape(i));
            d[2].abs() > 3.0 * d[1].abs().max(d[0].abs())
        })
        .expect("a vertical mode")
}

/// A circular curve to the left, radius `r`, constant cant.
struct Circle {
    r: f64,
    cant: f64,
    len: f64,
}

impl Alignment for Circle {
    fn length(&self) -> f64 {
        self.len
    }
    fn centreline(&self, s: f64) -> Vector3<f64> {
        let a = s / self.r;
        Vector3::new(self.r * a.sin(), self.r * (1.0 - a.cos()), 0.0)
    }
    fn rotation(&self, s: f64) -> Matrix3<f64> {
        let yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), s / self.r);
        let roll = Rotation3::from_axis_angle(&Vector3::x_axis(), self.cant);
        (yaw * roll).into_inner()
    }
    fn gauge(&self) -> f64 {
        2.24
    }
}

#[test]
fn mass_is_the_section_mass_plus_the_rails() {
    let b = coarse();
    let v = Viaduct::build(&shell_spec(2, b), &straight(2)).unwrap();
    let rails = 2.0 * BeamSection::sml_rail().mass_per_length();
    let exact = 2.0 * L * (b.mass_per_length() + rails);
    let got = v.summary().mass;
    assert!((got - exact).abs() < 1e-9 * exact, "{got} vs {exact}");
    // The documented reading: ≈ 7.3 t/m, the lighter SML girder (7 t/m) within 5 %.
    let light = BeamSection::sml_girder_light().mass_per_length();
    assert!((b.mass_per_length() - light).abs() < 0.05 * light);
}

#[test]
fn first_vertical_bending_matches_equivalent_beam_and_sml_preset() {
    let b = coarse();
    let spec = shell_spec(1, b);
    let v = Viaduct::build(&spec, &straight(1)).unwrap();
    let modes = v.modes(ModeTarget::Count(6)).unwrap();
    let f_shell = modes.frequency(first_vertical(&v, &modes));
    let beam_f1 = |girder: GirderSpec| {
        let mut s = spec;
        s.girder = girder;
        let vb = Viaduct::build(&s, &straight(1)).unwrap();
        let m = vb.modes(ModeTarget::Count(6)).unwrap();
        m.frequency(first_vertical(&vb, &m))
    };
    let f_equiv = beam_f1(GirderSpec::Section(b.equivalent_beam()));
    let f_preset = beam_f1(GirderSpec::Sml);
    println!(
        "f1: shell {f_shell:.3} Hz, equivalent beam {f_equiv:.3} Hz, SML preset {f_preset:.3} Hz"
    );
    // Shear lag and the deformable section make the shell slightly softer than the beam.
    assert!((f_shell - f_equiv).abs() < 0.03 * f_equiv);
    assert!((f_shell - f_preset).abs() < 0.04 * f_preset);
}

#[test]
fn self_weight_deflection_matches_the_equivalent_beam() {
    let b = coarse();
    let spec = shell_spec(1, b);
    let midspan = |girder: GirderSpec| {
        let mut s = spec;
        s.girder = girder;
        let v = Viaduct::build(&s, &straight(1)).unwrap();
        let x = v.static_response(&[], true).unwrap();
        let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
        rows.eval(&x)[2]
    };
    let shell = midspan(GirderSpec::Shell(b));
    let beam = midspan(GirderSpec::Section(b.equivalent_beam()));
    // Independent check: 5 q L⁴ / (384 EI) for the girder + rails weight (shear adds ~2 %).
    let q = 9.81 * (b.mass_per_length() + 2.0 * BeamSection::sml_rail().mass_per_length());
    let eb = -5.0 * q * L.powi(4) / (384.0 * b.e * b.iy());
    println!("self-weight midspan: shell {shell:e}, beam {beam:e}, EB {eb:e}");
    assert!(shell < 0.0);
    assert!(
        (shell - beam).abs() < 0.06 * beam.abs(),
        "{shell} vs {beam}"
    );
    assert!((shell - eb).abs() < 0.10 * eb.abs(), "{shell} vs {eb}");
}

#[test]
fn curved_canted_span_keeps_mass_and_frequency() {
    let b = coarse();
    let spec = shell_spec(1, b);
    let straight_v = Viaduct::build(&spec, &straight(1)).unwrap();
    let curve = Circle {
        r: 400.0,
        cant: 0.2,
        len: L,
    };
    let curved = Viaduct::build(&spec, &curve).unwrap();
    let (ms, mc) = (straight_v.summary().mass, curved.summary().mass);
    // The canted girder axis sits off the centreline, so its length (and mass) changes by
    // the offset over R; by Pappus the shell walls follow their centroid, i.e. the beam
    // girder's axis: the two mass ratios agree to O((w/R)²).
    let mut beam = spec;
    beam.girder = GirderSpec::Section(b.equivalent_beam());
    let (bs, bc) = (
        Viaduct::build(&beam, &straight(1)).unwrap().summary().mass,
        Viaduct::build(&beam, &curve).unwrap().summary().mass,
    );
    println!(
        "mass ratios curved/straight: shell {}, beam {}",
        mc / ms,
        bc / bs
    );
    assert!((mc / ms - bc / bs).abs() < 2e-5, "{mc} vs {ms}");
    let warp = curved.shells.iter().map(|e| e.warp).fold(0.0, f64::max);
    assert!(
        warp < 1e-6,
        "flat facets on a circle with constant cant: warp {warp}"
    );
    let f = |v: &Viaduct| {
        let m = v.modes(ModeTarget::Count(4)).unwrap();
        m.frequency(first_vertical(v, &m))
    };
    let (fs, fc) = (f(&straight_v), f(&curved));
    assert!((fc - fs).abs() < 0.01 * fs, "{fc} vs {fs}");
    // The deck follows the cant: the deck centre line sits on the canted track normal.
    let node = curved.deck_node(1, 0.5 * L, 0.0).unwrap();
    let p = curved.dofs.nodes[node].position;
    let s = 0.5 * L;
    let normal = curve.rotation(s).column(2).into_owned();
    let off = p - curve.centreline(s);
    assert!(
        (off.normalize() + normal).norm() < 1e-6,
        "deck point off the normal: {off:?}"
    );
}

#[test]
fn brackets_tie_the_rails_to_the_deck_and_deck_probes_find_them() {
    let b = coarse();
    let v = Viaduct::build(&shell_spec(1, b), &straight(1)).unwrap();
    // A bracket near midspan: 15.5 pitches from the support.
    let x = 15.5 * 0.774;
    let load = [RailLoad {
        side: Side::Left,
        s: x,
        fy: 0.0,
        fz: -1.0e5,
    }];
    let u = v.static_response(&load, false).unwrap();
    let deck = v
        .probe_rows(&Probe::Deck {
            span: 1,
            x,
            lateral: 1.12,
        })
        .unwrap();
    let rail = v
        .probe_rows(&Probe::Rail {
            side: Side::Left,
            s: x,
        })
        .unwrap();
    let centre = v
        .probe_rows(&Probe::Deck {
            span: 1,
            x,
            lateral: 0.0,
        })
        .unwrap();
    let far = v
        .probe_rows(&Probe::Deck {
            span: 1,
            x,
            lateral: -1.12,
        })
        .unwrap();
    let (d, r, c, o) = (deck.eval(&u), rail.eval(&u), centre.eval(&u), far.eval(&u));
    println!(
        "bracket load: deck {:e}, rail {:e}, centre {:e}, other side {:e}",
        d[2], r[2], c[2], o[2]
    );
    // The rail at its bracket moves with the deck node (rigid link: uz_r = uz_d + θx·Δη,
    // Δη = 0, the link is vertical).
    assert!((r[2] - d[2]).abs() < 1e-9 * d[2].abs());
    // Load on the left: the loaded side of the deck goes down most, then the centre, then
    // the far side (the box twists), all downwards.
    assert!(d[2] < c[2] && c[2] < o[2] && o[2] < 0.0);
    // A deck probe on a beam girder is an error that says what to use.
    let beam = Viaduct::build(&ViaductSpec::sml(1), &straight(1)).unwrap();
    assert!(beam
        .probe_rows(&Probe::Deck {
            span: 1,
            x,
            lateral: 0.0
        })
        .is_err());
}

#[test]
fn bad_shell_specs_are_errors() {
    let b = coarse();
    let mut s = shell_spec(2, b);
    s.continuity = Continuity::Continuous;
    assert!(Viaduct::build(&s, &straight(2)).is_err());
    let mut s = shell_spec(1, b);
    s.rails = RailSpec::None;
    assert!(Viaduct::build(&s, &straight(1)).is_err());
    let mut s = ViaductSpec::sml(1);
    s.girder = GirderSpec::Shell(b);
    s.bearings = BearingSpec::Rigid;
    assert!(Viaduct::build(&s, &straight(1)).is_err());
    let mut bad = b;
    bad.web_spacing_top = 3.0;
    assert!(Viaduct::build(&shell_spec(1, bad), &straight(1)).is_err());
}

#[test]
fn self_weight_deflection_converges_with_the_mesh() {
    // Refining across (0.7 → 0.35 m) and along (1 → 2 elements per bracket pitch) the span
    // changes the midspan deflection by < 2 %, and softens it (a displacement model
    // converges from the stiff side).
    let deflection = |b: BoxSection| {
        let v = Viaduct::build(&shell_spec(1, b), &straight(1)).unwrap();
        let x = v.static_response(&[], true).unwrap();
        v.probe_rows(&Probe::GirderMid { span: 1 })
            .unwrap()
            .eval(&x)[2]
    };
    let c = deflection(coarse());
    let f = deflection(BoxSection {
        element_size: 0.35,
        elements_per_pitch: 2,
        ..BoxSection::sml()
    });
    println!("self-weight midspan: coarse {c:e}, fine {f:e}");
    assert!(f <= c, "{c} → {f}");
    assert!((f - c).abs() < 0.02 * f.abs(), "{c} → {f}");
}

#[test]
fn elastic_bearings_on_piers_match_the_beam_model() {
    // SML support: elastic bearings on 10 m piers. The first vertical girder mode of the
    // shell span against the equivalent beam on the same bearings and piers (3 %).
    // (Block 8: see the report on the Krylov block size for shell models.)
    let f1 = |girder: GirderSpec| {
        let mut spec = ViaductSpec::sml(1);
        spec.girder = girder;
        let v = Viaduct::build(&spec, &straight(1)).unwrap();
        let m = guideway::viaduct::modal::solve_modes(&v.k, &v.m, ModeTarget::Count(8), 8).unwrap();
        m.frequency(first_vertical(&v, &m))
    };
    let shell = f1(GirderSpec::Shell(coarse()));
    let beam = f1(GirderSpec::Section(coarse().equivalent_beam()));
    println!("on piers: shell {shell:.3} Hz, beam {beam:.3} Hz");
    assert!((shell - beam).abs() < 0.03 * beam, "{shell} vs {beam}");
}

#[test]
fn direct_stepper_runs_on_the_shell_girder() {
    use guideway::viaduct::stepper::{StepOptions, Stepper};
    use std::sync::Arc;
    let v = Arc::new(Viaduct::build(&shell_spec(1, coarse()), &straight(1)).unwrap());
    let x = 0.5 * L - 0.387; // the brackets next to midspan
    let loads: Vec<RailLoad> = [Side::Left, Side::Right]
        .map(|side| RailLoad {
            side,
            s: x,
            fy: 0.0,
            fz: -5.0e4,
        })
        .to_vec();
    let rows = v.probe_rows(&Probe::GirderMid { span: 1 }).unwrap();
    let static_mid = rows.eval(&v.static_response(&loads, false).unwrap())[2];
    // At rest under the static load, a step changes nothing.
    let mut st = DirectNewmark::new(v.clone(), StepOptions::new(5e-4)).unwrap();
    st.set_static(&loads).unwrap();
    for _ in 0..5 {
        st.trial(&loads).unwrap();
        st.commit();
    }
    let p = st.probe(&rows);
    assert!((p.disp[2] - static_mid).abs() < 1e-8 * static_mid.abs());
    assert!(p.acc[2].abs() < 1e-6);
    // A suddenly applied load: the first-mode-dominated midspan overshoots to ≈ 2× static
    // (exactly 2 undamped single-mode; 2 % damping and higher modes give 1.8–2.05).
    let mut st = DirectNewmark::new(v.clone(), StepOptions::new(5e-4)).unwrap();
    let mut peak: f64 = 0.0;
    for _ in 0..200 {
        st.trial(&loads).unwrap();
        st.commit();
        peak = peak.min(st.probe(&rows).disp[2]);
    }
    let daf = peak / static_mid;
    println!("step load: static {static_mid:e}, peak {peak:e}, DAF {daf:.3}");
    assert!((1.8..2.05).contains(&daf), "dynamic amplification {daf}");
}

/// Amplitude of the 463 Hz part of `acc` (samples at `dt`) by least squares on sin/cos.
fn amplitude(acc: &[f64], dt: f64, f: f64) -> f64 {
    let w = 2.0 * PI * f;
    let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, a) in acc.iter().enumerate() {
        let t = (i as f64) * dt;
        let (s, c) = (w * t).sin_cos();
        ss += s * s;
        cc += c * c;
        sc += s * c;
        ys += a * s;
        yc += a * c;
    }
    let det = ss * cc - sc * sc;
    let (p, q) = ((ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det);
    (p * p + q * q).sqrt()
}

#[test]
fn bracket_force_at_463_hz_shakes_the_deck_far_more_than_the_beam() {
    // physics.md §3: a 463 Hz bracket-force ripple gives the deck roughly 0.5–2 m/s² per
    // kN (0.25–0.5 m concrete plate), an order of magnitude above a beam girder. Drive
    // one bracket at midspan with 1 kN at 463 Hz (direct Newmark, 20 steps a period,
    // 30 periods) and fit the 463 Hz amplitude over the last 15 periods (the start-up
    // transient is not gone, so this is an order-of-magnitude check: 0.2–10 m/s²/kN).
    use guideway::viaduct::stepper::{StepOptions, Stepper};
    use std::sync::Arc;
    let f = 463.0;
    let dt = 1.0 / (20.0 * f);
    let x = 15.5 * 0.774;
    let run = |girder: GirderSpec, probe: Probe| {
        let mut spec = shell_spec(1, coarse());
        spec.girder = girder;
        let v = Arc::new(Viaduct::build(&spec, &straight(1)).unwrap());
        let rows = v.probe_rows(&probe).unwrap();
        let mut st = DirectNewmark::new(v, StepOptions::new(dt)).unwrap();
        let mut acc = Vec::new();
        for i in 1..=600 {
            let t = i as f64 * dt;
            let load = [RailLoad {
                side: Side::Left,
                s: x,
                fy: 0.0,
                fz: 1.0e3 * (2.0 * PI * f * t).sin(),
            }];
            st.trial(&load).unwrap();
            st.commit();
            if i > 300 {
                acc.push(st.probe(&rows).acc[2]);
            }
        }
        amplitude(&acc, dt, f)
    };
    let fine = BoxSection {
        element_size: 0.35,
        elements_per_pitch: 2,
        ..BoxSection::sml()
    };
    let deck = run(
        GirderSpec::Shell(fine),
        Probe::Deck {
            span: 1,
            x,
            lateral: 1.12,
        },
    );
    let beam = run(
        GirderSpec::Section(fine.equivalent_beam()),
        Probe::GirderMid { span: 1 },
    );
    println!(
        "463 Hz, 1 kN at a bracket: deck next to it {deck:.3} m/s², beam girder {beam:.4} m/s²"
    );
    assert!((0.2..10.0).contains(&deck), "deck {deck} m/s² per kN");
    assert!(deck > 5.0 * beam, "deck {deck} vs beam {beam}");
}
