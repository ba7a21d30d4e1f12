//! A sparse LLᵀ factor of a symmetric positive definite matrix, built for many solves.
//!
//! faer orders (AMD) and factors. When it picks the simplicial form — a little-filled
//! factor, as for a beam viaduct, whose solves are bound by reading one row index per
//! entry — the columns are regrouped here into supernodes (runs of columns sharing one
//! row pattern below a dense triangle) stored as dense blocks: a solve then reads one
//! index per block row and runs short dense dot products. That halves the solve time of
//! the coupled steppers, which solve once or twice per coupling iteration. A densely
//! filled factor (a shell deck) keeps faer's own supernodal solve.
//!
//! The symbolic analysis (AMD ordering, elimination tree, the pattern of L) depends only
//! on the sparsity pattern, and K + c_d C + c_m M has one pattern for every step size,
//! every scheme and every sweep point on the same viaduct (and the windows of a moving
//! train repeat theirs): it is kept, shared process-wide ([`symbolic_for`]), and a new
//! matrix of a known pattern only redoes the numeric factorisation.

use super::error::ViaductError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::SparseColMat;
use faer::{Conj, MatMut, Par, Side};
use std::cell::RefCell;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex};

/// The LLᵀ factor of P A Pᵀ (P the fill-reducing permutation).
#[derive(Debug, Clone)]
pub struct Factor {
    n: usize,
    form: Form,
}

#[derive(Debug, Clone)]
enum Form {
    /// faer's supernodal factor and its solve.
    Faer {
        symbolic: Arc<SymbolicCholesky<usize>>,
        values: Vec<f64>,
    },
    /// The simplicial factor regrouped into dense blocks.
    Blocks(Blocks),
}

/// One supernode: columns `col..col + k` of L, the inverse of its dense lower k×k
/// triangle (column-major, stored square: the solves multiply instead of running a chain
/// of divisions, each a dependency of the next) and `r` rows below it sharing the pattern
/// `rows[row_start..]` (row-major r×k, so each row is one contiguous dot product).
#[derive(Debug, Clone, Copy)]
struct Node {
    col: usize,
    k: usize,
    row_start: usize,
    r: usize,
    val_start: usize,
}

#[derive(Debug, Clone)]
struct Blocks {
    /// Position i of the permuted system is original index `perm[i]`.
    perm: Vec<usize>,
    nodes: Vec<Node>,
    rows: Vec<u32>,
    vals: Vec<f64>,
}

thread_local! {
    /// The permuted right-hand side of a block solve (one per thread: no allocation per
    /// solve, and `Factor` stays shareable).
    static WORK: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// A sparsity pattern (column pointers, row indices) with its symbolic analysis.
struct Analysed {
    hash: u64,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: Arc<SymbolicCholesky<usize>>,
}

/// Patterns analysed so far, most recently used first.
static ANALYSED: Mutex<Vec<Analysed>> = Mutex::new(Vec::new());
/// Patterns kept (a few viaducts' K_eff, K, M and their windows), and their row indices
/// at most (64 MB: a fine shell viaduct's K_eff alone has a few million).
const KEEP_PATTERNS: usize = 48;
const KEEP_ENTRIES: usize = 8 << 20;

/// The symbolic analysis of `a`'s pattern: from [`ANALYSED`] when the pattern was seen
/// before (compared entry by entry, not only by hash), else computed and kept. The
/// analysis is a function of the pattern alone, so reusing it changes no number.
fn symbolic_for(
    a: &SparseColMat<usize, f64>,
) -> Result<Arc<SymbolicCholesky<usize>>, ViaductError> {
    let analyse = || {
        factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map(Arc::new)
        .map_err(|_| ViaductError::InvalidStep("symbolic Cholesky analysis failed".into()))
    };
    let (col_ptr, row_idx) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    if a.symbolic().col_nnz().is_some() || row_idx.len() > KEEP_ENTRIES {
        return analyse();
    }
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (a.nrows(), col_ptr, row_idx).hash(&mut h);
    let hash = h.finish();
    let same = |e: &Analysed| e.hash == hash && e.col_ptr == col_ptr && e.row_idx == row_idx;
    {
        let mut kept = ANALYSED.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(i) = kept.iter().position(same) {
            let e = kept.remove(i);
            let symbolic = e.symbolic.clone();
            kept.insert(0, e);
            return Ok(symbolic);
        }
    }
    let symbolic = analyse()?;
    let mut kept = ANALYSED.lock().unwrap_or_else(|p| p.into_inner());
    // Another thread (a parallel sweep point) may have kept the same pattern meanwhile.
    if let Some(e) = kept.iter().find(|e| same(e)) {
        return Ok(e.symbolic.clone());
    }
    kept.insert(
        0,
        Analysed {
            hash,
            col_ptr: col_ptr.to_vec(),
            row_idx: row_idx.to_vec(),
            symbolic: symbolic.clone(),
        },
    );
    let mut entries = 0;
    let keep = kept
        .iter()
        .take(KEEP_PATTERNS)
        .take_while(|e| {
            entries += e.row_idx.len();
            entries <= KEEP_ENTRIES
        })
        .count();
    kept.truncate(keep);
    Ok(symbolic)
}

impl Factor {
    /// Factor `a` (lower triangle given). `what` names the matrix in the error.
    pub fn new(a: &SparseColMat<usize, f64>, what: &'static str) -> Result<Self, ViaductError> {
        let n = a.nrows();
        let not_pd = || ViaductError::NotPositiveDefinite { what };
        let symbolic = symbolic_for(a)?;
        let mut values = vec![0.0; symbolic.len_val()];
        let par = faer::get_global_parallelism();
        let mut buf =
            MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|_| not_pd())?;
        let form = match symbolic.raw() {
            SymbolicCholeskyRaw::Simplicial(s) if n < u32::MAX as usize => {
                let perm = symbolic
                    .perm()
                    .map_or_else(|| (0..n).collect(), |p| p.arrays().0.to_vec());
                Form::Blocks(Blocks::new(perm, s.col_ptr(), s.row_idx(), &values))
            }
            _ => Form::Faer { symbolic, values },
        };
        Ok(Self { n, form })
    }

    /// The fill-reducing order of a block factor: position i of its solves is original
    /// index `perm[i]` (`None` for faer's own form).
    pub(crate) fn block_order(&self) -> Option<&[usize]> {
        match &self.form {
            Form::Blocks(f) => Some(&f.perm),
            Form::Faer { .. } => None,
        }
    }

    /// Solve in place on a right-hand side already in [`Factor::block_order`] (a caller
    /// that gathers its right-hand side anyway permutes it on the way: one pass less
    /// each way). Only for a block factor.
    pub(crate) fn solve_ordered_in_place(&self, x: &mut [f64]) {
        match &self.form {
            Form::Blocks(f) => {
                f.forward(x);
                f.backward(x);
            }
            Form::Faer { .. } => unreachable!("only block factors have an order to solve in"),
        }
    }

    /// Solve A x = b in place (b → x).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        self.solve_many_in_place(b, 1);
    }

    /// Solve for `k` right-hand sides stored column-major in `b`.
    pub fn solve_many_in_place(&self, b: &mut [f64], k: usize) {
        match &self.form {
            Form::Blocks(f) => b.chunks_exact_mut(self.n).take(k).for_each(|x| f.solve(x)),
            Form::Faer { symbolic, values } => {
                let f = LltRef::new(symbolic, values);
                let mut buf = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(k, Par::Seq));
                f.solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(b, self.n, k),
                    Par::Seq,
                    MemStack::new(&mut buf),
                );
            }
        }
    }
}

impl Blocks {
    /// Regroup a simplicial factor (CSC, diagonal first in each column).
    fn new(perm: Vec<usize>, col_ptr: &[usize], row_idx: &[usize], values: &[f64]) -> Self {
        let n = perm.len();
        let column = |j: usize| {
            let mut c: Vec<(usize, f64)> = (col_ptr[j]..col_ptr[j + 1])
                .map(|p| (row_idx[p], values[p]))
                .collect();
            if !c.is_sorted_by_key(|e| e.0) {
                c.sort_unstable_by_key(|e| e.0);
            }
            c
        };
        let mut f = Blocks {
            perm,
            nodes: Vec::new(),
            rows: Vec::new(),
            vals: Vec::new(),
        };
        let mut j = 0;
        while j < n {
            let mut cols = vec![column(j)];
            // Column j+1 joins while it is the previous column's pattern minus its top.
            while j + cols.len() < n {
                let last = &cols[cols.len() - 1];
                let next = column(j + cols.len());
                let same = last.len() == next.len() + 1
                    && last[1..].iter().zip(&next).all(|(a, b)| a.0 == b.0);
                if !same {
                    break;
                }
                cols.push(next);
            }
            f.push_node(j, &cols);
            j += cols.len();
        }
        f.check();
        f
    }

    /// What the unchecked kernels rely on: the nodes tile the columns in order, their
    /// values and row indices are in range, and every row below a node lies below its
    /// columns (so the node's own entries and the rows it updates never alias).
    fn check(&self) {
        let n = self.perm.len();
        let mut next = 0;
        for nd in &self.nodes {
            assert!(
                nd.col == next
                    && nd.val_start + nd.k * nd.k + nd.r * nd.k <= self.vals.len()
                    && nd.row_start + nd.r <= self.rows.len()
                    && self.rows[nd.row_start..nd.row_start + nd.r]
                        .iter()
                        .all(|&r| (r as usize) >= nd.col + nd.k && (r as usize) < n),
                "a well-formed block factor"
            );
            next += nd.k;
        }
        assert_eq!(next, n, "the nodes cover every column");
    }

    /// Store columns `col..col + cols.len()` as one node.
    fn push_node(&mut self, col: usize, cols: &[Vec<(usize, f64)>]) {
        let k = cols.len();
        let below = &cols[k - 1][1..];
        let node = Node {
            col,
            k,
            row_start: self.rows.len(),
            r: below.len(),
            val_start: self.vals.len(),
        };
        self.rows.extend(below.iter().map(|e| e.0 as u32));
        // Dense triangle, column-major (entries above the diagonal stay zero).
        let mut tri = vec![0.0; k * k];
        for (c, column) in cols.iter().enumerate() {
            for (i, e) in column[..k - c].iter().enumerate() {
                tri[c * k + c + i] = e.1;
            }
        }
        self.vals.extend(invert_lower(&tri, k));
        // Rows below, row-major.
        let start = self.vals.len();
        self.vals.resize(start + below.len() * k, 0.0);
        for (c, column) in cols.iter().enumerate() {
            for (i, e) in column[k - c..].iter().enumerate() {
                self.vals[start + i * k + c] = e.1;
            }
        }
        self.nodes.push(node);
    }

    fn solve(&self, b: &mut [f64]) {
        WORK.with_borrow_mut(|x| {
            x.clear();
            x.extend(self.perm.iter().map(|&i| b[i]));
            self.forward(x);
            self.backward(x);
            for (&i, &v) in self.perm.iter().zip(x.iter()) {
                b[i] = v;
            }
        });
    }

    /// L y = b in place.
    fn forward(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.perm.len(), "one entry per column");
        for nd in &self.nodes {
            match nd.k {
                // SAFETY: x has one entry per column (checked) and the nodes passed
                // `check` at construction.
                1 => unsafe { self.forward_1(nd, x) },
                2 => unsafe { self.forward_2(nd, x) },
                3 => self.forward_node_small::<3>(nd, x),
                6 => self.forward_node::<6>(nd, x),
                12 => self.forward_node::<12>(nd, x),
                _ => self.forward_node_any(nd, x),
            }
        }
    }

    /// Lᵀ x = y in place.
    fn backward(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.perm.len(), "one entry per column");
        for nd in self.nodes.iter().rev() {
            match nd.k {
                // SAFETY: as in `forward`.
                1 => unsafe { self.backward_1(nd, x) },
                2 => unsafe { self.backward_2(nd, x) },
                3 => self.backward_node_small::<3>(nd, x),
                6 => self.backward_node::<6>(nd, x),
                12 => self.backward_node::<12>(nd, x),
                _ => self.backward_node_any(nd, x),
            }
        }
    }

    // The one- and two-column nodes (nearly all of a beam factor's: AMD leaves the
    // columns of a frame node with different patterns) without bounds checks, slices or
    // dispatch: with two to five rows below a node, those cost several times the
    // arithmetic. The operations and their order are those of
    // [`Self::forward_node_small`] and [`Self::backward_node_small`] (whose sums start at
    // −0.0, which leaves the first term unchanged): the same values bit for bit.

    /// The node's values, its rows below and x, as raw pointers.
    ///
    /// # Safety
    /// `nd` is a node of `self`, which passed [`Self::check`].
    #[inline(always)]
    unsafe fn raw(&self, nd: &Node, x: &mut [f64]) -> (*const f64, *const u32, *mut f64) {
        unsafe {
            (
                self.vals.as_ptr().add(nd.val_start),
                self.rows.as_ptr().add(nd.row_start),
                x.as_mut_ptr(),
            )
        }
    }

    /// # Safety
    /// `nd` is a node of `self`, which passed [`Self::check`], and `x.len()` is the
    /// factor's size.
    #[inline(always)]
    unsafe fn forward_1(&self, nd: &Node, x: &mut [f64]) {
        unsafe {
            let (v, rows, xp) = self.raw(nd, x);
            let y = *v * *xp.add(nd.col);
            *xp.add(nd.col) = y;
            for i in 0..nd.r {
                *xp.add(*rows.add(i) as usize) -= *v.add(1 + i) * y;
            }
        }
    }

    /// # Safety
    /// As for [`Self::forward_1`].
    #[inline(always)]
    unsafe fn forward_2(&self, nd: &Node, x: &mut [f64]) {
        unsafe {
            let (v, rows, xp) = self.raw(nd, x);
            let (b0, b1) = (*xp.add(nd.col), *xp.add(nd.col + 1));
            // The inverse triangle column-major: [t00, t10, 0, t11].
            let y1 = *v.add(1) * b0 + *v.add(3) * b1;
            let y0 = *v * b0;
            *xp.add(nd.col) = y0;
            *xp.add(nd.col + 1) = y1;
            let l = v.add(4);
            for i in 0..nd.r {
                let d = *l.add(2 * i) * y0 + *l.add(2 * i + 1) * y1;
                *xp.add(*rows.add(i) as usize) -= d;
            }
        }
    }

    /// # Safety
    /// As for [`Self::forward_1`].
    #[inline(always)]
    unsafe fn backward_1(&self, nd: &Node, x: &mut [f64]) {
        unsafe {
            let (v, rows, xp) = self.raw(nd, x);
            let mut a = *xp.add(nd.col);
            for i in 0..nd.r {
                a -= *v.add(1 + i) * *xp.add(*rows.add(i) as usize);
            }
            *xp.add(nd.col) = *v * a;
        }
    }

    /// # Safety
    /// As for [`Self::forward_1`].
    #[inline(always)]
    unsafe fn backward_2(&self, nd: &Node, x: &mut [f64]) {
        unsafe {
            let (v, rows, xp) = self.raw(nd, x);
            let (mut a0, mut a1) = (*xp.add(nd.col), *xp.add(nd.col + 1));
            let l = v.add(4);
            for i in 0..nd.r {
                let t = *xp.add(*rows.add(i) as usize);
                a0 -= *l.add(2 * i) * t;
                a1 -= *l.add(2 * i + 1) * t;
            }
            *xp.add(nd.col) = *v * a0 + *v.add(1) * a1;
            *xp.add(nd.col + 1) = *v.add(3) * a1;
        }
    }

    /// The node's inverse triangle, its rows below (row-major) and their indices.
    fn parts(&self, nd: &Node) -> (&[f64], &[f64], &[u32]) {
        let kk = nd.k * nd.k;
        let v = &self.vals[nd.val_start..nd.val_start + kk + nd.r * nd.k];
        let rows = &self.rows[nd.row_start..nd.row_start + nd.r];
        (&v[..kk], &v[kk..], rows)
    }

    /// Forward step of one node of fixed width (the common 6-DOF node: unrolled).
    fn forward_node<const K: usize>(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let (head, tail) = x.split_at_mut(nd.col + K);
        let xs: &mut [f64; K] = (&mut head[nd.col..]).try_into().unwrap();
        let mut y = [0.0; K];
        for (c, col) in inv.chunks_exact(K).enumerate() {
            for i in c..K {
                y[i] += col[i] * xs[c];
            }
        }
        *xs = y;
        let base = nd.col + K;
        for (row, l) in rows.iter().zip(below.chunks_exact(K)) {
            tail[*row as usize - base] -= dot::<K>(l.try_into().unwrap(), xs);
        }
    }

    fn backward_node<const K: usize>(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let (head, tail) = x.split_at_mut(nd.col + K);
        let xs: &mut [f64; K] = (&mut head[nd.col..]).try_into().unwrap();
        let base = nd.col + K;
        let mut acc = [0.0; K];
        for (row, l) in rows.iter().zip(below.chunks_exact(K)) {
            let l: &[f64; K] = l.try_into().unwrap();
            let t = tail[*row as usize - base];
            for c in 0..K {
                acc[c] += l[c] * t;
            }
        }
        for c in 0..K {
            acc[c] = xs[c] - acc[c];
        }
        for (c, col) in inv.chunks_exact(K).enumerate() {
            xs[c] = dot::<K>(col.try_into().unwrap(), &acc);
        }
    }

    /// [`Self::forward_node_any`] for a narrow node of fixed width, in the same order of
    /// operations (so the same rounding): an AMD-ordered beam factor is mostly nodes of
    /// one or two columns, where the general loops cost more in set-up than in arithmetic.
    #[inline(always)]
    fn forward_node_small<const K: usize>(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let inv = &inv[..K * K];
        let (head, tail) = x.split_at_mut(nd.col + K);
        let xs: &mut [f64; K] = (&mut head[nd.col..]).try_into().unwrap();
        // Locals, not `xs`: the compiler cannot tell `tail` from `head` apart, so it
        // would reload `xs` after every store to `tail`.
        let b = *xs;
        let mut y = [0.0; K];
        for i in (0..K).rev() {
            let mut s = -0.0; // where `Iterator::sum` starts
            for c in 0..=i {
                s += inv[c * K + i] * b[c];
            }
            y[i] = s;
        }
        *xs = y;
        let base = nd.col + K;
        for (row, l) in rows.iter().zip(below.chunks_exact(K)) {
            let l: &[f64; K] = l.try_into().unwrap();
            let mut d = -0.0; // where `Iterator::sum` starts
            for c in 0..K {
                d += l[c] * y[c];
            }
            tail[*row as usize - base] -= d;
        }
    }

    /// [`Self::backward_node_any`] for a narrow node of fixed width, in the same order.
    #[inline(always)]
    fn backward_node_small<const K: usize>(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let inv = &inv[..K * K];
        let (head, tail) = x.split_at_mut(nd.col + K);
        let xs: &mut [f64; K] = (&mut head[nd.col..]).try_into().unwrap();
        let base = nd.col + K;
        // Updated in registers (in `xs`, each row would store and reload them).
        let mut a = *xs;
        for (row, l) in rows.iter().zip(below.chunks_exact(K)) {
            let l: &[f64; K] = l.try_into().unwrap();
            let t = tail[*row as usize - base];
            for c in 0..K {
                a[c] -= l[c] * t;
            }
        }
        for c in 0..K {
            let mut s = -0.0; // where `Iterator::sum` starts
            for i in c..K {
                s += inv[c * K + i] * a[i];
            }
            xs[c] = s;
        }
    }

    fn forward_node_any(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let k = nd.k;
        let (head, tail) = x.split_at_mut(nd.col + k);
        let xs = &mut head[nd.col..];
        // y = T⁻¹ xs in place, last row first (row i reads only xs[..=i]).
        for i in (0..k).rev() {
            xs[i] = (0..=i).map(|c| inv[c * k + i] * xs[c]).sum();
        }
        let base = nd.col + k;
        for (row, l) in rows.iter().zip(below.chunks_exact(k)) {
            let d: f64 = l.iter().zip(xs.iter()).map(|(a, b)| a * b).sum();
            tail[*row as usize - base] -= d;
        }
    }

    fn backward_node_any(&self, nd: &Node, x: &mut [f64]) {
        let (inv, below, rows) = self.parts(nd);
        let k = nd.k;
        let (head, tail) = x.split_at_mut(nd.col + k);
        let xs = &mut head[nd.col..];
        let base = nd.col + k;
        for (row, l) in rows.iter().zip(below.chunks_exact(k)) {
            let t = tail[*row as usize - base];
            xs.iter_mut().zip(l).for_each(|(x, a)| *x -= a * t);
        }
        // x = T⁻ᵀ xs in place, first row first (row c reads only xs[c..]).
        for c in 0..k {
            let col = &inv[c * k..(c + 1) * k];
            xs[c] = (c..k).map(|i| col[i] * xs[i]).sum();
        }
    }
}

/// a·b with two accumulators (half the dependency chain of one).
#[inline(always)]
fn dot<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    let mut s = [0.0; 2];
    for c in 0..K {
        s[c % 2] += a[c] * b[c];
    }
    s[0] + s[1]
}

/// The inverse of a lower triangular k×k matrix (column-major, stored square).
fn invert_lower(tri: &[f64], k: usize) -> Vec<f64> {
    let mut inv = vec![0.0; k * k];
    for c in 0..k {
        // Column c of T⁻¹: T y = e_c by forward substitution.
        let y = &mut inv[c * k..(c + 1) * k];
        y[c] = 1.0;
        for j in c..k {
            let t = y[j] / tri[j * k + j];
            y[j] = t;
            for i in j + 1..k {
                y[i] -= tri[j * k + i] * t;
            }
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    /// A banded SPD test matrix with some long-range couplings (so AMD has work to do).
    fn spd(n: usize) -> (SparseColMat<usize, f64>, Vec<Vec<f64>>) {
        let mut dense = vec![vec![0.0; n]; n];
        for i in 0..n {
            dense[i][i] = 10.0 + (i % 7) as f64;
            for d in [1usize, 2, 5, 17] {
                if i + d < n {
                    let v = -1.0 + 0.1 * ((i * d) % 5) as f64;
                    dense[i][i + d] = v;
                    dense[i + d][i] = v;
                }
            }
        }
        let trip: Vec<_> = (0..n)
            .flat_map(|c| (c..n).map(move |r| (r, c)))
            .filter(|&(r, c)| dense[r][c] != 0.0)
            .map(|(r, c)| Triplet::new(r, c, dense[r][c]))
            .collect();
        (
            SparseColMat::try_new_from_triplets(n, n, &trip).unwrap(),
            dense,
        )
    }

    #[test]
    fn block_solve_inverts_the_matrix_to_rounding() {
        let n = 300;
        let (a, dense) = spd(n);
        let f = Factor::new(&a, "test").unwrap();
        assert!(matches!(f.form, Form::Blocks(_)));
        let b: Vec<f64> = (0..2 * n)
            .map(crate::viaduct::probe_load::probe_load)
            .collect();
        let mut x = b.clone();
        f.solve_many_in_place(&mut x, 2);
        for c in 0..2 {
            let (x, b) = (&x[c * n..(c + 1) * n], &b[c * n..(c + 1) * n]);
            let r = (0..n)
                .map(|i| (0..n).map(|j| dense[i][j] * x[j]).sum::<f64>() - b[i])
                .fold(0.0f64, |m, v| m.max(v.abs()));
            assert!(r < 1e-12, "column {c}: residual {r:e}");
        }
    }

    /// A second matrix of the same pattern (other values) takes the kept analysis and
    /// still solves to rounding; another pattern gets its own.
    #[test]
    fn a_known_pattern_reuses_its_symbolic_analysis() {
        let n = 240;
        let (a, dense) = spd(n);
        let first = symbolic_for(&a).unwrap();
        let trip: Vec<_> = (0..n)
            .flat_map(|c| (c..n).map(move |r| (r, c)))
            .filter(|&(r, c)| dense[r][c] != 0.0)
            .map(|(r, c)| Triplet::new(r, c, 2.0 * dense[r][c] + if r == c { 1.0 } else { 0.0 }))
            .collect();
        let b = SparseColMat::try_new_from_triplets(n, n, &trip).unwrap();
        assert!(Arc::ptr_eq(&first, &symbolic_for(&b).unwrap()));
        assert!(!Arc::ptr_eq(&first, &symbolic_for(&spd(n + 1).0).unwrap()));
        let f = Factor::new(&b, "test").unwrap();
        let rhs: Vec<f64> = (0..n).map(crate::viaduct::probe_load::probe_load).collect();
        let mut x = rhs.clone();
        f.solve_in_place(&mut x);
        let r = (0..n)
            .map(|i| {
                let bx: f64 = (0..n)
                    .map(|j| (2.0 * dense[i][j] + if i == j { 1.0 } else { 0.0 }) * x[j])
                    .sum();
                (bx - rhs[i]).abs()
            })
            .fold(0.0f64, f64::max);
        assert!(r < 1e-12, "residual {r:e}");
    }

    /// The narrow-node kernels give the general loops' results bit for bit (they run the
    /// same operations in the same order), node by node, forward and backward.
    #[test]
    fn narrow_node_kernels_match_the_general_loops_bitwise() {
        // The general loops, the fixed-width ones and the unchecked ones the solves run
        // (widths 1 and 2) give the same bits.
        let n = 400;
        let (a, _) = spd(n);
        let Form::Blocks(f) = Factor::new(&a, "test").unwrap().form else {
            panic!("expected the block form");
        };
        let x0: Vec<f64> = (0..n).map(crate::viaduct::probe_load::probe_load).collect();
        let mut seen = [0usize; 4];
        for nd in f.nodes.iter().filter(|nd| nd.k <= 3) {
            seen[nd.k] += 1;
            let (mut p, mut q) = (x0.clone(), x0.clone());
            match nd.k {
                1 => f.forward_node_small::<1>(nd, &mut p),
                2 => f.forward_node_small::<2>(nd, &mut p),
                _ => f.forward_node_small::<3>(nd, &mut p),
            }
            f.forward_node_any(nd, &mut q);
            assert!(p.iter().zip(&q).all(|(u, v)| u.to_bits() == v.to_bits()));
            // The unchecked one- and two-column kernels the solves run.
            let mut r = x0.clone();
            match nd.k {
                // SAFETY: `nd` is a node of `f` (checked at construction), r has n entries.
                1 => unsafe { f.forward_1(nd, &mut r) },
                2 => unsafe { f.forward_2(nd, &mut r) },
                _ => f.forward_node_small::<3>(nd, &mut r),
            }
            assert!(r.iter().zip(&q).all(|(u, v)| u.to_bits() == v.to_bits()));
            match nd.k {
                1 => f.backward_node_small::<1>(nd, &mut p),
                2 => f.backward_node_small::<2>(nd, &mut p),
                _ => f.backward_node_small::<3>(nd, &mut p),
            }
            f.backward_node_any(nd, &mut q);
            assert!(p.iter().zip(&q).all(|(u, v)| u.to_bits() == v.to_bits()));
            match nd.k {
                // SAFETY: as above.
                1 => unsafe { f.backward_1(nd, &mut r) },
                2 => unsafe { f.backward_2(nd, &mut r) },
                _ => f.backward_node_small::<3>(nd, &mut r),
            }
            assert!(r.iter().zip(&q).all(|(u, v)| u.to_bits() == v.to_bits()));
        }
        assert!(seen[1] > 0 && seen[2] > 0, "node widths seen: {seen:?}");
    }

    #[test]
    fn indefinite_matrix_is_refused() {
        let trip = [
            Triplet::new(0, 0, 1.0),
            Triplet::new(1, 0, 2.0),
            Triplet::new(1, 1, 1.0),
        ];
        let a = SparseColMat::try_new_from_triplets(2, 2, &trip).unwrap();
        assert!(matches!(
            Factor::new(&a, "test"),
            Err(ViaductError::NotPositiveDefinite { what: "test" })
        ));
    }
}
