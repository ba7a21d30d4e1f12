//! Structure checks: symmetric K, M, C on random (curved, canted) models, statics against
//! closed forms, reciprocity of the rail load path, rail joints, Rayleigh coefficients,
//! curved spans, and the errors bad input gets.

use guideway::track::{Alignment, Side, StraightAlignment};
use guideway::viaduct::modal::ModeTarget;
use guideway::viaduct::stepper::{StepOptions, Stepper};
use guideway::viaduct::*;
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use std::f64::consts::PI;

const L: f64 = 24.768;

/// A circular curve to the left, radius `r`, constant cant: enough of an alignment to
/// check that curved and canted spans build (the real Route lives in track/).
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

fn straight(spans: usize) -> StraightAlignment {
    StraightAlignment {
        length: spans as f64 * L,
        gauge: 2.24,
    }
}

fn eb_girder() -> BeamSection {
    BeamSection {
        shear_factor_y: None,
        shear_factor_z: None,
        rotary_inertia: false,
        ..BeamSection::sml_girder()
    }
}

fn pair(s: f64, fz: f64) -> Vec<RailLoad> {
    [Side::Left, Side::Right]
        .map(|side| RailLoad {
            side,
            s,
            fy: 0.0,
            fz,
        })
        .to_vec()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn matrices_are_symmetric_and_k_is_definite(
        radius in 300.0f64..20_000.0,
        cant in -0.25f64..0.25,
        rails in any::<bool>(),
        elastic in any::<bool>(),
        piers in any::<bool>(),
        lumped in any::<bool>(),
        spans in 1usize..3,
    ) {
        let mut spec = ViaductSpec::sml(spans);
        if !rails { spec.rails = RailSpec::None; }
        if !elastic { spec.bearings = BearingSpec::Rigid; }
        if !piers { spec.piers = PierSpec::None; }
        if lumped { spec.mass = MassKind::Lumped; }
        let route = Circle { r: radius, cant, len: spans as f64 * L + 1.0 };
        let v = Viaduct::build(&spec, &route).unwrap();
        prop_assert!(v.k.asymmetry() < 1e-12);
        prop_assert!(v.m.asymmetry() < 1e-12);
        prop_assert!(v.c.asymmetry() < 1e-12);
        prop_assert!(v.k.cholesky("K").is_ok());
        prop_assert!(v.m.cholesky("M").is_ok());
    }
}

#[test]
fn self_weight_deflection_matches_5_384() {
    // δ = 5 q L⁴ / (384 EI), q = m g: within 0.2 % (EB girder, consistent loads).
    let sec = eb_girder();
    let spec = ViaductSpec::simply_supported(1, L, GirderSpec::Section(sec));
    let v = Viaduct::build(&spec, &straight(1)).unwrap();
    let u = v.static_response(&[], true).unwrap();
    let mid = v.girder_midspan(1).unwrap();
    let uz = v.dofs.node_value(&u, mid, 2);
    let exact = -5.0 * sec.mass_per_length() * 9.81 * L.powi(4) / (384.0 * sec.e * sec.iy);
    assert!((uz - exact).abs() < 2e-3 * exact.abs(), "{uz} vs {exact}");
}

#[test]
fn point_load_between_nodes_is_exact() {
    // A force P at an arbitrary point (inside an element) on an EB SS beam: with consistent
    // (Hermite) loads the nodal displacements are exact (midspan node: 1e-9), and the
    // interpolated displacement under the load equals P a² b² / (3 EI L) to 1e-4 (only the
    // element's own fixed-end deflection under the force is missing).
    let sec = eb_girder();
    let spec = ViaductSpec::simply_supported(1, L, GirderSpec::Section(sec));
    let v = Viaduct::build(&spec, &straight(1)).unwrap();
    let a = 7.3;
    let p = 1.0e5;
    let u = v.static_response(&pair(a, -0.5 * p), false).unwrap();
    let pt = v.locate(Side::Left, a).unwrap();
    let w = v.rail_value(Side::Left, pt, &u)[1];
    let b = L - a;
    let exact = -p * a * a * b * b / (3.0 * sec.e * sec.iy * L);
    assert!((w - exact).abs() < 1e-4 * exact.abs(), "{w} vs {exact}");
    let mid = v.dofs.node_value(&u, v.girder_midspan(1).unwrap(), 2);
    let x = 0.5 * L;
    let exact_mid =
        -p * a * (L - x) * (L * L - a * a - (L - x).powi(2)) / (6.0 * sec.e * sec.iy * L);
    assert!(
        (mid - exact_mid).abs() < 1e-9 * exact_mid.abs(),
        "{mid} vs {exact_mid}"
    );
}

#[test]
fn rail_load_path_is_reciprocal() {
    // Maxwell–Betti on the full SML span: the rail displacement at point 2 due to a unit
    // force at point 1 equals that at 1 due to 2 (any sides, lateral or vertical): 1e-9.
    let v = Viaduct::build(&ViaductSpec::sml(1), &straight(1)).unwrap();
    let p1 = (Side::Left, 5.1, 0);
    let p2 = (Side::Right, 17.95, 1);
    let response = |from: (Side, f64, usize), at: (Side, f64, usize)| {
        let (fy, fz) = if from.2 == 0 { (1.0, 0.0) } else { (0.0, 1.0) };
        let load = RailLoad {
            side: from.0,
            s: from.1,
            fy,
            fz,
        };
        let u = v.static_response(&[load], false).unwrap();
        v.rail_value(at.0, v.locate(at.0, at.1).unwrap(), &u)[at.2]
    };
    let (a, b) = (response(p1, p2), response(p2, p1));
    assert!(a.abs() > 1e-13);
    assert!((a - b).abs() < 1e-9 * a.abs(), "{a} vs {b}");
}

#[test]
fn rail_units_are_not_continuous_across_joints() {
    // A force on the cantilever tip of one unit moves that tip much more than the tip of
    // the next unit 2 mm away (separate beams); within a unit the rail is continuous.
    let v = Viaduct::build(&ViaductSpec::sml(1), &straight(1)).unwrap();
    let joint = 3.096;
    let u = v
        .static_response(
            &[RailLoad {
                side: Side::Left,
                s: joint - 0.001,
                fy: 0.0,
                fz: -1e4,
            }],
            false,
        )
        .unwrap();
    let at = |s: f64| v.rail_value(Side::Left, v.locate(Side::Left, s).unwrap(), &u)[1];
    let (loaded, other) = (at(joint - 0.001), at(joint + 0.001));
    assert!(
        (loaded - other).abs() > 0.3 * loaded.abs(),
        "{loaded} vs {other}"
    );
    let (x, y) = (at(1.5), at(1.502));
    assert!((x - y).abs() < 0.01 * x.abs().max(1e-12));
}

#[test]
fn off_span_loads_see_a_rigid_rail() {
    let v = std::sync::Arc::new(
        Viaduct::build(
            &ViaductSpec::simply_supported(1, L, GirderSpec::Sml),
            &straight(2),
        )
        .unwrap(),
    );
    assert!(v.locate(Side::Left, L + 1.0).is_none());
    let mut st =
        guideway::viaduct::newmark_direct::DirectNewmark::new(v.clone(), StepOptions::new(1e-3))
            .unwrap();
    st.trial(&pair(L + 1.0, -1e5)).unwrap();
    assert_eq!(st.rail_state(Side::Left, 12.0), RailState::default());
    assert_eq!(st.rail_state(Side::Left, L + 1.0), RailState::default());
}

#[test]
fn rayleigh_coefficients() {
    // 2 % at 6 and 500 Hz with ω in rad/s: α = 1.490 s⁻¹, β = 1.26e-5 s (0.3 %), and the
    // ratio is 2 % at both frequencies; the printed source values give ≈ 0.5 % at 6 Hz and
    // ≈ 13 % at 463 Hz.
    let (a, b) = DampingSpec::default().coefficients().unwrap();
    assert!((a - 1.490).abs() < 0.003 * 1.490, "{a}");
    assert!((b - 1.26e-5).abs() < 0.003 * 1.26e-5, "{b}");
    for f in [6.0, 500.0] {
        let z = damping::rayleigh_ratio(a, b, 2.0 * PI * f);
        assert!((z - 0.02).abs() < 1e-12);
    }
    let (a, b) = DampingSpec::sml_printed().coefficients().unwrap();
    assert!((damping::rayleigh_ratio(a, b, 2.0 * PI * 6.0) - 0.0048).abs() < 3e-4);
    assert!((damping::rayleigh_ratio(a, b, 2.0 * PI * 463.0) - 0.128).abs() < 3e-3);
    // The assembled C holds α M + β K (bearings off): check one entry.
    let mut spec = ViaductSpec::simply_supported(1, L, GirderSpec::Sml);
    spec.damping = DampingSpec::default();
    let v = Viaduct::build(&spec, &straight(1)).unwrap();
    let (i, j) = (3, 9);
    let expect = v.alpha * v.m.get(i, j) + v.beta * v.k.get(i, j);
    assert!((v.c.get(i, j) - expect).abs() <= 1e-12 * expect.abs().max(1.0));
}

#[test]
fn curved_canted_span_behaves_like_straight() {
    // R = 3300 m, cant 12°: the girder-alone frequencies match the straight span's within
    // 0.1 % and the static deflection (track normal) under a midspan pair within 0.5 %.
    let spec = ViaductSpec::simply_supported(1, L, GirderSpec::Sml);
    let curve = Circle {
        r: 3300.0,
        cant: 12f64.to_radians(),
        len: L,
    };
    let vc = Viaduct::build(&spec, &curve).unwrap();
    let vs = Viaduct::build(&spec, &straight(1)).unwrap();
    let (mc, ms) = (
        vc.modes(ModeTarget::Count(4)).unwrap(),
        vs.modes(ModeTarget::Count(4)).unwrap(),
    );
    for i in 0..4 {
        assert!(
            (mc.frequency(i) - ms.frequency(i)).abs() < 1e-3 * ms.frequency(i),
            "mode {i}"
        );
    }
    let w = |v: &Viaduct| {
        let u = v.static_response(&pair(0.5 * L, -1e5), false).unwrap();
        v.rail_value(Side::Left, v.locate(Side::Left, 0.5 * L).unwrap(), &u)[1]
    };
    let (a, b) = (w(&vc), w(&vs));
    assert!((a - b).abs() < 5e-3 * b.abs(), "{a} vs {b}");
    // Rail nodes sit on the alignment's rail points (first unit: every 0.387 m), 1e-9 m.
    let full = Viaduct::build(&ViaductSpec::sml(1), &curve).unwrap();
    let unit: Vec<_> = full
        .elements
        .iter()
        .filter(|e| {
            matches!(
                e.member,
                frame_element::Member::Rail {
                    side: Side::Right,
                    span: 1,
                    unit: 1
                }
            )
        })
        .collect();
    assert_eq!(unit.len(), 8);
    for (i, e) in unit.iter().enumerate() {
        let p = full.dofs.nodes[e.nodes[0]].position;
        assert!((p - curve.rail(Side::Right, 0.387 * i as f64)).norm() < 1e-9);
    }
}

#[test]
fn lumped_and_consistent_mass_agree_for_the_fundamental() {
    let mut spec = ViaductSpec::simply_supported(1, L, GirderSpec::Sml);
    let fc = Viaduct::build(&spec, &straight(1))
        .unwrap()
        .modes(ModeTarget::Count(1))
        .unwrap()
        .frequency(0);
    spec.mass = MassKind::Lumped;
    let fl = Viaduct::build(&spec, &straight(1))
        .unwrap()
        .modes(ModeTarget::Count(1))
        .unwrap()
        .frequency(0);
    assert!((fc - fl).abs() < 0.005 * fc, "{fc} vs {fl}");
}

#[test]
fn bad_input_gets_clear_errors() {
    let r = straight(2);
    let mut spec = ViaductSpec::sml(0);
    assert!(matches!(
        Viaduct::build(&spec, &r),
        Err(ViaductError::InvalidSpec { field: "spans", .. })
    ));
    spec.spans = 3;
    assert!(matches!(
        Viaduct::build(&spec, &r),
        Err(ViaductError::TooLong { .. })
    ));
    spec.spans = 1;
    spec.span_length = 25.0;
    assert!(matches!(
        Viaduct::build(&spec, &r),
        Err(ViaductError::InvalidSpec {
            field: "rails.unit_length",
            ..
        })
    ));
    spec.span_length = L;
    spec.girder = GirderSpec::Section(BeamSection {
        iy: -1.0,
        ..BeamSection::sml_girder()
    });
    let e = Viaduct::build(&spec, &r).unwrap_err();
    assert!(e.to_string().contains("section.iy"), "{e}");
    let v = std::sync::Arc::new(Viaduct::build(&ViaductSpec::sml(1), &r).unwrap());
    assert!(matches!(
        v.girder_midspan(0),
        Err(ViaductError::NoSuchPoint { .. })
    ));
    assert!(matches!(
        v.pier_top(3),
        Err(ViaductError::NoSuchPoint { .. })
    ));
    assert!(v.pier_top(2).is_ok());
    assert_eq!(v.span_range(1).unwrap(), (0.0, L));
    assert!(v.span_range(2).is_err());
    assert!(
        guideway::viaduct::newmark_direct::DirectNewmark::new(v, StepOptions::new(-1.0)).is_err()
    );
}

#[test]
fn spec_round_trips_and_masses_add_up() {
    // serde round trip (text-stable: serde_json without `float_roundtrip` may change the
    // last ulp of a float, so compare the re-serialised text); the summary mass equals girder 12.6 t/m + two rails of 1.75 kN/m
    // weight + piers (ρ·A·h) to 1e-9.
    let spec = ViaductSpec::sml(2);
    let json = serde_json::to_string(&spec).unwrap();
    let back: ViaductSpec = serde_json::from_str(&json).unwrap();
    let again: serde_json::Value =
        serde_json::from_str(&serde_json::to_string(&back).unwrap()).unwrap();
    assert!(
        same_json(&serde_json::from_str(&json).unwrap(), &again),
        "{json}"
    );
    let v = Viaduct::build(&spec, &straight(2)).unwrap();
    let s = v.summary();
    let rail = 2.0 * 1750.0 / 9.81 * 2.0 * L;
    let girder = 12_600.0 * 2.0 * L;
    let piers = 3.0 * 2551.0 * 1.8 * 1.8 * 10.0;
    let total = rail + girder + piers;
    assert!(
        (s.mass - total).abs() < 1e-9 * total,
        "{} vs {total}",
        s.mass
    );
    assert_eq!(s.springs, 2 * 2 * 5); // 2 girders × 2 ends × (2 vertical + 2 lateral) + 2 × 2 longitudinal
    assert_eq!(s.rail_elements, 2 * 2 * 8 * 8);
}

/// Equal JSON trees, numbers to 1e-15 relative.
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-15 * x.abs().max(y.abs())
        }
        (Object(x), Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| same_json(v, w)))
        }
        (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(v, w)| same_json(v, w)),
        _ => a == b,
    }
}
