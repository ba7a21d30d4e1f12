//! Typed errors of the train subsystem.

use thiserror::Error;

/// Everything that can go wrong when building or running a train model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrainError {
    /// The vehicle or controller description is inconsistent; the message says what to change.
    #[error("invalid train specification: {0}")]
    InvalidSpec(String),
    /// A body's degree of freedom carries neither mass nor inertia (M would be singular).
    #[error("degree of freedom {dof} of body '{body}' has no mass or inertia: give the body a mass/inertia for it or remove the DOF")]
    MasslessDof { body: String, dof: String },
    /// The springs and supports do not hold every DOF (a mechanism) in the static solution.
    #[error("the vehicle is not statically supported ({0}): add springs, magnets or contacts that hold every DOF")]
    NotSupported(String),
    /// A pole would need an attracting force of the wrong sign to carry its static load.
    #[error("pole {pole} needs a non-positive static force {force:.1} N: the vehicle cannot hang on its magnets this way")]
    NegativePoleLoad { pole: usize, force: f64 },
    /// A gap closed (h below the lower limit) during a run.
    #[error("gap of pole {pole} closed at t = {time:.6} s (h = {gap:.6e} m, limit {limit:.3e} m)")]
    GapClosed {
        time: f64,
        pole: usize,
        gap: f64,
        limit: f64,
    },
    /// A gap opened beyond the upper limit during a run.
    #[error("gap of pole {pole} opened beyond the limit at t = {time:.6} s (h = {gap:.6e} m, limit {limit:.3e} m)")]
    GapOpened {
        time: f64,
        pole: usize,
        gap: f64,
        limit: f64,
    },
    /// The state became NaN or infinite.
    #[error("the train state diverged (NaN/inf) at t = {time:.6} s: reduce the time step or check the controller")]
    Diverged { time: f64 },
    /// The magnet-force iteration of a step did not converge.
    #[error("the magnet force iteration did not converge at t = {time:.6} s after {iterations} iterations (gap change {residual:.3e} m): reduce the time step")]
    NotConverged {
        time: f64,
        iterations: usize,
        residual: f64,
    },
    /// A numerical factorisation failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A buffer passed to a per-step function has the wrong length.
    #[error("buffer '{name}' has length {got}, expected {expected}")]
    BufferLength {
        name: &'static str,
        got: usize,
        expected: usize,
    },
}

pub type TrainResult<T> = Result<T, TrainError>;
