//! `sweep OBJ.KEY VALUES -> OUTPUT, …`: the same study run once per value of one key,
//! each on its own copy of the model, collecting scalar results (statistics of channels)
//! into a table, channels (`NAME.y1` … against the swept value), a CSV file and a plot.
//!
//! Runs are independent, so they go in parallel (rayon) and the rows come back in value
//! order whatever the thread count. `shard=K shards=N` runs the K-th of N contiguous blocks of
//! the values (one job per machine); `sweep merge "a.csv" "b.csv" … to "all.csv"` joins
//! the shards' CSV files back into one table, sorted by the swept value.

use super::super::value::convert;
use super::super::{define as def, format, Fail, OutLine, Session};
use super::args::path_of;
use super::query::{evaluate, stat_request, StatRequest};
use super::sink::{Content, OutputFile};
use super::CommandSpec;
use crate::channel::{ChannelGroup, Series};
use crate::lang::ast::{Command, Item, Number, Span, Spanned, Value};
use crate::lang::{parse_command, CommandError};
use crate::model::{spec, KeySpec, Kind, Model, Param};
use crate::output::{Figure, Line, VLine};
use crate::run_control::CancelToken;
use crate::units::{preferred_unit, Dim};
use indexmap::IndexMap;
use rayon::prelude::*;
use std::sync::Arc;

pub static SPECS: &[CommandSpec] = &[CommandSpec {
    name: "sweep",
    synopsis: "sweep OBJ.KEY VALUES -> [STAT] CHANNEL, … [to \"F.csv\"] [plot=\"F.svg\" [mark=V]] [shard=K shards=N] [name=N] | sweep OBJ KEY=[…] -> … | sweep merge \"A.csv\" \"B.csv\" … to \"F.csv\"",
    help: "Run the simulation once per value of one key (OBJ.KEY, OBJ[i].KEY for a route section or a vehicle clause, or OBJ KEY=[list]), each on a copy of the model, and collect statistics of channels (max, min, max abs, rms, mean, 'CH at T', with from/to windows). VALUES: a range 50..150 m/s step 10 m/s, a list [rigid, flexible] or one value. Prints a table, keeps the results as channels NAME.y1, NAME.y2 … over the swept value (NAME defaults to sweep: 'expect max sweep.y1 …'), writes a CSV (to \"F.csv\") and a plot of every output (plot=\"F.svg\"; mark=[V, …] draws vertical lines at swept values, e.g. a critical speed). Runs go in parallel; the table is in value order. A run that fails gives NaN and a warning. To split a sweep across machines run the same line with shard=1 shards=4 … shard=4 shards=4 and a CSV file each, then 'sweep merge \"s1.csv\" … \"s4.csv\" to \"all.csv\"'.",
    example: "sweep T.speed 50..150 m/s step 10 m/s -> max abs girder[1].mid.uz to \"results/daf.csv\"",
    run: sweep,
}];

/// Options of a sweep line (key=value pairs that are not the swept key).
const OPTIONS: &[&str] = &["shard", "shards", "name", "plot", "mark"];

/// The key being swept and where it lives.
struct Target {
    object: String,
    section: Option<usize>,
    key: &'static KeySpec,
    label: String,
}

/// One value of the sweep: what is stored, what is shown, the abscissa.
struct Point {
    value: Spanned<Value>,
    text: String,
    x: f64,
}

/// One output column: its statistic request and label.
struct Output<'a> {
    req: StatRequest<'a>,
    label: String,
}

fn bad(span: Span, msg: impl Into<String>) -> CommandError {
    CommandError::at(span, msg.into())
        .hint("e.g. sweep T.speed 50..150 m/s step 10 m/s -> max abs girder[1].mid.uz (help sweep)")
}

/// `OBJ.KEY` or `OBJ[i].KEY` → the key's table entry.
fn target_of_path(model: &Model, v: &Spanned<Value>) -> Result<Target, CommandError> {
    let Value::Path(p) = &v.node else {
        return Err(bad(v.span, "expected OBJ.KEY to sweep"));
    };
    let [obj, key] = p.segments.as_slice() else {
        return Err(bad(
            v.span,
            format!("'{}' is not OBJ.KEY (e.g. T.speed, R[2].radius)", p.text),
        ));
    };
    let section = match obj.index.as_slice() {
        [] => None,
        [i] => match &i.node {
            Value::Number(n) if n.integer && n.si >= 1.0 => Some(n.si as usize - 1),
            _ => return Err(bad(i.span, "a section index is a whole number from 1")),
        },
        _ => return Err(bad(v.span, "one section index only")),
    };
    find_target(model, &obj.name, section, &key.name, v.span)
}

fn find_target(
    model: &Model,
    object: &str,
    section: Option<usize>,
    key: &str,
    span: Span,
) -> Result<Target, CommandError> {
    let o = model
        .get(object)
        .ok_or_else(|| def::no_object(model, object, span))?;
    let sp = spec(o.kind);
    let ks = match section {
        None => sp.key(key),
        Some(i) => {
            let sec = o.sections.get(i).ok_or_else(|| {
                bad(
                    span,
                    format!(
                        "'{object}' has {}",
                        super::super::count::count(o.sections.len(), "section")
                    ),
                )
            })?;
            sp.clause(&sec.clause).and_then(|c| c.key(key))
        }
    };
    let ks = ks.ok_or_else(|| {
        bad(span, format!("{} {object} has no key '{key}'", o.kind))
            .hint(format!("show {object} lists its keys"))
    })?;
    let label = match section {
        None => format!("{object}.{key}"),
        Some(i) => format!("{object}[{}].{key}", i + 1),
    };
    Ok(Target {
        object: object.to_string(),
        section,
        key: ks,
        label,
    })
}

/// `KEY=…` alone: the one active object whose kind has that key.
fn target_of_key(model: &Model, key: &str, span: Span) -> Result<Target, CommandError> {
    let owners: Vec<String> = Kind::ALL
        .iter()
        .filter(|k| spec(**k).key(key).is_some())
        .filter_map(|k| model.active(*k).map(|o| o.name.clone()))
        .collect();
    match owners.as_slice() {
        [one] => find_target(model, one, None, key, span),
        [] => Err(bad(span, format!("no defined object has a key '{key}'"))),
        many => Err(bad(
            span,
            format!("'{key}' is a key of {}: say which", many.join(", ")),
        )
        .hint(format!("e.g. sweep {}.{key} …", many[0]))),
    }
}

/// The swept values: a range with a step, a list, or one value.
fn points(v: &Spanned<Value>, line: &str) -> Result<Vec<Point>, CommandError> {
    let text = |s: Span| line.get(s.start..s.end).unwrap_or("").to_string();
    let x_of = |v: &Value, i: usize| match v {
        Value::Number(n) => n.si,
        _ => (i + 1) as f64,
    };
    Ok(match &v.node {
        Value::Range { start, end, step } => {
            let step = step.as_ref().ok_or_else(|| {
                bad(v.span, "a sweep range needs a step").hint("e.g. 50..150 m/s step 10 m/s")
            })?;
            if !(step.si > 0.0) || end.si < start.si {
                return Err(bad(
                    v.span,
                    "the range must run upwards with a positive step",
                ));
            }
            let n = ((end.si - start.si) / step.si + 1e-9).floor() as usize + 1;
            if n > 100_000 {
                return Err(
                    bad(v.span, format!("{n} values are too many for one sweep"))
                        .hint("use a coarser step, or shards"),
                );
            }
            (0..n)
                .map(|i| {
                    let si = start.si + i as f64 * step.si;
                    let unit = preferred_unit(start.dim);
                    let number = Number {
                        si,
                        dim: start.dim,
                        bare: start.bare,
                        integer: start.integer && step.integer,
                        text: format::num(si),
                    };
                    Point {
                        value: Spanned {
                            node: Value::Number(number),
                            span: v.span,
                        },
                        text: format!("{} {unit}", format::num(si)).trim().to_string(),
                        x: si,
                    }
                })
                .collect()
        }
        Value::List(items) => items
            .iter()
            .enumerate()
            .map(|(i, it)| Point {
                value: it.clone(),
                text: text(it.span),
                x: x_of(&it.node, i),
            })
            .collect(),
        other => vec![Point {
            value: v.clone(),
            text: text(v.span),
            x: x_of(other, 0),
        }],
    })
}

/// A copy of the model with the target key set to one value (checked like `set`).
fn with_value(model: &Model, t: &Target, p: &Point) -> Result<Model, CommandError> {
    let mut m = model.clone();
    let v = convert(t.key, &p.value, model)?;
    let obj = m.objects.get_mut(&t.object).expect("target resolved");
    let params = match t.section {
        None => &mut obj.params,
        Some(i) => &mut obj.sections[i].params,
    };
    params.shift_remove(t.key.name);
    params.insert(t.key.name.to_string(), Param::user(v, p.text.clone()));
    Ok(m)
}

/// The outputs of one sweep point, and the notes its run printed.
type PointResult = Result<(Vec<(f64, String)>, Vec<String>), CommandError>;

/// Run one value on a scratch session and evaluate the outputs. The scratch session
/// shares the sweep's cancel flag (Ctrl-C stops every run); the run is dispatched
/// directly, because `Session::execute` would clear that flag. Its notes (e.g. that a
/// shell deck's accelerations are not converged at the step) are returned, so that the
/// sweep can show them: the rest of the scratch session's output is dropped.
fn run_one(model: Model, outputs: &[Output<'_>], dry: bool, cancel: &CancelToken) -> PointResult {
    let mut s = Session::new();
    s.state.model = model;
    s.dry_run = dry;
    s.cancel = cancel.clone();
    let mut out = Vec::new();
    let cmd = parse_command("run").map_err(CommandError::from)?;
    super::dispatch(&mut s, &cmd, "run", &mut out).map_err(|f| match f {
        Fail::Cmd(e) => e,
        Fail::Located(d) => CommandError::new(d.to_string()),
    })?;
    if cancel.is_cancelled() {
        return Err(CommandError::new("cancelled"));
    }
    let notes = out
        .iter()
        .filter_map(|l| match l {
            OutLine::Note(n) => Some(n.clone()),
            _ => None,
        })
        .collect();
    if dry {
        return Ok((vec![(f64::NAN, String::new()); outputs.len()], notes));
    }
    let values = outputs
        .iter()
        .map(|o| {
            let q = evaluate(&s, &o.req, o.req.targets[0])?;
            Ok((q[0].value, q[0].unit.clone()))
        })
        .collect::<Result<_, CommandError>>()?;
    Ok((values, notes))
}

/// Each distinct note of the points, once, in point order (deterministic whatever order
/// the parallel runs finished in), and the points' outputs.
fn split_notes(
    results: Vec<PointResult>,
    out: &mut Vec<OutLine>,
) -> Vec<Result<Vec<(f64, String)>, CommandError>> {
    let mut seen: Vec<String> = Vec::new();
    let values = results
        .into_iter()
        .map(|r| {
            r.map(|(v, notes)| {
                for n in notes {
                    if !seen.contains(&n) {
                        seen.push(n);
                    }
                }
                v
            })
        })
        .collect();
    out.extend(seen.into_iter().map(OutLine::Note));
    values
}

/// `shard=K shards=N` (or `shard="K/N"`) → the K-th (1-based) of N contiguous blocks.
fn shard(
    k: &Spanned<Value>,
    shards: Option<&Spanned<Value>>,
    n: usize,
) -> Result<std::ops::Range<usize>, CommandError> {
    let whole = |v: &Spanned<Value>| match &v.node {
        Value::Number(x) if x.integer => Some(x.si as usize),
        _ => None,
    };
    let parsed = match (&k.node, shards) {
        (Value::Str(t), None) => t.split_once('/').and_then(|(a, b)| {
            Some((
                a.trim().parse::<usize>().ok()?,
                b.trim().parse::<usize>().ok()?,
            ))
        }),
        (_, Some(m)) => whole(k).zip(whole(m)),
        _ => None,
    };
    let (k0, m) = parsed.filter(|(a, b)| *a >= 1 && a <= b).ok_or_else(|| {
        CommandError::at(
            k.span,
            "a shard is K of N with 1 ≤ K ≤ N: shard=K shards=N or shard=\"K/N\"",
        )
        .hint("e.g. shard=2 shards=4 runs the second quarter of the values")
    })?;
    Ok((k0 - 1) * n / m..k0 * n / m)
}

pub fn sweep(
    s: &mut Session,
    cmd: &Command,
    line: &str,
    out: &mut Vec<OutLine>,
) -> Result<(), Fail> {
    if let Some(Item::Value(v)) = cmd.items.first() {
        if v.node.word() == Some("merge") {
            return merge(s, cmd, out);
        }
    }
    let arrow = cmd
        .items
        .iter()
        .position(|i| matches!(i, Item::Arrow(_)))
        .ok_or_else(|| {
            bad(
                Span::new(cmd.span.end, cmd.span.end + 1),
                "say what to collect after '->'",
            )
        })?;
    let (head, tail) = (&cmd.items[..arrow], &cmd.items[arrow + 1..]);
    let model = &s.state.model;
    let mut options: IndexMap<&str, &Spanned<Value>> = IndexMap::new();
    let mut target = None;
    let mut values = None;
    let mut head_values: Vec<&Spanned<Value>> = Vec::new();
    for it in head {
        match it {
            Item::Pair { key, value } if OPTIONS.contains(&key.node.as_str()) => {
                options.insert(key.node.as_str(), value);
            }
            Item::Pair { key, value } => {
                if target.is_some() {
                    return Err(bad(key.span, "one key per sweep").into());
                }
                target = Some(match head_values.as_slice() {
                    [obj] => {
                        let w = obj
                            .node
                            .word()
                            .ok_or_else(|| bad(obj.span, "expected an object name"))?;
                        find_target(model, w, None, &key.node, key.span)?
                    }
                    [] => target_of_key(model, &key.node, key.span)?,
                    [_, extra, ..] => return Err(bad(extra.span, "unexpected value").into()),
                });
                head_values.clear();
                values = Some(value);
            }
            Item::Value(v) => head_values.push(v),
            other => return Err(bad(other.span(), "unexpected separator before '->'").into()),
        }
    }
    if target.is_none() {
        match head_values.as_slice() {
            [p, v] => {
                target = Some(target_of_path(model, p)?);
                values = Some(*v);
            }
            [p] => {
                return Err(
                    bad(p.span, "which values? e.g. T.speed 50..150 m/s step 10 m/s").into(),
                )
            }
            [] => return Err(bad(cmd.keyword.span, "sweep what? give OBJ.KEY and values").into()),
            [_, _, extra, ..] => return Err(bad(extra.span, "unexpected value before '->'").into()),
        }
    } else if let Some(extra) = head_values.first() {
        return Err(bad(extra.span, "unexpected value before '->'").into());
    }
    let (target, values) = (target.expect("set above"), values.expect("set above"));
    let all = points(values, line)?;

    // Outputs: comma-separated statistic requests; pairs are options; `to "F.csv"` the file.
    let mut groups: Vec<Vec<&Spanned<Value>>> = vec![Vec::new()];
    for it in tail {
        match it {
            Item::Comma(_) => groups.push(Vec::new()),
            Item::Value(v) => groups.last_mut().expect("non-empty").push(v),
            Item::Pair { key, value } if OPTIONS.contains(&key.node.as_str()) => {
                options.insert(key.node.as_str(), value);
            }
            other => return Err(bad(other.span(), "unexpected item after '->'").into()),
        }
    }
    let mut outputs = Vec::new();
    let mut csv_path = None;
    for g in &groups {
        let end = g
            .last()
            .map_or(Span::new(cmd.span.end, cmd.span.end + 1), |v| v.span);
        let req = stat_request(g, end)?;
        if let Some(p) = req.tw.to_path {
            if csv_path.is_some() {
                return Err(bad(p.span, "a second CSV file: a sweep writes one table")
                    .hint("give `to \"F.csv\"` once, after the last output")
                    .into());
            }
            csv_path = Some(OutputFile::of(s, p, Content::Table)?);
        }
        if req.targets.len() != 1 {
            return Err(bad(end, "one channel per output; separate outputs with ','").into());
        }
        if req.stat.is_empty() && req.tw.at.is_none() {
            return Err(bad(
                req.targets[0].span,
                "give a statistic: max, min, max abs, rms, mean, or CH at T",
            )
            .into());
        }
        let ch = match &req.targets[0].node {
            Value::Path(p) => p.text.clone(),
            _ => return Err(bad(req.targets[0].span, "expected a channel").into()),
        };
        let label = match req.tw.at {
            Some(t) => format!("{ch} at {} s", format::num(t)),
            None => format!("{} {ch}", req.stat),
        };
        outputs.push(Output { req, label });
    }
    let name = match options.get("name") {
        Some(v) => v
            .node
            .word()
            .map(str::to_string)
            .ok_or_else(|| bad(v.span, "name= takes a word"))?,
        None => "sweep".to_string(),
    };
    let plot_path = options
        .get("plot")
        .map(|v| OutputFile::of(s, v, Content::Figure))
        .transpose()?;
    let marks = match options.get("mark") {
        Some(v) => marks(v)?,
        None => Vec::new(),
    };
    let range = match options.get("shard") {
        Some(v) => shard(v, options.get("shards").copied(), all.len())?,
        None => 0..all.len(),
    };
    let pts = &all[range.clone()];
    if pts.is_empty() {
        return Err(bad(
            cmd.span,
            "this shard has no values (more shards than values)",
        )
        .into());
    }
    let models: Vec<Model> = pts
        .iter()
        .map(|p| with_value(model, &target, p))
        .collect::<Result<_, _>>()?;
    let dry = s.dry_run;
    let cancel = s.cancel.clone();
    // The cases run in parallel on a scoped thread; this one shows how many are done.
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = models.len();
    let progress = &mut s.progress;
    progress.start(&format!("sweep {}", target.label), total as f64);
    let results: Vec<PointResult> = std::thread::scope(|scope| {
        let work = scope.spawn(|| {
            models
                .into_par_iter()
                .map(|m| {
                    if cancel.is_cancelled() {
                        return Err(CommandError::new("cancelled"));
                    }
                    let r = run_one(m, &outputs, dry, &cancel);
                    done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    r
                })
                .collect()
        });
        while !work.is_finished() {
            progress.update(done.load(std::sync::atomic::Ordering::Relaxed) as f64);
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        work.join().expect("sweep worker")
    });
    progress.finish();
    let results = split_notes(results, out);
    // A cancelled sweep keeps the points it finished (the others are left out).
    let cancelled = cancel.is_cancelled();
    let (pts, results): (Vec<&Point>, Vec<_>) = if cancelled {
        let kept: Vec<_> = pts.iter().zip(results).filter(|(_, r)| r.is_ok()).collect();
        if kept.is_empty() {
            return Err(CommandError::new("sweep cancelled before any point finished").into());
        }
        out.push(OutLine::Warning(format!(
            "sweep cancelled: {} of {total} points finished; the table, CSV and plot hold those",
            kept.len()
        )));
        kept.into_iter().unzip()
    } else {
        (pts.iter().collect(), results)
    };
    let pts = &pts[..];
    if results.iter().all(|r| r.is_err()) {
        let e = results
            .into_iter()
            .find_map(|r| r.err())
            .expect("non-empty");
        return Err(CommandError::new(format!(
            "sweep {} = {}: {}",
            target.label, pts[0].text, e.message
        ))
        .hint(
            e.hint
                .unwrap_or_else(|| "every run of the sweep failed".into()),
        )
        .into());
    }
    if dry {
        return Ok(());
    }
    let mut rows = Vec::new();
    let mut units: Option<Vec<String>> = None;
    for (p, r) in pts.iter().zip(results) {
        match r {
            Ok(v) => {
                units.get_or_insert_with(|| v.iter().map(|(_, u)| u.clone()).collect());
                rows.push(v.into_iter().map(|(x, _)| x).collect());
            }
            Err(e) => {
                out.push(OutLine::Warning(format!(
                    "{} = {}: {} (NaN in the table)",
                    target.label, p.text, e.message
                )));
                rows.push(vec![f64::NAN; outputs.len()]);
            }
        }
    }
    let units = units.expect("at least one run succeeded");
    let x_unit = x_unit(&target, values);
    // The table, CSV and plot keep the unit the values were written in (km/h stays km/h).
    let (x_unit, shown) = match swept_unit(values).filter(|u| preferred_unit(u.dim) == x_unit) {
        Some(u) => (u.text.clone(), u),
        None => (
            x_unit.clone(),
            crate::units::Unit {
                text: x_unit,
                factor: 1.0,
                dim: Dim::NONE,
            },
        ),
    };
    let x: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let x_shown: Vec<f64> = pts.iter().map(|p| shown.from_si(p.x)).collect();
    let marks: Vec<f64> = marks.iter().map(|m| shown.from_si(*m)).collect();
    let table_unit_is_index = x_unit == "index";
    let table = Table {
        name,
        x_label: target.label.clone(),
        x_unit,
        labels: outputs.iter().map(|o| o.label.clone()).collect(),
        units,
        x_text: (table_unit_is_index).then(|| pts.iter().map(|p| p.text.clone()).collect()),
        x,
        x_shown,
        rows,
    };
    finish(
        s,
        &table,
        csv_path.as_ref(),
        plot_path.as_ref(),
        &marks,
        out,
    )
}

fn x_unit(t: &Target, values: &Spanned<Value>) -> String {
    let dim = match &values.node {
        Value::Range { start, .. } => Some(start.dim),
        Value::Number(n) => Some(n.dim),
        Value::List(items) => items.iter().find_map(|i| match &i.node {
            Value::Number(n) => Some(n.dim),
            _ => None,
        }),
        _ => None,
    };
    match (dim, t.key.ty) {
        (Some(d), crate::model::KeyType::Number { .. }) if d != Dim::NONE => {
            preferred_unit(d).to_string()
        }
        (None, _) => "index".into(),
        _ => String::new(),
    }
}

/// The unit the swept values were written in (`100..300 km/h`, `[2 mm, 4 mm]`).
fn swept_unit(values: &Spanned<Value>) -> Option<crate::units::Unit> {
    let of = |n: &Number| {
        let lit = (1..=n.text.len())
            .rev()
            .find(|&i| n.text.is_char_boundary(i) && n.text[..i].parse::<f64>().is_ok())?;
        crate::units::Unit::parse(n.text[lit..].trim()).ok()
    };
    match &values.node {
        Value::Range { start, end, .. } => of(end).or_else(|| of(start)),
        Value::Number(n) => of(n),
        Value::List(items) => items.iter().find_map(|i| match &i.node {
            Value::Number(n) => of(n),
            _ => None,
        }),
        _ => None,
    }
}

/// `mark=V` or `mark=[V1, V2]`: swept values to mark on the plot (a critical speed).
fn marks(v: &Spanned<Value>) -> Result<Vec<f64>, CommandError> {
    let one = |x: &Spanned<Value>| match &x.node {
        Value::Number(n) => Ok(n.si),
        _ => Err(bad(
            x.span,
            "mark= takes a value or a list of values of the swept key",
        )),
    };
    match &v.node {
        Value::List(items) => items.iter().map(one).collect(),
        _ => Ok(vec![one(v)?]),
    }
}

/// A finished sweep: the swept values and one row of outputs per value.
struct Table {
    name: String,
    x_label: String,
    x_unit: String,
    labels: Vec<String>,
    units: Vec<String>,
    /// The swept values in SI (the channels' base) and in the table's unit.
    x: Vec<f64>,
    x_shown: Vec<f64>,
    /// The values as written, shown instead of their index when they are words.
    x_text: Option<Vec<String>>,
    rows: Vec<Vec<f64>>,
}

fn head(label: &str, unit: &str) -> String {
    if unit.is_empty() {
        label.to_string()
    } else {
        format!("{label} [{unit}]")
    }
}

/// Print the table, keep it as channels, write the CSV and the plot.
fn finish(
    s: &mut Session,
    t: &Table,
    csv_path: Option<&OutputFile>,
    plot_path: Option<&OutputFile>,
    marks: &[f64],
    out: &mut Vec<OutLine>,
) -> Result<(), Fail> {
    // The table, CSV and plot show the outputs in the display units; the channels
    // NAME.yK keep SI.
    let shown: Vec<crate::units::Unit> = t
        .units
        .iter()
        .map(|u| s.state.display.unit_for(u))
        .collect();
    let shown_rows: Vec<Vec<f64>> = t
        .rows
        .iter()
        .map(|r| r.iter().zip(&shown).map(|(v, u)| u.from_si(*v)).collect())
        .collect();
    let mut heads = vec![head(&t.x_label, &t.x_unit)];
    for (k, (l, u)) in t.labels.iter().zip(&shown).enumerate() {
        out.push(OutLine::Info(format!(
            "{}.y{} = {}",
            t.name,
            k + 1,
            head(l, &u.text)
        )));
        heads.push(head(l, &u.text));
    }
    let table = crate::output::TextTable::new(&heads);
    let join = |cells: &[String]| table.row(cells);
    out.push(OutLine::Result(join(&heads)));
    for (i, (x, r)) in t.x_shown.iter().zip(&shown_rows).enumerate() {
        let mut cells = vec![match &t.x_text {
            Some(w) => format!("{} {}", format::num(*x), w[i]),
            None => format::num(*x),
        }];
        cells.extend(r.iter().map(|v| format::num(*v)));
        out.push(OutLine::Result(join(&cells)));
    }
    let mut series = IndexMap::new();
    for (k, u) in t.units.iter().enumerate() {
        let n = format!("{}.y{}", t.name, k + 1);
        series.insert(
            n.clone(),
            Series {
                name: n,
                unit: u.clone(),
                values: Arc::new(t.rows.iter().map(|r| r[k]).collect()),
            },
        );
    }
    s.state.channels.insert(ChannelGroup {
        source: format!("sweep {}", t.name),
        time: Arc::new(t.x.clone()),
        series,
    });
    if let Some(path) = csv_path {
        let mut data = Vec::new();
        for (x, r) in t.x_shown.iter().zip(&shown_rows) {
            let mut row = vec![*x];
            row.extend(r);
            data.push(row);
        }
        path.table(&heads, &data, out)?;
    }
    if let Some(path) = plot_path {
        let figs: Vec<Figure> = t
            .labels
            .iter()
            .zip(&shown)
            .enumerate()
            .map(|(k, (l, u))| Figure {
                title: format!("{l} vs {}", t.x_label),
                x_label: head(&t.x_label, &t.x_unit),
                y_label: head(l, &u.text),
                vlines: marks
                    .iter()
                    .map(|m| VLine {
                        x: *m,
                        label: format!("{} {}", format::num(*m), t.x_unit),
                    })
                    .collect(),
                lines: vec![Line {
                    label: format!("{}.y{}", t.name, k + 1),
                    x: t.x_shown.clone(),
                    y: shown_rows.iter().map(|r| r[k]).collect(),
                }],
                ..Figure::default()
            })
            .collect();
        path.figures(&figs, 1, out)?;
    }
    Ok(())
}

/// The SI unit of a dimension that `units` can show in another unit.
fn si_unit_of(d: Dim) -> Option<&'static str> {
    super::super::display_units::QUANTITIES
        .iter()
        .find(|(_, qd, ..)| *qd == d)
        .map(|(_, _, si, _)| *si)
}

/// `label [unit]` → (label, unit).
fn split_head(h: &str) -> (String, String) {
    match h.strip_suffix(']').and_then(|x| x.rsplit_once(" [")) {
        Some((l, u)) => (l.to_string(), u.to_string()),
        None => (h.to_string(), String::new()),
    }
}

/// `sweep merge "a.csv" "b.csv" … to "all.csv" [name=N]`: join shard files.
fn merge(s: &mut Session, cmd: &Command, out: &mut Vec<OutLine>) -> Result<(), Fail> {
    let mut files = Vec::new();
    let mut to = None;
    let mut name = "sweep".to_string();
    let mut items = cmd.items.iter().skip(1).peekable();
    while let Some(it) = items.next() {
        match it {
            Item::Value(v) if v.node.word() == Some("to") => match items.next() {
                Some(Item::Value(p)) => to = Some(OutputFile::of(s, p, Content::Table)?),
                _ => return Err(bad(v.span, "to needs a file name").into()),
            },
            Item::Value(v) => files.push((path_of(v)?, v.span)),
            Item::Pair { key, value } if key.node == "name" => {
                name = value
                    .node
                    .word()
                    .map(str::to_string)
                    .ok_or_else(|| bad(value.span, "name= takes a word"))?;
            }
            Item::Comma(_) => {}
            other => {
                return Err(bad(
                    other.span(),
                    "sweep merge \"a.csv\" \"b.csv\" … to \"all.csv\"",
                )
                .into())
            }
        }
    }
    if files.is_empty() {
        return Err(bad(
            cmd.span,
            "which files? sweep merge \"s1.csv\" \"s2.csv\" to \"all.csv\"",
        )
        .into());
    }
    let mut header: Option<Vec<String>> = None;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (f, span) in &files {
        let text = std::fs::read_to_string(f)
            .map_err(|e| CommandError::at(*span, format!("cannot read '{f}': {e}")))?;
        // The csv crate reads the quoting `sweep … to` writes (and skips blank lines).
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(text.as_bytes());
        let mut records = reader.records();
        let not_rows =
            |line: u64| CommandError::at(*span, format!("'{f}' line {line}: not a row of numbers"));
        let h: Vec<String> = match records.next() {
            Some(Ok(r)) => r.iter().map(str::to_string).collect(),
            Some(Err(_)) => return Err(not_rows(1).into()),
            None => vec![String::new()],
        };
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => {
                return Err(CommandError::at(
                    *span,
                    format!("'{f}' has other columns than '{}'", files[0].0),
                )
                .hint("merge the shards of one sweep line only")
                .into())
            }
            _ => {}
        }
        for r in records {
            let r = r.map_err(|e| not_rows(e.position().map_or(0, |p| p.line())))?;
            // The line of the record's first cell (the reader counts skipped blank lines
            // into the record after them).
            let at = r
                .position()
                .map_or(0, |p| p.byte() as usize)
                .min(text.len());
            let skipped = text[at..].len() - text[at..].trim_start().len();
            let line = text[..at + skipped].matches('\n').count() as u64 + 1;
            let row: Result<Vec<f64>, _> = r.iter().map(|c| c.trim().parse::<f64>()).collect();
            rows.push(row.map_err(|_| not_rows(line))?);
        }
    }
    let header = header.expect("at least one file");
    if header.len() < 2 {
        return Err(bad(cmd.span, "the files have no output columns").into());
    }
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let (x_label, x_unit) = split_head(&header[0]);
    // The table is in the unit the values were written in; the channels in SI.
    let factor = crate::units::Unit::parse(&x_unit).map_or(1.0, |u| u.factor);
    let (labels, written): (Vec<String>, Vec<String>) =
        header[1..].iter().map(|h| split_head(h)).unzip();
    // Outputs written in display units (`units length=mm`) go back to SI for the
    // channels; the table shows them in this session's display units.
    let to_si: Vec<(f64, String)> = written
        .iter()
        .map(|u| match crate::units::Unit::parse(u) {
            Ok(p) if p.factor != 1.0 => match si_unit_of(p.dim) {
                Some(si) => (p.factor, si.to_string()),
                None => (1.0, u.clone()),
            },
            _ => (1.0, u.clone()),
        })
        .collect();
    let units = to_si.iter().map(|(_, u)| u.clone()).collect();
    for r in &mut rows {
        for (v, (f, _)) in r[1..].iter_mut().zip(&to_si) {
            *v *= f;
        }
    }
    let table = Table {
        name,
        x_label,
        x_unit,
        labels,
        units,
        x: rows.iter().map(|r| r[0] * factor).collect(),
        x_shown: rows.iter().map(|r| r[0]).collect(),
        x_text: None,
        rows: rows.iter().map(|r| r[1..].to_vec()).collect(),
    };
    if s.dry_run {
        return Ok(());
    }
    finish(s, &table, to.as_ref(), None, &[], out)
}
