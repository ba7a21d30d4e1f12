//! The history part of the Newmark right-hand side, with one scalar pass over M per step.
//!
//! Average acceleration: r = M x + C y with x = a0 u + a2 v + a, y = a1 u + v, and
//! C = αM + βK + C_s (Rayleigh damping plus the bearing dashpots), so
//! r = M(x + αy) + βKy + C_s y. K needs no product: with E = K_eff y and
//! K_eff = (1 + a1β)K + (a0 + a1α)M + a1 C_s, βK y = c (E − (a0 + a1α)M y − a1 C_s y) with
//! c = β/(1 + a1β), so
//!
//!   r = M w + c E + (1 − c a1) C_s y,   w = x + (α − c(a0 + a1α)) y,
//!
//! and E follows from the step's last solve K_eff u' = b': y' = 2a1 u' − y (because
//! v' = a1(u' − u) − v), so E' = 2a1 b' − E. One pass over M's indices and values, for the
//! single vector w, is the step's only sparse product: a quarter of the gathered bytes of
//! the former (u, v, a) pass, whose K u recursion needed M u as well. The recursion carries
//! rounding without growth (its factor is −1) and is reset by an exact K_eff y every
//! [`EXACT_EVERY`] steps.
//!
//! The weighted schemes (HHT-α, generalised-α) have r = M(m_u u + m_v v + m_a a) +
//! C(d_u u + d_v v + d_a a) − ρ K u (ρ = α_f/(1−α_f)); their velocity recursion has no
//! such one-term form, so K (β y − ρ u) is an exact product every step.

use super::sparse::SymCsc;
use crate::integrator::Step;

/// Steps between exact K_eff y products.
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
        let c = Self {
            ptr: a.col_ptr.iter().map(|&p| p as u32).collect(),
            idx: a.rows.iter().map(|&r| r as u32).collect(),
            val: a.vals.clone(),
        };
        // What `row` relies on to read without bounds checks.
        assert!(
            c.ptr.len() == a.n + 1
                && c.ptr.windows(2).all(|w| w[0] <= w[1])
                && c.ptr[a.n] as usize == c.idx.len()
                && c.idx.len() == c.val.len()
                && c.idx.iter().all(|&i| (i as usize) < a.n),
            "a well-formed compressed matrix"
        );
        c
    }

    /// Row r of A applied to x (the even and odd entries summed apart, halving the chain
    /// of dependent additions). `x` holds one entry per row.
    #[inline(always)]
    fn row<const FMA: bool>(&self, r: usize, x: &[f64]) -> f64 {
        assert!(r + 1 < self.ptr.len() && x.len() + 1 == self.ptr.len());
        // SAFETY: r + 1 < ptr.len() (checked), ptr is non-decreasing and ends at the
        // length of idx and val, and every index is below the row count = x.len()
        // (checked at construction): every read below is in bounds. Rows have about
        // eight entries, so the checks would cost as much as the arithmetic.
        unsafe {
            let a = *self.ptr.get_unchecked(r) as usize;
            let b = *self.ptr.get_unchecked(r + 1) as usize;
            let at = |k: usize| {
                let i = *self.idx.get_unchecked(k) as usize;
                (*self.val.get_unchecked(k), *x.get_unchecked(i))
            };
            let mut s = [0.0; 2];
            let mut k = a;
            while k + 1 < b {
                let (m0, x0) = at(k);
                let (m1, x1) = at(k + 1);
                s[0] = madd::<FMA>(s[0], m0, x0);
                s[1] = madd::<FMA>(s[1], m1, x1);
                k += 2;
            }
            if k < b {
                let (m0, x0) = at(k);
                s[0] = madd::<FMA>(s[0], m0, x0);
            }
            s[0] + s[1]
        }
    }
}

/// s + m x, fused when `FMA` (one instruction only inside a caller compiled with the FMA
/// target feature; the portable path keeps the separate rounding).
#[inline(always)]
fn madd<const FMA: bool>(s: f64, m: f64, x: f64) -> f64 {
    if FMA {
        m.mul_add(x, s)
    } else {
        s + m * x
    }
}

/// Whether this CPU runs the FMA row pass (its rounding differs from the portable
/// path's, so a machine uses one path throughout, chosen once in [`History::new`]).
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
    /// Average acceleration: E = K_eff y of the committed state. Weighted schemes:
    /// K(β y − ρ u), exact each step.
    e: Vec<f64>,
    since_exact: usize,
    /// C_s y (zero off the dashpot rows), y for an exact product, and w.
    work: [Vec<f64>; 3],
    fma: bool,
}

/// The per-row constants of the fused pass.
struct Coefficients {
    /// c = β/(1 + a1β) on E and 1 − c a1 on C_s y (weighted schemes: 1 and 1).
    e: f64,
    cs: f64,
    /// 2 a1, for E' = 2 a1 b' − E.
    twice_du: f64,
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
            e: vec![0.0; n],
            since_exact: 0,
            work: std::array::from_fn(|_| vec![0.0; n]),
            fma: has_fma(),
        }
    }

    /// r into `out` from the committed (u, v, a). `solved` is the right-hand side b of the
    /// trial that produced u (its two parts: the first trial's and a later load change),
    /// `None` when unknown (start, static state): then E is an exact product.
    pub(crate) fn form(
        &mut self,
        nm: &Step,
        state: [&[f64]; 3],
        solved: Option<(&[f64], Option<&[f64]>)>,
        k: &SymCsc,
        out: &mut [f64],
    ) {
        let [u, v, a] = state;
        let [csy, y, w] = &mut self.work;
        dashpots(&self.cs, |c| nm.damping_history(u[c], v[c], a[c]), csy);
        let (alpha, beta) = (self.alpha, self.beta);
        let ([mu, mv, ma], [du, dv, da]) = (nm.mass, nm.damping);
        let recursion = nm.trapezoidal;
        // M's factors on u, v, a in w: x + αy, less c(a0 + a1α) y for the recursion.
        let c = if recursion {
            beta / (1.0 + du * beta)
        } else {
            0.0
        };
        let on_y = alpha - c * (mu + alpha * du);
        let cw = [mu + on_y * du, mv + on_y * dv, ma + on_y * da];
        let blocks = w.chunks_mut(ROWS).enumerate();
        crate::two_way::each(blocks, |(k, w)| {
            for (j, x) in w.iter_mut().enumerate() {
                let i = k * ROWS + j;
                *x = cw[0] * u[i] + cw[1] * v[i] + cw[2] * a[i];
            }
        });
        let cf = Coefficients {
            e: if recursion { c } else { 1.0 },
            cs: if recursion { 1.0 - c * du } else { 1.0 },
            twice_du: 2.0 * du,
            fma: self.fma,
        };
        let solved = solved.filter(|_| recursion && self.since_exact < EXACT_EVERY);
        if !recursion {
            let rho = nm.previous;
            y.iter_mut().enumerate().for_each(|(i, y)| {
                *y = beta * nm.damping_history(u[i], v[i], a[i]) - rho * u[i];
            });
            k.mul_vec(y, &mut self.e);
        } else if solved.is_none() {
            self.exact_e(nm, u, v, a, k);
            self.since_exact = 0;
        } else {
            self.since_exact += 1;
        }
        let [csy, _, w] = &self.work;
        let pass = RowPass {
            m: &self.m,
            cf: &cf,
            w,
            solved,
            csy,
        };
        let rows = |first: usize, e: &mut [f64], out: &mut [f64]| pass.rows(first, e, out);
        if self.m.idx.len() < 100_000 {
            rows(0, &mut self.e, out);
            return;
        }
        // Blocks of rows shared out as each thread finishes one.
        let blocks = self
            .e
            .chunks_mut(ROWS)
            .zip(out.chunks_mut(ROWS))
            .enumerate();
        crate::two_way::each(blocks, |(k, (e, out))| rows(k * ROWS, e, out));
    }

    /// E = K_eff y = (1 + a1β) K y + (a0 + a1α) M y + a1 C_s y, exactly, for the committed
    /// state.
    fn exact_e(&mut self, nm: &Step, u: &[f64], v: &[f64], a: &[f64], k: &SymCsc) {
        let [csy, y, _] = &mut self.work;
        y.iter_mut()
            .enumerate()
            .for_each(|(i, y)| *y = nm.damping_history(u[i], v[i], a[i]));
        k.mul_vec(y, &mut self.e);
        let du = nm.damping[0];
        let (ck, cm) = (1.0 + du * self.beta, nm.mass[0] + du * self.alpha);
        for (r, e) in self.e.iter_mut().enumerate() {
            *e = ck * *e + cm * self.m.row::<false>(r, y) + du * csy[r];
        }
    }
}

/// Rows per block of the shared-out history pass.
const ROWS: usize = 512;

/// What the row pass of one history reads: M, the coefficients, w, the solved
/// right-hand side for the recursion, and C_s y.
struct RowPass<'a> {
    m: &'a Compact,
    cf: &'a Coefficients,
    w: &'a [f64],
    solved: Option<(&'a [f64], Option<&'a [f64]>)>,
    csy: &'a [f64],
}

impl RowPass<'_> {
    /// Rows `first..first + out.len()` of r: M w from one pass over each row of M, E by
    /// the recursion when `solved` is given (else `e` is already exact: E, or for a
    /// weighted scheme K(βy − ρu)), the dashpots from their precomputed product.
    fn rows(&self, first: usize, e: &mut [f64], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.cf.fma {
            // SAFETY: `fma` is true only when the CPU has AVX2 and FMA.
            return unsafe { self.rows_fma(first, e, out) };
        }
        self.rows_by::<false>(first, e, out)
    }

    /// [`Self::rows`] compiled for AVX2 + FMA, so that M's row products fuse their
    /// multiply-adds (the rest of the arithmetic has no FMA in it).
    ///
    /// # Safety
    /// The CPU must support AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn rows_fma(&self, first: usize, e: &mut [f64], out: &mut [f64]) {
        self.rows_by::<true>(first, e, out)
    }

    /// The loop of [`Self::rows`].
    #[inline(always)]
    fn rows_by<const FMA: bool>(&self, first: usize, e: &mut [f64], out: &mut [f64]) {
        let (cf, n) = (self.cf, out.len());
        let range = first..first + n;
        let csy = &self.csy[range.clone()];
        let b = self
            .solved
            .map(|(b, db)| (&b[range.clone()], db.map(|d| &d[range.clone()])));
        for (j, ((o, ej), cs)) in out.iter_mut().zip(e.iter_mut()).zip(csy).enumerate() {
            let mw = self.m.row::<FMA>(first + j, self.w);
            if let Some((b, db)) = b {
                let br = b[j] + db.map_or(0.0, |d| d[j]);
                *ej = cf.twice_du * br - *ej;
            }
            *o = mw + cf.e * *ej + cf.cs * cs;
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
