//! The benchmark's verdicts from its runs: the laws ranked by cost in each arm and condition,
//! the wins per law, and the detectors' rates with exact confidence intervals; then the same as
//! CSV and Markdown.

use std::fmt::Write;

use serde::Serialize;

use ftc_core::observer::IdentifiedKind;

use super::{Report, RunRecord};
use crate::evaluate::{clopper_pearson, poisson_rate, spread, Interval, Spread};

/// The confidence of every interval.
pub const CONFIDENCE: f64 = 0.95;

/// One law's place in one arm, condition and gain set.
#[derive(Clone, Debug, Serialize)]
pub struct Place {
    /// The law.
    pub law: String,
    /// Its cost.
    pub cost: f64,
    /// Whether its run completed.
    pub completed: bool,
}

/// The laws of one arm, condition and gain set, best first (ties keep the laws' order).
#[derive(Clone, Debug, Serialize)]
pub struct Ranking {
    /// The arm.
    pub arm: String,
    /// The condition.
    pub condition: String,
    /// `given` or `tuned`.
    pub gains: String,
    /// Best first.
    pub order: Vec<Place>,
    /// GFxTSMC's 1-based place (None: not benchmarked).
    pub gfxtsmc_place: Option<usize>,
    /// The completed run with the lowest mean tracking RMS after the faults: law and rad.
    pub best_tracking: Option<(String, f64)>,
}

/// One law's record over every ranking of a gain set.
#[derive(Clone, Debug, Serialize)]
pub struct Wins {
    /// The law.
    pub law: String,
    /// `given` or `tuned`.
    pub gains: String,
    /// Rankings it leads.
    pub first: usize,
    /// Runs that completed.
    pub completed: usize,
    /// Rankings.
    pub cases: usize,
    /// Its mean place.
    pub mean_place: f64,
}

/// One detector's alarms over every run of an arm and condition (both gain sets, every law).
#[derive(Clone, Debug, Serialize)]
pub struct DetectionRow {
    /// The observer.
    pub detector: String,
    /// The arm.
    pub arm: String,
    /// The condition.
    pub condition: String,
    /// Faulty joints over the runs.
    pub faults: u64,
    /// Of them, alarmed after the onset.
    pub detected: u64,
    /// detected / faults, Clopper-Pearson.
    pub detection_probability: Interval,
    /// Delays of the detected ones, s.
    pub delay: Option<Spread>,
    /// Alarms on joints while healthy.
    pub false_alarms: u64,
    /// Healthy joint time, h.
    pub healthy_joint_hours: f64,
    /// false_alarms / healthy_joint_hours, exact Poisson interval.
    pub false_alarm_rate: Option<Interval>,
    /// Faulty joints whose identified kind at the end is the true one, Clopper-Pearson over
    /// `faults`.
    pub kind_right: Interval,
    /// |identified - true| of the losses identified as losses.
    pub loss_error: Option<Spread>,
}

/// benchmark.json's `summary`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// Per arm, condition and gain set.
    pub rankings: Vec<Ranking>,
    /// Per law and gain set.
    pub wins: Vec<Wins>,
    /// Per detector, arm and condition.
    pub detection: Vec<DetectionRow>,
}

fn keys<'a>(runs: &'a [RunRecord], f: impl Fn(&'a RunRecord) -> &'a str) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for r in runs {
        if !out.contains(&f(r)) {
            out.push(f(r));
        }
    }
    out
}

/// The rankings, wins and detection rows of `runs`.
pub fn summarise(runs: &[RunRecord], laws: &[String]) -> Summary {
    let mut rankings = Vec::new();
    for arm in keys(runs, |r| &r.arm) {
        for condition in keys(runs, |r| &r.condition) {
            for gains in ["given", "tuned"] {
                let mut order: Vec<Place> = runs.iter().filter(|r| r.arm == arm && r.condition == condition && r.gains == gains).map(|r| Place { law: r.law.clone(), cost: r.cost, completed: r.completed }).collect();
                if order.is_empty() {
                    continue;
                }
                // Stable: equal costs keep the laws' order.
                order.sort_by(|a, b| a.cost.total_cmp(&b.cost));
                let gfxtsmc_place = order.iter().position(|p| p.law == "gfxtsmc").map(|i| i + 1);
                let tracked = runs.iter().filter(|r| r.arm == arm && r.condition == condition && r.gains == gains);
                let best_tracking = tracked.filter_map(|r| Some((r.law.clone(), r.mean_tracking()?))).fold(None, |best: Option<(String, f64)>, (l, e)| match best {
                    Some((_, b)) if b <= e => best,
                    _ => Some((l, e)),
                });
                rankings.push(Ranking { arm: arm.into(), condition: condition.into(), gains: gains.into(), order, gfxtsmc_place, best_tracking });
            }
        }
    }
    let mut wins = Vec::new();
    for gains in ["given", "tuned"] {
        let of: Vec<&Ranking> = rankings.iter().filter(|r| r.gains == gains).collect();
        if of.is_empty() {
            continue;
        }
        for law in laws {
            let places: Vec<usize> = of.iter().filter_map(|r| r.order.iter().position(|p| &p.law == law).map(|i| i + 1)).collect();
            let completed = runs.iter().filter(|r| r.gains == gains && &r.law == law && r.completed).count();
            let mean_place = places.iter().sum::<usize>() as f64 / places.len().max(1) as f64;
            wins.push(Wins { law: law.clone(), gains: gains.into(), first: places.iter().filter(|p| **p == 1).count(), completed, cases: places.len(), mean_place });
        }
    }
    let mut detection = Vec::new();
    for detector in super::DETECTORS {
        for arm in keys(runs, |r| &r.arm) {
            for condition in keys(runs, |r| &r.condition) {
                let (mut faults, mut detected, mut alarms, mut seconds, mut delays) = (0u64, 0u64, 0u64, 0.0f64, Vec::new());
                let (mut right, mut loss_errors) = (0u64, Vec::new());
                for d in runs.iter().filter(|r| r.arm == arm && r.condition == condition).filter_map(|r| r.detection.get(detector)) {
                    for (_, delay) in &d.delay {
                        faults += 1;
                        if let Some(x) = delay {
                            detected += 1;
                            delays.push(*x);
                        }
                    }
                    for i in &d.identification {
                        right += u64::from(i.kind == Some(i.true_kind));
                        if let (Some(c), Some(got), Some(IdentifiedKind::Loss)) = (i.true_loss, i.loss, i.kind) {
                            loss_errors.push((got - c).abs());
                        }
                    }
                    alarms += d.false_alarms.iter().map(|a| u64::from(*a)).sum::<u64>();
                    seconds += d.healthy_seconds.iter().sum::<f64>();
                }
                if faults == 0 && seconds == 0.0 {
                    continue;
                }
                let hours = seconds / 3600.0;
                detection.push(DetectionRow {
                    detector: detector.into(),
                    arm: arm.into(),
                    condition: condition.into(),
                    faults,
                    detected,
                    detection_probability: clopper_pearson(detected, faults, CONFIDENCE),
                    delay: spread(&mut delays),
                    false_alarms: alarms,
                    healthy_joint_hours: hours,
                    false_alarm_rate: poisson_rate(alarms, hours, CONFIDENCE),
                    kind_right: clopper_pearson(right, faults, CONFIDENCE),
                    loss_error: spread(&mut loss_errors),
                });
            }
        }
    }
    Summary { rankings, wins, detection }
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

fn mean_opt(v: &[Option<f64>]) -> Option<f64> {
    let got: Vec<f64> = v.iter().flatten().copied().collect();
    (got.len() == v.len() && !v.is_empty()).then(|| mean(&got))
}

impl RunRecord {
    /// The mean over joints of the last window's tracking RMS, rad, of a run that completed.
    pub fn mean_tracking(&self) -> Option<f64> {
        mean_opt(&self.tracking_rms).filter(|_| self.completed)
    }
}

fn worst(v: &[Option<f64>]) -> Option<f64> {
    let got: Vec<f64> = v.iter().flatten().copied().collect();
    (got.len() == v.len() && !v.is_empty()).then(|| got.iter().copied().fold(0.0, f64::max))
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:e}"))
}

/// runs.csv: one row per run, joints summarised (mean, worst), detectors by name.
pub fn runs_csv(r: &Report) -> String {
    let mut head: Vec<String> = ["arm", "condition", "law", "gains", "completed", "t_end", "cost", "tracking_rms_mean", "tracking_rms_worst", "torque_rms_mean", "torque_max_worst", "chatter_mean", "stop"].map(String::from).to_vec();
    for d in &r.detectors {
        head.extend(["faults", "detected", "delay_max", "false_alarms", "kinds_right"].map(|f| format!("{d}_{f}")));
    }
    let mut out = head.join(",") + "\n";
    for run in &r.runs {
        let mut row = vec![
            run.arm.clone(),
            run.condition.clone(),
            run.law.clone(),
            run.gains.to_string(),
            run.completed.to_string(),
            format!("{:e}", run.t_end),
            format!("{:e}", run.cost),
            opt(mean_opt(&run.tracking_rms)),
            opt(worst(&run.tracking_rms)),
            format!("{:e}", mean(&run.torque_rms)),
            format!("{:e}", run.torque_max.iter().copied().fold(0.0, f64::max)),
            format!("{:e}", mean(&run.chatter)),
            run.stop.as_deref().map_or(String::new(), |s| format!("\"{}\"", s.replace('"', "'"))),
        ];
        for d in &r.detectors {
            match run.detection.get(d) {
                Some(x) => {
                    let delays: Vec<f64> = x.delay.iter().filter_map(|d| d.1).collect();
                    row.push(x.delay.len().to_string());
                    row.push(delays.len().to_string());
                    row.push(if delays.len() == x.delay.len() && !delays.is_empty() { format!("{:e}", delays.iter().copied().fold(0.0, f64::max)) } else { String::new() });
                    row.push(x.false_alarms.iter().sum::<u32>().to_string());
                    row.push(x.identification.iter().filter(|i| i.kind == Some(i.true_kind)).count().to_string());
                }
                None => row.extend(std::iter::repeat_n(String::new(), 5)),
            }
        }
        out += &(row.join(",") + "\n");
    }
    out
}

/// Three significant digits, or `-`.
fn g3(v: Option<f64>) -> String {
    let Some(x) = v else { return "-".into() };
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e4 || x.abs() < 1e-2 || !x.is_finite() {
        format!("{x:.2e}")
    } else {
        let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    }
}

/// One run's cell: mean tracking RMS after the faults in mrad, or where it stopped.
fn cell(run: &RunRecord) -> String {
    if run.completed {
        g3(run.mean_tracking().map(|x| 1e3 * x))
    } else {
        format!("stops {:.2} s", run.t_end)
    }
}

fn interval(i: &Interval, scale: f64) -> String {
    format!("{} [{}, {}]", g3(Some(scale * i.estimate)), g3(Some(scale * i.lower)), g3(Some(scale * i.upper)))
}

/// The tracking tables: per arm, a row per law and gain set, a column per condition.
pub fn tracking_tables(r: &Report) -> String {
    let mut s = String::new();
    let conditions: Vec<&str> = r.conditions.iter().map(|c| c.0.as_str()).collect();
    for arm in &r.arms {
        let _ = writeln!(s, "**{}** ({}, {} joints): mean over joints of the tracking RMS after every fault (last window), mrad\n", arm.name, arm.robot, arm.joints);
        let _ = writeln!(s, "| law | gains | {} |", conditions.join(" | "));
        let _ = writeln!(s, "|---|---|{}", "---|".repeat(conditions.len()));
        for law in &r.laws {
            for gains in ["given", "tuned"] {
                let row: Vec<String> = conditions.iter().filter_map(|c| r.runs.iter().find(|x| x.arm == arm.name && x.condition == *c && &x.law == law && x.gains == gains)).map(cell).collect();
                if row.is_empty() {
                    continue;
                }
                let _ = writeln!(s, "| {law} | {gains} | {} |", row.join(" | "));
            }
        }
        s.push('\n');
    }
    s
}

/// Who leads each arm and condition, and where GFxTSMC stands.
pub fn winners_table(r: &Report) -> String {
    let mut s = String::from("| arm | condition | gains | first | second | third | GFxTSMC's place | best tracking (mrad) |\n|---|---|---|---|---|---|---|---|\n");
    for k in &r.summary.rankings {
        let place = |i: usize| k.order.get(i).map_or("-".to_string(), |p| if p.completed { format!("{} ({})", p.law, g3(Some(p.cost))) } else { format!("{} (stops)", p.law) });
        let g = k.gfxtsmc_place.map_or("-".to_string(), |p| format!("{p} of {}", k.order.len()));
        let best = k.best_tracking.as_ref().map_or("-".to_string(), |(l, e)| format!("{l} ({})", g3(Some(1e3 * e))));
        let _ = writeln!(s, "| {} | {} | {} | {} | {} | {} | {g} | {best} |", k.arm, k.condition, k.gains, place(0), place(1), place(2));
    }
    s
}

/// Each law's record over the rankings.
pub fn wins_table(r: &Report) -> String {
    let mut s = String::from("| law | gains | first in | runs completed | mean place |\n|---|---|---|---|---|\n");
    for w in &r.summary.wins {
        let _ = writeln!(s, "| {} | {} | {} of {} | {} of {} | {:.2} |", w.law, w.gains, w.first, w.cases, w.completed, w.cases, w.mean_place);
    }
    s
}

/// The tuning's start and end costs.
pub fn tuning_table(r: &Report) -> String {
    let mut s = String::from("| arm | law | runs | cost, given gains | cost, tuned |\n|---|---|---|---|---|\n");
    for t in &r.tuning {
        let _ = writeln!(s, "| {} | {} | {} | {} | {} |", t.arm, t.law, t.evaluations, g3(Some(t.start.cost)), g3(Some(t.best.cost)));
    }
    s
}

/// The detectors' rates per arm and condition.
pub fn detection_table(r: &Report) -> String {
    let mut s = String::from("| detector | arm | condition | detected / faults | P(detect) [95 % CI] | delay median / max (ms) | alarms on healthy joints | per healthy joint-hour [95 % CI] | kind right [95 % CI] | loss error median / max |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for d in &r.summary.detection {
        let delay = d.delay.map_or("-".to_string(), |x| format!("{} / {}", g3(Some(1e3 * x.median)), g3(Some(1e3 * x.max))));
        let rate = d.false_alarm_rate.as_ref().map_or("-".to_string(), |i| interval(i, 1.0));
        let loss = d.loss_error.map_or("-".to_string(), |x| format!("{} / {}", g3(Some(x.median)), g3(Some(x.max))));
        let _ = writeln!(s, "| {} | {} | {} | {} / {} | {} | {delay} | {} | {rate} | {} | {loss} |", d.detector, d.arm, d.condition, d.detected, d.faults, interval(&d.detection_probability, 1.0), d.false_alarms, interval(&d.kind_right, 1.0));
    }
    s
}

/// benchmark.md: the conditions, the tuning, tracking, winners, wins and detection.
pub fn markdown(r: &Report) -> String {
    let mut s = String::from("# Benchmark\n\n## Conditions\n\n| condition | rule |\n|---|---|\n");
    for (c, rule) in &r.conditions {
        let _ = writeln!(s, "| {c} | {rule} |");
    }
    let _ = writeln!(s, "\nCost: {}\n", r.cost_definition);
    if !r.tuning.is_empty() {
        let _ = writeln!(s, "## Tuning ({} runs per law and arm, seed {})\n\n{}", r.budget, r.seed, tuning_table(r));
    }
    let _ = writeln!(s, "## Tracking\n\n{}## Rankings by cost\n\n{}\n## Wins\n\n{}\n## Detection\n\n{}", tracking_tables(r), winners_table(r), wins_table(r), detection_table(r));
    s
}
