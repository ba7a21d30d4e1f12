//! Span-wise substructuring (Craig–Bampton with residual flexibility) of a viaduct.

pub mod cache;
pub mod partition;
pub mod reduction;
pub mod shifted;
pub mod stepper;
pub mod window_modes;
