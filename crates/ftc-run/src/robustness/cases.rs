//! The cases of the study, each a `paper-fault` scenario changed in one respect.

use ftc_core::online::{ObserverTorque, SensorAccommodationMode, TimeScalingMode};
use ftc_core::scenario::{RunSpec, Scenario};

use crate::jobs::Job;
use crate::Error;

/// Torque limits as fractions of GFxTSMC's peak demand on paper-fault.
pub const LIMIT_FRACTIONS: [f64; 3] = [1.0, 0.5, 0.25];

/// Torque limits of the degradation cases, as fractions of the peak: those at which every law
/// diverges without the time scaling.
pub const SCALED_FRACTIONS: [f64; 2] = [0.5, 0.25];

/// Sensor faults on joint 2 from 15 s: name and the `[[sensor_faults]]` table that makes it.
/// Sizes are those an encoder or its interface plausibly gets wrong, each well above the
/// consistency threshold, none so large that a healthy controller could not ride it out.
pub const SENSOR_FAULTS: [(&str, &str); 6] = [
    ("bias", "kind = \"bias\"\nvalue = 0.01"),
    ("stuck", "kind = \"stuck\""),
    ("drift", "kind = \"drift\"\nrate = 0.005"),
    ("scale", "kind = \"scale\"\nfactor = 0.05"),
    ("dropout", "kind = \"dropout\"\nduration = 0.5"),
    ("velocity_noise", "kind = \"velocity_noise\"\nstd = 0.5\nduration = 1.0\nseed = 7"),
];

const SENSOR_JOINT: usize = 2;
/// When every sensor fault of the study starts, s.
pub(super) const SENSOR_ONSET: f64 = 15.0;

/// The laws compared, in the study's order.
pub const CONTROLLERS: [&str; 3] = ["ctc", "nftsmc", "gfxtsmc"];

/// One run of the study.
#[derive(Clone, Debug)]
pub struct Case {
    /// The control law.
    pub controller: &'static str,
    /// The case's name (also its scenario's).
    pub name: String,
    /// `limits`, `sensor`, `accommodation` or `degradation`.
    pub group: &'static str,
    /// Torque limit as a fraction of the peak (None: unlimited).
    pub limit_fraction: Option<f64>,
    /// `applied` or `commanded`.
    pub observer_torque: &'static str,
    /// The sensor fault kind on joint 2, if any.
    pub sensor_fault: Option<&'static str>,
    /// Whether the paper's actuator faults are present.
    pub actuator_faults: bool,
    /// Whether the online block reconstructs a bad sensor channel (`[online] sensor_accommodation`).
    pub accommodation: bool,
    /// Whether the reference is time-scaled to the limits (`[online] time_scaling`).
    pub time_scaling: bool,
    /// The scenario the case runs.
    pub scenario: Scenario,
}

/// GFxTSMC drives with the FxTSOSMO; CTC and NFTSMC carry both observers as monitors, so every
/// controller reports detection from the same FxTSOSMO residual.
fn spec(controller: &str, scenario: &Scenario) -> RunSpec {
    let (observer, monitors) = match controller {
        "gfxtsmc" => (Some("fxtsosmo".to_string()), vec!["fxtsmo".to_string()]),
        _ => (None, vec!["fxtsosmo".to_string(), "fxtsmo".to_string()]),
    };
    RunSpec { id: format!("{}-{controller}", scenario.name), scenario: scenario.name.clone(), controller: controller.into(), observer, monitors }
}

fn observer_torque(name: &str) -> ObserverTorque {
    if name == "commanded" { ObserverTorque::Commanded } else { ObserverTorque::Applied }
}

impl Case {
    /// The job of this case.
    pub fn job(&self) -> Job {
        Job::builtin(spec(self.controller, &self.scenario), self.scenario.clone())
    }

    /// `base` without torque limits, the observers fed `torque`.
    pub fn unlimited(base: &Scenario, controller: &'static str, torque: &'static str) -> Self {
        let mut s = base.clone();
        s.name = format!("unlimited-{torque}");
        s.online.observer_torque = observer_torque(torque);
        Case { controller, name: s.name.clone(), group: "limits", limit_fraction: None, observer_torque: torque, sensor_fault: None, actuator_faults: true, accommodation: false, time_scaling: false, scenario: s }
    }

    fn limited(base: &Scenario, controller: &'static str, fraction: f64, torque: &'static str, peak: &[f64]) -> Self {
        let mut c = Self::unlimited(base, controller, torque);
        c.scenario.torque_limit = Some(peak.iter().map(|p| fraction * p).collect());
        c.scenario.name = format!("limit-{:.0}-{torque}", 100.0 * fraction);
        c.name = c.scenario.name.clone();
        c.limit_fraction = Some(fraction);
        c
    }

    /// The limited case at `fraction` with the reference time-scaled to the limits.
    fn scaled(base: &Scenario, controller: &'static str, fraction: f64, peak: &[f64]) -> Self {
        let mut c = Self::limited(base, controller, fraction, "applied", peak);
        c.scenario.name = format!("scaled-{:.0}", 100.0 * fraction);
        c.name = c.scenario.name.clone();
        c.scenario.online.time_scaling = TimeScalingMode::Dynamic;
        (c.group, c.time_scaling) = ("degradation", true);
        c
    }

    /// The sensor case of `fault` on joint 2 at 15 s (None: no sensor fault), with or without
    /// the actuator faults.
    fn sensor(base: &Scenario, controller: &'static str, fault: Option<(&'static str, &str)>, actuator_faults: bool) -> Result<Self, Error> {
        let mut s = base.clone();
        if !actuator_faults {
            s.faults.clear();
        }
        let name = format!("sensor-{}{}", fault.map_or("none", |f| f.0), if actuator_faults { "+actuator" } else { "" });
        s.name = name.clone();
        let table = fault.map_or(String::new(), |(_, table)| format!("\n[[sensor_faults]]\njoint = {SENSOR_JOINT}\nonset = {SENSOR_ONSET:?}\n{table}\n"));
        let scenario = Scenario::from_toml(&(s.to_toml() + &table), &name).map_err(|e| Error::Input(format!("study case {name}: {e}")))?;
        Ok(Case { controller, name, group: "sensor", limit_fraction: None, observer_torque: "applied", sensor_fault: fault.map(|f| f.0), actuator_faults, accommodation: false, time_scaling: false, scenario })
    }

    /// The sensor case of `fault` (None: the reference run without one) with the
    /// accommodation on.
    fn accommodated(base: &Scenario, controller: &'static str, fault: Option<(&'static str, &str)>, actuator_faults: bool) -> Result<Self, Error> {
        let mut c = Self::sensor(base, controller, fault, actuator_faults)?;
        c.name = c.name.replacen("sensor-", "accommodated-", 1);
        c.scenario.name = c.name.clone();
        c.scenario.online.sensor_accommodation = SensorAccommodationMode::Reconstruct;
        (c.group, c.accommodation) = ("accommodation", true);
        Ok(c)
    }
}

/// The cases of `groups` (all if empty) in the study's order: per controller the unlimited
/// run, the limits, the sensor faults alone and with the actuator faults, then the same with
/// the accommodation on, each set led by its run without a sensor fault, then the limits
/// with the time scaling.
pub fn all(base: &Scenario, peak: &[f64], groups: &[String]) -> Result<Vec<Case>, Error> {
    let want = |g: &str| groups.is_empty() || groups.iter().any(|x| x == g);
    let mut cases = Vec::new();
    for controller in CONTROLLERS {
        if want("limits") {
            // Without a limit the applied torque is the commanded one: one unlimited run.
            cases.push(Case::unlimited(base, controller, "applied"));
            for torque in ["applied", "commanded"] {
                for f in LIMIT_FRACTIONS {
                    cases.push(Case::limited(base, controller, f, torque, peak));
                }
            }
        }
        for actuator_faults in [false, true].into_iter().filter(|_| want("sensor")) {
            for fault in SENSOR_FAULTS {
                cases.push(Case::sensor(base, controller, Some(fault), actuator_faults)?);
            }
        }
        for actuator_faults in [false, true].into_iter().filter(|_| want("accommodation")) {
            for fault in std::iter::once(None).chain(SENSOR_FAULTS.map(Some)) {
                cases.push(Case::accommodated(base, controller, fault, actuator_faults)?);
            }
        }
        for f in SCALED_FRACTIONS.into_iter().filter(|_| want("degradation")) {
            cases.push(Case::scaled(base, controller, f, peak));
        }
    }
    Ok(cases)
}
