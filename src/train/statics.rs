//! Static equilibrium of a train on a rigid track, carried as preload.
//!
//! The start state is u = 0 with every gap at h0. The pole force distribution is the
//! rigid-gap limit: each pole is a very stiff support (stiffness `support` × σ) while the
//! bodies settle on their springs under gravity; contacts use their own stiffness. With
//! K_aug = K + Σ k_p g_p g_pᵀ, K_aug u_s = f_grav gives the reactions R_p = −k_p g_p·u_s
//! and the pole forces F_p = bias_p + R_p (bias: the guidance pairs, self-equilibrated,
//! carried by the springs alone). Settlement and bias are absorbed as spring preload:
//! M ü + C u̇ + K u = f_static + Gᵀ F with f_static = f_grav − K u_s − Gᵀ bias, which holds
//! exactly at u = 0 with F = F_p. Each pole's static current follows from its own load.

use crate::train::error::{TrainError, TrainResult};
use crate::train::multibody::MultibodyModel;
use crate::train::multibody::SparseRow;
use crate::train::pole::{Pole, PoleKind};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// What the static solution says about the loads.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StaticReport {
    /// Weight of all bodies that have a vertical motion, N.
    pub supported_weight: f64,
    /// Weight of bodies without any vertical motion (carried rigidly, not by poles), N.
    pub unsupported_weight: f64,
    /// Sum of levitation pole (and vertical contact) forces, N.
    pub total_levitation_force: f64,
    pub levitation_poles: usize,
    /// Mean, min and max levitation force per standard pole (force / σ), N.
    pub mean_pole_force: f64,
    pub min_pole_force: f64,
    pub max_pole_force: f64,
    /// Nominal P0 of the electromagnet spec, N.
    pub nominal_pole_force: f64,
    /// Mean static current per levitation pole, A.
    pub mean_pole_current: f64,
    /// ‖f_static + Gᵀ F0‖∞ / total weight: the equilibrium residual at u = 0.
    pub residual: f64,
}

pub struct StaticSolution {
    pub pole_force: Vec<f64>,
    pub f_static: Vec<f64>,
    /// Static spring forces (k × settlement elongation), N or N·m; tension positive.
    pub spring_preload: Vec<f64>,
}

/// `support[p]`: support stiffness of pole p; `bias[p]`: known static force (guidance).
pub fn solve_statics(
    model: &MultibodyModel,
    poles: &[Pole],
    rows: &[SparseRow],
    support: &[f64],
    bias: &[f64],
) -> TrainResult<StaticSolution> {
    let n = model.n_dofs();
    let mut kaug = model.stiffness.clone();
    let mut fbias = DVector::zeros(n);
    for (p, row) in rows.iter().enumerate() {
        for &(i, a) in &row.entries {
            fbias[i] += a * bias[p];
            for &(j, b) in &row.entries {
                kaug[(i, j)] += support[p] * (a * b);
            }
        }
    }
    let chol = kaug.clone().cholesky().ok_or_else(|| {
        TrainError::NotSupported(format!(
            "stiffness with pole supports is singular for {n} DOFs; a body or rotation is held by nothing"
        ))
    })?;
    // Gravity settles on the (stiff) pole supports ...
    let us = chol.solve(&model.gravity_load);
    if us.iter().any(|x| !x.is_finite()) {
        return Err(TrainError::NotSupported(
            "static solution is not finite".into(),
        ));
    }
    let mut pole_force = vec![0.0; poles.len()];
    for (p, row) in rows.iter().enumerate() {
        pole_force[p] = bias[p] - support[p] * row.dot(us.as_slice());
        let magnet = poles[p].kind != PoleKind::Contact;
        if magnet && !(pole_force[p] > 0.0) {
            return Err(TrainError::NegativePoleLoad {
                pole: p,
                force: pole_force[p],
            });
        }
    }
    // ... while the bias forces (opposed guidance pairs, self-equilibrated) go through the
    // springs only: supports would otherwise absorb them locally.
    let f_static: DVector<f64> = &model.gravity_load - &model.stiffness * &us - &fbias;
    let mut settle = us.clone();
    if fbias.amax() > 0.0 {
        // Pseudo-inverse solution K u_b = f_bias (f_bias ⟂ rigid-body modes), regularised.
        let eps = 1e-10 * model.stiffness.diagonal().amax().max(1.0);
        let reg = &model.stiffness + DMatrix::<f64>::identity(n, n) * eps;
        if let Some(c) = reg.cholesky() {
            settle += c.solve(&fbias);
        }
    }
    let spring_preload = model
        .springs
        .iter()
        .map(|s| s.stiffness * s.row.dot(settle.as_slice()))
        .collect();
    Ok(StaticSolution {
        pole_force,
        f_static: f_static.as_slice().to_vec(),
        spring_preload,
    })
}

/// Summarise the static loads.
pub fn report(
    model: &MultibodyModel,
    poles: &[Pole],
    rows: &[SparseRow],
    sol: &StaticSolution,
    nominal: f64,
    currents: &[f64],
) -> StaticReport {
    let g = model.gravity;
    let (mut sup, mut unsup) = (0.0, 0.0);
    for b in &model.bodies {
        if b.rows[2].is_empty() {
            unsup += b.mass * g;
        } else {
            sup += b.mass * g;
        }
    }
    let mut total = 0.0;
    let (mut count, mut sum, mut min, mut max, mut isum) =
        (0usize, 0.0, f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for (p, pole) in poles.iter().enumerate() {
        let vertical = pole.direction[2].abs() > 0.5;
        if vertical {
            total += sol.pole_force[p] * pole.direction[2];
        }
        if pole.kind == PoleKind::Levitation {
            let f = sol.pole_force[p] / pole.size;
            count += 1;
            sum += f;
            min = min.min(f);
            max = max.max(f);
            isum += currents[p];
        }
    }
    let mut res = DMatrix::from_column_slice(model.n_dofs(), 1, &sol.f_static);
    for (p, row) in rows.iter().enumerate() {
        for &(i, a) in &row.entries {
            res[i] += a * sol.pole_force[p];
        }
    }
    let c = count.max(1) as f64;
    StaticReport {
        supported_weight: sup,
        unsupported_weight: unsup,
        total_levitation_force: total,
        levitation_poles: count,
        mean_pole_force: sum / c,
        min_pole_force: if count > 0 { min } else { 0.0 },
        max_pole_force: if count > 0 { max } else { 0.0 },
        nominal_pole_force: nominal,
        mean_pole_current: isum / c,
        residual: res.amax() / sup.max(1e-300),
    }
}
