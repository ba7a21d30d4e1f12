//! EN 12299 mean comfort index N_MV (standard method).
//!
//! a_x and a_y are weighted with Wd, a_z with Wb ([`super::weighting`]); each weighted
//! signal is cut into consecutive 5 s blocks, the r.m.s. of each block taken, and the 95th
//! percentile of those values kept: N_MV = 6·√((a_XP95)² + (a_YP95)² + (a_ZP95)²), in m/s²
//! inside the root (EN 12299 uses a 5 min record: 60 blocks). The percentile interpolates
//! linearly between order statistics (rank p·(n − 1)). An incomplete last block is dropped;
//! `discard_start` skips the start-up transient of the weighting filters.

use serde::{Deserialize, Serialize};

use super::error::{finite, positive, ComfortError};
use super::weighting::Weighting;

/// Options of the mean comfort evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanComfortOptions {
    /// Block length for the r.m.s. values, s (EN 12299: 5 s).
    pub block: f64,
    /// Percentile of the block r.m.s. values, % (EN 12299: 95).
    pub percentile: f64,
    /// Time skipped at the start before the first block, s.
    pub discard_start: f64,
}

impl Default for MeanComfortOptions {
    fn default() -> Self {
        Self {
            block: 5.0,
            percentile: 95.0,
            discard_start: 0.0,
        }
    }
}

/// Block r.m.s. values of one weighted axis and their percentile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisComfort {
    /// Weighted r.m.s. of each block, m/s².
    pub block_rms: Vec<f64>,
    /// The requested percentile of `block_rms`, m/s².
    pub percentile: f64,
}

/// EN 12299 comfort scale of N_MV.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ComfortRating {
    /// N < 1
    VeryComfortable,
    /// 1 ≤ N < 2
    Comfortable,
    /// 2 ≤ N < 4
    Medium,
    /// 4 ≤ N < 5
    Uncomfortable,
    /// N ≥ 5
    VeryUncomfortable,
}

impl ComfortRating {
    pub fn of(n: f64) -> Self {
        match n {
            n if n < 1.0 => ComfortRating::VeryComfortable,
            n if n < 2.0 => ComfortRating::Comfortable,
            n if n < 4.0 => ComfortRating::Medium,
            n if n < 5.0 => ComfortRating::Uncomfortable,
            _ => ComfortRating::VeryUncomfortable,
        }
    }
}

/// Result of the N_MV evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeanComfort {
    /// Start time of each block, s.
    pub block_start: Vec<f64>,
    pub x: AxisComfort,
    pub y: AxisComfort,
    pub z: AxisComfort,
    /// N_MV (dimensionless).
    pub n_mv: f64,
    pub rating: ComfortRating,
}

/// N_MV from car-body floor accelerations a_x, a_y, a_z (m/s²) sampled at `dt`.
pub fn mean_comfort(
    ax: &[f64],
    ay: &[f64],
    az: &[f64],
    dt: f64,
    options: &MeanComfortOptions,
) -> Result<MeanComfort, ComfortError> {
    positive("dt", dt)?;
    let block = positive("block length", options.block)?;
    let p = finite("percentile", options.percentile)?;
    if !(0.0..=100.0).contains(&p) {
        return Err(ComfortError::InvalidInput {
            name: "percentile",
            value: p,
            expected: "must be between 0 and 100 (%)",
        });
    }
    if finite("discard_start", options.discard_start)? < 0.0 {
        return Err(ComfortError::InvalidInput {
            name: "discard_start",
            value: options.discard_start,
            expected: "must be zero or positive (s)",
        });
    }
    for (name, len) in [("a_y", ay.len()), ("a_z", az.len())] {
        if len != ax.len() {
            return Err(ComfortError::LengthMismatch {
                first: "a_x",
                first_len: ax.len(),
                second: name,
                second_len: len,
            });
        }
    }
    let per_block = (block / dt).round() as usize;
    let skip = (options.discard_start / dt).round() as usize;
    let blocks = ax.len().saturating_sub(skip) / per_block.max(1);
    if per_block == 0 || blocks == 0 {
        return Err(ComfortError::RecordTooShort {
            duration: dt * ax.len() as f64,
            needed: options.discard_start + block,
            what: "one r.m.s. block after the discarded start",
        });
    }
    let axis = |x: &[f64], w: Weighting| -> Result<AxisComfort, ComfortError> {
        let weighted = w.apply(x, dt)?;
        let block_rms: Vec<f64> = (0..blocks)
            .map(|b| {
                let s = &weighted[skip + b * per_block..skip + (b + 1) * per_block];
                (s.iter().map(|v| v * v).sum::<f64>() / s.len() as f64).sqrt()
            })
            .collect();
        Ok(AxisComfort {
            percentile: percentile(&block_rms, p),
            block_rms,
        })
    };
    let (x, y, z) = (
        axis(ax, Weighting::Wd)?,
        axis(ay, Weighting::Wd)?,
        axis(az, Weighting::Wb)?,
    );
    let n_mv = 6.0 * (x.percentile.powi(2) + y.percentile.powi(2) + z.percentile.powi(2)).sqrt();
    Ok(MeanComfort {
        block_start: (0..blocks)
            .map(|b| (skip + b * per_block) as f64 * dt)
            .collect(),
        x,
        y,
        z,
        n_mv,
        rating: ComfortRating::of(n_mv),
    })
}

/// Percentile `p` (%) with linear interpolation at rank p·(n − 1); `values` non-empty.
pub fn percentile(values: &[f64], p: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = p / 100.0 * (v.len() - 1) as f64;
    let i = rank.floor() as usize;
    let j = (i + 1).min(v.len() - 1);
    v[i] + (rank - i as f64) * (v[j] - v[i])
}
