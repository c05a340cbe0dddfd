//! Several runs advanced sample by sample together (lockstep), so that plants of one model
//! type integrate in SIMD lanes: a sweep's cases. Each run's metrics are bit for bit those it
//! has alone.

use super::prefix::Continuing;
use super::summary::{Metrics, Summary};
use super::{BuiltRun, Prefix};
use crate::metrics::RunMetrics;
use crate::robot::RobotModel;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{advance_lockstep, LockstepRun};

impl<R: RobotModel<N> + Clone, const N: usize> BuiltRun<R, N> {
    /// The metrics of several runs, each continued from its prefix if given (as
    /// [`BuiltRun::metrics_from`]) or run from its start (as [`BuiltRun::simulate_metrics`]),
    /// in lockstep groups of [`crate::lanes::LANES`] so that their plants integrate together.
    /// Each run's metrics are bit for bit those it has alone.
    #[allow(clippy::type_complexity)]
    pub fn metrics_lockstep(jobs: Vec<(BuiltRun<R, N>, Option<Prefix<R, N>>, &RunSpec, &Scenario)>) -> Vec<RunMetrics> {
        Self::summaries_lockstep(&Metrics, jobs)
    }

    /// [`BuiltRun::metrics_lockstep`] for any summary.
    #[allow(clippy::type_complexity)]
    pub fn summaries_lockstep<Su: Summary>(summary: &Su, jobs: Vec<(BuiltRun<R, N>, Option<Prefix<R, N, Su::Recorder<N>>>, &RunSpec, &Scenario)>) -> Vec<Su::Output> {
        let mut out: Vec<Option<Su::Output>> = (0..jobs.len()).map(|_| None).collect();
        let mut together: Vec<(usize, Continuing<R, N, Su::Recorder<N>>)> = Vec::new();
        let labels: Vec<(&RunSpec, &Scenario)> = jobs.iter().map(|j| (j.2, j.3)).collect();
        for (i, (p, prefix, _, scenario)) in jobs.into_iter().enumerate() {
            match prefix {
                Some(start) => together.push((i, p.continued(start))),
                None => together.push((i, p.started(summary, scenario))),
            }
        }
        for group in together.chunks_mut(crate::lanes::LANES) {
            let (timing, guard) = (group[0].1.run.timing, group[0].1.run.guard);
            if group.iter().all(|(_, c)| c.run.timing == timing && c.run.guard == guard) {
                let mut runs: Vec<LockstepRun<'_, _, R, _, N>> = group
                    .iter_mut()
                    .map(|(_, c)| LockstepRun { plant: &mut c.run.plant, online: &mut c.run.online, noise: c.run.noise.as_ref(), at: &mut c.at, recorder: &mut c.recorder, stop: None })
                    .collect();
                advance_lockstep(&mut runs, &timing, &guard, usize::MAX);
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
            out[i] = Some(c.finish(summary, labels[i].0, labels[i].1));
        }
        out.into_iter().flatten().collect()
    }
}
