//! Probes: the motion of a named point (girder midspan, pier top, rail point, node) as
//! 6 components in its frame (track frame for girder and rail, global for piers):
//! [ux, uy, uz, rx, ry, rz].

use super::error::ViaductError;
use super::frame_element::{local_dof_rows, merge};
use super::rail_map::ROW_DOFS;
use super::structure::{side_index, Viaduct};
use crate::track::Side;
use serde::{Deserialize, Serialize};

/// A point to watch (spans and piers from 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Probe {
    GirderMid {
        span: usize,
    },
    PierTop {
        pier: usize,
    },
    /// Rail of `side` at arc `s`: uy, uz exact (shape functions); ux and the rotations
    /// interpolated linearly between the element's nodes.
    Rail {
        side: Side,
        s: f64,
    },
    Node {
        node: usize,
    },
    /// Shell girder only: the top-slab node of `span` nearest to `x` m from the span's
    /// first support and `lateral` m from the track centreline (left positive), e.g.
    /// midspan between the rails (`x = L/2, lateral = 0`) or next to a bracket.
    Deck {
        span: usize,
        x: f64,
        lateral: f64,
    },
}

/// Displacement (m, rad), velocity and acceleration of a probe.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ProbeState {
    pub disp: [f64; 6],
    pub vel: [f64; 6],
    pub acc: [f64; 6],
}

/// A compiled probe: each component as a sparse row over the reduced unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeRows {
    pub rows: [Vec<(usize, f64)>; 6],
}

impl ProbeRows {
    /// The 6 components of the reduced vector `x`.
    pub fn eval(&self, x: &[f64]) -> [f64; 6] {
        std::array::from_fn(|d| self.rows[d].iter().map(|&(i, w)| w * x[i]).sum())
    }
}

impl Viaduct {
    /// Compile a probe; errors name a span, pier or node that does not exist.
    pub fn probe_rows(&self, probe: &Probe) -> Result<ProbeRows, ViaductError> {
        let node = match *probe {
            Probe::GirderMid { span } => self.girder_midspan(span)?,
            Probe::PierTop { pier } => self.pier_top(pier)?,
            Probe::Node { node } => {
                if node >= self.dofs.nodes.len() {
                    return Err(ViaductError::NoSuchPoint {
                        what: "node",
                        index: node,
                        count: self.dofs.nodes.len(),
                    });
                }
                node
            }
            Probe::Rail { side, s } => return self.rail_probe_rows(side, s),
            Probe::Deck { span, x, lateral } => self.deck_node(span, x, lateral)?,
        };
        Ok(ProbeRows {
            rows: self.node_rows(node),
        })
    }

    /// The top-slab node of a shell span nearest to (`x` from the span start, `lateral`).
    pub fn deck_node(&self, span: usize, x: f64, lateral: f64) -> Result<usize, ViaductError> {
        let (s0, _) = self.span_range(span)?;
        let deck = self.deck.get(span - 1).ok_or(ViaductError::InvalidSpec {
            field: "probe",
            value: "deck".into(),
            hint: "deck probes need a shell girder (GirderSpec::Shell)",
        })?;
        Ok(deck.nearest(s0 + x, lateral))
    }

    fn rail_probe_rows(&self, side: Side, s: f64) -> Result<ProbeRows, ViaductError> {
        let line = &self.rails[side_index(side)];
        let Some(p) = line.locate(s) else {
            // Off the spans the rail is rigid: every row is empty (zero motion).
            return Ok(ProbeRows {
                rows: Default::default(),
            });
        };
        let c = &line.carriers[p.carrier];
        let local = local_dof_rows(&self.dofs, &self.elements[c.element]);
        let (cy, cz) = c.coefficients(p.xi);
        let combine = |coef: &[f64; 10]| {
            let mut acc = Vec::new();
            for (k, &d) in ROW_DOFS.iter().enumerate() {
                acc.extend(local[d].iter().map(|&(i, w)| (i, w * coef[k])));
            }
            merge(acc)
        };
        let linear = |d: usize| {
            let mut acc: Vec<(usize, f64)> = local[d]
                .iter()
                .map(|&(i, w)| (i, w * (1.0 - p.xi)))
                .collect();
            acc.extend(local[d + 6].iter().map(|&(i, w)| (i, w * p.xi)));
            merge(acc)
        };
        Ok(ProbeRows {
            rows: [
                linear(0),
                combine(&cy),
                combine(&cz),
                linear(3),
                linear(4),
                linear(5),
            ],
        })
    }
}
