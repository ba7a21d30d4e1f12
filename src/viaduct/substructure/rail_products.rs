//! The dense per-step products of a group of identical spans at their rail DOFs, each
//! matrix read once for all the group's spans (k columns, column-major n × k).
//!
//! A shell span has ~640 rail DOFs and ~900 modes, so the one-step flexibility H, the
//! residual flexibility R and the modal matrix Φ_r are megabytes, read two or three
//! times per step for a few fused multiply-adds per entry. So the symmetric H and R are
//! stored as packed lower triangles in single precision (a quarter of the bytes of a full
//! double matrix; H is multiplied in double precision, R in single) and read once per
//! product for all k columns, and Φ_r is read a column at a time, with that column's dot
//! products and updates done while it is in L1 (the stepper reads Φ_r once per step for
//! both the modal forces and the history), from a single-precision copy widened exactly
//! to double (these passes are bound by the bytes read: on this host about 3 GB/s per
//! core from the shared cache); a general GEMM repacks the matrix on every call. On an idle machine this is as fast as faer's GEMM on two rayon threads; the
//! gain is on a shared one, where the callers split the products over the two-way
//! helper, which parks, instead of a rayon pool. AVX-512 and AVX2/FMA versions are
//! chosen at run time (the crate is built for the x86-64 baseline, SSE2 only).

pub(crate) use super::aligned::{AlignedCols, AlignedVec};
use crate::viaduct::kernels::{simd_level, SimdLevel};
use nalgebra::DMatrix;

/// A symmetric n × n matrix as its packed lower triangle, column by column (column j
/// holds rows j..n).
#[derive(Debug, Clone)]
pub(crate) struct SymPacked<T> {
    n: usize,
    data: Vec<T>,
}

impl<T> SymPacked<T> {
    pub fn n(&self) -> usize {
        self.n
    }

    /// The column j at which columns 0..j hold half the entries (column j has n − j).
    pub fn half_split(&self) -> usize {
        let n = self.n as f64;
        ((n - n / std::f64::consts::SQRT_2).round() as usize).min(self.n)
    }
}

/// Start of column j in the packed lower triangle of an n × n matrix.
fn packed_offset(n: usize, j: usize) -> usize {
    j * n - j * j.saturating_sub(1) / 2
}

/// The kernel level to run: [`simd_level`], or in tests a lower level forced on this
/// thread (so every level's kernels are checked on a CPU that has the widest).
fn level() -> SimdLevel {
    #[cfg(test)]
    if let Some(l) = tests::FORCED.with(|c| c.get()) {
        return l.min(simd_level());
    }
    simd_level()
}

/// Run the widest kernel this CPU has: `$wide` (AVX-512), `$avx` (AVX2 + FMA), else
/// `$body` with a plain multiply-add (the x86-64 baseline has no FMA).
macro_rules! dispatch {
    ($wide:path, $avx:path, $body:ident, $($arg:expr),*) => {{
        #[cfg(target_arch = "x86_64")]
        match level() {
            // SAFETY: `level()` is at most the level this CPU was found to have; the
            // callers checked the lengths the kernels rely on.
            SimdLevel::Avx512 => return unsafe { $wide($($arg),*) },
            SimdLevel::Avx2 => return unsafe { $avx($($arg),*) },
            SimdLevel::Baseline => {}
        }
        $body($($arg,)* |a, b, c| a * b + c)
    }};
}

impl SymPacked<f32> {
    /// The lower triangle of `a` (square; its upper triangle is ignored), rounded.
    pub fn lower_of(a: &DMatrix<f64>) -> Self {
        let n = a.nrows();
        let mut data = Vec::with_capacity(n * (n + 1) / 2);
        for j in 0..n {
            data.extend(a.column(j).iter().skip(j).map(|&x| x as f32));
        }
        SymPacked { n, data }
    }

    /// y = A x for the k columns of x (both n × k, column-major).
    #[cfg(test)]
    pub fn mul_cols(&self, x: &[f32], y: &mut [f32]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        self.add_mul_cols(0..self.n, x, y);
    }

    /// y += A_J x in single precision: the part of A x from the matrix columns J and, by
    /// symmetry, the rows J above the diagonal (so disjoint J that cover 0..n add up to
    /// A x; [`SymPacked::half_split`] balances two of them).
    pub fn add_mul_cols(&self, cols: std::ops::Range<usize>, x: &[f32], y: &mut [f32]) {
        let (n, j0, j1) = self.checked(&cols, x.len(), y.len());
        dispatch!(
            avx512::sym_f32,
            avx2::sym_f32,
            sym_body_f32,
            n,
            j0,
            j1,
            &self.data,
            x,
            y
        );
    }

    /// y += A_J x as [`SymPacked::add_mul_cols`], for double-precision x and y: the
    /// single-precision entries are widened exactly, so this is the product of a fixed
    /// double-precision matrix (the stored one) in double-precision arithmetic.
    pub fn add_mul_cols_wide(&self, cols: std::ops::Range<usize>, x: &[f64], y: &mut [f64]) {
        let (n, j0, j1) = self.checked(&cols, x.len(), y.len());
        dispatch!(
            avx512::sym_wide,
            avx2::sym_wide,
            sym_body_wide,
            n,
            j0,
            j1,
            &self.data,
            x,
            y
        );
    }

    /// (n, first column, end column) after checking the lengths the kernels rely on.
    fn checked(
        &self,
        cols: &std::ops::Range<usize>,
        nx: usize,
        ny: usize,
    ) -> (usize, usize, usize) {
        let n = self.n;
        assert!(n > 0 && nx == ny && nx.is_multiple_of(n));
        assert!(cols.start <= cols.end && cols.end <= n);
        assert_eq!(self.data.len(), n * (n + 1) / 2);
        (n, cols.start, cols.end)
    }
}

/// The packed symmetric product y += A_J x for entries of type A widened to T, with W
/// independent partial sums.
#[inline(always)]
fn sym_body<A: Copy, T, const W: usize>(
    (n, j0, j1): (usize, usize, usize),
    data: &[A],
    x: &[T],
    y: &mut [T],
    widen: impl Fn(A) -> T,
    fma: impl Fn(T, T, T) -> T,
) where
    T: Copy + Default + std::ops::Add<Output = T>,
{
    let mut off = packed_offset(n, j0);
    for j in j0..j1 {
        let col = &data[off..off + n - j];
        off += n - j;
        for (xc, yc) in x.chunks_exact(n).zip(y.chunks_exact_mut(n)) {
            let xj = xc[j];
            // Below the diagonal: y[i] += A[i, j] x[j] and, by symmetry, y[j] += A[i, j] x[i].
            let below =
                axpy_dot::<A, T, W>(&mut yc[j + 1..], &col[1..], xj, &xc[j + 1..], &widen, &fma);
            yc[j] = fma(widen(col[0]), xj, yc[j] + below);
        }
    }
}

#[inline(always)]
fn sym_body_f32(
    n: usize,
    j0: usize,
    j1: usize,
    data: &[f32],
    x: &[f32],
    y: &mut [f32],
    fma: impl Fn(f32, f32, f32) -> f32,
) {
    sym_body::<f32, f32, 16>((n, j0, j1), data, x, y, |a| a, fma)
}

#[inline(always)]
fn sym_body_wide(
    n: usize,
    j0: usize,
    j1: usize,
    data: &[f32],
    x: &[f64],
    y: &mut [f64],
    fma: impl Fn(f64, f64, f64) -> f64,
) {
    sym_body::<f32, f64, 8>((n, j0, j1), data, x, y, f64::from, fma)
}

/// y += s a, returning a · x, for a widened from A (W independent partial sums so the
/// adds do not wait on each other).
#[inline(always)]
fn axpy_dot<A: Copy, T, const W: usize>(
    y: &mut [T],
    a: &[A],
    s: T,
    x: &[T],
    widen: &impl Fn(A) -> T,
    fma: &impl Fn(T, T, T) -> T,
) -> T
where
    T: Copy + Default + std::ops::Add<Output = T>,
{
    let mut acc = [T::default(); W];
    let mut yc = y.chunks_exact_mut(W);
    let mut ac = a.chunks_exact(W);
    let mut xc = x.chunks_exact(W);
    for ((yv, av), xv) in (&mut yc).zip(&mut ac).zip(&mut xc) {
        for l in 0..W {
            let a = widen(av[l]);
            yv[l] = fma(a, s, yv[l]);
            acc[l] = fma(a, xv[l], acc[l]);
        }
    }
    let mut tail = T::default();
    for ((yv, &av), &xv) in yc
        .into_remainder()
        .iter_mut()
        .zip(ac.remainder())
        .zip(xc.remainder())
    {
        let a = widen(av);
        *yv = fma(a, s, *yv);
        tail = fma(a, xv, tail);
    }
    acc.iter().fold(tail, |a, &b| a + b)
}

/// out[q k_x + c] = a_q · x_c for the B columns a_q of `a` (B × n, each column
/// contiguous, B ≤ [`MAX_BLOCK`]) and the k_x columns of x (n × k_x, column-major): Φ_r
/// is stored in single precision and widened exactly, so the products are those of
/// double-precision values. Each (q, c) product is summed in the same order whatever B,
/// so blocking changes no result; a block shares its loads of x over B columns of Φ_r
/// and keeps B k_x independent sums (one sum per column waits on its own FMA latency).
pub(crate) fn dot_block(a: &[f32], n: usize, x: &[f64], out: &mut [f64]) {
    let b = a.len() / n.max(1);
    assert!(n > 0 && a.len() == b * n && (1..=MAX_BLOCK).contains(&b));
    assert!(x.len().is_multiple_of(n) && out.len() == b * (x.len() / n));
    dispatch!(
        avx512::dot_block,
        avx2::dot_block,
        dot_block_body,
        a,
        n,
        x,
        out
    );
}

/// y_c += Σ_q s[q k + c] a_q for the B columns a_q of `a` (B × n as in [`dot_block`]) and
/// the k columns y_c of y, which start `ld` apart (ld ≥ n): the columns of `a` are
/// applied in order q = 0, 1, …, one rounding each, so blocking changes no result; a
/// block loads and stores each y value once for B columns. With y on a 64-byte boundary
/// and ld a multiple of 8 ([`AlignedCols`]) no store straddles two cache lines.
pub(crate) fn axpy_block(a: &[f32], n: usize, s: &[f64], y: &mut [f64], ld: usize) {
    let b = a.len() / n.max(1);
    assert!(n > 0 && a.len() == b * n && (1..=MAX_BLOCK).contains(&b) && ld >= n);
    let k = s.len() / b;
    assert!(s.len() == b * k);
    assert!(k == 0 || y.len() >= (k - 1) * ld + n);
    dispatch!(
        avx512::axpy_block,
        avx2::axpy_block,
        axpy_block_body,
        a,
        n,
        s,
        y,
        ld
    );
}

/// Columns of Φ_r per block of [`dot_block`] and [`axpy_block`].
pub(crate) const MAX_BLOCK: usize = 4;

#[inline(always)]
fn dot_cols_body(a: &[f32], x: &[f64], out: &mut [f64], fma: impl Fn(f64, f64, f64) -> f64) {
    let n = a.len();
    for (xc, o) in x.chunks_exact(n).zip(out.iter_mut()) {
        let mut acc = [0.0; 8];
        let mut ac = a.chunks_exact(8);
        let mut xv = xc.chunks_exact(8);
        for (av, xw) in (&mut ac).zip(&mut xv) {
            for l in 0..8 {
                acc[l] = fma(f64::from(av[l]), xw[l], acc[l]);
            }
        }
        let tail = ac
            .remainder()
            .iter()
            .zip(xv.remainder())
            .fold(0.0, |s, (&p, &q)| fma(f64::from(p), q, s));
        *o = acc.iter().fold(tail, |s, &v| s + v);
    }
}

#[inline(always)]
fn dot_block_body(
    a: &[f32],
    n: usize,
    x: &[f64],
    out: &mut [f64],
    fma: impl Fn(f64, f64, f64) -> f64,
) {
    let kx = x.len() / n;
    for (aq, oq) in a.chunks_exact(n).zip(out.chunks_exact_mut(kx)) {
        dot_cols_body(aq, x, oq, &fma);
    }
}

#[inline(always)]
fn axpy_block_body(
    a: &[f32],
    n: usize,
    s: &[f64],
    y: &mut [f64],
    ld: usize,
    fma: impl Fn(f64, f64, f64) -> f64,
) {
    let b = a.len() / n;
    let k = s.len() / b;
    for (q, aq) in a.chunks_exact(n).enumerate() {
        for c in 0..k {
            let sc = s[q * k + c];
            for (yv, &av) in y[c * ld..c * ld + n].iter_mut().zip(aq) {
                *yv = fma(f64::from(av), sc, *yv);
            }
        }
    }
}

macro_rules! sym_kernel {
    ($feature:literal, $name:ident, $ta:ty, $t:ty, $w:literal, $vec:ty, $zero:ident, $loada:ident,
     $load:ident, $store:ident, $set1:ident, $fmadd:ident, $reduce:ident) => {
        /// y = A x, A packed symmetric (lower triangle by columns, entries of type
        /// `$ta`, widened exactly to `$t`), k columns.
        ///
        /// # Safety
        /// The instruction set `$feature` must be available; `data` holds n (n + 1)/2
        /// entries, x and y the same multiple of n.
        #[target_feature(enable = $feature)]
        pub unsafe fn $name(n: usize, j0: usize, j1: usize, data: &[$ta], x: &[$t], y: &mut [$t]) {
            let k = x.len() / n;
            let mut c0 = 0;
            while c0 < k {
                let kb = (k - c0).min(BLOCK);
                let xp: [*const $t; BLOCK] =
                    std::array::from_fn(|c| x.as_ptr().add((c0 + c.min(kb - 1)) * n));
                let yp: [*mut $t; BLOCK] =
                    std::array::from_fn(|c| y.as_mut_ptr().add((c0 + c.min(kb - 1)) * n));
                let mut off = super::packed_offset(n, j0);
                let mut j = j0;
                // Columns in pairs: below both diagonals, y[i] += A[i, j] x_j +
                // A[i, j+1] x_{j+1} loads and stores y once for two FMAs and x once
                // for the two dot products (the single-column pass is bound by those
                // loads and stores). Each y takes column j's term, then j+1's, as
                // column by column.
                while j + 1 < j1 {
                    let c0p = data.as_ptr().add(off);
                    let c1p = c0p.add(n - j);
                    off += 2 * (n - j) - 1;
                    let r0 = j + 2;
                    let len = n - r0;
                    let mut acc0: [$vec; BLOCK] = [$zero(); BLOCK];
                    let mut acc1: [$vec; BLOCK] = [$zero(); BLOCK];
                    let x0: [$vec; BLOCK] = std::array::from_fn(|c| $set1(*xp[c].add(j)));
                    let x1: [$vec; BLOCK] = std::array::from_fn(|c| $set1(*xp[c].add(j + 1)));
                    let mut b0 = [<$t>::default(); BLOCK];
                    let mut b1 = [<$t>::default(); BLOCK];
                    // Row j + 1 of column j.
                    let a10 = <$t>::from(*c0p.add(1));
                    for c in 0..kb {
                        *yp[c].add(j + 1) += a10 * *xp[c].add(j);
                        b0[c] += a10 * *xp[c].add(j + 1);
                    }
                    // Scalar rows up to the first aligned y (see the single column).
                    let head = (($w - r0 % $w) % $w).min(len);
                    let full = head + (len - head) / $w * $w;
                    for i in (0..head).chain(full..len) {
                        let u = <$t>::from(*c0p.add(2 + i));
                        let v = <$t>::from(*c1p.add(1 + i));
                        for c in 0..kb {
                            let yy = yp[c].add(r0 + i);
                            *yy += u * *xp[c].add(j);
                            *yy += v * *xp[c].add(j + 1);
                            let xi = *xp[c].add(r0 + i);
                            b0[c] += u * xi;
                            b1[c] += v * xi;
                        }
                    }
                    let mut i = head;
                    while i < full {
                        let u = $loada(c0p.add(2 + i));
                        let v = $loada(c1p.add(1 + i));
                        for c in 0..kb {
                            let yv = $load(yp[c].add(r0 + i));
                            let yv = $fmadd(v, x1[c], $fmadd(u, x0[c], yv));
                            $store(yp[c].add(r0 + i), yv);
                            let xv = $load(xp[c].add(r0 + i));
                            acc0[c] = $fmadd(u, xv, acc0[c]);
                            acc1[c] = $fmadd(v, xv, acc1[c]);
                        }
                        i += $w;
                    }
                    for c in 0..kb {
                        let (xj, xj1) = (*xp[c].add(j), *xp[c].add(j + 1));
                        let s0 = $reduce(acc0[c]) + b0[c];
                        let s1 = $reduce(acc1[c]) + b1[c];
                        *yp[c].add(j) += <$t>::from(*c0p) * xj + s0;
                        *yp[c].add(j + 1) += <$t>::from(*c1p) * xj1 + s1;
                    }
                    j += 2;
                }
                // An odd last column alone.
                if j < j1 {
                    let col = data.as_ptr().add(off);
                    let len = n - j - 1;
                    let a = col.add(1);
                    let mut acc: [$vec; BLOCK] = [$zero(); BLOCK];
                    let xs: [$vec; BLOCK] = std::array::from_fn(|c| $set1(*xp[c].add(j)));
                    let r0 = j + 1;
                    // Scalar steps up to the first row whose y is on a 64-byte
                    // boundary (with y aligned and n a multiple of $w, every
                    // column's), so the vector stores below do not straddle two
                    // cache lines.
                    let head = (($w - r0 % $w) % $w).min(len);
                    let mut below0 = [<$t>::default(); BLOCK];
                    for i in 0..head {
                        let av = <$t>::from(*a.add(i));
                        for c in 0..kb {
                            *yp[c].add(r0 + i) += av * *xp[c].add(j);
                            below0[c] += av * *xp[c].add(r0 + i);
                        }
                    }
                    let full = head + (len - head) / $w * $w;
                    let mut i = head;
                    while i < full {
                        let av = $loada(a.add(i));
                        for c in 0..kb {
                            let yv = $load(yp[c].add(r0 + i));
                            $store(yp[c].add(r0 + i), $fmadd(av, xs[c], yv));
                            acc[c] = $fmadd(av, $load(xp[c].add(r0 + i)), acc[c]);
                        }
                        i += $w;
                    }
                    for c in 0..kb {
                        let xj = *xp[c].add(j);
                        let mut below = $reduce(acc[c]) + below0[c];
                        for i in full..len {
                            let av = <$t>::from(*a.add(i));
                            *yp[c].add(r0 + i) += av * xj;
                            below += av * *xp[c].add(r0 + i);
                        }
                        *yp[c].add(j) += <$t>::from(*col) * xj + below;
                    }
                }
                c0 += kb;
            }
        }
    };
}

/// The Φ_r block kernels ([`super::dot_block`], [`super::axpy_block`]) for one instruction
/// set: `$w` doubles per register `$vec`, `$widen` loading `$w` singles widened.
macro_rules! block_kernels {
    ($feature:literal, $w:literal, $vec:ty, $zero:ident, $widen:ident, $load:ident,
     $store:ident, $set1:ident, $fmadd:ident, $reduce:ident) => {
        /// out[q k_x + c] = a_q · x_c (see [`super::dot_block`]): each (q, c) sum in `$w`
        /// lanes over the full chunks, reduced, then the tail, as a one-column pass would.
        ///
        /// # Safety
        /// The instruction set `$feature` must be available; the lengths are those `super::dot_block` checks.
        #[target_feature(enable = $feature)]
        pub unsafe fn dot_block(a: &[f32], n: usize, x: &[f64], out: &mut [f64]) {
            match a.len() / n {
                4 => dot_fixed::<4>(a, n, x, out),
                3 => dot_fixed::<3>(a, n, x, out),
                2 => dot_fixed::<2>(a, n, x, out),
                _ => dot_fixed::<1>(a, n, x, out),
            }
        }

        #[target_feature(enable = $feature)]
        unsafe fn dot_fixed<const B: usize>(a: &[f32], n: usize, x: &[f64], out: &mut [f64]) {
            let kx = x.len() / n;
            let full = n / $w * $w;
            let ap: [*const f32; B] = std::array::from_fn(|q| a.as_ptr().add(q * n));
            let mut c0 = 0;
            while c0 < kx {
                let kb = (kx - c0).min(XB);
                let xp: [*const f64; XB] =
                    std::array::from_fn(|c| x.as_ptr().add((c0 + c.min(kb - 1)) * n));
                let mut acc = [[$zero(); B]; XB];
                let mut i = 0;
                while i < full {
                    let av: [$vec; B] = std::array::from_fn(|q| $widen(ap[q].add(i)));
                    for c in 0..kb {
                        let xv = $load(xp[c].add(i));
                        for q in 0..B {
                            acc[c][q] = $fmadd(av[q], xv, acc[c][q]);
                        }
                    }
                    i += $w;
                }
                for c in 0..kb {
                    for q in 0..B {
                        let mut s = $reduce(acc[c][q]);
                        for i in full..n {
                            s += f64::from(*ap[q].add(i)) * *xp[c].add(i);
                        }
                        out[q * kx + c0 + c] = s;
                    }
                }
                c0 += kb;
            }
        }

        /// y_c += Σ_q s[q k + c] a_q, the columns q in order (see [`super::axpy_block`]).
        ///
        /// # Safety
        /// The instruction set `$feature` must be available; the lengths are those `super::axpy_block` checks.
        #[target_feature(enable = $feature)]
        pub unsafe fn axpy_block(a: &[f32], n: usize, s: &[f64], y: &mut [f64], ld: usize) {
            match a.len() / n {
                4 => axpy_fixed::<4>(a, n, s, y, ld),
                3 => axpy_fixed::<3>(a, n, s, y, ld),
                2 => axpy_fixed::<2>(a, n, s, y, ld),
                _ => axpy_fixed::<1>(a, n, s, y, ld),
            }
        }

        #[target_feature(enable = $feature)]
        unsafe fn axpy_fixed<const B: usize>(
            a: &[f32],
            n: usize,
            s: &[f64],
            y: &mut [f64],
            ld: usize,
        ) {
            let k = s.len() / B;
            let full = n / $w * $w;
            let ap: [*const f32; B] = std::array::from_fn(|q| a.as_ptr().add(q * n));
            // Up to YB columns of y per pass, so each chunk of the B columns of a is loaded
            // and widened once for all of them.
            let mut c0 = 0;
            while c0 < k {
                let kb = (k - c0).min(YB);
                let yp: [*mut f64; YB] =
                    std::array::from_fn(|c| y.as_mut_ptr().add((c0 + c.min(kb - 1)) * ld));
                let sv: [[$vec; B]; YB] = std::array::from_fn(|c| {
                    std::array::from_fn(|q| $set1(s[q * k + c0 + c.min(kb - 1)]))
                });
                let mut i = 0;
                while i < full {
                    let av: [$vec; B] = std::array::from_fn(|q| $widen(ap[q].add(i)));
                    for c in 0..kb {
                        let mut yv = $load(yp[c].add(i));
                        for q in 0..B {
                            yv = $fmadd(av[q], sv[c][q], yv);
                        }
                        $store(yp[c].add(i), yv);
                    }
                    i += $w;
                }
                for c in 0..kb {
                    for i in full..n {
                        let mut v = *yp[c].add(i);
                        for q in 0..B {
                            v += f64::from(*ap[q].add(i)) * s[q * k + c0 + c];
                        }
                        *yp[c].add(i) = v;
                    }
                }
                c0 += kb;
            }
        }
    };
}

/// AVX-512 kernels with explicit registers: up to four columns per pass over a matrix
/// column, so each matrix entry is loaded once for all of them and their partial sums
/// are independent chains (an FMA's latency hides behind the others').
#[cfg(target_arch = "x86_64")]
mod avx512 {
    use std::arch::x86_64::*;

    /// Columns per pass.
    const BLOCK: usize = 4;
    /// Columns of x per pass of a dot block (B × XB sums and B columns in registers).
    const XB: usize = 3;
    /// Columns of y per pass of [`axpy_fixed`] (B × YB broadcasts and B columns of a in
    /// registers).
    const YB: usize = 5;

    sym_kernel!(
        "avx512f",
        sym_f32,
        f32,
        f32,
        16,
        __m512,
        _mm512_setzero_ps,
        _mm512_loadu_ps,
        _mm512_loadu_ps,
        _mm512_storeu_ps,
        _mm512_set1_ps,
        _mm512_fmadd_ps,
        _mm512_reduce_add_ps
    );
    sym_kernel!(
        "avx512f",
        sym_wide,
        f32,
        f64,
        8,
        __m512d,
        _mm512_setzero_pd,
        widened,
        _mm512_loadu_pd,
        _mm512_storeu_pd,
        _mm512_set1_pd,
        _mm512_fmadd_pd,
        _mm512_reduce_add_pd
    );
    block_kernels!(
        "avx512f",
        8,
        __m512d,
        _mm512_setzero_pd,
        widened,
        _mm512_loadu_pd,
        _mm512_storeu_pd,
        _mm512_set1_pd,
        _mm512_fmadd_pd,
        _mm512_reduce_add_pd
    );

    /// Eight single-precision values from `p`, widened (exactly) to double precision.
    #[target_feature(enable = "avx512f")]
    unsafe fn widened(p: *const f32) -> __m512d {
        _mm512_cvtps_pd(_mm256_loadu_ps(p))
    }
}

/// The same kernels on AVX2 + FMA (16 registers of four doubles or eight singles, where
/// AVX-512 has 32 of twice the width): three columns per pass, so the packed pairs'
/// accumulators and broadcasts still fit in registers and H and R are still read once
/// for the usual three loaded spans; two columns of x per dot block and of y per update.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    /// Columns per pass.
    const BLOCK: usize = 3;
    /// Columns of x per pass of a dot block.
    const XB: usize = 2;
    /// Columns of y per pass of an update.
    const YB: usize = 2;

    sym_kernel!(
        "avx2,fma",
        sym_f32,
        f32,
        f32,
        8,
        __m256,
        _mm256_setzero_ps,
        _mm256_loadu_ps,
        _mm256_loadu_ps,
        _mm256_storeu_ps,
        _mm256_set1_ps,
        _mm256_fmadd_ps,
        sum_ps
    );
    sym_kernel!(
        "avx2,fma",
        sym_wide,
        f32,
        f64,
        4,
        __m256d,
        _mm256_setzero_pd,
        widened,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_set1_pd,
        _mm256_fmadd_pd,
        sum_pd
    );
    block_kernels!(
        "avx2,fma",
        4,
        __m256d,
        _mm256_setzero_pd,
        widened,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_set1_pd,
        _mm256_fmadd_pd,
        sum_pd
    );

    /// Four single-precision values from `p`, widened (exactly) to double precision.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn widened(p: *const f32) -> __m256d {
        _mm256_cvtps_pd(_mm_loadu_ps(p))
    }

    /// The sum of the four lanes.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sum_pd(v: __m256d) -> f64 {
        let s = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd::<1>(v));
        _mm_cvtsd_f64(_mm_add_sd(s, _mm_unpackhi_pd(s, s)))
    }

    /// The sum of the eight lanes.
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sum_ps(v: __m256) -> f32 {
        let s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
        let s = _mm_add_ps(s, _mm_movehl_ps(s, s));
        _mm_cvtss_f32(_mm_add_ss(s, _mm_shuffle_ps::<1>(s, s)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    thread_local! {
        /// The kernel level forced on this test thread (None: the CPU's widest).
        pub(super) static FORCED: std::cell::Cell<Option<SimdLevel>> =
            const { std::cell::Cell::new(None) };
    }

    /// Run `check` at every kernel level this CPU has, the portable body included.
    fn at_every_level(check: impl Fn(SimdLevel)) {
        let all = [SimdLevel::Baseline, SimdLevel::Avx2, SimdLevel::Avx512];
        for l in all.into_iter().filter(|&l| l <= simd_level()) {
            FORCED.with(|c| c.set(Some(l)));
            check(l);
        }
        FORCED.with(|c| c.set(None));
    }

    /// A symmetric test matrix with distinct entries.
    fn sym(n: usize) -> DMatrix<f64> {
        DMatrix::from_fn(n, n, |i, j| {
            let (a, b) = (i.min(j) as f64, i.max(j) as f64);
            (1.0 + a * 0.37 + b * 0.11).sin() + if i == j { 3.0 } else { 0.0 }
        })
    }

    #[test]
    fn packed_products_equal_the_dense_ones() {
        at_every_level(packed_products_at);
    }

    /// The packed products at kernel level `lvl` against dense products.
    fn packed_products_at(lvl: SimdLevel) {
        // Sizes around the 8-wide chunks, k = 1 and k = 5 columns.
        for n in [1, 7, 8, 9, 33] {
            for k in [1, 5] {
                let a = sym(n);
                let x = DMatrix::from_fn(n, k, |i, c| (i as f64 * 0.3 - c as f64).cos());
                let want = &a * &x;
                let js = SymPacked::<f32>::lower_of(&a).half_split();
                let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
                let mut y32 = vec![0.0_f32; n * k];
                SymPacked::<f32>::lower_of(&a).mul_cols(&x32, &mut y32);
                for (u, v) in y32.iter().zip(want.iter()) {
                    // Single precision: 2^-24 per rounding, n terms.
                    let tol = 4.0 * n as f64 * 6e-8 * (1.0 + v.abs()) * 4.0;
                    assert!(
                        (f64::from(*u) - v).abs() <= tol,
                        "f32 level {lvl:?} n {n}: {u} vs {v}"
                    );
                }
                // Single-precision entries in double-precision arithmetic: the exact
                // product of the rounded matrix, to double-precision rounding.
                let rounded = a.map(|v| f64::from(v as f32));
                let want = &rounded * &x;
                let wide = SymPacked::<f32>::lower_of(&a);
                let mut yw = vec![0.0; n * k];
                wide.add_mul_cols_wide(0..js, x.as_slice(), &mut yw);
                wide.add_mul_cols_wide(js..n, x.as_slice(), &mut yw);
                // The portable body (what a CPU without AVX2 runs) on the same product.
                let mut yb = vec![0.0; n * k];
                sym_body_wide(n, 0, n, &wide.data, x.as_slice(), &mut yb, |a, b, c| {
                    a * b + c
                });
                for ((u, b), v) in yw.iter().zip(&yb).zip(want.iter()) {
                    assert!(
                        (u - v).abs() <= 1e-13 * (1.0 + v.abs()),
                        "wide level {lvl:?} n {n}: {u} vs {v}"
                    );
                    assert!((b - v).abs() <= 1e-13 * (1.0 + v.abs()), "portable n {n}");
                }
            }
        }
    }

    #[test]
    fn block_dots_and_updates_equal_the_dense_ones_and_the_column_passes() {
        at_every_level(block_products_at);
    }

    /// The block dots and updates at kernel level `lvl` against dense products and the
    /// one-column passes.
    fn block_products_at(lvl: SimdLevel) {
        // n around the 8-wide chunks; blocks of 1..=4 columns; 1..=5 columns of x (the
        // dot kernel takes them three at a time).
        for n in [3, 8, 21] {
            for b in 1..=MAX_BLOCK {
                for kx in 1..=5 {
                    let a32: Vec<f32> = (0..n * b).map(|i| (i as f32 * 0.7).sin()).collect();
                    let x = DMatrix::from_fn(n, kx, |i, c| (i as f64 + 2.0 * c as f64).cos());
                    let mut d = vec![0.0; b * kx];
                    dot_block(&a32, n, x.as_slice(), &mut d);
                    let mut d_portable = vec![0.0; b * kx];
                    dot_block_body(&a32, n, x.as_slice(), &mut d_portable, |a, b, c| a * b + c);
                    for q in 0..b {
                        // One column at a time: the same sums, bit for bit.
                        let mut one = vec![0.0; kx];
                        dot_block(&a32[q * n..(q + 1) * n], n, x.as_slice(), &mut one);
                        let aq: Vec<f64> = a32[q * n..(q + 1) * n]
                            .iter()
                            .map(|&v| f64::from(v))
                            .collect();
                        let av = nalgebra::DVector::from_column_slice(&aq);
                        for c in 0..kx {
                            let want = av.dot(&x.column(c));
                            let got = d[q * kx + c];
                            assert_eq!(
                                got.to_bits(),
                                one[c].to_bits(),
                                "level {lvl:?} n {n} b {b} kx {kx}"
                            );
                            assert!((got - want).abs() <= 1e-13 * (1.0 + want.abs()));
                            assert!(
                                (d_portable[q * kx + c] - want).abs() <= 1e-13 * (1.0 + want.abs())
                            );
                        }
                    }
                    // Updates into aligned columns with padding between them.
                    let s: Vec<f64> = (0..b * kx).map(|i| 0.5 - 0.3 * i as f64).collect();
                    let mut y = AlignedCols::zeros(n, kx);
                    let ld = y.ld;
                    for c in 0..kx {
                        y.as_mut_slice()[c * ld..c * ld + n]
                            .copy_from_slice(x.column(c).as_slice());
                    }
                    axpy_block(&a32, n, &s, y.as_mut_slice(), ld);
                    let mut step = AlignedCols::zeros(n, kx);
                    for c in 0..kx {
                        step.as_mut_slice()[c * ld..c * ld + n]
                            .copy_from_slice(x.column(c).as_slice());
                    }
                    for q in 0..b {
                        let sq = &s[q * kx..(q + 1) * kx];
                        axpy_block(&a32[q * n..(q + 1) * n], n, sq, step.as_mut_slice(), ld);
                    }
                    assert_eq!(y.as_slice().as_ptr() as usize % 64, 0);
                    for c in 0..kx {
                        for i in 0..n {
                            let want = x[(i, c)]
                                + (0..b)
                                    .map(|q| s[q * kx + c] * f64::from(a32[q * n + i]))
                                    .sum::<f64>();
                            let got = y.col(c)[i];
                            assert_eq!(got.to_bits(), step.col(c)[i].to_bits());
                            assert!((got - want).abs() <= 1e-13 * (1.0 + want.abs()));
                        }
                        // The padding is untouched.
                        assert!(y.as_slice()[c * ld + n..(c + 1) * ld]
                            .iter()
                            .all(|&v| v == 0.0));
                    }
                }
            }
        }
    }
}
