//! Viaduct subsystem: finite-element girders, rail units on brackets, bearings and piers
//! laid along a track [`Alignment`](crate::track::Alignment); modal analysis; and the
//! time steppers the coupled solver drives.
//!
//! (API summary: see the end of this comment; filled in below.)

pub mod builder;
pub mod damping;
pub mod dofs;
pub mod error;
pub mod frame_element;
pub mod modal;
pub mod modal_stepper;
pub mod newmark_direct;
pub mod probe;
pub mod rail_map;
pub mod section;
pub mod sparse;
pub mod spec;
pub mod spring;
pub mod stepper;
pub mod structure;
pub mod timoshenko;

pub use damping::DampingSpec;
pub use error::ViaductError;
pub use rail_map::{RailLoad, RailPoint, RailState};
pub use section::BeamSection;
pub use spec::{
    BearingSpec, Continuity, ElasticBearings, GirderSpec, PierSpec, RailSpec, RailUnits,
    ViaductSpec,
};
pub use structure::Viaduct;
pub use timoshenko::MassKind;
