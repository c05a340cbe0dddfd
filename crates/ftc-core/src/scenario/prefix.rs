//! Runs that act alike for a while share it: a sweep over fault parameters repeats the same
//! fault-free start in every case (`fault-1000`: the first 10 s of 40), so that start is run
//! once and every case continues from a copy of it. The copy is exact, so the metrics are
//! bit-identical to a run from t = 0 (tests/metrics_stream.rs).

use super::*;
use crate::metrics::{MetricsAccumulator, RunMetrics};
use crate::online::FaultTolerantController;
use crate::robot::RobotModel;
use crate::plant::Plant;
use crate::sim::{advance, advance_lanes, Checkpoint, Outcome, Run, StopReason};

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
}

impl Timing {
    /// Samples that can be shared by runs alike before `t`: every plant stage time of each
    /// (up to t_k + h) lies a whole sample before t, a margin over the rounding of t_k + j dt/2.
    pub fn samples_before(&self, t: f64) -> usize {
        let whole = (t / self.sample_period).floor();
        if whole.is_finite() { (whole as usize).saturating_sub(1).min(self.intervals()) } else { self.intervals() }
    }
}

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

    pub fn samples(&self) -> usize {
        self.at.next_sample()
    }
}

impl<R: RobotModel<N> + Clone, const N: usize> PreparedRun<R, N> {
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
    /// the same samples so far: see [`Scenario::shared_until`] and [`Timing::samples_before`]).
    pub fn metrics_from(self, prefix: Prefix<R, N>, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let mut c = self.continued(prefix);
        c.advance(usize::MAX);
        c.finish(run, scenario)
    }

    /// Before sample 0, metrics for `scenario`'s windows (the plant as ftc's own: no delay).
    fn started(mut self, scenario: &Scenario) -> Continuing<R, N> {
        let metrics = MetricsAccumulator::new(&scenario.windows, self.online.observers().len(), self.timing.intervals() + 1, self.online.nominal().joint_limits());
        self.plant.reset();
        let at = Checkpoint::start(&mut self.online, self.x0, self.noise.as_ref(), &self.sensor_faults, self.fault_times);
        Continuing { run: self, at, metrics, stop: None }
    }

    /// Where `prefix` left off, alarms from here on scored against this run's onsets.
    fn continued(mut self, prefix: Prefix<R, N>) -> Continuing<R, N> {
        let Prefix { online, mut at, metrics } = prefix;
        self.online = online;
        at.rescore(self.fault_times);
        Continuing { run: self, at, metrics, stop: None }
    }
}

/// A run's blocks ready to continue, from a prefix or from its start.
struct Continuing<R, const N: usize> {
    run: PreparedRun<R, N>,
    at: Checkpoint<N>,
    metrics: MetricsAccumulator<N>,
    stop: Option<StopReason>,
}

impl<R: RobotModel<N>, const N: usize> Continuing<R, N> {
    /// Alone, up to (not including) sample `until` or the end.
    fn advance(&mut self, until: usize) {
        let p = &mut self.run;
        self.stop = advance(&mut p.plant, &mut p.online, &p.timing, &p.limits, p.noise.as_ref(), &mut self.at, until, &mut self.metrics);
    }

    fn finish(self, run: &RunSpec, scenario: &Scenario) -> RunMetrics {
        let outcome: Outcome<N> = self.at.outcome(&self.run.online, self.stop);
        self.metrics.finish(run, scenario, &outcome)
    }
}

impl<R: RobotModel<N> + Clone, const N: usize> PreparedRun<R, N> {
    /// The metrics of several runs, each continued from its prefix if given (as
    /// [`PreparedRun::metrics_from`]) or run from its start (as [`PreparedRun::simulate_metrics`]),
    /// in lockstep groups of [`crate::lanes::LANES`] so that their plants integrate together.
    /// Each run's metrics are bit for bit those it has alone; a run with an actuation delay
    /// runs alone.
    #[allow(clippy::type_complexity)]
    pub fn metrics_lanes(jobs: Vec<(PreparedRun<R, N>, Option<Prefix<R, N>>, &RunSpec, &Scenario)>) -> Vec<RunMetrics> {
        let mut out: Vec<Option<RunMetrics>> = (0..jobs.len()).map(|_| None).collect();
        let mut together: Vec<(usize, Continuing<R, N>)> = Vec::new();
        let labels: Vec<(&RunSpec, &Scenario)> = jobs.iter().map(|j| (j.2, j.3)).collect();
        for (i, (mut p, prefix, run, scenario)) in jobs.into_iter().enumerate() {
            match prefix {
                Some(start) if p.actuation_delay > 0 => out[i] = Some(p.metrics_from(start, run, scenario)),
                None if p.actuation_delay > 0 => out[i] = Some(p.simulate_metrics(run, scenario)),
                Some(start) => together.push((i, p.continued(start))),
                None => together.push((i, p.started(scenario))),
            }
        }
        for group in together.chunks_mut(crate::lanes::LANES) {
            let (timing, limits) = (group[0].1.run.timing, group[0].1.run.limits);
            if group.iter().all(|(_, c)| c.run.timing == timing && c.run.limits == limits) {
                let mut runs: Vec<Run<'_, _, R, _, N>> = group
                    .iter_mut()
                    .map(|(_, c)| Run { plant: &mut c.run.plant, online: &mut c.run.online, noise: c.run.noise.as_ref(), at: &mut c.at, recorder: &mut c.metrics, stop: None })
                    .collect();
                advance_lanes(&mut runs, &timing, &limits, usize::MAX);
                let stops: Vec<_> = runs.into_iter().map(|r| r.stop).collect();
                for ((_, c), stop) in group.iter_mut().zip(stops) {
                    c.stop = stop;
                }
            } else {
                for (_, c) in group.iter_mut() {
                    c.advance(usize::MAX);
                }
            }
        }
        for (i, c) in together {
            out[i] = Some(c.finish(labels[i].0, labels[i].1));
        }
        out.into_iter().flatten().collect()
    }
}
