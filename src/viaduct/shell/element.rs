//! The flat 4-node shell element in its own plane: membrane, plate bending, drilling
//! rotation and consistent mass (24 DOFs).
//!
//! Local DOF order per node: u, v, w, θx, θy, θz (nodes 1..4 counter-clockwise about the
//! element normal z). Rotations follow the right-hand rule, so through the thickness
//! u = z θy and v = −z θx.
//! - Membrane: bilinear Q4 enriched with the incompatible modes 1 − ξ², 1 − η² (Wilson,
//!   with Taylor's centre-Jacobian correction so the patch test holds on distorted
//!   meshes); exact in-plane bending of rectangles, so webs do not lock.
//! - Drilling: a Hughes–Brezzi penalty γ h ∫(θz − ω)² dA tying θz to the in-plane rotation
//!   ω = ½(∂v/∂x − ∂u/∂y) of the enriched field (γ = [`DRILLING_FACTOR`]·G), condensed
//!   with the incompatible modes. It gives θz a physical stiffness, so no spurious
//!   zero-energy or low-frequency drilling modes.
//! - Bending: Reissner–Mindlin plate with the MITC4 assumed transverse shear (covariant
//!   shear strains tied at the edge midpoints; Bathe–Dvorkin), free of shear locking for
//!   thin plates and exact for constant curvature.
//! - Mass: consistent (bilinear shapes): ρh for translations, ρh³/12 for all three
//!   rotations (the drilling inertia keeps M positive definite; its modes are far above
//!   the band of interest).
//!
//! All integrals use 2 × 2 Gauss points.

use super::super::error::{positive, ViaductError};
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// 24×24 element matrix.
pub type Mat24 = SMatrix<f64, 24, 24>;

/// γ/G of the drilling penalty (Hughes–Brezzi recommend γ = G).
pub const DRILLING_FACTOR: f64 = 1.0;

/// Shear correction factor of the Mindlin plate.
pub const SHEAR_FACTOR: f64 = 5.0 / 6.0;

/// A shell wall: thickness and isotropic material (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShellSection {
    /// Thickness, m.
    pub thickness: f64,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Poisson's ratio.
    pub nu: f64,
    /// Density, kg/m³.
    pub rho: f64,
}

impl ShellSection {
    /// Shear modulus E / (2(1 + ν)).
    pub fn g(&self) -> f64 {
        self.e / (2.0 * (1.0 + self.nu))
    }

    /// Plate bending stiffness D = E h³ / (12 (1 − ν²)).
    pub fn flexural_rigidity(&self) -> f64 {
        self.e * self.thickness.powi(3) / (12.0 * (1.0 - self.nu * self.nu))
    }

    /// Mass per area, kg/m².
    pub fn mass_per_area(&self) -> f64 {
        self.rho * self.thickness
    }

    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), ViaductError> {
        positive("shell.thickness", self.thickness)?;
        positive("shell.e", self.e)?;
        positive("shell.rho", self.rho)?;
        if !(self.nu > -1.0 && self.nu < 0.5) {
            return Err(ViaductError::InvalidSpec {
                field: "shell.nu",
                value: format!("{}", self.nu),
                hint: "Poisson's ratio must lie in (-1, 0.5)",
            });
        }
        Ok(())
    }
}

/// Natural coordinates of the nodes.
const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];

/// 2 × 2 Gauss points (weights 1).
fn gauss() -> [[f64; 2]; 4] {
    let g = 1.0 / 3f64.sqrt();
    [[-g, -g], [g, -g], [g, g], [-g, g]]
}

/// Shape functions at (ξ, η).
pub fn shape(xi: f64, eta: f64) -> [f64; 4] {
    std::array::from_fn(|i| 0.25 * (1.0 + CORNERS[i][0] * xi) * (1.0 + CORNERS[i][1] * eta))
}

/// Natural derivatives [∂N/∂ξ, ∂N/∂η] at (ξ, η).
fn shape_derivatives(xi: f64, eta: f64) -> [[f64; 4]; 2] {
    let mut d = [[0.0; 4]; 2];
    for i in 0..4 {
        let [a, b] = CORNERS[i];
        d[0][i] = 0.25 * a * (1.0 + b * eta);
        d[1][i] = 0.25 * b * (1.0 + a * xi);
    }
    d
}

/// Geometry at one point: Jacobian J = [[x_ξ, y_ξ], [x_η, y_η]], det J, Cartesian
/// derivatives [∂N/∂x, ∂N/∂y].
struct Point {
    jac: Matrix2<f64>,
    det: f64,
    dn: [[f64; 4]; 2],
    n: [f64; 4],
}

fn point(xy: &[[f64; 2]; 4], xi: f64, eta: f64) -> Result<Point, ViaductError> {
    let d = shape_derivatives(xi, eta);
    let mut jac = Matrix2::zeros();
    for i in 0..4 {
        for r in 0..2 {
            jac[(r, 0)] += d[r][i] * xy[i][0];
            jac[(r, 1)] += d[r][i] * xy[i][1];
        }
    }
    let det = jac.determinant();
    if !(det > 0.0) {
        return Err(ViaductError::InvalidSpec {
            field: "shell element",
            value: format!("det J = {det:e}"),
            hint: "the quadrilateral is degenerate, inverted or not convex: number its nodes counter-clockwise and keep it convex",
        });
    }
    let inv = jac.try_inverse().expect("det > 0");
    let mut dn = [[0.0; 4]; 2];
    for i in 0..4 {
        dn[0][i] = inv[(0, 0)] * d[0][i] + inv[(0, 1)] * d[1][i];
        dn[1][i] = inv[(1, 0)] * d[0][i] + inv[(1, 1)] * d[1][i];
    }
    Ok(Point {
        jac,
        det,
        dn,
        n: shape(xi, eta),
    })
}

/// Isotropic plane-stress matrix times `scale`.
fn plane_stress(sec: &ShellSection, scale: f64) -> Matrix3<f64> {
    let c = scale * sec.e / (1.0 - sec.nu * sec.nu);
    Matrix3::new(
        c,
        c * sec.nu,
        0.0,
        c * sec.nu,
        c,
        0.0,
        0.0,
        0.0,
        c * 0.5 * (1.0 - sec.nu),
    )
}

/// Local stiffness (24×24) of the element with in-plane node coordinates `xy`.
pub fn local_stiffness(xy: &[[f64; 2]; 4], sec: &ShellSection) -> Result<Mat24, ViaductError> {
    let mut k = Mat24::zeros();
    let km = membrane_drilling(xy, sec)?;
    // Membrane unknowns: u_i, v_i (0..8), θz_i (8..12).
    let mem: [usize; 12] = std::array::from_fn(|a| {
        if a < 8 {
            6 * (a / 2) + a % 2
        } else {
            6 * (a - 8) + 5
        }
    });
    let kb = bending(xy, sec)?;
    // Bending unknowns: w_i, θx_i, θy_i.
    let ben: [usize; 12] = std::array::from_fn(|a| 6 * (a / 3) + 2 + a % 3);
    for a in 0..12 {
        for b in 0..12 {
            k[(mem[a], mem[b])] += km[(a, b)];
            k[(ben[a], ben[b])] += kb[(a, b)];
        }
    }
    Ok(k)
}

type Row16 = SVector<f64, 16>;

/// Membrane + drilling stiffness on [u1 v1 … u4 v4, θz1 … θz4] after condensing the four
/// incompatible-mode amplitudes.
fn membrane_drilling(
    xy: &[[f64; 2]; 4],
    sec: &ShellSection,
) -> Result<SMatrix<f64, 12, 12>, ViaductError> {
    let h = sec.thickness;
    let dm = plane_stress(sec, h);
    let gamma = DRILLING_FACTOR * sec.g() * h;
    let centre = point(xy, 0.0, 0.0)?;
    let inv0 = centre.jac.try_inverse().expect("det > 0");
    let mut k = SMatrix::<f64, 16, 16>::zeros();
    for [xi, eta] in gauss() {
        let p = point(xy, xi, eta)?;
        // Incompatible modes: Cartesian derivatives through J0, scaled by det J0 / det J.
        let scale = centre.det / p.det;
        let nat = [[-2.0 * xi, 0.0], [0.0, -2.0 * eta]];
        let dp: [[f64; 2]; 2] = std::array::from_fn(|m| {
            let (a, b) = (nat[m][0], nat[m][1]);
            [
                scale * (inv0[(0, 0)] * a + inv0[(0, 1)] * b),
                scale * (inv0[(1, 0)] * a + inv0[(1, 1)] * b),
            ]
        });
        let (mut ex, mut ey, mut gxy, mut drill) = (
            Row16::zeros(),
            Row16::zeros(),
            Row16::zeros(),
            Row16::zeros(),
        );
        for i in 0..4 {
            let (nx, ny) = (p.dn[0][i], p.dn[1][i]);
            ex[2 * i] = nx;
            ey[2 * i + 1] = ny;
            gxy[2 * i] = ny;
            gxy[2 * i + 1] = nx;
            // θz − ½(∂v/∂x − ∂u/∂y)
            drill[2 * i] = 0.5 * ny;
            drill[2 * i + 1] = -0.5 * nx;
            drill[8 + i] = p.n[i];
        }
        for m in 0..2 {
            let (px, py) = (dp[m][0], dp[m][1]);
            let (iu, iv) = (12 + 2 * m, 13 + 2 * m);
            ex[iu] = px;
            ey[iv] = py;
            gxy[iu] = py;
            gxy[iv] = px;
            drill[iu] = 0.5 * py;
            drill[iv] = -0.5 * px;
        }
        let rows = [ex, ey, gxy];
        for a in 0..3 {
            for b in 0..3 {
                if dm[(a, b)] != 0.0 {
                    k += rows[a] * rows[b].transpose() * (dm[(a, b)] * p.det);
                }
            }
        }
        k += drill * drill.transpose() * (gamma * p.det);
    }
    let kcc = k.fixed_view::<12, 12>(0, 0).into_owned();
    let kci = k.fixed_view::<12, 4>(0, 12).into_owned();
    let kii = k.fixed_view::<4, 4>(12, 12).into_owned();
    let inv = kii.try_inverse().ok_or(ViaductError::InvalidSpec {
        field: "shell element",
        value: "singular incompatible-mode block".into(),
        hint: "the quadrilateral is degenerate: check its node coordinates",
    })?;
    Ok(kcc - kci * inv * kci.transpose())
}

type Row12 = SVector<f64, 12>;

/// Cartesian transverse shear rows [γxz, γyz] at a point, on [w_i, θx_i, θy_i].
fn shear_rows(p: &Point) -> [Row12; 2] {
    let (mut gx, mut gy) = (Row12::zeros(), Row12::zeros());
    for i in 0..4 {
        gx[3 * i] = p.dn[0][i];
        gx[3 * i + 2] = p.n[i];
        gy[3 * i] = p.dn[1][i];
        gy[3 * i + 1] = -p.n[i];
    }
    [gx, gy]
}

/// Covariant shear row: along natural direction `dir` (0 = ξ, 1 = η) at a point.
fn covariant(p: &Point, dir: usize) -> Row12 {
    let [gx, gy] = shear_rows(p);
    gx * p.jac[(dir, 0)] + gy * p.jac[(dir, 1)]
}

/// Plate bending + MITC4 shear stiffness on [w_i, θx_i, θy_i].
fn bending(xy: &[[f64; 2]; 4], sec: &ShellSection) -> Result<SMatrix<f64, 12, 12>, ViaductError> {
    let db = plane_stress(sec, sec.thickness.powi(3) / 12.0);
    let ds = SHEAR_FACTOR * sec.g() * sec.thickness;
    // Tying points: γξ at the edges η = ∓1, γη at ξ = ∓1.
    let xi_lo = covariant(&point(xy, 0.0, -1.0)?, 0);
    let xi_hi = covariant(&point(xy, 0.0, 1.0)?, 0);
    let eta_lo = covariant(&point(xy, -1.0, 0.0)?, 1);
    let eta_hi = covariant(&point(xy, 1.0, 0.0)?, 1);
    let mut k = SMatrix::<f64, 12, 12>::zeros();
    for [xi, eta] in gauss() {
        let p = point(xy, xi, eta)?;
        let (mut kx, mut ky, mut kxy) = (Row12::zeros(), Row12::zeros(), Row12::zeros());
        for i in 0..4 {
            let (nx, ny) = (p.dn[0][i], p.dn[1][i]);
            kx[3 * i + 2] = nx;
            ky[3 * i + 1] = -ny;
            kxy[3 * i + 2] = ny;
            kxy[3 * i + 1] = -nx;
        }
        let rows = [kx, ky, kxy];
        for a in 0..3 {
            for b in 0..3 {
                if db[(a, b)] != 0.0 {
                    k += rows[a] * rows[b].transpose() * (db[(a, b)] * p.det);
                }
            }
        }
        let g_xi = xi_lo * (0.5 * (1.0 - eta)) + xi_hi * (0.5 * (1.0 + eta));
        let g_eta = eta_lo * (0.5 * (1.0 - xi)) + eta_hi * (0.5 * (1.0 + xi));
        let inv = p.jac.try_inverse().expect("det > 0");
        let gxz = g_xi * inv[(0, 0)] + g_eta * inv[(0, 1)];
        let gyz = g_xi * inv[(1, 0)] + g_eta * inv[(1, 1)];
        k += (gxz * gxz.transpose() + gyz * gyz.transpose()) * (ds * p.det);
    }
    Ok(k)
}

/// Consistent local mass (24×24).
pub fn local_mass(xy: &[[f64; 2]; 4], sec: &ShellSection) -> Result<Mat24, ViaductError> {
    let mut m = Mat24::zeros();
    let mt = sec.rho * sec.thickness;
    let mr = sec.rho * sec.thickness.powi(3) / 12.0;
    for [xi, eta] in gauss() {
        let p = point(xy, xi, eta)?;
        for i in 0..4 {
            for j in 0..4 {
                let nn = p.n[i] * p.n[j] * p.det;
                for d in 0..6 {
                    let c = if d < 3 { mt } else { mr };
                    m[(6 * i + d, 6 * j + d)] += c * nn;
                }
            }
        }
    }
    Ok(m)
}

/// Element area (m²).
pub fn area(xy: &[[f64; 2]; 4]) -> f64 {
    let mut a = 0.0;
    for i in 0..4 {
        let j = (i + 1) % 4;
        a += xy[i][0] * xy[j][1] - xy[j][0] * xy[i][1];
    }
    0.5 * a
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> ShellSection {
        ShellSection {
            thickness: 0.02,
            e: 2.0e11,
            nu: 0.3,
            rho: 7850.0,
        }
    }

    fn distorted() -> [[f64; 2]; 4] {
        [[0.0, 0.0], [1.3, 0.2], [1.1, 0.9], [-0.1, 1.2]]
    }

    #[test]
    fn symmetric_with_six_rigid_modes() {
        let xy = distorted();
        let k = local_stiffness(&xy, &steel()).unwrap();
        let scale = k.abs().max();
        assert!((k - k.transpose()).abs().max() < 1e-9 * scale);
        let eig = ((k + k.transpose()) * 0.5).symmetric_eigen();
        let zero = eig
            .eigenvalues
            .iter()
            .filter(|l| l.abs() < 1e-8 * scale)
            .count();
        // 3 translations + 3 rotations (the drilling penalty respects in-plane rotation).
        assert_eq!(zero, 6, "{:?}", eig.eigenvalues);
        assert!(eig.eigenvalues.iter().all(|l| *l > -1e-8 * scale));
    }

    #[test]
    fn mass_sums_to_element_mass() {
        let xy = distorted();
        let s = steel();
        let m = local_mass(&xy, &s).unwrap();
        let mut total = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                total += m[(6 * i + 2, 6 * j + 2)];
            }
        }
        let exact = s.rho * s.thickness * area(&xy);
        assert!((total - exact).abs() < 1e-12 * exact, "{total} vs {exact}");
    }

    #[test]
    fn inverted_element_is_an_error() {
        let mut xy = distorted();
        xy.swap(1, 3);
        assert!(local_stiffness(&xy, &steel()).is_err());
    }
}
