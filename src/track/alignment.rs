//! The contract between track geometry and everything placed along it (viaduct, train).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Which rail of the track, looking in the direction of travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    /// +1 for the left rail (the track frame's lateral axis points left), −1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// Where the track is: the undeformed centreline and the track frame along it.
///
/// The centreline is the midpoint between the two rails. The track frame's columns are
/// the tangent, the lateral axis (towards the left rail, in the canted track plane) and
/// the track normal (up out of the track plane): `R = Rz(yaw) · Rx(cant)`. Here the
/// `Rx` angle is the signed roll of the track (positive raises the left rail); a route's
/// cant, positive raising the outer rail, is `−roll` on a left-hand curve (see
/// [`super::route`]).
pub trait Alignment: Send + Sync {
    /// Modelled length, m.
    fn length(&self) -> f64;
    /// Centreline point at arc length `s`, global coordinates, m.
    fn centreline(&self, s: f64) -> Vector3<f64>;
    /// Track-frame orientation at `s` (columns: tangent, lateral-left, normal).
    fn rotation(&self, s: f64) -> Matrix3<f64>;
    /// Distance between the rails (track gauge used for cant), m.
    fn gauge(&self) -> f64;
    /// Rail reference point of one side at `s`: centreline ± gauge/2 along the lateral axis.
    fn rail(&self, side: Side, s: f64) -> Vector3<f64> {
        let lateral = self.rotation(s).column(1).into_owned();
        self.centreline(s) + lateral * (side.sign() * 0.5 * self.gauge())
    }
}

/// A straight, level track along global X: the trivial alignment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StraightAlignment {
    pub length: f64,
    pub gauge: f64,
}

impl Alignment for StraightAlignment {
    fn length(&self) -> f64 {
        self.length
    }
    fn centreline(&self, s: f64) -> Vector3<f64> {
        Vector3::new(s, 0.0, 0.0)
    }
    fn rotation(&self, _s: f64) -> Matrix3<f64> {
        Matrix3::identity()
    }
    fn gauge(&self) -> f64 {
        self.gauge
    }
}
