//! Properties of the optimised curves over random specifications: every limit holds, and
//! no nearby feasible curve (perturbed R, Lt, D) is shorter (minimum length) or more
//! comfortable (Kufver).

use guideway::analysis::setting_out::setting_out_distance;
use guideway::analysis::{
    evaluate_curve, optimise_kufver, optimise_minimum_length, CurveDesignSpec, Posture,
    TransitionForm,
};
use proptest::prelude::*;

fn spec_strategy() -> impl Strategy<Value = CurveDesignSpec> {
    (
        150.0..550.0f64,
        0.05..0.8f64,
        0.03..0.3f64,
        0usize..5,
        prop::bool::ANY,
        0.05..0.15f64,
    )
        .prop_map(|(kmh, dpsi, pct0, form, seated, rate)| CurveDesignSpec {
            form: TransitionForm::ALL[form],
            posture: if seated {
                Posture::Seated
            } else {
                Posture::Standing
            },
            max_cant_rate: rate,
            ..CurveDesignSpec::new(kmh / 3.6, dpsi, pct0)
        })
}

fn feasible(spec: &CurveDesignSpec, r: f64, lt: f64, d: f64) -> Option<f64> {
    let c = evaluate_curve(spec, r, lt, d).ok()?;
    let ok = c.meets_pct_limit
        && d >= 0.0
        && d <= spec.max_cant * (1.0 + 1e-9)
        && c.cant_rate <= spec.max_cant_rate * (1.0 + 1e-9);
    ok.then_some(c.total_length)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn minimum_length_is_feasible_and_locally_optimal(spec in spec_strategy()) {
        let d = optimise_minimum_length(&spec).unwrap();
        prop_assert!(d.pct.total <= spec.pct_limit * (1.0 + 1e-9));
        prop_assert!(d.cant >= 0.0 && d.cant <= spec.max_cant * (1.0 + 1e-9));
        prop_assert!(d.cant_rate <= spec.max_cant_rate * (1.0 + 1e-9));
        prop_assert!(d.arc_length >= -1e-9 * d.total_length);
        prop_assert!(!d.binding.is_empty());
        for dr in [-0.01, -0.002, 0.0, 0.002, 0.01] {
            for dl in [-0.01, -0.002, 0.0, 0.002, 0.01] {
                for dd in [-0.01, -0.002, 0.0, 0.002, 0.01] {
                    let (r, lt, c) = (d.radius * (1.0 + dr), d.transition_length * (1.0 + dl), d.cant * (1.0 + dd));
                    if let Some(total) = feasible(&spec, r, lt, c) {
                        prop_assert!(total >= d.total_length * (1.0 - 1e-9),
                            "({dr},{dl},{dd}) gives {total} < {}", d.total_length);
                    }
                }
            }
        }
    }

    #[test]
    fn kufver_passes_the_point_and_is_locally_optimal(spec in spec_strategy(), scale in 0.5..2.0f64) {
        let e0 = scale * setting_out_distance(3300.0, 371.52, spec.deflection, TransitionForm::Sinusoid);
        let k = optimise_kufver(&spec, e0).unwrap();
        prop_assert!((k.setting_out_distance - e0).abs() < 1e-6 * e0);
        prop_assert!(k.cant <= spec.max_cant * (1.0 + 1e-9));
        prop_assert!(k.cant_rate <= spec.max_cant_rate * (1.0 + 1e-9));
        prop_assert!(k.arc_length >= -1e-9 * k.total_length);
        // Perturb Lt, re-solve R on the same point by bisection here, scan D.
        for dl in [-0.02, -0.005, 0.005, 0.02] {
            let lt = k.transition_length * (1.0 + dl);
            let e = |r: f64| setting_out_distance(r, lt, spec.deflection, spec.form) - e0;
            let (mut lo, mut hi) = (lt / spec.deflection, 1e7);
            if e(lo) > 0.0 { continue; }
            for _ in 0..200 { let m = 0.5 * (lo + hi); if e(m) > 0.0 { hi = m } else { lo = m } }
            let r = 0.5 * (lo + hi);
            let cap = spec.max_cant.min(spec.max_cant_rate * lt / (spec.form.max_slope() * spec.speed));
            for i in 0..=100 {
                let c = evaluate_curve(&spec, r, lt, cap * i as f64 / 100.0);
                if let Ok(c) = c {
                    prop_assert!(c.pct.total >= k.pct.total * (1.0 - 1e-9));
                }
            }
        }
    }
}
