//! A shell element placed in space: its plane, local axes and matrices in the DOF frames
//! of its four nodes (the shell counterpart of [`FrameElement`](super::super::frame_element::FrameElement)).
//!
//! The element plane passes through the centroid of the four nodes with its normal along
//! (p3 − p1) × (p4 − p2), so the node order is counter-clockwise about the normal. A
//! slightly warped quadrilateral (a curved or canted deck) is projected onto that plane
//! (the flat-facet approximation; the warp is reported by [`ShellElement::warp`]).

use super::super::dofs::DofMap;
use super::super::error::ViaductError;
use super::element::{area, local_mass, local_stiffness, Mat24, ShellSection};
use nalgebra::{Matrix3, SVector, Vector3};
use serde::{Deserialize, Serialize};

/// What part of a structure a shell element belongs to (spans from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ShellPart {
    /// Top slab (deck plate) of a box girder span.
    TopSlab { span: usize },
    /// A web (0 = left, 1 = right).
    Web { span: usize, web: usize },
    /// Bottom slab.
    BottomSlab { span: usize },
    /// Anything else (test meshes).
    Other,
}

/// A flat 4-node shell element.
#[derive(Debug, Clone, PartialEq)]
pub struct ShellElement {
    pub part: ShellPart,
    pub nodes: [usize; 4],
    pub section: ShellSection,
    /// Local axes (columns: x, y, normal z) in global coordinates.
    pub axes: Matrix3<f64>,
    /// Node coordinates in the element plane, m.
    pub xy: [[f64; 2]; 4],
    /// Largest distance of a node from the element plane, m.
    pub warp: f64,
    /// Per node: element-local ← node-frame rotation.
    pub blocks: [Matrix3<f64>; 4],
}

impl ShellElement {
    /// Place an element on nodes `n` (counter-clockwise about the intended normal).
    pub fn new(
        map: &DofMap,
        part: ShellPart,
        n: [usize; 4],
        section: ShellSection,
    ) -> Result<Self, ViaductError> {
        let p: [Vector3<f64>; 4] = n.map(|i| map.nodes[i].position);
        let normal = (p[2] - p[0]).cross(&(p[3] - p[1]));
        if !(normal.norm() > 0.0) {
            return Err(ViaductError::InvalidSpec {
                field: "shell element",
                value: format!("nodes {n:?}"),
                hint: "the quadrilateral has zero area: check the mesh",
            });
        }
        let e3 = normal.normalize();
        let side = (p[1] - p[0]) + (p[2] - p[3]);
        let e1 = (side - e3 * side.dot(&e3)).normalize();
        let e2 = e3.cross(&e1);
        let axes = Matrix3::from_columns(&[e1, e2, e3]);
        let c = (p[0] + p[1] + p[2] + p[3]) * 0.25;
        let xy = p.map(|q| [(q - c).dot(&e1), (q - c).dot(&e2)]);
        let warp = p.iter().map(|q| (q - c).dot(&e3).abs()).fold(0.0, f64::max);
        let blocks = n.map(|i| axes.transpose() * map.nodes[i].frame);
        let e = Self {
            part,
            nodes: n,
            section,
            axes,
            xy,
            warp,
            blocks,
        };
        local_stiffness(&e.xy, &section)?; // reject bad geometry now, not at assembly
        Ok(e)
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        area(&self.xy)
    }

    /// Mass, kg.
    pub fn mass_total(&self) -> f64 {
        self.area() * self.section.mass_per_area()
    }

    /// The 24 node DOFs (node, dof) in element order.
    pub fn dofs(&self) -> [(usize, usize); 24] {
        std::array::from_fn(|k| (self.nodes[k / 6], k % 6))
    }

    /// The 24×24 transformation element-local ← node DOFs.
    pub fn transformation(&self) -> Mat24 {
        let mut t = Mat24::zeros();
        for blk in 0..8 {
            t.fixed_view_mut::<3, 3>(3 * blk, 3 * blk)
                .copy_from(&self.blocks[blk / 2]);
        }
        t
    }

    /// Stiffness in node DOFs.
    pub fn stiffness(&self) -> Mat24 {
        let t = self.transformation();
        let k = local_stiffness(&self.xy, &self.section).expect("checked in new");
        t.transpose() * k * t
    }

    /// Consistent mass in node DOFs.
    pub fn mass(&self) -> Mat24 {
        let t = self.transformation();
        let m = local_mass(&self.xy, &self.section).expect("checked in new");
        t.transpose() * m * t
    }

    /// Consistent nodal loads (node DOFs) of the self-weight under gravity `g` (global, m/s²).
    pub fn weight(&self, g: Vector3<f64>) -> [f64; 24] {
        let gl = self.axes.transpose() * g;
        let mut acc = SVector::<f64, 24>::zeros();
        for node in 0..4 {
            for k in 0..3 {
                acc[6 * node + k] = gl[k];
            }
        }
        let m = local_mass(&self.xy, &self.section).expect("checked in new");
        let f = self.transformation().transpose() * (m * acc);
        let mut out = [0.0; 24];
        out.copy_from_slice(f.as_slice());
        out
    }
}
