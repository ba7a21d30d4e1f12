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

/// A linear spring (k, N/m) with a parallel dashpot (c, N·s/m) along `direction`; with
/// `rotational` set it acts on the relative rotation about `direction` instead (k in
/// N·m/rad, c in N·m·s/rad), so a spring "per DOF" is a direction along a node axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringDamper {
    pub a: Attachment,
    /// `None` = the far end is fixed (ground).
    pub b: Option<Attachment>,
    pub direction: Vector3<f64>,
    pub k: f64,
    pub c: f64,
    pub rotational: bool,
}

impl SpringDamper {
    /// The elongation as a row over node DOFs: δ = d·(u_a + θ_a × r_a) − d·(u_b + θ_b × r_b).
    pub fn elongation_row(&self, map: &DofMap) -> Vec<((usize, usize), f64)> {
        let d = self.direction.normalize();
        let mut row = Vec::with_capacity(12);
        let mut push = |att: &Attachment, sign: f64| {
            let frame = map.nodes[att.node].frame;
            let (t, r) = if self.rotational {
                (Vector3::zeros(), frame.transpose() * d)
            } else {
                (
                    frame.transpose() * d,
                    frame.transpose() * att.offset.cross(&d),
                )
            };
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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn elongation_includes_the_lever_arm() {
        // Node at the origin, frame rotated 90° about z (local x = global y). A spring along
        // global y attached 2 m along global x: a rotation θ about z stretches it by 2θ;
        // a translation along global y (local x) by 1; a rotational spring about z sees θ.
        let mut map = DofMap::default();
        let frame = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let n = map.add_node(Vector3::zeros(), frame);
        map.finalise();
        let mut s = SpringDamper {
            a: Attachment {
                node: n,
                offset: Vector3::new(2.0, 0.0, 0.0),
            },
            b: None,
            direction: Vector3::y(),
            k: 1.0,
            c: 0.0,
            rotational: false,
        };
        let coef = |s: &SpringDamper, d: usize| {
            s.elongation_row(&map)
                .iter()
                .find(|r| r.0 == (n, d))
                .unwrap()
                .1
        };
        assert!((coef(&s, 5) - 2.0).abs() < 1e-12);
        assert!((coef(&s, 0) - 1.0).abs() < 1e-12);
        assert!(coef(&s, 1).abs() < 1e-12);
        s.direction = Vector3::z();
        s.rotational = true;
        assert!((coef(&s, 5) - 1.0).abs() < 1e-12);
        assert!(coef(&s, 2).abs() < 1e-12);
    }
}
