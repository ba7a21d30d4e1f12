//! Which span owns each reduced DOF. A DOF touched by the elements (girder beams, shells,
//! rail units) of exactly one span, and by no pier element or bearing spring, belongs to
//! that span's substructure; every other DOF (piers, girder ends on bearings, nodes shared
//! by continuous spans) is an interface DOF and stays physical.

use super::super::frame_element::Member;
use super::super::shell::ShellPart;
use super::super::structure::Viaduct;

/// The DOF partition of a viaduct.
#[derive(Debug, Clone, PartialEq)]
pub struct Partition {
    /// Per reduced DOF: the owning span (0-based) or `None` for the interface.
    pub owner: Vec<Option<usize>>,
    /// Per span: its interior DOFs, sorted.
    pub spans: Vec<Vec<usize>>,
    /// Interface DOFs, sorted.
    pub interface: Vec<usize>,
    /// Per reduced DOF: its position in its span's list or in the interface list.
    pub local: Vec<usize>,
}

const SHARED: usize = usize::MAX;

impl Partition {
    pub fn of(v: &Viaduct) -> Self {
        let n = v.n_dofs();
        // usize::MAX - 1: untouched; SHARED: interface; else the span.
        let mut mark = vec![SHARED - 1; n];
        let mut touch = |i: usize, span: Option<usize>| {
            mark[i] = match (mark[i], span) {
                (_, None) => SHARED,
                (m, Some(s)) if m == SHARED - 1 || m == s => s,
                _ => SHARED,
            };
        };
        for e in &v.elements {
            let span = match e.member {
                Member::Girder { span } | Member::Rail { span, .. } => Some(span - 1),
                Member::Pier { .. } => None,
            };
            for (node, d) in e.dofs() {
                for &(i, _) in v.dofs.expansion(node, d) {
                    touch(i, span);
                }
            }
        }
        for e in &v.shells {
            let span = match e.part {
                ShellPart::TopSlab { span }
                | ShellPart::Web { span, .. }
                | ShellPart::BottomSlab { span } => Some(span - 1),
                ShellPart::Other => None,
            };
            for (node, d) in e.dofs() {
                for &(i, _) in v.dofs.expansion(node, d) {
                    touch(i, span);
                }
            }
        }
        for s in &v.springs {
            for ((node, d), _) in s.elongation_row(&v.dofs) {
                for &(i, _) in v.dofs.expansion(node, d) {
                    touch(i, None);
                }
            }
        }
        let spans_n = v.spec.spans;
        let mut spans = vec![Vec::new(); spans_n];
        let mut interface = Vec::new();
        let mut owner = vec![None; n];
        let mut local = vec![0; n];
        for (i, &m) in mark.iter().enumerate() {
            if m < spans_n {
                owner[i] = Some(m);
                local[i] = spans[m].len();
                spans[m].push(i);
            } else {
                local[i] = interface.len();
                interface.push(i);
            }
        }
        Self {
            owner,
            spans,
            interface,
            local,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::{Side, StraightAlignment};
    use crate::viaduct::ViaductSpec;

    #[test]
    fn piers_and_bearing_ends_are_interface_rails_belong_to_their_span() {
        let route = StraightAlignment {
            length: 3.0 * 24.768,
            gauge: 2.24,
        };
        let v = Viaduct::build(&ViaductSpec::sml(3), &route).unwrap();
        let p = Partition::of(&v);
        assert_eq!(p.spans.len(), 3);
        let total: usize = p.spans.iter().map(Vec::len).sum::<usize>() + p.interface.len();
        assert_eq!(total, v.n_dofs());
        // Every pier DOF is interface.
        for e in v
            .elements
            .iter()
            .filter(|e| matches!(e.member, Member::Pier { .. }))
        {
            for (node, d) in e.dofs() {
                for &(i, _) in v.dofs.expansion(node, d) {
                    assert_eq!(p.owner[i], None);
                }
            }
        }
        // Bearing springs touch interface DOFs only.
        for s in &v.springs {
            for ((node, d), _) in s.elongation_row(&v.dofs) {
                for &(i, _) in v.dofs.expansion(node, d) {
                    assert_eq!(p.owner[i], None);
                }
            }
        }
        // A rail point at midspan of span 2 loads span 2's DOFs only.
        let pt = v.locate(Side::Left, 1.5 * 24.768).unwrap();
        let c = &v.rails[0].carriers[pt.carrier];
        for k in 0..10 {
            for &(i, _) in c.row(k) {
                assert_eq!(p.owner[i], Some(1));
            }
        }
        // Identical spans have identical interior sizes.
        assert!(p.spans.iter().all(|s| s.len() == p.spans[0].len()));
    }
}
