//! Runs: the blocks of one run built from a scenario ([`BuiltRun`]), the start that runs alike
//! share ([`Prefix`]), several runs in lockstep, the robot a scenario names, and the one value
//! over every arm type a run can have ([`AnyRun`]). This is where a scenario (data) meets the
//! simulator.

mod any_run;
mod build;
mod lockstep;
mod prefix;
mod robot;

pub use any_run::{AnyRun, Built, ControllerFactory, RecordedRun, SharedPrefix};
pub use build::online_block;
pub use prefix::Prefix;
pub use robot::{lock, resolve_robot, RobotError, RobotSource};

use crate::fault::SensorFaults;
use crate::metrics::{MetricsAccumulator, RunMetrics};
use crate::online::FaultTolerantController;
use crate::plant::{ActuationDelay, FaultyPlant, Plant};
use crate::robot::RobotModel;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{simulate, MeasurementNoise, Outcome, Recorder, RecordingSink, SimResult};
use crate::state::{DivergenceGuard, JointState, Timing};

/// The blocks of one run, ready for [`BuiltRun::simulate`]: the plant and the online block
/// that drives it.
pub struct BuiltRun<R, const N: usize> {
    /// ftc's plant: the scenario's true model with its faults, friction and disturbance.
    pub plant: FaultyPlant<R, N>,
    /// The online block that drives it.
    pub online: FaultTolerantController<R, N>,
    /// The initial state x(0).
    pub x0: JointState<N>,
    /// Sample period, sub-steps and duration.
    pub timing: Timing,
    /// The divergence guard.
    pub guard: DivergenceGuard,
    /// Measurement noise on what the online block sees; None: exact measurements.
    pub noise: Option<MeasurementNoise<N>>,
    /// The sensor faults, applied to the measurement after the noise.
    pub sensor_faults: SensorFaults<N>,
    /// True onset per joint, to score the detector.
    pub fault_times: [Option<f64>; N],
    /// Samples between a command and the plant receiving it (`plant.actuation_delay`).
    pub actuation_delay: usize,
}

impl<R: RobotModel<N>, const N: usize> BuiltRun<R, N> {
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
        let o = simulate(&mut plant, &mut self.online, &self.timing, &self.guard, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, &mut sink);
        SimResult { recording: sink.recording, stop: o.stop, detection: o.detection, joint_limits: o.joint_limits }
    }

    /// The run from x0 with its samples handed to `recorder` (see [`crate::sim::advance`]).
    pub fn simulate_into<S: Recorder<N>>(&mut self, recorder: &mut S) -> Outcome<N> {
        let mut plant = ActuationDelay::new(&mut self.plant, self.actuation_delay);
        simulate(&mut plant, &mut self.online, &self.timing, &self.guard, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, recorder)
    }

    /// The run's metrics without its recording (all a sweep keeps); equal to
    /// `metrics::compute` of [`BuiltRun::simulate`]. `scenario` is the one built from.
    pub fn simulate_metrics(&mut self, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let mut acc = MetricsAccumulator::new(&scenario.windows, self.online.observers().len(), self.timing.intervals() + 1, self.online.nominal().joint_limits());
        let outcome = self.simulate_into(&mut acc);
        acc.finish(run, scenario, &outcome)
    }
}

