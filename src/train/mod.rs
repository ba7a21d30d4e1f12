//! Train subsystem (placeholder docs; completed below).
pub mod control;
pub mod error;
pub mod force_bank;
pub mod linear;
pub mod lqr;
pub mod magnet;
pub mod modes;
pub mod multibody;
pub mod newmark;
pub mod pole;
pub mod presets;
pub mod rigid_run;
pub mod sml;
pub mod statics;
pub mod train;
