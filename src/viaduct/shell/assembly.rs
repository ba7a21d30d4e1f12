//! Assembling shell elements (and their self-weight) into sparse K, M through a DOF map.
//! Stiffness and mass are separate passes, so a builder can assemble them in parallel.

use super::super::dofs::DofMap;
use super::super::sparse::TripletBuilder;
use super::placed::ShellElement;
use nalgebra::Vector3;

/// Add the stiffness and mass of `shells` to the builders, and their self-weight under
/// `g` (global, m/s²) to `weight` (reduced DOFs).
pub fn add_shells(
    map: &DofMap,
    shells: &[ShellElement],
    k: &mut TripletBuilder,
    m: &mut TripletBuilder,
    weight: &mut [f64],
    g: Vector3<f64>,
) {
    add_shell_stiffness(map, shells, k);
    add_shell_mass(map, shells, m, weight, g);
}

/// Add the stiffness of `shells` to the builder.
pub fn add_shell_stiffness(map: &DofMap, shells: &[ShellElement], k: &mut TripletBuilder) {
    for e in shells {
        let ke = e.stiffness();
        k.add_element(map, &e.dofs(), |a, b| ke[(a, b)]);
    }
}

/// Add the mass of `shells` to the builder, and their self-weight under `g` (global,
/// m/s²) to `weight` (reduced DOFs).
pub fn add_shell_mass(
    map: &DofMap,
    shells: &[ShellElement],
    m: &mut TripletBuilder,
    weight: &mut [f64],
    g: Vector3<f64>,
) {
    for e in shells {
        let dofs = e.dofs();
        let me = e.mass();
        m.add_element(map, &dofs, |a, b| me[(a, b)]);
        for (j, f) in e.weight(g).iter().enumerate() {
            for &(i, w) in map.expansion(dofs[j].0, dofs[j].1) {
                weight[i] += w * f;
            }
        }
    }
}
