//! A sparse linear form over the global DOF vector: `value = Σ coeff · u[index]`.

/// Sparse row (global DOF index, coefficient), kept sorted by index with no duplicates.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SparseRow {
    pub entries: Vec<(usize, f64)>,
}

impl SparseRow {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn unit(index: usize) -> Self {
        Self {
            entries: vec![(index, 1.0)],
        }
    }

    /// self += factor · other, merging indices.
    pub fn add_scaled(&mut self, other: &SparseRow, factor: f64) {
        if factor == 0.0 {
            return;
        }
        for &(i, c) in &other.entries {
            match self.entries.binary_search_by_key(&i, |e| e.0) {
                Ok(k) => self.entries[k].1 += factor * c,
                Err(k) => self.entries.insert(k, (i, factor * c)),
            }
        }
    }

    /// Drop exact zeros left by cancellation.
    pub fn prune(&mut self) {
        self.entries.retain(|e| e.1 != 0.0);
    }

    pub fn dot(&self, u: &[f64]) -> f64 {
        self.entries.iter().map(|&(i, c)| c * u[i]).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
