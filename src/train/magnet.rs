//! Electromagnet pole physics in flux form.
//!
//! A pole of size σ (σ = 1 a standard pole) has force F = σK0 (i/h)², flux linkage
//! λ = L(h) i = 2σK0 i/h, and F = λ²/(4σK0): the force depends on the flux alone. Its
//! coil obeys dλ/dt + σR0 i = V. Scaling K0, R0 and the controller gains by σ keeps the
//! per-unit dynamics of a pole, so a concentrated magnet (σ = 12) behaves like its poles.

use crate::train::error::{TrainError, TrainResult};
use serde::{Deserialize, Serialize};

/// Coil and magnetic circuit of a standard pole (defaults: SML, table B4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ElectromagnetSpec {
    /// Force coefficient μ0 Nm² Aw / 4, N·m²/A².
    pub k0: f64,
    /// Coil resistance, Ω.
    pub r0: f64,
    /// Nominal air gap, m.
    pub h0: f64,
    /// Nominal static force per pole P0, N (used to design LQR gains; the static state
    /// of each pole is computed from the actual loads).
    pub nominal_force: f64,
}

impl Default for ElectromagnetSpec {
    fn default() -> Self {
        Self {
            k0: 9.161e-4,
            r0: 1.0,
            h0: 0.010,
            nominal_force: 2809.7,
        }
    }
}

impl ElectromagnetSpec {
    pub fn validate(&self) -> TrainResult<()> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(self.k0) && ok(self.r0) && ok(self.h0) && ok(self.nominal_force)) {
            return Err(TrainError::InvalidSpec(format!(
                "electromagnet k0, r0, h0 and nominal force must be positive and finite (got k0={}, r0={}, h0={}, P0={})",
                self.k0, self.r0, self.h0, self.nominal_force
            )));
        }
        Ok(())
    }

    /// F = σK0 (i/h)².
    pub fn force(&self, size: f64, i: f64, h: f64) -> f64 {
        size * self.k0 * (i / h).powi(2)
    }

    /// λ = 2σK0 i / h.
    pub fn flux(&self, size: f64, i: f64, h: f64) -> f64 {
        2.0 * size * self.k0 * i / h
    }

    /// i = λ h / (2σK0).
    pub fn current(&self, size: f64, flux: f64, h: f64) -> f64 {
        flux * h / (2.0 * size * self.k0)
    }

    /// F = λ² / (4σK0).
    pub fn force_from_flux(&self, size: f64, flux: f64) -> f64 {
        flux * flux / (4.0 * size * self.k0)
    }

    /// Current that gives force F at gap h: i = h √(F/(σK0)).
    pub fn current_for_force(&self, size: f64, force: f64, h: f64) -> f64 {
        h * (force / (size * self.k0)).sqrt()
    }

    /// Nominal current i0 = h0 √(P0/K0) (17.513 A for the SML values).
    pub fn nominal_current(&self) -> f64 {
        self.current_for_force(1.0, self.nominal_force, self.h0)
    }

    /// Inductance at the nominal gap L0 = 2K0/h0 of a standard pole, H.
    pub fn nominal_inductance(&self) -> f64 {
        2.0 * self.k0 / self.h0
    }
}

/// Small-signal model of one standard pole carrying force `force` at h0 with the
/// current i0 = h0√(F/K0): ΔF = ki Δi − kh Δh, L0 Δi̇ = ΔV − R0 Δi + ki Δḣ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleLinearisation {
    pub i0: f64,
    /// ∂F/∂i = 2F/i0, N/A.
    pub ki: f64,
    /// −∂F/∂h = 2F/h0, N/m (the negative magnetic stiffness).
    pub kh: f64,
    pub l0: f64,
    pub r0: f64,
}

impl PoleLinearisation {
    pub fn new(em: &ElectromagnetSpec, force: f64) -> Self {
        let i0 = em.current_for_force(1.0, force, em.h0);
        Self {
            i0,
            ki: 2.0 * force / i0,
            kh: 2.0 * force / em.h0,
            l0: em.nominal_inductance(),
            r0: em.r0,
        }
    }
}
