//! Track benchmarks: irregularity field queries (the solver asks for every pole each
//! step) and route geometry evaluation.

use criterion::{criterion_group, criterion_main, Criterion};
use guideway::track::presets::{sml_full_curve, sml_transition};
use guideway::track::*;
use std::hint::black_box;

fn irregularity(c: &mut Criterion) {
    let field = IrregularityField::build(&IrregularitySpec::sml(1), 0.0, 600.0).unwrap();
    let positions: Vec<f64> = (0..1000).map(|i| 50.0 + 0.4137 * i as f64).collect();
    let mut out = vec![0.0; positions.len()];
    c.bench_function("irregularity field: 1000 positions x 4 profiles", |b| {
        b.iter(|| {
            for p in Profile::ALL {
                field.values_into(p, black_box(&positions), &mut out);
                black_box(&out);
            }
        })
    });
    c.bench_function("irregularity field: build SML 600 m", |b| {
        b.iter(|| {
            IrregularityField::build(black_box(&IrregularitySpec::sml(1)), 0.0, 600.0).unwrap()
        })
    });
}

fn geometry(c: &mut Criterion) {
    let route = Route::build(&sml_full_curve(100.0, 100.0).unwrap()).unwrap();
    let positions: Vec<f64> = (0..1000).map(|i| 1.3 * i as f64).collect();
    c.bench_function("route: 1000 TrackPoints (SML full curve)", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &s in &positions {
                acc += route.point(black_box(s)).centreline.y;
            }
            acc
        })
    });
    let transition = Route::build(&sml_transition(0.0)).unwrap();
    c.bench_function(
        "frame: 1000 inner-rail trajectory frames (SML transition)",
        |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for i in 0..1000 {
                    let s = 0.42 * i as f64;
                    acc += TrajectoryFrame::at(
                        &transition,
                        FrameOrigin::InnerRail,
                        black_box(s),
                        83.3,
                        0.0,
                    )
                    .omega_dot
                    .x;
                }
                acc
            })
        },
    );
}

criterion_group!(benches, irregularity, geometry);
criterion_main!(benches);
