//! The interactive session: rustyline line editing, history, completion of commands,
//! names, keys and channels; `\` continues a line; Ctrl-C clears the line at the
//! prompt and cancels a running command.

use guideway::model::{preset::PRESETS, spec, Kind};
use guideway::session::{commands, Session};
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::history::DefaultHistory;
use rustyline::validate::Validator;
use rustyline::{Context, Editor, Helper};
use std::cell::RefCell;
use std::io::IsTerminal;

/// What completion can offer, refreshed after every command.
#[derive(Default)]
struct Words {
    objects: Vec<(String, Kind)>,
    channels: Vec<String>,
}

#[derive(Default)]
struct GwHelper {
    words: RefCell<Words>,
}

impl Helper for GwHelper {}
impl Highlighter for GwHelper {}
impl Validator for GwHelper {}
impl Hinter for GwHelper {
    type Hint = String;
}

impl GwHelper {
    fn refresh(&self, s: &Session) {
        let mut w = self.words.borrow_mut();
        w.objects = s
            .state
            .model
            .objects
            .values()
            .map(|o| (o.name.clone(), o.kind))
            .collect();
        w.channels = s.state.channels.names().map(str::to_string).collect();
    }

    fn candidates(&self, words: &[&str], partial: &str) -> Vec<String> {
        let w = self.words.borrow();
        let names = || w.objects.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        let keys_of = |kind: Kind| {
            spec(kind)
                .keys
                .iter()
                .map(|k| format!("{}=", k.name))
                .collect::<Vec<_>>()
        };
        match words {
            [] => commands::names().into_iter().map(str::to_string).collect(),
            [first, ..] => {
                if let Some(kind) = Kind::from_keyword(first) {
                    let mut c = keys_of(kind);
                    if kind == Kind::Route {
                        c.extend(spec(kind).clauses.iter().map(|c| c.name.to_string()));
                    }
                    return c;
                }
                match *first {
                    "set" if words.len() >= 2 => {
                        let kind = w
                            .objects
                            .iter()
                            .find(|(n, _)| n == words[1])
                            .map(|(_, k)| *k);
                        kind.map(keys_of).unwrap_or_default()
                    }
                    "set" | "show" | "delete" => names(),
                    "help" => {
                        let mut v: Vec<String> =
                            commands::names().into_iter().map(str::to_string).collect();
                        v.extend(["units", "channels", "language"].map(str::to_string));
                        v
                    }
                    "preset" => PRESETS.iter().map(|p| p.0.to_string()).collect(),
                    "list" => ["objects", "channels", "presets"]
                        .map(str::to_string)
                        .to_vec(),
                    "plot" | "print" | "spectrum" | "export" | "probe" => {
                        let mut v = w.channels.clone();
                        if partial.is_empty() || !v.iter().any(|c| c.starts_with(partial)) {
                            v.extend(
                                [
                                    "max", "min", "abs", "rms", "mean", "at", "from", "to", "csv",
                                ]
                                .map(str::to_string),
                            );
                        }
                        v
                    }
                    _ => Vec::new(),
                }
            }
        }
    }
}

impl Completer for GwHelper {
    type Candidate = Pair;
    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let head = &line[..pos];
        let start = head.rfind([' ', '\t', ',']).map_or(0, |i| i + 1);
        let partial = &head[start..];
        let words: Vec<&str> = head[..start].split_whitespace().collect();
        let mut c: Vec<Pair> = self
            .candidates(&words, partial)
            .into_iter()
            .filter(|c| c.starts_with(partial))
            .map(|c| Pair {
                display: c.clone(),
                replacement: c,
            })
            .collect();
        c.sort_by(|a, b| a.display.cmp(&b.display));
        c.dedup_by(|a, b| a.display == b.display);
        Ok((start, c))
    }
}

fn history_path() -> Option<std::path::PathBuf> {
    std::env::var_os("GUIDEWAY_HISTORY")
        .map(Into::into)
        .or_else(|| {
            std::env::var_os("HOME").map(|h| std::path::Path::new(&h).join(".guideway_history"))
        })
}

/// Read one entry, joining `\` continuation lines.
fn read_entry(ed: &mut Editor<GwHelper, DefaultHistory>) -> Result<String, ReadlineError> {
    let mut text = ed.readline("gw> ")?;
    while text.trim_end().ends_with('\\') {
        text.push('\n');
        text.push_str(&ed.readline("... ")?);
    }
    Ok(text)
}

pub fn run(quiet: bool) -> i32 {
    let mut session = Session::new();
    if !quiet && std::io::stderr().is_terminal() {
        session.progress = Box::new(crate::progress_bar::Bar::default());
    }
    crate::cli::install_interrupt(&session);
    let mut ed: Editor<GwHelper, DefaultHistory> = match Editor::new() {
        Ok(e) => e,
        Err(e) => {
            eprintln!("guideway: cannot start the line editor: {e}");
            return 2;
        }
    };
    ed.set_helper(Some(GwHelper::default()));
    let hist = history_path();
    if let Some(h) = &hist {
        let _ = ed.load_history(h);
    }
    if !quiet {
        eprintln!("guideway {} — type 'help', or 'preset sml' to load the Shanghai Maglev Line; Ctrl-D quits", env!("CARGO_PKG_VERSION"));
    }
    loop {
        match read_entry(&mut ed) {
            Ok(text) => {
                let t = text.trim();
                if t == "quit" || t == "exit" {
                    break;
                }
                if t.is_empty() {
                    continue;
                }
                let _ = ed.add_history_entry(text.as_str());
                if let Err(d) =
                    session.run_script(&text, "<input>", &mut |l| crate::cli::emit(l, quiet))
                {
                    eprintln!("{d}");
                }
                if session.cancel.is_cancelled() {
                    eprintln!("cancelled");
                    session.cancel.reset();
                }
                if let Some(h) = ed.helper() {
                    h.refresh(&session);
                }
            }
            Err(ReadlineError::Interrupted) => continue,
            Err(ReadlineError::Eof) => break,
            Err(e) => {
                eprintln!("guideway: {e}");
                break;
            }
        }
    }
    if let Some(h) = &hist {
        let _ = ed.save_history(h);
    }
    0
}
