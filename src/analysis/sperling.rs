//! Sperling's ride index Wz.
//!
//! For a harmonic of amplitude a (cm/s²) at frequency f (Hz): Wz = 0.896·(a³·F(f)/f)^(1/10);
//! for a spectrum the tenth powers add: Wz = 0.896·(Σ aₖ³·F(fₖ)/fₖ)^(1/10), summed over the
//! lines of the record's amplitude spectrum (one-sided, aₖ = 2|Xₖ|/N) inside a band
//! (default 0.5–30 Hz). The result depends on the record length for broadband signals
//! (the line spacing is 1/T); Sperling's index is not standardised in that respect.
//!
//! Weighting (the usual form, e.g. Garg & Dukkipati 1984):
//! vertical F(f) = 0.588·√((1.911 f² + (0.25 f²)²)/((1 − 0.277 f²)² + (1.563 f − 0.0368 f³)²)),
//! lateral F(f) = 1.25·F_vertical(f).

use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

use super::error::{finite_series, positive, ComfortError};

/// Direction of the acceleration for Sperling's weighting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SperlingDirection {
    Vertical,
    Lateral,
}

/// Sperling's frequency weighting F(f).
pub fn sperling_weighting(f: f64, direction: SperlingDirection) -> f64 {
    let f2 = f * f;
    let num = 1.911 * f2 + (0.25 * f2).powi(2);
    let den = (1.0 - 0.277 * f2).powi(2) + (1.563 * f - 0.0368 * f2 * f).powi(2);
    let vertical = 0.588 * (num / den).sqrt();
    match direction {
        SperlingDirection::Vertical => vertical,
        SperlingDirection::Lateral => 1.25 * vertical,
    }
}

/// Sperling index and what went into it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SperlingIndex {
    pub wz: f64,
    /// Number of spectral lines summed.
    pub lines: usize,
    /// Line spacing 1/T, Hz.
    pub resolution: f64,
}

/// Sperling index of an acceleration record `a` (m/s²) sampled at `dt`, band (Hz).
pub fn sperling_index(
    a: &[f64],
    dt: f64,
    direction: SperlingDirection,
    band: (f64, f64),
) -> Result<SperlingIndex, ComfortError> {
    positive("dt", dt)?;
    positive("lower band frequency", band.0)?;
    positive("upper band frequency", band.1)?;
    finite_series("acceleration", a)?;
    if a.len() < 4 {
        return Err(ComfortError::RecordTooShort {
            duration: dt * a.len() as f64,
            needed: 4.0 * dt,
            what: "a spectrum",
        });
    }
    let n = a.len();
    let mean = a.iter().sum::<f64>() / n as f64;
    let mut input: Vec<f64> = a.iter().map(|v| v - mean).collect();
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut spectrum = fft.make_output_vec();
    fft.process(&mut input, &mut spectrum)
        .map_err(|e| ComfortError::Infeasible {
            reason: format!("FFT failed: {e}"),
        })?;
    let df = 1.0 / (n as f64 * dt);
    let mut sum = 0.0;
    let mut lines = 0;
    for (k, x) in spectrum.iter().enumerate().skip(1) {
        let f = k as f64 * df;
        if f < band.0 || f > band.1 {
            continue;
        }
        // One-sided amplitude; the Nyquist line (even n) is not doubled.
        let scale = if 2 * k == n { 1.0 } else { 2.0 };
        let amp_cm = 100.0 * scale * x.norm() / n as f64;
        sum += amp_cm.powi(3) * sperling_weighting(f, direction) / f;
        lines += 1;
    }
    Ok(SperlingIndex {
        wz: 0.896 * sum.powf(0.1),
        lines,
        resolution: df,
    })
}
