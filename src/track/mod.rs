//! Track geometry, trajectory frames and guideway irregularities.
//!
//! Conventions: global X along the initial tangent, Y to the left, Z up; arc length `s`
//! in metres from the start of the route; angles in radians.

pub mod alignment;

pub use alignment::{Alignment, Side, StraightAlignment};
