//! Newmark average-acceleration integrator (β = 1/4, γ = 1/2) for M ü + C u̇ + K u = f,
//! with the effective stiffness factored once (skyline LDLᵀ) and allocation-free steps.
//! Unconditionally stable and energy-conserving for a linear undamped system.

use crate::train::error::TrainResult;
use crate::train::multibody::csr::Csr;
use crate::train::multibody::skyline::Skyline;
use nalgebra::DMatrix;

/// Displacements, velocities and accelerations of all DOFs.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    pub u: Vec<f64>,
    pub v: Vec<f64>,
    pub a: Vec<f64>,
}

impl BodyState {
    pub fn zeros(n: usize) -> Self {
        Self {
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
        }
    }

    pub fn is_finite(&self) -> bool {
        self.u
            .iter()
            .chain(&self.v)
            .chain(&self.a)
            .all(|x| x.is_finite())
    }
}

#[derive(Debug, Clone)]
pub struct Newmark {
    pub dt: f64,
    /// Explicit central difference (β = 0, γ = ½) instead of average acceleration:
    /// `keff` then holds M, and K, C act on the predicted state.
    explicit: Option<(Csr, Csr)>,
    c: [f64; 6],
    gamma: f64,
    keff: Skyline,
    m: Csr,
    d: Csr,
    tmp: Vec<f64>,
    rhs_base: Vec<f64>,
}

impl Newmark {
    pub fn new(m: &DMatrix<f64>, c: &DMatrix<f64>, k: &DMatrix<f64>, dt: f64) -> TrainResult<Self> {
        let (beta, gamma) = (0.25, 0.5);
        let a0 = 1.0 / (beta * dt * dt);
        let a1 = gamma / (beta * dt);
        let coef = [
            a0,
            a1,
            1.0 / (beta * dt),
            1.0 / (2.0 * beta) - 1.0,
            gamma / beta - 1.0,
            0.5 * dt * (gamma / beta - 2.0),
        ];
        let keff = k + c * a1 + m * a0;
        let n = m.nrows();
        Ok(Self {
            dt,
            explicit: None,
            c: coef,
            gamma,
            keff: Skyline::factor(&keff)?,
            m: Csr::from_dense(m),
            d: Csr::from_dense(c),
            tmp: vec![0.0; n],
            rhs_base: vec![0.0; n],
        })
    }

    /// The explicit central-difference scheme (β = 0, γ = ½) for comparison with the
    /// source (ABAQUS/Explicit): u₁ = u + h v + h²/2 a, a₁ = M⁻¹(F₁ − K u₁ − C v½),
    /// v½ = v + h/2 a (damping lagged half a step), v₁ = v½ + h/2 a₁. Conditionally
    /// stable: h < 2/ω_max.
    pub fn new_explicit(
        m: &DMatrix<f64>,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
        dt: f64,
    ) -> TrainResult<Self> {
        let n = m.nrows();
        Ok(Self {
            dt,
            explicit: Some((Csr::from_dense(k), Csr::from_dense(c))),
            c: [0.0; 6],
            gamma: 0.5,
            keff: Skyline::factor(m)?,
            m: Csr::from_dense(m),
            d: Csr::from_dense(c),
            tmp: vec![0.0; n],
            rhs_base: vec![0.0; n],
        })
    }

    /// Prepare a step from state `s` with the load `load` at t + dt that does not depend
    /// on the iteration (gravity/preload, external loads).
    pub fn begin(&mut self, s: &BodyState, load: &[f64]) {
        if let Some((k, c)) = &self.explicit {
            // rhs_base = F_static − K u₁ − C v½ with the predicted u₁, v½.
            let h = self.dt;
            self.rhs_base.copy_from_slice(load);
            for i in 0..s.u.len() {
                self.tmp[i] = -(s.u[i] + h * s.v[i] + 0.5 * h * h * s.a[i]);
            }
            k.mul_add_into(&self.tmp, &mut self.rhs_base);
            for i in 0..s.u.len() {
                self.tmp[i] = -(s.v[i] + 0.5 * h * s.a[i]);
            }
            c.mul_add_into(&self.tmp, &mut self.rhs_base);
            return;
        }
        let [a0, a1, a2, a3, a4, a5] = self.c;
        self.rhs_base.copy_from_slice(load);
        for i in 0..s.u.len() {
            self.tmp[i] = a0 * s.u[i] + a2 * s.v[i] + a3 * s.a[i];
        }
        self.m.mul_add_into(&self.tmp, &mut self.rhs_base);
        for i in 0..s.u.len() {
            self.tmp[i] = a1 * s.u[i] + a4 * s.v[i] + a5 * s.a[i];
        }
        self.d.mul_add_into(&self.tmp, &mut self.rhs_base);
    }

    /// Trial state at t + dt for the extra generalised load `extra` (e.g. pole forces).
    pub fn solve(&mut self, s: &BodyState, extra: &[f64], out: &mut BodyState) {
        if self.explicit.is_some() {
            let h = self.dt;
            for i in 0..s.u.len() {
                out.a[i] = self.rhs_base[i] + extra[i];
            }
            self.keff.solve_in_place(&mut out.a);
            for i in 0..s.u.len() {
                out.u[i] = s.u[i] + h * s.v[i] + 0.5 * h * h * s.a[i];
                out.v[i] = s.v[i] + 0.5 * h * (s.a[i] + out.a[i]);
            }
            return;
        }
        let [a0, _, a2, a3, _, _] = self.c;
        for i in 0..s.u.len() {
            out.u[i] = self.rhs_base[i] + extra[i];
        }
        self.keff.solve_in_place(&mut out.u);
        let (dt, g) = (self.dt, self.gamma);
        for i in 0..s.u.len() {
            let a = a0 * (out.u[i] - s.u[i]) - a2 * s.v[i] - a3 * s.a[i];
            out.a[i] = a;
            out.v[i] = s.v[i] + dt * ((1.0 - g) * s.a[i] + g * a);
        }
    }

    pub fn profile(&self) -> usize {
        self.keff.profile()
    }
}
