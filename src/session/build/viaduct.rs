//! Viaduct objects → viaduct specs and steppers.

use super::key_num;
use crate::lang::CommandError;
use crate::model::param::Provenance;
use crate::model::Object;
use crate::track::Alignment;
use crate::viaduct::error::ViaductError;
use crate::viaduct::modal::{ModeTarget, Poll};
use crate::viaduct::modal_stepper::{ModalOptions, ModalStepper};
use crate::viaduct::newmark_direct::DirectNewmark;
use crate::viaduct::shell::BoxSection;
use crate::viaduct::spec::{
    BearingSpec, ElasticBearings, GirderSpec, PierSpec, RailSpec, RailUnits,
};
use crate::viaduct::stepper::{StepOptions, Stepper};
use crate::viaduct::substructure::stepper::{SubstructureOptions, SubstructureStepper};
use crate::viaduct::{BeamSection, DampingSpec, Viaduct, ViaductSpec};
use std::sync::Arc;

/// SML functional-unit length: spans are meshed per unit.
const UNIT: f64 = 3.096;

fn err(o: &Object, msg: impl std::fmt::Display) -> CommandError {
    CommandError::new(format!("viaduct {}: {msg}", o.name)).hint(format!(
        "show {} lists its keys; help viaduct explains them",
        o.name
    ))
}

fn girder(o: &Object) -> Result<GirderSpec, CommandError> {
    Ok(match o.word("girder").as_deref() {
        Some("sml-light") => GirderSpec::SmlLight,
        Some("shell") => {
            let mut b = BoxSection::sml();
            if o.word("mesh").as_deref() == Some("coarse") {
                b.element_size = 0.7;
                b.elements_per_pitch = 1;
            }
            GirderSpec::Shell(b)
        }
        Some("user") => {
            let base = BeamSection::sml_girder();
            let (e, g, rho) = (
                o.f64("e").unwrap_or(base.e),
                o.f64("g").unwrap_or(base.g),
                o.f64("density").unwrap_or(base.rho),
            );
            // Either a full section, or mass per length and EI (the rest scaled from SML).
            let section = match (o.f64("area"), o.f64("iy"), o.f64("mass"), o.f64("ei")) {
                (Some(area), Some(iy), _, _) => BeamSection {
                    e,
                    g,
                    rho,
                    area,
                    iy,
                    iz: o.f64("iz").unwrap_or(base.iz * iy / base.iy),
                    j: o.f64("j").unwrap_or(base.j * iy / base.iy),
                    ..base
                },
                (_, _, Some(m), Some(ei)) => BeamSection {
                    e,
                    g,
                    rho: m / base.area,
                    iy: ei / e,
                    iz: o.f64("iz").unwrap_or(base.iz * (ei / e) / base.iy),
                    j: o.f64("j").unwrap_or(base.j * (ei / e) / base.iy),
                    ..base
                },
                _ => return Err(err(o, "girder=user needs area= and iy= (or mass= and ei=)")),
            };
            GirderSpec::Section(beam_theory(o, section)?)
        }
        _ => GirderSpec::Sml,
    })
}

/// A user girder's beam theory: Euler–Bernoulli (no shear deformation, no rotary
/// inertia) unless a shear area is defined (area= or shear=) or theory=timoshenko, which
/// takes the shear area factor `shear` (default 0.5) of the given or SML area.
fn beam_theory(o: &Object, section: BeamSection) -> Result<BeamSection, CommandError> {
    let shear = o.f64("shear");
    let timoshenko = match o.word("theory").as_deref() {
        Some("timoshenko") => true,
        Some(_) if shear.is_some() => {
            return Err(err(
                o,
                "shear= gives a shear area: it needs theory=timoshenko",
            ))
        }
        Some(_) => false,
        None => shear.is_some() || o.f64("area").is_some(),
    };
    let k = shear.or(section.shear_factor_y);
    Ok(if timoshenko {
        BeamSection {
            shear_factor_y: k,
            shear_factor_z: k,
            rotary_inertia: true,
            ..section
        }
    } else {
        BeamSection {
            shear_factor_y: None,
            shear_factor_z: None,
            rotary_inertia: false,
            ..section
        }
    })
}

/// The damping law of an object (`damping=sml|rayleigh|constant|table|source`).
fn damping(o: &Object) -> Result<DampingSpec, CommandError> {
    let zeta = key_num(o, "zeta");
    // zeta, f1 or f2 given with `damping` left at its default: the Rayleigh law they
    // belong to (their meaning before the ζ(f) laws).
    let rayleigh_keys = ["zeta", "f1", "f2"]
        .iter()
        .any(|k| o.provenance(k) != Provenance::Default);
    let law = match o.word("damping") {
        _ if o.provenance("damping") == Provenance::Default && rayleigh_keys => {
            Some("rayleigh".to_string())
        }
        w => w,
    };
    Ok(match law.as_deref() {
        Some("source") => DampingSpec::sml_printed(),
        Some("rayleigh") => DampingSpec::Rayleigh {
            zeta,
            f1: key_num(o, "f1"),
            f2: key_num(o, "f2"),
        },
        Some("constant") => DampingSpec::Constant { zeta },
        Some("table") => {
            let (f, z) = (numbers(o, "table_f"), numbers(o, "table_zeta"));
            if f.is_empty() || f.len() != z.len() {
                return Err(err(
                    o,
                    format!(
                        "damping=table needs table_f=[…] and table_zeta=[…] of the same length (got {} and {})",
                        f.len(),
                        z.len()
                    ),
                ));
            }
            let pts: Vec<(f64, f64)> = f.into_iter().zip(z).collect();
            DampingSpec::table(&pts).map_err(|e| err(o, e))?
        }
        _ => DampingSpec::sml(),
    })
}

/// The numbers of a list key (empty when unset).
fn numbers(o: &Object, key: &str) -> Vec<f64> {
    match o.value(key) {
        Some(crate::model::ParamValue::List(l)) => l.iter().filter_map(|x| x.as_f64()).collect(),
        _ => Vec::new(),
    }
}

/// `show V`'s damping lines: ζ of the law at the listed frequencies (what the modal and
/// substructured steppers give every mode), and of the Rayleigh pair the direct steppers
/// use, with its error. Empty when the object does not describe a valid viaduct.
pub fn damping_lines(o: &Object) -> Vec<String> {
    let Ok(d) = damping(o) else {
        return Vec::new();
    };
    let Ok((a, b)) = d.coefficients() else {
        return Vec::new();
    };
    let rep = d.fit_report();
    let row = |label: &str, z: &dyn Fn(&(f64, f64, f64)) -> String| {
        let cells: String = rep.iter().map(|r| format!("{:>10}", z(r))).collect();
        format!("  {label:<42}{cells}")
    };
    let pct = |z: f64| format!("{:.2} %", 100.0 * z);
    let err: String = rep
        .iter()
        .map(|r| {
            if r.1 > 0.0 {
                format!("{:+.0} %", 100.0 * (r.2 / r.1 - 1.0))
            } else {
                "-".to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(", ");
    let how = if d.is_rayleigh() {
        "the law itself".to_string()
    } else {
        format!("least-squares fit at the listed frequencies, error {err}")
    };
    vec![
        row("damping ratio at", &|r| format!("{} Hz", r.0)),
        row("  modal/substructure (every mode, exactly)", &|r| pct(r.1)),
        row("  direct/explicit (alpha M + beta K)", &|r| pct(r.2)),
        format!("    direct pair: alpha = {a:.4} 1/s, beta = {b:.4e} s ({how})"),
    ]
}

/// The viaduct spec of an object.
pub fn spec(o: &Object) -> Result<ViaductSpec, CommandError> {
    let spans = key_num(o, "spans") as usize;
    let span = key_num(o, "span");
    let units = (span / UNIT).round().max(1.0);
    let elements = key_num(o, "elements") as usize;
    let g = girder(o)?;
    let mut s = if o.word("model").as_deref() == Some("simply-supported") {
        ViaductSpec::simply_supported(spans, span, g)
    } else {
        let mut s = ViaductSpec::sml(spans);
        s.span_length = span;
        s.girder = g;
        s.rails = match o.word("rails").as_deref() {
            Some("none") => RailSpec::None,
            _ => RailSpec::Units(RailUnits::sml()),
        };
        s.bearings = match o.word("bearings").as_deref() {
            Some("rigid") => BearingSpec::Rigid,
            _ => BearingSpec::Elastic(ElasticBearings::sml()),
        };
        let h = key_num(o, "piers");
        s.piers = if h > 0.0 {
            match s.piers {
                PierSpec::Concrete {
                    width,
                    depth,
                    elements,
                    ..
                } => PierSpec::Concrete {
                    height: h,
                    width,
                    depth,
                    elements,
                },
                PierSpec::None => PierSpec::Concrete {
                    height: h,
                    width: 1.8,
                    depth: 1.8,
                    elements: 4,
                },
            }
        } else {
            PierSpec::None
        };
        s
    };
    if o.word("continuity").as_deref() == Some("continuous") {
        s.continuity = crate::viaduct::spec::Continuity::Continuous;
    }
    s.start = key_num(o, "start");
    s.girder_elements = (elements as f64 * units) as usize;
    s.damping = damping(o)?;
    s.validate().map_err(|e| err(o, e))?;
    Ok(s)
}

/// Build the viaduct of an object along an alignment.
pub fn build(o: &Object, route: &dyn Alignment) -> Result<Arc<Viaduct>, CommandError> {
    let s = spec(o)?;
    Viaduct::build(&s, route)
        .map(Arc::new)
        .map_err(|e| err(o, e))
}

/// The time stepper the object asks for (modal with its cut-off, or direct).
pub fn stepper(
    o: &Object,
    v: Arc<Viaduct>,
    dt: f64,
    scheme: crate::sim::Scheme,
    poll: Poll<'_>,
) -> Result<Box<dyn Stepper>, CommandError> {
    let mut step = StepOptions::new(dt);
    step.windows = o.word("windows").as_deref() != Some("off");
    let crate::sim::Scheme::Implicit(newmark) = scheme else {
        let cd = crate::viaduct::central_difference::CentralDifference::new(v, step)
            .map_err(|e| err(o, e))?;
        return Ok(Box::new(cd));
    };
    step.scheme = newmark;
    Ok(match method(o)?.as_deref() {
        Some("direct") => Box::new(DirectNewmark::new(v, step).map_err(|e| err(o, e))?),
        Some("substructure") => substructured(o, v, step)?,
        _ => {
            let cutoff = modal_cutoff(o);
            modal_budget(o, &v, cutoff)?;
            let opts = ModalOptions {
                step,
                cutoff: ModeTarget::Below(cutoff),
                static_correction: true,
            };
            // The mode solve can take minutes: it reports its basis size to `poll` and
            // stops when `poll` says so (Ctrl-C).
            let modes = v.modes_with(opts.cutoff, poll).map_err(|e| match e {
                ViaductError::Cancelled => CommandError::new(format!(
                    "the mode solve of viaduct {} was cancelled",
                    o.name
                )),
                e => err(o, e),
            })?;
            Box::new(ModalStepper::with_modes(v, modes, opts).map_err(|e| err(o, e))?)
        }
    })
}

/// The implicit stepper the object asks for: `direct`, `modal` or `substructure`.
fn method(o: &Object) -> Result<Option<String>, CommandError> {
    // The global modal stepper stalls on shell models (thousands of closely spaced local
    // deck modes below the cut-off): shell girders step substructured (default) or directly.
    let shell = o.word("girder").as_deref() == Some("shell");
    // `method` left at its default means: substructure for a shell girder, direct otherwise.
    let method = match o.provenance("method") {
        Provenance::Default if shell => Some("substructure".to_string()),
        _ => o.word("method"),
    };
    if shell && method.as_deref() == Some("modal") {
        return Err(err(o, "girder=shell cannot use method=modal (the global mode solve stalls on the many local deck modes): use method=substructure (default) or method=direct"));
    }
    Ok(method)
}

/// What `check` can tell of the stepper without building it: the method's refusals
/// (a shell girder with `method=modal`, a modal run beyond its mode budget).
pub fn check_stepper(
    o: &Object,
    v: &Viaduct,
    scheme: crate::sim::Scheme,
) -> Result<(), CommandError> {
    if !matches!(scheme, crate::sim::Scheme::Implicit(_)) {
        return Ok(());
    }
    match method(o)?.as_deref() {
        Some("direct") | Some("substructure") => Ok(()),
        _ => modal_budget(o, v, modal_cutoff(o)),
    }
}

/// The global modes' cut-off of `method=modal`, Hz (`cutoff=`, default 1000 Hz).
fn modal_cutoff(o: &Object) -> f64 {
    o.f64("cutoff").unwrap_or(1000.0)
}

/// Most global modes `method=modal` solves for. Its basis is n × modes values and the
/// block Krylov solve grows faster than the count: 5 SML spans with their 1180 modes below
/// 1000 Hz took 2.5 min and 1 GB (17 spans have 3956 there; not run to the end). Its step
/// projects every pole load on every mode: at 1180 modes 12 ms, 40× a direct step.
const MODAL_MODES_MAX: usize = 1500;

/// Refuse a modal run whose mode count (a Sturm count, a few milliseconds) is beyond
/// [`MODAL_MODES_MAX`], before the long solve starts.
fn modal_budget(o: &Object, v: &Viaduct, cutoff: f64) -> Result<(), CommandError> {
    let lambda = (2.0 * std::f64::consts::PI * cutoff).powi(2);
    let n = crate::viaduct::sturm::eigenvalues_below(&v.k, &v.m, lambda).map_err(|e| err(o, e))?;
    if n <= MODAL_MODES_MAX {
        return Ok(());
    }
    Err(CommandError::new(format!(
        "viaduct {}: method=modal would need {n} global modes below cutoff={cutoff} Hz \
         (at most {MODAL_MODES_MAX}): the solve grows faster than the count (5 SML spans, \
         1180 modes: 2.5 min and 1 GB), and each step would cost more than a direct one",
        o.name
    ))
    .hint(format!(
        "set {} method=direct (the default for beam girders), or a lower cutoff=",
        o.name
    )))
}

/// The span-wise substructured stepper (reductions cached process-wide).
fn substructured(
    o: &Object,
    v: Arc<Viaduct>,
    step: StepOptions,
) -> Result<Box<dyn Stepper>, CommandError> {
    let opts = SubstructureOptions {
        step,
        cutoff_hz: o.f64("cutoff").unwrap_or(1500.0),
        static_correction: true,
    };
    Ok(Box::new(
        SubstructureStepper::new(v, opts).map_err(|e| err(o, e))?,
    ))
}
