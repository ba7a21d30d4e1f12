//! The beam and vehicle of the coupled-solver validations (tests/sim_validation.rs,
//! tests/sim_two_span.rs): the SML girder as an Euler–Bernoulli beam and a sprung mass
//! with its contact split over both rails.

use guideway::track::Side;
use guideway::train::multibody::{ContactDirection, ContactSpec, VehicleSpec};
use guideway::train::presets::sprung_mass;
use guideway::viaduct::BeamSection;

pub const L: f64 = 24.768;
pub const START: f64 = 2.0;
pub const G: f64 = 9.81;

/// The SML girder as an Euler–Bernoulli beam (no shear deformation, no rotary inertia).
pub fn section() -> BeamSection {
    BeamSection {
        shear_factor_y: None,
        shear_factor_z: None,
        rotary_inertia: false,
        ..BeamSection::sml_girder()
    }
}

/// A sprung mass with its contact split over both rails (no torsion of the girder).
pub fn vehicle(ms: f64, mu: f64, k: f64, c: f64, kc: f64) -> VehicleSpec {
    let mut v = sprung_mass(ms, mu, k, c, kc / 2.0);
    let mut right: ContactSpec = v.contacts[0].clone();
    right.name = "wheel.contact.right".into();
    right.side = Side::Right;
    assert_eq!(right.direction, ContactDirection::Vertical);
    v.contacts.push(right);
    v
}

/// Distance from the first to the last contact of a vehicle spec, m.
pub fn train_length(v: &VehicleSpec) -> f64 {
    let xs: Vec<f64> = v.contacts.iter().map(|c| c.at[0]).collect();
    xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - xs.iter().cloned().fold(f64::INFINITY, f64::min)
}

pub fn peak_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}
