//! The coupled solver on the SML straight-track study (issue 6 performance target):
//! 5 cars (545 DOFs, 1202 poles), 5 flexible spans, irregularities, dt = 2e-4 s.
//! Criterion times a 0.1 s window with the whole train on the viaduct; the full study
//! (2.18 s simulated) is timed once and printed, with its peak memory where available.

use criterion::{criterion_group, criterion_main, Criterion};
use guideway::session::Session;

const MODEL: &str =
    "preset sml\nsolver dt=2e-4 s\nprobe girder[2].mid.uz girder[2].mid.az car[2].az\n";

fn window(c: &mut Criterion) {
    let mut g = c.benchmark_group("coupled");
    g.sample_size(10);
    g.bench_function("sml_straight_5cars_0.1s_window", |b| {
        b.iter_batched(
            || {
                let mut s = Session::new();
                // Start with the train already over spans 1-3 so the window is all coupling.
                s.run_script(
                    &format!("{MODEL}set T start=250 m\nstep 1"),
                    "bench",
                    &mut |_| {},
                )
                .unwrap();
                s
            },
            |mut s| s.run_script("run for 0.1 s", "bench", &mut |_| {}).unwrap(),
            criterion::BatchSize::PerIteration,
        )
    });
    g.finish();
}

fn full_study(_c: &mut Criterion) {
    let mut s = Session::new();
    let t0 = std::time::Instant::now();
    s.run_script(&format!("{MODEL}run"), "bench", &mut |_| {})
        .unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let peak_kb = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|st| {
            st.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .map(|l| l.split_whitespace().nth(1).unwrap_or("0").to_string())
        });
    println!(
        "full SML straight study (2.18 s simulated): {wall:.2} s wall; peak memory {} MB",
        peak_kb
            .and_then(|k| k.parse::<f64>().ok())
            .map_or("n/a".into(), |k| format!("{:.0}", k / 1024.0))
    );
}

criterion_group!(benches, window, full_study);
criterion_main!(benches);
