//! Linear spring-damper between two attachment points (or a point and the ground),
//! acting along one global direction. Attachment points are rigid offsets from nodes, so
//! a bearing under a girder end needs no extra node.

use super::dofs::DofMap;
use nalgebra::Vector3;

/// One end of a spring: a node and the global offset from it to the attachment point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    pub node: usize,
    pub offset: Vector3<f64>,
}

/// A linear spring (k, N/m) with a parallel dashpot (c, N·s/m) along `direction`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    pub a: Attachment,
    /// `None` = the far end is fixed (ground).
    pub b: Option<Attachment>,
    pub direction: Vector3<f64>,
    pub k: f64,
    pub c: f64,
}

impl SpringDamper {
    /// The elongation as a row over node DOFs: δ = d·(u_a + θ_a × r_a) − d·(u_b + θ_b × r_b).
    pub fn elongation_row(&self, map: &DofMap) -> Vec<((usize, usize), f64)> {
        let d = self.direction.normalize();
        let mut row = Vec::with_capacity(12);
        let mut push = |att: &Attachment, sign: f64| {
            let frame = map.nodes[att.node].frame;
            let t = frame.transpose() * d;
            let r = frame.transpose() * att.offset.cross(&d);
            for k in 0..3 {
                row.push(((att.node, k), sign * t[k]));
                row.push(((att.node, 3 + k), sign * r[k]));
            }
        };
        push(&self.a, 1.0);
        if let Some(b) = &self.b {
            push(b, -1.0);
        }
        row
    }
}
