//! The top-slab nodes of one shell span, for deck probes and bracket ties.

use serde::{Deserialize, Serialize};

/// Top-slab nodes of a span on a (station × lateral line) grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeckGrid {
    /// Arc length of each station, m (sorted).
    pub stations: Vec<f64>,
    /// Lateral position of each top-slab line in the track frame, m (sorted, left positive).
    pub lateral: Vec<f64>,
    /// Node ids, station-major: `nodes[i * lateral.len() + j]`.
    pub nodes: Vec<usize>,
}

impl DeckGrid {
    /// The node at station `i`, line `j`.
    pub fn node(&self, i: usize, j: usize) -> usize {
        self.nodes[i * self.lateral.len() + j]
    }

    /// The top-slab node nearest to arc `s` and lateral position `eta`.
    pub fn nearest(&self, s: f64, eta: f64) -> usize {
        self.node(nearest(&self.stations, s), nearest(&self.lateral, eta))
    }
}

fn nearest(sorted: &[f64], x: f64) -> usize {
    let k = sorted.partition_point(|v| *v < x);
    match (k.checked_sub(1), sorted.get(k)) {
        (Some(a), Some(b)) if (x - sorted[a]).abs() <= (b - x).abs() => a,
        (Some(a), None) => a,
        _ => k.min(sorted.len().saturating_sub(1)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_picks_the_closest_line() {
        let g = DeckGrid {
            stations: vec![0.0, 1.0, 2.0],
            lateral: vec![-1.0, 0.0, 1.0],
            nodes: (0..9).collect(),
        };
        assert_eq!(g.nearest(1.4, 0.6), 5);
        assert_eq!(g.nearest(-3.0, -9.0), 0);
        assert_eq!(g.nearest(9.0, 9.0), 8);
    }
}
