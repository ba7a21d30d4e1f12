//! Helpers shared by the integration tests that drive a session.
#![allow(dead_code)]

use guideway::session::{OutLine, Session};

/// Run a script, panicking with the diagnostic on error; the query results.
pub fn run(s: &mut Session, text: &str) -> Vec<String> {
    let mut lines = Vec::new();
    s.run_script(text, "test.gw", &mut |l| {
        if let OutLine::Result(r) = l {
            lines.push(r.clone())
        }
    })
    .unwrap_or_else(|d| panic!("{d}"));
    lines
}

/// Run a script that must fail; the rendered diagnostic.
pub fn fails(s: &mut Session, text: &str) -> String {
    match s.run_script(text, "test.gw", &mut |_| {}) {
        Ok(()) => panic!("expected an error from {text}"),
        Err(d) => d.to_string(),
    }
}

/// The number of a `name = value unit` line, in the printed unit.
pub fn value(lines: &[String], name: &str) -> f64 {
    let l = lines
        .iter()
        .find(|l| l.starts_with(&format!("{name} = ")))
        .unwrap_or_else(|| panic!("no {name} in {lines:?}"));
    l.split(" = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap()
}
