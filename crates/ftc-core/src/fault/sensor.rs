//! Sensor faults: they corrupt what the controller and observers measure, never the plant
//! (beyond the paper, whose section 6 leaves them out). In scenario files each is one flat
//! `[[sensor_faults]]` table: `kind`, `joint` (1-based), `onset` (s) and the kind's parameters.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::state::JointState;

/// What a sensor fault does to its joint's measurement from its onset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorFaultKind {
    /// Measured q += value, rad.
    Bias {
        /// rad.
        value: f64,
    },
    /// Measured q frozen at its value at onset, forever.
    Stuck,
    /// Measured q += rate (t - onset), rad/s.
    Drift {
        /// rad/s.
        rate: f64,
    },
    /// Measured q = (1 + factor) q (position channel only).
    Scale {
        /// Relative error, > -1.
        factor: f64,
    },
    /// Measured q and q' held at their last values before onset for `duration` s, then live.
    Dropout {
        /// s.
        duration: f64,
    },
    /// Seeded Gaussian of `std` rad/s added to measured q' over [onset, onset + duration).
    VelocityNoise {
        /// Standard deviation, rad/s.
        std: f64,
        /// s.
        duration: f64,
        /// Seed of the fault's own generator.
        seed: u64,
    },
}

/// One sensor fault on one joint (`joint` 1-based in files, 0-based once built).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "SensorFaultRepr", into = "SensorFaultRepr")]
pub struct SensorFault {
    /// The joint whose measurement it corrupts.
    pub joint: usize,
    /// When it starts, s.
    pub onset: f64,
    /// What it does.
    pub kind: SensorFaultKind,
}

/// The flat file form of [`SensorFault`], like `FaultRepr`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum SensorFaultRepr {
    Bias { joint: usize, onset: f64, value: f64 },
    Stuck { joint: usize, onset: f64 },
    Drift { joint: usize, onset: f64, rate: f64 },
    Scale { joint: usize, onset: f64, factor: f64 },
    Dropout { joint: usize, onset: f64, duration: f64 },
    VelocityNoise {
        joint: usize,
        onset: f64,
        std: f64,
        duration: f64,
        #[serde(with = "crate::seed")]
        seed: u64,
    },
}

impl From<SensorFaultRepr> for SensorFault {
    fn from(r: SensorFaultRepr) -> Self {
        use SensorFaultKind as K;
        let (joint, onset, kind) = match r {
            SensorFaultRepr::Bias { joint, onset, value } => (joint, onset, K::Bias { value }),
            SensorFaultRepr::Stuck { joint, onset } => (joint, onset, K::Stuck),
            SensorFaultRepr::Drift { joint, onset, rate } => (joint, onset, K::Drift { rate }),
            SensorFaultRepr::Scale { joint, onset, factor } => (joint, onset, K::Scale { factor }),
            SensorFaultRepr::Dropout { joint, onset, duration } => (joint, onset, K::Dropout { duration }),
            SensorFaultRepr::VelocityNoise { joint, onset, std, duration, seed } => (joint, onset, K::VelocityNoise { std, duration, seed }),
        };
        SensorFault { joint, onset, kind }
    }
}

impl From<SensorFault> for SensorFaultRepr {
    fn from(f: SensorFault) -> Self {
        use SensorFaultKind as K;
        let (joint, onset) = (f.joint, f.onset);
        match f.kind {
            K::Bias { value } => SensorFaultRepr::Bias { joint, onset, value },
            K::Stuck => SensorFaultRepr::Stuck { joint, onset },
            K::Drift { rate } => SensorFaultRepr::Drift { joint, onset, rate },
            K::Scale { factor } => SensorFaultRepr::Scale { joint, onset, factor },
            K::Dropout { duration } => SensorFaultRepr::Dropout { joint, onset, duration },
            K::VelocityNoise { std, duration, seed } => SensorFaultRepr::VelocityNoise { joint, onset, std, duration, seed },
        }
    }
}

impl SensorFault {
    /// The kind's file name (`bias`, `stuck`, ...), for tables and messages.
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            SensorFaultKind::Bias { .. } => "bias",
            SensorFaultKind::Stuck => "stuck",
            SensorFaultKind::Drift { .. } => "drift",
            SensorFaultKind::Scale { .. } => "scale",
            SensorFaultKind::Dropout { .. } => "dropout",
            SensorFaultKind::VelocityNoise { .. } => "velocity_noise",
        }
    }
}

/// One fault with what it keeps between samples.
#[derive(Debug)]
struct Active {
    fault: SensorFault,
    /// Stuck: q at onset; dropout: (q, q') of the last sample before onset.
    held: Option<(f64, f64)>,
    rng: rand::rngs::ChaCha8Rng,
}

impl Clone for Active {
    /// ChaCha8Rng is not Clone: the copy is seeked to the same word of the same stream, so a
    /// copied run (a continuation from a shared start) draws the same burst.
    fn clone(&self) -> Self {
        let mut rng = rand::rngs::ChaCha8Rng::from_seed(self.rng.get_seed());
        rng.set_stream(self.rng.get_stream());
        rng.set_word_pos(self.rng.get_word_pos());
        Self { fault: self.fault, held: self.held, rng }
    }
}

/// The sensor faults of a run, applied to each measurement in file order. Allocates only in
/// `new`; `reset` restarts the noise generators from their seeds, so a run is reproducible.
#[derive(Clone, Debug, Default)]
pub struct SensorFaults<const N: usize> {
    active: Vec<Active>,
}

impl<const N: usize> SensorFaults<N> {
    /// From faults with 0-based joints below N (the scenario's validation checks them).
    pub fn new(faults: &[SensorFault]) -> Self {
        let active = faults.iter().filter(|f| f.joint < N).map(|&fault| Active { fault, held: None, rng: Self::rng(&fault) }).collect();
        Self { active }
    }

    fn rng(f: &SensorFault) -> rand::rngs::ChaCha8Rng {
        let seed = match f.kind {
            SensorFaultKind::VelocityNoise { seed, .. } => seed,
            _ => 0,
        };
        rand::rngs::ChaCha8Rng::seed_from_u64(seed)
    }

    /// Whether no fault acts (none given, or none on a joint below N).
    pub fn is_empty(&self) -> bool {
        self.active.is_empty()
    }

    /// Forgets held values and restarts the noise, before a run.
    pub fn reset(&mut self) {
        for a in &mut self.active {
            a.held = None;
            a.rng = Self::rng(&a.fault);
        }
    }

    /// The measurement at sample time t as the faulty sensors report it. Call once per sample,
    /// in time order (stuck and dropout remember what they saw).
    pub fn corrupt(&mut self, t: f64, x: &JointState<N>) -> JointState<N> {
        let mut m = *x;
        for a in &mut self.active {
            let (i, onset) = (a.fault.joint, a.fault.onset);
            let on = t >= onset;
            match a.fault.kind {
                SensorFaultKind::Bias { value } if on => m.q[i] += value,
                SensorFaultKind::Stuck if on => m.q[i] = a.held.get_or_insert((m.q[i], 0.0)).0,
                SensorFaultKind::Drift { rate } if on => m.q[i] += rate * (t - onset),
                SensorFaultKind::Scale { factor } if on => m.q[i] *= 1.0 + factor,
                SensorFaultKind::Dropout { duration } => {
                    if !on {
                        a.held = Some((m.q[i], m.qd[i]));
                    } else if t < onset + duration {
                        let (q, qd) = *a.held.get_or_insert((m.q[i], m.qd[i]));
                        m.q[i] = q;
                        m.qd[i] = qd;
                    }
                }
                SensorFaultKind::VelocityNoise { std, duration, .. } if on && t < onset + duration => {
                    let n: f64 = StandardNormal.sample(&mut a.rng);
                    m.qd[i] += std * n;
                }
                _ => {}
            }
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_form_round_trips_with_kind_tag_and_rejects_unknown_keys() {
        let f: SensorFault = toml::from_str("kind = \"velocity_noise\"\njoint = 2\nonset = 15.0\nstd = 0.5\nduration = 1.0\nseed = 7\n").unwrap();
        assert_eq!(f, SensorFault { joint: 2, onset: 15.0, kind: SensorFaultKind::VelocityNoise { std: 0.5, duration: 1.0, seed: 7 } });
        let back: SensorFault = toml::from_str(&toml::to_string(&f).unwrap()).unwrap();
        assert_eq!(back, f);
        assert!(toml::from_str::<SensorFault>("kind = \"stuck\"\njoint = 2\nonset = 1.0\nvalue = 3.0\n").is_err());
    }
}
