//! Shell modelling of the deck: the flat 4-node shell element ([`element`]: Q4 membrane
//! with incompatible modes and a Hughes–Brezzi drilling rotation, MITC4 plate, consistent
//! mass; placed in space by [`placed`]), sparse assembly ([`assembly`]), the parametric
//! trapezoidal box section ([`box_section`], SML preset `BoxSection::sml()`), and the
//! span mesh along the alignment with end diaphragms, bearings and bracket ties
//! ([`girder`]; chosen by `GirderSpec::Shell`). The top-slab node grid of each span
//! ([`deck_grid`]) serves `Probe::Deck` and the bracket ties.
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
