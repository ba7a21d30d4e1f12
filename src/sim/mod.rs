//! The coupled train–viaduct simulation (physics.md §6).
//!
//! Per step: the pole forces of the previous step extrapolated as a predictor; then
//! repeat { solve the train bodies and the viaduct (rail loads = −pole forces through the
//! rail shape functions) for the current forces; gaps and gap rates of every pole from
//! both, plus the irregularity at the pole; advance coils and controllers → new forces }
//! until the gaps change by less than the tolerance; check gap limits; commit both.
//! Both subsystems use Newmark average acceleration (implicit, unconditionally stable).
//!
//! Modes: `Flexible` (the coupled problem), `Rigid` (rigid guideway: the train over the
//! irregularity only), `MovingForce` (the train replaced by its static pole forces moving
//! over the viaduct: no train dynamics).
//!
//! Results leave through [`channels`]: named time series recorded every N steps.

pub mod channels;
pub mod curving;
pub mod error;
pub mod options;
pub mod simulation;

pub use simulation::RunStats;

pub use channels::{ChannelDef, ChannelSource, FrameQuantity};
pub use curving::Curving;
pub use error::SimError;
pub use options::{Coupling, SimOptions};
pub use simulation::{Simulation, StepInfo};
