//! One coupled step of a 5-car SML train (545 DOFs, 1202 poles) on a rigid, irregular
//! guideway at 430 km/h: body solve, gaps, coil/controller update, iterated to converge.

use criterion::{criterion_group, criterion_main, Criterion};
use guideway::track::alignment::Side;
use guideway::train::rigid_run::{RigidRun, RigidRunOptions};
use guideway::train::sml::{sml_train, SmlParams};
use guideway::train::train::{MagnetSystemSpec, Train};

fn irregularity(side: Side, s: f64) -> (f64, f64) {
    let ph = if side == Side::Left { 0.0 } else { 1.0 };
    (
        0.2e-3 * (0.7 * s + ph).sin(),
        0.3e-3 * (2.3 * s + ph).sin() + 0.1e-3 * (12.0 * s).cos(),
    )
}

fn bench_step(c: &mut Criterion) {
    let mut train = Train::build(
        &sml_train(5, &SmlParams::default()),
        &MagnetSystemSpec::default(),
    )
    .unwrap();
    let opts = RigidRunOptions {
        dt: 1e-4,
        speed: 430.0 / 3.6,
        s0: 200.0,
        ..Default::default()
    };
    let mut run = RigidRun::new(&mut train, irregularity, opts).unwrap();
    // Get past the start so the iteration count is typical.
    for _ in 0..200 {
        run.step().unwrap();
    }
    c.bench_function("sml_5car_rigid_step", |b| b.iter(|| run.step().unwrap()));
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
