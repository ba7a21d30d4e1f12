//! The `guideway` binary: command-line parsing and exit codes; the work is done by
//! the library's session, driven by the REPL or by batch replay.

mod allocator_policy;
mod cli;
mod progress_bar;
mod repl;

fn main() {
    allocator_policy::apply();
    std::process::exit(cli::main());
}
