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
