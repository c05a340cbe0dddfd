//! `ftc robustness`: the paper's own future work (section 6) as one study. CTC, NFTSMC and
//! GFxTSMC on `paper-fault` under torque limits at fractions of the peak torque GFxTSMC demands
//! there, with the observers fed the applied or the commanded torque; then each sensor fault
//! kind on joint 2 at 15 s, alone and with the paper's actuator faults, without and with the
//! online block's sensor-fault accommodation; then the limits at which every law diverges with
//! the reference time-scaled to them (`online::time_scaling`).

mod cases;
mod table;

use std::path::Path;

use ftc_core::metrics::{RunMetrics, TimeScalingMetrics};
use ftc_core::online::ReconstructedChannel;
use ftc_core::scenario::Scenario;
use rayon::prelude::*;
use serde::Serialize;

use crate::{output, Error};

pub use cases::{Case, CONTROLLERS, LIMIT_FRACTIONS, SCALED_FRACTIONS, SENSOR_FAULTS};
pub use table::{csv, markdown};

/// Case groups, selectable with `--group`.
pub const GROUPS: [&str; 4] = ["limits", "sensor", "accommodation", "degradation"];

/// The observer whose detection the study reports for every controller (GFxTSMC's driver, a
/// monitor of CTC and NFTSMC), so that detection is compared on the same residual.
pub const REPORTED_OBSERVER: &str = "fxtsosmo";

/// One case's entry of `study.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Record {
    /// The control law.
    pub controller: String,
    /// The case's name.
    pub case: String,
    /// `limits`, `sensor`, `accommodation` or `degradation`.
    pub group: &'static str,
    /// Torque limit as a fraction of GFxTSMC's unlimited peak per joint (None: unlimited).
    pub limit_fraction: Option<f64>,
    /// `applied` or `commanded` (what the observers are fed).
    pub observer_torque: String,
    /// The sensor fault kind on joint 2 (None: no sensor fault).
    pub sensor_fault: Option<String>,
    /// The paper's actuator faults (59) are present.
    pub actuator_faults: bool,
    /// The online block reconstructs a bad sensor channel.
    pub accommodation: bool,
    /// The reference is time-scaled to the limits.
    pub time_scaling: bool,
    /// How it was slowed (path time reached, slowest speed, the stop); None: not scaled.
    pub scaling: Option<TimeScalingMetrics>,
    /// Per joint, the channels last reconstructed (`position`, `velocity`, `both`; None: none).
    pub reconstructed: Vec<Option<ReconstructedChannel>>,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Time of its last sample, s.
    pub t_end: f64,
    /// rad, `[joint][window]`.
    pub tracking_rms: Vec<Vec<Option<f64>>>,
    /// N m per joint.
    pub torque_max: Vec<f64>,
    /// RMS of tau_k - tau_(k-1), N m, per joint.
    pub torque_chatter: Vec<f64>,
    /// `detection` of metrics.json for the reported observer (times, false alarms, kinds).
    pub detection: serde_json::Value,
    /// First alarm of the sensor-consistency residual per joint, s.
    pub sensor_alarm: Vec<Option<f64>>,
    /// Why the run stopped, if it did.
    pub stop: Option<String>,
}

fn record(case: &Case, m: &RunMetrics) -> Record {
    Record {
        controller: case.controller.to_string(),
        case: case.name.clone(),
        group: case.group,
        limit_fraction: case.limit_fraction,
        observer_torque: case.observer_torque.to_string(),
        sensor_fault: case.sensor_fault.map(str::to_string),
        actuator_faults: case.actuator_faults,
        accommodation: case.accommodation,
        time_scaling: case.time_scaling,
        scaling: m.time_scaling,
        reconstructed: if m.sensor_detection.reconstructed.is_empty() { vec![None; m.sensor_detection.time.len()] } else { m.sensor_detection.reconstructed.clone() },
        completed: m.completed,
        t_end: m.t_end,
        tracking_rms: m.tracking_rms.clone(),
        torque_max: m.torque_max.clone(),
        torque_chatter: m.torque_chatter.clone(),
        detection: m.detection.get(REPORTED_OBSERVER).map_or(serde_json::Value::Null, |d| serde_json::to_value(d).unwrap_or_default()),
        sensor_alarm: m.sensor_detection.time.clone(),
        stop: m.stop.as_ref().map(|s| s.message.clone()),
    }
}

/// The metrics of every case, in case order whatever the thread count.
fn run_cases(cases: &[Case]) -> Result<Vec<RunMetrics>, Error> {
    for c in cases {
        c.scenario.validate().map_err(|e| Error::Input(format!("case {} / {}: {e}", c.controller, c.name)))?;
    }
    cases.par_iter().map(|c| c.job().metrics()).collect()
}

/// What the study found, as written to `study.json`.
#[derive(Serialize)]
pub struct Study {
    /// Version of the file's layout (2: `accommodation` and `reconstructed` per case; 3:
    /// `time_scaling` and `scaling`).
    pub schema: u32,
    /// The base scenario (`paper-fault`).
    pub scenario: String,
    /// GFxTSMC's peak |tau| per joint on the unlimited paper-fault, N m: what the fractions scale.
    pub peak_torque: Vec<f64>,
    /// The metric windows [start, end), s.
    pub windows: Vec<[f64; 2]>,
    /// One record per case, in the study's order.
    pub cases: Vec<Record>,
}

/// Runs the study's cases of `groups` (all if empty; `duration` shortens every run) and
/// returns it.
pub fn study(groups: &[String], duration: Option<f64>) -> Result<Study, Error> {
    let mut base = Scenario::paper_fault();
    if let Some(d) = duration {
        base.timing.duration = d;
        base.windows.retain(|w| w[0] < d);
        for w in &mut base.windows {
            w[1] = w[1].min(d);
        }
    }
    // Beside the scenario's windows, one from the sensor faults' onset to the end: the
    // accommodation's targets are stated over it.
    let end = base.timing.duration;
    if cases::SENSOR_ONSET < end {
        base.windows.push([cases::SENSOR_ONSET, end]);
    }
    let unlimited = Case::unlimited(&base, "gfxtsmc", "applied");
    let peak = run_cases(std::slice::from_ref(&unlimited))?.remove(0).torque_max;
    let cases = cases::all(&base, &peak, groups)?;
    let metrics = run_cases(&cases)?;
    let records = cases.iter().zip(&metrics).map(|(c, m)| record(c, m)).collect();
    Ok(Study { schema: 3, scenario: base.name.clone(), peak_torque: peak, windows: base.windows.clone(), cases: records })
}

/// Writes study.json, study.csv and study.md of `s` into `out` (made and checked first by
/// [`crate::output::prepare_dir`]).
pub fn write(s: &Study, out: &Path) -> Result<(), Error> {
    let write = |name: &str, text: String| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(Error::io("write", &path))
    };
    write("study.json", serde_json::to_string_pretty(s).map_err(|e| Error::Input(e.to_string()))? + "\n")?;
    write("study.csv", table::csv(s))?;
    write("study.md", table::markdown(s))
}

/// Checks `out` can be written, before the study runs.
pub fn prepare(out: &Path) -> Result<(), Error> {
    Ok(output::prepare_dir(out)?)
}
