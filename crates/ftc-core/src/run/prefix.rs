//! Runs that act alike for a while share it: a sweep over fault parameters repeats the same
//! fault-free start in every case (`fault-1000`: the first 10 s of 40), so that start is run
//! once and every case continues from a copy of it. The copy is exact, so the metrics are
//! bit-identical to a run from t = 0 (tests/metrics_stream.rs).

use super::BuiltRun;
use crate::metrics::{MetricsAccumulator, RunMetrics};
use crate::online::FaultTolerantController;
use crate::plant::Plant;
use crate::robot::RobotModel;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{advance, Checkpoint, Outcome, StopReason};

/// The first samples of a run, as metrics so far and the state to continue from.
pub struct Prefix<R, const N: usize> {
    online: FaultTolerantController<R, N>,
    at: Checkpoint<N>,
    metrics: MetricsAccumulator<N>,
}

impl<R: RobotModel<N> + Clone, const N: usize> Prefix<R, N> {
    /// A copy to continue one run from; None if a block cannot be copied.
    pub fn fork(&self) -> Option<Self> {
        Some(Self { online: self.online.fork()?, at: self.at.clone(), metrics: self.metrics.clone() })
    }

    /// Samples run so far: the next sample's index.
    pub fn samples(&self) -> usize {
        self.at.next_sample()
    }
}

impl<R: RobotModel<N> + Clone, const N: usize> BuiltRun<R, N> {
    /// Runs the first `samples` samples into metrics for `scenario`'s windows; None if the run
    /// stops within them (then there is nothing to continue).
    /// None too for a run with an actuation delay: its queue of commands is not carried.
    pub fn into_prefix(self, scenario: &Scenario, samples: usize) -> Option<Prefix<R, N>> {
        if self.actuation_delay > 0 {
            return None;
        }
        let mut c = self.started(scenario);
        c.advance(samples);
        c.stop.is_none().then_some(Prefix { online: c.run.online, at: c.at, metrics: c.metrics })
    }

    /// This run's metrics, continued from `prefix` (a fork of a prefix of a run that computes
    /// the same samples so far: see [`Scenario::shared_until`] and
    /// [`Timing::samples_before`](crate::state::Timing::samples_before)).
    pub fn metrics_from(self, prefix: Prefix<R, N>, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let mut c = self.continued(prefix);
        c.advance(usize::MAX);
        c.finish(run, scenario)
    }

    /// Before sample 0, metrics for `scenario`'s windows (the plant as ftc's own: no delay).
    pub(super) fn started(mut self, scenario: &Scenario) -> Continuing<R, N> {
        let metrics = MetricsAccumulator::new(&scenario.windows, self.online.observers().len(), self.timing.intervals() + 1, self.online.nominal().joint_limits());
        self.plant.reset();
        let at = Checkpoint::start(&mut self.online, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times);
        Continuing { run: self, at, metrics, stop: None }
    }

    /// Where `prefix` left off, alarms from here on scored against this run's onsets.
    pub(super) fn continued(mut self, prefix: Prefix<R, N>) -> Continuing<R, N> {
        let Prefix { online, mut at, metrics } = prefix;
        self.online = online;
        at.rescore(self.fault_times);
        Continuing { run: self, at, metrics, stop: None }
    }
}

/// A run's blocks ready to continue, from a prefix or from its start.
pub(super) struct Continuing<R, const N: usize> {
    pub(super) run: BuiltRun<R, N>,
    pub(super) at: Checkpoint<N>,
    pub(super) metrics: MetricsAccumulator<N>,
    pub(super) stop: Option<StopReason>,
}

impl<R: RobotModel<N>, const N: usize> Continuing<R, N> {
    /// Alone, up to (not including) sample `until` or the end.
    pub(super) fn advance(&mut self, until: usize) {
        let p = &mut self.run;
        self.stop = advance(&mut p.plant, &mut p.online, &p.timing, &p.guard, p.noise.as_ref(), &mut self.at, until, &mut self.metrics);
    }

    pub(super) fn finish(self, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let outcome: Outcome<N> = self.at.outcome(&self.run.online, self.stop);
        self.metrics.finish(run, scenario, &outcome)
    }
}

