//! Rigid-body degrees of freedom and the component order used everywhere.

use serde::{Deserialize, Serialize};

/// A degree of freedom of a rigid body in its (track-following) frame.
///
/// Motion along X (along the track) is not modelled: a body never has an X DOF, but its
/// points still move along X through pitch and yaw (u_p = u + θ × r), which matters for
/// the inertia of bodies that follow a master body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dof {
    /// Lateral translation (positive left), m.
    Y,
    /// Vertical translation (positive up), m.
    Z,
    /// Rotation about X (rad).
    Roll,
    /// Rotation about Y (rad, right-handed: nose down is positive).
    Pitch,
    /// Rotation about Z (rad).
    Yaw,
}

impl Dof {
    pub const ALL: [Dof; 5] = [Dof::Y, Dof::Z, Dof::Roll, Dof::Pitch, Dof::Yaw];

    /// Index of this DOF in a body's 6-component motion (x, y, z, roll, pitch, yaw).
    pub fn component(self) -> usize {
        match self {
            Dof::Y => 1,
            Dof::Z => 2,
            Dof::Roll => 3,
            Dof::Pitch => 4,
            Dof::Yaw => 5,
        }
    }

    pub fn is_rotation(self) -> bool {
        matches!(self, Dof::Roll | Dof::Pitch | Dof::Yaw)
    }

    pub fn name(self) -> &'static str {
        match self {
            Dof::Y => "y",
            Dof::Z => "z",
            Dof::Roll => "roll",
            Dof::Pitch => "pitch",
            Dof::Yaw => "yaw",
        }
    }
}

/// Number of motion components of a body reference point: x, y, z, roll, pitch, yaw.
pub const COMPONENTS: usize = 6;
