//! The session's model written back as a script that rebuilds it exactly: presets
//! first, then what was changed or deleted in them, then user objects in dependency
//! order, then probes. Values are written as the user typed them, so the replay
//! parses to the same bits.

use crate::model::{Model, Object, Param, Provenance, SOLVER};
use indexmap::IndexMap;

fn user_pairs(params: &IndexMap<String, Param>) -> Vec<String> {
    params
        .iter()
        .filter(|(_, p)| p.provenance == Provenance::User)
        .map(|(k, p)| format!("{k}={}", p.text.as_deref().unwrap_or("")))
        .collect()
}

/// The define command of a user object.
fn definition(o: &Object) -> String {
    let mut parts = vec![o.kind.keyword().to_string()];
    if o.name != SOLVER {
        parts.push(o.name.clone());
    }
    parts.extend(user_pairs(&o.params));
    let mut line = parts.join(" ");
    let sections: Vec<String> = o
        .sections
        .iter()
        .map(|s| {
            let mut p = vec![s.clause.clone()];
            p.extend(user_pairs(&s.params));
            p.join(" ")
        })
        .collect();
    if !sections.is_empty() {
        line.push(' ');
        line.push_str(&sections.join(", \\\n    "));
    }
    line
}

/// `set` lines for user changes to a preset object (and its sections).
fn changes(o: &Object) -> Vec<String> {
    let mut v = Vec::new();
    let top = user_pairs(&o.params);
    if !top.is_empty() {
        v.push(format!("set {} {}", o.name, top.join(" ")));
    }
    for (i, s) in o.sections.iter().enumerate() {
        let p = user_pairs(&s.params);
        if !p.is_empty() {
            v.push(format!("set {}[{}] {}", o.name, i + 1, p.join(" ")));
        }
    }
    v
}

pub fn script(model: &Model) -> String {
    let mut lines =
        vec!["# guideway session, written by 'save'; replay with: guideway run FILE".to_string()];
    let mut fresh = Model::default();
    for p in &model.presets {
        lines.push(format!("preset {p}"));
        crate::model::preset::load(&mut fresh, p).expect("loaded before, so it loads again");
    }
    let mut deletes = Vec::new();
    for (name, preset_obj) in &fresh.objects {
        match model.get(name) {
            None => deletes.push(format!("delete {name}")),
            // A user object of another kind took the name: the preset one must go first.
            Some(o) if o.origin.is_none() && o.kind != preset_obj.kind => {
                lines.push(format!("delete {name}"))
            }
            Some(_) => {}
        }
    }
    for o in model.dependency_order() {
        if o.origin.is_some() {
            lines.extend(changes(o));
        } else {
            lines.push(definition(o));
        }
    }
    lines.extend(deletes);
    if !model.probes.is_empty() {
        let p: Vec<&str> = model.probes.iter().map(|p| p.channel.as_str()).collect();
        lines.push(format!("probe {}", p.join(" ")));
    }
    lines.join("\n") + "\n"
}
