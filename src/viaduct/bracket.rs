//! Bracket forces: what a rail unit puts on the girder at one bracket.
//!
//! A rail node at a bracket is tied rigidly to the girder, so the bracket force is the
//! tie's reaction. By the node's equilibrium it is the pole loads applied at the node
//! minus the rail elements' nodal forces there, K_e u_e + C_e u̇_e + M_e ü_e
//! (C_e = α M_e + β K_e, the viaduct's Rayleigh damping): the force on the girder, in the
//! track frame at the bracket (x along, y left, z up; under the train fz < 0, the rails
//! press down). Only the motion about the self-weight state is seen (the rails' own
//! weight is not included). The node's motion is read through probes, so any time
//! integrator can supply it.

use super::error::ViaductError;
use super::probe::{Probe, ProbeRows, ProbeState};
use super::rail_map::{Carrier, RailLoad, ROW_DOFS};
use super::structure::{side_index, Viaduct};
use super::timoshenko::Mat12;
use super::RailSpec;
use crate::track::Side;
use nalgebra::SVector;

type Vec12 = SVector<f64, 12>;

/// One rail element at a bracket node: its matrices in node DOFs, where its two nodes are
/// in the probe's node list, and its carrier index (for the pole loads on it).
#[derive(Debug, Clone, PartialEq)]
struct Piece {
    k: Mat12,
    m: Mat12,
    t: Mat12,
    nodes: [usize; 2],
    carrier: Carrier,
    /// 0 or 1: which end of the element is the bracket node.
    end: usize,
}

/// A compiled bracket: the bracket node, its neighbours and the rail elements between.
#[derive(Debug, Clone, PartialEq)]
pub struct BracketProbe {
    pub side: Side,
    /// Arc length of the bracket, m.
    pub s: f64,
    rows: Vec<ProbeRows>,
    pieces: Vec<Piece>,
    alpha: f64,
    beta: f64,
}

impl Viaduct {
    /// The bracket of `side` nearest arc `s` (rail units only).
    pub fn bracket_probe(&self, side: Side, s: f64) -> Result<BracketProbe, ViaductError> {
        let RailSpec::Units(u) = self.spec.rails else {
            return Err(ViaductError::NoBracket {
                s,
                why: "bracket forces need rail units (rails=units)",
            });
        };
        let span_len = self.spec.span_length;
        let rel = s - self.spec.start;
        if !(0.0..=span_len * self.spec.spans as f64).contains(&rel) {
            return Err(ViaductError::NoBracket {
                s,
                why: "off the modelled spans",
            });
        }
        let span = ((rel / span_len) as usize).min(self.spec.spans - 1);
        let s0 = self.spec.start + span as f64 * span_len;
        let pitch = u.unit_length / u.brackets as f64;
        let per_span = (span_len / pitch).round() as usize;
        let k = ((s - s0) / pitch - 0.5)
            .round()
            .clamp(0.0, per_span as f64 - 1.0);
        let sb = s0 + (k + 0.5) * pitch;
        let line = &self.rails[side_index(side)];
        let p = line.locate(sb).ok_or(ViaductError::NoBracket {
            s: sb,
            why: "no rail at the bracket",
        })?;
        let e = &self.elements[line.carriers[p.carrier].element];
        let node = e.nodes[usize::from(p.xi > 0.5)];
        let lo = p.carrier.saturating_sub(1);
        let hi = (p.carrier + 2).min(line.carriers.len());
        let mut node_list: Vec<usize> = Vec::new();
        let mut pieces = Vec::new();
        for c in lo..hi {
            let el = &self.elements[line.carriers[c].element];
            let Some(end) = el.nodes.iter().position(|&n| n == node) else {
                continue;
            };
            let nodes = el
                .nodes
                .map(|n| match node_list.iter().position(|&m| m == n) {
                    Some(i) => i,
                    None => {
                        node_list.push(n);
                        node_list.len() - 1
                    }
                });
            pieces.push(Piece {
                k: el.stiffness(),
                m: el.mass(self.spec.mass),
                t: el.transformation(),
                nodes,
                carrier: line.carriers[c].clone(),
                end,
            });
        }
        let rows = node_list
            .iter()
            .map(|&n| self.probe_rows(&Probe::Node { node: n }))
            .collect::<Result<_, _>>()?;
        Ok(BracketProbe {
            side,
            s: sb,
            rows,
            pieces,
            alpha: self.alpha,
            beta: self.beta,
        })
    }
}

impl BracketProbe {
    /// Force on the girder [fx, fy, fz] (N, track frame) for the motion `read` gives of
    /// each compiled node and the rail `loads` of the same state.
    pub fn force(&self, read: impl Fn(&ProbeRows) -> ProbeState, loads: &[RailLoad]) -> [f64; 3] {
        let states: Vec<ProbeState> = self.rows.iter().map(read).collect();
        let mut out = [0.0; 3];
        for pc in &self.pieces {
            let gather = |f: fn(&ProbeState) -> &[f64; 6]| {
                Vec12::from_fn(|d, _| f(&states[pc.nodes[d / 6]])[d % 6])
            };
            let (u, v, a) = (gather(|s| &s.disp), gather(|s| &s.vel), gather(|s| &s.acc));
            let g = pc.k * (u + self.beta * v) + pc.m * (a + self.alpha * v);
            let ext = self.loads_on(pc, loads);
            // The force on the girder is the tie reaction's opposite: f_ext − g at the node.
            for (i, o) in out.iter_mut().enumerate() {
                *o += ext[6 * pc.end + i] - g[6 * pc.end + i];
            }
        }
        out
    }

    /// Consistent nodal loads (node DOFs) of the poles on one piece's element (each pole
    /// counted on the element whose [s0, s1) holds it).
    fn loads_on(&self, pc: &Piece, loads: &[RailLoad]) -> Vec12 {
        let c = &pc.carrier;
        let mut local = Vec12::zeros();
        for l in loads.iter().filter(|l| l.side == self.side) {
            if !(l.s >= c.s0 && l.s < c.s1) {
                continue;
            }
            let xi = (l.s - c.s0) / (c.s1 - c.s0);
            let (cy, cz) = c.coefficients(xi);
            for k in 0..ROW_DOFS.len() {
                local[ROW_DOFS[k]] += cy[k] * l.fy + cz[k] * l.fz;
            }
        }
        pc.t.transpose() * local
    }
}
