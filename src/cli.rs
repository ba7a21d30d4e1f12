//! Command line: `guideway` (interactive), `guideway run FILE|-`, `guideway check FILE`.
//! Exit status: 0 success, 1 script error, 2 usage error, 130 interrupted (SIGINT),
//! 128 + N killed by signal N (SIGTERM, SIGHUP: temporary files removed first).

use clap::{Parser, Subcommand};
use guideway::session::{OutLine, Session};
use std::io::{IsTerminal, Write};

#[derive(Parser)]
#[command(
    name = "guideway",
    version,
    about = "Maglev train - flexible viaduct dynamics workbench",
    after_help = "Environment:\n  GUIDEWAY_HISTORY  the REPL's history file (default ~/.guideway_history)\n  \
                  GUIDEWAY_SIMD     baseline | avx2 | avx512: cap the viaduct's vector kernels \
                  (default: the widest this CPU has)"
)]
struct Cli {
    /// No progress bars or chatter: only query results and errors.
    #[arg(long, short, global = true)]
    quiet: bool,
    /// How query results are written to standard output: `text` (name = value unit)
    /// or `json` (one JSON object per result: name, value, unit, time).
    #[arg(long, global = true, value_enum, default_value_t = Format::Text)]
    format: Format,
    #[command(subcommand)]
    command: Option<Cmd>,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    Text,
    Json,
}

#[derive(Subcommand)]
enum Cmd {
    /// Replay a script (FILE.gw, or - for standard input).
    Run { file: String },
    /// Parse and validate a script without running it or writing files.
    Check { file: String },
}

/// Print one output line; a closed pipe ends the program quietly.
pub fn emit(line: &OutLine, quiet: bool) {
    let r = match line {
        OutLine::Result(s) => writeln!(std::io::stdout().lock(), "{s}"),
        OutLine::Info(s) if !quiet => writeln!(std::io::stderr().lock(), "{s}"),
        OutLine::Info(_) => Ok(()),
        OutLine::Warning(s) => writeln!(std::io::stderr().lock(), "warning: {s}"),
        OutLine::Note(s) => writeln!(std::io::stderr().lock(), "note: {s}"),
    };
    if r.is_err() {
        std::process::exit(0);
    }
}

/// Print a diagnostic or message on stderr; a closed stderr is ignored.
pub fn report(text: &dyn std::fmt::Display) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// Ctrl-C cancels the running command (it stops within a second, keeping what it has
/// computed, and a script stops after it); a second one while cancelling quits at
/// once. SIGTERM and SIGHUP remove the temporary files being written and quit.
pub fn install_interrupt(session: &Session) {
    let token = session.cancel.clone();
    let _ = ctrlc::set_handler(move || {
        if token.is_cancelled() {
            guideway::output::atomic::remove_temp_files_now();
            report(&"guideway: interrupted twice: stopping now");
            std::process::exit(130);
        }
        token.cancel();
    });
    termination::install();
}

#[cfg(unix)]
mod termination {
    const SIGHUP: i32 = 1;
    const SIGTERM: i32 = 15;
    extern "C" {
        fn signal(sig: i32, handler: extern "C" fn(i32)) -> usize;
        fn write(fd: i32, buf: *const u8, n: usize) -> isize;
        fn _exit(code: i32) -> !;
    }

    /// Async-signal-safe: unlink, write and _exit only.
    extern "C" fn on_signal(sig: i32) {
        guideway::output::atomic::remove_temp_files_now();
        let msg = b"guideway: terminated\n";
        // SAFETY: plain system calls on valid buffers, then exit without unwinding.
        unsafe {
            write(2, msg.as_ptr(), msg.len());
            _exit(128 + sig);
        }
    }

    pub fn install() {
        // SAFETY: the handler only makes async-signal-safe calls.
        unsafe {
            signal(SIGTERM, on_signal);
            signal(SIGHUP, on_signal);
        }
    }
}

#[cfg(not(unix))]
mod termination {
    pub fn install() {}
}

/// The script text and its label, or the message and exit status.
fn read_script(file: &str) -> Result<(String, String), (String, i32)> {
    use guideway::session::script_file::{read, read_from, ScriptFileError};
    let (result, label) = if file == "-" {
        (read_from(std::io::stdin().lock(), "<stdin>"), "<stdin>")
    } else {
        (read(file), file)
    };
    result.map(|t| (t, label.to_string())).map_err(|e| match e {
        ScriptFileError::Io(m) => (format!("guideway: {m}"), 2),
        ScriptFileError::Located(d) => (d.to_string(), 1),
    })
}

/// Print a result line as JSON (`--format json`); other lines as in text.
fn emit_json(json: &mut guideway::output::json::JsonLines, line: &OutLine, quiet: bool) {
    match line {
        OutLine::Result(s) => json
            .push(s)
            .iter()
            .for_each(|j| emit(&OutLine::Result(j.clone()), quiet)),
        other => emit(other, quiet),
    }
}

fn batch(file: &str, quiet: bool, dry_run: bool, format: Format) -> i32 {
    let (text, label) = match read_script(file) {
        Ok(x) => x,
        Err((message, code)) => {
            report(&message);
            return code;
        }
    };
    let mut session = Session::new();
    session.dry_run = dry_run;
    if !quiet && std::io::stderr().is_terminal() {
        session.progress = Box::new(crate::progress_bar::Bar::default());
    }
    install_interrupt(&session);
    let mut json = guideway::output::json::JsonLines::new();
    let result = session.run_script(&text, &label, &mut |l| match format {
        Format::Text => emit(l, quiet),
        Format::Json => emit_json(&mut json, l, quiet),
    });
    if let Some(j) = json.flush() {
        emit(&OutLine::Result(j), quiet);
    }
    let interrupted = session.interrupted();
    match result {
        Ok(()) if interrupted => {
            report(&format!("{label}: interrupted at the last command"));
            130
        }
        Ok(()) => {
            if dry_run && !quiet {
                report(&format!("{label}: ok"));
            }
            0
        }
        Err(d) => {
            report(&d);
            if interrupted {
                130
            } else {
                1
            }
        }
    }
}

pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    if let Err(msg) = cap_simd_from_env() {
        report(&msg);
        return 2;
    }
    match cli.command {
        Some(Cmd::Run { file }) => batch(&file, cli.quiet, false, cli.format),
        Some(Cmd::Check { file }) => batch(&file, cli.quiet, true, cli.format),
        None if !std::io::stdin().is_terminal() => batch("-", cli.quiet, false, cli.format),
        None => crate::repl::run(cli.quiet),
    }
}

/// `GUIDEWAY_SIMD=baseline|avx2|avx512` caps guideway's own vector kernels, so that this
/// machine runs and times the kernels of a machine of another kind (each level sums in
/// its own order: the results agree to rounding); unset, the widest the CPU has is used.
fn cap_simd_from_env() -> Result<(), String> {
    use guideway::viaduct::kernels::{cap_simd, SimdLevel};
    let Ok(v) = std::env::var("GUIDEWAY_SIMD") else {
        return Ok(());
    };
    let level = SimdLevel::from_name(&v).ok_or_else(|| {
        format!(
            "error: GUIDEWAY_SIMD={v:?} is not a kernel level\n  hint: baseline, avx2 or \
             avx512 (this CPU has {}), or unset it for the widest",
            SimdLevel::detected().name()
        )
    })?;
    cap_simd(level);
    Ok(())
}
