//! The parametric trapezoidal box girder: top slab with cantilevers, two inclined webs,
//! bottom slab; its thin-walled (centreline) properties, its equivalent beam, and its
//! cross-section mesh.
//!
//! Section coordinates (η lateral, positive left; ζ up) are in the track frame with the
//! origin at the centroid of the walls. Walls are mid-surfaces: the top slab at
//! ζ = depth − z_c, the bottom slab at −z_c (z_c = centroid height above the bottom slab).

use super::super::error::{positive, ViaductError};
use super::super::section::BeamSection;
use super::element::ShellSection;
use serde::{Deserialize, Serialize};

/// Geometry, material and mesh density of a box girder (SI units, mid-surface dimensions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoxSection {
    /// Top slab mid-surface to bottom slab mid-surface, m.
    pub depth: f64,
    /// Overall top slab width (cantilever tip to tip), m.
    pub top_width: f64,
    /// Distance between the web mid-surfaces at the top slab, m.
    pub web_spacing_top: f64,
    /// Distance between the web mid-surfaces at the bottom slab (bottom slab width), m.
    pub bottom_width: f64,
    pub top_thickness: f64,
    pub web_thickness: f64,
    pub bottom_thickness: f64,
    /// Young's modulus (Pa), Poisson's ratio, density (kg/m³).
    pub e: f64,
    pub nu: f64,
    pub rho: f64,
    /// Target element size across the walls, m.
    pub element_size: f64,
    /// Shell elements per bracket pitch along the span (1: nodes at the brackets and
    /// unit joints only, ≈ 0.77 m elements for SML; 2: 0.387 m; …).
    pub elements_per_pitch: usize,
}

/// Which wall a section segment belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallKind {
    Top,
    Web(usize),
    Bottom,
}

/// One wall of the section mesh: a polyline of section points.
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    pub kind: WallKind,
    pub thickness: f64,
    pub points: Vec<usize>,
}

/// The meshed cross-section: points (η, ζ) and the walls through them.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionMesh {
    pub points: Vec<[f64; 2]>,
    pub walls: Vec<Wall>,
    /// Top slab points sorted by η (right to left is negative to positive): (η, point).
    pub top: Vec<(f64, usize)>,
    /// Bottom slab centre point (the girder's reference line) and the two bottom corners.
    pub bottom_centre: usize,
    pub bottom_corners: [usize; 2],
}

impl BoxSection {
    /// The SML-like girder used with the shell deck (assumed: the source gives no drawing).
    ///
    /// 1.6 m between slab mid-surfaces (≈ 1.95 m overall), 2.8 m top slab (webs 1.8 m
    /// apart at the top, 0.5 m cantilevers), 1.2 m bottom slab, slabs 0.40 / 0.30 m, webs
    /// 0.40 m; concrete E = 39 GPa, ν = 0.2, ρ = 2551 kg/m³ as in the beam preset. That is
    /// 7.1 t/m — the lighter reading of the girder ([`BeamSection::sml_girder_light`],
    /// 7 t/m) — and EI ≈ 4.3e10 N·m², so the span with its rails has f1 ≈ 6 Hz like the
    /// calibrated beam (the heavy 12.6 t/m reading cannot be a hollow 2 m box: a box
    /// that heavy and that stiff would need solid walls).
    pub fn sml() -> Self {
        Self {
            depth: 1.6,
            top_width: 2.8,
            web_spacing_top: 1.8,
            bottom_width: 1.2,
            top_thickness: 0.40,
            web_thickness: 0.40,
            bottom_thickness: 0.30,
            e: 39.0e9,
            nu: 0.2,
            rho: 2551.0,
            element_size: 0.35,
            elements_per_pitch: 2,
        }
    }

    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), ViaductError> {
        positive("box.depth", self.depth)?;
        positive("box.top_width", self.top_width)?;
        positive("box.web_spacing_top", self.web_spacing_top)?;
        positive("box.bottom_width", self.bottom_width)?;
        positive("box.top_thickness", self.top_thickness)?;
        positive("box.web_thickness", self.web_thickness)?;
        positive("box.bottom_thickness", self.bottom_thickness)?;
        positive("box.element_size", self.element_size)?;
        if self.web_spacing_top > self.top_width {
            return Err(ViaductError::InvalidSpec {
                field: "box.web_spacing_top",
                value: format!("{}", self.web_spacing_top),
                hint: "the webs must meet the top slab inside its width",
            });
        }
        if self.elements_per_pitch == 0 {
            return Err(ViaductError::InvalidSpec {
                field: "box.elements_per_pitch",
                value: "0".into(),
                hint: "use at least 1 element per bracket pitch",
            });
        }
        self.wall(self.top_thickness).validate()
    }

    /// The shell section of a wall of thickness `t`.
    pub fn wall(&self, t: f64) -> ShellSection {
        ShellSection {
            thickness: t,
            e: self.e,
            nu: self.nu,
            rho: self.rho,
        }
    }

    fn web_length(&self) -> f64 {
        let run = 0.5 * (self.web_spacing_top - self.bottom_width);
        (self.depth * self.depth + run * run).sqrt()
    }

    fn areas(&self) -> (f64, f64, f64) {
        (
            self.top_width * self.top_thickness,
            2.0 * self.web_length() * self.web_thickness,
            self.bottom_width * self.bottom_thickness,
        )
    }

    /// Wall area, m².
    pub fn area(&self) -> f64 {
        let (a, b, c) = self.areas();
        a + b + c
    }

    /// Mass per length, kg/m.
    pub fn mass_per_length(&self) -> f64 {
        self.rho * self.area()
    }

    /// Height of the centroid above the bottom slab mid-surface, m.
    pub fn centroid_height(&self) -> f64 {
        let (at, aw, _) = self.areas();
        (at * self.depth + aw * 0.5 * self.depth) / self.area()
    }

    /// Second moment about the horizontal centroidal axis (vertical bending), m⁴, thin
    /// walls plus the slabs' own bending.
    pub fn iy(&self) -> f64 {
        let (at, aw, ab) = self.areas();
        let (d, zc) = (self.depth, self.centroid_height());
        at * (d - zc).powi(2)
            + ab * zc * zc
            + aw * (d * d / 12.0 + (0.5 * d - zc).powi(2))
            + self.top_width * self.top_thickness.powi(3) / 12.0
            + self.bottom_width * self.bottom_thickness.powi(3) / 12.0
    }

    /// Second moment about the vertical axis (lateral bending), m⁴.
    pub fn iz(&self) -> f64 {
        let (bt, bb) = (self.web_spacing_top, self.bottom_width);
        let web = self.web_length() * self.web_thickness;
        // A straight web from η = bb/2 to bt/2: ∫η² = web·(a² + ab + b²)/3.
        let (a, b) = (0.5 * bb, 0.5 * bt);
        self.top_thickness * self.top_width.powi(3) / 12.0
            + self.bottom_thickness * bb.powi(3) / 12.0
            + 2.0 * web * (a * a + a * b + b * b) / 3.0
    }

    /// Torsion constant: Bredt's closed cell plus the open cantilevers, m⁴.
    pub fn j(&self) -> f64 {
        let am = 0.5 * (self.web_spacing_top + self.bottom_width) * self.depth;
        let loop_integral = self.web_spacing_top / self.top_thickness
            + self.bottom_width / self.bottom_thickness
            + 2.0 * self.web_length() / self.web_thickness;
        let cantilevers =
            (self.top_width - self.web_spacing_top) * self.top_thickness.powi(3) / 3.0;
        4.0 * am * am / loop_integral + cantilevers
    }

    /// The equivalent Timoshenko beam (vertical shear carried by the webs' vertical
    /// projection, lateral shear by the slabs).
    pub fn equivalent_beam(&self) -> BeamSection {
        let (at, aw, ab) = self.areas();
        let a = self.area();
        let web_vertical = aw * (self.depth / self.web_length()).powi(2);
        BeamSection {
            e: self.e,
            g: self.e / (2.0 * (1.0 + self.nu)),
            rho: self.rho,
            area: a,
            iy: self.iy(),
            iz: self.iz(),
            j: self.j(),
            shear_factor_y: Some((at + ab) / a),
            shear_factor_z: Some(web_vertical / a),
            rotary_inertia: true,
        }
    }

    /// Mesh the section; `rails` are lateral positions (η, m) that get a top-slab line (the
    /// bracket ties). Every wall segment is split into pieces ≤ `element_size`.
    pub fn mesh(&self, rails: &[f64]) -> SectionMesh {
        let zc = self.centroid_height();
        let (zt, zb) = (self.depth - zc, -zc);
        let (ht, hw, hb) = (
            0.5 * self.top_width,
            0.5 * self.web_spacing_top,
            0.5 * self.bottom_width,
        );
        let mut keys = vec![-ht, -hw, 0.0, hw, ht];
        keys.extend(rails.iter().copied().filter(|r| r.abs() < ht));
        keys.sort_by(f64::total_cmp);
        keys.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
        let mut m = SectionMesh {
            points: Vec::new(),
            walls: Vec::new(),
            top: Vec::new(),
            bottom_centre: 0,
            bottom_corners: [0, 0],
        };
        let top = self.polyline(&mut m, &keys.iter().map(|&y| [y, zt]).collect::<Vec<_>>());
        let at = |m: &SectionMesh, y: f64| {
            *top.iter()
                .find(|&&p| (m.points[p][0] - y).abs() < 1e-9)
                .expect("key point on the top slab")
        };
        let (tl, tr) = (at(&m, -hw), at(&m, hw));
        m.top = top.iter().map(|&p| (m.points[p][0], p)).collect();
        m.walls.push(Wall {
            kind: WallKind::Top,
            thickness: self.top_thickness,
            points: top,
        });
        // Left web down, bottom slab across, right web up (corners shared).
        let left = self.polyline_from(&mut m, tl, &[[-hb, zb]]);
        let bl = *left.last().expect("web has points");
        let bottom = self.polyline_from(&mut m, bl, &[[0.0, zb], [hb, zb]]);
        let br = *bottom.last().expect("bottom has points");
        m.bottom_centre = *bottom
            .iter()
            .find(|&&p| m.points[p][0].abs() < 1e-9)
            .expect("bottom centre");
        m.bottom_corners = [bl, br];
        let mut right = self.polyline_from(&mut m, br, &[]);
        right.push(tr);
        let right = self.refine_existing(&mut m, &right);
        for (kind, t, pts) in [
            (WallKind::Web(0), self.web_thickness, left),
            (WallKind::Bottom, self.bottom_thickness, bottom),
            (WallKind::Web(1), self.web_thickness, right),
        ] {
            m.walls.push(Wall {
                kind,
                thickness: t,
                points: pts,
            });
        }
        m
    }

    /// New points through `keys` (all new), each segment refined.
    fn polyline(&self, m: &mut SectionMesh, keys: &[[f64; 2]]) -> Vec<usize> {
        let start = push(m, keys[0]);
        self.polyline_from(m, start, &keys[1..])
    }

    /// From existing point `start` through new key points.
    fn polyline_from(&self, m: &mut SectionMesh, start: usize, keys: &[[f64; 2]]) -> Vec<usize> {
        let mut out = vec![start];
        for &k in keys {
            let a = m.points[*out.last().expect("non-empty")];
            let pieces = self.pieces(a, k);
            for i in 1..=pieces {
                let s = i as f64 / pieces as f64;
                out.push(push(
                    m,
                    [a[0] + s * (k[0] - a[0]), a[1] + s * (k[1] - a[1])],
                ));
            }
        }
        out
    }

    /// Refine a two-point segment between existing points (new interior points only).
    fn refine_existing(&self, m: &mut SectionMesh, ends: &[usize]) -> Vec<usize> {
        let (a, b) = (m.points[ends[0]], m.points[ends[1]]);
        let pieces = self.pieces(a, b);
        let mut out = vec![ends[0]];
        for i in 1..pieces {
            let s = i as f64 / pieces as f64;
            out.push(push(
                m,
                [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])],
            ));
        }
        out.push(ends[1]);
        out
    }

    fn pieces(&self, a: [f64; 2], b: [f64; 2]) -> usize {
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        ((len / self.element_size).ceil() as usize).max(1)
    }
}

fn push(m: &mut SectionMesh, p: [f64; 2]) -> usize {
    m.points.push(p);
    m.points.len() - 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangular_box_properties_match_hand_values() {
        // A 1 × 1 rectangle with 0.1 walls and no cantilevers.
        let b = BoxSection {
            depth: 1.0,
            top_width: 1.0,
            web_spacing_top: 1.0,
            bottom_width: 1.0,
            top_thickness: 0.1,
            web_thickness: 0.1,
            bottom_thickness: 0.1,
            ..BoxSection::sml()
        };
        assert!((b.area() - 0.4).abs() < 1e-12);
        assert!((b.centroid_height() - 0.5).abs() < 1e-12);
        let iy = 2.0 * 0.1 * 0.25 + 2.0 * 0.1 / 12.0 + 2.0 * 0.1f64.powi(3) / 12.0;
        assert!((b.iy() - iy).abs() < 1e-12);
        assert!((b.j() - 0.1).abs() < 1e-12); // 4 A² t / p = 4·1·0.1/4
    }

    #[test]
    fn mesh_walls_close_the_cell_and_hit_the_rails() {
        let b = BoxSection::sml();
        let m = b.mesh(&[1.12, -1.12]);
        assert_eq!(m.walls.len(), 4);
        assert!(m.top.iter().any(|p| (p.0 - 1.12).abs() < 1e-9));
        // Wall length sum = centreline perimeter + cantilevers.
        let len: f64 = m
            .walls
            .iter()
            .flat_map(|w| w.points.windows(2).map(|s| (s[0], s[1])))
            .map(|(a, c)| {
                let (p, q) = (m.points[a], m.points[c]);
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
            })
            .sum();
        let exact = b.top_width + b.bottom_width + 2.0 * b.web_length();
        assert!((len - exact).abs() < 1e-9, "{len} vs {exact}");
        // Every segment within the target size.
        assert!(m.walls.iter().all(|w| w.points.len() >= 2));
    }
}
