//! Scenarios as plain data (section 5 of the paper, SPEC section 2): every default of the spec
//! is a named field, and a scenario reads from and writes to TOML with line-accurate errors and
//! is validated all at once. Scenarios build nothing and run nothing: `run` turns one into the
//! blocks of a run.

mod builtin;
mod derive;
mod file;
mod joint_limits;
mod validate;

use serde::{Deserialize, Serialize};

use crate::control::{AdaptiveSmcParams, AdrcParams, CtcParams, GfxtsmcParams, NftsmcParams, SmcBoundaryLayerParams, SuperTwistingParams, TdeParams};
use crate::fault::{Fault, FrictionTerm, SensorFault, TrigSeries};
use crate::observer::{FxtsmoParams, FxtsosmoParams, MomentumParams, NdoParams};
use crate::online::{AntiWindup, ObserverTorque, SafeOutput, SensorAccommodationMode, TimeScalingMode};
use crate::state::{DivergenceGuard, Timing};
use crate::trajectory::{AnyTrajectory, HarmonicJoint, HarmonicTrajectory, QuinticTrajectory, SineSumJoint, SineSumTrajectory};

pub use derive::{derived_reference, home_and_amplitude, paper_additive_terms, peak_demand, peak_faulted_demand, same_frequency_peak, ADDITIVE_TORQUE_FRACTION, DEFAULT_VELOCITY_LIMIT, REFERENCE_RANGE_FRACTION, UNLIMITED_AMPLITUDE};
pub use file::{parse_checked, ScenarioDiagnostic, ScenarioTextError};
pub use validate::{FieldError, MAX_ACTUATION_DELAY};
pub use crate::observer::healthy_bound::{default_uncertainty_hold, UncertaintySpec};
pub use crate::observer::DetectionDomain;

/// Joints of the paper's arm (the closed-form PUMA 560).
pub const PAPER_JOINTS: usize = 3;

/// Names accepted by `--controller`.
pub const CONTROLLERS: [&str; 8] = ["ctc", "nftsmc", "gfxtsmc", "smc", "stsmc", "asmc", "tde", "adrc"];
/// Names accepted by `--observer` / `--monitor`.
pub const OBSERVERS: [&str; 4] = ["fxtsmo", "fxtsosmo", "momentum", "ndo"];
/// Built-in scenario names: the paper's three, then the same faults on the rigid-body engine,
/// then `paper-fault` carried to other arms by the rules of `Scenario::paper_fault_on`.
pub const SCENARIOS: [&str; 7] = ["paper-fault", "paper-lumped", "paper-fault-literal", "paper-fault-rtb", "puma560-6dof-fault", "panda-fault", "puma560-ranged-fault"];

/// Which arm: exactly one of a built-in model, a DH table, URDF or MJCF file (paths
/// relative to the scenario file), with joints locked to make a reduced model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Built-in model name (see [`ROBOTS`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub builtin: Option<String>,
    /// DH table (TOML) in the Robotics Toolbox's conventions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dh: Option<String>,
    /// URDF file of a serial chain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub urdf: Option<String>,
    /// MJCF (MuJoCo XML) file of a serial arm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mjcf: Option<String>,
    /// URDF link or MJCF body that ends the chain (default: follow the only branch with joints).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_link: Option<String>,
    /// Branches with joints beyond the tip or off the chain: `lock` (a rigid payload, the
    /// default) or `drop`; only with `tip_link`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branches: Option<String>,
    /// Joints held fixed: `[joint (1-based), angle rad]` pairs.
    #[serde(default)]
    pub lock: Vec<(usize, f64)>,
}

/// Built-in robot models: the explicit AKB closed form (the paper's model, 3 joints), and
/// rigid-body-engine models: the Robotics Toolbox `Puma560` (6), AKB's link table (6), Panda (7).
pub const ROBOTS: [&str; 4] = ["puma560-akb", "puma560", "puma560-akb-links", "panda"];

/// The engine's name of a built-in model that the engine provides (None for the closed form).
pub fn engine_name(builtin: &str) -> Option<&'static str> {
    match builtin {
        "puma560" => Some("puma560"),
        "puma560-akb-links" => Some("puma560-akb"),
        "panda" => Some("panda"),
        _ => None,
    }
}

/// What a scenario runs when no command-line choice overrides it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunChoice {
    /// One of [`CONTROLLERS`].
    pub controller: String,
    /// Observer whose compensation drives the controller (only for controllers that use one).
    #[serde(default)]
    pub observer: Option<String>,
    /// Observers that only watch.
    #[serde(default)]
    pub monitors: Vec<String>,
}

/// Desired joint trajectory q_d(t).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrajectorySpec {
    /// The paper's (60): one common frequency omega (rad/s), per joint
    /// `cos_amp cos(omega t + phase) + sin_amp sin(omega t + phase) + offset`.
    Harmonic {
        /// rad/s.
        omega: f64,
        /// One per joint.
        joints: Vec<HarmonicJoint>,
    },
    /// Per joint `offset + sum amplitude sin(omega t + phase)`.
    Sines {
        /// One per joint.
        joints: Vec<SineSumJoint>,
    },
    /// Rest-to-rest quintic from `start` to `goal` (rad), starting at `t0`, lasting `duration` (s).
    Quintic {
        /// rad, one per joint.
        start: Vec<f64>,
        /// rad, one per joint.
        goal: Vec<f64>,
        /// s.
        t0: f64,
        /// s.
        duration: f64,
    },
}

/// x(0); SPEC section 2: `q(0) = q_d(0) + [0.1, -0.1, 0.1]` rad, `q'(0) = 0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// q(0) - q_d(0), rad.
    pub position_offset: Vec<f64>,
    /// q'(0), rad/s.
    pub velocity: Vec<f64>,
}

/// Seeded Gaussian measurement noise (standard deviations per joint).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorNoise {
    /// Seed of the run's generator.
    #[serde(with = "crate::seed")]
    pub seed: u64,
    /// rad.
    pub position_std: Vec<f64>,
    /// rad/s.
    pub velocity_std: Vec<f64>,
}

/// Every observer's gains (`[observers.*]`), whichever run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    /// FxTSMO (14) with the filter (20).
    pub fxtsmo: FxtsmoParams,
    /// FxTSOSMO (21)-(22).
    pub fxtsosmo: FxtsosmoParams,
    /// The generalized-momentum observer (a detector beside the paper's, used on real arms).
    #[serde(default)]
    pub momentum: MomentumParams,
    /// The nonlinear disturbance observer (Chen et al. 2000).
    #[serde(default)]
    pub ndo: NdoParams,
}

/// Every controller's gains (`[controllers.*]`), whichever runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    /// Computed torque.
    pub ctc: CtcParams,
    /// Nonsingular fast terminal SMC.
    pub nftsmc: NftsmcParams,
    /// The paper's GFxTSMC (45)-(52), (58).
    pub gfxtsmc: GfxtsmcParams,
    /// Boundary-layer SMC (Slotine and Li 1991).
    #[serde(default)]
    pub smc: SmcBoundaryLayerParams,
    /// Super-twisting SMC (Levant 1993).
    #[serde(default)]
    pub stsmc: SuperTwistingParams,
    /// Adaptive-gain SMC (Plestan et al. 2010).
    #[serde(default)]
    pub asmc: AdaptiveSmcParams,
    /// Time-delay control (Hsia and Gao 1990; Youcef-Toumi and Ito 1990).
    #[serde(default)]
    pub tde: TdeParams,
    /// ADRC with a linear ESO (Han 2009; Gao 2003).
    #[serde(default)]
    pub adrc: AdrcParams,
}

/// Fault detection of Remark 3 (SPEC section 4), identification and the sensor-consistency
/// monitor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Per joint, in `domain`'s unit: rad/s^2 (Remark 3), or N m.
    pub threshold: Vec<f64>,
    /// How long |Omega_hat_i| must stay above the threshold, s.
    pub dwell: f64,
    /// Time constant of the fault identification's exponential window, s (beyond the paper).
    #[serde(default = "default_identification_window")]
    pub identification_window: f64,
    /// Time constant of the healthy window's nuisance fit (constant, viscous and dry friction)
    /// the identification removes from the residual, s.
    #[serde(default = "default_identification_nuisance_window")]
    pub identification_nuisance_window: f64,
    /// Probability of each wrong decision of the identification's sequential test.
    #[serde(default = "default_identification_error_probability")]
    pub identification_error_probability: f64,
    /// Time over which the residual's errors count as one independent sample in that test, s.
    #[serde(default = "default_identification_correlation_time")]
    pub identification_correlation_time: f64,
    /// Time after a joint's first alarm that the identification leaves to the fault's onset
    /// and the observer's convergence before it fits and tests, s.
    #[serde(default = "default_identification_settle")]
    pub identification_settle: f64,
    /// W of the sensor-consistency residual (observer::consistency), s.
    #[serde(default = "default_sensor_window")]
    pub sensor_window: f64,
    /// Alarm level of that residual, rad (raised by the residual's noise floor under `[noise]`).
    #[serde(default = "default_sensor_threshold")]
    pub sensor_threshold: f64,
    /// `fixed`: `threshold` alone (the paper's); `adaptive`: `threshold` plus the bound of a
    /// healthy residual at the current state from `[uncertainty]` (beyond the paper).
    #[serde(default, skip_serializing_if = "ThresholdMode::is_fixed")]
    pub threshold_mode: ThresholdMode,
    /// What the threshold tests: `acceleration`, Omega_hat (the paper's), or `torque`, the
    /// estimated fault torque M(q) Omega_hat (beyond the paper).
    #[serde(default, skip_serializing_if = "DetectionDomain::is_acceleration")]
    pub domain: DetectionDomain,
}

/// How the detector's threshold is set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ThresholdMode {
    /// The threshold as given (Remark 3).
    #[default]
    Fixed,
    /// The threshold plus [`crate::observer::HealthyResidualBound`] at each sample.
    Adaptive,
}

impl ThresholdMode {
    /// The default, the paper's.
    pub fn is_fixed(&self) -> bool {
        *self == ThresholdMode::Fixed
    }
}


fn default_identification_window() -> f64 {
    1.0
}

/// 5 s: several periods of the paper's 10 s motion's faster harmonics, so that the velocity
/// crosses zero in the window and viscous and dry friction separate from the constant.
pub fn default_identification_nuisance_window() -> f64 {
    5.0
}

/// 1e-3 for each wrong decision: Wald's thresholds at +-6.9.
pub fn default_identification_error_probability() -> f64 {
    1e-3
}

/// 20 ms: the detector's dwell in the paper, the time the observers' residual takes to
/// follow a change.
pub fn default_identification_correlation_time() -> f64 {
    0.02
}

/// 0.5 s: a fault of the paper reaches 99 % of its size 0.46 s after its onset (rate 10) and
/// the observers converge within the detection delays (0.1-0.4 s).
pub fn default_identification_settle() -> f64 {
    0.5
}

impl DetectionConfig {
    /// The identification's parameters.
    pub fn identification(&self) -> crate::observer::IdentificationParams {
        crate::observer::IdentificationParams {
            window: self.identification_window,
            nuisance_window: self.identification_nuisance_window,
            error_probability: self.identification_error_probability,
            correlation_time: self.identification_correlation_time,
            settle: self.identification_settle,
        }
    }
}

/// 100 samples at 1 kHz: long enough that a drift of 1 mrad/s moves q by the threshold, short
/// enough that the trapezoid error W h^2 |q'''| / 12 stays far below it.
pub fn default_sensor_window() -> f64 {
    0.1
}

/// 0.1 mrad: a few encoder counts of a 16-bit-per-turn joint encoder (2 pi / 2^16 = 0.096 mrad),
/// about 100 times the residual's fault-free level on the paper's runs (README).
pub fn default_sensor_threshold() -> f64 {
    1e-4
}


/// How the online block behaves outside the ideal loop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnlineConfig {
    /// Torque output when a step cannot be trusted (non-finite or out-of-range measurement,
    /// non-finite law output): `hold` the last good torque or `zero` it.
    #[serde(default)]
    pub bad_measurement: SafeOutput,
    /// Torque the observers and the identification see: `applied` (after `torque_limit` and
    /// `torque_rate_limit`) or `commanded` (the law's output, the naive variant).
    #[serde(default)]
    pub observer_torque: ObserverTorque,
    /// The adaptive gain (26) on a joint whose torque is on a limit: `conditional` (its growth
    /// frozen) or `none` ((26) unchanged).
    #[serde(default)]
    pub anti_windup: AntiWindup,
    /// A sensor channel the consistency monitor declares bad: `off` (used as it comes, the
    /// paper's loop) or `reconstruct` (replaced, `online::accommodation`).
    #[serde(default)]
    pub sensor_accommodation: SensorAccommodationMode,
    /// The one-sample change of the measured velocity beyond the model's that marks the
    /// velocity channel bad, rad/s (raised under `[noise]`).
    #[serde(default = "default_sensor_velocity_jump")]
    pub sensor_velocity_jump: f64,
    /// w of the velocity reconstruction's tracking loop, rad/s.
    #[serde(default = "default_reconstruction_bandwidth")]
    pub reconstruction_bandwidth: f64,
    /// How long a reconstruction from the model alone (both channels bad) is trusted before
    /// the block asks for a safe stop, s.
    #[serde(default = "default_reconstruction_model_horizon")]
    pub reconstruction_model_horizon: f64,
    /// The longest interval between two steps of the online block, in sample periods h, that
    /// still counts as missed samples (the observers caught up over it, status 6); a longer
    /// one is a clock jump (status 10: the safe torque, the block reset). In (1.1, 1000].
    #[serde(default = "default_max_clock_gap")]
    pub max_clock_gap: f64,
    /// The block's reference under `torque_limit`: `off` (on the clock, the paper's) or
    /// `dynamic` (slowed until its torque fits, a safe stop when none does;
    /// `online::time_scaling`).
    #[serde(default)]
    pub time_scaling: TimeScalingMode,
    /// Share of each joint's limit the scaled reference's feedforward may use.
    #[serde(default = "default_time_scaling_margin")]
    pub time_scaling_margin: f64,
    /// How fast the speed of the scaled reference may fall, 1/s (it rises at a quarter of this).
    #[serde(default = "default_time_scaling_rate")]
    pub time_scaling_rate: f64,
    /// Below this speed no scaling fits: the reference is brought to rest and held.
    #[serde(default = "default_time_scaling_min_speed")]
    pub time_scaling_min_speed: f64,
    /// How far ahead along the path the demand is checked, s of path time.
    #[serde(default = "default_time_scaling_lookahead")]
    pub time_scaling_lookahead: f64,
}

impl Default for OnlineConfig {
    fn default() -> Self {
        Self {
            bad_measurement: SafeOutput::default(),
            observer_torque: ObserverTorque::default(),
            anti_windup: AntiWindup::default(),
            sensor_accommodation: SensorAccommodationMode::default(),
            sensor_velocity_jump: default_sensor_velocity_jump(),
            reconstruction_bandwidth: default_reconstruction_bandwidth(),
            reconstruction_model_horizon: default_reconstruction_model_horizon(),
            max_clock_gap: default_max_clock_gap(),
            time_scaling: TimeScalingMode::default(),
            time_scaling_margin: default_time_scaling_margin(),
            time_scaling_rate: default_time_scaling_rate(),
            time_scaling_min_speed: default_time_scaling_min_speed(),
            time_scaling_lookahead: default_time_scaling_lookahead(),
        }
    }
}

/// 0.01 rad/s in one sample: 10 rad/s^2 at 1 kHz beyond the model's acceleration, above what an
/// actuator fault of the paper adds in a sample once the observer follows it, far below the
/// change a frozen or noisy velocity channel makes.
pub fn default_sensor_velocity_jump() -> f64 {
    0.01
}

/// 100 rad/s (16 Hz): above the paper's motion (0.1-0.5 Hz harmonics), below the sample rate.
pub fn default_reconstruction_bandwidth() -> f64 {
    100.0
}

/// 0.8: a fifth of each limit is left to the feedback that rejects what the model misses.
pub fn default_time_scaling_margin() -> f64 {
    0.8
}

/// 2 per second: from full speed to half in 0.25 s, within the lookahead.
pub fn default_time_scaling_rate() -> f64 {
    2.0
}

/// 0.1: a tenth of the planned speed, below which the motion is not worth keeping.
pub fn default_time_scaling_min_speed() -> f64 {
    0.1
}

/// 0.5 s of path: what slowing from full speed to the minimum covers at the default rate.
pub fn default_time_scaling_lookahead() -> f64 {
    0.5
}

/// 1 s: an acceleration error of 0.1 rad/s^2 (a twentieth of the detector's threshold) moves
/// the open-loop position by 50 mrad in that time.
pub fn default_reconstruction_model_horizon() -> f64 {
    1.0
}

/// 10 samples: a control thread that misses more than that has lost its clock, not a cycle.
fn default_max_clock_gap() -> f64 {
    crate::online::DEFAULT_MAX_CLOCK_GAP
}

/// What happens when the reference leaves the robot model's joint ranges (qlim).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceCheck {
    /// The run is refused before its first sample, naming joint, value and range.
    #[default]
    Error,
    /// The run goes ahead; metrics count the samples outside qlim (`limit_violations`).
    Allow,
}

/// Output constraints: the joint ranges of the robot model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointLimitsConfig {
    /// q_d(t) at the run's sample times against the model's qlim.
    #[serde(default)]
    pub reference: ReferenceCheck,
}

/// How the true plant differs from the controllers' model (beyond faults and (61)-(62)): the
/// mismatch a real arm, or an independent simulator such as MuJoCo, brings. Zero everywhere
/// is the matched model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantMismatch {
    /// Viscous damping per joint, N m s/rad (MuJoCo `damping`); empty: none.
    #[serde(default)]
    pub damping: Vec<f64>,
    /// Coulomb (dry) friction per joint, N m (MuJoCo `frictionloss`); empty: none.
    #[serde(default)]
    pub frictionloss: Vec<f64>,
    /// Velocity below which ftc's plant smooths the dry friction (`tanh(q'/v)`), rad/s.
    #[serde(default = "default_coulomb_velocity")]
    pub coulomb_velocity: f64,
    /// Relative error of every motor's reflected inertia (armature): the plant has `1 + e` times.
    #[serde(default)]
    pub armature_error: f64,
    /// Point mass carried at the tool (the wrist centre), kg.
    #[serde(default)]
    pub payload: f64,
    /// Samples between a command and the plant receiving it.
    #[serde(default)]
    pub actuation_delay: usize,
}

fn default_coulomb_velocity() -> f64 {
    0.01
}

impl Default for PlantMismatch {
    fn default() -> Self {
        Self { damping: vec![], frictionloss: vec![], coulomb_velocity: default_coulomb_velocity(), armature_error: 0.0, payload: 0.0, actuation_delay: 0 }
    }
}

impl PlantMismatch {
    /// The matched model: nothing differs.
    pub fn is_matched(&self) -> bool {
        let zero = |v: &[f64]| v.iter().all(|x| *x == 0.0);
        zero(&self.damping) && zero(&self.frictionloss) && self.armature_error == 0.0 && self.payload == 0.0 && self.actuation_delay == 0
    }
}

/// Which files a run writes besides metrics.json (always written).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// `runs/<id>.csv`, one row per control sample.
    pub csv: bool,
    /// SVG and PNG figures.
    pub figures: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Self { csv: true, figures: true }
    }
}

/// Everything one run needs. Joint numbers in faults, sensor faults, friction and locks are
/// 1-based.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// E.g. `paper-fault`.
    pub name: String,
    /// One line for listings.
    pub description: String,
    /// Metric windows [start, end), s; the last one includes its end.
    pub windows: Vec<[f64; 2]>,
    /// Per joint |tau| limit applied before the plant, N m; none if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<Vec<f64>>,
    /// Per joint |tau_k - tau_(k-1)| <= rate h, N m/s; none if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_rate_limit: Option<Vec<f64>>,
    /// The arm: the controllers' model, and the plant's before `[plant]` changes it.
    pub robot: RobotSpec,
    /// Controller and observers unless the command line says otherwise.
    pub run: RunChoice,
    /// q_d(t), (60) in the paper's scenarios.
    pub trajectory: TrajectorySpec,
    /// x(0) relative to q_d(0).
    pub initial: InitialState,
    /// Sample period, plant sub-steps and duration (SPEC section 3).
    pub timing: Timing,
    /// The divergence guard (TOML `[limits]`).
    #[serde(rename = "limits")]
    pub guard: DivergenceGuard,
    /// Faults of the plant (1) with their time profiles (4), e.g. (59), (63).
    #[serde(default)]
    pub faults: Vec<Fault>,
    /// Faults of the position and velocity sensors: they corrupt the measurement, not the plant.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensor_faults: Vec<SensorFault>,
    /// F(q, q') of (61), one term per joint; none if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<Vec<FrictionTerm>>,
    /// tau_d(t) of (62), one series per joint, N m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub disturbance: Option<Vec<TrigSeries>>,
    /// Measurement noise; none if absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<SensorNoise>,
    /// The plant's differences from the controllers' model; none: matched.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<PlantMismatch>,
    /// The model's declared uncertainty, for `detection.threshold_mode = "adaptive"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
    /// Observer gains.
    pub observers: ObserverConfig,
    /// Controller gains.
    pub controllers: ControllerConfig,
    /// Detection thresholds and windows.
    pub detection: DetectionConfig,
    /// The online block's behaviour on bad measurements and saturation.
    #[serde(default)]
    pub online: OnlineConfig,
    /// What to do when q_d leaves qlim.
    #[serde(default)]
    pub joint_limits: JointLimitsConfig,
    /// Files a run writes.
    #[serde(default)]
    pub outputs: Outputs,
}

/// What one run drives and watches: a controller, optionally a driving observer, monitors.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Names the run's outputs, e.g. `fault-gfxtsmc`.
    pub id: String,
    /// The scenario's name.
    pub scenario: String,
    /// One of [`CONTROLLERS`].
    pub controller: String,
    /// The driving observer, one of [`OBSERVERS`]; only for a controller that uses one.
    pub observer: Option<String>,
    /// Observers that only watch.
    pub monitors: Vec<String>,
}

impl RunSpec {
    /// The run a scenario names in its `[run]` table.
    pub fn of(s: &Scenario) -> RunSpec {
        RunSpec { id: format!("{}-{}", s.name, s.run.controller), scenario: s.name.clone(), controller: s.run.controller.clone(), observer: s.run.observer.clone(), monitors: s.run.monitors.clone() }
    }

    /// The six runs of `ftc paper`.
    pub fn paper_runs() -> Vec<RunSpec> {
        let r = |id: &str, scenario: &str, controller: &str, observer: Option<&str>, monitors: &[&str]| RunSpec {
            id: id.into(),
            scenario: scenario.into(),
            controller: controller.into(),
            observer: observer.map(Into::into),
            monitors: monitors.iter().map(|m| m.to_string()).collect(),
        };
        let mut runs = Self::fault_runs("fault", "paper-fault");
        runs.extend([
            r("lumped-nftsmc", "paper-lumped", "nftsmc", None, &[]),
            r("lumped-gfxtsmc", "paper-lumped", "gfxtsmc", Some("fxtsosmo"), &["fxtsmo"]),
            r("fault-literal-gfxtsmc", "paper-fault-literal", "gfxtsmc", Some("fxtsosmo"), &["fxtsmo"]),
        ]);
        runs
    }

    /// The paper's comparison on `scenario`: CTC, NFTSMC, GFxTSMC driven by the FxTSOSMO with
    /// the FxTSMO watching; ids `PREFIX-LAW`.
    pub fn fault_runs(prefix: &str, scenario: &str) -> Vec<RunSpec> {
        let r = |controller: &str, observer: Option<&str>, monitors: &[&str]| RunSpec {
            id: format!("{prefix}-{controller}"),
            scenario: scenario.into(),
            controller: controller.into(),
            observer: observer.map(Into::into),
            monitors: monitors.iter().map(|m| m.to_string()).collect(),
        };
        vec![r("ctc", None, &[]), r("nftsmc", None, &[]), r("gfxtsmc", Some("fxtsosmo"), &["fxtsmo"])]
    }
}

/// Why a scenario cannot make a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// Values out of range, all of them.
    #[error("scenario '{scenario}' is invalid:\n{}", .errors.iter().map(|e| format!("  - {e}")).collect::<Vec<_>>().join("\n"))]
    Invalid {
        /// The scenario's name.
        scenario: String,
        /// Every field that fails its check.
        errors: Vec<FieldError>,
    },
    /// A controller or observer name that does not exist.
    #[error("unknown {what} '{name}'; valid names: {}", .valid.join(", "))]
    UnknownName {
        /// `controller` or `observer`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names there are.
        valid: Vec<&'static str>,
    },
    /// Valid parts that do not fit together (a driver for a law without compensation, a
    /// joint count the model does not have, ...).
    #[error("{0}")]
    Combination(String),
}

impl Scenario {
    /// Number of actuated joints of a built-in robot, locked joints removed; None for a robot
    /// from a file (known once the CLI has read it) or an unknown name.
    pub fn builtin_dof(&self) -> Option<usize> {
        let full = match self.robot.builtin.as_deref()? {
            "puma560-akb" => 3,
            name => ftc_dynamics::builtin(engine_name(name)?)?.dof(),
        };
        Some(full.saturating_sub(self.robot.lock.len()))
    }

    /// Joint count used by validation: the built-in's, or the file robot's once known.
    pub fn dof(&self) -> usize {
        self.builtin_dof().unwrap_or(self.initial.position_offset.len())
    }

    /// Earliest fault onset per joint (None if the joint never faults).
    pub fn fault_times(&self) -> Vec<Option<f64>> {
        let mut t = vec![None; self.dof()];
        for f in &self.faults {
            if let Some(slot) = f.joint.checked_sub(1).and_then(|j| t.get_mut(j)) {
                *slot = Some(slot.map_or(f.profile.onset, |v: f64| v.min(f.profile.onset)));
            }
        }
        t
    }
}

impl Scenario {
    /// Time before which a run of `self` and one of `other` (same run choice) compute the
    /// same samples: they may differ only in faults, and a fault acts from its onset on
    /// (gamma = 0 before it). Infinite if the two are the same run; None if anything but
    /// faults differs.
    pub fn shared_until(&self, other: &Scenario) -> Option<f64> {
        let strip = |s: &Scenario| Scenario { name: String::new(), description: String::new(), faults: Vec::new(), ..s.clone() };
        if self.faults.len() != other.faults.len() || strip(self) != strip(other) {
            return None;
        }
        let differing = self.faults.iter().zip(&other.faults).filter(|(a, b)| a != b);
        Some(differing.map(|(a, b)| a.profile.onset.min(b.profile.onset)).fold(f64::INFINITY, f64::min))
    }

    /// The reference q_d(t) of `[trajectory]` for M joints (validated first: M is the
    /// scenario's joint count).
    pub fn trajectory<const M: usize>(&self) -> AnyTrajectory<M> {
        let vector = |v: &[f64]| nalgebra::SVector::<f64, M>::from_fn(|i, _| v[i]);
        match &self.trajectory {
            TrajectorySpec::Harmonic { omega, joints } => AnyTrajectory::Harmonic(HarmonicTrajectory { omega: *omega, joints: std::array::from_fn(|i| joints[i]) }),
            TrajectorySpec::Sines { joints } => AnyTrajectory::SineSum(SineSumTrajectory { joints: std::array::from_fn(|i| joints[i].clone()) }),
            TrajectorySpec::Quintic { start, goal, t0, duration } => AnyTrajectory::Quintic(QuinticTrajectory { start: vector(start), goal: vector(goal), t0: *t0, duration: *duration }),
        }
    }
}
