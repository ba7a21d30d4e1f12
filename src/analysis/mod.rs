//! Ride comfort and curve alignment design (physics core, no I/O).
//!
//! - PCT (EN 12299 comfort on curve transitions): [`pct_formula`] (the formula and its
//!   constants via [`posture`]), [`pct_time_history`] (from car-body ÿ(t), φ̇(t) with
//!   one-second averages), [`pct_closed_form`] (from v, R, Lt, D or Cd).
//! - Alignment optimisation of a curve between two straights: [`alignment_optimiser`]
//!   (minimum length, Kufver's fixed setting-out point), [`setting_out`] (shift and
//!   PI distance), [`design_tables`] (rows vs speed, PCT0, transition length).
//! - Beyond PCT: [`weighting`] (EN 12299 Wd, Wb filters), [`mean_comfort`] (N_MV),
//!   [`sperling`] (Wz), [`deck_acceleration`] (EN 1990 A2 check).
//! - Support: [`transition_form`], [`moving_average`], [`filter`], [`error`].
//!
//! Units SI; angles in radians; PCT as fractions (use [`pct_formula::percent`] to show %).

pub mod alignment_optimiser;
pub mod deck_acceleration;
pub mod design_tables;
pub mod error;
pub mod filter;
pub mod mean_comfort;
pub mod moving_average;
pub mod pct_closed_form;
pub mod pct_formula;
pub mod pct_time_history;
pub mod posture;
mod search;
pub mod setting_out;
pub mod sperling;
pub mod transition_form;
pub mod weighting;

pub use alignment_optimiser::{
    evaluate_curve, kufver_at, minimum_length_at, optimise_kufver, optimise_minimum_length,
    Constraint, CurveDesign, CurveDesignSpec,
};
pub use deck_acceleration::{
    deck_acceleration_check, en1990_cutoff, DeckAccelerationCheck, DeckTrack,
};
pub use design_tables::DesignRow;
pub use error::ComfortError;
pub use mean_comfort::{mean_comfort, ComfortRating, MeanComfort, MeanComfortOptions};
pub use moving_average::{Peak, Series};
pub use pct_closed_form::{curve_comfort, CantInput, CurveComfort, CurveComfortSpec};
pub use pct_formula::{percent, PctQuantities, PctValue};
pub use pct_time_history::{pct_time_history, PctOptions, PctTimeHistory};
pub use posture::{PctConstants, Posture};
pub use sperling::{sperling_index, SperlingDirection, SperlingIndex};
pub use transition_form::TransitionForm;
pub use weighting::Weighting;
