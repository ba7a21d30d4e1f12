//! Rayleigh damping C = α M + β K.

use super::error::{non_negative, positive, ViaductError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the structural damping is specified.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum DampingSpec {
    /// No structural damping (bearing dashpots still act).
    None,
    /// Ratio `zeta` at the two frequencies `f1`, `f2` (Hz); α, β computed with ω in rad/s.
    Rayleigh { zeta: f64, f1: f64, f2: f64 },
    /// Explicit coefficients (α in 1/s, β in s).
    Coefficients { alpha: f64, beta: f64 },
}

impl Default for DampingSpec {
    /// The SML value: 2 % at 6 Hz and 500 Hz (α ≈ 1.490 s⁻¹, β ≈ 1.26e-5 s).
    fn default() -> Self {
        DampingSpec::Rayleigh {
            zeta: 0.02,
            f1: 6.0,
            f2: 500.0,
        }
    }
}

impl DampingSpec {
    /// The coefficients printed in the source (α = 0.2368, β = 8.8e-5). They come from
    /// using Hz as if they were rad/s (and 450 Hz for β): in rad/s they give ≈ 0.5 % at 6 Hz
    /// and ≈ 13 % at 463 Hz. Offered for comparison with the source only.
    pub fn sml_printed() -> Self {
        DampingSpec::Coefficients {
            alpha: 0.2368,
            beta: 8.8e-5,
        }
    }

    /// (α, β).
    pub fn coefficients(&self) -> Result<(f64, f64), ViaductError> {
        match *self {
            DampingSpec::None => Ok((0.0, 0.0)),
            DampingSpec::Rayleigh { zeta, f1, f2 } => {
                non_negative("damping.zeta", zeta)?;
                positive("damping.f1", f1)?;
                positive("damping.f2", f2)?;
                if (f2 - f1).abs() < 1e-12 * f1 {
                    return Err(ViaductError::InvalidSpec {
                        field: "damping.f2",
                        value: format!("{f2}"),
                        hint: "the two Rayleigh frequencies must differ",
                    });
                }
                let (w1, w2) = (2.0 * PI * f1, 2.0 * PI * f2);
                Ok((2.0 * zeta * w1 * w2 / (w1 + w2), 2.0 * zeta / (w1 + w2)))
            }
            DampingSpec::Coefficients { alpha, beta } => {
                non_negative("damping.alpha", alpha)?;
                non_negative("damping.beta", beta)?;
                Ok((alpha, beta))
            }
        }
    }
}

/// Damping ratio of Rayleigh damping at circular frequency ω (rad/s).
pub fn rayleigh_ratio(alpha: f64, beta: f64, omega: f64) -> f64 {
    if omega > 0.0 {
        alpha / (2.0 * omega) + 0.5 * beta * omega
    } else {
        0.0
    }
}
