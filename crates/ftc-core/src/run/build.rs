//! From a validated scenario and a run choice to the blocks of one run.

use nalgebra::SVector;

use super::BuiltRun;
use crate::control::{AdaptiveSmc, Adrc, BoundaryLayerSmc, ComputedTorque, Controller, NonsingularFastTerminalSmc, NonsingularFixedTimeSmc, SuperTwistingSmc, TimeDelayControl};
use crate::fault::{Friction, FrictionTerm, JointFriction, SensorFault, SensorFaults, Uncertainty};
use crate::observer::{ConsistencyParams, FaultDetector, FaultIdentifier, FixedTimeSlidingModeObserver, FixedTimeSuperTwistingObserver, GeneralizedMomentumObserver, HealthyResidualBound, NonlinearDisturbanceObserver, Observer, SensorConsistencyMonitor};
use crate::online::{AccommodationParams, DynamicTimeScaling, FaultTolerantController, InputLimits, ObserverSlot, OnlineParts, Role, SensorAccommodation, TimeScalingParams};
use crate::plant::FaultyPlant;
use crate::robot::{MismatchedModel, Puma560Akb, RobotModel};
use crate::scenario::{RunSpec, Scenario, ScenarioError, CONTROLLERS, OBSERVERS, PAPER_JOINTS};
use crate::sim::MeasurementNoise;
use crate::state::JointState;
use crate::trajectory::Trajectory;

fn unknown(what: &'static str, name: &str, valid: &[&'static str]) -> ScenarioError {
    ScenarioError::UnknownName { what, name: name.into(), valid: valid.to_vec() }
}

fn vector<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}

fn observer<const M: usize>(scenario: &Scenario, name: &str) -> Result<Box<dyn Observer<M>>, ScenarioError> {
    match name {
        "fxtsmo" => Ok(Box::new(FixedTimeSlidingModeObserver::<M>::new(scenario.observers.fxtsmo))),
        "fxtsosmo" => Ok(Box::new(FixedTimeSuperTwistingObserver::<M>::new(scenario.observers.fxtsosmo))),
        "momentum" => Ok(Box::new(GeneralizedMomentumObserver::<M>::new(scenario.observers.momentum))),
        "ndo" => Ok(Box::new(NonlinearDisturbanceObserver::<M>::new(scenario.observers.ndo))),
        _ => Err(unknown("observer", name, &OBSERVERS)),
    }
}

/// The residual's window and per-joint threshold: `sensor_threshold` plus five standard
/// deviations of the residual under the scenario's `[noise]`, so noise alone does not alarm.
fn sensor_consistency<const M: usize>(scenario: &Scenario) -> ConsistencyParams<M> {
    let (w, h) = (scenario.detection.sensor_window, scenario.timing.sample_period);
    let floor = |i: usize| scenario.noise.as_ref().map_or(0.0, |n| ConsistencyParams::<M>::noise_floor(w, h, n.position_std[i], n.velocity_std[i]));
    ConsistencyParams { window: w, threshold: SVector::from_fn(|i, _| scenario.detection.sensor_threshold + 5.0 * floor(i)) }
}

/// The accommodation's settings: the velocity surprise raised by five standard deviations of
/// a one-sample velocity difference under `[noise]`.
fn accommodation<const M: usize>(scenario: &Scenario) -> AccommodationParams<M> {
    let o = &scenario.online;
    let floor = |i: usize| scenario.noise.as_ref().map_or(0.0, |n| std::f64::consts::SQRT_2 * n.velocity_std[i]);
    AccommodationParams { velocity_jump: SVector::from_fn(|i, _| o.sensor_velocity_jump + 5.0 * floor(i)), bandwidth: o.reconstruction_bandwidth, model_horizon: o.reconstruction_model_horizon }
}

/// The time scaling's settings; it rises at a quarter of the rate it falls, so that it does not
/// hunt between speeds, and checks the lookahead at five path times.
fn time_scaling(scenario: &Scenario) -> TimeScalingParams {
    let o = &scenario.online;
    TimeScalingParams { margin: o.time_scaling_margin, rate_down: o.time_scaling_rate, rate_up: 0.25 * o.time_scaling_rate, min_speed: o.time_scaling_min_speed, lookahead: o.time_scaling_lookahead, points: 5 }
}

/// The online block of a run: reference, observers, detector, identification, controller and
/// torque limits from the scenario's robot, `[run]`, gains, timing and trajectory (no plant, no
/// faults). `nominal` is the controllers' model. Validates the scenario first.
pub fn online_block<R: RobotModel<M> + MismatchedModel, const M: usize>(scenario: &Scenario, run: &RunSpec, nominal: R) -> Result<FaultTolerantController<R, M>, ScenarioError> {
    scenario.validate()?;
    if scenario.dof() != M {
        return Err(ScenarioError::Combination(format!("scenario '{}' describes {} joints but the model has {M}", scenario.name, scenario.dof())));
    }
    let (c, h) = (&scenario.controllers, scenario.timing.sample_period);
    let controller: Box<dyn Controller<M>> = match run.controller.as_str() {
        "ctc" => Box::new(ComputedTorque { p: c.ctc }),
        "nftsmc" => Box::new(NonsingularFastTerminalSmc::new(c.nftsmc)),
        "gfxtsmc" => Box::new(NonsingularFixedTimeSmc::new(c.gfxtsmc)),
        "smc" => Box::new(BoundaryLayerSmc { p: c.smc }),
        "stsmc" => Box::new(SuperTwistingSmc::<M>::new(c.stsmc, h)),
        "asmc" => Box::new(AdaptiveSmc::<M>::new(c.asmc, h)),
        "tde" => Box::new(TimeDelayControl::<M>::new(&c.tde, h)),
        "adrc" => Box::new(Adrc::<M>::new(c.adrc, h)),
        other => return Err(unknown("controller", other, &CONTROLLERS)),
    };
    if run.observer.is_some() && !controller.uses_compensation() {
        return Err(ScenarioError::Combination(format!(
            "controller '{}' uses no observer compensation, so no observer can drive it; attach one with --monitor instead",
            run.controller
        )));
    }
    let names: Vec<(&str, Role)> = run.observer.iter().map(|o| (o.as_str(), Role::Driver)).chain(run.monitors.iter().map(|m| (m.as_str(), Role::Monitor))).collect();
    let mut observers = Vec::new();
    for (i, (name, role)) in names.iter().enumerate() {
        if names[..i].iter().any(|(n, _)| n == name) {
            return Err(ScenarioError::Combination(format!("observer '{name}' is attached twice; each observer may appear once")));
        }
        let detector = FaultDetector::new(vector(&scenario.detection.threshold), scenario.detection.dwell);
        let identifier = FaultIdentifier::new(&scenario.detection.identification(), h, run.observer.is_some());
        observers.push(ObserverSlot::new(observer(scenario, name)?, detector, identifier, *role));
    }
    let healthy_bound = scenario.uncertainty.as_ref().map(|u| HealthyResidualBound::new(&nominal, u, h)).transpose().map_err(|e| ScenarioError::Combination(e.to_string()))?;
    Ok(FaultTolerantController::new(OnlineParts {
        nominal,
        trajectory: scenario.trajectory::<M>(),
        controller,
        observers,
        sensor: SensorConsistencyMonitor::new(sensor_consistency::<M>(scenario), h),
        accommodation: (!scenario.online.sensor_accommodation.is_off()).then(|| SensorAccommodation::new(accommodation::<M>(scenario), h)),
        time_scaling: (!scenario.online.time_scaling.is_off()).then(|| DynamicTimeScaling::new(time_scaling(scenario))),
        input_limits: InputLimits { torque: scenario.torque_limit.as_ref().map(|l| vector(l)), rate: scenario.torque_rate_limit.as_ref().map(|l| vector(l)) },
        observer_torque: scenario.online.observer_torque,
        anti_windup: scenario.online.anti_windup,
        guard: scenario.guard,
        sample_period: h,
        safe_output: scenario.online.bad_measurement,
        healthy_bound,
        adaptive_threshold: !scenario.detection.threshold_mode.is_fixed(),
        detection_domain: scenario.detection.domain,
        max_clock_gap: scenario.online.max_clock_gap,
    }))
}

impl<R: RobotModel<M> + MismatchedModel + Clone, const M: usize> BuiltRun<R, M> {
    /// Validates the scenario and the combination, then builds every block of the run on
    /// `robot`: the controllers' nominal model, and the plant's true model once changed by the
    /// scenario's `[plant]` (motor inertia, payload, joint friction, actuation delay).
    pub fn new(scenario: &Scenario, run: &RunSpec, robot: R) -> Result<Self, ScenarioError> {
        let online = online_block(scenario, run, robot.clone())?;
        scenario.check_reference_limits::<M>(&robot.joint_limits())?;
        let mismatch = scenario.plant.clone().unwrap_or_default();
        let plant_robot = if mismatch.armature_error != 0.0 || mismatch.payload != 0.0 { robot.mismatched(mismatch.armature_error, mismatch.payload).map_err(|e| ScenarioError::Combination(e.to_string()))? } else { robot };
        let per_joint = |v: &[f64]| if v.is_empty() { SVector::zeros() } else { vector::<M>(v) };
        let joint_friction = (!mismatch.damping.is_empty() || !mismatch.frictionloss.is_empty())
            .then(|| JointFriction { damping: per_joint(&mismatch.damping), frictionloss: per_joint(&mismatch.frictionloss), coulomb_velocity: mismatch.coulomb_velocity });
        let fault_times = scenario.fault_times();
        let fault_times: [Option<f64>; M] = std::array::from_fn(|i| fault_times[i]);
        let mut faults = scenario.faults.clone();
        for f in &mut faults {
            f.joint -= 1;
        }
        let friction = scenario.friction.as_ref().map(|fr| Friction { joints: std::array::from_fn(|i| FrictionTerm { position_joint: fr[i].position_joint - 1, ..fr[i] }) });
        let disturbance = scenario.disturbance.as_ref().map(|d| std::array::from_fn(|i| d[i].clone()));
        let plant = FaultyPlant::new(plant_robot, Uncertainty { faults, friction, disturbance, joint_friction });
        let r0 = scenario.trajectory::<M>().at(0.0);
        let x0 = JointState { q: r0.q + vector::<M>(&scenario.initial.position_offset), qd: vector(&scenario.initial.velocity) };
        let noise = scenario.noise.as_ref().map(|n| MeasurementNoise::new(n.seed, vector(&n.position_std), vector(&n.velocity_std)));
        let sensor_faults: Vec<_> = scenario.sensor_faults.iter().map(|f| SensorFault { joint: f.joint - 1, ..*f }).collect();
        let sensor_faults = SensorFaults::new(&sensor_faults);
        Ok(BuiltRun { plant, online, x0, timing: scenario.timing, guard: scenario.guard, noise, sensor_faults, fault_times, actuation_delay: mismatch.actuation_delay })
    }
}

impl BuiltRun<Puma560Akb, PAPER_JOINTS> {
    /// The run on the paper's closed-form PUMA 560 (the paper's scenarios); a scenario naming
    /// another robot is refused (build it through [`super::AnyRun`] or [`BuiltRun::new`]).
    pub fn akb(scenario: &Scenario, run: &RunSpec) -> Result<Self, ScenarioError> {
        if scenario.robot.builtin.as_deref() != Some("puma560-akb") {
            return Err(ScenarioError::Combination(format!("scenario '{}' does not use the closed-form puma560-akb; build it with BuiltRun::new and its model, or AnyRun::build", scenario.name)));
        }
        Self::new(scenario, run, Puma560Akb::new())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_names_list_valid_ones() {
        let s = Scenario::paper_fault();
        let mut run = RunSpec::paper_runs()[0].clone();
        run.controller = "pid".into();
        let msg = BuiltRun::akb(&s, &run).err().unwrap().to_string();
        assert!(msg.contains("unknown controller 'pid'") && msg.contains("ctc, nftsmc, gfxtsmc, smc, stsmc, asmc, tde, adrc"), "{msg}");
    }
}
