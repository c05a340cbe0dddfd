//! The robot a scenario or a command line names, resolved into a model: a built-in name, a DH
//! table, a URDF or an MJCF file, with joints locked. The files are read by ftc-dynamics'
//! loaders (bounded size, text only, every message naming the file).

use std::path::{Path, PathBuf};

use ftc_dynamics::{Branches, InertiaChecks, LoadedModel, Model, ModelError};

use crate::robot::{ArmError, Robot, MAX_JOINTS};
use crate::scenario::{engine_name, RobotSpec, Scenario, ROBOTS};

/// Why a robot could not be resolved.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The closed form cannot lose joints.
    #[error("the closed-form puma560-akb has only its 3 arm joints; lock wrist joints of puma560 or puma560-akb-links instead")]
    LockedClosedForm,
    /// Not a built-in robot's name.
    #[error("unknown robot '{name}'; valid names: {}", ROBOTS.join(", "))]
    UnknownName {
        /// The name given.
        name: String,
    },
    /// A built-in name the engine does not provide (a bug).
    #[error("robot '{0}' is missing from the engine")]
    MissingBuiltin(String),
    /// None or several of a built-in name and files.
    #[error("give exactly one robot: a built-in name, a DH file, a URDF file or an MJCF file")]
    NotExactlyOne,
    /// A robot file could not be read or loaded.
    #[error(transparent)]
    File(#[from] ftc_dynamics::RobotFileError),
    /// A lock the model refuses.
    #[error(transparent)]
    Lock(#[from] ModelError),
    /// Too few or too many joints for a run.
    #[error(transparent)]
    Arm(#[from] ArmError),
}

/// Where a model comes from: exactly one of a built-in name, a DH, URDF or MJCF file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotSource {
    /// Built-in model name (see [`ROBOTS`]).
    pub builtin: Option<String>,
    /// DH table (TOML).
    pub dh: Option<PathBuf>,
    /// URDF file of a serial chain.
    pub urdf: Option<PathBuf>,
    /// MJCF file of a serial arm.
    pub mjcf: Option<PathBuf>,
    /// Link (URDF) or body (MJCF) ending the chain (default: follow the only branch with joints).
    pub tip: Option<String>,
    /// Branches with joints beyond the tip or off the chain: locked as a payload (default) or dropped.
    pub branches: Branches,
    /// The physical inertia checks of `--strict` instead of the lenient ones.
    pub strict: bool,
}

impl RobotSource {
    /// The `[robot]` of a scenario; file paths are relative to `base_dir` (the scenario
    /// file's folder).
    pub fn of_scenario(spec: &RobotSpec, base_dir: &Path) -> Self {
        let file = |p: &Option<String>| p.as_ref().map(|p| base_dir.join(p));
        RobotSource { builtin: spec.builtin.clone(), dh: file(&spec.dh), urdf: file(&spec.urdf), mjcf: file(&spec.mjcf), tip: spec.tip_link.clone(), branches: spec.branches.as_deref().and_then(|b| b.parse().ok()).unwrap_or_default(), strict: false }
    }

    /// The robot with 1-based `[joint, angle]` locks applied, and the loader's notes (what it
    /// accepted leniently or ignored).
    pub fn resolve(&self, locks: &[(usize, f64)]) -> Result<(Robot, Vec<String>), RobotError> {
        let checks = if self.strict { InertiaChecks::Strict } else { InertiaChecks::Lenient };
        let loaded = match (self.builtin.as_deref(), &self.dh, &self.urdf, &self.mjcf) {
            (Some("puma560-akb"), None, None, None) if locks.is_empty() => return Ok((Robot::ClosedFormAkb, vec![])),
            (Some("puma560-akb"), None, None, None) => return Err(RobotError::LockedClosedForm),
            (Some(name), None, None, None) => {
                let engine = engine_name(name).ok_or_else(|| RobotError::UnknownName { name: name.to_string() })?;
                LoadedModel { model: ftc_dynamics::builtin(engine).ok_or_else(|| RobotError::MissingBuiltin(name.to_string()))?, notes: vec![] }
            }
            (None, Some(f), None, None) => LoadedModel { model: ftc_dynamics::load_dh_file(f)?, notes: vec![] },
            (None, None, Some(f), None) => ftc_dynamics::load_urdf_file(f, self.tip.as_deref(), self.branches, checks)?,
            (None, None, None, Some(f)) => ftc_dynamics::load_mjcf_file(f, self.tip.as_deref(), self.branches, checks)?,
            _ => return Err(RobotError::NotExactlyOne),
        };
        let model = lock(&loaded.model, locks)?;
        if model.dof() == 0 || model.dof() > MAX_JOINTS {
            return Err(ArmError::JointCount { name: model.name().to_string(), joints: model.dof() }.into());
        }
        Ok((Robot::RigidBody(model), loaded.notes))
    }
}

/// The scenario's robot; file paths are relative to `base_dir` (the scenario file's folder).
pub fn resolve_robot(scenario: &Scenario, base_dir: &Path) -> Result<Robot, RobotError> {
    RobotSource::of_scenario(&scenario.robot, base_dir).resolve(&scenario.robot.lock).map(|(robot, _)| robot)
}

/// `model` with 1-based `[joint, angle]` locks applied.
pub fn lock(model: &Model, locks: &[(usize, f64)]) -> Result<Model, ModelError> {
    if locks.is_empty() {
        return Ok(model.clone());
    }
    let zero_based: Vec<(usize, f64)> = locks.iter().map(|&(j, v)| (j.saturating_sub(1), v)).collect();
    model.lock(&zero_based)
}
