//! Fault detection of Remark 3: joint i is flagged when |Omega_hat_i| stays above its
//! threshold for a dwell time.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// The quantity the online detector thresholds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DetectionDomain {
    /// |Omega_hat_i|, rad/s^2 (Remark 3).
    #[default]
    Acceleration,
    /// |(M(q) Omega_hat)_i|, N m; the momentum observer's residual r itself. A torque fault on
    /// one joint is M^-1 of it in Omega, spread to every joint M couples (most on light wrist
    /// joints); the momentum observer's r stays on its joint.
    Torque,
}

impl DetectionDomain {
    /// The default, the paper's.
    pub fn is_acceleration(&self) -> bool {
        *self == DetectionDomain::Acceleration
    }
}

/// Per joint: the first alarm at or after the true fault time, and alarms raised before it.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectionSummary<const N: usize> {
    /// Sample time of the first alarm raised at or after the true fault time, s; None: none.
    pub detection_time: [Option<f64>; N],
    /// Alarms raised before the true fault time, or at all on a joint that never faults.
    pub false_alarms: [u32; N],
}

/// Online threshold-and-dwell detector. It allocates nothing per sample and knows nothing of
/// the true faults: scoring its alarms against them is [`DetectionScore`]'s job.
#[derive(Clone, Debug)]
pub struct FaultDetector<const N: usize> {
    threshold: SVector<f64, N>,
    dwell: f64,
    above_since: [Option<f64>; N],
    alarm: [bool; N],
    raised: [bool; N],
}

impl<const N: usize> FaultDetector<N> {
    /// Per-joint thresholds on |Omega_hat|, rad/s^2, and the dwell, s.
    pub fn new(threshold: SVector<f64, N>, dwell: f64) -> Self {
        Self { threshold, dwell, above_since: [None; N], alarm: [false; N], raised: [false; N] }
    }

    /// No alarm, nothing above threshold.
    pub fn reset(&mut self) {
        self.above_since = [None; N];
        self.alarm = [false; N];
        self.raised = [false; N];
    }

    /// Feeds the estimate at sample time t; returns the alarm flags after this sample.
    pub fn update(&mut self, t: f64, estimate: &SVector<f64, N>) -> [bool; N] {
        self.update_with_margin(t, estimate, &SVector::zeros())
    }

    /// As [`Self::update`], each threshold raised by `margin` at this sample (the adaptive
    /// threshold: the bound of a healthy residual).
    pub fn update_with_margin(&mut self, t: f64, estimate: &SVector<f64, N>, margin: &SVector<f64, N>) -> [bool; N] {
        for i in 0..N {
            self.raised[i] = false;
            if estimate[i].abs() > self.threshold[i] + margin[i] {
                let since = *self.above_since[i].get_or_insert(t);
                if !self.alarm[i] && t - since >= self.dwell - 1e-12 {
                    self.alarm[i] = true;
                    self.raised[i] = true;
                }
            } else {
                self.above_since[i] = None;
                self.alarm[i] = false;
            }
        }
        self.alarm
    }

    /// The alarms after the last update; an alarm drops as soon as |Omega_hat| is back under
    /// its threshold.
    pub fn alarm(&self) -> &[bool; N] {
        &self.alarm
    }

    /// Joints whose alarm rose in the last update.
    pub fn raised(&self) -> &[bool; N] {
        &self.raised
    }
}

/// Scores a detector's raised alarms against the true fault times (a simulation knows them,
/// an online controller does not).
#[derive(Clone, Debug)]
pub struct DetectionScore<const N: usize> {
    /// True fault time per joint (None: the joint never faults, every alarm is false).
    fault_time: [Option<f64>; N],
    summary: DetectionSummary<N>,
}

impl<const N: usize> DetectionScore<N> {
    /// Nothing scored yet, against these true fault times (s; None: the joint never faults).
    pub fn new(fault_time: [Option<f64>; N]) -> Self {
        Self { fault_time, summary: DetectionSummary { detection_time: [None; N], false_alarms: [0; N] } }
    }

    /// Scores later alarms against these fault times (see `sim::Checkpoint::rescore`).
    pub fn set_fault_time(&mut self, fault_time: [Option<f64>; N]) {
        self.fault_time = fault_time;
    }

    /// The alarms raised at sample time t.
    pub fn record(&mut self, t: f64, raised: &[bool; N]) {
        for i in (0..N).filter(|&i| raised[i]) {
            match self.fault_time[i] {
                Some(tf) if t >= tf => {
                    if self.summary.detection_time[i].is_none() {
                        self.summary.detection_time[i] = Some(t);
                    }
                }
                _ => self.summary.false_alarms[i] += 1,
            }
        }
    }

    /// The score so far.
    pub fn summary(&self) -> &DetectionSummary<N> {
        &self.summary
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn dwell_filters_short_spikes_and_counts_false_alarms() {
        let mut d = FaultDetector::<1>::new(Vector1::new(2.0), 0.02);
        let mut score = DetectionScore::<1>::new([Some(10.0)]);
        let h = 1e-3;
        let mut t = 0.0;
        let mut step = |d: &mut FaultDetector<1>, v: f64, n: usize| {
            for _ in 0..n {
                d.update(t, &Vector1::new(v));
                score.record(t, d.raised());
                t += h;
            }
        };
        step(&mut d, 3.0, 10); // 10 ms spike: shorter than the dwell
        step(&mut d, 0.0, 100);
        step(&mut d, -3.0, 50); // 50 ms excursion before the fault: a false alarm
        step(&mut d, 0.0, 9840);
        step(&mut d, 5.0, 100); // the fault, from t = 10.0
        let s = score.summary();
        assert_eq!(s.false_alarms[0], 1);
        let td = s.detection_time[0].unwrap();
        assert!((td - 10.02).abs() < 1.5e-3, "detected at {td}");
    }

    /// The dwell is time, not a sample count: under an irregular clock (jitter, a missed
    /// sample) the alarm rises at the first sample at least `dwell` after the crossing.
    #[test]
    fn the_dwell_is_measured_on_irregular_sample_times() {
        let mut d = FaultDetector::<1>::new(Vector1::new(2.0), 0.02);
        let times = [1.0, 1.0011, 1.0019, 1.0095, 1.0150, 1.0198, 1.02005, 1.0212];
        let raised: Vec<bool> = times.iter().map(|&t| d.update(t, &Vector1::new(3.0))[0] && d.raised()[0]).collect();
        assert_eq!(raised, [false, false, false, false, false, false, true, false]);
        assert!(d.alarm()[0]);
    }
}
