//! A detector scored at every threshold of a grid at once, in the stream: what a detection
//! campaign keeps of each run so that any threshold can be evaluated afterwards without
//! running again.
//!
//! For one residual and ascending thresholds theta_1 < ... < theta_K, the thresholds exceeded
//! at a sample are a prefix {1..m}, the time each has been exceeded since is non-decreasing
//! in k, and so the thresholds whose dwell has passed are a prefix too. Each sample then takes
//! two binary searches per joint (m, then the alarmed prefix), whatever K, and gives exactly
//! the raises a [`FaultDetector`](crate::observer::FaultDetector) at each threshold would
//! (tests/threshold_grid.rs).

use serde::{Deserialize, Serialize};

use crate::sim::{Recorder, Sample};

/// Thresholds of one detector: an observer slot's residual in its own unit.
#[derive(Clone, Debug, PartialEq)]
pub struct GridDetector {
    /// The observer slot whose `residual` is tested (slot order: driver first).
    pub slot: usize,
    /// Ascending, positive thresholds, in the residual's unit.
    pub thresholds: Vec<f64>,
    /// What is tested against the thresholds.
    pub statistic: GridStatistic,
}

/// What a grid detector tests.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GridStatistic {
    /// The slot's `residual` (|r|).
    #[default]
    Residual,
    /// Each threshold plus the slot's `residual_bound` at the sample (the adaptive
    /// threshold): what is tested is then `|r| - bound`.
    ResidualOverBound,
    /// The slot's `loss_statistic` (|t| of the loss fit), dimensionless.
    Loss,
}

/// What one detector did at one threshold in one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ThresholdOutcome {
    /// Alarms raised before the run's first onset (every alarm, in a run without fault),
    /// summed over the joints.
    pub false_alarms: u32,
    /// First alarm raised on a faulty joint at or after that joint's onset, s.
    pub detection: Option<f64>,
    /// The joint (1-based) of the first alarm at or after the run's first onset; at one
    /// sample the lowest joint.
    pub first_joint: Option<usize>,
    /// The time of that alarm, s.
    pub first_time: Option<f64>,
}

/// The stream recorder: per detector, joint and threshold, the dwell state and the outcome.
#[derive(Clone, Debug)]
pub struct ThresholdGridRecorder<const N: usize> {
    detectors: Vec<GridDetector>,
    dwell: f64,
    onsets: [Option<f64>; N],
    first_onset: f64,
    /// Alarms raised before this time are not scored (a campaign's `warmup`), s.
    scored_from: f64,
    /// Per detector and joint: thresholds exceeded (m) and alarmed (a) after the last sample.
    exceeded: Vec<[usize; N]>,
    alarmed: Vec<[usize; N]>,
    /// Per detector, joint and threshold: since when it has been exceeded (valid for k < m).
    since: Vec<f64>,
    /// Per detector and threshold.
    outcomes: Vec<Vec<ThresholdOutcome>>,
}

impl<const N: usize> ThresholdGridRecorder<N> {
    /// Nothing recorded; alarms scored against the true onsets per joint (None: never faulty)
    /// with the detector's dwell, s. An alarm raised before `scored_from` (s) is not scored,
    /// however long it lasts: the start-up transient's.
    pub fn new(detectors: Vec<GridDetector>, dwell: f64, onsets: [Option<f64>; N], scored_from: f64) -> Self {
        let since_len: usize = detectors.iter().map(|d| d.thresholds.len() * N).sum();
        let outcomes = detectors.iter().map(|d| vec![ThresholdOutcome::default(); d.thresholds.len()]).collect();
        let first_onset = onsets.iter().flatten().copied().fold(f64::INFINITY, f64::min);
        Self { exceeded: vec![[0; N]; detectors.len()], alarmed: vec![[0; N]; detectors.len()], since: vec![0.0; since_len], detectors, dwell, onsets, first_onset, scored_from, outcomes }
    }

    /// Per detector (in the order given) and threshold, what it did so far.
    pub fn outcomes(&self) -> &[Vec<ThresholdOutcome>] {
        &self.outcomes
    }

    /// Feeds detector `d`'s residual at sample time t.
    pub fn update(&mut self, d: usize, t: f64, residual: &[f64; N]) {
        let offset: usize = self.detectors[..d].iter().map(|g| g.thresholds.len() * N).sum();
        let thresholds = &self.detectors[d].thresholds;
        let k_len = thresholds.len();
        for (j, r) in residual.iter().enumerate() {
            let size = r.abs();
            // NaN exceeds nothing, as in FaultDetector (`|x| > threshold` is false).
            let m = thresholds.partition_point(|&theta| size > theta);
            let since = &mut self.since[offset + j * k_len..offset + (j + 1) * k_len];
            let m_prev = self.exceeded[d][j];
            for s in since.iter_mut().take(m).skip(m_prev) {
                *s = t;
            }
            let kept = self.alarmed[d][j].min(m);
            // The same comparison as FaultDetector's, so that both raise at the same sample.
            let a = since[..m].partition_point(|&s| t - s >= self.dwell - 1e-12);
            // An alarm raised in the warm-up is not scored (its state is kept all the same).
            let scored = if t < self.scored_from { kept..kept } else { kept..a };
            for k in scored {
                let o = &mut self.outcomes[d][k];
                if t < self.first_onset {
                    o.false_alarms += 1;
                    continue;
                }
                if o.first_joint.is_none() {
                    o.first_joint = Some(j + 1);
                    o.first_time = Some(t);
                }
                if o.detection.is_none() && self.onsets[j].is_some_and(|tf| t >= tf) {
                    o.detection = Some(t);
                }
            }
            self.exceeded[d][j] = m;
            self.alarmed[d][j] = a.max(kept);
        }
    }
}

impl<const N: usize> ThresholdGridRecorder<N> {
    /// Feeds detector `d`'s residual and the bound of a healthy one at sample time t: every
    /// threshold raised by the bound, as `FaultDetector::update_with_margin` raises it.
    pub fn update_with_bound(&mut self, d: usize, t: f64, residual: &[f64; N], bound: &[f64; N]) {
        // |r| > theta + b  <=>  max(|r| - b, 0) > theta for theta > 0 (the excess, not its
        // absolute value: under the bound nothing is exceeded); NaN gives 0, which exceeds
        // nothing, as a NaN residual does.
        let excess: [f64; N] = std::array::from_fn(|j| (residual[j].abs() - bound[j]).max(0.0));
        self.update(d, t, &excess);
    }
}

impl<const N: usize> Recorder<N> for ThresholdGridRecorder<N> {
    fn record(&mut self, s: &Sample<'_, N>) {
        for d in 0..self.detectors.len() {
            let Some(slot) = s.observers.get(self.detectors[d].slot) else { continue };
            let diagnosis = slot.diagnosis();
            match self.detectors[d].statistic {
                GridStatistic::Residual => self.update(d, s.t, &diagnosis.residual.into()),
                GridStatistic::ResidualOverBound => self.update_with_bound(d, s.t, &diagnosis.residual.into(), &diagnosis.residual_bound.into()),
                GridStatistic::Loss => self.update(d, s.t, &diagnosis.loss_statistic.into()),
            }
        }
    }
}
