//! Every problem of a campaign at once, each with its key path, the value and what is allowed.

use std::collections::BTreeSet;

use super::{CampaignSpec, FaultClassKind, MotionKind, MAX_RUNS};
use crate::scenario::{FieldError, Scenario, ScenarioError, TrajectorySpec, OBSERVERS};

#[derive(Default)]
struct Problems(Vec<FieldError>);

impl Problems {
    fn check(&mut self, ok: bool, field: impl Into<String>, value: impl std::fmt::Display, allowed: &str) {
        if !ok {
            self.0.push(FieldError { field: field.into(), value: value.to_string(), allowed: allowed.into() });
        }
    }

    /// `[low, high]` with lo <= hi, both finite, lo above `min` (or at it, if `closed`).
    fn range(&mut self, field: &str, [lo, hi]: [f64; 2], min: f64, closed: bool) {
        let low_ok = if closed { lo >= min } else { lo > min };
        let what = if closed { format!("finite, {min} <= low <= high") } else { format!("finite, {min} < low <= high") };
        self.check(lo.is_finite() && hi.is_finite() && low_ok && lo <= hi, field, format!("[{lo}, {hi}]"), &what);
    }
}

impl CampaignSpec {
    /// Every problem of the campaign on `base` (the scenario it starts from).
    pub fn validate(&self, base: &Scenario) -> Vec<FieldError> {
        let mut p = Problems::default();
        let n = base.dof();
        p.check(!self.name.trim().is_empty(), "name", format!("{:?}", self.name), "a non-empty name");
        p.check(self.duration.is_finite() && self.duration > 0.0, "duration", self.duration, "a finite number of seconds > 0");
        p.check(self.warmup.is_finite() && self.warmup >= 0.0 && self.warmup < self.duration, "warmup", self.warmup, "0 <= warmup < duration");
        let [lo, hi] = self.onset;
        p.check(lo.is_finite() && hi.is_finite() && self.warmup <= lo && lo <= hi && hi < self.duration, "onset", format!("[{lo}, {hi}]"), "warmup <= low <= high < duration");
        p.check(!self.detectors.is_empty(), "detectors", "[]", "at least one detector");
        let mut seen = BTreeSet::new();
        for (i, d) in self.detectors.iter().enumerate() {
            let at = |k: &str| format!("detectors[{i}].{k}");
            p.check(OBSERVERS.contains(&d.observer.as_str()), at("observer"), &d.observer, &format!("one of {}", OBSERVERS.join(", ")));
            p.check(seen.insert(d.label()), at("observer"), &d.observer, "each observer once per threshold_mode and statistic");
            p.check(d.statistic.is_residual() || d.threshold_mode.is_fixed(), at("statistic"), "\"loss\"", "a fixed threshold_mode: the healthy bound is in the residual's unit, not the loss statistic's");
            p.check(
                d.threshold_mode.is_fixed() || self.uncertainty.is_some() || base.uncertainty.is_some(),
                at("threshold_mode"),
                "\"adaptive\"",
                "needs an [uncertainty] section (in the campaign, or in its base scenario) declaring what the model may get wrong",
            );
            p.range(&at("thresholds"), d.thresholds, 0.0, false);
            p.check((1..=256).contains(&d.count), at("count"), d.count, "1..=256 thresholds");
            p.check(d.count > 1 || d.thresholds[0] == d.thresholds[1], at("count"), d.count, "2 or more for a range of thresholds");
        }
        if let Some(u) = &self.uncertainty {
            let mut s = base.clone();
            s.uncertainty = Some(u.clone());
            if let Err(ScenarioError::Invalid { errors, .. }) = s.validate() {
                p.0.extend(errors.into_iter().filter(|e| e.field.starts_with("uncertainty.")));
            }
        }
        let c = &self.calibration;
        p.check(c.target > 0.0 && c.target < 1.0, "calibration.target", c.target, "a probability in (0, 1)");
        p.check(c.fraction > 0.0 && c.fraction < 1.0, "calibration.fraction", c.fraction, "a share in (0, 1): some healthy runs must remain to report on");
        let m = &self.motion;
        p.check(!m.kinds.is_empty(), "motion.kinds", "[]", "at least one of harmonic, sines, point_to_point");
        let harmonic_base = matches!(base.trajectory, TrajectorySpec::Harmonic { .. });
        p.check(harmonic_base || !m.kinds.contains(&MotionKind::Harmonic), "motion.kinds", "harmonic", "needs a base scenario with a harmonic trajectory");
        p.range("motion.amplitude", m.amplitude, 0.0, true);
        p.check(m.amplitude[1] <= 1.0, "motion.amplitude", m.amplitude[1], "high <= 1 (a scale of the base amplitude or of the room to the limits)");
        p.range("motion.omega", m.omega, 0.0, false);
        p.check(m.margin.is_finite() && m.margin >= 0.0, "motion.margin", m.margin, "a finite number of rad >= 0");
        p.check(!self.conditions.is_empty(), "conditions", "[]", "at least one condition (name = \"matched\" alone for the matched model)");
        let mut names = BTreeSet::new();
        for (i, cond) in self.conditions.iter().enumerate() {
            p.check(!cond.name.trim().is_empty() && names.insert(cond.name.clone()), format!("conditions[{i}].name"), format!("{:?}", cond.name), "a non-empty name, each once");
            let mut s = base.clone();
            s.plant = cond.plant.clone();
            if let Some(noise) = &cond.noise {
                s.noise = Some(crate::scenario::SensorNoise { seed: 0, position_std: noise.position_std.clone(), velocity_std: noise.velocity_std.clone() });
            }
            if let Err(ScenarioError::Invalid { errors, .. }) = s.validate() {
                for e in errors.into_iter().filter(|e| e.field.starts_with("plant") || e.field.starts_with("noise")) {
                    p.0.push(FieldError { field: format!("conditions[{i}].{}", e.field), ..e });
                }
            }
        }
        let runs = self.runs();
        p.check((1..=MAX_RUNS).contains(&runs), "healthy.runs", runs, &format!("1..={MAX_RUNS} runs in all"));
        p.check(self.healthy.runs >= 2, "healthy.runs", self.healthy.runs, "at least 2 (one to calibrate on, one to report on)");
        let mut classes = BTreeSet::new();
        for (i, f) in self.faults.iter().enumerate() {
            let at = |k: &str| format!("faults[{i}].{k}");
            p.check(!f.name.trim().is_empty() && classes.insert(f.name.clone()), at("name"), format!("{:?}", f.name), "a non-empty name, each once");
            p.check(f.runs >= 1, at("runs"), f.runs, "at least 1");
            p.range(&at("size"), f.size, 0.0, false);
            let upper = match f.kind {
                FaultClassKind::Loss => Some((1.0, "a loss of at most 1 (the whole torque)")),
                FaultClassKind::Scale => Some((1.0 - 1e-9, "below 1: a scale error of -1 or less reads q as 0 or inverted")),
                _ => None,
            };
            if let Some((max, why)) = upper {
                p.check(f.size[1] <= max, at("size"), f.size[1], why);
            }
            if f.kind == FaultClassKind::Dropout {
                p.check(f.size[1] < self.duration, at("size"), f.size[1], "a dropout shorter than the run");
            }
            for (k, j) in f.joints.iter().enumerate() {
                p.check((1..=n).contains(j), format!("faults[{i}].joints[{k}]"), j, &format!("a joint of the base arm, 1..={n}"));
            }
            p.range(&at("ramp"), f.ramp, 0.0, true);
            p.range(&at("omega"), f.omega, 0.0, false);
        }
        p.0
    }
}
