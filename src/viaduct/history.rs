//! The history part of the Newmark right-hand side, with one pass over M per step.
//!
//! Average acceleration: r = M(a0 u + a2 v + a) + C(a1 u + v), and C = αM + βK + C_s (Rayleigh damping plus the
//! bearing dashpots), so r = M(x + αy) + βKy + C_s y with x = a0 u + a2 v + a, y = a1 u + v.
//! K needs no product: the step's last trial solved K_eff u = b, and
//! K_eff = (1 + a1β)K + (a0 + a1α)M + a1 C_s, so K u = (b − (a0 + a1α)Mu − a1 C_s u)/(1 + a1β);
//! K y then follows from Ky' = 2a1 Ku' − Ky (because v' = a1(u' − u) − v). One pass over
//! M's indices and values, for Mz and Mu together, replaces the pass over M's and C's: half
//! the memory traffic of the step's largest product. The recursion carries rounding
//! without growth (its factor is −1), enters r scaled by βa1 ≈ 0.1, and is reset by an
//! exact K product every [`EXACT_EVERY`] steps.
//!
//! The weighted schemes (HHT-α, generalised-α) have r = M(m_u u + m_v v + m_a a) +
//! C(d_u u + d_v v + d_a a) − ρ K u (ρ = α_f/(1−α_f)); their velocity recursion has no
//! such one-term form, so K (β y − ρ u) is an exact product every step.

use super::sparse::SymCsc;
use crate::integrator::Step;

/// Steps between exact K y products.
pub const EXACT_EVERY: usize = 500;

/// Symmetric matrix in compressed rows with 32-bit indices (rows = columns).
#[derive(Debug, Clone)]
struct Compact {
    ptr: Vec<u32>,
    idx: Vec<u32>,
    val: Vec<f64>,
}

impl Compact {
    fn new(a: &SymCsc) -> Self {
        Self {
            ptr: a.col_ptr.iter().map(|&p| p as u32).collect(),
            idx: a.rows.iter().map(|&r| r as u32).collect(),
            val: a.vals.clone(),
        }
    }

    /// Row r of A applied to the interleaved (u, v, a, 0) of every DOF: one load of each
    /// column's four values and a four-lane multiply-add per entry (the even and odd
    /// entries summed apart, halving the chain of dependent additions).
    #[inline]
    fn row4(&self, r: usize, w: &[[f64; 4]]) -> [f64; 4] {
        let (a, b) = (self.ptr[r] as usize, self.ptr[r + 1] as usize);
        let (idx, val) = (&self.idx[a..b], &self.val[a..b]);
        let mut s = [[0.0; 4]; 2];
        for (ip, mp) in idx.chunks_exact(2).zip(val.chunks_exact(2)) {
            for k in 0..2 {
                let (x, m) = (&w[ip[k] as usize], mp[k]);
                for l in 0..4 {
                    s[k][l] += m * x[l];
                }
            }
        }
        if idx.len() % 2 == 1 {
            let (x, m) = (&w[idx[idx.len() - 1] as usize], val[val.len() - 1]);
            for l in 0..4 {
                s[0][l] += m * x[l];
            }
        }
        std::array::from_fn(|l| s[0][l] + s[1][l])
    }

    /// [`Compact::row4`] with AVX2 fused multiply-adds (one 4-lane load and FMA per
    /// entry). Its rounding differs from the portable path's, so a machine uses one path
    /// throughout (chosen once, in [`History::new`]).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn row4_fma(&self, r: usize, w: &[[f64; 4]]) -> [f64; 4] {
        use std::arch::x86_64::*;
        let (a, b) = (self.ptr[r] as usize, self.ptr[r + 1] as usize);
        let (idx, val) = (&self.idx[a..b], &self.val[a..b]);
        let mut s0 = _mm256_setzero_pd();
        let mut s1 = _mm256_setzero_pd();
        let load = |i: u32| {
            let x = &w[i as usize];
            // SAFETY: `x` is four contiguous f64.
            unsafe { _mm256_loadu_pd(x.as_ptr()) }
        };
        for (ip, mp) in idx.chunks_exact(2).zip(val.chunks_exact(2)) {
            s0 = _mm256_fmadd_pd(_mm256_set1_pd(mp[0]), load(ip[0]), s0);
            s1 = _mm256_fmadd_pd(_mm256_set1_pd(mp[1]), load(ip[1]), s1);
        }
        if idx.len() % 2 == 1 {
            let k = idx.len() - 1;
            s0 = _mm256_fmadd_pd(_mm256_set1_pd(val[k]), load(idx[k]), s0);
        }
        let mut out = [0.0; 4];
        // SAFETY: `out` holds four f64.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), _mm256_add_pd(s0, s1)) };
        out
    }
}

/// Whether this CPU runs [`Compact::row4_fma`].
fn has_fma() -> bool {
    super::kernels::simd_available()
}

/// Forms r from the committed state.
#[derive(Debug, Clone)]
pub struct History {
    m: Compact,
    /// The dashpot matrix as (row, column, value) entries: a few bearings.
    cs: Vec<(u32, u32, f64)>,
    alpha: f64,
    beta: f64,
    /// K y of the committed state.
    ky: Vec<f64>,
    since_exact: usize,
    /// C_s u and C_s y (zero off the dashpot rows), and y for the exact product.
    work: [Vec<f64>; 3],
    /// (u, v, a, 0) of every DOF, for the one-load-per-entry product.
    interleaved: Vec<[f64; 4]>,
    fma: bool,
}

/// The per-row constants of the fused pass.
struct Coefficients {
    /// M's factors on u, v, a (with the Rayleigh α folded in) and the factor on `ky`.
    m: [f64; 3],
    k: f64,
    /// d_u and 1/(1 + d_u β), for K u from the solved right-hand side (the recursion).
    du: f64,
    scale: f64,
    fma: bool,
}

impl History {
    pub fn new(m: &SymCsc, c_springs: &SymCsc, alpha: f64, beta: f64) -> Self {
        let n = m.n;
        let cs = (0..c_springs.n)
            .flat_map(|c| (c_springs.col_ptr[c]..c_springs.col_ptr[c + 1]).map(move |p| (c, p)))
            .filter(|&(_, p)| c_springs.vals[p] != 0.0)
            .map(|(c, p)| (c_springs.rows[p] as u32, c as u32, c_springs.vals[p]))
            .collect();
        Self {
            m: Compact::new(m),
            cs,
            alpha,
            beta,
            ky: vec![0.0; n],
            since_exact: 0,
            work: std::array::from_fn(|_| vec![0.0; n]),
            interleaved: vec![[0.0; 4]; n],
            fma: has_fma(),
        }
    }

    /// r into `out` from the committed (u, v, a). `solved` is the right-hand side b of the
    /// trial that produced u (its two parts: the first trial's and a later load change),
    /// `None` when unknown (start, static state): then K y is a product with `k`.
    pub(crate) fn form(
        &mut self,
        nm: &Step,
        state: [&[f64]; 3],
        solved: Option<(&[f64], Option<&[f64]>)>,
        k: &SymCsc,
        out: &mut [f64],
    ) {
        let [u, v, a] = state;
        let [csu, csy, y] = &mut self.work;
        let blocks = self.interleaved.chunks_mut(ROWS).enumerate();
        crate::two_way::each(blocks, |(k, w)| {
            for (j, x) in w.iter_mut().enumerate() {
                let i = k * ROWS + j;
                *x = [u[i], v[i], a[i], 0.0];
            }
        });
        dashpots(&self.cs, |c| u[c], csu);
        dashpots(&self.cs, |c| nm.damping_history(u[c], v[c], a[c]), csy);
        let (alpha, beta) = (self.alpha, self.beta);
        let ([mu, mv, ma], [du, dv, da]) = (nm.mass, nm.damping);
        let recursion = nm.trapezoidal;
        let cf = Coefficients {
            m: [mu + alpha * du, mv + alpha * dv, ma + alpha * da],
            k: if recursion { beta } else { 1.0 },
            du,
            scale: 1.0 / (1.0 + du * beta),
            fma: self.fma,
        };
        let solved = solved.filter(|_| recursion && self.since_exact < EXACT_EVERY);
        if !recursion {
            let rho = nm.previous;
            y.iter_mut().enumerate().for_each(|(i, y)| {
                *y = beta * nm.damping_history(u[i], v[i], a[i]) - rho * u[i];
            });
            k.mul_vec(y, &mut self.ky);
        } else if solved.is_none() {
            y.iter_mut()
                .enumerate()
                .for_each(|(i, y)| *y = nm.damping_history(u[i], v[i], a[i]));
            k.mul_vec(y, &mut self.ky);
            self.since_exact = 0;
        } else {
            self.since_exact += 1;
        }
        let pass = RowPass {
            m: &self.m,
            cf: &cf,
            w: &self.interleaved,
            solved,
            cs: [&*csu, &*csy],
        };
        let rows = |first: usize, ky: &mut [f64], out: &mut [f64]| pass.rows(first, ky, out);
        if self.m.idx.len() < 100_000 {
            rows(0, &mut self.ky, out);
            return;
        }
        // Blocks of rows shared out as each thread finishes one.
        let blocks = self
            .ky
            .chunks_mut(ROWS)
            .zip(out.chunks_mut(ROWS))
            .enumerate();
        crate::two_way::each(blocks, |(k, (ky, out))| rows(k * ROWS, ky, out));
    }
}

/// Rows per block of the shared-out history pass.
const ROWS: usize = 512;

/// What the row pass of one history reads: M, the coefficients, the interleaved
/// (u, v, a) rows, the solved right-hand side for the recursion, and C_s u, C_s y.
struct RowPass<'a> {
    m: &'a Compact,
    cf: &'a Coefficients,
    w: &'a [[f64; 4]],
    solved: Option<(&'a [f64], Option<&'a [f64]>)>,
    cs: [&'a [f64]; 2],
}

impl RowPass<'_> {
    /// Rows `first..first + out.len()` of r: M(x + αy) from one pass over each row of M
    /// (for u, v and a together), K y by the recursion when `solved` is given (else `ky`
    /// is already exact, for a weighted scheme with its factor β and the −ρ K u term in
    /// it), the dashpots from their precomputed products.
    fn rows(&self, first: usize, ky: &mut [f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.cf.fma {
            // SAFETY: `fma` is true only when the CPU has AVX2 and FMA.
            return unsafe { self.rows_fma(first, ky, out) };
        }
        self.rows_by(|r| self.m.row4(r, self.w), first, ky, out)
    }

    /// [`Self::rows`] compiled for AVX2 + FMA, so that [`Compact::row4_fma`] is inlined
    /// into the loop instead of called per row (the rest of the arithmetic has no FMA in
    /// it: the same values bit for bit).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rows_fma(&self, first: usize, ky: &mut [f64], out: &mut [f64]) {
        // SAFETY: the caller guarantees AVX2 and FMA.
        self.rows_by(|r| unsafe { self.m.row4_fma(r, self.w) }, first, ky, out)
    }

    /// The loop of [`Self::rows`] with M's row products given by `row`.
    #[inline(always)]
    fn rows_by(
        &self,
        row: impl Fn(usize) -> [f64; 4],
        first: usize,
        ky: &mut [f64],
        out: &mut [f64],
    ) {
        let (cf, [csu, csy]) = (self.cf, self.cs);
        // z = x + αy: average acceleration (a0 + αa1) u + (a2 + α) v + a.
        let [cu, cv, ca] = cf.m;
        for (j, (o, kyj)) in out.iter_mut().zip(ky.iter_mut()).enumerate() {
            let r = first + j;
            let [mu, mv, ma, _] = row(r);
            if let Some((b, db)) = self.solved {
                let br = b[r] + db.map_or(0.0, |d| d[r]);
                let ku = (br - cu * mu - cf.du * csu[r]) * cf.scale;
                *kyj = 2.0 * cf.du * ku - *kyj;
            }
            *o = cu * mu + cv * mv + ca * ma + cf.k * *kyj + csy[r];
        }
    }
}

/// C_s x into `out` (zero elsewhere), x given by its entries.
fn dashpots(cs: &[(u32, u32, f64)], x: impl Fn(usize) -> f64, out: &mut [f64]) {
    for &(r, _, _) in cs {
        out[r as usize] = 0.0;
    }
    for &(r, c, v) in cs {
        out[r as usize] += v * x(c as usize);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Newmark;
    use crate::track::StraightAlignment;
    use crate::viaduct::{Viaduct, ViaductSpec};

    /// The history against the textbook M(m_u u + m_v v + m_a a) + C(d_u u + d_v v + d_a a)
    /// − ρ K u, over a forced run of 1200 steps: average acceleration by the recursion
    /// (past two exact resets), HHT-α by its exact product.
    #[test]
    fn recursion_gives_the_textbook_history() {
        let route = StraightAlignment {
            length: 2.0 * 24.768,
            gauge: 2.24,
        };
        let v = Viaduct::build(&ViaductSpec::sml(2), &route).unwrap();
        let n = v.n_dofs();
        for scheme in [Newmark::AVERAGE_ACCELERATION, Newmark::hht(-0.1).unwrap()] {
            let nm = scheme.step(3e-4);
            let (cd, cm) = (nm.damping_coefficient(), nm.mass_coefficient());
            let keff = SymCsc::combine(&[(&v.k, 1.0), (&v.c, cd), (&v.m, cm)]);
            let factor = keff.cholesky("test").unwrap();
            let mut hist = History::new(&v.m, &v.c_springs, v.alpha, v.beta);
            let (mut u, mut vel, mut acc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
            let (mut r, mut b) = (vec![0.0; n], vec![0.0; n]);
            hist.form(&nm, [&u, &vel, &acc], None, &v.k, &mut r);
            let textbook = |u: &[f64], vel: &[f64], acc: &[f64]| {
                let x: Vec<f64> = (0..n)
                    .map(|i| nm.mass_history(u[i], vel[i], acc[i]))
                    .collect();
                let y: Vec<f64> = (0..n)
                    .map(|i| nm.damping_history(u[i], vel[i], acc[i]))
                    .collect();
                let (mut mx, mut cy, mut ku) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
                v.m.mul_vec(&x, &mut mx);
                v.c.mul_vec(&y, &mut cy);
                v.k.mul_vec(u, &mut ku);
                (0..n)
                    .map(|i| mx[i] + cy[i] - nm.previous * ku[i])
                    .collect::<Vec<f64>>()
            };
            let mut worst: f64 = 0.0;
            for step in 0..1200 {
                let t = step as f64 * 3e-4;
                for i in 0..n {
                    let f = 1e3 * ((i % 17) as f64 - 8.0) * (40.0 * t + i as f64).sin();
                    b[i] = r[i] + if i % 5 == 0 { f } else { 0.0 };
                }
                let mut u1 = b.clone();
                factor.solve_in_place(&mut u1);
                for i in 0..n {
                    let (v1, a1) = nm.update(u[i], vel[i], acc[i], u1[i]);
                    (u[i], vel[i], acc[i]) = (u1[i], v1, a1);
                }
                hist.form(&nm, [&u, &vel, &acc], Some((&b, None)), &v.k, &mut r);
                let exact = textbook(&u, &vel, &acc);
                let peak = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let diff = exact
                    .iter()
                    .zip(&r)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
                worst = worst.max(diff / peak);
            }
            assert!(
                worst < 1e-10,
                "{scheme:?}: worst relative difference {worst:e}"
            );
        }
    }
}
