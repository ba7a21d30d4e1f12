//! Nodes, their DOF frames, and the map from node DOFs to the reduced (free) unknowns.
//!
//! Every node carries 6 DOFs (ux uy uz rx ry rz) expressed in the node's own frame
//! (girder and rail nodes: the track frame at their arc length; piers: global axes). A node
//! DOF is free (its own unknown), fixed (zero), or tied to a master node by a rigid offset
//! (u_s = u_m + θ_m × r, θ_s = θ_m, written in the two frames). Each node DOF expands to a
//! short list of (reduced index, coefficient); elements are assembled through it, so rigid
//! links and supports cost nothing at solve time.

use nalgebra::{Matrix3, Vector3};

/// One node: position (global, m) and DOF frame (columns = local axes in global).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub position: Vector3<f64>,
    pub frame: Matrix3<f64>,
}

/// How one node DOF is determined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DofRule {
    Free,
    Fixed,
    /// Rigidly tied to the same-meaning motion of `master` (through the offset).
    Tied {
        master: usize,
    },
}

/// Nodes, constraints and the expansion of node DOFs into reduced unknowns.
#[derive(Debug, Clone, Default)]
pub struct DofMap {
    pub nodes: Vec<Node>,
    rules: Vec<[DofRule; 6]>,
    offsets: Vec<usize>,
    entries: Vec<(usize, f64)>,
    n_free: usize,
}

impl DofMap {
    /// Add a node with all DOFs free; returns its index.
    pub fn add_node(&mut self, position: Vector3<f64>, frame: Matrix3<f64>) -> usize {
        self.nodes.push(Node { position, frame });
        self.rules.push([DofRule::Free; 6]);
        self.nodes.len() - 1
    }

    /// Set the rule of one DOF of a node.
    pub fn set_rule(&mut self, node: usize, dof: usize, rule: DofRule) {
        self.rules[node][dof] = rule;
    }

    /// Tie every DOF of `slave` to `master` (a rigid link).
    pub fn tie_all(&mut self, slave: usize, master: usize) {
        self.rules[slave] = [DofRule::Tied { master }; 6];
    }

    /// Number of reduced unknowns (after `finalise`).
    pub fn n_free(&self) -> usize {
        self.n_free
    }

    /// Number the free DOFs and build every node DOF's expansion. Masters of ties must
    /// not be tied themselves (the builder never chains links).
    pub fn finalise(&mut self) {
        let nn = self.nodes.len();
        let mut index = vec![usize::MAX; 6 * nn];
        let mut n = 0;
        for (node, rules) in self.rules.iter().enumerate() {
            for (d, r) in rules.iter().enumerate() {
                if *r == DofRule::Free {
                    index[6 * node + d] = n;
                    n += 1;
                }
            }
        }
        self.n_free = n;
        self.offsets = Vec::with_capacity(6 * nn + 1);
        self.entries.clear();
        self.offsets.push(0);
        for node in 0..nn {
            for d in 0..6 {
                match self.rules[node][d] {
                    DofRule::Free => self.entries.push((index[6 * node + d], 1.0)),
                    DofRule::Fixed => {}
                    DofRule::Tied { master } => {
                        let h = self.tie_row(node, master, d);
                        for (md, c) in h.iter().enumerate() {
                            if c.abs() < 1e-14 {
                                continue;
                            }
                            if self.rules[master][md] == DofRule::Free {
                                self.entries.push((index[6 * master + md], *c));
                            }
                        }
                    }
                }
                self.offsets.push(self.entries.len());
            }
        }
    }

    /// Row `d` of the 6×6 rigid-link relation slave ← master, in the two node frames.
    fn tie_row(&self, slave: usize, master: usize, d: usize) -> [f64; 6] {
        let rs = self.nodes[slave].frame;
        let rm = self.nodes[master].frame;
        let r = self.nodes[slave].position - self.nodes[master].position;
        let a = rs.transpose() * rm;
        let b = -(rs.transpose() * r.cross_matrix() * rm);
        let mut row = [0.0; 6];
        for k in 0..3 {
            if d < 3 {
                row[k] = a[(d, k)];
                row[3 + k] = b[(d, k)];
            } else {
                row[3 + k] = a[(d - 3, k)];
            }
        }
        row
    }

    /// The expansion of node DOF `6·node + d`: (reduced index, coefficient) pairs.
    pub fn expansion(&self, node: usize, d: usize) -> &[(usize, f64)] {
        let k = 6 * node + d;
        &self.entries[self.offsets[k]..self.offsets[k + 1]]
    }

    /// Value of a node DOF in the reduced vector `x`.
    pub fn node_value(&self, x: &[f64], node: usize, d: usize) -> f64 {
        self.expansion(node, d).iter().map(|(i, c)| c * x[*i]).sum()
    }
}
