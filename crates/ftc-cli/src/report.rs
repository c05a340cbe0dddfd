//! What `ftc paper` prints, and the bridge to the figure module.

use std::path::Path;

use crate::figures::{render_paper_figures, render_run_figures, FigureError, FigureRun};
use crate::runner::RunOutput;

pub fn print_table(runs: &[RunOutput]) {
    let windows = runs.first().map(|r| r.metrics.windows.clone()).unwrap_or_default();
    let heads: Vec<String> = windows.iter().map(|w| format!("{}-{} s", w[0], w[1])).collect();
    println!("RMS joint tracking error [rad] per window");
    println!("{:<24} {:>5} {}", "run", "joint", heads.iter().map(|h| format!("{h:>11}")).collect::<String>());
    for r in runs {
        for (j, row) in r.metrics.tracking_rms.iter().enumerate() {
            let cells: String = row.iter().map(|v| v.map_or(format!("{:>11}", "-"), |x| format!("{x:>11.3e}"))).collect();
            println!("{:<24} {:>5} {}", if j == 0 { r.spec.id.as_str() } else { "" }, j + 1, cells);
        }
        if let Some(s) = &r.metrics.stop {
            println!("{:<24} stopped: {}", "", s.message);
        }
    }
}

/// Figs. 2-11 for the runs present (a figure whose runs are absent is left out).
pub fn figures(runs: &[RunOutput], dir: &Path) -> Result<Vec<std::path::PathBuf>, FigureError> {
    let onsets: Vec<Vec<(usize, f64)>> = runs.iter().map(|r| r.scenario.fault_times().iter().enumerate().filter_map(|(j, t)| t.map(|t| (j, t))).collect()).collect();
    let fig_runs: Vec<FigureRun> = runs
        .iter()
        .zip(&onsets)
        .map(|(r, on)| FigureRun { id: &r.spec.id, controller: &r.spec.controller, scenario: &r.spec.scenario, recording: &r.recording, fault_onsets: on, observers: &r.observers })
        .collect();
    let mut written = render_paper_figures(&fig_runs, dir)?;
    // Runs that are not the paper's (`ftc run`) get figures of their own.
    let paper: Vec<String> = ftc_core::scenario::RunSpec::paper_runs().into_iter().map(|r| r.id).collect();
    for f in fig_runs.iter().filter(|f| !paper.iter().any(|p| p == f.id)) {
        written.extend(render_run_figures(f, dir)?);
    }
    Ok(written)
}
