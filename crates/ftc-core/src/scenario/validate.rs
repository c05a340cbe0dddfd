//! Range checks of every scenario value, all problems reported at once. Field names are the
//! TOML key paths (`controllers.gfxtsmc.gam`, `faults[0].joint`), so the file loader can point
//! at the line.

use super::*;
use crate::fault::{FaultKind, SensorFaultKind};

/// A field, its value and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {allowed}")]
pub struct FieldError {
    /// TOML key path, e.g. `faults[0].joint`.
    pub field: String,
    /// The value found, as text.
    pub value: String,
    /// What the field must be.
    pub allowed: String,
}

struct Checker {
    n: usize,
    errors: Vec<FieldError>,
}

impl Checker {
    fn check(&mut self, ok: bool, field: impl Into<String>, value: impl std::fmt::Display, allowed: &str) {
        if !ok {
            self.errors.push(FieldError { field: field.into(), value: value.to_string(), allowed: allowed.into() });
        }
    }
    fn positive(&mut self, field: &str, v: f64) {
        self.check(v.is_finite() && v > 0.0, field, v, "must be a finite number > 0");
    }
    fn non_negative(&mut self, field: &str, v: f64) {
        self.check(v.is_finite() && v >= 0.0, field, v, "must be a finite number >= 0");
    }
    fn open_range(&mut self, field: &str, v: f64, lo: f64, hi: f64) {
        self.check(v > lo && v < hi, field, v, &format!("must lie in ({lo}, {hi})"));
    }
    fn above(&mut self, field: &str, v: f64, lo: f64, why: &str) {
        self.check(v.is_finite() && v > lo, field, v, &format!("must be > {lo} ({why})"));
    }
    fn finite(&mut self, field: &str, v: f64) {
        self.check(v.is_finite(), field, v, "must be finite");
    }
    fn joints(&mut self, field: &str, n: usize) -> bool {
        let ok = n == self.n;
        self.check(ok, field, format!("{n} entries"), &format!("must have {} entries, one per joint", self.n));
        ok
    }
    fn finite_all(&mut self, field: &str, v: &[f64]) {
        for (i, x) in v.iter().enumerate() {
            self.finite(&format!("{field}[{i}]"), *x);
        }
    }
    /// `SECTION.damping` and `SECTION.frictionloss`: empty, or one finite value >= 0 per joint.
    fn joint_friction(&mut self, section: &str, damping: &[f64], frictionloss: &[f64]) {
        for (key, v) in [("damping", damping), ("frictionloss", frictionloss)] {
            let field = format!("{section}.{key}");
            if !v.is_empty() && self.joints(&field, v.len()) {
                for (i, x) in v.iter().enumerate() {
                    self.non_negative(&format!("{field}[{i}]"), *x);
                }
            }
        }
    }
    fn joint_number(&mut self, field: String, j: usize) {
        let n = self.n;
        self.check((1..=n).contains(&j), field, j, &format!("must be a joint number 1..={n}"));
    }
    fn name(&mut self, field: &str, v: &str, valid: &[&str]) {
        self.check(valid.contains(&v), field, format!("'{v}'"), &format!("must be one of {}", valid.join(", ")));
    }
}

/// Longest actuation delay accepted, samples (a second at 1 kHz).
pub const MAX_ACTUATION_DELAY: usize = 1000;

/// Longest sensor-consistency window accepted, s (its ring buffer holds W / h samples).
pub const MAX_SENSOR_WINDOW: f64 = 10.0;

fn validate_plant(p: &PlantMismatch, c: &mut Checker) {
    c.joint_friction("plant", &p.damping, &p.frictionloss);
    c.positive("plant.coulomb_velocity", p.coulomb_velocity);
    c.above("plant.armature_error", p.armature_error, -1.0, "the plant's motor inertia (1 + e) Jm G^2 must stay positive");
    c.non_negative("plant.payload", p.payload);
    c.check(p.actuation_delay <= MAX_ACTUATION_DELAY, "plant.actuation_delay", p.actuation_delay, &format!("must be at most {MAX_ACTUATION_DELAY} samples"));
}

fn validate_declared_uncertainty(u: &UncertaintySpec, c: &mut Checker) {
    c.joint_friction("uncertainty", &u.damping, &u.frictionloss);
    c.check(u.armature_error.is_finite() && (0.0..1.0).contains(&u.armature_error), "uncertainty.armature_error", u.armature_error, "must lie in [0, 1): the largest relative error of the motor inertia, either sign");
    c.non_negative("uncertainty.payload", u.payload);
    c.check(u.actuation_delay <= MAX_ACTUATION_DELAY, "uncertainty.actuation_delay", u.actuation_delay, &format!("must be at most {MAX_ACTUATION_DELAY} samples"));
    c.positive("uncertainty.hold", u.hold);
}

impl Scenario {
    /// Every value checked against its range and the theorem conditions on exponents.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let mut c = Checker { n: self.dof(), errors: Vec::new() };
        let r = &self.robot;
        let sources = [r.builtin.is_some(), r.dh.is_some(), r.urdf.is_some(), r.mjcf.is_some()].iter().filter(|&&b| b).count();
        c.check(sources == 1, "robot", format!("{sources} model sources"), "give exactly one of robot.builtin, robot.dh, robot.urdf, robot.mjcf");
        if let Some(b) = &r.builtin {
            c.name("robot.builtin", b, &ROBOTS);
            if b == "puma560-akb" {
                c.check(r.lock.is_empty(), "robot.lock", format!("{:?}", r.lock), "the closed-form puma560-akb has only its 3 arm joints; lock wrist joints of puma560 or puma560-akb-links instead");
            }
        }
        if let Some(t) = &r.tip_link {
            c.check(r.urdf.is_some() || r.mjcf.is_some(), "robot.tip_link", format!("{t:?}"), "a tip ends the chain of a URDF or MJCF file; give robot.urdf or robot.mjcf, or remove it");
        }
        if let Some(b) = &r.branches {
            c.name("robot.branches", b, &ftc_dynamics::BRANCHES);
            c.check(r.tip_link.is_some(), "robot.branches", format!("{b:?}"), "branches are what lies beyond or off the chain to robot.tip_link; give robot.tip_link, or remove it");
        }
        c.name("run.controller", &self.run.controller, &CONTROLLERS);
        if let Some(o) = &self.run.observer {
            c.name("run.observer", o, &OBSERVERS);
        }
        for (i, m) in self.run.monitors.iter().enumerate() {
            c.name(&format!("run.monitors[{i}]"), m, &OBSERVERS);
        }
        self.validate_trajectory(&mut c);
        if c.joints("initial.position_offset", self.initial.position_offset.len()) {
            c.finite_all("initial.position_offset", &self.initial.position_offset);
        }
        if c.joints("initial.velocity", self.initial.velocity.len()) {
            c.finite_all("initial.velocity", &self.initial.velocity);
        }
        self.validate_uncertainty(&mut c);
        let gap = self.online.max_clock_gap;
        c.check(
            gap.is_finite() && gap > 1.0 + crate::online::JITTER && gap <= crate::online::MAX_CLOCK_GAP_LIMIT,
            "online.max_clock_gap",
            gap,
            &format!("must lie in ({}, {}] sample periods: above the jitter band, and a catch-up advances the observers once per period of the gap", 1.0 + crate::online::JITTER, crate::online::MAX_CLOCK_GAP_LIMIT),
        );
        let t = &self.timing;
        c.positive("timing.sample_period", t.sample_period);
        c.positive("timing.duration", t.duration);
        c.check(t.plant_substeps >= 1 && t.plant_substeps <= 10_000, "timing.plant_substeps", t.plant_substeps, "must be 1..=10000");
        if t.sample_period > 0.0 && t.duration > 0.0 {
            c.check(t.duration / t.sample_period <= 1e7, "timing.duration", t.duration, "duration / sample_period must be at most 1e7 samples");
        }
        c.positive("limits.max_abs_position", self.guard.max_abs_position);
        c.positive("limits.max_abs_velocity", self.guard.max_abs_velocity);
        for (field, lim) in [("torque_limit", &self.torque_limit), ("torque_rate_limit", &self.torque_rate_limit)] {
            if let Some(lim) = lim {
                if c.joints(field, lim.len()) {
                    for (i, v) in lim.iter().enumerate() {
                        c.positive(&format!("{field}[{i}]"), *v);
                    }
                }
            }
        }
        if let Some(nz) = &self.noise {
            for (field, v) in [("noise.position_std", &nz.position_std), ("noise.velocity_std", &nz.velocity_std)] {
                if c.joints(field, v.len()) {
                    for (i, x) in v.iter().enumerate() {
                        c.non_negative(&format!("{field}[{i}]"), *x);
                    }
                }
            }
        }
        if let Some(p) = &self.plant {
            validate_plant(p, &mut c);
        }
        if let Some(u) = &self.uncertainty {
            validate_declared_uncertainty(u, &mut c);
        }
        c.check(
            self.detection.threshold_mode.is_fixed() || self.uncertainty.is_some(),
            "detection.threshold_mode",
            "\"adaptive\"",
            "needs an [uncertainty] section declaring what the model may get wrong (damping, frictionloss, armature_error, payload, actuation_delay)",
        );
        self.validate_observers(&mut c);
        self.validate_controllers(&mut c);
        if c.joints("detection.threshold", self.detection.threshold.len()) {
            for (i, v) in self.detection.threshold.iter().enumerate() {
                c.positive(&format!("detection.threshold[{i}]"), *v);
            }
        }
        c.non_negative("detection.dwell", self.detection.dwell);
        c.positive("detection.identification_window", self.detection.identification_window);
        c.positive("detection.identification_nuisance_window", self.detection.identification_nuisance_window);
        c.positive("detection.identification_correlation_time", self.detection.identification_correlation_time);
        c.non_negative("detection.identification_settle", self.detection.identification_settle);
        let p = self.detection.identification_error_probability;
        c.check(p > 0.0 && p < 0.5, "detection.identification_error_probability", p.to_string(), "must lie in (0, 0.5)");
        self.validate_sensor(&mut c);
        c.positive("online.sensor_velocity_jump", self.online.sensor_velocity_jump);
        let (w, h) = (self.online.reconstruction_bandwidth, self.timing.sample_period);
        c.check(w.is_finite() && w > 0.0 && w * h <= 0.5, "online.reconstruction_bandwidth", w, &format!("must be > 0 and at most 0.5 / timing.sample_period = {} rad/s (the tracking loop's sampled stability)", 0.5 / h));
        c.positive("online.reconstruction_model_horizon", self.online.reconstruction_model_horizon);
        let o = &self.online;
        c.check(o.time_scaling_margin.is_finite() && o.time_scaling_margin > 0.0 && o.time_scaling_margin <= 1.0, "online.time_scaling_margin", o.time_scaling_margin, "must lie in (0, 1]: the share of each torque limit the scaled reference may use");
        c.positive("online.time_scaling_rate", o.time_scaling_rate);
        c.check(o.time_scaling_min_speed.is_finite() && o.time_scaling_min_speed > 0.0 && o.time_scaling_min_speed < 1.0, "online.time_scaling_min_speed", o.time_scaling_min_speed, "must lie in (0, 1)");
        c.positive("online.time_scaling_lookahead", o.time_scaling_lookahead);
        if !o.time_scaling.is_off() && self.torque_limit.is_none() {
            c.check(false, "online.time_scaling", "\"dynamic\"", "needs torque_limit: the scaling slows the reference until its torque fits those limits");
        }
        c.check(!self.windows.is_empty(), "windows", "[]", "must list at least one [start, end] window");
        for (i, w) in self.windows.iter().enumerate() {
            c.check(w[0].is_finite() && w[1].is_finite() && w[0] < w[1], format!("windows[{i}]"), format!("[{}, {}]", w[0], w[1]), "must be [start, end] with start < end");
        }
        if c.errors.is_empty() {
            Ok(())
        } else {
            Err(ScenarioError::Invalid { scenario: self.name.clone(), errors: c.errors })
        }
    }

    fn validate_sensor(&self, c: &mut Checker) {
        for (i, f) in self.sensor_faults.iter().enumerate() {
            let p = format!("sensor_faults[{i}]");
            c.joint_number(format!("{p}.joint"), f.joint);
            c.non_negative(&format!("{p}.onset"), f.onset);
            match f.kind {
                SensorFaultKind::Bias { value } => c.finite(&format!("{p}.value"), value),
                SensorFaultKind::Stuck => {}
                SensorFaultKind::Drift { rate } => c.finite(&format!("{p}.rate"), rate),
                SensorFaultKind::Scale { factor } => c.above(&format!("{p}.factor"), factor, -1.0, "the measured q = (1 + factor) q must keep its sign"),
                SensorFaultKind::Dropout { duration } => c.positive(&format!("{p}.duration"), duration),
                SensorFaultKind::VelocityNoise { std, duration, .. } => {
                    c.non_negative(&format!("{p}.std"), std);
                    c.positive(&format!("{p}.duration"), duration);
                }
            }
        }
        let (w, h) = (self.detection.sensor_window, self.timing.sample_period);
        c.check(w.is_finite() && w >= h && w <= MAX_SENSOR_WINDOW, "detection.sensor_window", w, &format!("must lie in [timing.sample_period = {h}, {MAX_SENSOR_WINDOW}] s"));
        c.positive("detection.sensor_threshold", self.detection.sensor_threshold);
    }

    fn validate_trajectory(&self, c: &mut Checker) {
        match &self.trajectory {
            TrajectorySpec::Harmonic { omega, joints } => {
                c.finite("trajectory.omega", *omega);
                c.joints("trajectory.joints", joints.len());
                for (i, j) in joints.iter().enumerate() {
                    for (k, v) in [("cos_amp", j.cos_amp), ("sin_amp", j.sin_amp), ("phase", j.phase), ("offset", j.offset)] {
                        c.finite(&format!("trajectory.joints[{i}].{k}"), v);
                    }
                }
            }
            TrajectorySpec::Sines { joints } => {
                c.joints("trajectory.joints", joints.len());
                for (i, j) in joints.iter().enumerate() {
                    c.finite(&format!("trajectory.joints[{i}].offset"), j.offset);
                    for (k, t) in j.terms.iter().enumerate() {
                        for (name, v) in [("amplitude", t.amplitude), ("omega", t.omega), ("phase", t.phase)] {
                            c.finite(&format!("trajectory.joints[{i}].terms[{k}].{name}"), v);
                        }
                    }
                }
            }
            TrajectorySpec::Quintic { start, goal, t0, duration } => {
                if c.joints("trajectory.start", start.len()) {
                    c.finite_all("trajectory.start", start);
                }
                if c.joints("trajectory.goal", goal.len()) {
                    c.finite_all("trajectory.goal", goal);
                }
                c.non_negative("trajectory.t0", *t0);
                c.positive("trajectory.duration", *duration);
            }
        }
    }

    fn validate_uncertainty(&self, c: &mut Checker) {
        for (i, f) in self.faults.iter().enumerate() {
            let p = format!("faults[{i}]");
            c.joint_number(format!("{p}.joint"), f.joint);
            c.non_negative(&format!("{p}.onset"), f.profile.onset);
            match f.profile.ramp {
                None => {
                    let rate = f.profile.rate;
                    c.check(rate.is_finite() && rate > 0.0, format!("{p}.rate"), rate, "must be a finite number > 0 (1/s, the profile (4)); or give ramp (s, a linear rise; 0 is a step) instead")
                }
                Some(ramp) => {
                    c.check(ramp.is_finite() && ramp >= 0.0, format!("{p}.ramp"), ramp, "must be a finite number >= 0 (s; 0 is a step)");
                    c.check(f.profile.rate == 0.0, format!("{p}.rate"), f.profile.rate, "give either rate (the profile (4)) or ramp, not both");
                }
            }
            match &f.kind {
                FaultKind::Additive { signal } | FaultKind::AdditiveTorque { signal } => {
                    c.finite(&format!("{p}.signal.offset"), signal.offset);
                    for (k, t) in signal.terms.iter().enumerate() {
                        for (name, v) in [("sin", t.sin), ("cos", t.cos), ("omega", t.omega)] {
                            c.finite(&format!("{p}.signal.terms[{k}].{name}"), v);
                        }
                    }
                }
                FaultKind::LossOfEffectiveness { c: cc } => c.check((0.0..=1.0).contains(cc), format!("{p}.c"), cc, "a loss of effectiveness must lie in [0, 1]"),
                FaultKind::LiteralTorqueProportional { c: cc } => c.finite(&format!("{p}.c"), *cc),
            }
        }
        if let Some(fr) = &self.friction {
            c.joints("friction", fr.len());
            for (i, f) in fr.iter().enumerate() {
                c.joint_number(format!("friction[{i}].position_joint"), f.position_joint);
                for (k, v) in [("viscous", f.viscous), ("position_amplitude", f.position_amplitude), ("position_frequency", f.position_frequency), ("velocity_sine", f.velocity_sine)] {
                    c.finite(&format!("friction[{i}].{k}"), v);
                }
            }
        }
        if let Some(d) = &self.disturbance {
            c.joints("disturbance", d.len());
            for (i, s) in d.iter().enumerate() {
                c.finite(&format!("disturbance[{i}].offset"), s.offset);
                for (k, t) in s.terms.iter().enumerate() {
                    for (name, v) in [("sin", t.sin), ("cos", t.cos), ("omega", t.omega)] {
                        c.finite(&format!("disturbance[{i}].terms[{k}].{name}"), v);
                    }
                }
            }
        }
    }

    fn validate_observers(&self, c: &mut Checker) {
        let o = &self.observers.fxtsmo;
        c.positive("observers.fxtsmo.kappa1", o.kappa1);
        c.positive("observers.fxtsmo.kappa2", o.kappa2);
        c.open_range("observers.fxtsmo.g1", o.g1, 0.0, 1.0);
        c.above("observers.fxtsmo.g2", o.g2, 1.0, "Theorem 1");
        c.non_negative("observers.fxtsmo.eps", o.eps);
        c.positive("observers.fxtsmo.phi_f", o.phi_f);
        c.check((1..=10_000).contains(&o.substeps), "observers.fxtsmo.substeps", o.substeps, "must be 1..=10000");
        let s = &self.observers.fxtsosmo;
        c.positive("observers.fxtsosmo.kappa1", s.kappa1);
        c.positive("observers.fxtsosmo.kappa2", s.kappa2);
        c.positive("observers.fxtsosmo.mu1", s.mu1);
        c.above("observers.fxtsosmo.g2", s.g2, 2.0, "Theorem 2");
        c.check((1..=10_000).contains(&s.substeps), "observers.fxtsosmo.substeps", s.substeps, "must be 1..=10000");
        let k_o = self.observers.momentum.gain;
        let h = self.timing.sample_period;
        c.check(k_o.is_finite() && k_o > 0.0 && k_o * h < 1.0, "observers.momentum.gain", k_o, &format!("must be > 0 and below 1 / sample_period = {} 1/s (the sampled residual decays as (1 - gain h)^k)", 1.0 / h));
        let l = self.observers.ndo.gain;
        c.check(l.is_finite() && l > 0.0 && l * h < 1.0, "observers.ndo.gain", l, &format!("must be > 0 and below 1 / sample_period = {} 1/s (the sampled estimate converges as (1 - gain h)^k)", 1.0 / h));
        for (name, a) in [("fxtsmo", &o.adaptive), ("fxtsosmo", &s.adaptive)] {
            let p = format!("observers.{name}.adaptive");
            c.positive(&format!("{p}.nu0"), a.nu0);
            c.positive(&format!("{p}.nu1"), a.nu1);
            c.positive(&format!("{p}.rho0"), a.rho0);
            c.positive(&format!("{p}.beta"), a.beta);
            c.non_negative(&format!("{p}.delta0"), a.delta0);
            c.positive(&format!("{p}.tau_w"), a.tau_w);
            c.non_negative(&format!("{p}.k_min"), a.k_min);
            c.check(a.k0.is_finite() && a.k0 >= a.k_min, format!("{p}.k0"), a.k0, &format!("must be finite and >= k_min = {}", a.k_min));
            if let Some(m) = a.rho_max {
                c.positive(&format!("{p}.rho_max"), m);
            }
        }
    }

    fn validate_controllers(&self, c: &mut Checker) {
        let k = &self.controllers.ctc;
        c.positive("controllers.ctc.kp", k.kp);
        c.positive("controllers.ctc.kd", k.kd);
        let n = &self.controllers.nftsmc;
        c.positive("controllers.nftsmc.k1", n.k1);
        c.positive("controllers.nftsmc.k2", n.k2);
        c.check(n.p % 2 == 1, "controllers.nftsmc.p", n.p, "must be an odd positive integer");
        c.check(n.q % 2 == 1, "controllers.nftsmc.q", n.q, "must be an odd positive integer");
        let pq = n.p as f64 / n.q.max(1) as f64;
        c.check(pq > 1.0 && pq < 2.0, "controllers.nftsmc.p", n.p, &format!("p/q = {pq} must lie in (1, 2)"));
        c.check(n.lam > pq, "controllers.nftsmc.lam", n.lam, &format!("must be > p/q = {pq}"));
        c.positive("controllers.nftsmc.k", n.k);
        c.positive("controllers.nftsmc.c_s", n.c_s);
        let g = &self.controllers.gfxtsmc;
        c.positive("controllers.gfxtsmc.k1", g.k1);
        c.positive("controllers.gfxtsmc.k2", g.k2);
        c.above("controllers.gfxtsmc.alpha", g.alpha, 1.0, "surface (45)");
        c.open_range("controllers.gfxtsmc.gam", g.gam, 0.5, 1.0);
        c.non_negative("controllers.gfxtsmc.big_gamma", g.big_gamma);
        c.non_negative("controllers.gfxtsmc.a", g.a);
        c.positive("controllers.gfxtsmc.c_s", g.c_s);
        c.positive("controllers.gfxtsmc.lam1", g.lam1);
        c.positive("controllers.gfxtsmc.lam2", g.lam2);
        c.open_range("controllers.gfxtsmc.m1", g.m1, 0.0, 1.0);
        c.above("controllers.gfxtsmc.m2", g.m2, 1.0, "Lemma 3");
        c.positive("controllers.gfxtsmc.t_min", g.t_min);
        let b = &self.controllers.smc;
        c.positive("controllers.smc.lam", b.lam);
        c.positive("controllers.smc.k", b.k);
        c.positive("controllers.smc.phi", b.phi);
        let h = self.timing.sample_period;
        c.check(b.k * h / b.phi < 2.0, "controllers.smc.k", b.k, &format!("must be < 2 phi / sample_period = {}: the sampled boundary layer's pole 1 - h k / phi must lie in (-1, 1)", 2.0 * b.phi / h));
        let st = &self.controllers.stsmc;
        c.positive("controllers.stsmc.lam", st.lam);
        c.positive("controllers.stsmc.k1", st.k1);
        c.positive("controllers.stsmc.k2", st.k2);
        let a = &self.controllers.asmc;
        c.positive("controllers.asmc.lam", a.lam);
        c.positive("controllers.asmc.phi", a.phi);
        c.positive("controllers.asmc.k_bar", a.k_bar);
        c.positive("controllers.asmc.eps", a.eps);
        c.positive("controllers.asmc.mu", a.mu);
        c.check(a.max_gain.is_finite() && a.max_gain >= a.mu, "controllers.asmc.max_gain", a.max_gain, &format!("must be finite and >= mu = {}", a.mu));
        c.check(a.max_gain * h / a.phi < 2.0, "controllers.asmc.max_gain", a.max_gain, &format!("must be < 2 phi / sample_period = {}: the sampled boundary layer's pole 1 - h K / phi must lie in (-1, 1)", 2.0 * a.phi / h));
        c.check(a.k0 >= a.mu && a.k0 <= a.max_gain, "controllers.asmc.k0", a.k0, &format!("must lie in [mu, max_gain] = [{}, {}]", a.mu, a.max_gain));
        let t = &self.controllers.tde;
        c.positive("controllers.tde.kp", t.kp);
        c.positive("controllers.tde.kd", t.kd);
        c.positive("controllers.tde.m_bar_scale", t.m_bar_scale);
        if !t.m_bar.is_empty() && c.joints("controllers.tde.m_bar", t.m_bar.len()) {
            for (i, m) in t.m_bar.iter().enumerate() {
                c.positive(&format!("controllers.tde.m_bar[{i}]"), *m);
            }
        }
        let d = &self.controllers.adrc;
        c.positive("controllers.adrc.omega_c", d.omega_c);
        c.positive("controllers.adrc.omega_o", d.omega_o);
        c.check(d.omega_o * h < 2.0, "controllers.adrc.omega_o", d.omega_o, &format!("must be < 2 / sample_period = {}: the forward-Euler ESO's pole 1 - h omega_o must lie in (-1, 1)", 2.0 / h));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_validate() {
        for name in SCENARIOS {
            Scenario::builtin(name).unwrap().validate().unwrap();
        }
    }

    #[test]
    fn validation_names_every_bad_field() {
        let mut s = Scenario::paper_fault();
        s.controllers.gfxtsmc.gam = 1.2;
        s.timing.sample_period = -1.0;
        s.faults[0].joint = 7;
        s.observers.fxtsosmo.g2 = 1.5;
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("controllers.gfxtsmc.gam = 1.2: must lie in (0.5, 1)"), "{msg}");
        assert!(msg.contains("timing.sample_period = -1"), "{msg}");
        assert!(msg.contains("faults[0].joint = 7: must be a joint number 1..=3"), "{msg}");
        assert!(msg.contains("observers.fxtsosmo.g2 = 1.5: must be > 2 (Theorem 2)"), "{msg}");
    }

    #[test]
    fn the_baselines_bad_gains_are_all_reported() {
        let mut s = Scenario::paper_fault();
        s.controllers.smc.k = 1e4;
        s.controllers.stsmc.k2 = 0.0;
        s.controllers.asmc.k0 = 500.0;
        s.controllers.tde.m_bar = vec![1.0, 2.0];
        s.controllers.adrc.omega_o = 3000.0;
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("controllers.smc.k = 10000: must be < 2 phi / sample_period = 1000"), "{msg}");
        assert!(msg.contains("controllers.stsmc.k2 = 0: must be a finite number > 0"), "{msg}");
        assert!(msg.contains("controllers.asmc.k0 = 500: must lie in [mu, max_gain] = [1, 250]"), "{msg}");
        assert!(msg.contains("controllers.tde.m_bar = 2 entries: must have 3 entries, one per joint"), "{msg}");
        assert!(msg.contains("controllers.adrc.omega_o = 3000: must be < 2 / sample_period = 2000"), "{msg}");
        s = Scenario::paper_fault();
        s.controllers.tde.m_bar = vec![1.0, -2.0, f64::NAN];
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("controllers.tde.m_bar[1] = -2") && msg.contains("controllers.tde.m_bar[2] = NaN"), "{msg}");
    }

    #[test]
    fn bad_torque_and_rate_limits_are_all_reported() {
        let mut s = Scenario::paper_fault();
        s.torque_limit = Some(vec![100.0, 0.0, 50.0]);
        s.torque_rate_limit = Some(vec![1e3, -5.0]);
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("torque_limit[1] = 0: must be a finite number > 0"), "{msg}");
        assert!(msg.contains("torque_rate_limit = 2 entries: must have 3 entries, one per joint"), "{msg}");
        s.torque_rate_limit = Some(vec![1e3, -5.0, f64::INFINITY]);
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("torque_limit[1] = 0") && msg.contains("torque_rate_limit[1] = -5: must be a finite number > 0"), "{msg}");
        assert!(msg.contains("torque_rate_limit[2] = inf"), "{msg}");
    }
}
