//! Detection campaigns: a base scenario, a healthy population and fault classes, each a
//! number of runs under seeded random conditions (motion, plant mismatch, noise, fault size,
//! joint and onset), so that a detector is measured as the field measures one: false alarms
//! per healthy hour, delays, misses, ROC, isolation. A campaign is data, like a sweep file;
//! `ftc evaluate` runs it on the sweep engine.

mod draw;
mod validate;

pub use draw::{Labels, LABELS};

use serde::{Deserialize, Serialize};

use crate::scenario::{PlantMismatch, ThresholdMode, UncertaintySpec};

/// Most runs one campaign may hold.
pub const MAX_RUNS: usize = 10_000_000;

/// A campaign file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Names the campaign's outputs.
    pub name: String,
    /// Built-in scenario to start from...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<String>,
    /// ...or a scenario file, relative to the campaign file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base_file: Option<String>,
    /// Seed of every run's draws (run i draws from a generator seeded by (seed, i)).
    pub seed: u64,
    /// Simulated time of each run, s.
    pub duration: f64,
    /// Alarms before this time are not scored (the observers' start-up transient), s.
    #[serde(default)]
    pub warmup: f64,
    /// `[low, high]`: a faulty run's onset is drawn uniformly from it, s.
    pub onset: [f64; 2],
    /// The detectors scored, each at every threshold of its grid.
    pub detectors: Vec<DetectorGrid>,
    /// The model's declared uncertainty, given to every run (the base's otherwise): what an
    /// adaptive detector's bound covers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub uncertainty: Option<UncertaintySpec>,
    /// How the threshold for a target false-alarm probability is chosen.
    #[serde(default)]
    pub calibration: Calibration,
    /// The reference motions drawn.
    #[serde(default)]
    pub motion: MotionSpec,
    /// Plant and measurement conditions, assigned to the runs of every population in turn.
    pub conditions: Vec<Condition>,
    /// The fault-free population.
    pub healthy: Healthy,
    /// The fault classes.
    #[serde(default)]
    pub faults: Vec<FaultClass>,
}

/// A detector: an observer of the base run (driver or monitor; added as a monitor if the base
/// run lacks it) thresholded on its residual, in the residual's own unit (rad/s^2 for the
/// sliding-mode observers, N m for the momentum observer).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectorGrid {
    /// Observer name.
    pub observer: String,
    /// `[lowest, highest]` threshold, > 0.
    pub thresholds: [f64; 2],
    /// Log-spaced thresholds over that range, both ends included.
    #[serde(default = "default_threshold_count")]
    pub count: usize,
    /// `adaptive`: each threshold plus the bound of a healthy residual from `[uncertainty]`.
    #[serde(default, skip_serializing_if = "ThresholdMode::is_fixed")]
    pub threshold_mode: ThresholdMode,
    /// `residual` (the observer's residual, in its unit) or `loss` (the loss statistic, the t
    /// statistic of the identification's running loss fit, dimensionless).
    #[serde(default, skip_serializing_if = "DetectorStatistic::is_residual")]
    pub statistic: DetectorStatistic,
}

/// A detector's name in a campaign's columns, files and reports: the observer's, with
/// `_adaptive` for an adaptive threshold and `_loss` for the loss statistic (so one observer
/// can be scored several ways on the same runs).
pub fn detector_label(observer: &str, mode: ThresholdMode, statistic: DetectorStatistic) -> String {
    let adaptive = if mode.is_fixed() { "" } else { "_adaptive" };
    let loss = if statistic.is_residual() { "" } else { "_loss" };
    format!("{observer}{adaptive}{loss}")
}

/// What a campaign detector thresholds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DetectorStatistic {
    /// The observer's residual (Remark 3's |Omega_hat|, or the momentum residual).
    #[default]
    Residual,
    /// The identification's loss statistic, the t statistic of its running loss fit
    /// (`FaultIdentifier::loss_statistic`).
    Loss,
}

impl DetectorStatistic {
    /// The default.
    pub fn is_residual(&self) -> bool {
        *self == DetectorStatistic::Residual
    }
}

fn default_threshold_count() -> usize {
    32
}

impl DetectorGrid {
    /// Its name in columns and reports ([`detector_label`]).
    pub fn label(&self) -> String {
        detector_label(&self.observer, self.threshold_mode, self.statistic)
    }

    /// What the run's recorder tests.
    pub fn grid_statistic(&self) -> crate::metrics::GridStatistic {
        use crate::metrics::GridStatistic;
        match (self.statistic, self.threshold_mode.is_fixed()) {
            (DetectorStatistic::Loss, _) => GridStatistic::Loss,
            (DetectorStatistic::Residual, true) => GridStatistic::Residual,
            (DetectorStatistic::Residual, false) => GridStatistic::ResidualOverBound,
        }
    }

    /// The grid, ascending.
    pub fn values(&self) -> Vec<f64> {
        let [lo, hi] = self.thresholds;
        if self.count <= 1 {
            return vec![lo];
        }
        (0..self.count).map(|k| lo * (hi / lo).powf(k as f64 / (self.count - 1) as f64)).collect()
    }
}

/// The calibration split of the healthy runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// Target per-run false-alarm probability.
    #[serde(default = "default_target")]
    pub target: f64,
    /// Share of each condition's healthy runs used to calibrate; the rest report.
    #[serde(default = "default_fraction")]
    pub fraction: f64,
}

fn default_target() -> f64 {
    0.05
}

fn default_fraction() -> f64 {
    0.5
}

impl Default for Calibration {
    fn default() -> Self {
        Self { target: default_target(), fraction: default_fraction() }
    }
}

impl Calibration {
    /// Whether the p-th healthy run of a condition is in the calibration split: the split is
    /// spread evenly over the runs (every other one for 0.5).
    pub fn calibrates(&self, p: usize) -> bool {
        ((p + 1) as f64 * self.fraction).floor() > (p as f64 * self.fraction).floor()
    }
}

/// The kinds of reference motion, all kept inside the joint limits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// The base's harmonic reference with a random phase and amplitude scale per joint.
    Harmonic,
    /// Per joint a sum of three sines of random frequency, amplitude and phase.
    Sines,
    /// A rest-to-rest quintic between two random poses.
    PointToPoint,
}

/// What reference motions are drawn: run i takes `kinds[i mod len]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// The kinds, taken in turn.
    #[serde(default = "default_kinds")]
    pub kinds: Vec<MotionKind>,
    /// `[low, high]` scale of the base reference's amplitude (harmonic), or of the room to
    /// the joint limits (sines, point-to-point).
    #[serde(default = "default_amplitude")]
    pub amplitude: [f64; 2],
    /// `[low, high]` frequencies of the sines, rad/s.
    #[serde(default = "default_omega")]
    pub omega: [f64; 2],
    /// Distance kept from every joint limit, rad.
    #[serde(default = "default_margin")]
    pub margin: f64,
}

fn default_kinds() -> Vec<MotionKind> {
    vec![MotionKind::Harmonic, MotionKind::Sines, MotionKind::PointToPoint]
}

fn default_amplitude() -> [f64; 2] {
    [0.5, 1.0]
}

fn default_omega() -> [f64; 2] {
    [0.2, 1.5]
}

fn default_margin() -> f64 {
    0.05
}

impl Default for MotionSpec {
    fn default() -> Self {
        Self { kinds: default_kinds(), amplitude: default_amplitude(), omega: default_omega(), margin: default_margin() }
    }
}

/// A plant and measurement condition: matched, a mismatch, a noise level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Names the population in the report.
    pub name: String,
    /// The true plant's mismatch against the model (`[plant]` of a scenario); none: matched.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant: Option<PlantMismatch>,
    /// Measurement noise (each run draws its own seed); none: exact measurements.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<NoiseLevel>,
}

/// Standard deviations of the measurement noise per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseLevel {
    /// rad.
    pub position_std: Vec<f64>,
    /// rad/s.
    pub velocity_std: Vec<f64>,
}

/// The fault-free population.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Healthy {
    /// Number of runs.
    pub runs: usize,
}

/// What a fault class injects; `size` means what the kind's unit says.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultClassKind {
    /// An additive actuator torque, a step of `size` N m (either sign).
    AdditiveStep,
    /// An additive actuator torque rising linearly to `size` N m over a drawn `ramp` time.
    AdditiveRamp,
    /// An additive actuator torque `size sin(omega t)` N m, omega drawn from `omega`.
    AdditiveSine,
    /// Loss of effectiveness: the actuator loses the fraction `size` of its torque.
    Loss,
    /// Position sensor bias of `size` rad (either sign).
    Bias,
    /// Position sensor drift of `size` rad/s (either sign).
    Drift,
    /// Position sensor scale error of relative `size` (either sign).
    Scale,
    /// Position sensor stuck at its value at the onset (`size` unused).
    Stuck,
    /// Position and velocity held for `size` s.
    Dropout,
    /// Velocity noise of standard deviation `size` rad/s.
    VelocityNoise,
}

impl FaultClassKind {
    /// Whether it is a sensor fault (else an actuator fault).
    pub fn is_sensor(self) -> bool {
        !matches!(self, Self::AdditiveStep | Self::AdditiveRamp | Self::AdditiveSine | Self::Loss)
    }

    /// The unit of `size`.
    pub fn unit(self) -> &'static str {
        match self {
            Self::AdditiveStep | Self::AdditiveRamp | Self::AdditiveSine => "N m",
            Self::Loss | Self::Scale | Self::Stuck => "1",
            Self::Bias => "rad",
            Self::Drift | Self::VelocityNoise => "rad/s",
            Self::Dropout => "s",
        }
    }
}

/// A fault class: `runs` runs, each with one fault of this kind on a drawn joint at a drawn
/// onset, its size drawn log-uniformly from `size`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultClass {
    /// Names the class in the report.
    pub name: String,
    /// What it injects.
    pub kind: FaultClassKind,
    /// Number of runs.
    pub runs: usize,
    /// `[low, high]`, > 0, in the kind's unit.
    pub size: [f64; 2],
    /// The joints (1-based) it may hit; empty: every joint.
    #[serde(default)]
    pub joints: Vec<usize>,
    /// `[low, high]` rise time of an additive ramp, s.
    #[serde(default = "default_ramp")]
    pub ramp: [f64; 2],
    /// `[low, high]` frequency of an additive sine, rad/s.
    #[serde(default = "default_fault_omega")]
    pub omega: [f64; 2],
}

fn default_ramp() -> [f64; 2] {
    [0.5, 3.0]
}

fn default_fault_omega() -> [f64; 2] {
    [2.0, 12.0]
}

impl CampaignSpec {
    /// Number of runs: the healthy ones, then each fault class's in order.
    pub fn runs(&self) -> usize {
        self.healthy.runs + self.faults.iter().map(|f| f.runs).sum::<usize>()
    }

    /// The population of run `index`: None for a healthy run, else the fault class; and the
    /// run's position within it.
    pub fn population(&self, index: usize) -> Option<(Option<usize>, usize)> {
        if index < self.healthy.runs {
            return Some((None, index));
        }
        let mut from = self.healthy.runs;
        for (c, f) in self.faults.iter().enumerate() {
            if index < from + f.runs {
                return Some((Some(c), index - from));
            }
            from += f.runs;
        }
        None
    }
}
