//! Deck acceleration check (EN 1990 Annex A2, A2.4.4.2.1).
//!
//! The peak deck acceleration, taken from the record low-passed at the highest frequency
//! the check must consider (EN 1990 A2: max(30 Hz, 1.5 f1, f3), f1 the first and f3 the
//! third vertical mode), must stay below 3.5 m/s² on ballasted track and 5 m/s² on direct
//! fastening. The filter is the zero-phase Butterworth of [`super::filter`], so the time of
//! the peak stays where it happened.

use serde::{Deserialize, Serialize};

use super::error::{finite_series, positive, ComfortError};
use super::filter::zero_phase_lowpass;
use super::moving_average::{Peak, Series};

/// Track form on the deck, which sets the acceleration limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DeckTrack {
    /// Ballasted track: 3.5 m/s².
    Ballasted,
    /// Direct fastening (slab, maglev guideway): 5 m/s².
    DirectFastening,
}

impl DeckTrack {
    /// Peak acceleration limit, m/s².
    pub fn limit(self) -> f64 {
        match self {
            DeckTrack::Ballasted => 3.5,
            DeckTrack::DirectFastening => 5.0,
        }
    }
}

/// Cut-off of the check, Hz: max(30 Hz, 1.5·f1, f3).
pub fn en1990_cutoff(first_mode_hz: f64, third_mode_hz: Option<f64>) -> f64 {
    30f64
        .max(1.5 * first_mode_hz)
        .max(third_mode_hz.unwrap_or(0.0))
}

/// Result of the deck acceleration check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DeckAccelerationCheck {
    /// Peak of |a| of the filtered record (signed value and time).
    pub peak: Peak,
    pub limit: f64,
    pub cutoff: f64,
    /// |peak| / limit.
    pub utilisation: f64,
    pub passes: bool,
}

/// Check a deck acceleration record `a` (m/s², sampled at `dt`) against `limit` (m/s²)
/// after a low-pass at `cutoff` (Hz).
pub fn deck_acceleration_check(
    a: &[f64],
    dt: f64,
    cutoff: f64,
    limit: f64,
) -> Result<DeckAccelerationCheck, ComfortError> {
    positive("dt", dt)?;
    positive("cut-off", cutoff)?;
    positive("acceleration limit", limit)?;
    finite_series("deck acceleration", a)?;
    if a.is_empty() {
        return Err(ComfortError::RecordTooShort {
            duration: 0.0,
            needed: dt,
            what: "a peak",
        });
    }
    let filtered = zero_phase_lowpass(a, dt, cutoff);
    let series = Series {
        time: (0..a.len()).map(|i| i as f64 * dt).collect(),
        values: filtered,
    };
    let peak = series.peak_abs().unwrap_or_default();
    let utilisation = peak.value.abs() / limit;
    Ok(DeckAccelerationCheck {
        peak,
        limit,
        cutoff,
        utilisation,
        passes: utilisation <= 1.0,
    })
}
