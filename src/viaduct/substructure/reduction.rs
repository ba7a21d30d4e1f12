//! The Craig–Bampton reduction of one span with residual flexibility at its rail DOFs:
//! u_i = Φ q + Ψ u_b + R f_r, where Φ are the fixed-interface modes up to the cut-off
//! (interface DOFs held, [`super::window_modes`]), Ψ = −K_ii⁻¹ K_ib the constraint modes,
//! and R = (K_ii⁻¹ − Φ Ω⁻² Φᵀ) restricted to the DOFs the rail loads act on — the static
//! response of the truncated modes (a small dense block: a mat-vec per step, no sparse
//! solve). Statics are exact: q = Ω⁻² Φᵀ f gives u_i = K_ii⁻¹ f_i + Ψ u_b.

use super::super::block_products::gemm_tn;
use super::super::error::ViaductError;
use super::super::factor::Factor;
use super::super::sparse::{SymCsc, TripletBuilder};
use super::window_modes::{modes_below, SolveStats};
use nalgebra::DMatrix;
use rayon::prelude::*;
use std::time::Instant;

/// The matrices of one span that define its reduction (local numbering: interior DOFs,
/// then the interface DOFs the span touches).
#[derive(Debug, Clone, PartialEq)]
pub struct SpanMatrices {
    pub k_ii: SymCsc,
    pub m_ii: SymCsc,
    /// n_i × n_bl, column-major.
    pub k_ib: DMatrix<f64>,
    pub m_ib: DMatrix<f64>,
    /// Local interior indices of the DOFs rail loads act on, sorted.
    pub rail: Vec<usize>,
}

impl SpanMatrices {
    /// Extract span `interior` (global reduced DOFs, sorted) coupled to `boundary`
    /// (global interface DOFs, sorted) from the global K and M.
    pub fn extract(
        k: &SymCsc,
        m: &SymCsc,
        interior: &[usize],
        boundary: &[usize],
        local: &[usize],
        is_interior: impl Fn(usize) -> bool,
        rail: Vec<usize>,
    ) -> Self {
        let bpos = |g: usize| boundary.binary_search(&g).ok();
        let n_i = interior.len();
        let take = |a: &SymCsc| {
            let mut t = TripletBuilder::default();
            let mut ib = DMatrix::zeros(n_i, boundary.len());
            for (lc, &c) in interior.iter().enumerate() {
                for p in a.col_ptr[c]..a.col_ptr[c + 1] {
                    let r = a.rows[p];
                    if is_interior(r) {
                        t.push(local[r], lc, a.vals[p]);
                    } else if let Some(b) = bpos(r) {
                        ib[(lc, b)] = a.vals[p];
                    }
                }
            }
            (t.build(n_i), ib)
        };
        let (k_ii, k_ib) = take(k);
        let (m_ii, m_ib) = take(m);
        Self {
            k_ii,
            m_ii,
            k_ib,
            m_ib,
            rail,
        }
    }

    /// Same span up to rounding (spans that differ by a rigid motion assemble to the same
    /// matrices in their node frames, to a few ulps; an entry that is an exact zero in one
    /// span may be a rounding residue in another, so patterns may differ).
    pub fn same_as(&self, o: &SpanMatrices) -> bool {
        let close = |a: &[f64], b: &[f64], tol: f64| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
        };
        let big = |a: &[f64]| a.iter().fold(0.0_f64, |x, v| x.max(v.abs()));
        let (tk, tm) = (1e-9 * big(&self.k_ii.vals), 1e-9 * big(&self.m_ii.vals));
        self.rail == o.rail
            && self.k_ib.shape() == o.k_ib.shape()
            && sparse_close(&self.k_ii, &o.k_ii, tk)
            && sparse_close(&self.m_ii, &o.m_ii, tm)
            && close(self.k_ib.as_slice(), o.k_ib.as_slice(), tk)
            && close(self.m_ib.as_slice(), o.m_ib.as_slice(), tm)
    }

    /// The cache's first-level key: sizes and rail DOFs (not the sparsity pattern, which
    /// rounding residues can change).
    pub fn structure_hash(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.k_ii.n.hash(&mut h);
        self.k_ib.shape().hash(&mut h);
        self.rail.hash(&mut h);
        h.finish()
    }
}

/// Entry-wise |a − b| ≤ tol, an entry missing from one pattern counting as zero.
fn sparse_close(a: &SymCsc, b: &SymCsc, tol: f64) -> bool {
    if a.n != b.n {
        return false;
    }
    (0..a.n).all(|c| {
        let (mut i, mut j) = (a.col_ptr[c], b.col_ptr[c]);
        let (ie, je) = (a.col_ptr[c + 1], b.col_ptr[c + 1]);
        while i < ie || j < je {
            let ra = if i < ie { a.rows[i] } else { usize::MAX };
            let rb = if j < je { b.rows[j] } else { usize::MAX };
            let d = if ra == rb {
                i += 1;
                j += 1;
                a.vals[i - 1] - b.vals[j - 1]
            } else if ra < rb {
                i += 1;
                a.vals[i - 1]
            } else {
                j += 1;
                b.vals[j - 1]
            };
            if d.abs() > tol {
                return false;
            }
        }
        true
    })
}

/// Timings and sizes of one reduction.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReductionStats {
    pub interior: usize,
    pub boundary: usize,
    pub rail: usize,
    pub modes: usize,
    pub solve: SolveStats,
    /// Wall time of the mode solve and of the rest (constraint modes, residual block; the
    /// statics run beside the mode solve, so the two may overlap), s.
    pub modes_s: f64,
    pub rest_s: f64,
}

/// The parts of a reduction that do not need the modes.
struct Statics {
    factor: Factor,
    psi: DMatrix<f64>,
    /// M_ii Ψ + M_ib (for M_qb = Φᵀ (M_ii Ψ + M_ib)).
    m_psi_ib: DMatrix<f64>,
    k_hat: DMatrix<f64>,
    m_hat: DMatrix<f64>,
    /// K_ii⁻¹ at the rail DOFs, n_r × n_r.
    inv_rr: DMatrix<f64>,
}

impl Statics {
    fn new(matrices: &SpanMatrices) -> Result<Self, ViaductError> {
        let (k, m) = (&matrices.k_ii, &matrices.m_ii);
        let n = k.n;
        let factor = k.cholesky("the stiffness of a span with its interface held")?;
        let nb = matrices.k_ib.ncols();
        let mut psi = -matrices.k_ib.clone();
        factor.solve_many_in_place(psi.as_mut_slice(), nb);
        let k_hat = matrices.k_ib.transpose() * &psi;
        let k_hat = (&k_hat + k_hat.transpose()) * 0.5;
        let mut m_psi = DMatrix::zeros(n, nb);
        for j in 0..nb {
            m.mul_vec(psi.column(j).as_slice(), m_psi.column_mut(j).as_mut_slice());
        }
        let m_hat = psi.transpose() * &m_psi
            + psi.transpose() * &matrices.m_ib
            + matrices.m_ib.transpose() * &psi;
        let m_hat = (&m_hat + m_hat.transpose()) * 0.5;
        let rail = &matrices.rail;
        let nr = rail.len();
        // K_ii⁻¹ e_r for every rail DOF r, in column chunks solved in parallel; only the
        // rows at the rail DOFs are kept.
        let cols: Vec<Vec<f64>> = rail
            .par_chunks(RAIL_CHUNK)
            .map(|chunk| {
                let mut e = vec![0.0; n * chunk.len()];
                for (c, &r) in chunk.iter().enumerate() {
                    e[c * n + r] = 1.0;
                }
                factor.solve_many_in_place(&mut e, chunk.len());
                e.chunks_exact(n)
                    .flat_map(|col| rail.iter().map(|&r| col[r]))
                    .collect()
            })
            .collect();
        let inv_rr = DMatrix::from_column_slice(nr, nr, &cols.concat());
        Ok(Self {
            factor,
            psi,
            m_psi_ib: m_psi + &matrices.m_ib,
            k_hat,
            m_hat,
            inv_rr,
        })
    }
}

/// Rail DOFs per parallel K_ii⁻¹ solve (large enough for the block solve's efficiency).
const RAIL_CHUNK: usize = 64;

/// One span's reduction.
pub struct SpanReduction {
    pub matrices: SpanMatrices,
    pub cutoff_hz: f64,
    /// Fixed-interface circular frequencies, rad/s.
    pub omega: Vec<f64>,
    /// Fixed-interface modes, n_i × n_m (mass-normalised), in single precision: the full
    /// shapes are read only for probes (outputs); everything that feeds the integration
    /// (Φ_r, M_qb) is formed in double precision first.
    pub phi: DMatrix<f32>,
    /// Constraint modes −K_ii⁻¹ K_ib, n_i × n_bl.
    pub psi: DMatrix<f64>,
    /// Φ and Ψ at the rail DOFs.
    pub phi_r: DMatrix<f64>,
    pub psi_r: DMatrix<f64>,
    /// Residual flexibility at the rail DOFs, n_r × n_r.
    pub resid: DMatrix<f64>,
    /// Interface stiffness and mass added by the span: K_bi Ψ and
    /// Ψᵀ M_ii Ψ + Ψᵀ M_ib + M_bi Ψ (n_bl × n_bl).
    pub k_hat: DMatrix<f64>,
    pub m_hat: DMatrix<f64>,
    /// Modal–interface mass coupling Φᵀ (M_ii Ψ + M_ib), n_m × n_bl.
    pub m_qb: DMatrix<f64>,
    /// K_ii factor (residual-flexibility rows for probes).
    pub factor: Factor,
    pub stats: ReductionStats,
}

impl std::fmt::Debug for SpanReduction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpanReduction")
            .field("cutoff_hz", &self.cutoff_hz)
            .field("stats", &self.stats)
            .finish()
    }
}

impl SpanReduction {
    /// Reduce one span: modes up to `cutoff_hz`, constraint modes, residual block.
    pub fn new(matrices: SpanMatrices, cutoff_hz: f64) -> Result<Self, ViaductError> {
        let (k, m) = (&matrices.k_ii, &matrices.m_ii);
        let n = k.n;
        // The statics (K_ii factor, Ψ, K_ii⁻¹ at the rail DOFs) do not need the modes: a
        // task beside the windows of the mode solve, which it keeps a core busy for
        // while the last windows finish.
        let (solved, statics) = rayon::join(
            || {
                let t0 = Instant::now();
                modes_below(k, m, cutoff_hz).map(|r| (r, t0.elapsed().as_secs_f64()))
            },
            || {
                let t0 = Instant::now();
                Statics::new(&matrices).map(|s| (s, t0.elapsed().as_secs_f64()))
            },
        );
        let ((modes, solve), modes_s) = solved?;
        let (st, statics_s) = statics?;
        let t1 = Instant::now();
        let nm = modes.len();
        let nb = matrices.k_ib.ncols();
        // The shapes move into Φ (no copy): at 914 modes of 9 784 DOFs a copy and the
        // single-precision one beside it made a 179 MB spike, the process's peak.
        let phi = DMatrix::from_vec(n, nm, modes.shapes);
        let m_qb = gemm_tn(phi.as_slice(), st.m_psi_ib.as_slice(), n);
        let rail = &matrices.rail;
        let nr = rail.len();
        let phi_r = DMatrix::from_fn(nr, nm, |r, j| phi[(rail[r], j)]);
        let psi_r = DMatrix::from_fn(nr, nb, |r, j| st.psi[(rail[r], j)]);
        // R = K_ii⁻¹ at the rail DOFs less the kept modes' static part Φ_r Ω⁻² Φ_rᵀ.
        let mut phi_r_w = phi_r.clone();
        for (j, w) in modes.omega.iter().enumerate() {
            phi_r_w.column_mut(j).scale_mut(1.0 / (w * w));
        }
        let kept = &phi_r_w * phi_r.transpose();
        let resid = DMatrix::from_fn(nr, nr, |r, c| {
            0.5 * (st.inv_rr[(r, c)] + st.inv_rr[(c, r)]) - kept[(r, c)]
        });
        let phi = {
            let single = phi.map(|x| x as f32);
            drop(phi);
            single
        };
        let stats = ReductionStats {
            interior: n,
            boundary: nb,
            rail: nr,
            modes: nm,
            solve,
            modes_s,
            rest_s: statics_s + t1.elapsed().as_secs_f64(),
        };
        Ok(Self {
            matrices,
            cutoff_hz,
            omega: modes.omega,
            phi,
            psi: st.psi,
            phi_r,
            psi_r,
            resid,
            k_hat: st.k_hat,
            m_hat: st.m_hat,
            m_qb,
            factor: st.factor,
            stats,
        })
    }

    /// Approximate memory held, bytes (the cache's budget).
    pub fn bytes(&self) -> usize {
        let dense = self.psi.len()
            + self.phi_r.len()
            + self.psi_r.len()
            + self.resid.len()
            + self.k_hat.len()
            + self.m_hat.len()
            + self.m_qb.len()
            + self.matrices.k_ib.len()
            + self.matrices.m_ib.len();
        let sparse = self.matrices.k_ii.vals.len() + self.matrices.m_ii.vals.len();
        // The K_ii factor: about ten times the entries of K_ii for shell spans.
        4 * self.phi.len() + 8 * dense + 16 * sparse + 12 * 8 * self.matrices.k_ii.vals.len()
    }

    /// The residual-flexibility row of interior DOF `li` against the rail DOFs (for
    /// probes off the rails): (K_ii⁻¹ e_li − Φ Ω⁻² Φ_liᵀ) at the rail DOFs.
    pub fn resid_row(&self, li: usize) -> Vec<f64> {
        let n = self.phi.nrows();
        let mut e = vec![0.0; n];
        e[li] = 1.0;
        self.factor.solve_in_place(&mut e);
        let nm = self.omega.len();
        let w: Vec<f64> = (0..nm)
            .map(|j| f64::from(self.phi[(li, j)]) / (self.omega[j] * self.omega[j]))
            .collect();
        self.matrices
            .rail
            .iter()
            .enumerate()
            .map(|(r, &g)| e[g] - (0..nm).map(|j| self.phi_r[(r, j)] * w[j]).sum::<f64>())
            .collect()
    }
}
