//! From a validated scenario and a run choice to the blocks of one run.

use nalgebra::SVector;

use super::*;
use crate::control::{ComputedTorque, Controller, NonsingularFastTerminalSmc, NonsingularFixedTimeSmc};
use crate::fault::{Friction, JointFriction, SensorFaults, Uncertainty};
use crate::metrics::{MetricsAccumulator, RunMetrics};
use crate::observer::{ConsistencyParams, FaultDetector, FaultIdentifier, FixedTimeSlidingModeObserver, FixedTimeSuperTwistingObserver, Observer, SensorConsistencyMonitor};
use crate::online::{FaultTolerantController, InputLimits, ObserverSlot, OnlineParts, Role};
use crate::plant::{ActuationDelay, FaultyPlant, JointState, Plant};
use crate::robot::{MismatchedModel, Puma560Akb, RobotModel};
use crate::sim::{simulate, MeasurementNoise, Outcome, Recorder, RecordingSink, SimResult};
use crate::trajectory::{AnyTrajectory, HarmonicTrajectory, QuinticTrajectory, SineSumTrajectory, Trajectory};

/// The blocks of one run, ready for [`PreparedRun::simulate`]: the plant and the online block
/// that drives it.
pub struct PreparedRun<R, const N: usize> {
    pub plant: FaultyPlant<R, N>,
    pub online: FaultTolerantController<R, N>,
    pub x0: JointState<N>,
    pub timing: Timing,
    pub limits: Limits,
    pub noise: Option<MeasurementNoise<N>>,
    /// The sensor faults, applied to the measurement after the noise.
    pub sensor_faults: SensorFaults<N>,
    /// True onset per joint, to score the detector.
    pub fault_times: [Option<f64>; N],
    /// Samples between a command and the plant receiving it (`plant.actuation_delay`).
    pub actuation_delay: usize,
}

impl<R: RobotModel<N>, const N: usize> PreparedRun<R, N> {
    /// The run from x0 with every sample in a recording.
    pub fn simulate(&mut self) -> SimResult<N> {
        let mut sink = RecordingSink::new(self.online.observers(), self.timing.intervals() + 1);
        let outcome = self.simulate_into(&mut sink);
        SimResult { recording: sink.recording, stop: outcome.stop, detection: outcome.detection, joint_limits: outcome.joint_limits }
    }

    /// The same run with another plant in place of ftc's (an independent simulator carrying
    /// the scenario's faults and mismatch itself), made from ftc's plant for what it may borrow
    /// (the faults' time inputs, the kinematics); the actuation delay is still applied here.
    pub fn simulate_on<'a, P: Plant<N>>(&'a mut self, make: impl FnOnce(&'a FaultyPlant<R, N>) -> P) -> SimResult<N> {
        let mut sink = RecordingSink::new(self.online.observers(), self.timing.intervals() + 1);
        let mut plant = ActuationDelay::new(make(&self.plant), self.actuation_delay);
        let o = simulate(&mut plant, &mut self.online, &self.timing, &self.limits, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, &mut sink);
        SimResult { recording: sink.recording, stop: o.stop, detection: o.detection, joint_limits: o.joint_limits }
    }

    /// The run from x0 with its samples handed to `recorder` (see [`crate::sim::advance`]).
    pub fn simulate_into<S: Recorder<N>>(&mut self, recorder: &mut S) -> Outcome<N> {
        let mut plant = ActuationDelay::new(&mut self.plant, self.actuation_delay);
        simulate(&mut plant, &mut self.online, &self.timing, &self.limits, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, recorder)
    }

    /// The run's metrics without its recording (all a sweep keeps); equal to
    /// `metrics::compute` of [`PreparedRun::simulate`]. `scenario` is the one built from.
    pub fn simulate_metrics(&mut self, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let mut acc = MetricsAccumulator::new(&scenario.windows, self.online.observers().len(), self.timing.intervals() + 1, self.online.nominal().joint_limits());
        let outcome = self.simulate_into(&mut acc);
        acc.finish(run, scenario, &outcome)
    }
}

fn unknown(what: &'static str, name: &str, valid: &[&'static str]) -> ScenarioError {
    ScenarioError::UnknownName { what, name: name.into(), valid: valid.to_vec() }
}

fn vector<const N: usize>(v: &[f64]) -> SVector<f64, N> {
    SVector::from_fn(|i, _| v[i])
}

impl Scenario {
    /// Builds the run on the explicit AKB PUMA 560 (the paper's scenarios); other robots go
    /// through [`Scenario::build_with`].
    pub fn build(&self, run: &RunSpec) -> Result<PreparedRun<Puma560Akb, N>, ScenarioError> {
        if self.robot.builtin.as_deref() != Some("puma560-akb") {
            return Err(ScenarioError::Combination(format!("scenario '{}' does not use the closed-form puma560-akb; build it with build_with and its model", self.name)));
        }
        self.build_with(run, Puma560Akb::new())
    }

    fn observer<const M: usize>(&self, name: &str) -> Result<Box<dyn Observer<M>>, ScenarioError> {
        match name {
            "fxtsmo" => Ok(Box::new(FixedTimeSlidingModeObserver::<M>::new(self.observers.fxtsmo))),
            "fxtsosmo" => Ok(Box::new(FixedTimeSuperTwistingObserver::<M>::new(self.observers.fxtsosmo))),
            _ => Err(unknown("observer", name, &OBSERVERS)),
        }
    }

    pub(super) fn trajectory<const M: usize>(&self) -> AnyTrajectory<M> {
        match &self.trajectory {
            TrajectorySpec::Harmonic { omega, joints } => AnyTrajectory::Harmonic(HarmonicTrajectory { omega: *omega, joints: std::array::from_fn(|i| joints[i]) }),
            TrajectorySpec::Sines { joints } => AnyTrajectory::SineSum(SineSumTrajectory { joints: std::array::from_fn(|i| joints[i].clone()) }),
            TrajectorySpec::Quintic { start, goal, t0, duration } => AnyTrajectory::Quintic(QuinticTrajectory { start: vector(start), goal: vector(goal), t0: *t0, duration: *duration }),
        }
    }

    /// The online block of a run: reference, observers, detector, identification, controller
    /// and torque limits from the scenario's robot, [run], gains, timing and trajectory (no
    /// plant, no faults). `nominal` is the controllers' model.
    pub fn online_controller<R: RobotModel<M>, const M: usize>(&self, run: &RunSpec, nominal: R) -> Result<FaultTolerantController<R, M>, ScenarioError> {
        self.validate()?;
        if self.dof() != M {
            return Err(ScenarioError::Combination(format!("scenario '{}' describes {} joints but the model has {M}", self.name, self.dof())));
        }
        let controller: Box<dyn Controller<M>> = match run.controller.as_str() {
            "ctc" => Box::new(ComputedTorque { p: self.controllers.ctc }),
            "nftsmc" => Box::new(NonsingularFastTerminalSmc::new(self.controllers.nftsmc)),
            "gfxtsmc" => Box::new(NonsingularFixedTimeSmc::new(self.controllers.gfxtsmc)),
            other => return Err(unknown("controller", other, &CONTROLLERS)),
        };
        if run.observer.is_some() && !controller.uses_compensation() {
            return Err(ScenarioError::Combination(format!(
                "controller '{}' uses no observer compensation, so no observer can drive it; attach one with --monitor instead",
                run.controller
            )));
        }
        let names: Vec<(&str, Role)> = run.observer.iter().map(|o| (o.as_str(), Role::Driver)).chain(run.monitors.iter().map(|m| (m.as_str(), Role::Monitor))).collect();
        let h = self.timing.sample_period;
        let mut observers = Vec::new();
        for (i, (name, role)) in names.iter().enumerate() {
            if names[..i].iter().any(|(n, _)| n == name) {
                return Err(ScenarioError::Combination(format!("observer '{name}' is attached twice; each observer may appear once")));
            }
            let detector = FaultDetector::new(vector(&self.detection.threshold), self.detection.dwell);
            let identifier = FaultIdentifier::new(self.detection.identification_window, h, run.observer.is_some());
            observers.push(ObserverSlot::new(self.observer(name)?, detector, identifier, *role));
        }
        Ok(FaultTolerantController::new(OnlineParts {
            nominal,
            trajectory: self.trajectory::<M>(),
            controller,
            observers,
            sensor: SensorConsistencyMonitor::new(self.sensor_consistency::<M>(), h),
            input_limits: InputLimits { torque: self.torque_limit.as_ref().map(|l| vector(l)), rate: self.torque_rate_limit.as_ref().map(|l| vector(l)) },
            observer_torque: self.online.observer_torque,
            anti_windup: self.online.anti_windup,
            limits: self.limits,
            sample_period: h,
            safe_output: self.online.bad_measurement,
        }))
    }

    /// The residual's window and per-joint threshold: `sensor_threshold` plus five standard
    /// deviations of the residual under the scenario's `[noise]`, so noise alone does not alarm.
    fn sensor_consistency<const M: usize>(&self) -> ConsistencyParams<M> {
        let (w, h) = (self.detection.sensor_window, self.timing.sample_period);
        let floor = |i: usize| self.noise.as_ref().map_or(0.0, |n| ConsistencyParams::<M>::noise_floor(w, h, n.position_std[i], n.velocity_std[i]));
        ConsistencyParams { window: w, threshold: SVector::from_fn(|i, _| self.detection.sensor_threshold + 5.0 * floor(i)) }
    }

    /// Validates the scenario and the combination, then builds every block of the run on
    /// `robot`: the controllers' nominal model, and the plant's true model once changed by the
    /// scenario's `[plant]` (motor inertia, payload, joint friction, actuation delay).
    pub fn build_with<R: RobotModel<M> + MismatchedModel + Clone, const M: usize>(&self, run: &RunSpec, robot: R) -> Result<PreparedRun<R, M>, ScenarioError> {
        let online = self.online_controller(run, robot.clone())?;
        self.check_reference_limits::<M>(&robot.joint_limits())?;
        let mismatch = self.plant.clone().unwrap_or_default();
        let plant_robot = if mismatch.armature_error != 0.0 || mismatch.payload != 0.0 { robot.mismatched(mismatch.armature_error, mismatch.payload).map_err(ScenarioError::Combination)? } else { robot };
        let per_joint = |v: &[f64]| if v.is_empty() { SVector::zeros() } else { vector::<M>(v) };
        let joint_friction = (!mismatch.damping.is_empty() || !mismatch.frictionloss.is_empty())
            .then(|| JointFriction { damping: per_joint(&mismatch.damping), frictionloss: per_joint(&mismatch.frictionloss), coulomb_velocity: mismatch.coulomb_velocity });
        let fault_times = self.fault_times();
        let fault_times: [Option<f64>; M] = std::array::from_fn(|i| fault_times[i]);
        let mut faults = self.faults.clone();
        for f in &mut faults {
            f.joint -= 1;
        }
        let friction = self.friction.as_ref().map(|fr| Friction { joints: std::array::from_fn(|i| FrictionTerm { position_joint: fr[i].position_joint - 1, ..fr[i] }) });
        let disturbance = self.disturbance.as_ref().map(|d| std::array::from_fn(|i| d[i].clone()));
        let plant = FaultyPlant::new(plant_robot, Uncertainty { faults, friction, disturbance, joint_friction });
        let r0 = self.trajectory::<M>().at(0.0);
        let x0 = JointState { q: r0.q + vector::<M>(&self.initial.position_offset), qd: vector(&self.initial.velocity) };
        let noise = self.noise.as_ref().map(|n| MeasurementNoise::new(n.seed, vector(&n.position_std), vector(&n.velocity_std)));
        let sensor_faults: Vec<_> = self.sensor_faults.iter().map(|f| crate::fault::SensorFault { joint: f.joint - 1, ..*f }).collect();
        let sensor_faults = SensorFaults::new(&sensor_faults);
        Ok(PreparedRun { plant, online, x0, timing: self.timing, limits: self.limits, noise, sensor_faults, fault_times, actuation_delay: mismatch.actuation_delay })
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
        let msg = s.build(&run).err().unwrap().to_string();
        assert!(msg.contains("unknown controller 'pid'") && msg.contains("ctc, nftsmc, gfxtsmc"), "{msg}");
    }
}
