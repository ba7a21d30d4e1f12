//! Poles: the force elements between a train and its rails (magnet poles and, for
//! wheel–rail vehicles, contact points), with the geometry the coupled solver needs.

use crate::track::alignment::Side;
use serde::{Deserialize, Serialize};

/// What a force element is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoleKind {
    /// Levitation pole: force up on the vehicle (down on the rail).
    Levitation,
    /// Equivalent guidance pole: force lateral, towards the track centreline.
    Guidance,
    /// Linear wheel–rail contact.
    Contact,
}

/// One force element of the train.
///
/// The gap (for contacts: the compression) is h = h_ref + n·(u_rail + r_irr − u_pole)
/// with n = `direction`, the unit direction of the force on the vehicle; the force on the
/// rail is −F n. Levitation: n = +Z (rail above the magnet, rail up opens the gap);
/// guidance: n = −Y on the left, +Y on the right; contacts: n = +Z or +Y.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pole {
    pub name: String,
    pub kind: PoleKind,
    pub side: Side,
    /// Index of the magnet in [`crate::train::Train::magnets`] (None for contacts).
    pub magnet: Option<usize>,
    /// Index of the body carrying the pole.
    pub body: usize,
    /// Along-train offset (nominal x, positive forwards): the pole is at arc length
    /// s = s_ref + x, s_ref being the arc length of the train's x = 0 point.
    pub x: f64,
    /// Nominal position of the pole, m.
    pub at: [f64; 3],
    /// Unit direction of the force on the vehicle (x, y, z).
    pub direction: [f64; 3],
    /// Pole size factor σ (1 = standard pole).
    pub size: f64,
}

impl Pole {
    /// Component of a rail-side vector (dy, dz) along the pole's direction: the part of
    /// a rail displacement or irregularity that opens the gap.
    pub fn project(&self, dy: f64, dz: f64) -> f64 {
        self.direction[1] * dy + self.direction[2] * dz
    }
}

/// A magnet after building: its poles are the contiguous range `poles`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MagnetInfo {
    pub name: String,
    pub kind: PoleKind,
    pub side: Side,
    pub body: usize,
    pub poles: std::ops::Range<usize>,
}
