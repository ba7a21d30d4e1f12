//! Timings of the comfort and alignment functions (run with `--ignored --nocapture`; the
//! medians are printed, never asserted: the machines are shared).

use std::hint::black_box;
use std::time::Instant;

use guideway::analysis::design_tables::minimum_length_vs_speed;
use guideway::analysis::setting_out::setting_out_distance;
use guideway::analysis::{
    mean_comfort, optimise_kufver, optimise_minimum_length, pct_time_history, CurveDesignSpec,
    MeanComfortOptions, PctOptions, TransitionForm,
};

fn median_us(mut f: impl FnMut(), reps: usize) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

#[test]
#[ignore]
fn print_timings() {
    let spec = CurveDesignSpec::new(300.0 / 3.6, 0.255, 0.0914);
    let speeds: Vec<f64> = (0..7).map(|i| (200.0 + 50.0 * i as f64) / 3.6).collect();
    let e0 = setting_out_distance(3300.0, 371.52, 0.255, TransitionForm::Sinusoid);
    let t1 = median_us(|| drop(black_box(optimise_minimum_length(&spec))), 201);
    let t2 = median_us(
        || drop(black_box(minimum_length_vs_speed(&spec, &speeds))),
        51,
    );
    let t3 = median_us(|| drop(black_box(optimise_kufver(&spec, e0))), 101);
    let dt = 1e-3;
    let n = 60_000;
    let ay: Vec<f64> = (0..n).map(|i| (i as f64 * dt * 0.3).sin()).collect();
    let t4 = median_us(
        || {
            drop(black_box(pct_time_history(
                &ay,
                &ay,
                dt,
                &PctOptions::default(),
            )))
        },
        21,
    );
    let t5 = median_us(
        || {
            drop(black_box(mean_comfort(
                &ay,
                &ay,
                &ay,
                dt,
                &MeanComfortOptions::default(),
            )))
        },
        21,
    );
    println!("optimise_minimum_length: {t1:.1} µs");
    println!("minimum_length_vs_speed (7 speeds): {t2:.1} µs");
    println!("optimise_kufver: {t3:.1} µs");
    println!("pct_time_history (60 s at 1 kHz): {t4:.1} µs");
    println!("mean_comfort (3 × 60 s at 1 kHz): {t5:.1} µs");
    let k = optimise_kufver(&spec, e0).unwrap();
    println!("kufver: {k:?}");
    let m = optimise_minimum_length(&spec).unwrap();
    println!("min-length: {m:?}");
    for r in minimum_length_vs_speed(&spec, &speeds) {
        let d = r.design.unwrap();
        println!(
            "v {:.0} km/h R {:.0} Lt {:.1} D {:.2}° Cd {:.2}° Ltot {:.1} {:?}",
            r.parameter * 3.6,
            d.radius,
            d.transition_length,
            d.cant.to_degrees(),
            d.cant_deficiency.to_degrees(),
            d.total_length,
            d.binding
        );
    }
}
