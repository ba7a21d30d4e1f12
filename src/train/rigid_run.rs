//! Nonlinear time simulation of a train on a rigid but irregular guideway: the coupled
//! step of [`Train`] with a rail that does not move. Poles are at s = s0 + v t + x_p.
//!
//! Each step iterates body solve → gaps → coil/controller update until the gaps change
//! by less than `tolerance` (the magnet force depends on the gap through the flux and
//! the controller's ḣ term). The irregularity rate is a centred difference over one
//! step of travel, so a stepped (stator) irregularity enters the Kd term consistently.

use crate::track::alignment::Side;
use crate::train::error::{TrainError, TrainResult};
use crate::train::train::Train;
use serde::{Deserialize, Serialize};

/// Rail irregularity: deviation (dy, dz) of the rail face of one side from its nominal
/// position at arc length s, m (positive left / up). Any `Fn(Side, f64) -> (f64, f64)`
/// is one.
pub trait Irregularity {
    fn at(&self, side: Side, s: f64) -> (f64, f64);
}

impl<F: Fn(Side, f64) -> (f64, f64)> Irregularity for F {
    fn at(&self, side: Side, s: f64) -> (f64, f64) {
        self(side, s)
    }
}

/// A perfectly smooth guideway.
#[derive(Debug, Clone, Copy, Default)]
pub struct Smooth;

impl Irregularity for Smooth {
    fn at(&self, _side: Side, _s: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidRunOptions {
    /// Time step, s.
    pub dt: f64,
    /// Train speed, m/s.
    pub speed: f64,
    /// Arc length of the train's x = 0 point at t = 0, m.
    pub s0: f64,
    /// Convergence tolerance on the gaps within a step, m.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for RigidRunOptions {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            speed: 0.0,
            s0: 0.0,
            tolerance: 1e-10,
            max_iterations: 50,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    pub iterations: usize,
    pub residual: f64,
}

/// A running simulation on a rigid guideway.
pub struct RigidRun<'a, I: Irregularity> {
    pub train: &'a mut Train,
    irr: I,
    pub opts: RigidRunOptions,
    rail: Vec<f64>,
    rail_prev: Vec<f64>,
    rail_rate: Vec<f64>,
    gaps: Vec<f64>,
    gaps_prev: Vec<f64>,
    rates: Vec<f64>,
    forces: Vec<f64>,
    forces_prev: Vec<f64>,
}

impl<'a, I: Irregularity> RigidRun<'a, I> {
    /// Start from the train's current state (normally the static equilibrium). If the
    /// irregularity is not zero at the start, the coils keep their static flux over the
    /// initial gaps (a small start transient).
    pub fn new(train: &'a mut Train, irr: I, opts: RigidRunOptions) -> TrainResult<Self> {
        if !(opts.speed.is_finite()
            && opts.s0.is_finite()
            && opts.tolerance > 0.0
            && opts.max_iterations > 0)
        {
            return Err(TrainError::InvalidSpec(
                "rigid run: speed and s0 must be finite, tolerance and max_iterations positive"
                    .into(),
            ));
        }
        train.set_time_step(opts.dt)?;
        let np = train.n_poles();
        let mut run = RigidRun {
            irr,
            opts,
            rail: vec![0.0; np],
            rail_prev: vec![0.0; np],
            rail_rate: vec![0.0; np],
            gaps: vec![0.0; np],
            gaps_prev: vec![0.0; np],
            rates: vec![0.0; np],
            forces: vec![0.0; np],
            forces_prev: train.forces().to_vec(),
            train,
        };
        let t0 = run.train.time();
        run.fill_rail(t0);
        run.rail_prev.copy_from_slice(&run.rail);
        if run.rail.iter().any(|&r| r != 0.0) {
            let u = run.train.state().u.clone();
            let v = run.train.state().v.clone();
            let zero = vec![0.0; np];
            run.train.set_state(&u, &v, &run.rail, &zero)?;
        }
        Ok(run)
    }

    fn fill_rail(&mut self, t: f64) {
        let sref = self.opts.s0 + self.opts.speed * t;
        for (p, pole) in self.train.poles.iter().enumerate() {
            let (dy, dz) = self.irr.at(pole.side, sref + pole.x);
            self.rail[p] = pole.project(dy, dz);
        }
    }

    /// Rate of the rail-side term by a centred difference over one step of travel,
    /// (r(s + v dt/2) − r(s − v dt/2)) / dt: second order for smooth profiles, and a
    /// stepped (stator) profile gives one pulse whose trapezoidal integral is the step.
    fn fill_rail_rate(&mut self, t: f64) {
        let dt = self.opts.dt;
        let half = 0.5 * self.opts.speed * dt;
        let sref = self.opts.s0 + self.opts.speed * t;
        for (p, pole) in self.train.poles.iter().enumerate() {
            if half == 0.0 {
                self.rail_rate[p] = 0.0;
                continue;
            }
            let s = sref + pole.x;
            let (ya, za) = self.irr.at(pole.side, s + half);
            let (yb, zb) = self.irr.at(pole.side, s - half);
            self.rail_rate[p] = (pole.project(ya, za) - pole.project(yb, zb)) / dt;
        }
    }

    /// Advance one time step.
    pub fn step(&mut self) -> TrainResult<StepInfo> {
        let dt = self.opts.dt;
        let t1 = self.train.time() + dt;
        self.fill_rail(t1);
        self.fill_rail_rate(t1);
        self.train.begin_step()?;
        // Predictor: linear extrapolation of the pole forces.
        for ((f, &now), &before) in self
            .forces
            .iter_mut()
            .zip(self.train.forces())
            .zip(&self.forces_prev)
        {
            *f = 2.0 * now - before;
        }
        let mut residual = f64::INFINITY;
        let mut it = 0;
        while it < self.opts.max_iterations {
            it += 1;
            self.train.solve_bodies(&self.forces)?;
            let f = self.train.evaluate_poles(
                dt,
                &self.rail,
                &self.rail_rate,
                &mut self.gaps,
                &mut self.rates,
            )?;
            self.forces.copy_from_slice(f);
            if it > 1 {
                residual = self
                    .gaps
                    .iter()
                    .zip(&self.gaps_prev)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
            }
            if !residual.is_nan() && residual <= self.opts.tolerance {
                break;
            }
            if self.gaps.iter().any(|g| !g.is_finite()) {
                return Err(TrainError::Diverged { time: t1 });
            }
            self.gaps_prev.copy_from_slice(&self.gaps);
        }
        self.train.check_gaps(t1)?;
        if !(residual <= self.opts.tolerance) {
            return Err(TrainError::NotConverged {
                time: t1,
                iterations: it,
                residual,
            });
        }
        // Bodies consistent with the final forces (exact momentum balance per step).
        self.train.solve_bodies(&self.forces)?;
        self.forces_prev.copy_from_slice(self.train.forces());
        self.train.commit_step();
        self.rail_prev.copy_from_slice(&self.rail);
        Ok(StepInfo {
            iterations: it,
            residual,
        })
    }

    /// Advance `steps` steps, calling `observe` after each.
    pub fn run(&mut self, steps: usize, mut observe: impl FnMut(&Train)) -> TrainResult<()> {
        for _ in 0..steps {
            self.step()?;
            observe(self.train);
        }
        Ok(())
    }

    /// Rail-side gap contribution of every pole at the last committed step.
    pub fn committed_rail(&self) -> &[f64] {
        &self.rail_prev
    }
}
