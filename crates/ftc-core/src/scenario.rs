//! Scenarios as plain data (section 5 of the paper, SPEC section 2): every default of the spec
//! is a named field here, and `build` turns a scenario into the blocks of one run.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::control::{ComputedTorque, Controller, CtcParams, GfxtsmcParams, NftsmcParams, NonsingularFastTerminalSmc, NonsingularFixedTimeSmc};
use crate::fault::{Fault, FaultKind, Friction, FrictionTerm, TimeProfile, TrigSeries, TrigTerm, Uncertainty};
use crate::observer::{FaultDetector, FixedTimeSlidingModeObserver, FixedTimeSuperTwistingObserver, FxtsmoParams, FxtsosmoParams, Observer};
use crate::plant::{FaultyPlant, JointState};
use crate::robot::Puma560Akb;
use crate::sim::{Limits, ObserverSlot, Role, Timing};
use crate::trajectory::{HarmonicJoint, HarmonicTrajectory};

/// Joints of the paper's arm.
pub const N: usize = 3;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// Common frequency w of (60), rad/s.
    pub omega: f64,
    pub joints: Vec<HarmonicJoint>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialState {
    /// q(0) - q_d(0), rad.
    pub position_offset: Vec<f64>,
    /// q'(0), rad/s.
    pub velocity: Vec<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ObserverConfig {
    pub fxtsmo: FxtsmoParams,
    pub fxtsosmo: FxtsosmoParams,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControllerConfig {
    pub ctc: CtcParams,
    pub nftsmc: NftsmcParams,
    pub gfxtsmc: GfxtsmcParams,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionConfig {
    /// Per joint, rad/s^2 (Remark 3).
    pub threshold: Vec<f64>,
    /// s.
    pub dwell: f64,
}

/// Everything one scenario of section 5 needs. Joint numbers in faults and friction are 1-based.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// Built-in robot model; only `puma560-akb` for now.
    pub robot: String,
    pub trajectory: TrajectorySpec,
    pub initial: InitialState,
    pub faults: Vec<Fault>,
    /// F(q, q') of (61), one term per joint; none if absent.
    pub friction: Option<Vec<FrictionTerm>>,
    /// tau_d(t) of (62), one series per joint, N m.
    pub disturbance: Option<Vec<TrigSeries>>,
    pub timing: Timing,
    pub limits: Limits,
    pub observers: ObserverConfig,
    pub controllers: ControllerConfig,
    pub detection: DetectionConfig,
    /// Metric windows [start, end), s; the last one includes its end.
    pub windows: Vec<[f64; 2]>,
}

/// Names accepted by `--controller`.
pub const CONTROLLERS: [&str; 3] = ["ctc", "nftsmc", "gfxtsmc"];
/// Names accepted by `--observer` / `--monitor`.
pub const OBSERVERS: [&str; 2] = ["fxtsmo", "fxtsosmo"];
/// Built-in scenario names.
pub const SCENARIOS: [&str; 3] = ["paper-fault", "paper-lumped", "paper-fault-literal"];

fn trig(sin: f64, cos: f64, omega: f64) -> TrigTerm {
    TrigTerm { sin, cos, omega }
}

fn fault(joint: usize, onset: f64, kind: FaultKind) -> Fault {
    Fault { joint, profile: TimeProfile { onset, rate: 10.0 }, kind }
}

impl Scenario {
    /// The built-in scenario of that name, or None.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "paper-fault" => Some(Self::paper_fault()),
            "paper-lumped" => Some(Self::paper_lumped()),
            "paper-fault-literal" => Some(Self::paper_fault_literal()),
            _ => None,
        }
    }

    fn paper_base(name: &str, description: &str, faults: Vec<Fault>, threshold: f64) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            robot: "puma560-akb".into(),
            trajectory: TrajectorySpec {
                omega: PI / 5.0,
                joints: vec![
                    HarmonicJoint { cos_amp: 1.0, sin_amp: 0.0, phase: 0.0, offset: -1.0 },
                    HarmonicJoint { cos_amp: 1.0, sin_amp: 0.0, phase: FRAC_PI_2, offset: 0.0 },
                    HarmonicJoint { cos_amp: 0.0, sin_amp: 1.0, phase: FRAC_PI_2, offset: -1.0 },
                ],
            },
            initial: InitialState { position_offset: vec![0.1, -0.1, 0.1], velocity: vec![0.0; N] },
            faults,
            friction: None,
            disturbance: None,
            timing: Timing::default(),
            limits: Limits::default(),
            observers: ObserverConfig::default(),
            controllers: ControllerConfig::default(),
            detection: DetectionConfig { threshold: vec![threshold; N], dwell: 0.02 },
            windows: vec![[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]],
        }
    }

    fn joint1_fault() -> Fault {
        let signal = TrigSeries { offset: 0.0, terms: vec![trig(9.0, 0.0, 0.5), trig(0.0, 8.5, 0.5), trig(0.0, 12.0, 0.5)] };
        fault(1, 10.0, FaultKind::Additive { signal })
    }

    /// (59): additive fault on joint 1, loss of effectiveness on joints 2 and 3.
    pub fn paper_fault() -> Self {
        let faults = vec![
            Self::joint1_fault(),
            fault(2, 20.0, FaultKind::LossOfEffectiveness { c: 0.5 }),
            fault(3, 20.0, FaultKind::LossOfEffectiveness { c: 0.35 }),
        ];
        Self::paper_base("paper-fault", "Faults (59), no friction, no disturbance (paper Figs. 2-8)", faults, 2.0)
    }

    /// (59) with -c tau added to the acceleration as (1) prints it (SPEC erratum): diverges.
    pub fn paper_fault_literal() -> Self {
        let faults = vec![
            Self::joint1_fault(),
            fault(2, 20.0, FaultKind::LiteralTorqueProportional { c: 0.5 }),
            fault(3, 20.0, FaultKind::LiteralTorqueProportional { c: 0.35 }),
        ];
        Self::paper_base("paper-fault-literal", "Faults (59) read literally as accelerations -c tau; expected to diverge near 20.2-20.7 s", faults, 2.0)
    }

    /// (61)-(63): friction, disturbance and 70 % loss of effectiveness on every joint.
    pub fn paper_lumped() -> Self {
        let faults = (1..=N).map(|j| fault(j, if j == 1 { 10.0 } else { 20.0 }, FaultKind::LossOfEffectiveness { c: 0.7 })).collect();
        let mut s = Self::paper_base("paper-lumped", "Friction (61), disturbance (62), faults (63) (paper Figs. 9-10)", faults, 5.0);
        let fr = |viscous, position_amplitude, position_frequency, position_joint, velocity_sine| FrictionTerm { viscous, position_amplitude, position_frequency, position_joint, velocity_sine };
        s.friction = Some(vec![fr(1.5, 1.0, 3.0, 1, 1.5), fr(1.5, -2.0, 2.0, 1, 1.3), fr(-1.2, -2.0, 1.0, 3, 1.13)]);
        // sin t cos t = sin(2t)/2 and cos^2 t = (1 + cos 2t)/2.
        s.disturbance = Some(vec![
            TrigSeries { offset: 0.0, terms: vec![trig(0.0, 2.4, 1.0), trig(0.75, 0.0, 2.0)] },
            TrigSeries { offset: 0.75, terms: vec![trig(0.0, 0.75, 2.0), trig(0.0, 3.0, 1.0)] },
            TrigSeries { offset: 0.0, terms: vec![trig(2.5, 0.0, 1.0), trig(-1.1, 0.0, 2.0)] },
        ]);
        s
    }
}

/// A scenario, a named field and what was wrong with its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {allowed}")]
pub struct FieldError {
    pub field: String,
    pub value: String,
    pub allowed: String,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    #[error("scenario '{scenario}' is invalid:\n{}", .errors.iter().map(|e| format!("  - {e}")).collect::<Vec<_>>().join("\n"))]
    Invalid { scenario: String, errors: Vec<FieldError> },
    #[error("unknown {what} '{name}'; valid names: {}", .valid.join(", "))]
    UnknownName { what: &'static str, name: String, valid: Vec<&'static str> },
    #[error("{0}")]
    Combination(String),
}

struct Checker {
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
    fn finite(&mut self, field: &str, v: f64) {
        self.check(v.is_finite(), field, v, "must be finite");
    }
    fn len(&mut self, field: &str, n: usize) {
        self.check(n == N, field, format!("{n} entries"), &format!("must have {N} entries, one per joint"));
    }
}

impl Scenario {
    /// Every value checked against its range; all problems reported at once.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let mut c = Checker { errors: Vec::new() };
        c.check(self.robot == "puma560-akb", "robot", &self.robot, "must be 'puma560-akb'");
        c.finite("trajectory.omega", self.trajectory.omega);
        c.len("trajectory.joints", self.trajectory.joints.len());
        for (i, j) in self.trajectory.joints.iter().enumerate() {
            for (k, v) in [("cos_amp", j.cos_amp), ("sin_amp", j.sin_amp), ("phase", j.phase), ("offset", j.offset)] {
                c.finite(&format!("trajectory.joints[{i}].{k}"), v);
            }
        }
        c.len("initial.position_offset", self.initial.position_offset.len());
        c.len("initial.velocity", self.initial.velocity.len());
        for (i, v) in self.initial.position_offset.iter().chain(&self.initial.velocity).enumerate() {
            c.finite(&format!("initial[{i}]"), *v);
        }
        for (i, f) in self.faults.iter().enumerate() {
            let p = format!("faults[{i}]");
            c.check((1..=N).contains(&f.joint), format!("{p}.joint"), f.joint, &format!("must be a joint number 1..={N}"));
            c.non_negative(&format!("{p}.profile.onset"), f.profile.onset);
            c.positive(&format!("{p}.profile.rate"), f.profile.rate);
            match &f.kind {
                FaultKind::Additive { signal } => {
                    c.finite(&format!("{p}.signal.offset"), signal.offset);
                    for (k, t) in signal.terms.iter().enumerate() {
                        let ok = t.sin.is_finite() && t.cos.is_finite() && t.omega.is_finite();
                        c.check(ok, format!("{p}.signal.terms[{k}]"), format!("{t:?}"), "sin, cos and omega must be finite");
                    }
                }
                FaultKind::LossOfEffectiveness { c: cc } => c.check((0.0..=1.0).contains(cc), format!("{p}.c"), cc, "loss of effectiveness must lie in [0, 1]"),
                FaultKind::LiteralTorqueProportional { c: cc } => c.finite(&format!("{p}.c"), *cc),
            }
        }
        if let Some(fr) = &self.friction {
            c.len("friction", fr.len());
            for (i, f) in fr.iter().enumerate() {
                c.check((1..=N).contains(&f.position_joint), format!("friction[{i}].position_joint"), f.position_joint, &format!("must be a joint number 1..={N}"));
                for (k, v) in [("viscous", f.viscous), ("position_amplitude", f.position_amplitude), ("position_frequency", f.position_frequency), ("velocity_sine", f.velocity_sine)] {
                    c.finite(&format!("friction[{i}].{k}"), v);
                }
            }
        }
        if let Some(d) = &self.disturbance {
            c.len("disturbance", d.len());
        }
        let t = &self.timing;
        c.positive("timing.sample_period", t.sample_period);
        c.positive("timing.duration", t.duration);
        c.check(t.plant_substeps >= 1, "timing.plant_substeps", t.plant_substeps, "must be >= 1");
        if t.sample_period > 0.0 && t.duration > 0.0 {
            let n = t.duration / t.sample_period;
            c.check(n <= 1e8, "timing.duration", t.duration, "duration / sample_period must be <= 1e8 samples");
        }
        c.positive("limits.max_abs_position", self.limits.max_abs_position);
        c.positive("limits.max_abs_velocity", self.limits.max_abs_velocity);
        self.validate_observers(&mut c);
        self.validate_controllers(&mut c);
        c.len("detection.threshold", self.detection.threshold.len());
        for (i, v) in self.detection.threshold.iter().enumerate() {
            c.positive(&format!("detection.threshold[{i}]"), *v);
        }
        c.non_negative("detection.dwell", self.detection.dwell);
        for (i, w) in self.windows.iter().enumerate() {
            c.check(w[0].is_finite() && w[1].is_finite() && w[0] < w[1], format!("windows[{i}]"), format!("[{}, {}]", w[0], w[1]), "must be [start, end] with start < end");
        }
        if c.errors.is_empty() {
            Ok(())
        } else {
            Err(ScenarioError::Invalid { scenario: self.name.clone(), errors: c.errors })
        }
    }

    fn validate_observers(&self, c: &mut Checker) {
        let o = &self.observers.fxtsmo;
        c.positive("observers.fxtsmo.kappa1", o.kappa1);
        c.positive("observers.fxtsmo.kappa2", o.kappa2);
        c.open_range("observers.fxtsmo.g1", o.g1, 0.0, 1.0);
        c.check(o.g2 > 1.0 && o.g2.is_finite(), "observers.fxtsmo.g2", o.g2, "must be > 1 (Theorem 1)");
        c.non_negative("observers.fxtsmo.eps", o.eps);
        c.positive("observers.fxtsmo.phi_f", o.phi_f);
        c.check(o.substeps >= 1, "observers.fxtsmo.substeps", o.substeps, "must be >= 1");
        let s = &self.observers.fxtsosmo;
        c.positive("observers.fxtsosmo.kappa1", s.kappa1);
        c.positive("observers.fxtsosmo.kappa2", s.kappa2);
        c.positive("observers.fxtsosmo.mu1", s.mu1);
        c.check(s.g2 > 2.0 && s.g2.is_finite(), "observers.fxtsosmo.g2", s.g2, "must be > 2 (Theorem 2)");
        c.check(s.substeps >= 1, "observers.fxtsosmo.substeps", s.substeps, "must be >= 1");
        for (name, a) in [("fxtsmo", &o.adaptive), ("fxtsosmo", &s.adaptive)] {
            let p = format!("observers.{name}.adaptive");
            c.positive(&format!("{p}.nu0"), a.nu0);
            c.positive(&format!("{p}.nu1"), a.nu1);
            c.positive(&format!("{p}.rho0"), a.rho0);
            c.positive(&format!("{p}.beta"), a.beta);
            c.non_negative(&format!("{p}.delta0"), a.delta0);
            c.positive(&format!("{p}.tau_w"), a.tau_w);
            c.non_negative(&format!("{p}.k_min"), a.k_min);
            c.check(a.k0.is_finite() && a.k0 >= a.k_min, format!("{p}.k0"), a.k0, "must be finite and >= k_min");
        }
    }

    fn validate_controllers(&self, c: &mut Checker) {
        let k = &self.controllers.ctc;
        c.positive("controllers.ctc.kp", k.kp);
        c.positive("controllers.ctc.kd", k.kd);
        let n = &self.controllers.nftsmc;
        c.positive("controllers.nftsmc.k1", n.k1);
        c.positive("controllers.nftsmc.k2", n.k2);
        c.check(n.p % 2 == 1 && n.q % 2 == 1, "controllers.nftsmc.p/q", format!("{}/{}", n.p, n.q), "p and q must be odd positive integers");
        let pq = n.p as f64 / n.q.max(1) as f64;
        c.open_range("controllers.nftsmc.p/q", pq, 1.0, 2.0);
        c.check(n.lam > pq, "controllers.nftsmc.lam", n.lam, &format!("must be > p/q = {pq}"));
        c.positive("controllers.nftsmc.k", n.k);
        c.positive("controllers.nftsmc.c_s", n.c_s);
        let g = &self.controllers.gfxtsmc;
        c.positive("controllers.gfxtsmc.k1", g.k1);
        c.positive("controllers.gfxtsmc.k2", g.k2);
        c.check(g.alpha > 1.0 && g.alpha.is_finite(), "controllers.gfxtsmc.alpha", g.alpha, "must be > 1 (surface (45))");
        c.open_range("controllers.gfxtsmc.gam", g.gam, 0.5, 1.0);
        c.non_negative("controllers.gfxtsmc.big_gamma", g.big_gamma);
        c.non_negative("controllers.gfxtsmc.a", g.a);
        c.positive("controllers.gfxtsmc.c_s", g.c_s);
        c.positive("controllers.gfxtsmc.lam1", g.lam1);
        c.positive("controllers.gfxtsmc.lam2", g.lam2);
        c.open_range("controllers.gfxtsmc.m1", g.m1, 0.0, 1.0);
        c.check(g.m2 > 1.0 && g.m2.is_finite(), "controllers.gfxtsmc.m2", g.m2, "must be > 1");
        c.positive("controllers.gfxtsmc.t_min", g.t_min);
    }
}

/// What one run drives and watches: a controller, optionally a driving observer, monitors.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunSpec {
    pub id: String,
    pub scenario: String,
    pub controller: String,
    pub observer: Option<String>,
    pub monitors: Vec<String>,
}

impl RunSpec {
    /// The six runs of `ftc paper`.
    pub fn paper_runs() -> Vec<RunSpec> {
        let r = |id: &str, scenario: &str, controller: &str, observer: Option<&str>, monitors: &[&str]| RunSpec {
            id: id.into(),
            scenario: scenario.into(),
            controller: controller.into(),
            observer: observer.map(Into::into),
            monitors: monitors.iter().map(|m| m.to_string()).collect(),
        };
        vec![
            r("fault-ctc", "paper-fault", "ctc", None, &[]),
            r("fault-nftsmc", "paper-fault", "nftsmc", None, &[]),
            r("fault-gfxtsmc", "paper-fault", "gfxtsmc", Some("fxtsosmo"), &["fxtsmo"]),
            r("lumped-nftsmc", "paper-lumped", "nftsmc", None, &[]),
            r("lumped-gfxtsmc", "paper-lumped", "gfxtsmc", Some("fxtsosmo"), &["fxtsmo"]),
            r("fault-literal-gfxtsmc", "paper-fault-literal", "gfxtsmc", Some("fxtsosmo"), &["fxtsmo"]),
        ]
    }
}

/// The blocks of one run, ready for [`crate::sim::simulate`].
pub struct PreparedRun {
    pub plant: FaultyPlant<Puma560Akb, N>,
    pub nominal: Puma560Akb,
    pub trajectory: HarmonicTrajectory<N>,
    pub controller: Box<dyn Controller<N>>,
    pub observers: Vec<ObserverSlot<N>>,
    pub x0: JointState<N>,
    pub timing: Timing,
    pub limits: Limits,
}

fn unknown(what: &'static str, name: &str, valid: &[&'static str]) -> ScenarioError {
    ScenarioError::UnknownName { what, name: name.into(), valid: valid.to_vec() }
}

impl Scenario {
    /// Earliest fault onset per joint (None if the joint never faults).
    pub fn fault_times(&self) -> [Option<f64>; N] {
        let mut t = [None; N];
        for f in &self.faults {
            if (1..=N).contains(&f.joint) {
                let slot: &mut Option<f64> = &mut t[f.joint - 1];
                *slot = Some(slot.map_or(f.profile.onset, |v: f64| v.min(f.profile.onset)));
            }
        }
        t
    }

    fn observer(&self, name: &str) -> Result<Box<dyn Observer<N>>, ScenarioError> {
        match name {
            "fxtsmo" => Ok(Box::new(FixedTimeSlidingModeObserver::<N>::new(self.observers.fxtsmo))),
            "fxtsosmo" => Ok(Box::new(FixedTimeSuperTwistingObserver::<N>::new(self.observers.fxtsosmo))),
            _ => Err(unknown("observer", name, &OBSERVERS)),
        }
    }

    /// Validates the scenario and the combination, then builds every block of the run.
    pub fn build(&self, run: &RunSpec) -> Result<PreparedRun, ScenarioError> {
        self.validate()?;
        let controller: Box<dyn Controller<N>> = match run.controller.as_str() {
            "ctc" => Box::new(ComputedTorque { p: self.controllers.ctc }),
            "nftsmc" => Box::new(NonsingularFastTerminalSmc::new(self.controllers.nftsmc)),
            "gfxtsmc" => Box::new(NonsingularFixedTimeSmc::new(self.controllers.gfxtsmc)),
            other => return Err(unknown("controller", other, &CONTROLLERS)),
        };
        if run.observer.is_some() && !controller.uses_compensation() {
            return Err(ScenarioError::Combination(format!(
                "controller '{}' uses no observer compensation, so no observer can drive it; attach one with --monitor instead",
                run.controller
            )));
        }
        let names: Vec<(&str, Role)> = run.observer.iter().map(|o| (o.as_str(), Role::Driver)).chain(run.monitors.iter().map(|m| (m.as_str(), Role::Monitor))).collect();
        let threshold = SVector::<f64, N>::from_column_slice(&self.detection.threshold);
        let mut observers = Vec::new();
        for (i, (name, role)) in names.iter().enumerate() {
            if names[..i].iter().any(|(n, _)| n == name) {
                return Err(ScenarioError::Combination(format!("observer '{name}' is attached twice; each observer may appear once")));
            }
            let observer = self.observer(name)?;
            observers.push(ObserverSlot { observer, detector: FaultDetector::new(threshold, self.detection.dwell, self.fault_times()), role: *role });
        }

        let mut faults = self.faults.clone();
        for f in &mut faults {
            f.joint -= 1;
        }
        let friction = self.friction.as_ref().map(|fr| Friction {
            joints: std::array::from_fn(|i| FrictionTerm { position_joint: fr[i].position_joint - 1, ..fr[i] }),
        });
        let disturbance = self.disturbance.as_ref().map(|d| std::array::from_fn(|i| d[i].clone()));
        let robot = Puma560Akb::new();
        let plant = FaultyPlant::new(robot.clone(), Uncertainty { faults, friction, disturbance });
        let trajectory = HarmonicTrajectory { omega: self.trajectory.omega, joints: std::array::from_fn(|i| self.trajectory.joints[i]) };
        let r0 = crate::trajectory::Trajectory::at(&trajectory, 0.0);
        let x0 = JointState {
            q: r0.q + SVector::<f64, N>::from_column_slice(&self.initial.position_offset),
            qd: SVector::<f64, N>::from_column_slice(&self.initial.velocity),
        };
        Ok(PreparedRun { plant, nominal: robot, trajectory, controller, observers, x0, timing: self.timing, limits: self.limits })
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
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("controllers.gfxtsmc.gam = 1.2: must lie in (0.5, 1)"), "{msg}");
        assert!(msg.contains("timing.sample_period = -1"), "{msg}");
        assert!(msg.contains("faults[0].joint = 7"), "{msg}");
    }

    #[test]
    fn unknown_names_list_valid_ones() {
        let s = Scenario::paper_fault();
        let mut run = RunSpec::paper_runs()[0].clone();
        run.controller = "pid".into();
        let msg = s.build(&run).err().unwrap().to_string();
        assert!(msg.contains("unknown controller 'pid'") && msg.contains("ctc, nftsmc, gfxtsmc"), "{msg}");
    }
}
