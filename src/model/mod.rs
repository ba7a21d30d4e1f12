//! What a user defines: named objects as plain serde data with provenance, the key
//! tables that say what each kind accepts, and the built-in presets. Builders in the
//! physics modules turn these into numbers.

pub mod kinds;
pub mod object;
pub mod param;
pub mod preset;
pub mod route_object;
pub mod schema;

pub use kinds::spec;
pub use object::{Model, Object, Probe, Section, SOLVER};
pub use param::{Param, ParamValue, Provenance};
pub use schema::{KeySpec, KeyType, Kind, KindSpec};
