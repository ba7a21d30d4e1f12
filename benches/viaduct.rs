//! Viaduct benchmarks: assembly + first 100 modes of a 17-span SML viaduct (rails on
//! brackets, elastic bearings, piers), and one coupled-style time step (trial, rail states
//! under every pole, commit) with 1,000 moving pole forces on the modal path; the shell
//! span build and direct step; the substructured shell viaduct (reduce one span, one
//! step with 1202 poles on 5 spans).

use criterion::{criterion_group, criterion_main, Criterion};
use guideway::track::{Side, StraightAlignment};
use guideway::viaduct::modal::ModeTarget;
use guideway::viaduct::modal_stepper::{ModalOptions, ModalStepper};
use guideway::viaduct::newmark_direct::DirectNewmark;
use guideway::viaduct::stepper::{StepOptions, Stepper};
use guideway::viaduct::*;
use std::hint::black_box;
use std::sync::Arc;

fn route() -> StraightAlignment {
    StraightAlignment {
        length: 17.0 * 24.768,
        gauge: 2.24,
    }
}

fn assembly_and_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("viaduct");
    g.sample_size(10);
    g.bench_function("build_17_spans", |b| {
        b.iter(|| Viaduct::build(black_box(&ViaductSpec::sml(17)), &route()).unwrap())
    });
    g.bench_function("build_and_100_modes_17_spans", |b| {
        b.iter(|| {
            let v = Viaduct::build(black_box(&ViaductSpec::sml(17)), &route()).unwrap();
            v.modes(ModeTarget::Count(100)).unwrap()
        })
    });
    g.finish();
}

/// 500 poles per side at 0.258 m pitch (≈ 5 cars), front at `front` m.
fn poles(front: f64) -> Vec<RailLoad> {
    let mut out = Vec::with_capacity(1000);
    for k in 0..500 {
        let s = front - 0.258 * k as f64;
        for side in [Side::Left, Side::Right] {
            out.push(RailLoad {
                side,
                s,
                fy: 50.0,
                fz: -2809.7,
            });
        }
    }
    out
}

fn modal_step(c: &mut Criterion) {
    let v = Arc::new(Viaduct::build(&ViaductSpec::sml(17), &route()).unwrap());
    let modes = v.modes(ModeTarget::Count(100)).unwrap();
    let opts = ModalOptions {
        step: StepOptions::new(1e-4),
        cutoff: ModeTarget::Count(100),
        static_correction: false,
    };
    let mut st = ModalStepper::with_modes(v.clone(), modes, opts).unwrap();
    let mut loads = poles(200.0);
    let mut points: Vec<(Side, f64)> = loads.iter().map(|l| (l.side, l.s)).collect();
    let mut states = Vec::with_capacity(1000);
    c.bench_function("modal_step_1000_poles_100_modes", |b| {
        b.iter(|| {
            // 430 km/h × 1e-4 s
            for (l, p) in loads.iter_mut().zip(points.iter_mut()) {
                l.s += 0.012;
                p.1 += 0.012;
            }
            st.trial(&loads).unwrap();
            st.rail_states(&points, &mut states);
            st.commit();
            black_box(&states);
        })
    });
}

fn direct_step(c: &mut Criterion) {
    let v = Arc::new(Viaduct::build(&ViaductSpec::sml(17), &route()).unwrap());
    let mut st = DirectNewmark::new(v, StepOptions::new(1e-4)).unwrap();
    let mut loads = poles(200.0);
    let mut points: Vec<(Side, f64)> = loads.iter().map(|l| (l.side, l.s)).collect();
    let mut states = Vec::with_capacity(1000);
    let mut g = c.benchmark_group("viaduct");
    g.sample_size(20);
    g.bench_function("direct_step_1000_poles_17_spans", |b| {
        b.iter(|| {
            for (l, p) in loads.iter_mut().zip(points.iter_mut()) {
                l.s += 0.012;
                p.1 += 0.012;
            }
            st.trial(&loads).unwrap();
            st.rail_states(&points, &mut states);
            st.commit();
            black_box(&states);
        })
    });
    g.finish();
}

/// One SML span with the shell box girder (default mesh: 0.35 m across, 0.387 m along):
/// building it, and building plus factoring K (the static-correction / direct-step cost).
fn shell_span(c: &mut Criterion) {
    let mut spec = ViaductSpec::sml(1);
    spec.girder = GirderSpec::Shell(guideway::viaduct::shell::BoxSection::sml());
    let one = StraightAlignment {
        length: 24.768,
        gauge: 2.24,
    };
    let mut g = c.benchmark_group("viaduct_shell");
    g.sample_size(10);
    g.bench_function("build_sml_shell_span", |b| {
        b.iter(|| Viaduct::build(black_box(&spec), &one).unwrap())
    });
    g.bench_function("build_and_factor_sml_shell_span", |b| {
        b.iter(|| {
            let v = Viaduct::build(black_box(&spec), &one).unwrap();
            v.k.cholesky("K").unwrap()
        })
    });
    // One direct Newmark step (trial + commit) with two bracket-area poles loaded.
    let v = Arc::new(Viaduct::build(&spec, &one).unwrap());
    let mut st = DirectNewmark::new(v, StepOptions::new(1e-4)).unwrap();
    let loads: Vec<RailLoad> = [Side::Left, Side::Right]
        .map(|side| RailLoad {
            side,
            s: 12.0,
            fy: 0.0,
            fz: -1.0e3,
        })
        .to_vec();
    g.bench_function("direct_step_sml_shell_span", |b| {
        b.iter(|| {
            st.trial(black_box(&loads)).unwrap();
            st.commit();
        })
    });
    g.finish();
}

/// The substructured shell viaduct: building and reducing one SML shell span (fine mesh,
/// 1.5 kHz cut-off; the cache is cleared before each sample so the reduction is really
/// computed), and one coupled-style step (trial twice, rail states, commit) with 1202
/// poles on 5 shell spans (one shared reduction).
fn substructure(c: &mut Criterion) {
    use guideway::viaduct::substructure::cache::clear_cache;
    use guideway::viaduct::substructure::stepper::{SubstructureOptions, SubstructureStepper};
    let shell = GirderSpec::Shell(guideway::viaduct::shell::BoxSection::sml());
    let mut one = ViaductSpec::sml(1);
    one.girder = shell;
    let r1 = StraightAlignment {
        length: 24.768,
        gauge: 2.24,
    };
    let mut g = c.benchmark_group("viaduct_substructure");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(60));
    g.bench_function("build_and_reduce_sml_shell_span", |b| {
        b.iter(|| {
            clear_cache();
            let v = Arc::new(Viaduct::build(black_box(&one), &r1).unwrap());
            SubstructureStepper::new(v, SubstructureOptions::new(2e-4)).unwrap()
        })
    });
    let mut five = ViaductSpec::sml(5);
    five.girder = shell;
    let r5 = StraightAlignment {
        length: 5.0 * 24.768,
        gauge: 2.24,
    };
    let v = Arc::new(Viaduct::build(&five, &r5).unwrap());
    let mut st = SubstructureStepper::new(v, SubstructureOptions::new(2e-4)).unwrap();
    // 601 poles per side (the 1202 of 5 SML cars), 0.2 m apart so that all stay on the spans.
    let mut loads: Vec<RailLoad> = (0..601)
        .flat_map(|k| {
            [Side::Left, Side::Right].map(|side| RailLoad {
                side,
                s: 123.0 - 0.2 * k as f64,
                fy: 50.0,
                fz: -2809.7,
            })
        })
        .collect();
    let mut points: Vec<(Side, f64)> = loads.iter().map(|l| (l.side, l.s)).collect();
    let mut states = Vec::with_capacity(loads.len());
    g.measurement_time(std::time::Duration::from_secs(10));
    g.sample_size(20);
    g.bench_function("substructure_step_1202_poles_5_shell_spans", |b| {
        b.iter(|| {
            // 430 km/h × 2e-4 s, kept on the spans.
            for (l, p) in loads.iter_mut().zip(points.iter_mut()) {
                l.s = (l.s + 0.024 - 1.0).rem_euclid(122.0) + 1.0;
                p.1 = l.s;
            }
            st.trial(&loads).unwrap();
            st.rail_states(&points, &mut states);
            st.trial(&loads).unwrap();
            st.rail_states(&points, &mut states);
            st.commit();
            black_box(&states);
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    assembly_and_modes,
    modal_step,
    direct_step,
    shell_span,
    substructure
);
criterion_main!(benches);
