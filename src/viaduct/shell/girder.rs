//! Building a shell box girder along the alignment (an extension of the viaduct builder).
//!
//! Each span is a mesh of flat shell elements: the [`BoxSection`] mesh swept along the
//! span at stations that contain every rail bracket and the midspan, each station's
//! section placed in the track frame at its arc length (so curved and canted spans follow
//! the alignment as the beam girder does; the facets between stations are slightly warped
//! on transitions and projected flat). Node DOF frames are the track frame at the station.
//!
//! Span ends carry an end diaphragm, rigid in its own plane: the lateral and normal
//! displacements of every end-section node follow a master node on the girder axis
//! (whose uy, uz and twist θx are its unknowns); the section stays free to warp and to
//! rotate in bending. Bearings act on the master exactly as on a beam girder end
//! (vertical and lateral springs at ±spacing/2, `bearing_drop` under the axis); the
//! longitudinal springs of the fixed end act at the two bottom corners.
//! Rail brackets are tied rigidly to the top-slab node at the rail's lateral position.

use super::super::builder::Build;
use super::super::dofs::DofRule;
use super::super::error::ViaductError;
use super::super::spec::{BearingSpec, RailSpec};
use super::super::spring::{Attachment, SpringDamper};
use super::box_section::{BoxSection, WallKind};
use super::deck_grid::DeckGrid;
use super::placed::{ShellElement, ShellPart};
use crate::track::Side;
use nalgebra::Vector3;

/// One end of a shell span: the diaphragm master and the two bottom corner nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShellEnd {
    pub master: usize,
    pub corners: [usize; 2],
}

/// Local stations of a span of length `l`: the bracket half-pitch grid (joints, brackets,
/// midspan) with `per_pitch` elements per bracket pitch.
pub fn stations(l: f64, unit_length: f64, brackets: usize, per_pitch: usize) -> Vec<f64> {
    let pitch = unit_length / brackets as f64;
    let units = (l / unit_length).round() as usize;
    let mut x = vec![0.0, l, 0.5 * l];
    for u in 0..units {
        let x0 = u as f64 * unit_length;
        for b in 0..brackets {
            // A bracket at the middle of each pitch: split each pitch into `per_pitch`
            // elements around it (per_pitch = 1: one element from bracket to bracket).
            let centre = x0 + (b as f64 + 0.5) * pitch;
            x.push(centre);
            if per_pitch == 1 {
                continue;
            }
            let half = per_pitch / 2;
            for k in 1..=half {
                let h = pitch * k as f64 / per_pitch as f64;
                x.push(centre - h);
                x.push(centre + h);
            }
            if per_pitch % 2 == 1 {
                // Odd counts: the pitch edge is a station too, so elements stay ≤ pitch/n.
                x.push(x0 + b as f64 * pitch);
            }
        }
    }
    x.retain(|v| *v >= -1e-9 && *v <= l + 1e-9);
    x.sort_by(f64::total_cmp);
    x.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    x
}

impl Build<'_> {
    /// Mesh every span of a shell girder.
    pub(crate) fn shell_girders(&mut self, b: &BoxSection) -> Result<(), ViaductError> {
        let RailSpec::Units(units) = self.spec.rails else {
            return Err(ViaductError::InvalidSpec {
                field: "rails",
                value: "none".into(),
                hint: "a shell girder needs rail units",
            });
        };
        let l = self.spec.span_length;
        let xs = stations(l, units.unit_length, units.brackets, b.elements_per_pitch);
        for span in 0..self.spec.spans {
            let s0 = self.support_s(span);
            let rails = [Side::Left, Side::Right].map(|side| self.rail_lateral(side, s0));
            let sec = b.mesh(&rails);
            let np = sec.points.len();
            // Nodes: station-major, np per station.
            let mut ids = Vec::with_capacity(xs.len() * np);
            for &x in &xs {
                let s = s0 + x;
                let r = self.route.rotation(s);
                let origin = self.axis_point(s);
                for p in &sec.points {
                    let pos = origin + r.column(1) * p[0] + r.column(2) * p[1];
                    ids.push(self.map.add_node(pos, r));
                }
            }
            let id = |i: usize, p: usize| ids[i * np + p];
            for wall in &sec.walls {
                let part = match wall.kind {
                    WallKind::Top => ShellPart::TopSlab { span: span + 1 },
                    WallKind::Web(w) => ShellPart::Web {
                        span: span + 1,
                        web: w,
                    },
                    WallKind::Bottom => ShellPart::BottomSlab { span: span + 1 },
                };
                let section = b.wall(wall.thickness);
                for i in 0..xs.len() - 1 {
                    for seg in wall.points.windows(2) {
                        let n = [
                            id(i, seg[0]),
                            id(i + 1, seg[0]),
                            id(i + 1, seg[1]),
                            id(i, seg[1]),
                        ];
                        self.shells
                            .push(ShellElement::new(&self.map, part, n, section)?);
                    }
                }
            }
            self.deck.push(DeckGrid {
                stations: xs.iter().map(|x| s0 + x).collect(),
                lateral: sec.top.iter().map(|t| t.0).collect(),
                nodes: (0..xs.len())
                    .flat_map(|i| sec.top.iter().map(move |t| (i, t.1)))
                    .map(|(i, p)| id(i, p))
                    .collect(),
            });
            let line: Vec<(f64, usize)> = xs
                .iter()
                .enumerate()
                .map(|(i, x)| (s0 + x, id(i, sec.bottom_centre)))
                .collect();
            let mid = line.partition_point(|p| p.0 < s0 + 0.5 * l - 1e-6);
            self.girder_mid.push(line[mid].1);
            self.girder_nodes.push(line);
            let end = |b: &mut Self, i: usize| {
                let s = s0 + xs[i];
                let master = b.map.add_node(b.axis_point(s), b.route.rotation(s));
                for d in [0, 4, 5] {
                    b.map.set_rule(master, d, DofRule::Fixed);
                }
                for p in 0..np {
                    for d in [1, 2] {
                        b.map.set_rule(id(i, p), d, DofRule::Tied { master });
                    }
                }
                ShellEnd {
                    master,
                    corners: sec.bottom_corners.map(|c| id(i, c)),
                }
            };
            let ends = [end(self, 0), end(self, xs.len() - 1)];
            self.shell_ends.push(ends);
        }
        Ok(())
    }

    /// Bearings under the shell span ends (the start of each span is its fixed end).
    pub(crate) fn shell_supports(&mut self) {
        for span in 0..self.shell_ends.len() {
            for (k, e) in self.shell_ends[span].into_iter().enumerate() {
                let fixed = k == 0;
                let pier = self.pier_tops.get(span + k).copied();
                match self.spec.bearings {
                    BearingSpec::Rigid => {
                        // Validated: no piers, so rigid means fixed to the ground.
                        self.rigid_bearing(e.master, false, None);
                        if fixed {
                            e.corners
                                .iter()
                                .for_each(|&c| self.map.set_rule(c, 0, DofRule::Fixed));
                        }
                    }
                    BearingSpec::Elastic(b) => {
                        self.elastic_bearing(e.master, false, pier, &b);
                        if fixed {
                            for c in e.corners {
                                self.longitudinal_spring(c, pier, b.k_longitudinal);
                            }
                        }
                    }
                }
            }
        }
    }

    fn longitudinal_spring(&mut self, node: usize, pier: Option<usize>, k: f64) {
        let n = self.map.nodes[node];
        let far = pier.map(|p| Attachment {
            node: p,
            offset: n.position - self.map.nodes[p].position,
        });
        self.springs.push(SpringDamper {
            a: Attachment {
                node,
                offset: Vector3::zeros(),
            },
            b: far,
            direction: n.frame.column(0).into_owned(),
            k,
            c: 0.0,
            rotational: false,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stations_hold_brackets_joints_and_midspan() {
        let l = 24.768;
        for per in [1, 2, 3, 4] {
            let x = stations(l, 3.096, 4, per);
            let pitch = 0.774;
            for u in 0..8 {
                for b in 0..4 {
                    let c = u as f64 * 3.096 + (b as f64 + 0.5) * pitch;
                    assert!(
                        x.iter().any(|v| (v - c).abs() < 1e-9),
                        "bracket {c} ({per})"
                    );
                }
            }
            assert!(x.iter().any(|v| (v - 0.5 * l).abs() < 1e-9));
            let widest = x.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
            assert!(widest <= pitch / per as f64 + 1e-9, "{per}: {widest}");
        }
    }
}
