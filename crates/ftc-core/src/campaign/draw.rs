//! Run i of a campaign: its population, condition, motion and fault drawn from a generator
//! seeded by (seed, i) alone, so that a run is the same whichever machine, shard or thread
//! draws it, and in whatever order.

use std::f64::consts::TAU;

use rand::{RngExt, SeedableRng};

use super::{CampaignSpec, FaultClassKind, MotionKind};
use crate::fault::{Fault, FaultKind, SensorFault, SensorFaultKind, TimeProfile, TrigSeries, TrigTerm};
use crate::scenario::{Scenario, SensorNoise, TrajectorySpec};
use crate::trajectory::{SineSumJoint, SineTerm};

/// What a run is, as its row in the campaign's table gives it ([`LABELS`], [`Labels::values`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Labels {
    /// Index into the campaign's conditions.
    pub condition: usize,
    /// Index into the fault classes; None: a healthy run.
    pub class: Option<usize>,
    /// The faulty joint, 1-based.
    pub joint: Option<usize>,
    /// The fault's size in its class's unit, signed (0 for a healthy run).
    pub size: f64,
    /// The onset, s.
    pub onset: Option<f64>,
    /// The reference motion.
    pub motion: MotionKind,
    /// A healthy run of the calibration split.
    pub calibration: bool,
}

/// Column names of [`Labels::values`].
pub const LABELS: [&str; 7] = ["condition", "class", "joint", "size", "onset", "motion", "calibration"];

impl Labels {
    /// As numbers: class 0 is healthy and c + 1 the fault class c; joint and onset 0 when
    /// there is no fault; motion 0, 1, 2 for harmonic, sines, point-to-point.
    pub fn values(&self) -> Vec<f64> {
        let motion = match self.motion {
            MotionKind::Harmonic => 0.0,
            MotionKind::Sines => 1.0,
            MotionKind::PointToPoint => 2.0,
        };
        vec![self.condition as f64, self.class.map_or(0.0, |c| c as f64 + 1.0), self.joint.unwrap_or(0) as f64, self.size, self.onset.unwrap_or(0.0), motion, f64::from(u8::from(self.calibration))]
    }
}

/// SplitMix64's finaliser: neighbouring (seed, index) pairs give unrelated generator seeds.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform(rng: &mut rand::rngs::ChaCha8Rng, [lo, hi]: [f64; 2]) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn log_uniform(rng: &mut rand::rngs::ChaCha8Rng, [lo, hi]: [f64; 2]) -> f64 {
    if lo > 0.0 && hi > lo {
        (lo.ln() + (hi.ln() - lo.ln()) * rng.random::<f64>()).exp()
    } else {
        uniform(rng, [lo, hi])
    }
}

fn sign(rng: &mut rand::rngs::ChaCha8Rng) -> f64 {
    if rng.random::<bool>() { 1.0 } else { -1.0 }
}

impl CampaignSpec {
    /// Run `index` of the campaign on `base` (validated with the campaign), whose model has
    /// joint ranges `qlim` (None: unbounded); None past the last run.
    pub fn draw(&self, index: usize, base: &Scenario, qlim: &[Option<[f64; 2]>]) -> Option<(Scenario, Labels)> {
        let (class, p) = self.population(index)?;
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(mix(self.seed ^ mix(index as u64)));
        let conditions = self.conditions.len().max(1);
        let condition = p % conditions;
        let motion = self.motion.kinds[index % self.motion.kinds.len().max(1)];
        let mut s = base.clone();
        s.name = format!("{}-{index}", self.name);
        s.timing.duration = self.duration;
        s.windows = vec![[0.0, self.duration]];
        s.faults.clear();
        s.sensor_faults.clear();
        s.trajectory = self.motion_of(motion, base, qlim, &mut rng);
        let c = &self.conditions[condition];
        s.plant = c.plant.clone();
        s.noise = c.noise.as_ref().map(|n| SensorNoise { seed: rng.random(), position_std: n.position_std.clone(), velocity_std: n.velocity_std.clone() });
        self.add_detectors(&mut s);
        let mut labels = Labels { condition, class, joint: None, size: 0.0, onset: None, motion, calibration: class.is_none() && self.calibration.calibrates(p / conditions) };
        if let Some(c) = class {
            let f = &self.faults[c];
            let joints: Vec<usize> = if f.joints.is_empty() { (1..=base.dof()).collect() } else { f.joints.clone() };
            let joint = joints[rng.random_range(0..joints.len())];
            let onset = uniform(&mut rng, self.onset);
            let size = log_uniform(&mut rng, f.size);
            let step = TimeProfile { onset, rate: 0.0, ramp: Some(0.0) };
            let torque = |offset: f64, terms: Vec<TrigTerm>| FaultKind::AdditiveTorque { signal: TrigSeries { offset, terms } };
            let signed = size * sign(&mut rng);
            let sensor = |kind| SensorFault { joint, onset, kind };
            labels.size = signed;
            match f.kind {
                FaultClassKind::AdditiveStep => s.faults.push(Fault { joint, profile: step, kind: torque(signed, vec![]) }),
                FaultClassKind::AdditiveRamp => {
                    let ramp = uniform(&mut rng, f.ramp);
                    s.faults.push(Fault { joint, profile: TimeProfile { ramp: Some(ramp), ..step }, kind: torque(signed, vec![]) })
                }
                FaultClassKind::AdditiveSine => {
                    let omega = uniform(&mut rng, f.omega);
                    s.faults.push(Fault { joint, profile: step, kind: torque(0.0, vec![TrigTerm { sin: signed, cos: 0.0, omega }]) })
                }
                FaultClassKind::Loss => {
                    labels.size = size;
                    s.faults.push(Fault { joint, profile: step, kind: FaultKind::LossOfEffectiveness { c: size } })
                }
                FaultClassKind::Bias => s.sensor_faults.push(sensor(SensorFaultKind::Bias { value: signed })),
                FaultClassKind::Drift => s.sensor_faults.push(sensor(SensorFaultKind::Drift { rate: signed })),
                FaultClassKind::Scale => s.sensor_faults.push(sensor(SensorFaultKind::Scale { factor: signed })),
                FaultClassKind::Stuck => {
                    labels.size = 0.0;
                    s.sensor_faults.push(sensor(SensorFaultKind::Stuck))
                }
                FaultClassKind::Dropout => {
                    labels.size = size;
                    s.sensor_faults.push(sensor(SensorFaultKind::Dropout { duration: size }))
                }
                FaultClassKind::VelocityNoise => {
                    labels.size = size;
                    s.sensor_faults.push(sensor(SensorFaultKind::VelocityNoise { std: size, duration: self.duration, seed: rng.random() }))
                }
            }
            labels.joint = Some(joint);
            labels.onset = Some(onset);
        }
        Some((s, labels))
    }

    /// Adds every detector's observer that `s`'s run lacks to its monitors, and the
    /// campaign's declared uncertainty (what adaptive detectors bound), if it has one.
    pub fn add_detectors(&self, s: &mut Scenario) {
        for d in &self.detectors {
            if s.run.observer.as_deref() != Some(d.observer.as_str()) && !s.run.monitors.contains(&d.observer) {
                s.run.monitors.push(d.observer.clone());
            }
        }
        if self.uncertainty.is_some() {
            s.uncertainty = self.uncertainty.clone();
        }
    }

    /// The reference of one run: drawn around the base's, inside `qlim` less the margin.
    fn motion_of(&self, kind: MotionKind, base: &Scenario, qlim: &[Option<[f64; 2]>], rng: &mut rand::rngs::ChaCha8Rng) -> TrajectorySpec {
        let n = base.dof();
        let (omega, harmonic) = match &base.trajectory {
            TrajectorySpec::Harmonic { omega, joints } => (*omega, Some(joints.clone())),
            _ => (1.0, None),
        };
        // Per joint: the base's centre and amplitude, and the room from the centre to a limit.
        let centre_amp: Vec<(f64, f64)> = (0..n)
            .map(|i| match &harmonic {
                Some(j) => (j[i].offset, j[i].cos_amp.hypot(j[i].sin_amp)),
                None => (qlim.get(i).copied().flatten().map_or(0.0, |[lo, hi]| 0.5 * (lo + hi)), 1.0),
            })
            .collect();
        let room = |i: usize| {
            let (c, a) = centre_amp[i];
            match qlim.get(i).copied().flatten() {
                Some([lo, hi]) => ((hi - self.motion.margin - c).min(c - lo - self.motion.margin)).max(0.0),
                None => a,
            }
        };
        // As far as the base reference goes, at least half the room, never past a limit.
        let reach = |i: usize| room(i).min(centre_amp[i].1.max(0.5 * room(i)));
        match (kind, harmonic) {
            (MotionKind::Harmonic, Some(mut joints)) => {
                for (i, j) in joints.iter_mut().enumerate() {
                    let amp = centre_amp[i].1;
                    let scale = uniform(rng, self.motion.amplitude).min(if amp > 0.0 { room(i) / amp } else { 1.0 });
                    j.cos_amp *= scale;
                    j.sin_amp *= scale;
                    j.phase += TAU * rng.random::<f64>();
                }
                TrajectorySpec::Harmonic { omega, joints }
            }
            (MotionKind::PointToPoint, _) => {
                let pose = |rng: &mut rand::rngs::ChaCha8Rng| -> Vec<f64> { (0..n).map(|i| centre_amp[i].0 + reach(i) * uniform(rng, self.motion.amplitude) * (2.0 * rng.random::<f64>() - 1.0)).collect() };
                let (start, goal) = (pose(rng), pose(rng));
                let t0 = uniform(rng, [0.5, 2.0]);
                let duration = uniform(rng, [0.3, 0.6]) * (self.duration - t0).max(0.1);
                TrajectorySpec::Quintic { start, goal, t0, duration }
            }
            _ => {
                let joints = (0..n)
                    .map(|i| {
                        let budget = uniform(rng, self.motion.amplitude) * reach(i);
                        let w: [f64; 3] = std::array::from_fn(|_| 0.2 + rng.random::<f64>());
                        let total: f64 = w.iter().sum();
                        let terms = w.iter().map(|wk| SineTerm { amplitude: budget * wk / total, omega: uniform(rng, self.motion.omega), phase: TAU * rng.random::<f64>() }).collect();
                        SineSumJoint { offset: centre_amp[i].0, terms }
                    })
                    .collect();
                TrajectorySpec::Sines { joints }
            }
        }
    }
}
