//! Direct implicit Newmark (average acceleration) on the full sparse system.
//!
//! K_eff = K + (2/h) C + (4/h²) M is constant: factored once (sparse Cholesky) and reused
//! by every trial. The history part of the right-hand side depends only on the committed
//! state, so it is formed once per step, at commit.

use super::error::ViaductError;
use super::pole_weights::PoleWeights;
use super::probe::{ProbeRows, ProbeState};
use super::rail_map::{RailLoad, RailState};
use super::sparse::{Factor, SymCsc};
use super::stepper::{Newmark, StepOptions, Stepper};
use super::structure::Viaduct;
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
    fn zero(n: usize) -> Self {
        Self {
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }
}

/// The direct integrator.
#[derive(Debug, Clone)]
pub struct DirectNewmark {
    viaduct: Arc<Viaduct>,
    nm: Newmark,
    factor: Factor,
    committed: State,
    trial: State,
    history: Vec<f64>,
    static_u: Option<Vec<f64>>,
    time: f64,
    /// M and C on one pattern, for the fused history product.
    mc: (SymCsc, SymCsc),
    /// Work vectors of [`Self::form_history`] (no allocation per step).
    work: [Vec<f64>; 2],
    poles: PoleWeights,
}

impl DirectNewmark {
    pub fn new(viaduct: Arc<Viaduct>, options: StepOptions) -> Result<Self, ViaductError> {
        options.validate()?;
        let n = viaduct.n_dofs();
        let nm = Newmark::new(options.dt);
        let keff = SymCsc::combine(&[(&viaduct.k, 1.0), (&viaduct.c, nm.a1), (&viaduct.m, nm.a0)]);
        let factor = keff.cholesky("the effective stiffness K + 2C/h + 4M/h²")?;
        let static_u = if options.self_weight {
            Some(viaduct.static_response(&[], true)?)
        } else {
            None
        };
        let mc = SymCsc::on_union(&viaduct.m, &viaduct.c);
        let mut s = Self {
            viaduct,
            nm,
            factor,
            committed: State::zero(n),
            trial: State::zero(n),
            history: vec![0.0; n],
            static_u,
            time: 0.0,
            mc,
            work: [vec![0.0; n], vec![0.0; n]],
            poles: PoleWeights::default(),
        };
        s.form_history();
        Ok(s)
    }

    /// The viaduct being integrated.
    pub fn viaduct(&self) -> &Viaduct {
        &self.viaduct
    }

    /// M(a0 u + a2 v + a) + C(a1 u + v) from the committed state.
    fn form_history(&mut self) {
        let n = self.viaduct.n_dofs();
        let c = &self.committed;
        let nm = self.nm;
        let [xm, xc] = &mut self.work;
        xm.clear();
        xm.extend((0..n).map(|i| nm.a0 * c.u[i] + nm.a2 * c.v[i] + c.a[i]));
        xc.clear();
        xc.extend((0..n).map(|i| nm.a1 * c.u[i] + c.v[i]));
        SymCsc::mul_pair(&self.mc.0, &self.mc.1, xm, xc, &mut self.history);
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
        // Reuse the trial displacement buffer as the right-hand side (no allocation).
        let mut rhs = std::mem::take(&mut self.trial.u);
        rhs.clear();
        rhs.extend_from_slice(&self.history);
        if !self.poles.matches(loads.iter().map(|l| (l.side, l.s))) {
            let su = self.static_u.as_deref();
            self.poles
                .rebuild(&self.viaduct, su, loads.iter().map(|l| (l.side, l.s)));
        }
        for (p, l) in loads.iter().enumerate() {
            self.poles.add_load(p, l.fy, l.fz, &mut rhs);
        }
        self.factor.solve_in_place(&mut rhs);
        let c = &self.committed;
        let t = &mut self.trial;
        for (i, &u1) in rhs.iter().enumerate() {
            let (v1, a1) = self.nm.update(c.u[i], c.v[i], c.a[i], u1);
            t.v[i] = v1;
            t.a[i] = a1;
        }
        t.u = rhs;
        Ok(())
    }

    fn commit(&mut self) {
        std::mem::swap(&mut self.committed, &mut self.trial);
        self.trial.clone_from(&self.committed);
        self.time += self.nm.h;
        self.form_history();
    }

    fn set_static(&mut self, loads: &[RailLoad]) -> Result<(), ViaductError> {
        let n = self.viaduct.n_dofs();
        self.committed = State::zero(n);
        self.committed.u = self.viaduct.static_response(loads, false)?;
        self.trial = self.committed.clone();
        self.form_history();
        Ok(())
    }

    fn rail_state(&self, side: Side, s: f64) -> RailState {
        let Some(p) = self.viaduct.locate(side, s) else {
            return RailState::default();
        };
        let mut disp = self.viaduct.rail_value(side, p, &self.trial.u);
        if let Some(su) = &self.static_u {
            let d0 = self.viaduct.rail_value(side, p, su);
            disp[0] += d0[0];
            disp[1] += d0[1];
        }
        RailState {
            disp,
            vel: self.viaduct.rail_value(side, p, &self.trial.v),
        }
    }

    fn rail_states(&self, points: &[(Side, f64)], out: &mut Vec<RailState>) {
        out.clear();
        if !self.poles.matches(points.iter().copied()) {
            out.extend(points.iter().map(|&(side, s)| self.rail_state(side, s)));
            return;
        }
        out.extend((0..self.poles.len()).map(|p| {
            if !self.poles.located(p) {
                return RailState::default();
            }
            let [mut disp, vel] = self.poles.values(p, &self.trial.u, &self.trial.v);
            if self.static_u.is_some() {
                let d0 = self.poles.static_disp(p);
                disp[0] += d0[0];
                disp[1] += d0[1];
            }
            RailState { disp, vel }
        }));
    }

    fn probe(&self, rows: &ProbeRows) -> ProbeState {
        ProbeState {
            disp: self.with_static(rows, &self.trial.u),
            vel: rows.eval(&self.trial.v),
            acc: rows.eval(&self.trial.a),
        }
    }
}
