//! Solves of the Newmark effective stiffness on windows along the viaduct.
//!
//! At coupled-run steps K_eff = K + (2/h) C + (4/h²) M is dominated by its mass term, so
//! its inverse is local: a load's response decays by about two orders of magnitude per
//! 3 m at h = 3e-4 s (waves travel about c·h/2 per decay length) and is at rounding level
//! some 15 m away. The solution on a stretch of viaduct therefore depends only on the
//! right-hand side within a margin around it, and the solve restricted to the stretch
//! plus that margin (DOFs beyond held at zero) equals the global solve there to rounding.
//! The margin is measured on the factored operator (probe loads at three places), not
//! assumed; when it leaves windows no smaller than the whole, nothing is windowed.
//!
//! Two uses, both on two threads: the full solve as two overlapping halves, and the
//! coupling corrections, whose loads lie under the train, on a window around the train.
//! Each window's arithmetic is fixed, so the result does not depend on the thread count.
//!
//! A correction's right-hand side is zero outside the stretch under the train, so its
//! solution is at rounding level a margin beyond either end: the pair of windows answers
//! for the train's stretch plus one margin each way, and each window of the pair needs a
//! margin only on its inner side (toward the other one). The outer edge already lies a
//! margin from every load, where the solution it truncates is itself rounding; a second
//! margin there would add a sixth of a 17-span correction's work for nothing.

use super::error::ViaductError;
use super::factor::Factor;
use super::probe_load::probe_load;
use super::sparse::SymCsc;
use crate::two_way;
use faer::sparse::{SparseColMat, Triplet};
use std::marker::PhantomData;
use std::sync::Arc;

/// A stretch `[lo, hi]` of the viaduct: its DOFs, the factor of K_eff restricted to them,
/// and which of them it answers for (the stretch it was cut for, without the margin).
#[derive(Debug)]
struct Window {
    key: (i64, i64, Margins),
    dofs: Vec<usize>,
    /// (local, global) index pairs of the DOFs this window answers for. With a block
    /// factor, "local" is the position in the factor's order and `gather` holds the
    /// global DOF of every position, so that a solve gathers and scatters once (the
    /// factor's own solve would permute a gathered copy in and out again).
    owned: Vec<(u32, u32)>,
    gather: Option<Vec<u32>>,
    factor: Factor,
}

/// The sides of a window that carry the margin beyond the stretch it answers for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Margins {
    /// Both sides: a half of the full solve.
    Both,
    /// Only above: the lower window of a correction pair.
    Above,
    /// Only below: the upper window of a correction pair.
    Below,
}

/// Windowed solver of one K_eff.
#[derive(Debug, Clone)]
pub struct WindowSolver {
    keff: Arc<SymCsc>,
    /// Arc length of every DOF (m).
    s: Vec<f64>,
    /// Distance beyond which a load's response is below rounding (m).
    pub margin: f64,
    range: (f64, f64),
    /// Split point of the full solve and its two halves.
    halves: [Arc<Window>; 2],
    /// Correction windows, most recently used first.
    recent: Vec<Arc<Window>>,
    /// Window bounds are snapped outward to this grid so that a moving train reuses them.
    grid: f64,
    /// Non-zeros of K_eff in the grid cells up to each cell (cumulative), to split a
    /// correction's stretch into halves of equal work.
    cells: Vec<usize>,
    work: [Vec<f64>; 2],
}

/// Response level, relative to the peak, that counts as rounding.
const ROUNDING: f64 = 1e-15;
/// Correction windows kept factored.
const KEEP: usize = 6;

impl WindowSolver {
    /// `None` when windows would not be smaller than the whole (short viaducts, long
    /// steps) or the DOFs have no positions.
    pub fn new(keff: SymCsc, s: Vec<f64>, global: &Factor) -> Result<Option<Self>, ViaductError> {
        let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let margin = measured_margin(&s, global, (lo, hi));
        let length = hi - lo;
        if !(margin.is_finite() && 4.0 * margin < length) {
            return Ok(None);
        }
        let keff = Arc::new(keff);
        let mid = balanced_split(&keff, &s);
        let grid = (0.5 * margin).max(1.0);
        let half = |a: f64, b: f64| build(&keff, &s, (a, b), margin, (0, 0, Margins::Both));
        let halves = [
            Arc::new(half(f64::NEG_INFINITY, mid)?),
            Arc::new(half(mid, f64::INFINITY)?),
        ];
        let cells = cumulative_cells(&keff, &s, lo, grid);
        Ok(Some(Self {
            keff,
            s,
            margin,
            range: (lo, hi),
            halves,
            recent: Vec::new(),
            grid,
            cells,
            work: [Vec::new(), Vec::new()],
        }))
    }

    /// x = K_eff⁻¹ b over the whole viaduct, two halves in parallel; each thread writes
    /// `f(i, x_i)` into the three `out` vectors for the DOFs its half answers for.
    pub fn solve_full(&mut self, b: &[f64], out: [&mut [f64]; 3], f: impl StateOf) {
        let [h0, h1] = &self.halves;
        let [w0, w1] = &mut self.work;
        let out = Outputs::new(out, self.s.len());
        two_way::both(
            || solve_into(h0, b, w0, &out, &f),
            || solve_into(h1, b, w1, &out, &f),
        );
    }

    /// x = K_eff⁻¹ b for a right-hand side that is zero outside `[a, b]` (the stretch under
    /// the train), written as `f(i, x_i)` into `out` for the DOFs of the window around it
    /// (x elsewhere is zero to rounding; `out` is left as it was there).
    pub fn solve_local(
        &mut self,
        (a, b_end): (f64, f64),
        b: &[f64],
        out: [&mut [f64]; 3],
        f: impl StateOf,
    ) -> Result<(), ViaductError> {
        let g = self.grid;
        let lo = ((a - self.margin - self.range.0) / g).floor() as i64;
        let hi = ((b_end + self.margin - self.range.0) / g).ceil() as i64;
        let mid = self.balanced_cell(lo, hi);
        let pair = [
            self.window((lo, mid, Margins::Above))?,
            self.window((mid, hi, Margins::Below))?,
        ];
        let [w0, w1] = &mut self.work;
        let out = Outputs::new(out, self.s.len());
        two_way::both(
            || solve_into(&pair[0], b, w0, &out, &f),
            || solve_into(&pair[1], b, w1, &out, &f),
        );
        Ok(())
    }

    /// The cell between `lo` and `hi` that halves the work of the stretch between them.
    fn balanced_cell(&self, lo: i64, hi: i64) -> i64 {
        let at = |k: i64| self.cells[k.clamp(0, self.cells.len() as i64 - 1) as usize];
        let half = (at(lo) + at(hi)) / 2;
        (lo + 1..hi)
            .find(|&k| at(k) >= half)
            .unwrap_or((lo + hi) / 2)
    }

    /// The window answering for grid cells `key`, factored on first use.
    fn window(&mut self, key: (i64, i64, Margins)) -> Result<Arc<Window>, ViaductError> {
        if let Some(i) = self.recent.iter().position(|w| w.key == key) {
            let w = self.recent.remove(i);
            self.recent.insert(0, w.clone());
            return Ok(w);
        }
        let at = |k: i64| self.range.0 + k as f64 * self.grid;
        let w = Arc::new(build(
            &self.keff,
            &self.s,
            (at(key.0), at(key.1)),
            self.margin,
            key,
        )?);
        self.recent.insert(0, w.clone());
        self.recent.truncate(KEEP);
        Ok(w)
    }
}

/// Factor K_eff on `[a − margin, b + margin]` (the margin only on the sides `key.2`
/// names), answering for `[a, b)`.
fn build(
    keff: &SymCsc,
    s: &[f64],
    (a, b): (f64, f64),
    margin: f64,
    key: (i64, i64, Margins),
) -> Result<Window, ViaductError> {
    let (below, above) = match key.2 {
        Margins::Both => (margin, margin),
        Margins::Above => (0.0, margin),
        Margins::Below => (margin, 0.0),
    };
    let dofs: Vec<usize> = (0..s.len())
        .filter(|&i| s[i] >= a - below && s[i] <= b + above)
        .collect();
    let mut local = vec![u32::MAX; s.len()];
    for (k, &i) in dofs.iter().enumerate() {
        local[i] = k as u32;
    }
    let mut trip = Vec::new();
    for (c, &i) in dofs.iter().enumerate() {
        for p in keff.col_ptr[i]..keff.col_ptr[i + 1] {
            let r = local[keff.rows[p]];
            if r != u32::MAX && r as usize >= c {
                trip.push(Triplet::new(r as usize, c, keff.vals[p]));
            }
        }
    }
    let n = dofs.len();
    let m = SparseColMat::try_new_from_triplets(n, n, &trip)
        .map_err(|_| ViaductError::InvalidStep("window matrix creation failed".into()))?;
    let factor = Factor::new(&m, "the effective stiffness of a viaduct window")?;
    let mut position: Vec<u32> = (0..n as u32).collect();
    let gather = factor.block_order().map(|perm| {
        for (p, &k) in perm.iter().enumerate() {
            position[k] = p as u32;
        }
        perm.iter().map(|&k| dofs[k] as u32).collect()
    });
    let owned = dofs
        .iter()
        .enumerate()
        .filter(|&(_, &i)| s[i] >= a && s[i] < b)
        .map(|(k, &i)| (position[k], i as u32))
        .collect();
    Ok(Window {
        key,
        dofs,
        owned,
        gather,
        factor,
    })
}

/// The arc length that halves the non-zeros of K_eff (a proxy for the factor's), so that
/// the two halves of the full solve take about as long.
fn balanced_split(keff: &SymCsc, s: &[f64]) -> f64 {
    let mut rows: Vec<(f64, usize)> = (0..s.len())
        .map(|i| (s[i], keff.col_ptr[i + 1] - keff.col_ptr[i]))
        .collect();
    rows.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: usize = rows.iter().map(|r| r.1).sum();
    let mut acc = 0;
    for (si, nnz) in rows {
        acc += nnz;
        if 2 * acc >= total {
            return si;
        }
    }
    0.0
}

/// Cumulative non-zeros of K_eff by grid cell from `lo`: entry k counts the rows of
/// cells below k.
fn cumulative_cells(keff: &SymCsc, s: &[f64], lo: f64, grid: f64) -> Vec<usize> {
    let cell = |x: f64| ((x - lo) / grid).floor().max(0.0) as usize;
    let n_cells = s.iter().map(|&x| cell(x)).max().unwrap_or(0) + 2;
    let mut per = vec![0usize; n_cells];
    for (i, &x) in s.iter().enumerate() {
        per[cell(x)] += keff.col_ptr[i + 1] - keff.col_ptr[i];
    }
    let mut acc = 0;
    let mut out = Vec::with_capacity(n_cells + 1);
    out.push(0);
    for p in per {
        acc += p;
        out.push(acc);
    }
    out
}

/// What the solves write per DOF from its solved value: (u, v, a) of the trial state.
pub trait StateOf: Fn(usize, f64) -> [f64; 3] + Sync {}
impl<F: Fn(usize, f64) -> [f64; 3] + Sync> StateOf for F {}

/// Three output vectors written by the two threads of a fork, each at the DOFs its window
/// answers for. Those sets are disjoint by construction (the halves split at one arc
/// length, a correction pair at one grid line), so no element is written twice and
/// nothing reads the vectors during the fork.
struct Outputs<'a> {
    ptr: [*mut f64; 3],
    len: usize,
    _borrow: PhantomData<&'a mut [f64]>,
}

// SAFETY: the two threads write disjoint elements (see the type's comment).
unsafe impl Sync for Outputs<'_> {}

impl<'a> Outputs<'a> {
    fn new(out: [&'a mut [f64]; 3], len: usize) -> Self {
        assert!(out.iter().all(|o| o.len() == len), "one entry per DOF");
        Self {
            ptr: out.map(|o| o.as_mut_ptr()),
            len,
            _borrow: PhantomData,
        }
    }

    fn write(&self, i: usize, vals: [f64; 3]) {
        assert!(i < self.len);
        for (p, v) in self.ptr.iter().zip(vals) {
            // SAFETY: in bounds (checked), and no other thread writes element i.
            unsafe { *p.add(i) = v };
        }
    }
}

/// Solve on window `w` and write its DOFs.
fn solve_into(w: &Window, b: &[f64], local: &mut Vec<f64>, out: &Outputs, f: &impl StateOf) {
    local.clear();
    if let Some(gather) = &w.gather {
        // The same arithmetic in the factor's order.
        local.extend(gather.iter().map(|&i| b[i as usize]));
        w.factor.solve_ordered_in_place(local);
    } else {
        local.extend(w.dofs.iter().map(|&i| b[i]));
        w.factor.solve_in_place(local);
    }
    for &(k, i) in &w.owned {
        out.write(i as usize, f(i as usize, local[k as usize]));
    }
}

/// The distance (m) beyond which the response to loads on a 2 m stretch is below
/// [`ROUNDING`] of its peak, over probes at a third, half and two thirds of the length,
/// plus 2 m.
fn measured_margin(s: &[f64], global: &Factor, (lo, hi): (f64, f64)) -> f64 {
    let mut margin: f64 = 0.0;
    for frac in [1.0 / 3.0, 0.5, 2.0 / 3.0] {
        let s0 = lo + frac * (hi - lo);
        let mut x: Vec<f64> = s
            .iter()
            .enumerate()
            .map(|(i, &si)| {
                if (si - s0).abs() <= 1.0 {
                    probe_load(i)
                } else {
                    0.0
                }
            })
            .collect();
        global.solve_in_place(&mut x);
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let reach = s
            .iter()
            .zip(&x)
            .filter(|(_, v)| v.abs() > ROUNDING * peak)
            .map(|(&si, _)| ((si - s0).abs() - 1.0).max(0.0))
            .fold(0.0f64, f64::max);
        margin = margin.max(reach);
    }
    margin + 2.0
}
