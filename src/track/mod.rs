//! Track geometry, trajectory frames and guideway irregularities.
//!
//! Conventions: global X along the initial tangent, Y to the left, Z up; arc length `s`
//! in metres from the start of the route; angles in radians.
pub mod alignment;
pub mod curve_builder;
pub mod error;
pub mod frame;
pub mod irregularity;
pub mod plan;
pub mod presets;
pub mod psd;
pub mod route;
pub mod route_sample;
pub mod route_spec;
mod section;
pub mod spectral_profile;
pub mod stator_error;
pub mod transition_form;

pub use alignment::{Alignment, Side, StraightAlignment};
pub use curve_builder::CurveBetweenStraights;
pub use error::{IrregularityError, RouteError};
pub use frame::{FrameOrigin, TrajectoryFrame};
pub use irregularity::{
    IrregularityAt, IrregularityField, IrregularityRow, IrregularitySpec, Profile,
};
pub use psd::Psd;
pub use route::{Route, SectionBounds, TrackPoint};
pub use route_sample::RouteSample;
pub use route_spec::{Cant, CurveState, RouteSpec, SectionSpec, SML_GAUGE};
pub use stator_error::StatorError;
pub use transition_form::TransitionForm;
