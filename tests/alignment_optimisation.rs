//! Alignment optimisation against the source's worked point, its own closed-form optimum
//! formulas, and brute-force grid searches.

use guideway::analysis::design_tables::{
    minimum_length_vs_pct_limit, minimum_length_vs_speed, pct_vs_transition,
    total_length_vs_transition,
};
use guideway::analysis::setting_out::setting_out_distance;
use guideway::analysis::{
    curve_comfort, evaluate_curve, kufver_at, minimum_length_at, optimise_kufver,
    optimise_minimum_length, CantInput, ComfortError, Constraint, CurveComfortSpec,
    CurveDesignSpec, Posture, TransitionForm,
};

const V: f64 = 300.0 / 3.6;
const DPSI: f64 = 0.255;
const G: f64 = 9.80;

fn worked() -> CurveDesignSpec {
    CurveDesignSpec::new(V, DPSI, 0.0914)
}

#[test]
fn minimum_length_worked_point() {
    let d = optimise_minimum_length(&worked()).unwrap();
    // physics.md §9: D = 12°, Cd ≈ 1.41°, R ≈ 3030 m, Lt ≈ 353 m, Ltotal ≈ 1126 m.
    assert!(
        (d.cant.to_degrees() - 12.0).abs() < 1e-4,
        "{}",
        d.cant.to_degrees()
    );
    assert!((d.cant_deficiency.to_degrees() - 1.41).abs() < 0.01);
    assert!((d.radius - 3030.0).abs() < 5.0, "{}", d.radius);
    assert!(
        (d.transition_length - 353.0).abs() < 1.5,
        "{}",
        d.transition_length
    );
    assert!((d.total_length - 1126.0).abs() < 1.0, "{}", d.total_length);
    assert!((d.pct.total - 0.0914).abs() < 1e-9);
    assert!(d.pct.pct1 < 1e-6, "PCT1 = 0 governs: {}", d.pct.pct1);
    assert_eq!(d.binding, vec![Constraint::PctLimit, Constraint::MaxCant]);
    assert!(d.cant_rate < 0.10);
    // The existing SML curve is longer: 371.52 + 3300·0.255 = 1213 m.
    assert!(d.total_length < 371.52 + 3300.0 * DPSI);
}

#[test]
fn optimum_obeys_the_source_formulas() {
    // On the PCT1 = 0 branch: Cd* = c·Lt/(g·fr·(a·Lt + 2b·v)) and
    // v²/(gR) = fr·Cd + Lt·PCT0^(1/h)/(2d·v).
    let d = optimise_minimum_length(&worked()).unwrap();
    let c = Posture::Standing.constants();
    let (lt, fr) = (d.transition_length, 1.2);
    let cd_star = c.c * lt / (G * fr * (c.a * lt + 2.0 * c.b * V));
    assert!((d.cant_deficiency - cd_star).abs() < 1e-6 * cd_star.max(1e-3));
    let balanced = fr * cd_star + lt * 0.0914f64.powf(1.0 / c.h) / (2.0 * c.d * V);
    assert!((V * V / (G * d.radius) / balanced - 1.0).abs() < 1e-6);
}

#[test]
fn minimum_length_beats_a_brute_force_grid() {
    // Independent check: grid over (Lt, R, D); every grid point meeting all limits must be
    // at least as long as the optimum, and the best grid point close to it.
    let spec = worked();
    let opt = optimise_minimum_length(&spec).unwrap();
    let mut best = f64::INFINITY;
    for i in 0..=60 {
        let lt = 300.0 + i as f64;
        for j in 0..=120 {
            let r = 2950.0 + 2.0 * j as f64;
            for k in 0..=40 {
                let d = (11.0 + 0.025 * k as f64).to_radians();
                let Ok(c) = evaluate_curve(&spec, r, lt, d) else {
                    continue;
                };
                if c.meets_pct_limit && c.cant <= spec.max_cant && c.cant_rate <= 0.10 {
                    assert!(c.total_length >= opt.total_length - 1e-6);
                    best = best.min(c.total_length);
                }
            }
        }
    }
    assert!(
        best - opt.total_length < 2.0,
        "grid {best} vs {}",
        opt.total_length
    );
}

#[test]
fn shorter_curves_need_more_pct() {
    let rows = minimum_length_vs_pct_limit(&worked(), &[0.05, 0.0914, 0.15, 0.25]);
    let lengths: Vec<f64> = rows
        .iter()
        .map(|r| r.design.as_ref().unwrap().total_length)
        .collect();
    assert!(lengths.windows(2).all(|w| w[1] < w[0]), "{lengths:?}");
    for r in &rows {
        let d = r.design.as_ref().unwrap();
        assert!(d.pct.total <= r.parameter * (1.0 + 1e-9));
    }
}

#[test]
fn speed_table_grows_with_speed_and_rate_limit_can_bind() {
    let speeds: Vec<f64> = (0..7).map(|i| (200.0 + 50.0 * i as f64) / 3.6).collect();
    let rows = minimum_length_vs_speed(&worked(), &speeds);
    assert_eq!(rows.len(), 7);
    let mut last = 0.0;
    for r in &rows {
        let d = r.design.as_ref().expect("feasible");
        assert!(d.total_length > last);
        last = d.total_length;
        assert!(d.cant <= 12f64.to_radians() * (1.0 + 1e-9));
        assert!(d.cant_rate <= 0.10 * (1.0 + 1e-9));
        assert!(d.pct.total <= 0.0914 * (1.0 + 1e-9));
        assert!(d.arc_length >= -1e-9);
    }
    // A tight rate-of-change limit must show up as binding.
    let tight = CurveDesignSpec {
        max_cant_rate: 0.03,
        ..worked()
    };
    let d = optimise_minimum_length(&tight).unwrap();
    assert!(d.binding.contains(&Constraint::CantRate), "{:?}", d.binding);
    assert!((d.cant_rate - 0.03).abs() < 1e-6);
}

#[test]
fn ltotal_vs_lt_curve_has_its_minimum_at_the_optimum() {
    let opt = optimise_minimum_length(&worked()).unwrap();
    let lts: Vec<f64> = (0..41).map(|i| 250.0 + 5.0 * i as f64).collect();
    for r in total_length_vs_transition(&worked(), &lts) {
        let d = r.design.unwrap();
        assert!(d.total_length >= opt.total_length - 1e-6);
        assert!(d.pct.total <= 0.0914 * (1.0 + 1e-9));
    }
    let at = minimum_length_at(&worked(), opt.transition_length).unwrap();
    assert!((at.total_length - opt.total_length).abs() < 1e-6);
}

#[test]
fn existing_sml_curve_setting_out_distance_is_27_70_m() {
    let e = setting_out_distance(3300.0, 371.52, DPSI, TransitionForm::Sinusoid);
    assert!((e - 27.70).abs() < 0.005, "{e}");
    // No transition: the plain circle, E = R(1/cos(Δψ/2) − 1).
    let e0 = setting_out_distance(3300.0, 0.0, DPSI, TransitionForm::Sinusoid);
    assert!((e0 - 3300.0 * (1.0 / (0.5 * DPSI).cos() - 1.0)).abs() < 1e-9);
    // Clothoid shift Lt²/24R (leading order).
    let w = guideway::analysis::setting_out::shift(3300.0, 371.52, TransitionForm::Clothoid);
    assert!((w / (371.52f64.powi(2) / (24.0 * 3300.0)) - 1.0).abs() < 1e-3);
}

#[test]
fn kufver_keeps_the_setting_out_point_and_beats_the_existing_curve() {
    let spec = worked();
    let e0 = setting_out_distance(3300.0, 371.52, DPSI, TransitionForm::Sinusoid);
    let k = optimise_kufver(&spec, e0).unwrap();
    assert!((k.setting_out_distance - e0).abs() < 1e-6);
    // The existing curve with the cant that is best for it is a feasible point.
    let existing = kufver_at(&spec, e0, 371.52).unwrap();
    assert!(
        (existing.radius - 3300.0).abs() < 1e-3,
        "{}",
        existing.radius
    );
    assert!(k.pct.total <= existing.pct.total + 1e-12);
    // Brute force over Lt: no transition length does better.
    let lts: Vec<f64> = (1..200).map(|i| 5.0 * i as f64).collect();
    for r in pct_vs_transition(&spec, e0, &lts) {
        if let Some(d) = r.design {
            assert!(
                d.pct.total >= k.pct.total - 1e-9,
                "Lt {} PCT {}",
                r.parameter,
                d.pct.total
            );
        }
    }
    // The reported cant is optimal at that (R, Lt) within the limits.
    let cap = 12f64
        .to_radians()
        .min(0.10 * k.transition_length / (2.0 * V));
    for i in 0..=200 {
        let d = cap * i as f64 / 200.0;
        let c = curve_comfort(&CurveComfortSpec::new(
            V,
            k.radius,
            k.transition_length,
            CantInput::Cant(d),
        ))
        .unwrap();
        assert!(c.pct.total >= k.pct.total - 1e-12);
    }
}

#[test]
fn infeasible_geometry_is_rejected_with_a_typed_error() {
    let spec = worked();
    // R·Δψ = 765 m < Lt = 800 m: the transitions overlap.
    match evaluate_curve(&spec, 3000.0, 800.0, 0.2) {
        Err(ComfortError::OverlappingTransitions { arc_room, .. }) => {
            assert!((arc_room - 765.0).abs() < 1e-9)
        }
        other => panic!("expected overlap, got {other:?}"),
    }
    let msg = evaluate_curve(&spec, 3000.0, 800.0, 0.2)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("overlap") && msg.contains("larger radius"),
        "{msg}"
    );
    assert!(matches!(
        optimise_minimum_length(&CurveDesignSpec {
            pct_limit: -0.1,
            ..spec
        }),
        Err(ComfortError::InvalidInput { .. })
    ));
    assert!(optimise_minimum_length(&CurveDesignSpec {
        deflection: 4.0,
        ..spec
    })
    .is_err());
    // A setting-out point that only a curve without arc could... not even reach.
    assert!(kufver_at(&spec, 27.7, 5000.0).is_err());
}

#[test]
fn long_transitions_on_a_small_deflection_leave_no_arc() {
    // Δψ = 0.02 rad with Lt = 600 m: comfort alone would allow R ≈ 3000 m, but the two
    // transitions need R·Δψ ≥ Lt, so R = Lt/Δψ = 30 km and the arc vanishes.
    let spec = CurveDesignSpec {
        deflection: 0.02,
        ..worked()
    };
    let d = minimum_length_at(&spec, 600.0).unwrap();
    assert!((d.radius - 30000.0).abs() < 1e-6, "{}", d.radius);
    assert!(
        d.binding.contains(&Constraint::MinArcLength),
        "{:?}",
        d.binding
    );
    assert!((d.total_length - 1200.0).abs() < 1e-6);
    assert!(d.meets_pct_limit);
    // The unconstrained optimum of this small deflection keeps an arc.
    let opt = optimise_minimum_length(&spec).unwrap();
    assert!(opt.arc_length > 0.0 && opt.total_length < d.total_length);
}

#[test]
fn kufver_with_a_minimum_arc_keeps_that_arc() {
    // Without an arc limit Kufver's least PCT stretches the transitions until they meet;
    // with a 100 m arc limit the optimum sits on that limit and still passes the point.
    let e0 = setting_out_distance(3300.0, 371.52, DPSI, TransitionForm::Sinusoid);
    let free = optimise_kufver(&worked(), e0).unwrap();
    assert!(free.binding.contains(&Constraint::MinArcLength));
    assert!(free.arc_length.abs() < 1e-6 * free.total_length);
    let spec = CurveDesignSpec {
        min_arc_length: 100.0,
        ..worked()
    };
    let k = optimise_kufver(&spec, e0).unwrap();
    assert!((k.arc_length - 100.0).abs() < 1e-3, "{}", k.arc_length);
    assert!((k.setting_out_distance - e0).abs() < 1e-6);
    assert!(k.pct.total >= free.pct.total);
    // Minimum length with a 500 m arc limit (the free optimum has 418 m).
    let m = optimise_minimum_length(&CurveDesignSpec {
        min_arc_length: 500.0,
        ..worked()
    })
    .unwrap();
    assert!(m.arc_length >= 500.0 - 1e-6);
    assert!(
        m.binding.contains(&Constraint::MinArcLength),
        "{:?}",
        m.binding
    );
    // A point inside the plain circle with the required arc cannot be reached.
    let big = CurveDesignSpec {
        min_arc_length: 5000.0,
        ..worked()
    };
    assert!(matches!(
        optimise_kufver(&big, 5.0),
        Err(ComfortError::Infeasible { .. })
    ));
}
