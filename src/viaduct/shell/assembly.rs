//! Assembling shell elements (and their self-weight) into sparse K, M through a DOF map.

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
    for e in shells {
        let dofs = e.dofs();
        let ke = e.stiffness();
        let me = e.mass();
        k.add_element(map, &dofs, |a, b| ke[(a, b)]);
        m.add_element(map, &dofs, |a, b| me[(a, b)]);
        for (j, f) in e.weight(g).iter().enumerate() {
            for &(i, w) in map.expansion(dofs[j].0, dofs[j].1) {
                weight[i] += w * f;
            }
        }
    }
}
