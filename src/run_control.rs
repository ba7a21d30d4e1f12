//! Hooks a long computation uses to be cancelled and to report progress, without
//! knowing who asked (the REPL's Ctrl-C handler, a batch run, a test).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Shared cancellation flag: the front end sets it (Ctrl-C), the solver polls it
/// between steps and stops cleanly, keeping what it has computed.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
    /// Clear the flag before a new command starts.
    pub fn reset(&self) {
        self.0.store(false, Ordering::SeqCst);
    }
}

/// Progress of a long computation, in the computation's own units (e.g. simulated
/// seconds). Implementations must be cheap: solvers call `update` every few steps.
pub trait Progress: Send {
    /// Start a task of `total` units described by `label`.
    fn start(&mut self, label: &str, total: f64);
    /// `done` units out of the total are finished.
    fn update(&mut self, done: f64);
    /// The task ended (finished, cancelled or failed).
    fn finish(&mut self);
}

/// Progress that shows nothing (tests, `--quiet`, output not a terminal).
#[derive(Debug, Default, Clone, Copy)]
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&mut self, _label: &str, _total: f64) {}
    fn update(&mut self, _done: f64) {}
    fn finish(&mut self) {}
}

/// What a long computation gets from its caller.
pub struct RunControl<'a> {
    pub cancel: CancelToken,
    pub progress: &'a mut dyn Progress,
}
