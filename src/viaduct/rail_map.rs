//! Where rail loads enter the model and where rail motion is read back.
//!
//! Each side has a line of carriers: rail-unit elements, or (without rail beams) girder
//! elements loaded through a rigid offset to the rail position. A point at arc s is a
//! carrier and ξ; the Timoshenko/Hermite shape functions turn a force in the track frame
//! into consistent nodal loads and nodal motion back into the rail displacement, so the
//! two are exact transposes (reciprocity). Within one element the track frame is taken at
//! the element midpoint (an error of order L_e/R ≈ 1e-4 rad on the tightest curves).

use super::timoshenko::bending_shape;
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
    /// The same rows folded per reduced unknown: each distinct DOF with its coefficient in
    /// each row, so that a pole's weights are ten products per DOF, without a search.
    pub folded: Box<[(usize, [f64; 10])]>,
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

    /// The rows folded per reduced unknown (see [`Carrier::folded`]).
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
