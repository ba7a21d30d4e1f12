//! Scaling of the coupled solver (SML straight, flexible viaduct, dt = 2e-4 s): cost of a
//! 0.05 s window vs the number of cars (1, 5, 10 on 5 spans) and vs the number of spans
//! (5, 17, 34 with 5 cars), and the whole 17-span transition study (preset
//! sml-transition, 5 cars, flexible), timed once.
//! Criterion reports the time per window; divide by the window length for the cost per
//! simulated second. The model is built (and the viaduct factored) outside the timing.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use guideway::session::Session;
use std::time::Duration;

/// Session with the model of `setup` built and the train at `start` (one step taken so
/// that the window times only stepping).
fn prepared(setup: &str) -> Session {
    let mut s = Session::new();
    s.run_script(&format!("{setup}\nstep 1"), "bench", &mut |_| {})
        .unwrap();
    s
}

/// SML straight with `cars` cars over `spans` spans; the route is the preset's approach
/// and exit (383.84 m for 5 spans of 24.768 m) plus the added spans.
fn straight(cars: usize, spans: usize) -> String {
    let length = 383.84 + (spans as f64 - 5.0) * 24.768;
    format!(
        "preset sml\nsolver dt=2e-4 s\nset T cars={cars}\nset V spans={spans}\n\
         set sml_straight[1] length={length} m\n\
         probe girder[2].mid.uz car[1].az\nset T start=250 m"
    )
}

fn time_window(c: &mut Criterion, group: &str, cases: &[(String, String)], window: &str) {
    let mut g = c.benchmark_group(group);
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (name, setup) in cases {
        g.bench_function(name, |b| {
            b.iter_batched(
                || prepared(setup),
                |mut s| {
                    s.run_script(&format!("run for {window}"), "bench", &mut |_| {})
                        .unwrap()
                },
                BatchSize::PerIteration,
            )
        });
    }
    g.finish();
}

fn vs_cars(c: &mut Criterion) {
    let cases: Vec<_> = [1, 5, 10]
        .iter()
        .map(|&n| (format!("{n}cars_5spans_0.05s"), straight(n, 5)))
        .collect();
    time_window(c, "scaling_cars", &cases, "0.05 s");
}

fn vs_spans(c: &mut Criterion) {
    let cases: Vec<_> = [5, 17, 34]
        .iter()
        .map(|&n| (format!("5cars_{n}spans_0.05s"), straight(5, n)))
        .collect();
    time_window(c, "scaling_spans", &cases, "0.05 s");
}

/// The transition study as a user runs it (preset sml-transition: 5 cars, 17 flexible
/// spans, irregularities, from the straight approach until the train has left, 6.6 s
/// simulated), timed once: a criterion loop of it would take many minutes.
fn transition(_c: &mut Criterion) {
    let mut s = Session::new();
    let t0 = std::time::Instant::now();
    s.run_script(
        "preset sml-transition\nprobe girder[8].mid.uz car[2].az car[2].roll_abs",
        "bench",
        &mut |_| {},
    )
    .unwrap();
    let build = t0.elapsed().as_secs_f64();
    let t0 = std::time::Instant::now();
    s.run_script("run", "bench", &mut |_| {}).unwrap();
    let w = t0.elapsed().as_secs_f64();
    println!(
        "sml-transition (5 cars, 17 flexible spans, 6.6 s simulated): model {build:.2} s; \
         run (viaduct build, factorisation and stepping) {w:.1} s wall"
    );
}

criterion_group!(benches, vs_cars, vs_spans, transition);
criterion_main!(benches);
