//! The scenario's true plant as a rigid-body model and as MJCF: what an independent simulator
//! (MuJoCo, `python -m ftc.cosim`) integrates in place of ftc's own plant.

use std::path::Path;

use ftc_core::robot::Robot;
use ftc_core::run::resolve_robot;
use ftc_core::scenario::Scenario;
use ftc_dynamics::{Integrator, MjcfOptions, Model};

use crate::Error;

/// The arm of the scenario (locks applied) changed by its `[plant]`: motor inertia and payload
/// at the tool.
pub fn plant_model(s: &Scenario, base_dir: &Path) -> Result<Model, Error> {
    let model = match resolve_robot(s, base_dir)? {
        Robot::RigidBody(m) => m,
        Robot::ClosedFormAkb => {
            return Err(Error::Input(format!(
                "scenario '{}': robot.builtin = \"puma560-akb\" is AKB's closed form, which no rigid-body simulator can load; use robot.builtin = \"puma560-akb-links\" with lock = [[4, 0.0], [5, 0.0], [6, 0.0]] (the same arm from AKB's link table)",
                s.name
            )))
        }
    };
    let p = s.plant.clone().unwrap_or_default();
    Ok(model.with_armature_error(p.armature_error).with_payload(p.payload))
}

/// What an external plant cannot take from the scenario: (61)'s friction is a law of ftc's
/// plant (give MuJoCo `[plant] damping / frictionloss` instead).
pub fn check_external(s: &Scenario) -> Result<(), Error> {
    if s.friction.is_some() {
        return Err(Error::Input(format!("scenario '{}': friction (61) is modelled only by ftc's own plant; for an external plant describe joint friction with [plant] damping and frictionloss", s.name)));
    }
    Ok(())
}

/// MJCF of [`plant_model`] for MuJoCo's RK4 at the scenario's sub-step `h / plant_substeps`,
/// with exactly the `[plant]`'s damping and frictionloss (zero otherwise, as in ftc's plant,
/// whatever a robot file gave); no ctrlrange, as the online block already clips to
/// `torque_limit`.
pub fn plant_mjcf(s: &Scenario, base_dir: &Path) -> Result<String, Error> {
    check_external(s)?;
    let model = plant_model(s, base_dir)?;
    let p = s.plant.clone().unwrap_or_default();
    let per_joint = |v: &[f64]| Some(if v.is_empty() { vec![0.0; model.dof()] } else { v.to_vec() });
    let opts = MjcfOptions {
        integrator: Integrator::Rk4,
        timestep: Some(s.timing.sample_period / s.timing.plant_substeps as f64),
        damping: per_joint(&p.damping),
        frictionloss: per_joint(&p.frictionloss),
        torque_limits: None,
    };
    Ok(ftc_dynamics::to_mjcf(&model, &opts)?)
}
