//! Where each reduced unknown sits along the viaduct: the arc length of its node,
//! found by projecting the node (girder, rail, bracket, pier) onto the girder axis.
//! The windowed solves ([`super::window_solver`]) cut the structure by this coordinate.

use super::structure::Viaduct;

/// Arc length (m) of every reduced DOF; `None` when the viaduct has no girder axis nodes.
pub fn dof_arc_lengths(v: &Viaduct) -> Option<Vec<f64>> {
    let axis: Vec<(f64, usize)> = v.girder_nodes.iter().flatten().copied().collect();
    if axis.len() < 2 {
        return None;
    }
    let nodes = &v.dofs.nodes;
    let mut s = vec![f64::NAN; v.n_dofs()];
    for (id, node) in nodes.iter().enumerate() {
        let p = node.position;
        // Nearest axis node in plan, then along its tangent (curves here have R ≫ the
        // node spacing, so this is exact to millimetres).
        let (sa, na) = axis
            .iter()
            .min_by(|a, b| {
                let da = (nodes[a.1].position - p).xy().norm_squared();
                let db = (nodes[b.1].position - p).xy().norm_squared();
                da.total_cmp(&db)
            })
            .copied()?;
        let tangent = nodes[na].frame.column(0).xy();
        let s_node = sa + (p - nodes[na].position).xy().dot(&tangent);
        for d in 0..6 {
            for &(i, _) in v.dofs.expansion(id, d) {
                if s[i].is_nan() {
                    s[i] = s_node;
                }
            }
        }
    }
    s.iter().all(|x| x.is_finite()).then_some(s)
}
