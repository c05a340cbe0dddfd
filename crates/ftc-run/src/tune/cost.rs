//! The cost a tune minimises, from one run's metrics: tracking after the faults first, then
//! what the tracking costs in effort and chatter, then the penalties.

use ftc_core::metrics::RunMetrics;
use serde::{Deserialize, Serialize};

/// The weights of the cost's terms (the defaults are stated in the guide and in tune.json).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostWeights {
    /// Per N m of the joints' mean torque RMS.
    pub torque: f64,
    /// Per N m of the joints' mean sample-to-sample torque change (RMS, the chatter).
    pub chatter: f64,
    /// Per unit of the fraction of samples outside the joint ranges (mean over joints).
    pub limits: f64,
    /// A run that stops early: this, plus this times the fraction of the duration not run.
    pub incomplete: f64,
}

impl Default for CostWeights {
    /// Tracking of a few mrad stays the largest term: 50 N m of torque RMS adds 5e-3, a chatter
    /// of 0.1 N m adds 1e-2, joint ranges left on every sample add 1e-2; a stopped run costs
    /// at least 100, so it ranks behind every run that completes.
    fn default() -> Self {
        CostWeights { torque: 1e-4, chatter: 0.1, limits: 0.01, incomplete: 100.0 }
    }
}

impl CostWeights {
    /// Every weight finite and >= 0, or the first that is not, named by its flag.
    pub fn check(&self) -> Result<(), crate::Error> {
        for (flag, w) in [("w-torque", self.torque), ("w-chatter", self.chatter), ("w-limits", self.limits), ("w-incomplete", self.incomplete)] {
            if !(w.is_finite() && w >= 0.0) {
                return Err(crate::Error::Option { flag, value: w.to_string(), allowed: "a finite weight >= 0".into() });
            }
        }
        Ok(())
    }
}

/// One line saying what the cost is, for tune.json and the printed table.
pub const DEFINITION: &str = "mean over joints of the tracking RMS (rad) over the scenario's last window + torque * mean torque RMS (N m) + chatter * mean torque-rate RMS (N m per sample) + limits * mean fraction of samples outside the joint ranges + incomplete * (1 + fraction of the duration not run) if the run stops; the mean over the scenarios";

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        0.0
    } else {
        s / n as f64
    }
}

/// The cost of one run of a scenario lasting `duration` s sampled every `sample_period` s.
pub fn run_cost(m: &RunMetrics, duration: f64, sample_period: f64, w: &CostWeights) -> f64 {
    let last = m.windows.len().saturating_sub(1);
    // A window the run never reached has no RMS: the stop penalty covers it.
    let tracking = mean(m.tracking_rms.iter().map(|j| j.get(last).copied().flatten().unwrap_or(0.0)));
    let samples = (duration / sample_period).max(1.0);
    let limits = mean(m.limit_violations.iter().map(|l| l.samples as f64 / samples));
    let mut cost = tracking + w.torque * mean(m.torque_rms.iter().copied()) + w.chatter * mean(m.torque_chatter.iter().copied()) + w.limits * limits;
    if !m.completed {
        cost += w.incomplete * (1.0 + (1.0 - m.t_end / duration).clamp(0.0, 1.0));
    }
    if cost.is_nan() {
        f64::INFINITY
    } else {
        cost
    }
}
