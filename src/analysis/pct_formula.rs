//! The EN 12299 PCT formula applied to the three intermediate quantities.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::posture::PctConstants;

/// The three intermediate quantities of PCT: maxima of absolute values.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PctQuantities {
    /// Maximum lateral acceleration ÿ, m/s².
    pub lateral_acceleration: f64,
    /// Maximum lateral jerk y⃛, m/s³.
    pub lateral_jerk: f64,
    /// Maximum roll velocity φ̇, rad/s.
    pub roll_velocity: f64,
}

/// PCT and its two parts, as fractions (0.0914 means 9.14 %).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PctValue {
    /// Lateral part max(a·ÿ + b·y⃛ − c, 0).
    pub pct1: f64,
    /// Roll part (d·φ̇)^h.
    pub pct2: f64,
    /// PCT1 + PCT2.
    pub total: f64,
}

impl PctConstants {
    /// PCT of the given intermediate quantities (absolute values are taken).
    pub fn evaluate(&self, q: &PctQuantities) -> PctValue {
        let lateral = self.a * q.lateral_acceleration.abs() + self.b * q.lateral_jerk.abs();
        let pct1 = (lateral - self.c).max(0.0);
        let pct2 = (self.d * q.roll_velocity.abs()).powf(self.h);
        PctValue {
            pct1,
            pct2,
            total: pct1 + pct2,
        }
    }
}

/// A fraction expressed in percent (display helper).
pub fn percent(fraction: f64) -> f64 {
    100.0 * fraction
}

impl PctValue {
    /// (PCT1, PCT2, PCT) in percent.
    pub fn percent(&self) -> (f64, f64, f64) {
        (percent(self.pct1), percent(self.pct2), percent(self.total))
    }
}

impl fmt::Display for PctValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (p1, p2, p) = self.percent();
        write!(f, "PCT1 = {p1:.2} %, PCT2 = {p2:.2} %, PCT = {p:.2} %")
    }
}
