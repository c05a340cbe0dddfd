//! Runs: the blocks of one run built from a scenario ([`BuiltRun`]), the start that runs alike
//! share ([`Prefix`]), several runs in lockstep, the robot a scenario names, and the one value
//! over every arm type a run can have ([`AnyRun`]). This is where a scenario (data) meets the
//! simulator.

mod any_run;
mod build;
mod lockstep;
mod prefix;
mod robot;
mod summary;

pub use any_run::{AnyRun, Built, ControllerFactory, RecordedRun, SharedPrefix};
pub use build::online_block;
pub use prefix::Prefix;
pub use robot::{lock, resolve_robot, RobotError, RobotSource};
pub use summary::{GridRun, GridSpec, Metrics, MetricsWithThresholdGrid, Summary};

use crate::fault::SensorFaults;
use crate::metrics::RunMetrics;
use crate::online::FaultTolerantController;
use crate::plant::{FaultyPlant, Plant};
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
        let mut sink = RecordingSink::new(self.online.observers(), self.online.accommodation().is_some(), self.online.time_scaling().is_some(), self.timing.intervals() + 1);
        let outcome = self.simulate_into(&mut sink);
        SimResult { recording: sink.recording, stop: outcome.stop, detection: outcome.detection, joint_limits: outcome.joint_limits }
    }

    /// The same run with another plant in place of ftc's (an independent simulator carrying
    /// the scenario's faults and mismatch itself), made from ftc's plant for what it may borrow
    /// (the faults' time inputs, the kinematics); the actuation delay is still applied here.
    pub fn simulate_on<'a, P: Plant<N>>(&'a mut self, make: impl FnOnce(&'a FaultyPlant<R, N>) -> P) -> SimResult<N> {
        let mut sink = RecordingSink::new(self.online.observers(), self.online.accommodation().is_some(), self.online.time_scaling().is_some(), self.timing.intervals() + 1);
        let o = self.simulate_on_into(make, &mut sink);
        SimResult { recording: sink.recording, stop: o.stop, detection: o.detection, joint_limits: o.joint_limits }
    }

    /// [`BuiltRun::simulate_on`] keeping only `summary` (a campaign's run on MuJoCo).
    pub fn simulate_summary_on<'a, Su: Summary, P: Plant<N>>(&'a mut self, summary: &Su, run: &RunSpec, scenario: &Scenario, make: impl FnOnce(&'a FaultyPlant<R, N>) -> P) -> Su::Output {
        let mut recorder = summary.start(scenario, &self.online, self.timing.intervals() + 1);
        let outcome = self.simulate_on_into(make, &mut recorder);
        summary.finish(recorder, run, scenario, &outcome)
    }

    fn simulate_on_into<'a, P: Plant<N>, S: Recorder<N>>(&'a mut self, make: impl FnOnce(&'a FaultyPlant<R, N>) -> P, recorder: &mut S) -> Outcome<N> {
        let mut plant = make(&self.plant);
        simulate(&mut plant, &mut self.online, &self.timing, &self.guard, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, self.actuation_delay, recorder)
    }

    /// The run from x0 with its samples handed to `recorder` (see [`crate::sim::advance`]).
    pub fn simulate_into<S: Recorder<N>>(&mut self, recorder: &mut S) -> Outcome<N> {
        simulate(&mut self.plant, &mut self.online, &self.timing, &self.guard, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, self.actuation_delay, recorder)
    }

    /// The run's metrics without its recording (all a sweep keeps); equal to
    /// `metrics::compute` of [`BuiltRun::simulate`]. `scenario` is the one built from.
    pub fn simulate_metrics(&mut self, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        self.simulate_summary(&Metrics, run, scenario)
    }

    /// The run's `summary` without its recording (see [`Summary`]).
    pub fn simulate_summary<Su: Summary>(&mut self, summary: &Su, run: &RunSpec, scenario: &Scenario) -> Su::Output {
        let mut recorder = summary.start(scenario, &self.online, self.timing.intervals() + 1);
        let outcome = self.simulate_into(&mut recorder);
        summary.finish(recorder, run, scenario, &outcome)
    }
}

