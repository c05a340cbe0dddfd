//! What a run that keeps no recording hands back, accumulated sample by sample: the metrics of
//! metrics.json (a sweep's rows), a detection campaign's row. Sweeps and campaigns run on the
//! same machinery (shared prefixes, lockstep groups); only the summary differs.

use crate::metrics::{GridDetector, GridStatistic, MetricsAccumulator, RunMetrics, ThresholdGridRecorder, ThresholdOutcome};
use crate::online::FaultTolerantController;
use crate::robot::RobotModel;
use crate::scenario::{RunSpec, Scenario};
use crate::sim::{Outcome, Recorder};

/// A kind of run summary: the recorder that accumulates it in the stream (it must not allocate
/// per sample) and what it gives once the run ended, whatever the joint count.
pub trait Summary: Sync + 'static {
    /// The recorder of a run of N joints.
    type Recorder<const N: usize>: Recorder<N> + Clone + Send;
    /// What a finished run gives.
    type Output: Send;
    /// The recorder before sample 0 of a run of `scenario`, `samples` samples at most, driven
    /// by `online`.
    fn start<R: RobotModel<N>, const N: usize>(&self, scenario: &Scenario, online: &FaultTolerantController<R, N>, samples: usize) -> Self::Recorder<N>;
    /// The run's summary once it ended with `outcome`.
    fn finish<const N: usize>(&self, recorder: Self::Recorder<N>, spec: &RunSpec, scenario: &Scenario, outcome: &Outcome<N>) -> Self::Output;
}

/// The metrics of metrics.json, equal to `metrics::compute` of the run's full recording.
pub struct Metrics;

impl Summary for Metrics {
    type Recorder<const N: usize> = MetricsAccumulator<N>;
    type Output = RunMetrics;

    fn start<R: RobotModel<N>, const N: usize>(&self, scenario: &Scenario, online: &FaultTolerantController<R, N>, samples: usize) -> MetricsAccumulator<N> {
        MetricsAccumulator::new(&scenario.windows, online.observers().len(), samples, online.nominal().joint_limits())
    }

    fn finish<const N: usize>(&self, recorder: MetricsAccumulator<N>, spec: &RunSpec, scenario: &Scenario, outcome: &Outcome<N>) -> RunMetrics {
        recorder.finish(spec, scenario, outcome)
    }
}

/// The metrics and, per detector, the outcome at every threshold of its grid: what a detection
/// campaign keeps of a run.
pub struct MetricsWithThresholdGrid {
    /// The detectors, in order.
    pub detectors: Vec<GridSpec>,
    /// Alarms raised before this time are not scored (the campaign's `warmup`), s.
    pub scored_from: f64,
}

/// One detector of a [`MetricsWithThresholdGrid`].
#[derive(Clone, Debug, PartialEq)]
pub struct GridSpec {
    /// The observer's name (driver or monitor of the run); a name the run does not have gets
    /// no outcomes.
    pub observer: String,
    /// Ascending thresholds in the statistic's unit.
    pub thresholds: Vec<f64>,
    /// What is tested: the residual, the residual over the run's bound of a healthy one
    /// (`[uncertainty]`), or the loss statistic.
    pub statistic: GridStatistic,
}

/// What [`MetricsWithThresholdGrid`] gives of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct GridRun {
    /// The run's entry of metrics.json.
    pub metrics: RunMetrics,
    /// Per detector (in the summary's order) and threshold.
    pub outcomes: Vec<Vec<ThresholdOutcome>>,
}

impl Summary for MetricsWithThresholdGrid {
    type Recorder<const N: usize> = (MetricsAccumulator<N>, ThresholdGridRecorder<N>);
    type Output = GridRun;

    fn start<R: RobotModel<N>, const N: usize>(&self, scenario: &Scenario, online: &FaultTolerantController<R, N>, samples: usize) -> Self::Recorder<N> {
        let slots = online.observers();
        let detectors = self
            .detectors
            .iter()
            .map(|g| match slots.iter().position(|s| s.name() == g.observer) {
                Some(slot) => GridDetector { slot, thresholds: g.thresholds.clone(), statistic: g.statistic },
                None => GridDetector { slot: usize::MAX, thresholds: Vec::new(), statistic: GridStatistic::Residual },
            })
            .collect();
        // Actuator and sensor faults alike: an alarm after either is not a false one.
        let mut onsets = [None; N];
        let actuator = scenario.faults.iter().map(|f| (f.joint, f.profile.onset));
        for (joint, onset) in actuator.chain(scenario.sensor_faults.iter().map(|f| (f.joint, f.onset))) {
            if let Some(slot) = joint.checked_sub(1).and_then(|j| onsets.get_mut(j)) {
                *slot = Some(slot.map_or(onset, |v: f64| v.min(onset)));
            }
        }
        (Metrics.start(scenario, online, samples), ThresholdGridRecorder::new(detectors, scenario.detection.dwell, onsets, self.scored_from))
    }

    fn finish<const N: usize>(&self, recorder: Self::Recorder<N>, spec: &RunSpec, scenario: &Scenario, outcome: &Outcome<N>) -> GridRun {
        let (metrics, grid) = recorder;
        GridRun { metrics: metrics.finish(spec, scenario, outcome), outcomes: grid.outcomes().to_vec() }
    }
}
