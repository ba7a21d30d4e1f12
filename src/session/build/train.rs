//! Train, vehicle and controller objects → a built train.

use crate::lang::CommandError;
use crate::model::{Model, Object};
use crate::train::control::{ControlMode, ControllerSpec};
use crate::train::magnet::ElectromagnetSpec;
use crate::train::sml::{sml_train, SmlParams};
use crate::train::train::{ForceModel, MagnetSystemSpec, Train};

fn err(o: &Object, msg: impl std::fmt::Display) -> CommandError {
    CommandError::new(format!("{} {}: {msg}", o.kind, o.name))
        .hint(format!("show {} lists its keys", o.name))
}

/// SML parameters from a vehicle object (unset keys keep the SML defaults).
pub fn sml_params(v: &Object) -> SmlParams {
    let mut p = SmlParams::default();
    let f = |k: &str, d: f64| v.f64(k).unwrap_or(d);
    p.car_mass = f("m_c", p.car_mass);
    p.car_inertia = [
        f("j_c_roll", p.car_inertia[0]),
        f("j_c_pitch", p.car_inertia[1]),
        f("j_c_yaw", p.car_inertia[2]),
    ];
    p.bogie_mass = f("m_b", p.bogie_mass);
    p.bogie_inertia = [
        f("j_b_roll", p.bogie_inertia[0]),
        f("j_b_pitch", p.bogie_inertia[1]),
        f("j_b_yaw", p.bogie_inertia[2]),
    ];
    p.rocker_mass = f("m_t", p.rocker_mass);
    p.rocker_roll_inertia = f("j_t_roll", p.rocker_roll_inertia);
    p.lev_magnet_mass = f("m_s", p.lev_magnet_mass);
    p.lev_magnet_pitch_inertia = f("j_s_pitch", p.lev_magnet_pitch_inertia);
    p.guid_magnet_mass = f("m_g", p.guid_magnet_mass);
    p.guid_magnet_yaw_inertia = f("j_g_yaw", p.guid_magnet_yaw_inertia);
    p.k_ctz = f("k_ctz", p.k_ctz);
    p.c_ctz = f("c_ctz", p.c_ctz);
    p.k_cty = f("k_cty", p.k_cty);
    p.c_cty = f("c_cty", p.c_cty);
    p.k_ttz = f("k_ttz", p.k_ttz);
    p.k_az = f("k_az", p.k_az);
    p.k_bb = f("k_bb", p.k_bb);
    p.k_bsz = f("k_bsz", p.k_bsz);
    p.c_bsz = f("c_bsz", p.c_bsz);
    p.k_bgy = f("k_bgy", p.k_bgy);
    p.c_bgy = f("c_bgy", p.c_bgy);
    p.h_c = f("h_c", p.h_c);
    p.v_c = f("v_c", p.v_c);
    p.h_b1 = f("h_b", p.h_b1);
    p.pole_pitch = f("pole_pitch", p.pole_pitch);
    p.vehicle_length = f("length", p.vehicle_length);
    p
}

/// Controller object → (law, electromagnet, mode, force model).
pub fn magnet_system(c: Option<&Object>) -> Result<MagnetSystemSpec, CommandError> {
    let mut spec = MagnetSystemSpec::default();
    let Some(c) = c else { return Ok(spec) };
    let f = |k: &str, d: f64| c.f64(k).unwrap_or(d);
    let (kp, kd, ki) = (f("kp", 4000.0), f("kd", 2000.0), f("ki", 0.0));
    let law = match c.word("type").as_deref() {
        Some("pd-current") => ControllerSpec::CurrentPd { kp, kd },
        Some("pid") => ControllerSpec::VoltagePid { kp, ki, kd },
        Some("lqr") => ControllerSpec::Lqr {
            q: [f("q_gap", 1e8), f("q_rate", 1e3), 0.0],
            r: f("r_weight", 1.0),
            design_mass: None,
        },
        _ => ControllerSpec::VoltagePd { kp, kd },
    };
    let (h0, i0, k0) = (f("h0", 0.010), f("i0", 17.51), f("k0", 9.161e-4));
    spec.electromagnet = ElectromagnetSpec {
        k0,
        r0: f("r0", 1.0),
        h0,
        nominal_force: k0 * (i0 / h0).powi(2),
    };
    spec.levitation = law.clone();
    spec.guidance = law;
    spec.mode = if c.word("mode").as_deref() == Some("per-magnet") {
        ControlMode::PerMagnet
    } else {
        ControlMode::PerPole
    };
    spec.force_model = if c.word("force").as_deref() == Some("concentrated") {
        ForceModel::Concentrated
    } else {
        ForceModel::Distributed
    };
    spec.electromagnet.validate().map_err(|e| err(c, e))?;
    Ok(spec)
}

/// Build the train an object describes.
pub fn build(model: &Model, t: &Object) -> Result<Train, CommandError> {
    let cars = t.value("cars").and_then(|v| v.as_f64()).unwrap_or(5.0) as usize;
    let vehicle = t.word("vehicle").and_then(|n| model.get(&n));
    let params = vehicle.map(sml_params).unwrap_or_default();
    let controller = t.word("controller").and_then(|n| model.get(&n));
    let spec = magnet_system(controller)?;
    Train::build(&sml_train(cars, &params), &spec).map_err(|e| err(t, e))
}
