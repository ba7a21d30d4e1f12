//! A Timoshenko frame member placed in space: its local axes and its matrices in the
//! DOF frames of its two nodes.

use super::dofs::DofMap;
use super::section::BeamSection;
use super::timoshenko::{local_mass, local_stiffness, MassKind, Mat12};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// What a member belongs to (spans, piers and units counted from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Member {
    Girder {
        span: usize,
    },
    Rail {
        side: crate::track::Side,
        span: usize,
        unit: usize,
    },
    Pier {
        pier: usize,
    },
}

/// A frame element between two nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameElement {
    pub member: Member,
    pub nodes: [usize; 2],
    pub length: f64,
    pub section: BeamSection,
    /// Local axes (columns: axis, y, z) in global coordinates.
    pub axes: Matrix3<f64>,
    /// For each node, local-element ← node-frame rotation (axesᵀ · node frame).
    pub blocks: [Matrix3<f64>; 2],
}

impl FrameElement {
    /// Place an element between nodes `a` and `b` of `map`; `up` fixes the local z axis
    /// (orthogonalised against the element axis).
    pub fn new(
        map: &DofMap,
        member: Member,
        a: usize,
        b: usize,
        section: BeamSection,
        up: Vector3<f64>,
    ) -> Self {
        let pa = map.nodes[a].position;
        let pb = map.nodes[b].position;
        let chord = pb - pa;
        let length = chord.norm();
        let e1 = chord / length;
        let e3 = (up - e1 * up.dot(&e1)).normalize();
        let e2 = e3.cross(&e1);
        let axes = Matrix3::from_columns(&[e1, e2, e3]);
        let blocks = [
            axes.transpose() * map.nodes[a].frame,
            axes.transpose() * map.nodes[b].frame,
        ];
        Self {
            member,
            nodes: [a, b],
            length,
            section,
            axes,
            blocks,
        }
    }

    /// The 12 node DOFs (node, dof) in element order.
    pub fn dofs(&self) -> [(usize, usize); 12] {
        let mut d = [(0, 0); 12];
        for (k, slot) in d.iter_mut().enumerate() {
            *slot = (self.nodes[k / 6], k % 6);
        }
        d
    }

    /// The 12×12 transformation local-element ← node DOFs.
    pub fn transformation(&self) -> Mat12 {
        let mut t = Mat12::zeros();
        for blk in 0..4 {
            let b = self.blocks[blk / 2];
            t.fixed_view_mut::<3, 3>(3 * blk, 3 * blk).copy_from(&b);
        }
        t
    }

    /// Stiffness in node DOFs.
    pub fn stiffness(&self) -> Mat12 {
        let t = self.transformation();
        t.transpose() * local_stiffness(&self.section, self.length) * t
    }

    /// Mass in node DOFs.
    pub fn mass(&self, kind: MassKind) -> Mat12 {
        let t = self.transformation();
        t.transpose() * local_mass(&self.section, self.length, kind) * t
    }

    /// Consistent nodal loads (node DOFs) of the element's self-weight under gravity `g`
    /// (global vector, m/s²).
    pub fn weight(&self, kind: MassKind, g: Vector3<f64>) -> [f64; 12] {
        let gl = self.axes.transpose() * g;
        let mut acc = nalgebra::SVector::<f64, 12>::zeros();
        for node in 0..2 {
            for k in 0..3 {
                acc[6 * node + k] = gl[k];
            }
        }
        let f = self.transformation().transpose()
            * (local_mass(&self.section, self.length, kind) * acc);
        let mut out = [0.0; 12];
        out.copy_from_slice(f.as_slice());
        out
    }
}

/// For each of the 12 element-local DOFs, its expansion over the reduced unknowns.
pub fn local_dof_rows(map: &DofMap, e: &FrameElement) -> [Vec<(usize, f64)>; 12] {
    std::array::from_fn(|d| {
        let (blk, row) = (d / 3, d % 3);
        let node = e.nodes[blk / 2];
        let b = e.blocks[blk / 2];
        let mut acc: Vec<(usize, f64)> = Vec::new();
        for j in 0..3 {
            for &(i, w) in map.expansion(node, 3 * (blk % 2) + j) {
                acc.push((i, b[(row, j)] * w));
            }
        }
        merge(acc)
    })
}

/// Sum entries with the same index and drop zeros.
pub fn merge(mut v: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    v.sort_by_key(|p| p.0);
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(v.len());
    for (i, w) in v {
        match out.last_mut() {
            Some(last) if last.0 == i => last.1 += w,
            _ => out.push((i, w)),
        }
    }
    out.retain(|p| p.1 != 0.0);
    out
}
