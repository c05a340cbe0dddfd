//! The metrics of [`compute`](super::compute) accumulated sample by sample, so a sweep keeps
//! only these numbers and never the table. Every sum visits the same samples in the same order
//! as the column passes of `compute` do, which makes the two paths bit-identical (checked in
//! tests/metrics_stream.rs).

use super::*;
use crate::sim::{Outcome, Recorder, Sample};

/// A sum of squares and its count, folded as [`rms`] folds them.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct SumSq {
    s: f64,
    n: usize,
}

impl SumSq {
    #[inline(always)]
    pub(super) fn add(&mut self, x: f64) {
        self.s += x * x;
        self.n += 1;
    }

    pub(super) fn rms(&self) -> f64 {
        if self.n == 0 { 0.0 } else { (self.s / self.n as f64).sqrt() }
    }
}

/// One window's sums. Its samples are contiguous (t grows), so a sample that finds `rows > 0`
/// follows one of the same window, as `windows(2)` over the window's slice pairs them.
#[derive(Clone, Debug)]
struct WindowSums<const N: usize> {
    from: f64,
    to: f64,
    /// The last window is closed at its end, the others half-open (as `window_rows`).
    closed: bool,
    rows: usize,
    tracking: [SumSq; N],
    tracking_max: [f64; N],
    cartesian: SumSq,
    /// Per observer slot.
    estimation: Vec<[SumSq; N]>,
    chatter: [SumSq; N],
}

impl<const N: usize> WindowSums<N> {
    fn holds(&self, t: f64) -> bool {
        t >= self.from && if self.closed { t <= self.to } else { t < self.to }
    }

    /// None for a window no sample reached, as `compute` gives.
    fn value(&self, v: f64) -> Option<f64> {
        (self.rows > 0).then_some(v)
    }
}

/// The trailing run of samples with one non-zero identified kind, which is all that
/// [`identification`] looks at: the kind it reports is the run's, and its settling scan stops
/// where the kind changes.
#[derive(Debug)]
struct KindRun {
    code: f64,
    /// The previous sample belongs to the run (a zero-kind sample ends it).
    open: bool,
    t: Vec<f64>,
    loss: Vec<f64>,
    loss_std: Vec<f64>,
}

impl KindRun {
    fn new(rows: usize) -> Self {
        Self { code: 0.0, open: false, t: Vec::with_capacity(rows), loss: Vec::with_capacity(rows), loss_std: Vec::with_capacity(rows) }
    }

    #[inline]
    fn push(&mut self, t: f64, code: f64, id: &crate::observer::JointIdentification) {
        if code == 0.0 {
            self.open = false;
            return;
        }
        if !(self.open && code == self.code) {
            self.code = code;
            self.t.clear();
            self.loss.clear();
            self.loss_std.clear();
        }
        self.open = true;
        self.t.push(t);
        self.loss.push(id.loss);
        self.loss_std.push(id.loss_std);
    }

    /// Pushes never reallocate, not even in a copy: the loop must not allocate.
    fn copy(v: &[f64], capacity: usize) -> Vec<f64> {
        let mut c = Vec::with_capacity(capacity);
        c.extend_from_slice(v);
        c
    }

    fn result(&self) -> (Option<IdentifiedKind>, Option<f64>, Option<f64>, Option<f64>) {
        identification(&self.t, &vec![self.code; self.t.len()], &self.loss, &self.loss_std)
    }
}

impl Clone for KindRun {
    fn clone(&self) -> Self {
        let cap = self.t.capacity();
        Self { code: self.code, open: self.open, t: Self::copy(&self.t, cap), loss: Self::copy(&self.loss, cap), loss_std: Self::copy(&self.loss_std, cap) }
    }
}

/// A [`Recorder`] that keeps the run's metrics and nothing else: a few hundred numbers, plus
/// the identification's trailing run, buffered with room for every sample up front.
#[derive(Clone, Debug)]
pub struct MetricsAccumulator<const N: usize> {
    t_end: f64,
    rows: usize,
    windows: Vec<WindowSums<N>>,
    previous_tau: [f64; N],
    torque: [SumSq; N],
    torque_max: [f64; N],
    chatter: [SumSq; N],
    /// [observer slot][joint].
    identification: Vec<[KindRun; N]>,
    joint_limits: [Option<[f64; 2]>; N],
    /// Samples outside qlim and the worst excess, per joint.
    violations: [(usize, f64); N],
    /// [observer slot][joint]: the first sample time of its alarm.
    first_alarm: Vec<[Option<f64>; N]>,
    sensor_alarm: [Option<f64>; N],
    residual_max: [f64; N],
    /// With the accommodation on: per joint, the first reconstructed sample and the last
    /// channels reconstructed.
    reconstruction: Option<[(Option<f64>, Option<ReconstructedChannel>); N]>,
    time_scaling: Option<TimeScalingMetrics>,
}

impl<const N: usize> MetricsAccumulator<N> {
    /// For a run of at most `rows` samples with `observers` observer slots, counting samples
    /// outside `joint_limits` (the model's qlim).
    pub fn new(windows: &[[f64; 2]], observers: usize, rows: usize, joint_limits: [Option<[f64; 2]>; N]) -> Self {
        let last = windows.len().saturating_sub(1);
        let windows = windows
            .iter()
            .enumerate()
            .map(|(w, &[from, to])| WindowSums {
                from,
                to,
                closed: w == last,
                rows: 0,
                tracking: [SumSq::default(); N],
                tracking_max: [0.0; N],
                cartesian: SumSq::default(),
                estimation: vec![[SumSq::default(); N]; observers],
                chatter: [SumSq::default(); N],
            })
            .collect();
        Self {
            t_end: 0.0,
            rows: 0,
            windows,
            previous_tau: [0.0; N],
            torque: [SumSq::default(); N],
            torque_max: [0.0; N],
            chatter: [SumSq::default(); N],
            identification: (0..observers).map(|_| std::array::from_fn(|_| KindRun::new(rows))).collect(),
            joint_limits,
            violations: [(0, 0.0); N],
            first_alarm: vec![[None; N]; observers],
            sensor_alarm: [None; N],
            residual_max: [0.0; N],
            reconstruction: None,
            time_scaling: None,
        }
    }

    /// Each joint's reconstruction, none at all unless some joint was reconstructed.
    fn reconstructed(&self) -> impl Iterator<Item = &(Option<f64>, Option<ReconstructedChannel>)> {
        self.reconstruction.iter().filter(|r| r.iter().any(|j| j.0.is_some())).flatten()
    }

    /// The run's metrics, equal to [`compute`] of its full recording.
    pub fn finish(self, run: &RunSpec, scenario: &Scenario, outcome: &Outcome<N>) -> RunMetrics {
        let per_window = |f: &dyn Fn(&WindowSums<N>) -> f64| -> Vec<Option<f64>> { self.windows.iter().map(|w| w.value(f(w))).collect() };
        let joints = |f: &dyn Fn(&WindowSums<N>, usize) -> f64| -> Vec<Vec<Option<f64>>> { (0..N).map(|i| per_window(&|w| f(w, i))).collect() };
        let estimation_rms = (0..self.identification.len()).map(|j| joints(&|w, i| w.estimation[j][i].rms())).collect();
        let identification = self.identification.iter().map(|runs| identification_metrics(&runs.iter().map(KindRun::result).collect::<Vec<_>>())).collect();
        let c = Computed {
            t_end: self.t_end,
            tracking_rms: joints(&|w, i| w.tracking[i].rms()),
            tracking_max: joints(&|w, i| w.tracking_max[i]),
            cartesian_rms: per_window(&|w| w.cartesian.rms()),
            estimation_rms,
            torque_rms: self.torque.iter().map(SumSq::rms).collect(),
            torque_max: self.torque_max.to_vec(),
            torque_chatter: self.chatter.iter().map(SumSq::rms).collect(),
            torque_chatter_windows: joints(&|w, i| w.chatter[i].rms()),
            identification,
            alarm_kind: self.first_alarm.iter().map(|first| (0..N).map(|i| classify(i, first[i], &self.sensor_alarm, sensor_grace(scenario), !scenario.online.sensor_accommodation.is_off())).collect()).collect(),
            sensor_detection: SensorDetectionMetrics {
                time: self.sensor_alarm.to_vec(),
                residual_max: self.residual_max.to_vec(),
                reconstructed_at: self.reconstructed().map(|r| r.0).collect(),
                reconstructed: self.reconstructed().map(|r| r.1).collect(),
            },
            time_scaling: self.time_scaling,
            limit_violations: self.joint_limits.iter().zip(&self.violations).map(|(&qlim, &(samples, worst_excess))| LimitViolations { qlim, samples, worst_excess }).collect(),
        };
        assemble(run, scenario, &outcome.stop, &outcome.detection, c)
    }
}

impl<const N: usize> Recorder<N> for MetricsAccumulator<N> {
    #[inline]
    fn record(&mut self, s: &Sample<'_, N>) {
        let e: [f64; N] = std::array::from_fn(|i| s.x.q[i] - s.reference[i]);
        let dist = distance([s.tool[0], s.tool[1], s.tool[2]], [s.tool_reference[0], s.tool_reference[1], s.tool_reference[2]]);
        for w in self.windows.iter_mut().filter(|w| w.holds(s.t)) {
            for i in 0..N {
                w.tracking[i].add(e[i]);
                w.tracking_max[i] = grow_max(w.tracking_max[i], e[i]);
                if w.rows > 0 {
                    w.chatter[i].add(s.tau[i] - self.previous_tau[i]);
                }
            }
            w.cartesian.add(dist);
            for (sums, slot) in w.estimation.iter_mut().zip(s.observers) {
                let est = &slot.diagnosis().estimate;
                for i in 0..N {
                    sums[i].add(est[i] - s.omega[i]);
                }
            }
            w.rows += 1;
        }
        for i in 0..N {
            self.torque[i].add(s.tau[i]);
            self.torque_max[i] = grow_max(self.torque_max[i], s.tau[i]);
            if self.rows > 0 {
                self.chatter[i].add(s.tau[i] - self.previous_tau[i]);
            }
            self.previous_tau[i] = s.tau[i];
            if let Some(lim) = self.joint_limits[i] {
                let excess = range_excess(s.x.q[i], lim);
                if excess > 0.0 {
                    let v = &mut self.violations[i];
                    *v = (v.0 + 1, v.1.max(excess));
                }
            }
        }
        for i in 0..N {
            self.residual_max[i] = grow_max(self.residual_max[i], s.sensor.residual()[i]);
            if s.sensor.alarm()[i] && self.sensor_alarm[i].is_none() {
                self.sensor_alarm[i] = Some(s.t);
            }
        }
        if let Some(ts) = s.time_scaling {
            self.time_scaling = Some(fold_scaling(self.time_scaling, s.t, ts.row()));
        }
        if let Some(joints) = s.reconstruction {
            let seen = self.reconstruction.get_or_insert([(None, None); N]);
            for (r, j) in seen.iter_mut().zip(joints) {
                if let Some(c) = j.channel {
                    *r = (r.0.or(Some(s.t)), Some(c));
                }
            }
        }
        for (first, slot) in self.first_alarm.iter_mut().zip(s.observers) {
            for (f, &a) in first.iter_mut().zip(&slot.diagnosis().alarm) {
                if a && f.is_none() {
                    *f = Some(s.t);
                }
            }
        }
        for (runs, slot) in self.identification.iter_mut().zip(s.observers) {
            let d = slot.diagnosis();
            for (run, id) in runs.iter_mut().zip(&d.identification) {
                run.push(s.t, IdentifiedKind::code(id.kind), id);
            }
        }
        self.t_end = s.t;
        self.rows += 1;
    }
}
