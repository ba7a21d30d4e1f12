//! Errors of the comfort and alignment analyses.

use thiserror::Error;

/// Why a comfort evaluation or an alignment optimisation could not be done.
///
/// Every message names the offending input and says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ComfortError {
    /// A scalar input is out of its physical range.
    #[error("invalid {name} = {value}: {expected}")]
    InvalidInput {
        name: &'static str,
        value: f64,
        expected: &'static str,
    },
    /// A time series contains NaN or infinity.
    #[error("{name} contains a non-finite sample at index {index}: clean the signal first")]
    NonFiniteSample { name: &'static str, index: usize },
    /// Two series that must be sampled together have different lengths.
    #[error("{first} has {first_len} samples but {second} has {second_len}: give both on the same time grid")]
    LengthMismatch {
        first: &'static str,
        first_len: usize,
        second: &'static str,
        second_len: usize,
    },
    /// The record is too short for the requested averaging.
    #[error("record of {duration:.3} s is too short: {what} needs at least {needed:.3} s")]
    RecordTooShort {
        duration: f64,
        needed: f64,
        what: &'static str,
    },
    /// The two transitions overlap: there is no room for them on the curve.
    #[error(
        "transitions overlap: R·Δψ = {arc_room:.2} m < Lt = {transition_length:.2} m; \
         use a larger radius, a shorter transition or a larger deflection"
    )]
    OverlappingTransitions {
        arc_room: f64,
        transition_length: f64,
    },
    /// No alignment satisfies all the limits.
    #[error("no feasible alignment: {reason}")]
    Infeasible { reason: String },
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ComfortError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ComfortError::InvalidInput {
            name,
            value,
            expected: "must be a finite number greater than zero",
        })
    }
}

/// Check that `value` is finite.
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ComfortError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ComfortError::InvalidInput {
            name,
            value,
            expected: "must be a finite number",
        })
    }
}

/// Check that every sample of a series is finite.
pub(crate) fn finite_series(name: &'static str, x: &[f64]) -> Result<(), ComfortError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(ComfortError::NonFiniteSample { name, index }),
        None => Ok(()),
    }
}
