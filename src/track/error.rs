//! Typed errors of the track subsystem: each says what is wrong and what to change.

use thiserror::Error;

/// A route (or curve-builder) specification that cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RouteError {
    #[error(
        "the route has no sections: add at least one straight, circular or transition section"
    )]
    Empty,
    #[error("rail gauge for cant hg = {0} m must be positive and finite (SML: 2.24 m)")]
    BadGauge(f64),
    #[error("section {index} ({kind}): length {length} m must be positive and finite")]
    BadLength {
        index: usize,
        kind: &'static str,
        length: f64,
    },
    #[error("section {index} ({kind}): radius {radius} m must be non-zero and finite (use a straight for infinite radius)")]
    BadRadius {
        index: usize,
        kind: &'static str,
        radius: f64,
    },
    #[error("section {index} ({kind}): cant {cant_deg:.3}° must be below 90° in magnitude (height difference {hd} m must be below the gauge {gauge} m)")]
    CantTooLarge {
        index: usize,
        kind: &'static str,
        cant_deg: f64,
        hd: f64,
        gauge: f64,
    },
    #[error("section {index} ({kind}): cant {cant_deg:.3}° on straight track (zero curvature) has no outer rail; give a radius or set cant = 0")]
    CantWithoutCurvature {
        index: usize,
        kind: &'static str,
        cant_deg: f64,
    },
    #[error("section {index} ({kind}): value {value} is not a finite number")]
    NotFinite {
        index: usize,
        kind: &'static str,
        value: f64,
    },
    #[error("curve between straights: {what} = {value} must be {requirement}")]
    BadCurveParameter {
        what: &'static str,
        value: f64,
        requirement: &'static str,
    },
    #[error("curve between straights: the two transitions overlap — the arc R·Δψ − Lt = {arc:.3} m is negative (R·Δψ = {r_dpsi:.3} m < Lt = {lt:.3} m); increase the radius or the deflection, or shorten the transitions")]
    TransitionsOverlap { arc: f64, r_dpsi: f64, lt: f64 },
}

/// An irregularity specification that cannot be sampled.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum IrregularityError {
    #[error("PSD '{name}' is not positive at Ω = {omega:.6} rad/m (S = {value:.6e} mm²/(rad/m)); check the parameter signs or narrow the band")]
    NonPositivePsd {
        name: String,
        omega: f64,
        value: f64,
    },
    #[error(
        "band Ω1 = {lo} … Ω2 = {hi} rad/m must satisfy 0 < Ω1 < Ω2 (default 0.042 … 24 rad/m)"
    )]
    BadBand { lo: f64, hi: f64 },
    #[error("number of spectral terms must be at least 1 (default 2000), got {0}")]
    BadTerms(usize),
    #[error("{what} = {value} must be {requirement}")]
    BadParameter {
        what: &'static str,
        value: f64,
        requirement: &'static str,
    },
}
