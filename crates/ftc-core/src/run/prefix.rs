//! Runs that act alike for a while share it: a sweep over fault parameters repeats the same
//! fault-free start in every case (`fault-1000`: the first 10 s of 40), so that start is run
//! once and every case continues from a copy of it. The copy is exact, so the metrics are
//! bit-identical to a run from t = 0 (tests/metrics_stream.rs).

use super::summary::{Metrics, Summary};
use super::BuiltRun;
use crate::metrics::{MetricsAccumulator, RunMetrics};
use crate::online::FaultTolerantController;
use crate::plant::Plant;
use crate::robot::RobotModel;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{advance, Checkpoint, Outcome, Recorder, StopReason};

/// The first samples of a run, as a summary so far (`S`, the recorder of a [`Summary`]: the
/// metrics by default) and the state to continue from.
pub struct Prefix<R, const N: usize, S = MetricsAccumulator<N>> {
    online: FaultTolerantController<R, N>,
    at: Checkpoint<N>,
    recorder: S,
}

impl<R: RobotModel<N> + Clone, const N: usize, S: Clone> Prefix<R, N, S> {
    /// A copy to continue one run from; None if a block cannot be copied.
    pub fn fork(&self) -> Option<Self> {
        Some(Self { online: self.online.fork()?, at: self.at.clone(), recorder: self.recorder.clone() })
    }

    /// Samples run so far: the next sample's index.
    pub fn samples(&self) -> usize {
        self.at.next_sample()
    }
}

impl<R: RobotModel<N> + Clone, const N: usize> BuiltRun<R, N> {
    /// Runs the first `samples` samples into metrics for `scenario`'s windows; None if the run
    /// stops within them (then there is nothing to continue). The commands still on their way
    /// to the plant (an actuation delay) are part of the prefix.
    pub fn into_prefix(self, scenario: &Scenario, samples: usize) -> Option<Prefix<R, N>> {
        self.into_summary_prefix(&Metrics, scenario, samples)
    }

    /// [`BuiltRun::into_prefix`] for any summary.
    pub fn into_summary_prefix<Su: Summary>(self, summary: &Su, scenario: &Scenario, samples: usize) -> Option<Prefix<R, N, Su::Recorder<N>>> {
        let mut c = self.started(summary, scenario);
        c.advance(samples);
        c.stop.is_none().then_some(Prefix { online: c.run.online, at: c.at, recorder: c.recorder })
    }

    /// This run's metrics, continued from `prefix` (a fork of a prefix of a run that computes
    /// the same samples so far: see [`Scenario::shared_until`] and
    /// [`Timing::samples_before`](crate::state::Timing::samples_before)).
    pub fn metrics_from(self, prefix: Prefix<R, N>, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        self.summary_from(&Metrics, prefix, run, scenario)
    }

    /// [`BuiltRun::metrics_from`] for any summary.
    pub fn summary_from<Su: Summary>(self, summary: &Su, prefix: Prefix<R, N, Su::Recorder<N>>, run: &RunSpec, scenario: &Scenario) -> Su::Output {
        let mut c = self.continued(prefix);
        c.advance(usize::MAX);
        c.finish(summary, run, scenario)
    }

    /// Before sample 0, the summary's recorder for `scenario`.
    pub(super) fn started<Su: Summary>(mut self, summary: &Su, scenario: &Scenario) -> Continuing<R, N, Su::Recorder<N>> {
        let recorder = summary.start(scenario, &self.online, self.timing.intervals() + 1);
        self.plant.reset();
        let at = Checkpoint::start(&mut self.online, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times, self.actuation_delay);
        Continuing { run: self, at, recorder, stop: None }
    }

    /// Where `prefix` left off, alarms from here on scored against this run's onsets.
    pub(super) fn continued<S>(mut self, prefix: Prefix<R, N, S>) -> Continuing<R, N, S> {
        let Prefix { online, mut at, recorder } = prefix;
        self.online = online;
        at.rescore(self.fault_times);
        Continuing { run: self, at, recorder, stop: None }
    }
}

/// A run's blocks ready to continue, from a prefix or from its start.
pub(super) struct Continuing<R, const N: usize, S> {
    pub(super) run: BuiltRun<R, N>,
    pub(super) at: Checkpoint<N>,
    pub(super) recorder: S,
    pub(super) stop: Option<StopReason>,
}

impl<R: RobotModel<N>, const N: usize, S: Recorder<N>> Continuing<R, N, S> {
    /// Alone, up to (not including) sample `until` or the end.
    pub(super) fn advance(&mut self, until: usize) {
        let p = &mut self.run;
        self.stop = advance(&mut p.plant, &mut p.online, &p.timing, &p.guard, p.noise.as_ref(), &mut self.at, until, &mut self.recorder);
    }

    pub(super) fn finish<Su: Summary<Recorder<N> = S>>(self, summary: &Su, run: &RunSpec, scenario: &Scenario) -> Su::Output {
        let outcome: Outcome<N> = self.at.outcome(&self.run.online, self.stop);
        summary.finish(self.recorder, run, scenario, &outcome)
    }
}
