//! Where rail loads enter the model and where rail motion is read back.
//!
//! Each side has a line of carriers: rail-unit elements, or (without rail beams) girder
//! elements loaded through a rigid offset to the rail position. A point at arc s is a
//! carrier and ξ; the Timoshenko/Hermite shape functions turn a force in the track frame
//! into consistent nodal loads and nodal motion back into the rail displacement, so the
//! two are exact transposes (reciprocity). Within one element the track frame is taken at
//! the element midpoint (an error of order L_e/R ≈ 1e-4 rad on the tightest curves).

use super::timoshenko::{bending_shape, bending_shape_monomials};
use crate::track::Side;
use serde::{Deserialize, Serialize};

/// Local element DOFs that a transverse rail force can load (all but the axial ones).
pub const ROW_DOFS: [usize; 10] = [1, 2, 3, 4, 5, 7, 8, 9, 10, 11];

/// A force on a rail at arc length `s`, in the track frame (N): `fy` lateral (positive
/// towards the left rail), `fz` along the track normal (positive up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RailLoad {
    pub side: Side,
    pub s: f64,
    pub fy: f64,
    pub fz: f64,
}

/// Rail motion at a point, track frame: `disp` = [y, z] (m), `vel` = [ẏ, ż] (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RailState {
    pub disp: [f64; 2],
    pub vel: [f64; 2],
}

/// One loadable element of a rail line.
#[derive(Debug, Clone, PartialEq)]
pub struct Carrier {
    pub s0: f64,
    pub s1: f64,
    /// Index of the frame element.
    pub element: usize,
    pub length: f64,
    pub phi_y: f64,
    pub phi_z: f64,
    /// Offset of the rail point from the element axis, element-local (y, z), m.
    pub ey: f64,
    pub ez: f64,
    /// Element-local (y, z) ← track (y, z) rotation at the element midpoint.
    pub to_local: [[f64; 2]; 2],
    /// For each of [`ROW_DOFS`], its expansion over the reduced unknowns, stored in one
    /// allocation (`row_start[k]..row_start[k + 1]` into `entries`) so that a pole costs
    /// one cache miss, not ten.
    pub row_start: [u32; 11],
    pub entries: Box<[(usize, f64)]>,
    /// A pole's weights on each reduced unknown as cubics in ξ ([`Carrier::weight_polys`]).
    pub weights: Box<[WeightPoly]>,
}

/// The (y, z) weights of one reduced unknown on a carrier as cubics in ξ: the rows folded
/// per unknown, times the shape coefficients of [`Carrier::coefficients`], whose entries
/// are all cubic (Hermite/Timoshenko) or linear (the offset terms) in ξ. A pole then costs
/// two Horner evaluations per unknown instead of the shape functions and twenty products.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightPoly {
    pub dof: usize,
    /// `[c0, c1, c2, c3]` of the y and the z weight.
    pub y: [f64; 4],
    pub z: [f64; 4],
}

impl WeightPoly {
    /// The (y, z) weights at ξ.
    #[inline]
    pub fn at(&self, xi: f64) -> (f64, f64) {
        let horner = |c: &[f64; 4]| ((c[3] * xi + c[2]) * xi + c[1]) * xi + c[0];
        (horner(&self.y), horner(&self.z))
    }
}

impl Carrier {
    /// Build from the 10 expansion rows.
    pub fn pack_rows(rows: &[Vec<(usize, f64)>; 10]) -> ([u32; 11], Box<[(usize, f64)]>) {
        let mut start = [0u32; 11];
        let mut entries = Vec::with_capacity(rows.iter().map(Vec::len).sum());
        for (k, r) in rows.iter().enumerate() {
            entries.extend_from_slice(r);
            start[k + 1] = entries.len() as u32;
        }
        (start, entries.into_boxed_slice())
    }

    /// The rows folded per reduced unknown: each distinct DOF with its coefficient in each
    /// row.
    pub fn fold_rows(rows: &[Vec<(usize, f64)>; 10]) -> Box<[(usize, [f64; 10])]> {
        let mut out: Vec<(usize, [f64; 10])> = Vec::new();
        for (k, r) in rows.iter().enumerate() {
            for &(dof, w) in r {
                match out.iter_mut().find(|e| e.0 == dof) {
                    Some(e) => e.1[k] += w,
                    None => {
                        let mut c = [0.0; 10];
                        c[k] = w;
                        out.push((dof, c));
                    }
                }
            }
        }
        out.into_boxed_slice()
    }

    /// Expansion of ROW_DOFS[k].
    #[inline]
    pub fn row(&self, k: usize) -> &[(usize, f64)] {
        &self.entries[self.row_start[k] as usize..self.row_start[k + 1] as usize]
    }

    /// Coefficients on [`ROW_DOFS`] giving the track-frame (y, z) displacement at ξ; times a
    /// force they are also the consistent generalised loads.
    pub fn coefficients(&self, xi: f64) -> ([f64; 10], [f64; 10]) {
        let ny = bending_shape(xi, self.length, self.phi_y);
        let nz = bending_shape(xi, self.length, self.phi_z);
        // Local v and w rows on the 12 local DOFs (v: 1,5,7,11; w: 2,4,8,10 with θy = −w').
        let mut rv = [0.0; 12];
        let mut rw = [0.0; 12];
        rv[1] = ny[0];
        rv[5] = ny[1];
        rv[7] = ny[2];
        rv[11] = ny[3];
        rw[2] = nz[0];
        rw[4] = -nz[1];
        rw[8] = nz[2];
        rw[10] = -nz[3];
        rv[3] = -(1.0 - xi) * self.ez;
        rv[9] = -xi * self.ez;
        rw[3] = (1.0 - xi) * self.ey;
        rw[9] = xi * self.ey;
        let t = self.to_local;
        let mut cy = [0.0; 10];
        let mut cz = [0.0; 10];
        for (k, &d) in ROW_DOFS.iter().enumerate() {
            cy[k] = t[0][0] * rv[d] + t[1][0] * rw[d];
            cz[k] = t[0][1] * rv[d] + t[1][1] * rw[d];
        }
        (cy, cz)
    }

    /// [`Carrier::coefficients`] as cubics in ξ (`[c0, c1, c2, c3]` per entry, the same
    /// layout entry by entry).
    fn coefficient_polys(&self) -> ([[f64; 4]; 10], [[f64; 4]; 10]) {
        let ny = bending_shape_monomials(self.length, self.phi_y);
        let nz = bending_shape_monomials(self.length, self.phi_z);
        let neg = |c: [f64; 4]| c.map(|v| -v);
        let mut rv = [[0.0; 4]; 12];
        let mut rw = [[0.0; 4]; 12];
        rv[1] = ny[0];
        rv[5] = ny[1];
        rv[7] = ny[2];
        rv[11] = ny[3];
        rw[2] = nz[0];
        rw[4] = neg(nz[1]);
        rw[8] = nz[2];
        rw[10] = neg(nz[3]);
        rv[3] = [-self.ez, self.ez, 0.0, 0.0];
        rv[9] = [0.0, -self.ez, 0.0, 0.0];
        rw[3] = [self.ey, -self.ey, 0.0, 0.0];
        rw[9] = [0.0, self.ey, 0.0, 0.0];
        let t = self.to_local;
        let mut cy = [[0.0; 4]; 10];
        let mut cz = [[0.0; 4]; 10];
        for (k, &d) in ROW_DOFS.iter().enumerate() {
            for j in 0..4 {
                cy[k][j] = t[0][0] * rv[d][j] + t[1][0] * rw[d][j];
                cz[k][j] = t[0][1] * rv[d][j] + t[1][1] * rw[d][j];
            }
        }
        (cy, cz)
    }

    /// The weight cubics of the rows `folded` ([`Carrier::fold_rows`]); unknowns whose
    /// weights vanish at every ξ are left out.
    pub fn weight_polys(&self, folded: &[(usize, [f64; 10])]) -> Box<[WeightPoly]> {
        let (cy, cz) = self.coefficient_polys();
        let fold = |c: &[[f64; 4]; 10], f: &[f64; 10]| {
            std::array::from_fn(|j| (0..ROW_DOFS.len()).map(|k| f[k] * c[k][j]).sum::<f64>())
        };
        folded
            .iter()
            .map(|(dof, f)| WeightPoly {
                dof: *dof,
                y: fold(&cy, f),
                z: fold(&cz, f),
            })
            .filter(|w| w.y.iter().chain(&w.z).any(|&c| c != 0.0))
            .collect()
    }
}

/// A located rail point: carrier index on its side's line, and ξ in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RailPoint {
    pub carrier: usize,
    pub xi: f64,
}

/// The carriers of one side, sorted by arc length and contiguous.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RailLine {
    pub carriers: Vec<Carrier>,
    /// End arc of every carrier (a compact copy for the binary search: one cache line
    /// holds 8 of them, a `Carrier` is hundreds of bytes).
    ends: Vec<f64>,
    /// Start arc of the first carrier.
    start: f64,
}

impl RailLine {
    pub fn new(carriers: Vec<Carrier>) -> Self {
        let ends = carriers.iter().map(|c| c.s1).collect();
        let start = carriers.first().map_or(0.0, |c| c.s0);
        Self {
            carriers,
            ends,
            start,
        }
    }

    /// The carrier under arc `s`, or `None` off the modelled spans (a rigid rail).
    pub fn locate(&self, s: f64) -> Option<RailPoint> {
        let end = *self.ends.last()?;
        if !(s >= self.start && s <= end) {
            return None;
        }
        // Carriers are (nearly) equally long: guess the index, then walk to the right one
        // (a binary search is a chain of dependent loads and dominated the pole cost).
        let n = self.ends.len();
        let mut k = (((s - self.start) / (end - self.start) * n as f64) as usize).min(n - 1);
        while k + 1 < n && self.ends[k] < s {
            k += 1;
        }
        while k > 0 && self.ends[k - 1] >= s {
            k -= 1;
        }
        let c = &self.carriers[k];
        let xi = ((s - c.s0) / (c.s1 - c.s0)).clamp(0.0, 1.0);
        Some(RailPoint { carrier: k, xi })
    }
}

#[cfg(test)]
mod tests {
    use crate::track::StraightAlignment;
    use crate::viaduct::{RailSpec, Viaduct, ViaductSpec};

    /// The weight cubics against the shape coefficients folded directly, on rail units and
    /// on girder carriers loaded through their rail offset (the linear terms), at ξ across
    /// every carrier, both ends included.
    #[test]
    fn weight_cubics_are_the_folded_shape_coefficients() {
        let route = StraightAlignment {
            length: 2.0 * 24.768,
            gauge: 2.24,
        };
        let units = ViaductSpec::sml(2);
        let girder = ViaductSpec {
            rails: RailSpec::None,
            ..ViaductSpec::sml(2)
        };
        for spec in [units, girder] {
            let v = Viaduct::build(&spec, &route).unwrap();
            let mut offsets = 0;
            for c in v.rails.iter().flat_map(|l| &l.carriers) {
                offsets += usize::from(c.ey != 0.0 || c.ez != 0.0);
                let rows = std::array::from_fn(|k| c.row(k).to_vec());
                let folded = super::Carrier::fold_rows(&rows);
                for i in 0..=16 {
                    let xi = i as f64 / 16.0;
                    let (cy, cz) = c.coefficients(xi);
                    let direct: Vec<(usize, f64, f64)> = folded
                        .iter()
                        .map(|(dof, f)| {
                            let dot = |c: &[f64; 10]| (0..10).map(|k| f[k] * c[k]).sum::<f64>();
                            (*dof, dot(&cy), dot(&cz))
                        })
                        .collect();
                    let scale = direct
                        .iter()
                        .fold(0.0_f64, |m, d| m.max(d.1.abs()).max(d.2.abs()));
                    assert!(scale > 0.1);
                    for (dof, wy, wz) in direct {
                        let (py, pz) = c
                            .weights
                            .iter()
                            .find(|w| w.dof == dof)
                            .map_or((0.0, 0.0), |w| w.at(xi));
                        assert!(
                            (py - wy).abs() <= 1e-13 * scale && (pz - wz).abs() <= 1e-13 * scale,
                            "dof {dof} at {xi}: ({py}, {pz}) vs ({wy}, {wz})"
                        );
                    }
                }
            }
            assert_eq!(offsets > 0, matches!(spec.rails, RailSpec::None));
        }
    }
}
