//! The benchmark's figure per arm: each law's tracking after the faults under each condition,
//! with the given gains (filled) and the tuned ones (rings), on a log axis; a run that stopped
//! has no point.

use std::path::{Path, PathBuf};

use ftc_run::benchmark::{file_stem, Report, RunRecord};

use crate::plot;
use crate::robustness::{Chart, Series};
use crate::theme::{self, SERIES};
use crate::FigureError;

/// The run's mean tracking after the faults where a log axis can show it.
fn tracking(r: &RunRecord) -> Option<f64> {
    r.mean_tracking().filter(|x| x.is_finite() && *x > 0.0)
}

/// The series of one arm: a colour per condition, filled for the given gains, rings for the
/// tuned; each condition's points shifted a little along x so that they do not cover each other.
fn arm_series(r: &Report, arm: &str) -> Vec<Series> {
    let n = r.conditions.len() as f64;
    let mut out = Vec::new();
    for (c, (condition, _)) in r.conditions.iter().enumerate() {
        let shift = 0.5 * (c as f64 - (n - 1.0) / 2.0) / n.max(1.0);
        for (gains, filled) in [("given", true), ("tuned", false)] {
            let pts: Vec<(f64, f64)> = r
                .runs
                .iter()
                .filter(|x| x.arm == arm && &x.condition == condition && x.gains == gains)
                .filter_map(|x| Some((r.laws.iter().position(|l| *l == x.law)? as f64 + shift, tracking(x)?)))
                .collect();
            if !pts.is_empty() || gains == "given" {
                out.push((format!("{condition}, {gains} gains"), SERIES[c % SERIES.len()], filled, pts));
            }
        }
    }
    out
}

/// Writes `benchmark_ARM` (SVG and PNG) into `dir` for every arm; returns the paths.
pub fn render(r: &Report, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    theme::ensure_font()?;
    let mut written = Vec::new();
    for arm in &r.arms {
        let title = format!("{} ({} joints): tracking after the faults; no point: the run stopped", arm.name, arm.joints);
        let chart = Chart { title: &title, y_desc: "tracking RMS of the last window, mean over joints (rad)".into(), labels: r.laws.clone(), series: arm_series(r, &arm.name), lines: false };
        written.extend(plot::write(&chart, dir, &format!("benchmark_{}", file_stem(&arm.name)))?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;
    use ftc_run::benchmark::{Options, CONDITIONS};
    use ftc_run::tune::TuneScenario;

    /// A real small report: paper-fault cut to 4 s, two laws, every condition, given gains.
    fn report() -> Report {
        let mut s = ftc_core::scenario::Scenario::paper_fault();
        s.timing.duration = 4.0;
        s.windows = vec![[0.0, 2.0], [2.0, 4.0]];
        for f in &mut s.faults {
            f.profile.onset = 1.0;
        }
        let o = Options { arms: vec![TuneScenario { scenario: s, base_dir: ".".into() }], laws: vec!["ctc".into(), "gfxtsmc".into()], conditions: CONDITIONS.map(String::from).to_vec(), budget: 0, seed: 0, weights: Default::default() };
        ftc_run::benchmark::benchmark(&o, &ftc_run::NoProgress).expect("benchmark")
    }

    #[test]
    fn each_arm_has_a_point_per_completed_run_and_condition() {
        let r = report();
        let series = arm_series(&r, "paper-fault");
        assert_eq!(series.len(), CONDITIONS.len(), "given gains only: one series per condition");
        let points: usize = series.iter().map(|s| s.3.len()).sum();
        assert_eq!(points, r.runs.iter().filter(|x| tracking(x).is_some()).count());
        assert!(points > 0);
        let chart = Chart { title: "synthetic benchmark", y_desc: "y".into(), labels: r.laws.clone(), series, lines: false };
        check::draw(&chart, "benchmark").assert_drawn("benchmark", 1, 0.001, points, &["synthetic benchmark", "gfxtsmc", "friction, given gains"]);
        let dir = check::temp_dir("benchmark");
        let written = render(&r, &dir).expect("render");
        assert_eq!(written.iter().filter_map(|p| p.file_stem()?.to_str()).collect::<Vec<_>>(), ["benchmark_paper-fault", "benchmark_paper-fault"]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
