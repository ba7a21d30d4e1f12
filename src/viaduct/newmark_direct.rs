//! Direct implicit Newmark on the full sparse system, in the scheme of
//! [`StepOptions::scheme`] (average acceleration by default; HHT-α, generalised-α).
//!
//! K_eff = K + c_d C + c_m M (average acceleration: K + (2/h) C + (4/h²) M) is constant: factored once (sparse Cholesky) and reused
//! by every trial. The history part of the right-hand side depends only on the committed
//! state, so it is formed once per step, at commit ([`History`]: one pass over M). On a
//! long viaduct the solves are windowed ([`WindowSolver`]): the first trial of a step as
//! two halves on two threads, and every further trial — which changes only the pole
//! loads — as a correction on a window around the train.

use super::dof_position::dof_arc_lengths;
use super::error::ViaductError;
use super::factor::Factor;
use super::history::History;
use super::pole_weights::PoleWeights;
use super::probe::{ProbeRows, ProbeState};
use super::rail_map::{RailLoad, RailState};
use super::sparse::SymCsc;
use super::stepper::{StepOptions, Stepper};
use super::structure::Viaduct;
use super::weights_ahead::WeightsAhead;
use super::window_solver::WindowSolver;
use crate::integrator::Step;
use crate::track::Side;
use std::sync::Arc;

/// Displacement, velocity, acceleration (reduced DOFs).
#[derive(Debug, Clone)]
struct State {
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

impl State {
    /// (u, v, a) as slices of one length.
    fn slices(&self) -> [&[f64]; 3] {
        let n = self.u.len();
        [&self.u, &self.v[..n], &self.a[..n]]
    }

    fn zero(n: usize) -> Self {
        Self {
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }
}

/// What the step's trials solved so far.
#[derive(Debug, Clone)]
struct Solved {
    /// Right-hand side of the first trial (history + its pole loads).
    b: Vec<f64>,
    /// Pole loads (fy, fz) and displacements of the first trial: the base of the
    /// corrections.
    loads: Vec<[f64; 2]>,
    u: Vec<f64>,
    /// Whether the current trial is a correction (its load change is in `df`).
    corrected: bool,
}

/// The direct integrator.
#[derive(Debug, Clone)]
pub struct DirectNewmark {
    viaduct: Arc<Viaduct>,
    nm: Step,
    factor: Factor,
    committed: State,
    trial: State,
    history: Vec<f64>,
    former: History,
    static_u: Option<Arc<[f64]>>,
    time: f64,
    poles: PoleWeights,
    /// The next step's weights, built ahead on the helper ([`Stepper::prepare_ahead`]).
    ahead: WeightsAhead,
    /// The pole positions the weights are rebuilt for (kept: no allocation per step).
    points: Vec<(Side, f64)>,
    windows: Option<WindowSolver>,
    /// This step's trials (none yet: `None`).
    solved: Option<Solved>,
    /// The last step's `solved`, kept for its buffers.
    spare: Option<Solved>,
    /// Work vectors: the load change of a correction; the global solve's solution.
    df: Vec<f64>,
    du: Vec<f64>,
    /// The committed step's nodal loads F₀, for a weighted scheme's ρ F₀ (empty otherwise).
    previous: Vec<f64>,
}

impl DirectNewmark {
    pub fn new(viaduct: Arc<Viaduct>, options: StepOptions) -> Result<Self, ViaductError> {
        options.validate()?;
        let n = viaduct.n_dofs();
        let nm = options.scheme.step(options.dt);
        let (cd, cm) = (nm.damping_coefficient(), nm.mass_coefficient());
        let keff = SymCsc::combine(&[(&viaduct.k, 1.0), (&viaduct.c, cd), (&viaduct.m, cm)]);
        let factor = keff.cholesky("the effective stiffness K + 2C/h + 4M/h²")?;
        let windows = match dof_arc_lengths(&viaduct) {
            Some(s) if options.windows => WindowSolver::new(keff, s, &factor)?,
            _ => None,
        };
        let static_u = if options.self_weight {
            Some(Arc::from(viaduct.static_response(&[], true)?))
        } else {
            None
        };
        let former = History::new(&viaduct.m, &viaduct.c_springs, viaduct.alpha, viaduct.beta);
        let mut s = Self {
            viaduct,
            nm,
            factor,
            committed: State::zero(n),
            trial: State::zero(n),
            history: vec![0.0; n],
            former,
            static_u,
            time: 0.0,
            poles: PoleWeights::default(),
            ahead: WeightsAhead::default(),
            points: Vec::new(),
            windows,
            solved: None,
            spare: None,
            df: vec![0.0; n],
            du: vec![0.0; n],
            previous: if nm.previous != 0.0 {
                vec![0.0; n]
            } else {
                Vec::new()
            },
        };
        s.form_history();
        Ok(s)
    }

    /// The viaduct being integrated.
    pub fn viaduct(&self) -> &Viaduct {
        &self.viaduct
    }

    /// Whether the solves are windowed (and the margin, m).
    pub fn window_margin(&self) -> Option<f64> {
        self.windows.as_ref().map(|w| w.margin)
    }

    /// The history part of the next step's right-hand side, from the committed state.
    fn form_history(&mut self) {
        let c = &self.committed;
        let solved = self.solved.as_ref().map(|s| {
            let db = s.corrected.then_some(self.df.as_slice());
            (s.b.as_slice(), db)
        });
        self.former.form(
            &self.nm,
            [&c.u, &c.v, &c.a],
            solved,
            &self.viaduct.k,
            &mut self.history,
        );
        let rho = self.nm.previous;
        for (h, f) in self.history.iter_mut().zip(&self.previous) {
            *h += rho * f;
        }
    }

    /// F₀ of a weighted scheme from the step's solves: b − history (+ the correction).
    fn keep_loads(&mut self) {
        let Some(s) = self.solved.as_ref().filter(|_| !self.previous.is_empty()) else {
            return;
        };
        for (i, f) in self.previous.iter_mut().enumerate() {
            *f = s.b[i] - self.history[i] + if s.corrected { self.df[i] } else { 0.0 };
        }
    }

    /// The first trial of a step: the full solve.
    fn first_trial(&mut self, loads: &[RailLoad]) {
        // A further full trial of this step (no windows: every trial is one) reads the
        // history again.
        let again = self.solved.is_some();
        // The last step's buffers, reused (no allocation per step).
        let (mut b, mut kept, mut first_u) = self
            .solved
            .take()
            .or_else(|| self.spare.take())
            .map(|s| (s.b, s.loads, s.u))
            .unwrap_or_default();
        let once = self.windows.is_some() && !again;
        if once && self.previous.is_empty() && b.len() == self.history.len() {
            // The only full trial of the step: the commit writes every row of the next
            // history, and nothing reads this one after it becomes the right-hand side
            // (a weighted scheme's F₀ does: copied then), so the buffers trade places
            // instead of copying.
            std::mem::swap(&mut b, &mut self.history);
        } else {
            b.clear();
            b.extend_from_slice(&self.history);
        }
        self.poles.add_loads(|p| [loads[p].fy, loads[p].fz], &mut b);
        let (nm, c, t) = (self.nm, &self.committed, &mut self.trial);
        let [cu, cv, ca] = c.slices();
        // By value and on slices of one length: the per-DOF update keeps the step's
        // coefficients in registers (through a reference they would be reloaded after
        // every store of the solve's outputs) and checks one bound, not three.
        let state = move |i: usize, u1: f64| {
            let (v1, a1) = nm.update(cu[i], cv[i], ca[i], u1);
            [u1, v1, a1]
        };
        match &mut self.windows {
            Some(w) => w.solve_full(&b, [&mut t.u, &mut t.v, &mut t.a], state),
            None => {
                let mut x = std::mem::take(&mut self.du);
                x.clone_from(&b);
                self.factor.solve_in_place(&mut x);
                for (i, &u1) in x.iter().enumerate() {
                    [t.u[i], t.v[i], t.a[i]] = state(i, u1);
                }
                self.du = x;
            }
        }
        if self.windows.is_some() {
            first_u.clone_from(&self.trial.u);
        }
        kept.clear();
        kept.extend(loads.iter().map(|l| [l.fy, l.fz]));
        self.solved = Some(Solved {
            b,
            loads: kept,
            u: first_u,
            corrected: false,
        });
    }

    /// A further trial of the step: only the pole loads changed, so the displacement is the
    /// first trial's plus K_eff⁻¹ (load change), solved on the window around the train.
    fn correct(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let solved = self.solved.as_mut().expect("checked by the caller");
        let df = &mut self.df;
        df.iter_mut().for_each(|x| *x = 0.0);
        let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
        for (p, l) in loads.iter().enumerate() {
            if self.poles.located(p) {
                (a, b) = (a.min(l.s), b.max(l.s));
            }
        }
        let before = &solved.loads;
        self.poles.add_loads(
            |p| [loads[p].fy - before[p][0], loads[p].fz - before[p][1]],
            df,
        );
        solved.corrected = true;
        if a > b {
            return Ok(()); // no pole on the viaduct: the first trial stands
        }
        let w = self.windows.as_mut().expect("checked by the caller");
        let (nm, c, t) = (self.nm, &self.committed, &mut self.trial);
        let [cu, cv, ca] = c.slices();
        let u1 = &solved.u[..cu.len()];
        // As in `first_trial`.
        let state = move |i: usize, du: f64| {
            let u = u1[i] + du;
            let (v, acc) = nm.update(cu[i], cv[i], ca[i], u);
            [u, v, acc]
        };
        w.solve_local((a, b), df, [&mut t.u, &mut t.v, &mut t.a], state)
    }

    /// The state reads see: the step's last trial, or the committed state before one.
    fn current(&self) -> &State {
        if self.solved.is_some() {
            &self.trial
        } else {
            &self.committed
        }
    }

    fn with_static(&self, rows: &ProbeRows, x: &[f64]) -> [f64; 6] {
        let mut d = rows.eval(x);
        if let Some(su) = &self.static_u {
            let s = rows.eval(su);
            d.iter_mut().zip(s).for_each(|(a, b)| *a += b);
        }
        d
    }
}

impl Stepper for DirectNewmark {
    fn dt(&self) -> f64 {
        self.nm.h
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn trial(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let at = || loads.iter().map(|l| (l.side, l.s));
        if !self.poles.matches(at()) && !self.ahead.take_if_built_for(&mut self.poles, at()) {
            let su = self.static_u.as_deref();
            self.points.clear();
            self.points.extend(at());
            self.poles.rebuild(&self.viaduct, su, &self.points);
        }
        let same_step = self
            .solved
            .as_ref()
            .is_some_and(|s| s.loads.len() == loads.len());
        if same_step && self.windows.is_some() {
            self.correct(loads)
        } else {
            // Without windows every trial is a full solve.
            self.first_trial(loads);
            Ok(())
        }
    }

    fn commit(&mut self) {
        // The old committed state becomes the next trial's buffer: every first trial
        // writes all of it, and reads go to `current()` meanwhile.
        std::mem::swap(&mut self.committed, &mut self.trial);
        self.time += self.nm.h;
        self.keep_loads();
        self.form_history();
        self.spare = self.solved.take();
    }

    fn set_static(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let n = self.viaduct.n_dofs();
        self.committed = State::zero(n);
        self.committed.u = self.viaduct.static_response(loads, false)?;
        self.trial = self.committed.clone();
        self.solved = None;
        if !self.previous.is_empty() {
            self.previous.iter_mut().for_each(|f| *f = 0.0);
            self.viaduct.add_loads(loads, &mut self.previous);
        }
        self.form_history();
        Ok(())
    }

    fn rail_state(&self, side: Side, s: f64) -> RailState {
        let now = self.current();
        self.viaduct
            .rail_motion(side, s, [&now.u, &now.v], self.static_u.as_deref())
    }

    fn rail_states(&self, points: &[(Side, f64)], out: &mut Vec<RailState>) {
        out.clear();
        if !self.poles.matches(points.iter().copied()) {
            out.extend(points.iter().map(|&(side, s)| self.rail_state(side, s)));
            return;
        }
        let now = self.current();
        self.poles.read_states(|p| self.pole_state(p, now), out);
    }

    fn prepare_ahead(&mut self, points: &[(Side, f64)]) -> Option<Box<dyn FnOnce() + Send>> {
        Some(self.ahead.job(&self.viaduct, &self.static_u, points))
    }

    fn probe(&self, rows: &ProbeRows) -> ProbeState {
        ProbeState {
            disp: self.with_static(rows, &self.current().u),
            vel: rows.eval(&self.current().v),
            acc: rows.eval(&self.current().a),
        }
    }
}

impl DirectNewmark {
    /// Rail motion at pole `p` (its cached weights) in the state `now`.
    fn pole_state(&self, p: usize, now: &State) -> RailState {
        let Some(([mut disp, vel], d0)) = self.poles.read(p, &now.u, &now.v) else {
            return RailState::default();
        };
        if self.static_u.is_some() {
            disp[0] += d0[0];
            disp[1] += d0[1];
        }
        RailState { disp, vel }
    }
}
