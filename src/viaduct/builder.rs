//! `Viaduct::build`: spans, girders, rail units, bearings and piers laid along an alignment.
//!
//! Girder nodes sit on the girder axis (the track centreline lowered by `axis_depth` along
//! the track normal) with the track frame at their arc length as DOF frame; rail nodes sit
//! at the alignment's rail points; piers hang vertically (global Z) under each support line.

use super::dofs::{DofMap, DofRule};
use super::error::ViaductError;
use super::frame_element::{local_dof_rows, FrameElement, Member};
use super::rail_map::{Carrier, RailLine, ROW_DOFS};
use super::section::{BeamSection, GRAVITY};
use super::shell::assembly::{add_shell_mass, add_shell_stiffness};
use super::shell::girder::ShellEnd;
use super::shell::{DeckGrid, ShellElement};
use super::sparse::{SymCsc, TripletBuilder};
use super::spec::GirderSpec;
use super::spec::{
    BearingSpec, Continuity, ElasticBearings, PierSpec, RailSpec, RailUnits, ViaductSpec,
};
use super::spring::{Attachment, SpringDamper};
use super::structure::{side_index, Viaduct};
use crate::track::{Alignment, Side};
use nalgebra::{Matrix3, Vector3};

const TOL_S: f64 = 1e-6;

/// Working state of one build (the shell girder code in [`super::shell::girder`] extends it).
pub(crate) struct Build<'a> {
    pub(crate) spec: &'a ViaductSpec,
    pub(crate) route: &'a dyn Alignment,
    pub(crate) map: DofMap,
    pub(crate) elements: Vec<FrameElement>,
    pub(crate) springs: Vec<SpringDamper>,
    pub(crate) girder_nodes: Vec<Vec<(f64, usize)>>,
    pub(crate) girder_mid: Vec<usize>,
    pub(crate) pier_tops: Vec<usize>,
    carrier_elements: [Vec<(usize, f64, f64)>; 2],
    pub(crate) shells: Vec<ShellElement>,
    pub(crate) deck: Vec<DeckGrid>,
    /// Shell girder ends per span: [start, end].
    pub(crate) shell_ends: Vec<[ShellEnd; 2]>,
}

impl Viaduct {
    /// Build the finite-element model of `spec` along `route`.
    pub fn build(spec: &ViaductSpec, route: &dyn Alignment) -> Result<Viaduct, ViaductError> {
        spec.validate()?;
        let end = spec.start + spec.length();
        if end > route.length() + TOL_S {
            return Err(ViaductError::TooLong {
                start: spec.start,
                needed: spec.length(),
                available: route.length(),
            });
        }
        let mut b = Build {
            spec,
            route,
            map: DofMap::default(),
            elements: Vec::new(),
            springs: Vec::new(),
            girder_nodes: Vec::new(),
            girder_mid: Vec::new(),
            pier_tops: Vec::new(),
            carrier_elements: [Vec::new(), Vec::new()],
            shells: Vec::new(),
            deck: Vec::new(),
            shell_ends: Vec::new(),
        };
        b.piers();
        match spec.girder {
            GirderSpec::Shell(section) => b.shell_girders(&section)?,
            _ => b.girders(),
        }
        b.supports();
        match spec.rails {
            RailSpec::Units(u) => b.rails(&u),
            RailSpec::None => b.girder_carriers(),
        }
        b.map.finalise();
        b.finish()
    }
}

impl Build<'_> {
    pub(crate) fn support_s(&self, i: usize) -> f64 {
        self.spec.start + i as f64 * self.spec.span_length
    }

    pub(crate) fn normal(&self, s: f64) -> Vector3<f64> {
        self.route.rotation(s).column(2).into_owned()
    }

    pub(crate) fn axis_point(&self, s: f64) -> Vector3<f64> {
        self.route.centreline(s) - self.normal(s) * self.spec.axis_depth
    }

    fn piers(&mut self) {
        let PierSpec::Concrete {
            height,
            width,
            depth,
            elements,
        } = self.spec.piers
        else {
            return;
        };
        let section = BeamSection::concrete_pier(width, depth);
        for i in 0..=self.spec.spans {
            let s = self.support_s(i);
            let top = self.axis_point(s) - self.normal(s) * self.spec.bearing_drop;
            let tangent = self.route.rotation(s).column(0).into_owned();
            let mut prev = None;
            for k in 0..=elements {
                let p = top - Vector3::z() * (height * (1.0 - k as f64 / elements as f64));
                let node = self.map.add_node(p, Matrix3::identity());
                match prev {
                    None => (0..6).for_each(|d| self.map.set_rule(node, d, DofRule::Fixed)),
                    Some(a) => {
                        let e = FrameElement::new(
                            &self.map,
                            Member::Pier { pier: i + 1 },
                            a,
                            node,
                            section,
                            tangent,
                        );
                        self.elements.push(e);
                    }
                }
                prev = Some(node);
            }
            self.pier_tops.push(prev.expect("a pier has nodes"));
        }
    }

    /// Local girder node positions of one span: uniform mesh, midspan and bracket points.
    fn girder_stations(&self) -> Vec<f64> {
        let l = self.spec.span_length;
        let n = self.spec.girder_elements;
        let mut x: Vec<f64> = (0..=n).map(|i| l * i as f64 / n as f64).collect();
        x.push(0.5 * l);
        if let RailSpec::Units(u) = &self.spec.rails {
            let pitch = u.unit_length / u.brackets as f64;
            let units = (l / u.unit_length).round() as usize;
            for k in 0..units {
                for j in 0..u.brackets {
                    x.push(k as f64 * u.unit_length + (j as f64 + 0.5) * pitch);
                }
            }
        }
        x.sort_by(f64::total_cmp);
        x.dedup_by(|a, b| (*a - *b).abs() < TOL_S);
        x
    }

    fn girders(&mut self) {
        let section = self.spec.girder.section();
        let stations = self.girder_stations();
        let continuous = self.spec.continuity == Continuity::Continuous;
        for span in 0..self.spec.spans {
            let s0 = self.support_s(span);
            let mut nodes: Vec<(f64, usize)> = Vec::with_capacity(stations.len());
            for (k, x) in stations.iter().enumerate() {
                let s = s0 + x;
                let shared = if continuous && k == 0 && span > 0 {
                    self.girder_nodes[span - 1].last().map(|p| p.1)
                } else {
                    None
                };
                let node = shared.unwrap_or_else(|| {
                    self.map
                        .add_node(self.axis_point(s), self.route.rotation(s))
                });
                nodes.push((s, node));
            }
            for w in nodes.windows(2) {
                let up = self.normal(0.5 * (w[0].0 + w[1].0));
                let e = FrameElement::new(
                    &self.map,
                    Member::Girder { span: span + 1 },
                    w[0].1,
                    w[1].1,
                    section,
                    up,
                );
                self.elements.push(e);
            }
            let mid = s0 + 0.5 * self.spec.span_length;
            let k = nodes.partition_point(|p| p.0 < mid - TOL_S);
            self.girder_mid.push(nodes[k].1);
            self.girder_nodes.push(nodes);
        }
    }

    /// Girder ends at each support line: (node, is the longitudinally fixed end).
    fn girder_ends(&self, support: usize) -> Vec<(usize, bool)> {
        let spans = self.spec.spans;
        let continuous = self.spec.continuity == Continuity::Continuous;
        let mut ends = Vec::new();
        if support > 0 {
            let node = self.girder_nodes[support - 1]
                .last()
                .expect("span has nodes")
                .1;
            ends.push((node, continuous && support == 0));
        }
        if support < spans && !(continuous && support > 0) {
            let node = self.girder_nodes[support][0].1;
            ends.push((node, !continuous || support == 0));
        }
        ends
    }

    fn supports(&mut self) {
        if !self.shell_ends.is_empty() {
            return self.shell_supports();
        }
        for i in 0..=self.spec.spans {
            let pier = self.pier_tops.get(i).copied();
            for (node, fixed) in self.girder_ends(i) {
                match self.spec.bearings {
                    BearingSpec::Rigid => self.rigid_bearing(node, fixed, pier),
                    BearingSpec::Elastic(b) => self.elastic_bearing(node, fixed, pier, &b),
                }
            }
        }
    }

    pub(crate) fn rigid_bearing(&mut self, node: usize, fixed: bool, pier: Option<usize>) {
        let rule = match pier {
            Some(master) => DofRule::Tied { master },
            None => DofRule::Fixed,
        };
        for d in [1, 2, 3] {
            self.map.set_rule(node, d, rule);
        }
        if fixed {
            self.map.set_rule(node, 0, rule);
        }
    }

    pub(crate) fn elastic_bearing(
        &mut self,
        node: usize,
        fixed: bool,
        pier: Option<usize>,
        b: &ElasticBearings,
    ) {
        let n = self.map.nodes[node];
        let (t, l, up) = (
            n.frame.column(0).into_owned(),
            n.frame.column(1).into_owned(),
            n.frame.column(2).into_owned(),
        );
        for sign in [1.0, -1.0] {
            let point = n.position - up * self.spec.bearing_drop + l * (0.5 * sign * b.spacing);
            let a = Attachment {
                node,
                offset: point - n.position,
            };
            let far = pier.map(|p| Attachment {
                node: p,
                offset: point - self.map.nodes[p].position,
            });
            let mut add = |direction: Vector3<f64>, k: f64, c: f64| {
                self.springs.push(SpringDamper {
                    a,
                    b: far,
                    direction,
                    k,
                    c,
                    rotational: false,
                })
            };
            add(up, b.kv, b.cv);
            add(l, b.kl, b.cl);
            if fixed {
                add(t, b.k_longitudinal, 0.0);
            }
        }
    }

    fn rails(&mut self, u: &RailUnits) {
        let units = (self.spec.span_length / u.unit_length).round() as usize;
        let per_unit = 2 * u.refinement * u.brackets;
        let h = u.unit_length / per_unit as f64;
        for span in 0..self.spec.spans {
            for side in [Side::Left, Side::Right] {
                for unit in 0..units {
                    let s_unit = self.support_s(span) + unit as f64 * u.unit_length;
                    let mut prev: Option<(f64, usize)> = None;
                    for i in 0..=per_unit {
                        let s = s_unit + i as f64 * h;
                        let node = self
                            .map
                            .add_node(self.route.rail(side, s), self.route.rotation(s));
                        if i % (2 * u.refinement) == u.refinement {
                            let girder = self.bracket_node(span, side, s);
                            self.map.tie_all(node, girder);
                            // Only the first bracket holds the unit longitudinally: rigid
                            // longitudinal ties at all four would make the rails act as a
                            // composite flange and stiffen the girder by ~20 %.
                            if i != u.refinement {
                                self.map.set_rule(node, 0, DofRule::Free);
                            }
                        }
                        if let Some((sp, a)) = prev {
                            let up = self.normal(0.5 * (sp + s));
                            let member = Member::Rail {
                                side,
                                span: span + 1,
                                unit: unit + 1,
                            };
                            let e = FrameElement::new(&self.map, member, a, node, u.section, up);
                            self.elements.push(e);
                            let idx = self.elements.len() - 1;
                            self.carrier_elements[side_index(side)].push((idx, sp, s));
                        }
                        prev = Some((s, node));
                    }
                }
            }
        }
    }

    /// The girder node a bracket at arc `s` of `side` is tied to.
    fn bracket_node(&self, span: usize, side: Side, s: f64) -> usize {
        match self.deck.get(span) {
            Some(deck) => deck.nearest(s, self.rail_lateral(side, s)),
            None => self.girder_node_at(span, s),
        }
    }

    /// Lateral position of the rail of `side` in the track frame at `s`, m.
    pub(crate) fn rail_lateral(&self, side: Side, s: f64) -> f64 {
        let lateral = self.route.rotation(s).column(1).into_owned();
        (self.route.rail(side, s) - self.route.centreline(s)).dot(&lateral)
    }

    fn girder_node_at(&self, span: usize, s: f64) -> usize {
        let nodes = &self.girder_nodes[span];
        let k = nodes.partition_point(|p| p.0 < s - TOL_S);
        nodes[k].1
    }

    fn girder_carriers(&mut self) {
        for (idx, e) in self.elements.iter().enumerate() {
            if let Member::Girder { .. } = e.member {
                let s0 = self.girder_s(e.nodes[0]);
                let s1 = self.girder_s(e.nodes[1]);
                for side in [Side::Left, Side::Right] {
                    self.carrier_elements[side_index(side)].push((idx, s0, s1));
                }
            }
        }
    }

    fn girder_s(&self, node: usize) -> f64 {
        self.girder_nodes
            .iter()
            .flat_map(|v| v.iter())
            .find(|p| p.1 == node)
            .map_or(0.0, |p| p.0)
    }

    fn carrier(&self, side: Side, idx: usize, s0: f64, s1: f64) -> Carrier {
        let e = &self.elements[idx];
        let sm = 0.5 * (s0 + s1);
        let r = self.route.rotation(sm);
        let (e2, e3) = (e.axes.column(1), e.axes.column(2));
        let (ly, nz) = (r.column(1), r.column(2));
        let mid = 0.5 * (self.map.nodes[e.nodes[0]].position + self.map.nodes[e.nodes[1]].position);
        let offset = self.route.rail(side, sm) - mid;
        let (ey, ez) = match self.spec.rails {
            RailSpec::None => (e2.dot(&offset), e3.dot(&offset)),
            RailSpec::Units(_) => (0.0, 0.0),
        };
        let all = local_dof_rows(&self.map, e);
        let rows: [Vec<(usize, f64)>; 10] = std::array::from_fn(|k| all[ROW_DOFS[k]].clone());
        let (row_start, entries) = Carrier::pack_rows(&rows);
        let folded = Carrier::fold_rows(&rows);
        let mut carrier = Carrier {
            s0,
            s1,
            element: idx,
            length: e.length,
            phi_y: e.section.phi_y(e.length),
            phi_z: e.section.phi_z(e.length),
            ey,
            ez,
            to_local: [[e2.dot(&ly), e2.dot(&nz)], [e3.dot(&ly), e3.dot(&nz)]],
            row_start,
            entries,
            weights: Box::default(),
        };
        carrier.weights = carrier.weight_polys(&folded);
        carrier
    }

    fn finish(self) -> Result<Viaduct, ViaductError> {
        let n = self.map.n_free();
        let kind = self.spec.mass;
        // Room for every entry up front (a shell element adds up to 24², a beam 12², a
        // spring 6² entries before the DOF map's expansion): the builders otherwise grow
        // by doubling, each copy a pass over millions of entries on the serial path.
        // Capacity beyond what is written costs no memory touched.
        let room = 576 * self.shells.len() + 144 * self.elements.len() + 36 * self.springs.len();
        let g = Vector3::new(0.0, 0.0, -GRAVITY);
        let (map, elements, shells, springs) =
            (&self.map, &self.elements, &self.shells, &self.springs);
        // K, M (with the weight) and the spring damping are assembled and sorted as
        // three independent tasks: this is the serial path before any span reduction
        // starts. Each builder takes its entries in the same order as in one pass.
        let stiffness = || {
            let mut kb = TripletBuilder::with_capacity(room);
            for e in elements {
                let ke = e.stiffness();
                kb.add_element(map, &e.dofs(), |a, b| ke[(a, b)]);
            }
            add_shell_stiffness(map, shells, &mut kb);
            for s in springs {
                let row = s.elongation_row(map);
                let dofs: Vec<(usize, usize)> = row.iter().map(|r| r.0).collect();
                kb.add_element(map, &dofs, |a, b| s.k * row[a].1 * row[b].1);
            }
            kb.build(n)
        };
        let mass = || {
            let mut mb = TripletBuilder::with_capacity(room);
            let mut weight = vec![0.0; n];
            for e in elements {
                let dofs = e.dofs();
                let me = e.mass(kind);
                mb.add_element(map, &dofs, |a, b| me[(a, b)]);
                for (k, f) in e.weight(kind, g).iter().enumerate() {
                    for &(i, w) in map.expansion(dofs[k].0, dofs[k].1) {
                        weight[i] += w * f;
                    }
                }
            }
            add_shell_mass(map, shells, &mut mb, &mut weight, g);
            (mb.build(n), weight)
        };
        let damping = || {
            let mut cb = TripletBuilder::default();
            for s in springs {
                let row = s.elongation_row(map);
                let dofs: Vec<(usize, usize)> = row.iter().map(|r| r.0).collect();
                cb.add_element(map, &dofs, |a, b| s.c * row[a].1 * row[b].1);
            }
            cb.build(n)
        };
        let (k, ((m, weight), c_springs)) = rayon::join(stiffness, || rayon::join(mass, damping));
        let (alpha, beta) = self.spec.damping.coefficients()?;
        let c = SymCsc::combine(&[(&m, alpha), (&k, beta), (&c_springs, 1.0)]);
        let rails = [Side::Left, Side::Right].map(|side| {
            RailLine::new(
                self.carrier_elements[side_index(side)]
                    .iter()
                    .map(|&(idx, s0, s1)| self.carrier(side, idx, s0, s1))
                    .collect(),
            )
        });
        Ok(Viaduct {
            spec: *self.spec,
            dofs: self.map,
            elements: self.elements,
            shells: self.shells,
            deck: self.deck,
            springs: self.springs,
            k,
            m,
            c,
            c_springs,
            alpha,
            beta,
            rails,
            girder_nodes: self.girder_nodes,
            girder_mid: self.girder_mid,
            pier_tops: self.pier_tops,
            weight,
        })
    }
}
