//! `run`, `run for T`, `step N`: build the coupled simulation from the model and advance
//! it. The simulation stays alive between commands so a run can be paused, inspected and
//! continued; it is rebuilt when the model has changed.

use super::super::build;
use super::super::{format, Fail, OutLine, Session};
use super::args::{number_of, Args};
use super::CommandSpec;
use crate::lang::ast::{Command, Value};
use crate::lang::{parse_value, CommandError};
use crate::model::{Kind, Model, Object};
use crate::run_control::RunControl;
use crate::session::channel_names::{resolve, PathSeg};
use crate::sim::{ChannelDef, Coupling, SimError, SimOptions, Simulation};
use crate::track::{FrameOrigin, IrregularityField, Route, RouteSpec};
use crate::units::Dim;
use crate::viaduct::modal::Poll;

pub static SPECS: &[CommandSpec] = &[
    CommandSpec {
        name: "run",
        synopsis: "run [for T | restart]",
        help: "Run the coupled train-viaduct simulation of the active train, route, viaduct, irregularity and solver settings: from the static equilibrium on the rigid approach until the train has left the modelled spans (or for the solver's duration). 'run' after 'step' or 'run for' continues that run to its end (same model); once a run has ended, or the model changed, 'run' starts a new one from t = 0, and 'run restart' always does. 'run for T' (T > 0) advances the current run by T (starting one if needed). 'run for' and 'step' stop at the run's end (solver duration, or the train leaving the spans). Ctrl-C stops at the current step and keeps what was computed. Probed channels (probe …) are recorded; without probes a default set is. On a curved route every body moves relative to its own track frame (trajectory coordinates; the route's origin= key picks centreline or inner-rail frames); a train that starts on a curve first settles there with the curve loads ramped in. Absolute and track channels: car[i].ay_abs az_abs roll_abs roll_rate_abs hd rhd hd_dyn rhd_dyn cant.",
        example: "run",
        run: run,
    },
    CommandSpec {
        name: "step",
        synopsis: "step N",
        help: "Advance the current run by N time steps (starting one if needed; never past the run's end, see run), then inspect it with print/plot and continue with step, run for, or run (to the end).",
        example: "step 200",
        run: step,
    },
];

/// A simulation in progress and the model it was built from.
pub struct ActiveRun {
    pub sim: Simulation,
    pub model: Model,
    pub t_end: f64,
    /// Time the train settled at its start position on a curve before t = 0, s.
    pub settled: Option<f64>,
}

/// Along-train offsets of the rearmost and the foremost pole, m (the train occupies
/// s_ref + x_min … s_ref + x_max).
fn pole_extent(train: &crate::train::train::Train) -> (f64, f64) {
    let xs = train.poles.iter().map(|p| p.x);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    (lo, hi)
}

fn need<'a>(model: &'a Model, kind: Kind) -> Result<&'a Object, CommandError> {
    model.active(kind).ok_or_else(|| {
        CommandError::new(format!("no {kind} is defined")).hint(format!(
            "define one (help {kind}) or load a preset: preset sml"
        ))
    })
}

fn channel_defs(
    model: &Model,
    train: &crate::train::train::Train,
    viaduct: Option<&crate::viaduct::Viaduct>,
    spans: usize,
    cars: usize,
) -> Result<Vec<ChannelDef>, CommandError> {
    let probed: Vec<String> = model.probes.iter().map(|p| p.channel.clone()).collect();
    let resolve_one = |n: &String| {
        parse_channel(n).and_then(|segs| {
            resolve(n, &segs, train, viaduct).map_err(|e| {
                CommandError::new(e).hint("help channels; probe remove CHANNEL drops a probe")
            })
        })
    };
    if !probed.is_empty() {
        return probed.iter().map(resolve_one).collect();
    }
    // The default set: whatever of it this model has (a custom vehicle may have no
    // car bodies or SML magnets).
    let mut names = Vec::new();
    for c in 1..=cars {
        names.extend(["az", "ay", "roll_rate", "uz"].map(|q| format!("car[{c}].{q}")));
    }
    if viaduct.is_some() {
        for n in 1..=spans {
            names.extend(["uz", "az"].map(|q| format!("girder[{n}].mid.{q}")));
        }
    }
    names.extend(["gap", "force"].map(|q| format!("magnet[4].lev.left.{q}")));
    Ok(names.iter().filter_map(|n| resolve_one(n).ok()).collect())
}

/// A channel name → path segments with numeric indices.
pub(super) fn parse_channel(name: &str) -> Result<Vec<PathSeg>, CommandError> {
    let v = parse_value(name)
        .map_err(|e| CommandError::new(format!("bad channel '{name}': {}", e.message)))?;
    let Value::Path(p) = v.node else {
        return Err(CommandError::new(format!("bad channel '{name}'")));
    };
    p.segments
        .iter()
        .map(|s| {
            let index = s
                .index
                .iter()
                .map(|i| match &i.node {
                    Value::Number(n) if n.integer => Ok(n.si as i64),
                    _ => Err(CommandError::new(format!(
                        "'{name}': indices are whole numbers"
                    ))),
                })
                .collect::<Result<Vec<_>, _>>()?;
            let arg = match s.call.as_deref() {
                Some([a]) => Some(number_of(a, Dim::LENGTH, "at")?),
                Some(_) => {
                    return Err(CommandError::new(format!(
                        "'{name}': at() takes one length"
                    )))
                }
                None => None,
            };
            Ok(PathSeg {
                name: s.name.clone(),
                index,
                arg,
            })
        })
        .collect()
}

/// Settling at the start position on a curve: ramp of the curve loads, longest
/// settling, s, and the DOF velocity below which the train counts as settled, m/s, rad/s.
const SETTLE_RAMP: f64 = 3.0;
const SETTLE_MAX: f64 = 4.0;
const SETTLE_TOL: f64 = 1e-4;

/// Fewer samples than this make a run's statistics meaningless: warned about.
const MIN_SAMPLES: usize = 50;

/// Check everything a run needs (train, route, viaduct geometry, irregularity, channels,
/// the stepper's refusals) without the expensive part, the viaduct's time stepper: what
/// `check` does for `run`.
fn check_run(model: &Model) -> Result<(), CommandError> {
    build_run_or_check(model, false, true, &mut |_, _| true).map(drop)
}

/// Build a fresh simulation from the model; a modal stepper's mode solve reports to
/// `poll` (basis size, model size) and stops when it returns false.
fn build_run(model: &Model, settle: bool, poll: Poll<'_>) -> Result<ActiveRun, CommandError> {
    build_run_or_check(model, settle, false, poll)?.ok_or_else(|| CommandError::new("no run built"))
}

fn build_run_or_check(
    model: &Model,
    settle: bool,
    check_only: bool,
    poll: Poll<'_>,
) -> Result<Option<ActiveRun>, CommandError> {
    let t_obj = need(model, Kind::Train)?;
    let solver = model.get(crate::model::SOLVER);
    // No solver or controller object: the key table's defaults, as for a defined one
    // (every key read below has one).
    let unset_solver = crate::model::Object::new(Kind::Solver, crate::model::SOLVER);
    let unset_controller = crate::model::Object::new(Kind::Controller, "default");
    let solver_keys = solver.unwrap_or(&unset_solver);
    let sget = |k: &str| solver_keys.value(k);
    let sf = |k: &str| build::key_num(solver_keys, k);
    let coupling = match solver_keys.word("coupling").as_deref() {
        Some("rigid") => Coupling::Rigid,
        Some("moving-force") => Coupling::MovingForce,
        _ => Coupling::Flexible,
    };
    let scheme = build::scheme::of(solver)?;
    let train = build::train::build(model, t_obj)?;
    let key = |k: &str| build::key_num(t_obj, k);
    let (cars, v, accel) = (key("cars") as usize, key("speed"), key("accel"));
    let viaduct_obj = if coupling == Coupling::Rigid {
        None
    } else {
        Some(need(model, Kind::Viaduct)?)
    };
    let route = match model.active(Kind::Route) {
        Some(r) => build::route::build(r)?,
        None => Route::build(&RouteSpec::new(crate::track::SML_GAUGE).straight(10_000.0))
            .map_err(|e| CommandError::new(e.to_string()))?,
    };
    let origin = match model
        .active(Kind::Route)
        .and_then(|r| r.value("origin"))
        .and_then(|v| v.as_word().map(str::to_string))
        .as_deref()
    {
        Some("inner-rail") => FrameOrigin::InnerRail,
        _ => FrameOrigin::Centreline,
    };
    let curved = model
        .active(Kind::Route)
        .is_some_and(|r| r.sections.iter().any(|s| s.clause != "straight"));
    let (x_min, x_max) = pole_extent(&train);
    // A rigid run still passes over the spans of a defined viaduct (start and end).
    let (span_start, span_end, spans) = match viaduct_obj.or(model.active(Kind::Viaduct)) {
        Some(o) => {
            let s = build::viaduct::spec(o)?;
            let n = if viaduct_obj.is_some() { s.spans } else { 0 };
            (s.start, s.start + s.length(), n)
        }
        None => (50.0, 50.0 + 5.0 * 24.768, 0),
    };
    let s_start = t_obj.f64("start").unwrap_or(span_start - x_max - 0.5);
    if v <= 0.0 && sget("duration").is_none() {
        return Err(
            CommandError::new(format!("train {} has no speed", t_obj.name)).hint(format!(
                "set {} speed=430 km/h, or give solver duration=…",
                t_obj.name
            )),
        );
    }
    let t_end = match sget("duration").and_then(|d| d.as_f64()) {
        Some(d) => d,
        None => (span_end - x_min - s_start) / v.max(1e-9) + 0.1,
    };
    let dt = sf("dt");
    let record = sf("record");
    if record * dt >= t_end {
        return Err(CommandError::new(format!(
            "solver record={record} keeps one sample every {} s, but the run lasts {} s: it would record only the start",
            format::num(record * dt),
            format::num(t_end)
        ))
        .hint(format!(
            "record=N keeps every N-th step of dt = {} s: choose N below {}",
            format::num(dt),
            (t_end / dt).floor()
        )));
    }
    let controller = t_obj.word("controller").and_then(|c| model.get(&c));
    let h0 = build::key_num(controller.unwrap_or(&unset_controller), "h0");
    let opts = SimOptions {
        scheme,
        dt,
        speed: v,
        accel,
        s_start,
        // `tol` is relative to the nominal gap h0 of the train's controller.
        tolerance: sf("tol") * h0,
        max_iterations: sf("max_iter") as usize,
        coupling,
        record_every: record as usize,
        step_ahead: solver_keys.word("ahead").as_deref() != Some("off"),
        ..SimOptions::default()
    };
    let viaduct = match viaduct_obj {
        Some(o) => Some(build::viaduct::build(o, &route)?),
        None => None,
    };
    if check_only {
        if let (Some(o), Some(vd)) = (viaduct_obj, &viaduct) {
            build::viaduct::check_stepper(o, vd, scheme)?;
        }
        let spans = viaduct_obj.map_or(0, |_| spans);
        channel_defs(model, &train, viaduct.as_deref(), spans, cars)?;
        return Ok(None);
    }
    let stepper = match (viaduct_obj, &viaduct) {
        (Some(o), Some(vd)) => Some(build::viaduct::stepper(o, vd.clone(), dt, scheme, poll)?),
        _ => None,
    };
    let irregularity = match model.active(Kind::Irregularity) {
        Some(o) => match build::irregularity::spec(o)? {
            Some(spec) => {
                let s_end = s_start + v * t_end + 0.5 * accel * t_end * t_end;
                let (a, b) = (s_start + x_min - 1.0, s_end + x_max + 1.0);
                Some(
                    IrregularityField::build(&spec, a, b)
                        .map_err(|e| CommandError::new(format!("irregularity {}: {e}", o.name)))?,
                )
            }
            None => None,
        },
        None => None,
    };
    let channels = channel_defs(model, &train, viaduct.as_deref(), spans, cars)?;
    // Straight routes take the plain path (every frame identity: the same numbers).
    let sim = if curved {
        Simulation::on_route(train, stepper, irregularity, opts, channels, route, origin)
    } else {
        Simulation::new(train, stepper, irregularity, opts, channels)
    }
    .map_err(|e| CommandError::new(e.to_string()))?;
    // A train that starts on a curve first settles there (quasi-static start).
    let mut sim = sim;
    let settled = if settle && sim.starts_on_curve() {
        Some(
            sim.settle(SETTLE_RAMP, SETTLE_MAX, SETTLE_TOL)
                .map_err(|e| CommandError::new(format!("settling on the curve: {e}")))?,
        )
    } else {
        None
    };
    Ok(Some(ActiveRun {
        sim,
        model: model.clone(),
        t_end,
        settled,
    }))
}

/// The active run, rebuilt if the model changed since it was built.
fn ensure_run(s: &mut Session, fresh: bool, out: &mut Vec<OutLine>) -> Result<(), CommandError> {
    let stale = s
        .active_run
        .as_ref()
        .is_none_or(|r| r.model != s.state.model);
    if fresh || stale {
        if s.active_run.is_some() && stale {
            out.push(OutLine::Info(
                "the model changed: starting a new run".into(),
            ));
        }
        // Only a modal stepper's mode solve polls: its progress is the basis size.
        let cancel = s.cancel.clone();
        let progress = &mut s.progress;
        let mut started = false;
        let mut poll = |dim: usize, n: usize| {
            if !started {
                progress.start("modes of the viaduct", n as f64);
                started = true;
            }
            progress.update(dim as f64);
            !cancel.is_cancelled()
        };
        let run = build_run(&s.state.model, true, &mut poll);
        if started {
            s.progress.finish();
        }
        let run = run?;
        let every = run.sim.opts.record_every.max(1) as f64 * run.sim.opts.dt;
        let samples = (run.t_end / every).floor() as usize + 1;
        if samples < MIN_SAMPLES {
            out.push(OutLine::Warning(format!(
                "solver record= keeps one sample every {} s: this run records only {samples} samples, too few to resolve peaks or spectra",
                format::num(every)
            )));
        }
        if let Some(note) = super::shell_step_note::coarse_shell_step(&run) {
            out.push(OutLine::Note(note));
        }
        if let Some(t) = run.settled {
            out.push(OutLine::Info(format!(
                "the train starts on a curve: it settled there for {} s before t = 0 (curve loads ramped in, frames at the start speed, not moving along)",
                format::num(t)
            )));
        }
        s.active_run = Some(run);
    }
    Ok(())
}

/// Advance the active run to `t_end`, keeping results on any stop.
fn advance(s: &mut Session, t_end: f64, out: &mut Vec<OutLine>) -> Result<(), Fail> {
    let cancel = s.cancel.clone();
    let run = s.active_run.as_mut().expect("ensured");
    let started = std::time::Instant::now();
    let t0 = run.sim.time();
    let mut control = RunControl {
        cancel,
        progress: s.progress.as_mut(),
    };
    let result = run.sim.run_until(t_end, &mut control);
    let wall = started.elapsed().as_secs_f64();
    let group = run.sim.snapshot();
    let stats = run.sim.stats();
    let t = run.sim.time();
    s.state.channels.insert(group);
    out.push(OutLine::Info(format!(
        "t = {} s ({} simulated in {} s wall); coupling iterations per step: mean {}, max {}, viaduct solves per step {}, residual ≤ {} m",
        format::num(t),
        format::num(t - t0),
        format::num(wall),
        format::num(stats.mean_iterations),
        stats.max_iterations,
        format::num(stats.mean_solves),
        format::num(stats.max_residual)
    )));
    match result {
        Ok(()) => Ok(()),
        Err(SimError::Cancelled { time }) => {
            out.push(OutLine::Warning(format!(
                "run cancelled at t = {} s; the results so far are kept ('run for' continues)",
                format::num(time)
            )));
            Ok(())
        }
        Err(e) => {
            let what = stop_message(&e, &run.sim.train);
            s.keep_on_error = true;
            s.active_run = None;
            Err(CommandError::new(format!("the run stopped: {what}"))
                .hint("the channels up to that time are kept: plot or print them")
                .into())
        }
    }
}

/// How `run` treats a simulation already in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RunMode {
    /// `run`: continue an unfinished run of the same model to its end, else start anew.
    ToEnd,
    /// `run restart`: always a new run from t = 0.
    Restart,
    /// `run for T`: advance the current run (starting one if needed) by T.
    For(f64),
}

fn run_mode(args: &Args<'_>) -> Result<RunMode, CommandError> {
    match args.values.as_slice() {
        [] => Ok(RunMode::ToEnd),
        [w] if w.node.word() == Some("restart") => Ok(RunMode::Restart),
        [w, t] if w.node.word() == Some("for") => {
            let d = number_of(t, Dim::TIME, "for")?;
            if !(d > 0.0 && d.is_finite()) {
                return Err(CommandError::at(t.span, "'run for' needs a positive time")
                    .hint("e.g. run for 0.5 s; 'run restart' starts again from t = 0"));
            }
            Ok(RunMode::For(d))
        }
        [w] if w.node.word() == Some("for") => {
            Err(CommandError::at(args.end, "run for how long?").hint("e.g. run for 0.5 s"))
        }
        [x, ..] => {
            Err(CommandError::at(x.span, "unexpected value")
                .hint("run, run for 0.5 s, or run restart"))
        }
    }
}

/// Whether the active run (if any) can be continued: same model, not at its end.
fn continuable(s: &Session) -> Option<(f64, f64)> {
    let r = s.active_run.as_ref()?;
    let t = r.sim.time();
    (r.model == s.state.model && t < r.t_end - 0.5 * r.sim.opts.dt).then_some((t, r.t_end))
}

/// Clamp a target time to the end of the run, saying so.
fn clamp_to_end(s: &Session, target: f64, out: &mut Vec<OutLine>) -> Result<f64, CommandError> {
    let run = s.active_run.as_ref().expect("ensured");
    let (t, end) = (run.sim.time(), run.t_end);
    if t >= end - 0.5 * run.sim.opts.dt {
        return Err(CommandError::new(format!(
            "the run has reached its end at t = {} s",
            format::num(end)
        ))
        .hint("'run' or 'run restart' starts a new one from t = 0; a longer run needs solver duration=…"));
    }
    if target > end {
        out.push(OutLine::Warning(format!(
            "the run ends at t = {} s ({}): stopped there",
            format::num(end),
            end_reason(&s.state.model)
        )));
        return Ok(end);
    }
    Ok(target)
}

fn end_reason(model: &Model) -> &'static str {
    let has_duration = model
        .get(crate::model::SOLVER)
        .is_some_and(|o| o.value("duration").is_some());
    if has_duration {
        "solver duration"
    } else {
        "the train has left the modelled spans; solver duration=… sets another end"
    }
}

/// The stop message, with pole numbers as the channels count them (`pole[p]` from 1)
/// and the magnet channel the pole belongs to.
fn stop_message(e: &SimError, train: &crate::train::train::Train) -> String {
    use crate::train::error::TrainError;
    let (pole, verb, gap, limit, time) = match e {
        SimError::Train(TrainError::GapClosed {
            time,
            pole,
            gap,
            limit,
        }) => (*pole, "closed below", gap, limit, time),
        SimError::Train(TrainError::GapOpened {
            time,
            pole,
            gap,
            limit,
        }) => (*pole, "opened beyond", gap, limit, time),
        other => return other.to_string(),
    };
    let magnet = train
        .magnets
        .iter()
        .find(|m| m.poles.contains(&pole))
        .and_then(|m| {
            let mut parts = m.name.rsplitn(2, '.');
            let index = parts.next()?;
            let kind_side = parts.next()?;
            Some(format!(" of magnet[{index}].{kind_side}"))
        })
        .unwrap_or_default();
    format!(
        "the gap of pole[{}]{magnet} {verb} the limit at t = {} s (h = {} m, limit {} m)",
        pole + 1,
        format::num(*time),
        format::num(*gap),
        format::num(*limit)
    )
}

pub fn run(
    s: &mut Session,
    cmd: &Command,
    _line: &str,
    out: &mut Vec<OutLine>,
) -> Result<(), Fail> {
    let args = Args::new(cmd, &[])?;
    let mode = run_mode(&args)?;
    if s.dry_run {
        check_run(&s.state.model)?;
        return Ok(());
    }
    let resume = continuable(s);
    match (mode, resume) {
        (RunMode::ToEnd, Some((t, end))) => {
            out.push(OutLine::Info(format!(
                "continuing the run from t = {} s to its end at t = {} s ('run restart' starts again from t = 0)",
                format::num(t),
                format::num(end)
            )));
        }
        (RunMode::ToEnd | RunMode::Restart, _) => {
            if s.active_run.is_some() && mode == RunMode::Restart {
                out.push(OutLine::Info("starting a new run from t = 0".into()));
            }
            ensure_run(s, true, out)?;
        }
        (RunMode::For(_), _) => ensure_run(s, false, out)?,
    }
    let run = s.active_run.as_ref().expect("ensured");
    let target = match mode {
        RunMode::For(d) => clamp_to_end(s, run.sim.time() + d, out)?,
        _ => run.t_end,
    };
    advance(s, target, out)
}

pub fn step(
    s: &mut Session,
    cmd: &Command,
    _line: &str,
    out: &mut Vec<OutLine>,
) -> Result<(), Fail> {
    let args = Args::new(cmd, &[])?;
    let n = match args.values.as_slice() {
        [v] => match &v.node {
            Value::Number(n) if n.integer && n.si >= 1.0 && n.si <= 1e9 => n.si as usize,
            _ => {
                return Err(CommandError::at(
                    v.span,
                    "step takes a whole number of steps (1 or more)",
                )
                .hint("step 200")
                .into())
            }
        },
        [] => {
            return Err(CommandError::at(args.end, "step how many?")
                .hint("step 200")
                .into())
        }
        [_, extra, ..] => {
            return Err(CommandError::at(extra.span, "step takes one number")
                .hint("step 200")
                .into())
        }
    };
    if s.dry_run {
        check_run(&s.state.model)?;
        return Ok(());
    }
    ensure_run(s, false, out)?;
    let run = s.active_run.as_ref().expect("ensured");
    let target = run.sim.time() + (n as f64 - 0.25) * run.sim.opts.dt;
    let target = clamp_to_end(s, target, out)?;
    advance(s, target, out)
}
