//! One coupled run: a built train, optionally a flexible viaduct, optionally an
//! irregularity field, advanced step by step and recorded into channels.

use super::channels::{ChannelDef, ChannelSource, Kinematic, PoleQuantity};
use super::error::SimError;
use super::options::{Coupling, SimOptions};
use crate::channel::{ChannelGroup, Recorder};
use crate::run_control::RunControl;
use crate::track::{IrregularityField, Side};
use crate::train::error::TrainError;
use crate::train::train::Train;
use crate::viaduct::stepper::Stepper;
use crate::viaduct::{RailLoad, RailState};

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    pub iterations: usize,
    pub residual: f64,
}

/// Statistics of a run so far.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RunStats {
    pub steps: usize,
    pub max_iterations: usize,
    pub mean_iterations: f64,
    pub max_residual: f64,
}

pub struct Simulation {
    pub train: Train,
    viaduct: Option<Box<dyn Stepper>>,
    irregularity: Option<IrregularityField>,
    pub opts: SimOptions,
    channels: Vec<ChannelDef>,
    recorder: Recorder,
    row: Vec<f64>,
    points: Vec<(Side, f64)>,
    loads: Vec<RailLoad>,
    states: Vec<RailState>,
    irr: Vec<f64>,
    irr_prev: Vec<f64>,
    rail: Vec<f64>,
    rate: Vec<f64>,
    gaps: Vec<f64>,
    gaps_prev: Vec<f64>,
    rail_prev_outer: Vec<f64>,
    inner_residual: f64,
    rates: Vec<f64>,
    forces: Vec<f64>,
    forces_prev: Vec<f64>,
    static_forces: Vec<f64>,
    time: f64,
    steps: usize,
    stats: RunStats,
}

impl Simulation {
    /// Set up a run from the train's static equilibrium at t = 0.
    pub fn new(
        mut train: Train,
        viaduct: Option<Box<dyn Stepper>>,
        irregularity: Option<IrregularityField>,
        opts: SimOptions,
        channels: Vec<ChannelDef>,
    ) -> Result<Simulation, SimError> {
        check_options(&opts)?;
        if opts.coupling != Coupling::Rigid && viaduct.is_none() {
            return Err(SimError::Setup("this coupling needs a viaduct".into()));
        }
        train.set_time_step(opts.dt)?;
        let np = train.n_poles();
        let mut recorder = Recorder::new("run");
        for c in &channels {
            recorder.add_channel(&c.name, c.unit);
        }
        let static_forces = train.forces().to_vec();
        let mut sim = Simulation {
            viaduct,
            irregularity,
            opts,
            row: vec![0.0; channels.len()],
            channels,
            recorder,
            points: vec![(Side::Left, 0.0); np],
            loads: Vec::with_capacity(np),
            states: Vec::with_capacity(np),
            irr: vec![0.0; np],
            irr_prev: vec![0.0; np],
            rail: vec![0.0; np],
            rate: vec![0.0; np],
            gaps: vec![0.0; np],
            gaps_prev: vec![0.0; np],
            rail_prev_outer: vec![0.0; np],
            inner_residual: 0.0,
            rates: vec![0.0; np],
            forces: static_forces.clone(),
            forces_prev: static_forces.clone(),
            static_forces,
            time: 0.0,
            steps: 0,
            stats: RunStats::default(),
            train,
        };
        sim.start()?;
        Ok(sim)
    }

    /// Initial state: the viaduct in static equilibrium under the poles already on it,
    /// the coils at their static flux over the initial gaps.
    fn start(&mut self) -> Result<(), SimError> {
        self.place_poles(0.0);
        self.fill_irregularity();
        self.irr_prev.copy_from_slice(&self.irr);
        if let Some(v) = self.viaduct.as_mut() {
            fill_loads(
                &self.train,
                &self.points,
                &self.static_forces,
                &mut self.loads,
            );
            v.set_static(&self.loads)?;
        }
        self.rail_inputs(false);
        if self.rail.iter().any(|r| *r != 0.0) && self.opts.coupling != Coupling::MovingForce {
            let (u, v) = (self.train.state().u.clone(), self.train.state().v.clone());
            let zero = vec![0.0; self.rail.len()];
            self.train.set_state(&u, &v, &self.rail, &zero)?;
        }
        self.record();
        Ok(())
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn stats(&self) -> RunStats {
        self.stats
    }

    /// Arc length of every pole at time t.
    fn place_poles(&mut self, t: f64) {
        let s_ref = self.opts.s_ref(t);
        for (pt, pole) in self.points.iter_mut().zip(&self.train.poles) {
            *pt = (pole.side, s_ref + pole.x);
        }
    }

    /// Irregularity along each pole's direction at its position.
    fn fill_irregularity(&mut self) {
        match &self.irregularity {
            Some(f) => {
                for (p, pole) in self.train.poles.iter().enumerate() {
                    let (vert, lat) = f.rail(self.points[p].0, self.points[p].1);
                    self.irr[p] = pole.project(lat, vert);
                }
            }
            None => self.irr.iter_mut().for_each(|x| *x = 0.0),
        }
    }

    /// Rail inputs of the gaps: rail motion (trial state) + irregularity, and rates.
    fn rail_inputs(&mut self, read_viaduct: bool) {
        let dt = self.opts.dt;
        let flexible = self.opts.coupling == Coupling::Flexible;
        if let (true, Some(v)) = (flexible || !read_viaduct, self.viaduct.as_ref()) {
            v.rail_states(&self.points, &mut self.states);
        } else {
            self.states.clear();
        }
        for (p, pole) in self.train.poles.iter().enumerate() {
            let (d, vel) = match self.states.get(p).filter(|_| flexible) {
                Some(st) => (
                    pole.project(st.disp[0], st.disp[1]),
                    pole.project(st.vel[0], st.vel[1]),
                ),
                None => (0.0, 0.0),
            };
            self.rail[p] = d + self.irr[p];
            self.rate[p] = vel + (self.irr[p] - self.irr_prev[p]) / dt;
        }
    }

    /// Advance one step.
    pub fn step(&mut self) -> Result<StepInfo, SimError> {
        let dt = self.opts.dt;
        // Time from the step count, so long runs do not accumulate round-off.
        let t1 = (self.steps + 1) as f64 * dt;
        self.place_poles(t1);
        self.fill_irregularity();
        let info = match self.opts.coupling {
            Coupling::MovingForce => self.step_moving_force()?,
            _ => self.step_coupled(t1)?,
        };
        self.time = t1;
        self.steps += 1;
        self.irr_prev.copy_from_slice(&self.irr);
        let s = &mut self.stats;
        s.steps += 1;
        s.max_iterations = s.max_iterations.max(info.iterations);
        s.mean_iterations += (info.iterations as f64 - s.mean_iterations) / s.steps as f64;
        s.max_residual = s.max_residual.max(info.residual);
        if self.steps % self.opts.record_every == 0 {
            self.record();
        }
        Ok(info)
    }

    fn step_moving_force(&mut self) -> Result<StepInfo, SimError> {
        let v = self.viaduct.as_mut().expect("checked in new");
        fill_loads(
            &self.train,
            &self.points,
            &self.static_forces,
            &mut self.loads,
        );
        v.trial(&self.loads)?;
        v.commit();
        Ok(StepInfo {
            iterations: 1,
            residual: 0.0,
        })
    }

    /// One coupled step, block Gauss–Seidel: the viaduct is solved for the current pole
    /// forces; with that rail motion the train (bodies, coils, controllers) is iterated
    /// until its gaps converge; the viaduct is solved again for the new forces, and so on
    /// until the rail motion under the poles changes by less than the tolerance. The
    /// viaduct solve is the expensive part, so this needs about two per step.
    fn step_coupled(&mut self, t1: f64) -> Result<StepInfo, SimError> {
        self.train.begin_step()?;
        for ((f, &now), &before) in self
            .forces
            .iter_mut()
            .zip(self.train.forces())
            .zip(&self.forces_prev)
        {
            *f = 2.0 * now - before;
        }
        let flexible = self.opts.coupling == Coupling::Flexible;
        let mut outer = 0;
        let mut inner_total = 0;
        let mut residual = f64::INFINITY;
        loop {
            outer += 1;
            if flexible {
                let v = self.viaduct.as_mut().expect("flexible has a viaduct");
                fill_loads(&self.train, &self.points, &self.forces, &mut self.loads);
                v.trial(&self.loads)?;
            }
            self.rail_prev_outer.copy_from_slice(&self.rail);
            self.rail_inputs(true);
            if outer > 1 {
                residual = self
                    .rail
                    .iter()
                    .zip(&self.rail_prev_outer)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if residual <= self.opts.tolerance {
                    break;
                }
            }
            if outer > self.opts.max_iterations {
                return Err(SimError::NotConverged {
                    time: t1,
                    iterations: outer - 1,
                    residual,
                });
            }
            inner_total += self.iterate_train(t1)?;
            if !flexible {
                residual = self.inner_residual;
                break;
            }
        }
        self.train.check_gaps(t1).map_err(|e| match e {
            TrainError::Diverged { time } => SimError::Diverged { time },
            other => SimError::Train(other),
        })?;
        if let Some(v) = self.viaduct.as_mut().filter(|_| flexible) {
            v.commit();
        }
        self.forces_prev.copy_from_slice(self.train.forces());
        self.train.commit_step();
        Ok(StepInfo {
            iterations: inner_total.max(outer),
            residual,
        })
    }

    /// Iterate the train against fixed rail inputs until its gaps converge; returns the
    /// number of iterations.
    fn iterate_train(&mut self, t1: f64) -> Result<usize, SimError> {
        let dt = self.opts.dt;
        let mut it = 0;
        loop {
            it += 1;
            self.train.solve_bodies(&self.forces)?;
            let f = self.train.evaluate_poles(
                dt,
                &self.rail,
                &self.rate,
                &mut self.gaps,
                &mut self.rates,
            )?;
            self.forces.copy_from_slice(f);
            if self.gaps.iter().any(|g| !g.is_finite()) {
                return Err(SimError::Diverged { time: t1 });
            }
            if it > 1 {
                self.inner_residual = self
                    .gaps
                    .iter()
                    .zip(&self.gaps_prev)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                if self.inner_residual <= self.opts.tolerance {
                    return Ok(it);
                }
            }
            if it >= self.opts.max_iterations {
                return Err(SimError::NotConverged {
                    time: t1,
                    iterations: it,
                    residual: self.inner_residual,
                });
            }
            self.gaps_prev.copy_from_slice(&self.gaps);
        }
    }

    fn value(&self, c: &ChannelDef) -> f64 {
        match &c.source {
            ChannelSource::Body { body, component, q } => {
                let st = self.train.state();
                let x = match q {
                    Kinematic::Disp => &st.u,
                    Kinematic::Vel => &st.v,
                    Kinematic::Acc => &st.a,
                };
                self.train.model.body_motion(*body, x)[*component]
            }
            ChannelSource::Viaduct { rows, component, q } => match self.viaduct.as_ref() {
                Some(v) => {
                    let p = v.probe(rows);
                    match q {
                        Kinematic::Disp => p.disp[*component],
                        Kinematic::Vel => p.vel[*component],
                        Kinematic::Acc => p.acc[*component],
                    }
                }
                None => 0.0,
            },
            ChannelSource::Poles { range, what } => {
                let b = &self.train.bank;
                let (src, sum) = match what {
                    PoleQuantity::Gap => (&b.gap, false),
                    PoleQuantity::Force => (&b.force, true),
                    PoleQuantity::Current => (&b.current, false),
                    PoleQuantity::Voltage => (&b.voltage, false),
                };
                let s: f64 = src[range.clone()].iter().sum();
                if sum {
                    s
                } else {
                    s / range.len().max(1) as f64
                }
            }
        }
    }

    fn record(&mut self) {
        for i in 0..self.channels.len() {
            self.row[i] = self.value(&self.channels[i]);
        }
        self.recorder.push(self.time, &self.row);
    }

    /// Run until `t_end` (or cancellation). Errors keep what was recorded: take it with
    /// [`Simulation::finish`].
    pub fn run_until(&mut self, t_end: f64, control: &mut RunControl<'_>) -> Result<(), SimError> {
        control.progress.start("simulating", t_end);
        let result = (|| {
            while self.time + 0.5 * self.opts.dt < t_end {
                if self.steps % 64 == 0 {
                    if control.cancel.is_cancelled() {
                        return Err(SimError::Cancelled { time: self.time });
                    }
                    control.progress.update(self.time);
                }
                self.step()?;
            }
            Ok(())
        })();
        control.progress.finish();
        result
    }

    /// The recorded channels.
    pub fn finish(self) -> ChannelGroup {
        self.recorder.finish()
    }

    /// A snapshot of the recorded channels so far.
    pub fn snapshot(&self) -> ChannelGroup {
        self.recorder.clone().finish()
    }
}

/// Rail loads = −(force on the vehicle along the pole direction), track frame.
fn fill_loads(train: &Train, points: &[(Side, f64)], forces: &[f64], loads: &mut Vec<RailLoad>) {
    loads.clear();
    for ((pole, &(side, s)), &f) in train.poles.iter().zip(points).zip(forces) {
        loads.push(RailLoad {
            side,
            s,
            fy: -f * pole.direction[1],
            fz: -f * pole.direction[2],
        });
    }
}

fn check_options(o: &SimOptions) -> Result<(), SimError> {
    if !(o.dt.is_finite() && o.dt > 0.0) {
        return Err(SimError::Setup(format!(
            "dt = {} s: the time step must be positive",
            o.dt
        )));
    }
    if o.record_every == 0 || o.max_iterations == 0 || !(o.tolerance > 0.0) {
        return Err(SimError::Setup(
            "record, max_iter and tol must be positive".into(),
        ));
    }
    let v = o.speed.abs().max((o.speed + o.accel).abs());
    if o.pole_pitch > 0.0 && v > 0.0 && o.steps_per_period > 0 {
        let f = v / o.pole_pitch;
        let max = 1.0 / (o.steps_per_period as f64 * f);
        if o.dt > max * (1.0 + 1e-9) {
            return Err(SimError::StepTooCoarse {
                dt: o.dt,
                frequency: f,
                max,
                per_period: o.steps_per_period,
            });
        }
    }
    Ok(())
}
