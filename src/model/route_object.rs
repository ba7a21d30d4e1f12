//! Route objects made from track specs (for presets), and the language names of the
//! transition forms.

use super::{Kind, Object, Param, ParamValue, Section};
use crate::track::{Cant, RouteSpec, SectionSpec, TransitionForm};
use indexmap::IndexMap;

/// Language names of the transition forms.
pub fn form(name: &str) -> TransitionForm {
    match name {
        "clothoid" => TransitionForm::Clothoid,
        "fifth" => TransitionForm::FifthOrder,
        "seventh" => TransitionForm::SeventhOrder,
        "cosine" => TransitionForm::HalfWaveSine,
        _ => TransitionForm::Sinusoid,
    }
}

pub fn form_name(f: TransitionForm) -> &'static str {
    match f {
        TransitionForm::Clothoid => "clothoid",
        TransitionForm::FifthOrder => "fifth",
        TransitionForm::SeventhOrder => "seventh",
        TransitionForm::HalfWaveSine => "cosine",
        TransitionForm::Sinusoid => "sinusoid",
    }
}

/// A route object from a track spec (for presets), every value tagged with `why`.
pub fn object(name: &str, spec: &RouteSpec, preset: &str, why: &str) -> Object {
    let mut o = Object::new(Kind::Route, name);
    o.origin = Some(preset.to_string());
    let p = |v: f64| Param::preset(ParamValue::Number(v), preset, why);
    o.params.insert("gauge".into(), p(spec.gauge));
    let cant_param = |c: Cant, m: &mut IndexMap<String, Param>| match c {
        Cant::Angle(a) => {
            m.insert("cant".into(), p(a));
        }
        Cant::HeightDifference(h) => {
            m.insert("hd".into(), p(h));
        }
    };
    for s in &spec.sections {
        let mut m = IndexMap::new();
        let clause = match *s {
            SectionSpec::Straight { length } => {
                m.insert("length".into(), p(length));
                "straight"
            }
            SectionSpec::Circular {
                length,
                radius,
                cant,
            } => {
                m.insert("length".into(), p(length));
                m.insert("radius".into(), p(radius));
                cant_param(cant, &mut m);
                "circular"
            }
            SectionSpec::Transition { length, form, to } => {
                m.insert(
                    "form".into(),
                    Param::preset(ParamValue::Word(form_name(form).into()), preset, why),
                );
                m.insert("length".into(), p(length));
                if to.curvature != 0.0 {
                    m.insert("radius".into(), p(1.0 / to.curvature));
                }
                cant_param(to.cant, &mut m);
                "transition"
            }
        };
        o.sections.push(Section {
            clause: clause.into(),
            params: m,
        });
    }
    o
}
