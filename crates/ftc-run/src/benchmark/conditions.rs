//! The benchmark's conditions: each arm's fault scenario changed in one respect, sized by a
//! stated rule from the arm's own torque demand so that a condition means the same on every
//! arm. Every condition keeps the faults: the benchmark is of fault-tolerant control.

use ftc_core::run::resolve_robot;
use ftc_core::robot::Robot;
use ftc_core::scenario::{peak_demand, peak_faulted_demand, PlantMismatch, Scenario, SensorNoise};
use ftc_dynamics::Model;
use serde::Serialize;

use crate::tune::TuneScenario;
use crate::Error;

/// The conditions, in the benchmark's order.
pub const CONDITIONS: [&str; 5] = ["fault", "friction", "payload", "noise", "limits"];

/// Dry friction per joint as a share of the fault-free motion's peak |tau_i|.
pub const DRY_FRICTION_FRACTION: f64 = 0.05;
/// Viscous friction per joint: the dry friction's torque at this speed, rad/s (the references
/// peak at 0.63 rad/s, so viscous friction adds up to about 3 % of the demand).
pub const VISCOUS_REFERENCE_SPEED: f64 = 1.0;
/// The point mass at the tool, kg: within every built-in arm's rated payload (PUMA 560 2.5 kg,
/// Panda 3 kg).
pub const PAYLOAD: f64 = 2.0;
/// Position and velocity noise (standard deviations): the detection campaigns' level.
pub const NOISE: (f64, f64) = (1e-4, 1e-3);
/// The noise's seed.
pub const NOISE_SEED: u64 = 7;
/// Torque limit per joint as a multiple of the ideal fault-tolerant demand (the torque that
/// keeps the faulted plant exactly on the reference): 25 % for feedback and transients.
pub const LIMIT_HEADROOM: f64 = 1.25;
/// The tuning scenario is the fault scenario with every time (duration, windows, onsets)
/// multiplied by this, so that a tuning run costs less than half an evaluation run.
pub const TUNE_TIME_SCALE: f64 = 0.4;

/// One arm of the benchmark: its fault scenario and the demand that sizes the conditions.
#[derive(Clone, Debug, Serialize)]
pub struct Arm {
    /// The fault scenario's name (a built-in or a file's `name`).
    pub name: String,
    /// Its robot, as the scenario names it.
    pub robot: String,
    /// Joints.
    pub joints: usize,
    /// Peak |tau_i| of the fault-free motion (inverse dynamics along q_d), N m.
    pub demand: Vec<f64>,
    /// Peak |tau_i| of the faulted plant's inverse dynamics along q_d, N m.
    pub faulted_demand: Vec<f64>,
    /// The scenario and its folder.
    #[serde(skip)]
    pub base: TuneScenario,
}

/// The closed form's 3 arm joints on AKB's 6-joint link table: the wrist locked at 0.
const AKB_WRIST_LOCKED: [(usize, f64); 3] = [(4, 0.0), (5, 0.0), (6, 0.0)];

/// The rigid-body model of the scenario's robot, for the demand: for the AKB closed form (the
/// paper's 3 arm joints) its link table with the wrist locked at 0.
fn model(t: &TuneScenario) -> Result<Model, Error> {
    match resolve_robot(&t.scenario, &t.base_dir)? {
        Robot::RigidBody(m) => Ok(m),
        Robot::ClosedFormAkb => {
            let links = ftc_dynamics::builtin("puma560-akb").ok_or_else(|| Error::Input("internal: the engine has no puma560-akb link table".into()))?;
            Ok(ftc_core::run::lock(&links, &AKB_WRIST_LOCKED)?)
        }
    }
}

impl Arm {
    /// The arm of a fault scenario; its reference must be harmonic (the derived arms' and (60)).
    pub fn new(base: TuneScenario) -> Result<Self, Error> {
        base.scenario.validate()?;
        let m = model(&base)?;
        let s = &base.scenario;
        let faulted_demand = peak_faulted_demand(&m, s).ok_or_else(|| Error::Input(format!("arm {}: the benchmark sizes its conditions from a harmonic reference (`[trajectory] kind = \"harmonic\"`); this scenario has another, or not one joint per model joint", s.name)))?;
        if let Some(i) = faulted_demand.iter().position(|d| !d.is_finite()) {
            return Err(Error::Input(format!("arm {}: joint {} loses all its torque (a loss of effectiveness c = 1): no torque limit can be sized from its demand", s.name, i + 1)));
        }
        let robot = [&s.robot.builtin, &s.robot.dh, &s.robot.urdf, &s.robot.mjcf].into_iter().flatten().next().cloned().unwrap_or_default();
        Ok(Arm { name: s.name.clone(), robot, joints: m.dof(), demand: peak_demand(&m, &s.trajectory, s.timing.duration), faulted_demand, base })
    }

    /// The arm's scenario under `condition`, named `ARM/CONDITION`.
    pub fn scenario(&self, condition: &str) -> Result<Scenario, Error> {
        let mut s = self.base.scenario.clone();
        let n = self.joints;
        match condition {
            "fault" => {}
            "friction" => {
                let dry: Vec<f64> = self.demand.iter().map(|d| DRY_FRICTION_FRACTION * d).collect();
                let plant = s.plant.get_or_insert_with(PlantMismatch::default);
                plant.damping = dry.iter().map(|d| d / VISCOUS_REFERENCE_SPEED).collect();
                plant.frictionloss = dry;
            }
            "payload" => {
                // The closed form's constants are AKB's fit and carry no payload: the same arm
                // from AKB's link table, the wrist locked, as the model and the plant.
                if s.robot.builtin.as_deref() == Some("puma560-akb") {
                    s.robot.builtin = Some("puma560-akb-links".into());
                    s.robot.lock = AKB_WRIST_LOCKED.to_vec();
                }
                s.plant.get_or_insert_with(PlantMismatch::default).payload = PAYLOAD;
            }
            "noise" => s.noise = Some(SensorNoise { seed: NOISE_SEED, position_std: vec![NOISE.0; n], velocity_std: vec![NOISE.1; n] }),
            "limits" => s.torque_limit = Some(self.faulted_demand.iter().map(|d| LIMIT_HEADROOM * d).collect()),
            other => return Err(Error::Option { flag: "condition", value: other.into(), allowed: format!("one of {}", CONDITIONS.join(", ")) }),
        }
        s.name = format!("{}/{condition}", self.name);
        Ok(s)
    }

    /// The fault scenario with every time scaled by [`TUNE_TIME_SCALE`], named `ARM/tune`.
    pub fn tune_scenario(&self) -> TuneScenario {
        let mut s = self.base.scenario.clone();
        let k = TUNE_TIME_SCALE;
        s.timing.duration *= k;
        for w in &mut s.windows {
            *w = [w[0] * k, w[1] * k];
        }
        for f in &mut s.faults {
            f.profile.onset *= k;
        }
        s.name = format!("{}/tune", self.name);
        TuneScenario { scenario: s, base_dir: self.base.base_dir.clone() }
    }
}

/// The conditions' rules, for the report.
pub fn rules() -> Vec<(&'static str, String)> {
    vec![
        ("fault", "the arm's fault scenario as given (its faults, the exact model, no limit, no noise)".into()),
        ("friction", format!("plant friction the model does not know: dry {DRY_FRICTION_FRACTION} x the fault-free peak |tau_i| per joint, viscous the same torque at {VISCOUS_REFERENCE_SPEED} rad/s")),
        ("payload", format!("a {PAYLOAD} kg point mass at the tool the model does not know (the closed-form puma560-akb carries none: there the arm is AKB's link table, wrist locked at 0)")),
        ("noise", format!("measurement noise, std {} rad on positions and {} rad/s on velocities (seed {NOISE_SEED})", NOISE.0, NOISE.1)),
        ("limits", format!("|tau_i| limited to {LIMIT_HEADROOM} x the faulted plant's inverse-dynamics peak along q_d (the torque an ideal fault-tolerant controller needs)")),
    ]
}
