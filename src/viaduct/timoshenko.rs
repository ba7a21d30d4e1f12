//! The 3D Timoshenko frame element in its local axes: stiffness, consistent and lumped
//! mass, and the interpolation (shape) functions used to load it and read it back.
//!
//! Local DOF order per node: ux, uy, uz, rx, ry, rz (node 1 then node 2). Bending in the
//! x–y plane uses (uy, rz), in the x–z plane (uz, ry) with θy = −dw/dx, which flips the sign
//! of the coupling terms. Shear flexibility enters through Φ = 12EI/(G·A_s·L²); with Φ = 0
//! the element is the Euler–Bernoulli (Hermite) element.

use super::section::BeamSection;
use nalgebra::{Matrix4, SMatrix};

/// 12×12 element matrix.
pub type Mat12 = SMatrix<f64, 12, 12>;

/// How the element mass is distributed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
pub enum MassKind {
    /// Consistent (interdependent-interpolation) mass, with rotary inertia if the section asks.
    #[default]
    Consistent,
    /// Half the element mass at each node; rotational mass from the section's rotary inertia.
    Lumped,
}

/// DOF indices of the x–y bending plane (v1, θz1, v2, θz2) and the x–z plane (w1, θy1, w2, θy2).
const PLANE_XY: [usize; 4] = [1, 5, 7, 11];
const PLANE_XZ: [usize; 4] = [2, 4, 8, 10];
/// Sign flip that turns the x–y plane matrices into the x–z ones (θy = −dw/dx).
const FLIP_XZ: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// Local stiffness matrix of an element of length `l`.
pub fn local_stiffness(sec: &BeamSection, l: f64) -> Mat12 {
    let mut k = Mat12::zeros();
    let ea = sec.e * sec.area / l;
    let gj = sec.g * sec.j / l;
    add_pair(&mut k, 0, 6, ea);
    add_pair(&mut k, 3, 9, gj);
    let kxy = bending_stiffness(sec.e * sec.iz, l, sec.phi_y(l));
    let kxz = bending_stiffness(sec.e * sec.iy, l, sec.phi_z(l));
    scatter(&mut k, &kxy, PLANE_XY, [1.0; 4]);
    scatter(&mut k, &kxz, PLANE_XZ, FLIP_XZ);
    k
}

/// Local mass matrix of an element of length `l`.
pub fn local_mass(sec: &BeamSection, l: f64, kind: MassKind) -> Mat12 {
    match kind {
        MassKind::Consistent => consistent_mass(sec, l),
        MassKind::Lumped => lumped_mass(sec, l),
    }
}

fn consistent_mass(sec: &BeamSection, l: f64) -> Mat12 {
    let mut m = Mat12::zeros();
    let mass = sec.rho * sec.area * l;
    let polar = sec.rho * (sec.iy + sec.iz) * l;
    add_pair_mass(&mut m, 0, 6, mass);
    add_pair_mass(&mut m, 3, 9, polar);
    let rot = if sec.rotary_inertia { 1.0 } else { 0.0 };
    let mxy = bending_mass(sec.rho * sec.area, rot * sec.rho * sec.iz, l, sec.phi_y(l));
    let mxz = bending_mass(sec.rho * sec.area, rot * sec.rho * sec.iy, l, sec.phi_z(l));
    scatter(&mut m, &mxy, PLANE_XY, [1.0; 4]);
    scatter(&mut m, &mxz, PLANE_XZ, FLIP_XZ);
    m
}

fn lumped_mass(sec: &BeamSection, l: f64) -> Mat12 {
    let mut m = Mat12::zeros();
    let half = 0.5 * sec.rho * sec.area * l;
    // Rotational lumps keep M positive definite; they are the slice's own rotary inertia.
    let ry = 0.5 * sec.rho * sec.iy * l;
    let rz = 0.5 * sec.rho * sec.iz * l;
    let rx = ry + rz;
    for node in 0..2 {
        let o = 6 * node;
        for d in 0..3 {
            m[(o + d, o + d)] = half;
        }
        m[(o + 3, o + 3)] = rx;
        m[(o + 4, o + 4)] = ry;
        m[(o + 5, o + 5)] = rz;
    }
    m
}

#[rustfmt::skip]
/// Bending stiffness in the (v, θz) convention for flexural rigidity `ei`.
fn bending_stiffness(ei: f64, l: f64, phi: f64) -> Matrix4<f64> {
    let c = ei / ((1.0 + phi) * l.powi(3));
    let l2 = l * l;
    Matrix4::new(
        12.0, 6.0 * l, -12.0, 6.0 * l,
        6.0 * l, (4.0 + phi) * l2, -6.0 * l, (2.0 - phi) * l2,
        -12.0, -6.0 * l, 12.0, -6.0 * l,
        6.0 * l, (2.0 - phi) * l2, -6.0 * l, (4.0 + phi) * l2,
    ) * c
}

#[rustfmt::skip]
/// Consistent Timoshenko bending mass (Przemieniecki): translational part from `rho_a`,
/// rotary part from `rho_i` (ρ·I).
fn bending_mass(rho_a: f64, rho_i: f64, l: f64, p: f64) -> Matrix4<f64> {
    let d = (1.0 + p) * (1.0 + p);
    let l2 = l * l;
    let a = 13.0 / 35.0 + 7.0 * p / 10.0 + p * p / 3.0;
    let b = (11.0 / 210.0 + 11.0 * p / 120.0 + p * p / 24.0) * l;
    let c = 9.0 / 70.0 + 3.0 * p / 10.0 + p * p / 6.0;
    let e = (13.0 / 420.0 + 3.0 * p / 40.0 + p * p / 24.0) * l;
    let f = (1.0 / 105.0 + p / 60.0 + p * p / 120.0) * l2;
    let g = (1.0 / 140.0 + p / 60.0 + p * p / 120.0) * l2;
    let mt = Matrix4::new(
        a, b, c, -e,
        b, f, e, -g,
        c, e, a, -b,
        -e, -g, -b, f,
    ) * (rho_a * l / d);
    let h = (1.0 / 10.0 - p / 2.0) * l;
    let i = (2.0 / 15.0 + p / 6.0 + p * p / 3.0) * l2;
    let j = (1.0 / 30.0 + p / 6.0 - p * p / 6.0) * l2;
    let mr = Matrix4::new(
        6.0 / 5.0, h, -6.0 / 5.0, h,
        h, i, -h, -j,
        -6.0 / 5.0, -h, 6.0 / 5.0, -h,
        h, -j, -h, i,
    ) * (rho_i / (d * l));
    mt + mr
}

fn add_pair(k: &mut Mat12, i: usize, j: usize, v: f64) {
    k[(i, i)] += v;
    k[(j, j)] += v;
    k[(i, j)] -= v;
    k[(j, i)] -= v;
}

fn add_pair_mass(m: &mut Mat12, i: usize, j: usize, total: f64) {
    m[(i, i)] += total / 3.0;
    m[(j, j)] += total / 3.0;
    m[(i, j)] += total / 6.0;
    m[(j, i)] += total / 6.0;
}

fn scatter(target: &mut Mat12, block: &Matrix4<f64>, dofs: [usize; 4], sign: [f64; 4]) {
    for a in 0..4 {
        for b in 0..4 {
            target[(dofs[a], dofs[b])] += sign[a] * sign[b] * block[(a, b)];
        }
    }
}

/// Transverse shape functions at ξ = x/L in the (v, θz) convention (Hermite when Φ = 0;
/// the interdependent Timoshenko functions otherwise, exact for end-loaded elements).
pub fn bending_shape(xi: f64, l: f64, phi: f64) -> [f64; 4] {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    let d = 1.0 + phi;
    [
        (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)) / d,
        l * (xi - 2.0 * x2 + x3 + 0.5 * phi * (xi - x2)) / d,
        (3.0 * x2 - 2.0 * x3 + phi * xi) / d,
        l * (-x2 + x3 + 0.5 * phi * (x2 - xi)) / d,
    ]
}

/// [`bending_shape`] as polynomials in ξ: `[c0, c1, c2, c3]` per function, value
/// c0 + c1 ξ + c2 ξ² + c3 ξ³ (so that a fixed combination of them can be folded once).
pub fn bending_shape_monomials(l: f64, phi: f64) -> [[f64; 4]; 4] {
    let d = 1.0 + phi;
    [
        [(1.0 + phi) / d, -phi / d, -3.0 / d, 2.0 / d],
        [
            0.0,
            l * (1.0 + 0.5 * phi) / d,
            -l * (2.0 + 0.5 * phi) / d,
            l / d,
        ],
        [0.0, phi / d, 3.0 / d, -2.0 / d],
        [0.0, -0.5 * l * phi / d, l * (0.5 * phi - 1.0) / d, l / d],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SVector;

    #[test]
    fn the_shape_monomials_are_the_shape_functions() {
        for (l, phi) in [(1.0, 0.0), (2.6, 0.03), (0.5, 1.7)] {
            let c = bending_shape_monomials(l, phi);
            for i in 0..=20 {
                let xi = i as f64 / 20.0;
                let n = bending_shape(xi, l, phi);
                for (ci, ni) in c.iter().zip(n) {
                    let v = ((ci[3] * xi + ci[2]) * xi + ci[1]) * xi + ci[0];
                    assert!(
                        (v - ni).abs() <= 1e-14 * l.max(1.0),
                        "{l} {phi} {xi}: {v} vs {ni}"
                    );
                }
            }
        }
    }

    fn section() -> BeamSection {
        BeamSection {
            e: 2.0e11,
            g: 8.0e10,
            rho: 7850.0,
            area: 0.01,
            iy: 2.0e-5,
            iz: 1.0e-5,
            j: 5.0e-6,
            shear_factor_y: Some(0.6),
            shear_factor_z: Some(0.5),
            rotary_inertia: true,
        }
    }

    #[test]
    fn symmetric_and_rigid_body_free() {
        let s = section();
        let l = 0.7;
        let k = local_stiffness(&s, l);
        let m = local_mass(&s, l, MassKind::Consistent);
        assert!((k - k.transpose()).abs().max() < 1e-6 * k.abs().max());
        assert!((m - m.transpose()).abs().max() < 1e-12 * m.abs().max());
        // Rigid rotation about z: v = θ x, θz = θ; about y: w = −θ x, θy = θ.
        let mut rz = SVector::<f64, 12>::zeros();
        rz[5] = 1.0;
        rz[11] = 1.0;
        rz[7] = l;
        let mut ry = SVector::<f64, 12>::zeros();
        ry[4] = 1.0;
        ry[10] = 1.0;
        ry[8] = -l;
        for u in [rz, ry] {
            assert!((k * u).norm() < 1e-9 * k.abs().max());
        }
        // Total translational mass is ρ A L in each direction.
        let mut ty = SVector::<f64, 12>::zeros();
        ty[2] = 1.0;
        ty[8] = 1.0;
        let total = (ty.transpose() * m * ty)[0];
        assert!((total - s.rho * s.area * l).abs() < 1e-9 * total);
    }

    #[test]
    fn cantilever_tip_deflection_matches_timoshenko() {
        // Tip load P on a cantilever: δ = P L³/(3EI) + P L/(κ G A), exact for one element.
        let s = section();
        let l = 0.5;
        let k = local_stiffness(&s, l);
        // Clamp node 1, solve the x–z plane (w2, θy2) under a unit tip force in z.
        let kk = nalgebra::Matrix2::new(k[(8, 8)], k[(8, 10)], k[(10, 8)], k[(10, 10)]);
        let u = kk.try_inverse().unwrap() * nalgebra::Vector2::new(1.0, 0.0);
        let exact = l.powi(3) / (3.0 * s.e * s.iy) + l / (0.5 * s.g * s.area);
        assert!(
            (u[0] - exact).abs() < 1e-10 * exact,
            "{} vs {}",
            u[0],
            exact
        );
    }
}
