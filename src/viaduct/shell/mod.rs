//! Shell modelling of the deck: the flat 4-node shell element ([`element`], placed in
//! space by [`placed`]) and sparse assembly of shell meshes ([`assembly`]).
//!
//! Conventions as in the rest of the viaduct: SI units, X along the track, Y left, Z up.

pub mod assembly;
pub mod box_section;
pub mod deck_grid;
pub mod element;
pub mod girder;
pub mod placed;

pub use box_section::BoxSection;
pub use deck_grid::DeckGrid;
pub use element::{ShellSection, DRILLING_FACTOR};
pub use placed::{ShellElement, ShellPart};
