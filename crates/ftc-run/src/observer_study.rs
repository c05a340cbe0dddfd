//! The observer study (`ftc observer-study`): how the FxTSOSMO vs FxTSMO + LPF comparison of
//! Fig. 2 moves with the filter constant phi_f and the observers' Euler sub-steps (SPEC
//! section 7 asks for this).

use std::path::{Path, PathBuf};

use ftc_core::scenario::{RunSpec, Scenario};
use serde::Serialize;

use crate::jobs::{self, Job, RunOutput};
use crate::{output, Error};

/// The filter constants phi_f of the FxTSMO + LPF tried, s.
pub const PHI_F: [f64; 6] = [0.002, 0.005, 0.01, 0.02, 0.05, 0.1];
/// The Euler sub-steps of both observers tried.
pub const SUBSTEPS: [usize; 6] = [1, 2, 5, 10, 20, 50];

/// One run of the study.
#[derive(Serialize)]
pub struct Case {
    /// `phi_f=..` or `substeps=..`.
    pub id: String,
    /// The FxTSMO's filter constant, s.
    pub phi_f: f64,
    /// The observers' Euler sub-steps.
    pub substeps: usize,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Time of its last sample, s.
    pub t_end: f64,
    /// rad/s^2, observer -> `[joint][window]`.
    pub estimation_rms: std::collections::BTreeMap<String, Vec<Vec<Option<f64>>>>,
    /// rad, `[joint][window]`, of the closed loop driven by the FxTSOSMO.
    pub tracking_rms: Vec<Vec<Option<f64>>>,
}

fn jobs() -> Vec<Job> {
    let spec = |id: String| RunSpec { id, scenario: "paper-fault".into(), controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec!["fxtsmo".into()] };
    let mut jobs = Vec::new();
    for phi in PHI_F {
        let mut s = Scenario::paper_fault();
        s.observers.fxtsmo.phi_f = phi;
        jobs.push(Job::builtin(spec(format!("phi_f={phi}")), s));
    }
    for n in SUBSTEPS {
        let mut s = Scenario::paper_fault();
        s.observers.fxtsmo.substeps = n;
        s.observers.fxtsosmo.substeps = n;
        jobs.push(Job::builtin(spec(format!("substeps={n}")), s));
    }
    jobs
}

fn case(r: &RunOutput) -> Case {
    Case {
        id: r.spec.id.clone(),
        phi_f: r.scenario.observers.fxtsmo.phi_f,
        substeps: r.scenario.observers.fxtsosmo.substeps,
        completed: r.record.metrics.completed,
        t_end: r.record.metrics.t_end,
        estimation_rms: r.record.metrics.estimation_rms.clone(),
        tracking_rms: r.record.metrics.tracking_rms.clone(),
    }
}

/// Mean over joints of the RMS in one window, or None if any joint lacks it.
fn mean_over_joints(v: &[Vec<Option<f64>>], w: usize) -> Option<f64> {
    let vals: Option<Vec<f64>> = v.iter().map(|j| j.get(w).copied().flatten()).collect();
    vals.map(|x| x.iter().sum::<f64>() / x.len() as f64)
}

/// Runs the study's cases (in parallel) and writes `out`/observer_study.json; returns the cases
/// and the file's path.
pub fn run(out: &Path) -> Result<(Vec<Case>, PathBuf), Error> {
    output::prepare_dir(out)?;
    let runs = jobs::run_all(jobs())?;
    let cases: Vec<Case> = runs.iter().map(case).collect();
    let path = out.join("observer_study.json");
    let text = serde_json::to_string_pretty(&serde_json::json!({"schema": 1, "scenario": "paper-fault", "cases": cases})).map_err(|e| Error::Input(e.to_string()))?;
    std::fs::write(&path, text + "\n").map_err(Error::io("write", &path))?;
    Ok((cases, path))
}

/// What `ftc observer-study` prints: the estimation RMS of both observers per case.
pub fn table(cases: &[Case]) -> String {
    let mut out = String::from("Estimation RMS [rad/s^2], mean over joints, windows 10-20 s / 20-40 s (paper-fault, GFxTSMC driven by FxTSOSMO)\n");
    out += &format!("{:<14} {:>21} {:>21} {:>10}\n", "case", "FxTSOSMO xi", "FxTSMO + LPF", "completed");
    let cell = |c: &Case, o: &str| {
        let e = &c.estimation_rms[o];
        let f = |w| mean_over_joints(e, w).map_or("-".to_string(), |v| format!("{v:.3}"));
        format!("{:>10} {:>10}", f(1), f(2))
    };
    for c in cases {
        out += &format!("{:<14} {} {} {:>10}\n", c.id, cell(c, "fxtsosmo"), cell(c, "fxtsmo"), c.completed);
    }
    out
}
