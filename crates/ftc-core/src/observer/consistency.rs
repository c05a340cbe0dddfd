//! Sensor-fault diagnosis (beyond the paper): the kinematic consistency of the measured
//! position with the integral of the measured velocity, per joint,
//!
//! `r_k = q_m(t_k) - q_m(t_k - W) - sum over the window of h (q'_m(t_j-1) + q'_m(t_j)) / 2`.
//!
//! The plant integrates q' to q, so whatever the torque does (any actuator fault, any
//! uncertainty) r stays at the trapezoid rule's error, about `W h^2 max|q'''| / 12`; a fault
//! of one sensor channel (position or velocity) breaks the identity and r jumps. The observers'
//! Omega_hat, driven by q' and the torque, reacts to actuator faults; r does not.

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// What an alarm is attributed to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AlarmKind {
    /// A fault of the plant: the lumped Omega moved while the measurements stayed consistent.
    Actuator,
    /// A fault of a position or velocity sensor.
    Sensor,
}

impl AlarmKind {
    /// `actuator` or `sensor`, as in outputs.
    pub fn name(self) -> &'static str {
        match self {
            AlarmKind::Actuator => "actuator",
            AlarmKind::Sensor => "sensor",
        }
    }

    /// CSV / C code: 0 none, 1 actuator, 2 sensor.
    pub fn code(kind: Option<AlarmKind>) -> f64 {
        match kind {
            None => 0.0,
            Some(AlarmKind::Actuator) => 1.0,
            Some(AlarmKind::Sensor) => 2.0,
        }
    }
}

/// The label of joint i given when its observer alarm first rose (`actuator_alarm`) and when
/// the consistency monitor first alarmed on each joint (`sensor_alarms`).
///
/// Rule: an observer alarm on i is `sensor` if any joint's sensor alarm came before it or at
/// most `grace` s after it (a corrupted measurement puts the nominal M(q_m), C and G off on
/// every coupled joint and makes the controller move the arm, which the observers read as a
/// lumped fault), otherwise `actuator`. A joint with a sensor alarm and no observer alarm is
/// `sensor`. So once a sensor has failed, later observer alarms are not trusted to be
/// actuator faults, and an actuator alarm stays `actuator` when a sensor fails later.
///
/// With the sensor accommodation on (`accommodated`), the observers run on the reconstructed
/// measurement once a sensor alarm has declared a channel bad, so an observer alarm is `sensor`
/// only within `grace` of a sensor alarm (either side): one raised later is `actuator`.
pub fn classify(i: usize, actuator_alarm: Option<f64>, sensor_alarms: &[Option<f64>], grace: f64, accommodated: bool) -> Option<AlarmKind> {
    let excused = |ta: f64, ts: f64| ts <= ta + grace && (!accommodated || ta <= ts + grace);
    match actuator_alarm {
        Some(ta) => Some(if sensor_alarms.iter().flatten().any(|&ts| excused(ta, ts)) { AlarmKind::Sensor } else { AlarmKind::Actuator }),
        None => sensor_alarms.get(i).copied().flatten().map(|_| AlarmKind::Sensor),
    }
}

/// Settings of the monitor (scenario `[detection] sensor_window`, `sensor_threshold`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsistencyParams<const N: usize> {
    /// W, s (a whole number of samples, at least one).
    pub window: f64,
    /// Alarm when |r_i| exceeds this, rad, per joint.
    pub threshold: SVector<f64, N>,
}

impl<const N: usize> ConsistencyParams<N> {
    /// Sample intervals in a window of `window` s at period h (at least one).
    pub fn intervals(window: f64, h: f64) -> usize {
        ((window / h).round() as usize).max(1)
    }

    /// Standard deviation of r under white measurement noise of these standard deviations
    /// (rad, rad/s) at period h, rad: the two position samples, and the window's trapezoid sum
    /// taken as `W h` times the velocity variance (a slight overestimate: exactly
    /// `h^2 (W/h - 1/2)`).
    pub fn noise_floor(window: f64, h: f64, position_std: f64, velocity_std: f64) -> f64 {
        (2.0 * position_std * position_std + window * h * velocity_std * velocity_std).sqrt()
    }
}

/// The residual per joint over a sliding window of measured samples, with a latched alarm.
/// Preallocated ring buffer; nothing allocates after `new`.
#[derive(Clone, Debug)]
pub struct SensorConsistencyMonitor<const N: usize> {
    h: f64,
    threshold: SVector<f64, N>,
    /// Window length W / h + 1 samples.
    q: Vec<SVector<f64, N>>,
    qd: Vec<SVector<f64, N>>,
    /// Trapezoid of the interval ending at each slot, `h (q'_m(t_j-1) + q'_m(t_j)) / 2`: formed
    /// once when its sample arrives, summed oldest first as the window slides.
    segment: Vec<SVector<f64, N>>,
    /// Next slot to write, and samples stored (at most the ring's length).
    head: usize,
    filled: usize,
    residual: SVector<f64, N>,
    alarm: [bool; N],
    alarm_time: [Option<f64>; N],
}

impl<const N: usize> SensorConsistencyMonitor<N> {
    /// An empty window for samples `sample_period` s apart.
    pub fn new(p: ConsistencyParams<N>, sample_period: f64) -> Self {
        let intervals = ConsistencyParams::<N>::intervals(p.window, sample_period);
        Self {
            h: sample_period,
            threshold: p.threshold,
            q: vec![SVector::zeros(); intervals + 1],
            qd: vec![SVector::zeros(); intervals + 1],
            segment: vec![SVector::zeros(); intervals + 1],
            head: 0,
            filled: 0,
            residual: SVector::zeros(),
            alarm: [false; N],
            alarm_time: [None; N],
        }
    }

    /// An empty window, no alarm.
    pub fn reset(&mut self) {
        self.head = 0;
        self.filled = 0;
        self.residual = SVector::zeros();
        self.alarm = [false; N];
        self.alarm_time = [None; N];
    }

    /// Feeds the measurement at sample time t (samples h apart); returns the residual. Until
    /// the window is full the residual covers the samples so far.
    pub fn update(&mut self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.update_over(t, self.h, q, qd)
    }

    /// As [`Self::update`], the sample `interval` s after the previous one (the online block's
    /// measured clock): its trapezoid spans that interval. The window keeps its number of
    /// samples, so missed samples stretch the time it covers.
    pub fn update_over(&mut self, t: f64, interval: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let len = self.q.len();
        if self.filled > 0 {
            self.segment[self.head] = (self.qd[(self.head + len - 1) % len] + qd) * (0.5 * interval);
        }
        self.q[self.head] = *q;
        self.qd[self.head] = *qd;
        self.head = (self.head + 1) % len;
        self.filled = (self.filled + 1).min(len);
        let oldest = (self.head + len - self.filled) % len;
        // The window's segments end at the slots after the oldest: one or two runs of the ring.
        let (start, count) = ((oldest + 1) % len, self.filled - 1);
        let (first, second) = if start + count <= len { (start..start + count, 0..0) } else { (start..len, 0..start + count - len) };
        let mut integral = SVector::<f64, N>::zeros();
        for s in &self.segment[first] {
            integral += s;
        }
        for s in &self.segment[second] {
            integral += s;
        }
        self.residual = q - self.q[oldest] - integral;
        for i in 0..N {
            let r = self.residual[i];
            if !self.alarm[i] && (r.abs() > self.threshold[i] || !r.is_finite()) {
                self.alarm[i] = true;
                self.alarm_time[i] = Some(t);
            }
        }
        self.residual
    }

    /// r at the last update, rad.
    pub fn residual(&self) -> &SVector<f64, N> {
        &self.residual
    }

    /// Latched: true from the first |r| > threshold until `reset`.
    pub fn alarm(&self) -> &[bool; N] {
        &self.alarm
    }

    /// Sample time of each joint's first alarm.
    pub fn alarm_time(&self) -> &[Option<f64>; N] {
        &self.alarm_time
    }

    /// The grace of [`classify`]: W, the time the residual needs to show a fault fully.
    pub fn window(&self) -> f64 {
        (self.q.len() - 1) as f64 * self.h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn classify_follows_the_rule() {
        let g = 0.1;
        assert_eq!(classify(0, None, &[None, None], g, false), None);
        assert_eq!(classify(0, Some(10.0), &[None, None], g, false), Some(AlarmKind::Actuator));
        assert_eq!(classify(0, None, &[Some(3.0), None], g, false), Some(AlarmKind::Sensor));
        assert_eq!(classify(0, Some(10.0), &[None, Some(10.05)], g, false), Some(AlarmKind::Sensor));
        assert_eq!(classify(0, Some(10.0), &[None, Some(10.2)], g, false), Some(AlarmKind::Actuator));
        assert_eq!(classify(0, Some(10.0), &[Some(20.0), None], g, false), Some(AlarmKind::Actuator), "the first cause stays");
        assert_eq!(classify(1, Some(10.0), &[Some(9.0), None], g, false), Some(AlarmKind::Sensor));
        assert_eq!(classify(1, Some(10.0), &[Some(9.0), None], g, true), Some(AlarmKind::Actuator), "accommodated: long after the sensor alarm");
        assert_eq!(classify(1, Some(10.0), &[Some(9.95), None], g, true), Some(AlarmKind::Sensor), "accommodated: within the grace before");
        assert_eq!(classify(0, Some(10.0), &[None, Some(10.05)], g, true), Some(AlarmKind::Sensor), "accommodated: within the grace after");
        assert_eq!(classify(0, None, &[Some(3.0), None], g, true), Some(AlarmKind::Sensor));
    }

    /// The running ring of trapezoids against the definition summed afresh each sample, bit
    /// for bit: while the window fills, across every wrap of the ring, after a reset.
    #[test]
    fn residual_is_the_window_sum_recomputed_each_sample() {
        let (h, window) = (1e-3, 0.007);
        let mut m = SensorConsistencyMonitor::<2>::new(ConsistencyParams { window, threshold: SVector::repeat(1.0) }, h);
        let samples: Vec<(SVector<f64, 2>, SVector<f64, 2>)> = (0..60)
            .map(|k| {
                let x = k as f64;
                (SVector::from([(0.3 * x).sin(), 1.0 + 0.01 * x * x]), SVector::from([(0.7 * x).cos(), 0.02 * x - (1.1 * x).sin()]))
            })
            .collect();
        let intervals = ConsistencyParams::<2>::intervals(window, h);
        for (pass, from) in [(0, 0), (1, 17)] {
            if pass == 1 {
                m.reset();
            }
            for k in from..samples.len() {
                let r = m.update(k as f64 * h, &samples[k].0, &samples[k].1);
                let oldest = k.saturating_sub(intervals).max(from);
                let mut integral = SVector::<f64, 2>::zeros();
                for j in oldest + 1..=k {
                    integral += (samples[j - 1].1 + samples[j].1) * (0.5 * h);
                }
                let want = samples[k].0 - samples[oldest].0 - integral;
                assert_eq!(r.map(f64::to_bits), want.map(f64::to_bits), "pass {pass}, sample {k}");
            }
        }
    }

    #[test]
    fn a_step_in_position_alarms_and_latches() {
        let mut m = SensorConsistencyMonitor::<1>::new(ConsistencyParams { window: 0.01, threshold: Vector1::new(1e-4) }, 1e-3);
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            let q = if k >= 50 { 2e-4 } else { 0.0 };
            m.update(t, &Vector1::new(q), &Vector1::new(0.0));
        }
        assert_eq!(m.alarm_time()[0], Some(50.0 * 1e-3));
        assert!(m.alarm()[0] && m.residual()[0] == 0.0);
    }
}
