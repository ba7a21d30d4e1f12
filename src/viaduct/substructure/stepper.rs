//! The substructured Newmark integrator, in the scheme of [`StepOptions::scheme`] (average
//! acceleration by default; HHT-α, generalised-α).
//!
//! Unknowns: per span its fixed-interface modal coordinates q, and the physical interface
//! DOFs u_b. In these coordinates M_qq = I, K_qq = Ω², K_qb = 0, and the damping is
//! diagonal in q: C_qq = 2 ζ(Ω) Ω, every fixed-interface mode at the law's ratio exactly
//! (Rayleigh: α + βΩ²). The coupling C_qb = α M_qb and the interface C_bb = α M_bb +
//! β K_bb + C_bearings use the viaduct's Rayleigh pair (for a non-Rayleigh law its fit at
//! the listed frequencies, see `damping.rs`): the interface carries the bearing and pier
//! motion, whose modes sit at the low end of the law. So the effective matrix is diagonal in q plus a small interface
//! block: the Schur complement S on the interface is factored once. Per trial, per span,
//! two dense products at the rail DOFs give the rail motion directly: the one-step
//! dynamic flexibility H = Φ_r D⁻¹ Φ_rᵀ and the residual flexibility R (the static
//! correction). Modal coordinates are advanced once per step, at commit. Identical spans
//! share their matrices, and their products are done together (one matrix–matrix product).
//!
//! The static correction R f is quasi-static: its velocity is a backward difference; its
//! acceleration is not added to probes (a second difference of R f amplifies the kinks
//! of moving loads by 1/h², so it would not converge in the step). Probes read the committed state
//! (the coupled solver records after commit).
//!
//! Accuracy against [`super::super::DirectNewmark`] on the same model
//! (`tests/viaduct_substructure.rs`, 1.5 kHz cut-off, moving pole trains at 430 km/h):
//! girder, deck and rail displacement histories within 1e-5 of the peak; acceleration
//! below 1 kHz within 7 % at girder and deck midspan and 15 % next to a bracket (the probes leave out the correction's acceleration). The
//! acceleration needs the cut-off well above the 926 Hz pole-passing harmonic (at 1 kHz
//! its error is still ~60–90 %), so 1.5 kHz is the default; the direct integration keeps
//! content up to its Nyquist frequency that no modal cut-off below it reproduces.

use super::super::dense_cholesky::DenseCholesky;
use super::super::error::ViaductError;
use super::super::kernels::{axpy, dot, dot2, dot3};
use super::super::probe::{ProbeRows, ProbeState};
use super::super::rail_map::{Carrier, RailLoad, RailState, ROW_DOFS};
use super::super::shared_places::SharedPlaces;
use super::super::stepper::{StepOptions, Stepper};
use super::super::structure::{side_index, Viaduct};
use super::cache::reduction;
use super::partition::Partition;
use super::rail_products::{axpy_block, dot_block, AlignedCols, AlignedVec, SymPacked, MAX_BLOCK};
use super::reduction::{SpanMatrices, SpanReduction};
use crate::integrator::Step;
use crate::track::Side;
use nalgebra::{DMatrix, DVector};
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

/// Options of the substructured integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubstructureOptions {
    pub step: StepOptions,
    /// Fixed-interface modes kept per span, up to this frequency, Hz.
    pub cutoff_hz: f64,
    /// Add the residual flexibility of the truncated modes at the rail DOFs.
    pub static_correction: bool,
}

impl SubstructureOptions {
    pub fn new(dt: f64) -> Self {
        Self {
            step: StepOptions::new(dt),
            cutoff_hz: 1500.0,
            static_correction: true,
        }
    }
}

/// Spans sharing one reduction, with their step matrices.
struct Group {
    red: Arc<SpanReduction>,
    spans: Vec<usize>,
    /// Modal damping 2 ζ(Ω) Ω per fixed-interface mode (the law exactly; Rayleigh: α + βΩ²).
    cq: Vec<f64>,
    /// 1 / D per mode (D = Ω² + c_d c_q + c_m).
    dinv: Vec<f64>,
    /// One-step dynamic flexibility H = Φ_r D⁻¹ Φ_rᵀ at the rail DOFs (n_r × n_r,
    /// symmetric, packed), stored in single precision and multiplied in double. The
    /// stored matrix is fixed, so the trial's rail motion p + H g + Z u_b differs from
    /// the modal state's by a fixed linear function of g, 6e-8 of it, that does not
    /// accumulate: the rail motion is formed afresh from the modal history p every step,
    /// and its Newmark velocity sees only the change of that offset over a step
    /// (single-precision arithmetic, whose rounding changes from step to step, would
    /// random-walk in that velocity recursion). Half the bytes of the trial's product.
    h: SymPacked<f32>,
    /// The residual flexibility R in single precision (symmetric, packed), `None`
    /// without static correction. R g is quasi-static and enters no recursion (its rates
    /// are differences of stored values), so its rounding (1e-7 of a ~1e-5 m local
    /// deflection) stays far below the coupling tolerance; it halves the memory traffic
    /// of the per-trial products. H, whose result feeds the Newmark velocity recursion,
    /// is multiplied in double precision (see `h`); R in single.
    r32: Option<SymPacked<f32>>,
    /// Z = Ψ_r − Φ_r D⁻¹ G (n_r × n_bl), G = (c_m + c_d α) M_qb.
    z: DMatrix<f64>,
    /// Φ_r rounded to single precision (n_r × n_m, column-major). Every use in the
    /// integration (H, Z, the modal forces Φ_rᵀ g, the rail motion Φ_r q, the statics)
    /// takes these values, so the reduced model is exactly the one whose rail-row shapes
    /// differ from the computed ones by the rounding (a relative 6e-8, the precision the
    /// stored full shapes Φ already have): consistent, symmetric, nothing that
    /// accumulates. The commit's pass over Φ_r, which is bound by reading it, then reads
    /// half the bytes.
    phi32: Vec<f32>,
}

impl Group {
    /// The rounded Φ_r in double precision (set-up and statics only).
    fn phi_r(&self) -> DMatrix<f64> {
        let r = &self.red.phi_r;
        DMatrix::from_iterator(
            r.nrows(),
            r.ncols(),
            self.phi32.iter().map(|&x| f64::from(x)),
        )
    }

    /// The spans of the group with rail forces (positions in `spans`) and their forces
    /// side by side (n_r × loaded, column-major): a span without a pole has g = 0, so its
    /// products with H, R, Z and Φ_r are zero and need not be formed.
    fn loaded(&self, states: &[SpanState]) -> (Vec<usize>, Vec<f64>) {
        let loaded: Vec<usize> = (0..self.spans.len())
            .filter(|&c| states[self.spans[c]].g.iter().any(|&x| x != 0.0))
            .collect();
        let gm = loaded
            .iter()
            .flat_map(|&c| states[self.spans[c]].g.iter().copied())
            .collect();
        (loaded, gm)
    }
}

/// State of one span.
#[derive(Debug, Clone)]
struct SpanState {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    /// Rail-DOF forces (committed: g; the two before: g1, g2).
    g: Vec<f64>,
    g1: Vec<f64>,
    g2: Vec<f64>,
    /// Rail-DOF modal-part displacement and velocity, and the correction R g.
    um: Vec<f64>,
    vm: Vec<f64>,
    /// The modal part's acceleration at the rail DOFs (its velocity needs it unless the
    /// scheme is average acceleration).
    am: Vec<f64>,
    c: Vec<f64>,
}

/// The substructured integrator.
pub struct SubstructureStepper {
    viaduct: Arc<Viaduct>,
    part: Partition,
    nm: Step,
    /// Mass-proportional part of the viaduct's Rayleigh pair (coupling and interface).
    alpha: f64,
    options: SubstructureOptions,
    groups: Vec<Group>,
    /// Per span: its group and its interface DOFs (positions in the interface list).
    span_group: Vec<usize>,
    span_b: Vec<Vec<usize>>,
    /// Global rail DOFs per span (reduced indices).
    span_rail: Vec<Vec<usize>>,
    /// Interface: total mass, stiffness, damping, and the factored Schur complement.
    m_bb: DMatrix<f64>,
    k_bb: DMatrix<f64>,
    c_bb: DMatrix<f64>,
    /// Per interface column, the rows from its first to one past its last nonzero in M_bb
    /// or C_bb (the interface couples neighbouring spans only).
    bb_rows: Vec<(usize, usize)>,
    schur: DenseCholesky,
    committed: Vec<SpanState>,
    trial: Vec<SpanState>,
    ub: [Vec<f64>; 3],
    ub_trial: [Vec<f64>; 3],
    /// Per step: Φ_r D⁻¹ h_q per span (awake spans only), h_q and D⁻¹ h_q per span, and
    /// S⁻¹ (h_b − Σ Gᵀ D⁻¹ h_q).
    p: Vec<Vec<f64>>,
    hq: Vec<Vec<f64>>,
    dh: Vec<Vec<f64>>,
    /// Per span: a pole was on it in the last trial.
    occupied: Vec<bool>,
    /// Per span: its rail-DOF state (p, the committed and trial um, vm, am, and `xu`,
    /// `xv` at its rail DOFs) is kept. A span no pole is on is left asleep: its modal
    /// coordinates still advance every step, but the n_r × n_m products that carry them
    /// to its rail DOFs are skipped (about 2 of 5 spans over a crossing). It wakes when a
    /// pole reaches it ([`SubstructureStepper::wake`]), and a rail read on it meanwhile
    /// takes its motion from the modal state.
    awake: Vec<bool>,
    /// Per rail line and carrier: the spans whose DOFs its rows reach.
    carrier_spans: Vec<Vec<Vec<usize>>>,
    ub0: Vec<f64>,
    /// Physical displacement and velocity at the rail and interface DOFs (trial).
    xu: Vec<f64>,
    xv: Vec<f64>,
    /// Full-length force scratch.
    f: Vec<f64>,
    /// Interface loads of the last trial (the committed step's after commit).
    fb: Vec<f64>,
    static_u: Option<Vec<f64>>,
    time: f64,
    poles: PoleCache,
    probe_dofs: RefCell<HashMap<(usize, usize), Arc<ProbeDof>>>,
}

impl std::fmt::Debug for SubstructureStepper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SubstructureStepper")
            .field("options", &self.options)
            .field("groups", &self.groups.len())
            .field("interface", &self.part.interface.len())
            .finish()
    }
}

/// Rows of Φ, Ψ and R of one probed interior DOF (contiguous, computed on first use).
struct ProbeDof {
    phi: Vec<f64>,
    psi: Vec<f64>,
    resid: Vec<f64>,
}

/// A located pole: side index, carrier, and its (cy, cz) coefficients.
type PoleShape = (usize, usize, [f64; 10], [f64; 10]);

/// Pole shapes cached per step (positions repeat over the trials of a step); poles at
/// one place use the first one's shape.
#[derive(Default)]
struct PoleCache {
    key: Vec<(Side, u64)>,
    shapes: Vec<Option<PoleShape>>,
    places: SharedPlaces,
    /// Scratch: the summed loads at each place.
    sums: Vec<[f64; 2]>,
}

impl PoleCache {
    fn update(&mut self, v: &Viaduct, points: impl ExactSizeIterator<Item = (Side, f64)> + Clone) {
        let same = points.len() == self.key.len()
            && points
                .clone()
                .zip(&self.key)
                .all(|((a, s), &(b, t))| a == b && s.to_bits() == t);
        if same {
            return;
        }
        self.key.clear();
        self.shapes.clear();
        self.key
            .extend(points.clone().map(|(side, s)| (side, s.to_bits())));
        let key = &self.key;
        self.places.update(key.len(), |p| key[p]);
        for (q, (side, s)) in points.enumerate() {
            let own = self.places.first(q) == q;
            self.shapes
                .push(own.then(|| v.locate(side, s)).flatten().map(|p| {
                    let si = side_index(side);
                    let (cy, cz) = v.rails[si].carriers[p.carrier].coefficients(p.xi);
                    (si, p.carrier, cy, cz)
                }));
        }
    }
}

/// The reduced DOFs a carrier's loads can reach (θx rows carry nothing without offsets).
fn carrier_dofs(c: &Carrier) -> impl Iterator<Item = usize> + '_ {
    let skip_twist = c.ey == 0.0 && c.ez == 0.0;
    (0..ROW_DOFS.len())
        .filter(move |&k| !(skip_twist && (k == 2 || k == 7)))
        .flat_map(move |k| c.row(k).iter().map(|&(i, _)| i))
}

impl SubstructureStepper {
    /// Reduce every span (from the cache where possible) and set up the integrator.
    pub fn new(viaduct: Arc<Viaduct>, options: SubstructureOptions) -> Result<Self, ViaductError> {
        options.step.validate()?;
        if !(options.cutoff_hz.is_finite() && options.cutoff_hz > 0.0) {
            return Err(ViaductError::InvalidStep(format!(
                "cut-off {} Hz: use a positive frequency (e.g. 1500 Hz)",
                options.cutoff_hz
            )));
        }
        let part = Partition::of(&viaduct);
        let nspans = part.spans.len();
        // Rail DOFs of each span.
        let mut rail_sets = vec![Vec::new(); nspans];
        for line in &viaduct.rails {
            for c in &line.carriers {
                for i in carrier_dofs(c) {
                    if let Some(s) = part.owner[i] {
                        rail_sets[s].push(part.local[i]);
                    }
                }
            }
        }
        let mut reds: Vec<Arc<SpanReduction>> = Vec::with_capacity(nspans);
        let mut span_b = Vec::with_capacity(nspans);
        for (s, rail) in rail_sets.iter_mut().enumerate() {
            rail.sort_unstable();
            rail.dedup();
            let interior = &part.spans[s];
            let mut b: Vec<usize> = Vec::new();
            for a in [&viaduct.k, &viaduct.m] {
                for &c in interior {
                    for p in a.col_ptr[c]..a.col_ptr[c + 1] {
                        if part.owner[a.rows[p]].is_none() {
                            b.push(a.rows[p]);
                        }
                    }
                }
            }
            b.sort_unstable();
            b.dedup();
            let owner = &part.owner;
            let mats = SpanMatrices::extract(
                &viaduct.k,
                &viaduct.m,
                interior,
                &b,
                &part.local,
                |r| owner[r] == Some(s),
                std::mem::take(rail),
            );
            reds.push(reduction(mats, options.cutoff_hz)?);
            span_b.push(b.iter().map(|&g| part.local[g]).collect::<Vec<_>>());
        }
        let nm = options.step.scheme.step(options.step.dt);
        let (alpha, beta) = (viaduct.alpha, viaduct.beta);
        let (cd, cm) = (nm.damping_coefficient(), nm.mass_coefficient());
        let gamma = cm + cd * alpha;
        // Groups of spans sharing a reduction.
        let mut groups: Vec<Group> = Vec::new();
        let mut span_group = vec![0; nspans];
        for (s, r) in reds.iter().enumerate() {
            if let Some(gi) = groups.iter().position(|g| Arc::ptr_eq(&g.red, r)) {
                groups[gi].spans.push(s);
                span_group[s] = gi;
                continue;
            }
            let cq: Vec<f64> = r
                .omega
                .iter()
                .map(|&w| viaduct.spec.damping.modal_coefficient(w))
                .collect();
            let dinv: Vec<f64> = r
                .omega
                .iter()
                .zip(&cq)
                .map(|(w, c)| 1.0 / (w * w + cd * c + cm))
                .collect();
            let phi32: Vec<f32> = r.phi_r.iter().map(|&x| x as f32).collect();
            let phi_r = DMatrix::from_iterator(
                r.phi_r.nrows(),
                r.phi_r.ncols(),
                phi32.iter().map(|&x| f64::from(x)),
            );
            let mut pd = phi_r.clone();
            for (j, d) in dinv.iter().enumerate() {
                pd.column_mut(j).scale_mut(*d);
            }
            let h = SymPacked::<f32>::lower_of(&(&pd * phi_r.transpose()));
            let r32 = options
                .static_correction
                .then(|| SymPacked::<f32>::lower_of(&r.resid));
            let z = &r.psi_r - &pd * (&r.m_qb * gamma);
            span_group[s] = groups.len();
            groups.push(Group {
                red: r.clone(),
                spans: vec![s],
                cq,
                dinv,
                h,
                r32,
                z,
                phi32,
            });
        }
        // Interface matrices.
        let nb = part.interface.len();
        let dense = |a: &super::super::sparse::SymCsc| {
            let mut d = DMatrix::zeros(nb, nb);
            for (lc, &c) in part.interface.iter().enumerate() {
                for p in a.col_ptr[c]..a.col_ptr[c + 1] {
                    if part.owner[a.rows[p]].is_none() {
                        d[(part.local[a.rows[p]], lc)] = a.vals[p];
                    }
                }
            }
            d
        };
        let mut k_bb = dense(&viaduct.k);
        let mut m_bb = dense(&viaduct.m);
        let cs_bb = dense(&viaduct.c_springs);
        for (s, r) in reds.iter().enumerate() {
            let b = &span_b[s];
            for (x, &gx) in b.iter().enumerate() {
                for (y, &gy) in b.iter().enumerate() {
                    k_bb[(gx, gy)] += r.k_hat[(x, y)];
                    m_bb[(gx, gy)] += r.m_hat[(x, y)];
                }
            }
        }
        let c_bb = &m_bb * alpha + &k_bb * beta + cs_bb;
        let bb_rows = (0..nb)
            .map(|j| {
                let nz = |i: &usize| m_bb[(*i, j)] != 0.0 || c_bb[(*i, j)] != 0.0;
                let lo = (0..nb).find(nz).unwrap_or(0);
                let hi = (0..nb).rev().find(nz).map_or(lo, |i| i + 1);
                (lo, hi)
            })
            .collect();
        let mut e = &k_bb + &c_bb * cd + &m_bb * cm;
        for (s, &gi) in span_group.iter().enumerate() {
            let g = &groups[gi];
            let b = &span_b[s];
            let mut gd = g.red.m_qb.clone() * gamma;
            let gt = gd.transpose();
            for (j, d) in g.dinv.iter().enumerate() {
                gd.row_mut(j).scale_mut(*d);
            }
            let corr = gt * gd;
            for (x, &gx) in b.iter().enumerate() {
                for (y, &gy) in b.iter().enumerate() {
                    e[(gx, gy)] -= corr[(x, y)];
                }
            }
        }
        let schur = DenseCholesky::new(e).ok_or(ViaductError::NotPositiveDefinite {
            what: "the interface Schur complement of the substructured viaduct",
        })?;
        let static_u = if options.step.self_weight {
            Some(viaduct.static_response(&[], true)?)
        } else {
            None
        };
        let n = viaduct.n_dofs();
        let carrier_spans = viaduct
            .rails
            .iter()
            .map(|line| {
                line.carriers
                    .iter()
                    .map(|c| {
                        let mut s: Vec<usize> = (0..ROW_DOFS.len())
                            .flat_map(|k| c.row(k).iter().filter_map(|&(i, _)| part.owner[i]))
                            .collect();
                        s.sort_unstable();
                        s.dedup();
                        s
                    })
                    .collect()
            })
            .collect();
        let committed: Vec<SpanState> = (0..nspans)
            .map(|s| {
                let r = &reds[s];
                let (m, nr) = (r.omega.len(), r.matrices.rail.len());
                SpanState {
                    q: vec![0.0; m],
                    qd: vec![0.0; m],
                    qdd: vec![0.0; m],
                    g: vec![0.0; nr],
                    g1: vec![0.0; nr],
                    g2: vec![0.0; nr],
                    um: vec![0.0; nr],
                    vm: vec![0.0; nr],
                    am: vec![0.0; nr],
                    c: vec![0.0; nr],
                }
            })
            .collect();
        let span_rail = (0..nspans)
            .map(|s| {
                reds[s]
                    .matrices
                    .rail
                    .iter()
                    .map(|&l| part.spans[s][l])
                    .collect()
            })
            .collect();
        let mut st = Self {
            p: committed.iter().map(|c| vec![0.0; c.um.len()]).collect(),
            hq: committed.iter().map(|c| vec![0.0; c.q.len()]).collect(),
            dh: committed.iter().map(|c| vec![0.0; c.q.len()]).collect(),
            occupied: vec![true; nspans],
            awake: vec![true; nspans],
            carrier_spans,
            trial: committed.clone(),
            committed,
            viaduct,
            nm,
            alpha,
            options,
            groups,
            span_group,
            span_b,
            span_rail,
            bb_rows,
            m_bb,
            k_bb,
            c_bb,
            schur,
            ub: [vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]],
            ub_trial: [vec![0.0; nb], vec![0.0; nb], vec![0.0; nb]],
            ub0: vec![0.0; nb],
            xu: vec![0.0; n],
            xv: vec![0.0; n],
            f: vec![0.0; n],
            fb: vec![0.0; nb],
            static_u,
            time: 0.0,
            poles: PoleCache::default(),
            probe_dofs: RefCell::new(HashMap::new()),
            part,
        };
        st.form_history(false);
        Ok(st)
    }

    /// The reductions in use, one per group of identical spans, with the spans (0-based).
    pub fn reductions(&self) -> Vec<(Arc<SpanReduction>, Vec<usize>)> {
        self.groups
            .iter()
            .map(|g| (g.red.clone(), g.spans.clone()))
            .collect()
    }

    /// Number of interface DOFs.
    pub fn interface_len(&self) -> usize {
        self.part.interface.len()
    }

    fn probe_dof(&self, s: usize, l: usize) -> Arc<ProbeDof> {
        let mut cache = self.probe_dofs.borrow_mut();
        cache
            .entry((s, l))
            .or_insert_with(|| {
                let r = self.red(s);
                Arc::new(ProbeDof {
                    phi: r.phi.row(l).iter().map(|&x| f64::from(x)).collect(),
                    psi: r.psi.row(l).iter().copied().collect(),
                    resid: if self.options.static_correction {
                        r.resid_row(l)
                    } else {
                        Vec::new()
                    },
                })
            })
            .clone()
    }

    fn red(&self, s: usize) -> &SpanReduction {
        &self.groups[self.span_group[s]].red
    }

    /// The step's end on the committed state. With `advance`, the modal coordinates first
    /// move to the end of the step under the committed rail forces g,
    /// q = D⁻¹ (Φ_rᵀ g + h_q − γ M_qb u_b); then the history terms of the step ahead:
    /// h_q, p = Φ_r D⁻¹ h_q, and the interface part. One pass over Φ_r, a column at a
    /// time while it is in L1, does the modal forces, the advance and p for every span
    /// of a group (Φ_r is the largest matrix of a step, so it is read once).
    fn form_history(&mut self, advance: bool) {
        let nm = self.nm;
        let alpha = self.alpha;
        let gamma = nm.mass_coefficient() + nm.damping_coefficient() * alpha;
        let [u, v, a] = &self.ub;
        let xm_b: DVector<f64> =
            DVector::from_fn(u.len(), |i, _| nm.mass_history(u[i], v[i], a[i]));
        let xc_b: DVector<f64> =
            DVector::from_fn(u.len(), |i, _| nm.damping_history(u[i], v[i], a[i]));
        // h_b − Σ Gᵀ D⁻¹ h_q, with h_b = M_bb x_m + C_bb x_c + Σ M_bq (x_m + α x_c)
        // (a weighted scheme adds ρ (F₀ − K u₀) in q and at the interface).
        // M_bb and C_bb are symmetric: their products are column dot products, each over
        // the column's nonzero rows.
        let simd = crate::viaduct::kernels::simd_available();
        let nbb = self.m_bb.nrows();
        let banded = |m: &DMatrix<f64>, x: &DVector<f64>| -> Vec<f64> {
            let (m, x) = (m.as_slice(), x.as_slice());
            (0..nbb)
                .map(|j| {
                    let (lo, hi) = self.bb_rows[j];
                    dot(simd, &m[j * nbb + lo..j * nbb + hi], &x[lo..hi])
                })
                .collect()
        };
        let (mx, cx) = (banded(&self.m_bb, &xm_b), banded(&self.c_bb, &xc_b));
        let mut rhs = DVector::from_iterator(mx.len(), mx.iter().zip(&cx).map(|(a, b)| a + b));
        let rho = nm.previous;
        if rho != 0.0 {
            let ub = DVector::from_column_slice(u);
            rhs += (DVector::from_column_slice(&self.fb) - &self.k_bb * ub) * rho;
        }
        let nspans = self.committed.len();
        let mut coupling = Vec::with_capacity(nspans);
        let mut gu = Vec::with_capacity(nspans);
        for s in 0..nspans {
            let g = &self.groups[self.span_group[s]];
            let b = &self.span_b[s];
            let xb: Vec<f64> = b.iter().map(|&x| xm_b[x] + alpha * xc_b[x]).collect();
            let ub: Vec<f64> = b.iter().map(|&x| u[x]).collect();
            // M_qb has as many columns as the span has interface DOFs (14 on the SML).
            if advance {
                let (c, mu) = cols_times2(&g.red.m_qb, &xb, &ub);
                coupling.push(c);
                gu.push(mu.iter().map(|v| v * gamma).collect::<Vec<f64>>());
            } else {
                coupling.push(cols_times(&g.red.m_qb, &xb));
            }
        }
        let mut xq: Vec<Vec<f64>> = self.hq.iter().map(|h| vec![0.0; h.len()]).collect();
        // The spans whose rail-DOF history is formed: those a pole was on in the step
        // just committed (all at set-up and after statics, whose states are complete).
        self.awake = if advance {
            self.occupied.clone()
        } else {
            vec![true; nspans]
        };
        let forces = advance || rho != 0.0;
        let span_group = &self.span_group;
        for (gi, g) in self.groups.iter().enumerate() {
            let (nr, m, k) = (g.red.phi_r.nrows(), g.red.phi_r.ncols(), g.spans.len());
            // Only the loaded spans have modal forces (the others' dot products are 0).
            let (loaded, gm) = if forces {
                g.loaded(&self.committed)
            } else {
                (Vec::new(), Vec::new())
            };
            // The modes in two halves, one per core, each with its own part of p.
            let mid = m / 2;
            let (mut lo, mut hi) = (Vec::with_capacity(k), Vec::with_capacity(k));
            let spans = self
                .committed
                .iter_mut()
                .zip(self.hq.iter_mut())
                .zip(xq.iter_mut().zip(self.dh.iter_mut()))
                .enumerate()
                .filter(|(s, _)| span_group[*s] == gi);
            for (s, ((st, hq), (xq, dh))) in spans {
                let (q0, q1) = st.q.split_at_mut(mid);
                let (v0, v1) = st.qd.split_at_mut(mid);
                let (a0, a1) = st.qdd.split_at_mut(mid);
                let (h0, h1) = hq.split_at_mut(mid);
                let (x0, x1) = xq.split_at_mut(mid);
                let (d0, d1) = dh.split_at_mut(mid);
                let (c0, c1) = coupling[s].as_slice().split_at(mid);
                let (u0, u1) = if advance {
                    gu[s].as_slice().split_at(mid)
                } else {
                    (&[][..], &[][..])
                };
                lo.push(ModeRows::new([q0, v0, a0, h0, x0, d0], c0, u0));
                hi.push(ModeRows::new([q1, v1, a1, h1, x1, d1], c1, u1));
            }
            let awake: Vec<usize> = (0..k).filter(|&c| self.awake[g.spans[c]]).collect();
            let pass = ModePass {
                g,
                gm: &gm,
                loaded: &loaded,
                awake: &awake,
                nm,
                alpha,
                rho,
                advance,
            };
            let ka = awake.len();
            let (mut pm, mut pm_hi) = (AlignedCols::zeros(nr, ka), AlignedCols::zeros(nr, ka));
            crate::two_way::both(
                || pass.run(0, &mut lo, &mut pm),
                || pass.run(mid, &mut hi, &mut pm_hi),
            );
            for (a, &c) in awake.iter().enumerate() {
                let p = &mut self.p[g.spans[c]];
                for ((p, x), y) in p.iter_mut().zip(pm.col(a)).zip(pm_hi.col(a)) {
                    *p = x + y;
                }
            }
        }
        for s in 0..nspans {
            let r = &self.groups[self.span_group[s]].red;
            let b = &self.span_b[s];
            if rho != 0.0 {
                let fb = r
                    .psi_r
                    .tr_mul(&DVector::from_column_slice(&self.committed[s].g));
                for (x, &gx) in b.iter().enumerate() {
                    rhs[gx] += rho * fb[x];
                }
            }
            let (back, gd) = tr_dots2(&r.m_qb, &xq[s], &self.dh[s]);
            for (x, &gx) in b.iter().enumerate() {
                rhs[gx] += back[x] - gamma * gd[x];
            }
        }
        self.ub0 = self.schur.solve(rhs.as_slice());
    }

    /// Loads → rail-DOF forces per span (into the trial states) and interface forces.
    fn gather(&mut self, loads: &[RailLoad]) -> Vec<f64> {
        self.poles
            .update(&self.viaduct, loads.iter().map(|l| (l.side, l.s)));
        let pc = &mut self.poles;
        let mut sums = std::mem::take(&mut pc.sums);
        pc.places
            .sum_loads(|p| [loads[p].fy, loads[p].fz], &mut sums);
        for (&[fy, fz], shape) in sums.iter().zip(&pc.shapes) {
            if let Some((si, ci, cy, cz)) = shape {
                let c = &self.viaduct.rails[*si].carriers[*ci];
                Viaduct::add_load_with(c, cy, cz, fy, fz, &mut self.f);
            }
        }
        pc.sums = sums;
        let before = std::mem::replace(&mut self.occupied, vec![false; self.span_rail.len()]);
        for &(si, ci, ..) in self.poles.shapes.iter().flatten() {
            for &sp in &self.carrier_spans[si][ci] {
                self.occupied[sp] = true;
            }
        }
        for (s, rail) in self.span_rail.iter().enumerate() {
            // No load reaches a span no pole is on: its forces are zero already unless
            // a pole was on it in the last trial.
            if !self.occupied[s] && !before[s] {
                continue;
            }
            for (r, &i) in rail.iter().enumerate() {
                self.trial[s].g[r] = self.f[i];
                self.f[i] = 0.0;
            }
        }
        let fb = self
            .part
            .interface
            .iter()
            .map(|&i| std::mem::replace(&mut self.f[i], 0.0))
            .collect();
        // Loads on DOFs outside the rail sets (none by construction) are dropped here.
        fb
    }

    /// Bring an asleep span's rail-DOF state up to date from its modal state, in one pass
    /// over Φ_r: p = Φ_r D⁻¹ h_q, and the committed um, vm (am) = Φ_r (q, q̇, q̈) +
    /// Ψ_r (u_b, u̇_b, ü_b). These are what its rail-DOF recursions would have carried: each
    /// is that linear map of the modal and interface recursions, from the same start. Its
    /// committed rail forces and correction are zero (no pole was on it).
    fn wake(&mut self, s: usize) {
        let g = &self.groups[self.span_group[s]];
        let (nr, m) = (g.red.phi_r.nrows(), g.red.phi_r.ncols());
        let mut y = AlignedCols::zeros(nr, 4);
        let (ld, k) = (y.ld, &self.committed[s]);
        let mut sv = [0.0; 4 * MAX_BLOCK];
        let mut j = 0;
        while j < m {
            let b = (m - j).min(MAX_BLOCK);
            for q in 0..b {
                let i = j + q;
                sv[4 * q..4 * q + 4].copy_from_slice(&[self.dh[s][i], k.q[i], k.qd[i], k.qdd[i]]);
            }
            axpy_block(
                &g.phi32[j * nr..(j + b) * nr],
                nr,
                &sv[..4 * b],
                y.as_mut_slice(),
                ld,
            );
            j += b;
        }
        let b = &self.span_b[s];
        let iface = |x: &[f64]| &g.red.psi_r * DVector::from_fn(b.len(), |i, _| x[b[i]]);
        let [pu, pv, pa] = [iface(&self.ub[0]), iface(&self.ub[1]), iface(&self.ub[2])];
        self.p[s].copy_from_slice(y.col(0));
        let k = &mut self.committed[s];
        for r in 0..nr {
            k.um[r] = y.col(1)[r] + pu[r];
            k.vm[r] = y.col(2)[r] + pv[r];
            if !self.nm.trapezoidal {
                k.am[r] = y.col(3)[r] + pa[r];
            }
            k.c[r] = 0.0;
        }
        self.awake[s] = true;
    }

    /// The span under a rail point if it is asleep.
    fn asleep_under(&self, side: Side, s: f64) -> Option<(usize, crate::viaduct::RailPoint)> {
        let p = self.viaduct.locate(side, s)?;
        let spans = &self.carrier_spans[side_index(side)][p.carrier];
        spans.iter().find(|&&sp| !self.awake[sp]).map(|&sp| (sp, p))
    }

    /// Rail motion at a point on an asleep span, from its committed modal and interface
    /// state (its rail-DOF values in `xu`, `xv` are not kept while it sleeps).
    fn asleep_rail_state(&self, sp: usize, side: Side, p: crate::viaduct::RailPoint) -> RailState {
        let (g, b) = (&self.groups[self.span_group[sp]], &self.span_b[sp]);
        let nr = g.red.phi_r.nrows();
        let k = &self.committed[sp];
        let motion = |i: usize| -> [f64; 2] {
            let row = (self.part.owner[i] == Some(sp))
                .then(|| g.red.matrices.rail.binary_search(&self.part.local[i]).ok())
                .flatten();
            let Some(r) = row else {
                return [self.xu[i], self.xv[i]];
            };
            let mut out = [0.0; 2];
            for (j, (q, qd)) in k.q.iter().zip(&k.qd).enumerate() {
                let phi = f64::from(g.phi32[j * nr + r]);
                out[0] += phi * q;
                out[1] += phi * qd;
            }
            for (x, &bx) in b.iter().enumerate() {
                out[0] += g.red.psi_r[(r, x)] * self.ub[0][bx];
                out[1] += g.red.psi_r[(r, x)] * self.ub[1][bx];
            }
            out
        };
        let c = &self.viaduct.rails[side_index(side)].carriers[p.carrier];
        let (cy, cz) = c.coefficients(p.xi);
        let [disp, vel] = Viaduct::rail_values_by(c, &cy, &cz, motion);
        let mut st = RailState { disp, vel };
        if let Some(su) = &self.static_u {
            let d0 = self.viaduct.rail_value(side, p, su);
            st.disp[0] += d0[0];
            st.disp[1] += d0[1];
        }
        st
    }

    /// Write the trial rail and interface motion into `xu`, `xv` (the rail DOFs of awake
    /// spans).
    fn scatter(&mut self) {
        for (s, rail) in self.span_rail.iter().enumerate() {
            if !self.awake[s] {
                continue;
            }
            let t = &self.trial[s];
            for (r, &i) in rail.iter().enumerate() {
                self.xu[i] = t.um[r] + t.c[r];
                self.xv[i] = t.vm[r] + (t.c[r] - self.committed[s].c[r]) / self.nm.h;
            }
        }
        for (j, &i) in self.part.interface.iter().enumerate() {
            self.xu[i] = self.ub_trial[0][j];
            self.xv[i] = self.ub_trial[1][j];
        }
    }
}

/// One span's modal rows of a slice of modes, for the commit pass.
struct ModeRows<'a> {
    q: &'a mut [f64],
    qd: &'a mut [f64],
    qdd: &'a mut [f64],
    hq: &'a mut [f64],
    xq: &'a mut [f64],
    dh: &'a mut [f64],
    /// M_qb x_b and (advancing) γ M_qb u_b of these modes.
    coupling: &'a [f64],
    gu: &'a [f64],
}

impl<'a> ModeRows<'a> {
    fn new(rows: [&'a mut [f64]; 6], coupling: &'a [f64], gu: &'a [f64]) -> Self {
        let [q, qd, qdd, hq, xq, dh] = rows;
        ModeRows {
            q,
            qd,
            qdd,
            hq,
            xq,
            dh,
            coupling,
            gu,
        }
    }
}

/// The commit pass over a group's modes (see [`SubstructureStepper::form_history`]).
struct ModePass<'a> {
    g: &'a Group,
    /// The committed rail forces of the group's loaded spans (n_r × loaded), empty when
    /// no modal force is needed.
    gm: &'a [f64],
    /// Positions in the group of the spans in `gm`.
    loaded: &'a [usize],
    /// Positions in the group of the spans whose p is formed (the columns of `pm`).
    awake: &'a [usize],
    nm: Step,
    alpha: f64,
    rho: f64,
    advance: bool,
}

impl ModePass<'_> {
    /// Modes `lo..lo + rows[..].q.len()` of every span of the group; adds their
    /// Φ_r D⁻¹ h_q into `pm` (n_r × awake spans). The modes go in blocks of [`MAX_BLOCK`]: one
    /// kernel call forms a block's modal forces and another adds its columns to p, each
    /// column's arithmetic unchanged (the blocks share loads and keep more independent
    /// sums).
    fn run(&self, lo: usize, rows: &mut [ModeRows<'_>], pm: &mut AlignedCols) {
        let g = self.g;
        let nr = g.red.phi_r.nrows();
        let count = rows.first().map_or(0, |r| r.q.len());
        let (k, kl, ka) = (rows.len(), self.loaded.len(), self.awake.len());
        let mut fl = vec![0.0; MAX_BLOCK * kl];
        let mut dh = vec![0.0; MAX_BLOCK * k];
        let mut dha = vec![0.0; MAX_BLOCK * ka];
        let (ld, y) = (pm.ld, pm.as_mut_slice());
        let mut i0 = 0;
        while i0 < count {
            let b = (count - i0).min(MAX_BLOCK);
            let cols = &g.phi32[(lo + i0) * nr..(lo + i0 + b) * nr];
            if !self.gm.is_empty() {
                dot_block(cols, nr, self.gm, &mut fl[..b * kl]);
            }
            self.modes(lo + i0, i0, b, &fl[..b * kl], rows, &mut dh[..b * k]);
            for q in 0..b {
                for (a, &c) in self.awake.iter().enumerate() {
                    dha[q * ka + a] = dh[q * k + c];
                }
            }
            if ka > 0 {
                axpy_block(cols, nr, &dha[..b * ka], y, ld);
            }
            i0 += b;
        }
    }

    /// Modes j0..j0 + b (rows i0..i0 + b of `rows`) of every span, given their modal
    /// forces on the loaded spans `fl` (mode-major, `loaded.len()` per mode): the
    /// advance, the history h_q and dh[q k + c] = D⁻¹ h_q. Span by span, so each span's
    /// rows are contiguous runs of the block (the per-mode arithmetic is independent of
    /// the order).
    fn modes(
        &self,
        j0: usize,
        i0: usize,
        b: usize,
        fl: &[f64],
        rows: &mut [ModeRows<'_>],
        dh: &mut [f64],
    ) {
        let (g, nm) = (self.g, self.nm);
        let (kl, k) = (self.loaded.len(), rows.len());
        for (c, r) in rows.iter_mut().enumerate() {
            let at = if self.gm.is_empty() {
                None
            } else {
                self.loaded.iter().position(|&l| l == c)
            };
            for q in 0..b {
                let (i, j) = (i0 + q, j0 + q);
                let f = at.map_or(0.0, |x| fl[q * kl + x]);
                if self.advance {
                    let q1 = g.dinv[j] * (f + r.hq[i] - r.gu[i]);
                    let (v1, a1) = nm.update(r.q[i], r.qd[i], r.qdd[i], q1);
                    r.q[i] = q1;
                    r.qd[i] = v1;
                    r.qdd[i] = a1;
                }
                let xm = nm.mass_history(r.q[i], r.qd[i], r.qdd[i]);
                let xc = nm.damping_history(r.q[i], r.qd[i], r.qdd[i]);
                let mut h = xm + g.cq[j] * xc + r.coupling[i];
                if self.rho != 0.0 {
                    h += self.rho * (f - g.red.omega[j] * g.red.omega[j] * r.q[i]);
                }
                r.hq[i] = h;
                r.xq[i] = xm + self.alpha * xc;
                let d = g.dinv[j] * h;
                dh[q * k + c] = d;
                r.dh[i] = d;
            }
        }
    }
}

/// mᵀ x, each column's dot product with independent partial sums (vectorised).
fn tr_dots(m: &DMatrix<f64>, x: &[f64]) -> Vec<f64> {
    let simd = crate::viaduct::kernels::simd_available();
    let n = m.nrows();
    (0..m.ncols())
        .map(|j| dot(simd, &m.as_slice()[j * n..(j + 1) * n], x))
        .collect()
}

/// m x as a sum of m's columns (vectorised axpys; m has few columns and long ones).
fn cols_times(m: &DMatrix<f64>, x: &[f64]) -> Vec<f64> {
    let simd = crate::viaduct::kernels::simd_available();
    let n = m.nrows();
    let mut y = vec![0.0; n];
    for (j, &xj) in x.iter().enumerate() {
        axpy(simd, &mut y, xj, &m.as_slice()[j * n..(j + 1) * n]);
    }
    y
}

/// (m x, m y), one pass over m's columns (each sum in the order of [`cols_times`]).
fn cols_times2(m: &DMatrix<f64>, x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let simd = crate::viaduct::kernels::simd_available();
    let n = m.nrows();
    let (mut ox, mut oy) = (vec![0.0; n], vec![0.0; n]);
    for (j, (&xj, &yj)) in x.iter().zip(y).enumerate() {
        let col = &m.as_slice()[j * n..(j + 1) * n];
        axpy(simd, &mut ox, xj, col);
        axpy(simd, &mut oy, yj, col);
    }
    (ox, oy)
}

/// (mᵀ x, mᵀ y), one pass over each column of m.
fn tr_dots2(m: &DMatrix<f64>, x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let simd = crate::viaduct::kernels::simd_available();
    let n = m.nrows();
    (0..m.ncols())
        .map(|j| dot2(simd, &m.as_slice()[j * n..(j + 1) * n], x, y))
        .unzip()
}

/// H g and R g (n_r × k each, column-major; R g zero without the static correction) for
/// the k columns of `gm`. Each core takes the matrix columns that hold half the entries
/// of H and R.
fn loaded_products(g: &Group, gm: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let nr = g.h.n();
    let len = gm.len();
    let g32: Vec<f32> = match g.r32 {
        Some(_) => gm.iter().map(|&x| x as f32).collect(),
        None => Vec::new(),
    };
    let js = g.h.half_split();
    // Outputs on 64-byte boundaries (the kernels' stores are then aligned).
    let part = |cols: std::ops::Range<usize>| {
        let mut oh = AlignedVec::<f64>::zeros(len);
        g.h.add_mul_cols_wide(cols.clone(), gm, oh.as_mut_slice());
        let mut o32 = AlignedVec::<f32>::zeros(if g.r32.is_some() { len } else { 0 });
        if let Some(r32) = &g.r32 {
            r32.add_mul_cols(cols, &g32, o32.as_mut_slice());
        }
        (oh, o32)
    };
    let (mut first, mut second) = (None, None);
    crate::two_way::both(|| first = Some(part(0..js)), || second = Some(part(js..nr)));
    let ((oh1, a32), (oh2, b32)) = (
        first.expect("both halves ran"),
        second.expect("both halves ran"),
    );
    let oh: Vec<f64> = oh1
        .as_slice()
        .iter()
        .zip(oh2.as_slice())
        .map(|(a, b)| a + b)
        .collect();
    let mut oc = vec![0.0; len];
    if g.r32.is_some() {
        for ((o, a), b) in oc.iter_mut().zip(a32.as_slice()).zip(b32.as_slice()) {
            *o = f64::from(*a) + f64::from(*b);
        }
    }
    (oh, oc)
}

impl Stepper for SubstructureStepper {
    fn dt(&self) -> f64 {
        self.nm.h
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn trial(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let fb = self.gather(loads);
        for s in 0..self.awake.len() {
            if self.occupied[s] && !self.awake[s] {
                self.wake(s);
            }
        }
        self.fb.clone_from(&fb);
        let nb = fb.len();
        let mut zb = DVector::from_vec(fb);
        let nm = self.nm;
        // Per group: H g and R g for all its spans (n_r × k each, column-major), from the
        // loaded spans' columns only (about 3 of 5 over a train's crossing); each
        // column's arithmetic does not depend on the others', so skipping changes no
        // result.
        let mut outs: Vec<(Vec<f64>, Vec<f64>)> = Vec::with_capacity(self.groups.len());
        for g in &self.groups {
            let nr = g.h.n();
            let k = g.spans.len();
            let (loaded, gm) = g.loaded(&self.trial);
            let (mut oh, mut oc) = (vec![0.0; nr * k], vec![0.0; nr * k]);
            if !loaded.is_empty() {
                let (h, c) = loaded_products(g, &gm);
                for (a, &c0) in loaded.iter().enumerate() {
                    oh[c0 * nr..(c0 + 1) * nr].copy_from_slice(&h[a * nr..(a + 1) * nr]);
                    oc[c0 * nr..(c0 + 1) * nr].copy_from_slice(&c[a * nr..(a + 1) * nr]);
                }
                for (a, &c0) in loaded.iter().enumerate() {
                    let zt = tr_dots(&g.z, &gm[a * nr..(a + 1) * nr]);
                    for (x, &gx) in self.span_b[g.spans[c0]].iter().enumerate() {
                        zb[gx] += zt[x];
                    }
                }
            }
            outs.push((oh, oc));
        }
        let ub = self.schur.solve(zb.as_slice());
        for j in 0..nb {
            let u1 = self.ub0[j] + ub[j];
            let (v1, a1) = self
                .nm
                .update(self.ub[0][j], self.ub[1][j], self.ub[2][j], u1);
            self.ub_trial[0][j] = u1;
            self.ub_trial[1][j] = v1;
            self.ub_trial[2][j] = a1;
        }
        for (g, (oh, oc)) in self.groups.iter().zip(&outs) {
            let nr = g.h.n();
            for (c, &s) in g.spans.iter().enumerate() {
                if !self.awake[s] {
                    continue;
                }
                let b = &self.span_b[s];
                let ubl: Vec<f64> = b.iter().map(|&x| self.ub_trial[0][x]).collect();
                let zu = cols_times(&g.z, &ubl);
                let (t, k) = (&mut self.trial[s], &self.committed[s]);
                for r in 0..nr {
                    let um = oh[c * nr + r] + self.p[s][r] + zu[r];
                    t.vm[r] = nm.velocity(k.um[r], k.vm[r], k.am[r], um);
                    if !nm.trapezoidal {
                        t.am[r] = nm.update(k.um[r], k.vm[r], k.am[r], um).1;
                    }
                    t.um[r] = um;
                    t.c[r] = oc[c * nr + r];
                }
            }
        }
        self.scatter();
        Ok(())
    }

    fn commit(&mut self) {
        // The trial's rail forces and rail-DOF motion become the committed ones; the
        // modal coordinates are the committed ones already (trials do not move them) and
        // `form_history` advances them. An asleep span has no rail-DOF motion to take.
        for (s, (t, k)) in self.trial.iter().zip(self.committed.iter_mut()).enumerate() {
            std::mem::swap(&mut k.g2, &mut k.g1);
            std::mem::swap(&mut k.g1, &mut k.g);
            k.g.copy_from_slice(&t.g);
            if self.awake[s] {
                k.um.copy_from_slice(&t.um);
                k.vm.copy_from_slice(&t.vm);
                k.am.copy_from_slice(&t.am);
                k.c.copy_from_slice(&t.c);
            }
        }
        self.ub.clone_from(&self.ub_trial);
        self.time += self.nm.h;
        self.form_history(true);
    }

    fn set_static(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let fb = self.gather(loads);
        self.fb.clone_from(&fb);
        let mut rb = DVector::from_vec(fb);
        for s in 0..self.trial.len() {
            let r = self.red(s);
            let g = DVector::from_column_slice(&self.trial[s].g);
            let back = r.psi_r.tr_mul(&g);
            for (x, &gx) in self.span_b[s].iter().enumerate() {
                rb[gx] += back[x];
            }
        }
        let ub = if rb.is_empty() {
            rb
        } else {
            nalgebra::Cholesky::new(self.k_bb.clone())
                .ok_or(ViaductError::NotPositiveDefinite {
                    what: "the interface stiffness of the substructured viaduct",
                })?
                .solve(&rb)
        };
        // Every span's state is formed below.
        self.awake.iter_mut().for_each(|a| *a = true);
        for s in 0..self.trial.len() {
            let group = &self.groups[self.span_group[s]];
            let (g, phi_r) = (group.red.clone(), &group.phi_r());
            let b = &self.span_b[s];
            let ubl = DVector::from_fn(b.len(), |x, _| ub[b[x]]);
            let t = &mut self.trial[s];
            let gv = DVector::from_column_slice(&t.g);
            let fq = phi_r.tr_mul(&gv);
            for j in 0..t.q.len() {
                t.q[j] = fq[j] / (g.omega[j] * g.omega[j]);
                t.qd[j] = 0.0;
                t.qdd[j] = 0.0;
            }
            let um = phi_r * DVector::from_column_slice(&t.q) + &g.psi_r * ubl;
            t.um.copy_from_slice(um.as_slice());
            t.vm.iter_mut().for_each(|x| *x = 0.0);
            t.am.iter_mut().for_each(|x| *x = 0.0);
            if self.options.static_correction {
                t.c.copy_from_slice((&g.resid * &gv).as_slice());
            }
            t.g1.clone_from(&t.g);
            t.g2.clone_from(&t.g);
        }
        self.ub = [
            ub.as_slice().to_vec(),
            vec![0.0; ub.len()],
            vec![0.0; ub.len()],
        ];
        self.ub_trial.clone_from(&self.ub);
        self.committed.clone_from(&self.trial);
        self.scatter();
        self.form_history(false);
        Ok(())
    }

    fn rail_state(&self, side: Side, s: f64) -> RailState {
        if let Some((sp, p)) = self.asleep_under(side, s) {
            return self.asleep_rail_state(sp, side, p);
        }
        self.viaduct
            .rail_motion(side, s, [&self.xu, &self.xv], self.static_u.as_deref())
    }

    fn rail_states(&self, points: &[(Side, f64)], out: &mut Vec<RailState>) {
        out.clear();
        let same = points.len() == self.poles.key.len()
            && points
                .iter()
                .zip(&self.poles.key)
                .all(|(&(a, s), &(b, t))| a == b && s.to_bits() == t);
        if !same || self.static_u.is_some() {
            out.extend(points.iter().map(|&(side, s)| self.rail_state(side, s)));
            return;
        }
        let shapes = &self.poles.shapes;
        self.poles.places.read(
            |p| match &shapes[p] {
                None => RailState::default(),
                Some((si, ci, cy, cz)) => {
                    let c = &self.viaduct.rails[*si].carriers[*ci];
                    let [disp, vel] = Viaduct::rail_values_with(c, cy, cz, [&self.xu, &self.xv]);
                    RailState { disp, vel }
                }
            },
            out,
        );
    }

    fn probe(&self, rows: &ProbeRows) -> ProbeState {
        let h = self.nm.h;
        let simd = crate::viaduct::kernels::simd_available();
        let mut st = ProbeState::default();
        for (d, row) in rows.rows.iter().enumerate() {
            for &(i, w) in row {
                let l = self.part.local[i];
                let Some(s) = self.part.owner[i] else {
                    st.disp[d] += w * self.ub[0][l];
                    st.vel[d] += w * self.ub[1][l];
                    st.acc[d] += w * self.ub[2][l];
                    continue;
                };
                let c = &self.committed[s];
                let b = &self.span_b[s];
                let pd = self.probe_dof(s, l);
                let iface = |x: &[f64]| (0..b.len()).map(|k| pd.psi[k] * x[b[k]]).sum::<f64>();
                let (q, qd, qdd) = dot3(simd, &pd.phi, &c.q, &c.qd, &c.qdd);
                st.disp[d] += w * (q + iface(&self.ub[0]));
                st.vel[d] += w * (qd + iface(&self.ub[1]));
                st.acc[d] += w * (qdd + iface(&self.ub[2]));
                // The correction is the quasi-static response of the modes above the
                // cut-off: its displacement and (backward-difference) velocity count; its
                // acceleration, a second difference of R g, is left out — it grows as 1/h²
                // on the kinks of moving loads (coarse shell span, 48 moving poles: peak
                // girder midspan az 1.56 / 1.95 / 4.05 m/s² at
                // 2e-4 / 1e-4 / 5e-5 s with it, 1.64 / 1.78 / 1.80 without).
                if self.options.static_correction {
                    let (c0, c1) = dot2(simd, &pd.resid, &c.g, &c.g1);
                    st.disp[d] += w * c0;
                    st.vel[d] += w * (c0 - c1) / h;
                }
            }
        }
        if let Some(su) = &self.static_u {
            let s0 = rows.eval(su);
            st.disp.iter_mut().zip(s0).for_each(|(a, b)| *a += b);
        }
        st
    }
}
