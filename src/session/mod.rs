//! The session: the model a user is building, the results of runs, and one entry
//! point, `execute`, shared by the REPL and batch replay. Every command is a
//! transaction: if it fails, the session is left exactly as it was.

pub mod build;
pub mod channel_names;
pub mod commands;
pub mod count;
pub mod define;
pub mod display_units;
pub use crate::output::format;
pub mod help;
pub mod save;
pub mod script_file;
pub mod validate;
pub mod value;

use crate::channel::ChannelSet;
use crate::lang::{logical_lines, parse_command, CommandError, Diagnostic};
use crate::model::Model;
use crate::run_control::{CancelToken, NoProgress, Progress};

/// What a session holds; cheap to clone (channel data are shared).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct State {
    pub model: Model,
    pub channels: ChannelSet,
    /// How print, plot, sweep tables and CSV show values (SI by default).
    pub display: display_units::DisplayUnits,
}

/// One line of command output.
#[derive(Debug, Clone, PartialEq)]
pub enum OutLine {
    /// A query result, `name = value unit`: always shown.
    Result(String),
    /// Chatter ("defined train T"): hidden with `--quiet`.
    Info(String),
    /// Something the user should know about: always shown (on stderr).
    Warning(String),
    /// A caveat on the results' accuracy, not an error ("note: …"): always shown (on
    /// stderr), like a warning, because `--quiet` keeps what bears on the numbers.
    Note(String),
}

/// The failure of one command.
#[derive(Debug, Clone, PartialEq)]
pub enum Fail {
    /// Located in the current line.
    Cmd(CommandError),
    /// Already located elsewhere (a sourced file).
    Located(Box<Diagnostic>),
}

impl From<CommandError> for Fail {
    fn from(e: CommandError) -> Self {
        Fail::Cmd(e)
    }
}

/// Everything a command handler may touch.
pub struct Session {
    pub state: State,
    pub cancel: CancelToken,
    /// `guideway check`: validate everything, write nothing, run nothing.
    pub dry_run: bool,
    pub progress: Box<dyn Progress>,
    /// Nesting depth of `source`, to stop runaway recursion.
    depth: usize,
    /// Set by a command that fails but must keep what it computed (a run stopped by a
    /// gap closure keeps its channels up to that time).
    pub keep_on_error: bool,
    /// The simulation `run for` and `step` continue, with the model it was built from.
    pub active_run: Option<commands::run::ActiveRun>,
    /// The file being executed, for messages.
    file: String,
    /// `quit`/`exit` was given: the script (or the REPL) ends here.
    pub quit_requested: bool,
    /// `clear` was given: the REPL clears the screen.
    pub clear_requested: bool,
}

/// The diagnostic for a script stopped by an interruption before `line`.
fn interrupted(file: &str, line: &crate::lang::LogicalLine) -> Diagnostic {
    let err = CommandError::new("interrupted: this line and the rest of the script were not run")
        .hint("what the interrupted command computed is kept; run the script again to finish");
    Diagnostic::locate(file, line, &err)
}

impl Default for Session {
    fn default() -> Self {
        Self::new()
    }
}

/// `source` may nest this deep before it is taken for a loop.
const MAX_DEPTH: usize = 16;

impl Session {
    pub fn new() -> Self {
        Session {
            state: State::default(),
            cancel: CancelToken::new(),
            dry_run: false,
            progress: Box::new(NoProgress),
            depth: 0,
            file: "<input>".into(),
            keep_on_error: false,
            active_run: None,
            quit_requested: false,
            clear_requested: false,
        }
    }

    /// Execute a script (or one REPL entry), stopping at the first error. Output of
    /// each command goes to `sink` as soon as the command is done.
    pub fn run_script(
        &mut self,
        text: &str,
        file: &str,
        sink: &mut dyn FnMut(&OutLine),
    ) -> Result<(), Diagnostic> {
        let saved_file = std::mem::replace(&mut self.file, file.to_string());
        // A new entry starts uncancelled; inside it a Ctrl-C stops every later line.
        self.cancel.reset();
        let result = self.run_lines(text, file, sink);
        self.file = saved_file;
        result
    }

    fn run_lines(
        &mut self,
        text: &str,
        file: &str,
        sink: &mut dyn FnMut(&OutLine),
    ) -> Result<(), Diagnostic> {
        for line in logical_lines(text) {
            if self.cancel.is_cancelled() {
                return Err(interrupted(file, &line));
            }
            let mut out = Vec::new();
            let result = self.execute(&line.text, &mut out);
            out.iter().for_each(&mut *sink);
            match result {
                Ok(()) => {}
                Err(Fail::Cmd(e)) => return Err(Diagnostic::locate(file, &line, &e)),
                Err(Fail::Located(d)) => return Err(*d),
            }
            if self.quit_requested {
                break;
            }
        }
        Ok(())
    }

    /// Whether the last script or entry was stopped by Ctrl-C (or SIGTERM).
    pub fn interrupted(&self) -> bool {
        self.cancel.is_cancelled()
    }

    /// Execute one logical line as a transaction.
    pub fn execute(&mut self, line: &str, out: &mut Vec<OutLine>) -> Result<(), Fail> {
        let cmd = parse_command(line).map_err(CommandError::from)?;
        // Definitions and `set` check everything before their first change, so they
        // need no snapshot: copying a model of 20 000 objects for each of them made
        // defining them quadratic.
        let kw = cmd.keyword.node.as_str();
        let atomic = crate::model::Kind::from_keyword(kw).is_some() || kw == "set";
        let snapshot = (!atomic).then(|| self.state.clone());
        self.keep_on_error = false;
        let result = commands::dispatch(self, &cmd, line, out);
        out.extend(
            crate::output::atomic::take_stale_reports()
                .into_iter()
                .map(OutLine::Warning),
        );
        if let Some(snapshot) = snapshot.filter(|_| result.is_err() && !self.keep_on_error) {
            self.state = snapshot;
        }
        result
    }

    /// `source FILE`: run another script inside this one (a nested transaction).
    pub fn source(&mut self, path: &str, out: &mut Vec<OutLine>) -> Result<(), Fail> {
        let text = script_file::read(path).map_err(|e| match e {
            script_file::ScriptFileError::Io(m) if !std::path::Path::new(path).exists() => {
                Fail::Cmd(CommandError::new(m).hint("paths are relative to the working directory"))
            }
            script_file::ScriptFileError::Io(m) => Fail::Cmd(CommandError::new(m)),
            script_file::ScriptFileError::Located(d) => Fail::Located(d),
        })?;
        self.source_text(&text, path, out)
    }

    /// Run script text labelled `label` inside this session (a nested transaction).
    pub fn source_text(
        &mut self,
        text: &str,
        label: &str,
        out: &mut Vec<OutLine>,
    ) -> Result<(), Fail> {
        if self.depth >= MAX_DEPTH {
            return Err(
                CommandError::new(format!("source nested more than {MAX_DEPTH} deep"))
                    .hint("a script probably sources itself")
                    .into(),
            );
        }
        self.depth += 1;
        let outer = std::mem::replace(&mut self.file, label.to_string());
        let mut sink = |l: &OutLine| out.push(l.clone());
        let result = self.run_lines(text, label, &mut sink);
        self.file = outer;
        self.depth -= 1;
        result.map_err(|d| Fail::Located(Box::new(d)))
    }

    /// The file being executed (for messages).
    pub fn file(&self) -> &str {
        &self.file
    }
}
