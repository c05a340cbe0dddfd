//! A built run of whatever arm type the scenario names ([`AnyRun`]): the one value every front
//! (the CLI, sweeps, Python, the C ABI) holds and drives, each operation monomorphised once for
//! the run's model type and joint count.

use std::any::Any;
use std::sync::Mutex;

use super::summary::{Metrics, Summary};
use super::{BuiltRun, Prefix};
use crate::control::Controller;
use crate::metrics::{self, RunMetrics};
use crate::robot::{Arm, ArmFamily, ArmMap, ArmVisitor, ArmVisitorMut, ByArm, Models, Robot, Several};
use crate::scenario::{RunSpec, Scenario, ScenarioError};
use crate::sim::{Recording, SimResult};

/// The family of built runs: `ByArm<Built>` holds a [`BuiltRun`].
pub struct Built;

impl ArmFamily for Built {
    type Of<R: Arm<N>, const N: usize> = BuiltRun<R, N>;
}

/// A built run of any arm type.
pub type AnyRun = ByArm<Built>;

/// A simulated run whatever its joint count: every sample and the metrics of metrics.json.
pub struct RecordedRun {
    /// Every signal of every sample.
    pub recording: Recording,
    /// The run's entry of metrics.json.
    pub metrics: RunMetrics,
    /// Observer names in slot order (driver first).
    pub observers: Vec<String>,
    /// Wall-clock time the simulation took, s (for timing.json, never for metrics).
    pub simulation_seconds: f64,
}

impl RecordedRun {
    /// The metrics and recording of a run simulated in `simulation_seconds`, whichever plant
    /// it ran on.
    pub fn new<const N: usize>(spec: &RunSpec, scenario: &Scenario, result: SimResult<N>, simulation_seconds: f64) -> Self {
        let metrics = metrics::compute(spec, scenario, &result);
        let observers = result.detection.iter().map(|(n, _)| n.to_string()).collect();
        Self { recording: result.recording, metrics, observers, simulation_seconds }
    }
}

/// Makes a control law for whatever joint count the run was dispatched on (a law written in
/// Python, say).
pub trait ControllerFactory {
    /// The law for N joints.
    fn make<const N: usize>(&self) -> Box<dyn Controller<N>>;
}

struct BuildOn<'a> {
    scenario: &'a Scenario,
    spec: &'a RunSpec,
}

impl ArmMap<Models, Built> for BuildOn<'_> {
    type Error = ScenarioError;
    fn map<R: Arm<N>, const N: usize>(self, arm: R) -> Result<BuiltRun<R, N>, ScenarioError> {
        BuiltRun::new(self.scenario, self.spec, arm)
    }
}

struct Simulate<'a> {
    spec: &'a RunSpec,
    scenario: &'a Scenario,
}

impl ArmVisitor<Built> for Simulate<'_> {
    type Output = RecordedRun;
    fn visit<R: Arm<N>, const N: usize>(self, mut run: BuiltRun<R, N>) -> RecordedRun {
        let start = std::time::Instant::now();
        let result = run.simulate();
        let seconds = start.elapsed().as_secs_f64();
        RecordedRun::new(self.spec, self.scenario, result, seconds)
    }
}

struct Replace<'a, F>(&'a F);

impl<F: ControllerFactory> ArmVisitorMut<Built> for Replace<'_, F> {
    type Output = ();
    fn visit<R: Arm<N>, const N: usize>(self, run: &mut BuiltRun<R, N>) {
        run.online.set_controller(self.0.make::<N>());
    }
}

struct IntoPrefix<'a, Su> {
    summary: &'a Su,
    scenario: &'a Scenario,
    samples: usize,
}

impl<Su: Summary> ArmVisitor<Built> for IntoPrefix<'_, Su> {
    type Output = Option<SharedPrefix>;
    fn visit<R: Arm<N>, const N: usize>(self, run: BuiltRun<R, N>) -> Option<SharedPrefix> {
        run.into_summary_prefix(self.summary, self.scenario, self.samples).map(|p| SharedPrefix(Mutex::new(Box::new(p))))
    }
}

/// The runs of one arm type in lockstep, each continued from a copy of the shared prefix when
/// it is of that type.
struct Lockstep<'a, Su> {
    summary: &'a Su,
    labels: &'a [(&'a RunSpec, &'a Scenario)],
    prefix: Option<&'a SharedPrefix>,
}

impl<Su: Summary> ArmVisitor<Several<Built>> for Lockstep<'_, Su> {
    type Output = Vec<Su::Output>;
    fn visit<R: Arm<N>, const N: usize>(self, runs: Vec<BuiltRun<R, N>>) -> Vec<Su::Output> {
        let jobs = runs.into_iter().zip(self.labels).map(|(run, (spec, scenario))| (run, self.prefix.and_then(SharedPrefix::fork::<R, N, Su::Recorder<N>>), *spec, *scenario)).collect();
        BuiltRun::summaries_lockstep(self.summary, jobs)
    }
}

impl AnyRun {
    /// Builds `spec` of `scenario` on `robot` (see [`BuiltRun::new`]).
    pub fn build(scenario: &Scenario, spec: &RunSpec, robot: &Robot) -> Result<Self, ScenarioError> {
        let arm = robot.arm().map_err(|e| ScenarioError::Combination(e.to_string()))?;
        arm.map(BuildOn { scenario, spec })
    }

    /// Simulates the run with every sample recorded; `spec` and `scenario` are those it was
    /// built from.
    pub fn simulate(self, spec: &RunSpec, scenario: &Scenario) -> RecordedRun {
        self.visit(Simulate { spec, scenario })
    }

    /// Puts another control law in the loop (e.g. one written in Python); everything else
    /// (plant, observers, faults, recording) stays as built.
    pub fn replace_controller<F: ControllerFactory>(&mut self, make: &F) {
        self.visit_mut(Replace(make))
    }

    /// The first `samples` samples of this run, to continue other runs from (see
    /// [`BuiltRun::into_prefix`]); None if the run stops within them or cannot be continued.
    pub fn into_prefix(self, scenario: &Scenario, samples: usize) -> Option<SharedPrefix> {
        self.into_summary_prefix(&Metrics, scenario, samples)
    }

    /// [`AnyRun::into_prefix`] for any summary; continue from it with
    /// [`AnyRun::summaries_lockstep`] of the same summary.
    pub fn into_summary_prefix<Su: Summary>(self, summary: &Su, scenario: &Scenario, samples: usize) -> Option<SharedPrefix> {
        self.visit(IntoPrefix { summary, scenario, samples })
    }

    /// The metrics of several runs, one per run in their order, each bit for bit what it gives
    /// alone: consecutive runs of one arm type advance in lockstep so that their plants
    /// integrate together, each continued from `prefix` when it is of their type (a prefix must
    /// come from a run that computes the same samples so far: [`Scenario::shared_until`]).
    pub fn metrics_lockstep(runs: Vec<(&RunSpec, &Scenario, AnyRun)>, prefix: Option<&SharedPrefix>) -> Vec<RunMetrics> {
        Self::summaries_lockstep(&Metrics, runs, prefix)
    }

    /// [`AnyRun::metrics_lockstep`] for any summary (a prefix is used only if made for the
    /// same summary type).
    pub fn summaries_lockstep<Su: Summary>(summary: &Su, runs: Vec<(&RunSpec, &Scenario, AnyRun)>, prefix: Option<&SharedPrefix>) -> Vec<Su::Output> {
        let labels: Vec<(&RunSpec, &Scenario)> = runs.iter().map(|(spec, scenario, _)| (*spec, *scenario)).collect();
        let mut out = Vec::with_capacity(runs.len());
        let mut from = 0;
        for group in ByArm::group_consecutive(runs.into_iter().map(|(_, _, run)| run)) {
            let len = group_len(&group);
            out.extend(group.visit(Lockstep { summary, labels: &labels[from..from + len], prefix }));
            from += len;
        }
        out
    }
}

struct Len;

struct JointLimits;

impl crate::robot::ArmVisitorRef<Built> for JointLimits {
    type Output = Vec<Option<[f64; 2]>>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &BuiltRun<R, N>) -> Self::Output {
        run.online.nominal().joint_limits().to_vec()
    }
}

struct ResidualUnits;

impl crate::robot::ArmVisitorRef<Built> for ResidualUnits {
    type Output = Vec<(&'static str, &'static str)>;
    fn visit<R: Arm<N>, const N: usize>(self, run: &BuiltRun<R, N>) -> Self::Output {
        run.online.observers().iter().map(|s| (s.name(), s.observer.residual_unit())).collect()
    }
}

impl AnyRun {
    /// The model's joint ranges (qlim), None where it gives none.
    pub fn joint_limits(&self) -> Vec<Option<[f64; 2]>> {
        self.visit_ref(JointLimits)
    }

    /// Per observer slot (driver first): its name and its residual's unit.
    pub fn residual_units(&self) -> Vec<(&'static str, &'static str)> {
        self.visit_ref(ResidualUnits)
    }
}

impl crate::robot::ArmVisitorRef<Several<Built>> for Len {
    type Output = usize;
    fn visit<R: Arm<N>, const N: usize>(self, runs: &Vec<BuiltRun<R, N>>) -> usize {
        runs.len()
    }
}

fn group_len(group: &ByArm<Several<Built>>) -> usize {
    group.visit_ref(Len)
}

/// The start that several runs share, run once ([`Prefix`] of the run's arm type, behind a lock
/// taken once per run to copy it, never inside the loop).
pub struct SharedPrefix(Mutex<Box<dyn Any + Send>>);

impl SharedPrefix {
    /// A copy for a run of arm type `R`; None if the prefix is of another type or a block
    /// cannot be copied.
    fn fork<R: Arm<N>, const N: usize, S: Clone + 'static>(&self) -> Option<Prefix<R, N, S>> {
        self.0.lock().ok()?.downcast_ref::<Prefix<R, N, S>>()?.fork()
    }
}
