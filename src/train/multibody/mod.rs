//! Generic linear multibody assembler: bodies with DOF maps, attachment points,
//! spring-dampers, master–slave constraints; M, C, K and gravity; point kinematics.

pub mod csr;
pub mod dof;
pub mod model;
pub mod skyline;
pub mod sparse_row;
pub mod spec;

pub use dof::Dof;
pub use model::{Body, DofInfo, MultibodyModel, SpringElement};
pub use sparse_row::SparseRow;
pub use spec::{
    BodySpec, ContactDirection, ContactSpec, MagnetKind, MagnetSpec, PointRef, SpringKind,
    SpringSpec, VehicleSpec, GROUND,
};
