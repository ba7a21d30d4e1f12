//! Stator installation error: a random offset constant over each stator segment.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

/// SML pole pitch, the stator segment length, m.
pub const POLE_PITCH: f64 = 0.258;

/// Uniform random offset in [0, `max`) m, constant over segments `[m·pitch, (m+1)·pitch)`
/// of the arc length. The offset has a mean of `max/2` (as in the source: 0 … 1 mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StatorError {
    /// Largest offset, m (SML: 0.001).
    pub max: f64,
    /// Segment length, m (SML: one pole pitch, 0.258).
    pub pitch: f64,
    /// Also add it to the lateral profiles (default: vertical only, where the stator
    /// packs are).
    pub lateral: bool,
}

impl Default for StatorError {
    fn default() -> Self {
        StatorError {
            max: 0.001,
            pitch: POLE_PITCH,
            lateral: false,
        }
    }
}

/// Offsets of the segments covering [start, end], m.
#[derive(Debug, Clone)]
pub(crate) struct StatorOffsets {
    inv_pitch: f64,
    first: i64,
    offsets: Vec<f64>,
}

impl StatorOffsets {
    pub fn new(spec: &StatorError, start: f64, end: f64, seed: u64) -> StatorOffsets {
        let first = (start / spec.pitch).floor() as i64;
        let last = (end / spec.pitch).floor() as i64;
        let mut rng = Pcg64::seed_from_u64(seed);
        let offsets = (first..=last)
            .map(|_| spec.max * rng.random::<f64>())
            .collect();
        StatorOffsets {
            inv_pitch: 1.0 / spec.pitch,
            first,
            offsets,
        }
    }

    /// Offset at `s` (0 outside the covered range), m.
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        let m = floor_i64(s * self.inv_pitch) - self.first;
        if m < 0 {
            return 0.0;
        }
        self.offsets.get(m as usize).copied().unwrap_or(0.0)
    }
}

/// ⌊x⌋ as an i64, exactly `x.floor() as i64` (saturating, NaN → 0), without the libm call
/// `floor` is on the x86-64 baseline (the offset is read per pole and step).
#[inline]
fn floor_i64(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::floor_i64;

    #[test]
    fn floor_without_libm_is_floor() {
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1.0 - f64::EPSILON,
            1.0 - f64::EPSILON / 2.0,
            2f64.powi(53) + 2.0,
            -(2f64.powi(53)) - 2.0,
            2f64.powi(63),
            -(2f64.powi(63)),
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
        ];
        xs.extend((-2000..2000).map(|k| k as f64 * 0.37 + 0.001 * (k % 7) as f64));
        for x in xs {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
        }
    }
}
