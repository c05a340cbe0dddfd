//! The report of a campaign, from its table alone (so a merged or resumed table gives the same
//! bytes): per detector and population, false alarms, ROC, calibration, detection against
//! size, delays, isolation and identification; and a verdict on the base scenario's own
//! detector at its own threshold.

use ftc_core::campaign::{detector_label, DetectorStatistic};
use ftc_core::scenario::ThresholdMode;
use serde::Serialize;

use super::stats::{auc, clopper_pearson, poisson_rate, spread, Interval, RocPoint, Spread};
use super::CampaignPlan;
use crate::sweep::Row;

/// Version of report.json's layout.
pub const REPORT_SCHEMA: u32 = 1;
const CONFIDENCE: f64 = 0.95;
const SIZE_BINS: usize = 6;

/// report.json.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// [`REPORT_SCHEMA`].
    pub schema: u32,
    /// The campaign's name.
    pub campaign: String,
    /// Runs in the table, healthy and faulty.
    pub runs: usize,
    /// Runs that could not be built, or stopped before their end (they are scored up to
    /// where they stopped; those never built are left out).
    pub failed_runs: usize,
    /// Each run's simulated time, s.
    pub duration: f64,
    /// Alarms before this time are not scored, s.
    pub warmup: f64,
    /// Of every interval.
    pub confidence: f64,
    /// Target per-run false-alarm probability of the calibration.
    pub calibration_target: f64,
    /// Per detector.
    pub detectors: Vec<DetectorReport>,
    /// The base scenario's own online detector (its `[detection]` threshold in its domain, its
    /// dwell), per observer and population, alarms scored from t = 0.
    pub configured_detector: Vec<Verdict>,
}

/// One detector over every population.
#[derive(Clone, Debug, Serialize)]
pub struct DetectorReport {
    /// The observer.
    pub observer: String,
    /// `adaptive`: every threshold plus the bound of a healthy residual (absent: fixed).
    #[serde(skip_serializing_if = "ThresholdMode::is_fixed")]
    pub threshold_mode: ThresholdMode,
    /// `loss`: the loss statistic, not the residual (absent: the residual).
    #[serde(skip_serializing_if = "DetectorStatistic::is_residual")]
    pub statistic: DetectorStatistic,
    /// The tested statistic's unit.
    pub unit: String,
    /// The threshold grid.
    pub thresholds: Vec<f64>,
    /// Per condition of the campaign.
    pub populations: Vec<PopulationReport>,
}

impl DetectorReport {
    /// Its name in files ([`detector_label`]).
    pub fn label(&self) -> String {
        detector_label(&self.observer, self.threshold_mode, self.statistic)
    }
}

/// One detector on one population (a condition: matched, a mismatch, a noise level).
#[derive(Clone, Debug, Serialize)]
pub struct PopulationReport {
    /// The condition's name.
    pub condition: String,
    /// Healthy runs scored.
    pub healthy_runs: usize,
    /// Their scored time, h.
    pub healthy_hours: f64,
    /// Per threshold of the grid.
    pub false_alarms: Vec<FalseAlarms>,
    /// The threshold calibrated on the calibration split, reported on the held-out one.
    pub calibration: Calibrated,
    /// Per fault class, at the calibrated threshold (the grid's highest if none met the
    /// target), with the ROC over the whole grid.
    pub classes: Vec<ClassReport>,
    /// ROC of every faulty run of the population together.
    pub roc_all: Roc,
    /// True faulty joint and kind against the first alarmed joint and its label, at the
    /// calibrated threshold.
    pub isolation: Isolation,
}

/// False alarms at one threshold.
#[derive(Clone, Debug, Serialize)]
pub struct FalseAlarms {
    /// The threshold.
    pub threshold: f64,
    /// Alarms raised on healthy runs.
    pub events: u64,
    /// Per healthy hour (Poisson, exact).
    pub per_hour: Option<Interval>,
    /// Healthy runs with at least one alarm.
    pub runs_with_alarm: u64,
    /// Per-run false-alarm probability (Clopper-Pearson).
    pub per_run: Interval,
}

/// The calibrated threshold.
#[derive(Clone, Debug, Serialize)]
pub struct Calibrated {
    /// The lowest grid threshold whose per-run false-alarm fraction on the calibration split
    /// is at most the target; None: no threshold of the grid meets it.
    pub threshold: Option<f64>,
    /// Healthy runs of the calibration split.
    pub calibration_runs: usize,
    /// Their per-run false-alarm probability at the threshold.
    pub calibration_per_run: Option<Interval>,
    /// Held-out healthy runs.
    pub held_out_runs: usize,
    /// Their per-run false-alarm probability at the threshold.
    pub held_out_per_run: Option<Interval>,
    /// Their false alarms per hour at the threshold.
    pub held_out_per_hour: Option<Interval>,
}

/// An ROC curve over the threshold grid.
#[derive(Clone, Debug, Serialize)]
pub struct Roc {
    /// Per threshold: per-run false-alarm probability (healthy runs) and detection
    /// probability (faulty runs).
    pub points: Vec<RocPoint>,
    /// Area under the curve (trapezoids between grid points, ends at (0, 0) and (1, 1)).
    pub auc: f64,
}

/// One fault class on one population, at the evaluated threshold.
#[derive(Clone, Debug, Serialize)]
pub struct ClassReport {
    /// The class's name.
    pub class: String,
    /// Actuator or sensor.
    pub kind: String,
    /// The size's unit.
    pub unit: String,
    /// Faulty runs scored.
    pub runs: usize,
    /// Detected on the faulty joint at or after the onset.
    pub detected: usize,
    /// Detection probability.
    pub detection: Interval,
    /// Onset to detection, s.
    pub delay: Option<Spread>,
    /// Detection and delay against |size|, log-spaced bins over the class's size range.
    pub by_size: Vec<SizeBin>,
    /// Per joint (1-based): the smallest |size| from which on every bin is detected in at
    /// least 95 % of its runs (the bin's lower edge); None: the largest bin is not.
    pub smallest_detected_95: Vec<(usize, Option<f64>)>,
    /// The ROC over the grid.
    pub roc: Roc,
    /// The detector's observer's identification (actuator classes).
    pub identification: Option<Identification>,
}

/// Detection in one size bin.
#[derive(Clone, Debug, Serialize)]
pub struct SizeBin {
    /// |size| range.
    pub low: f64,
    /// |size| range.
    pub high: f64,
    /// Runs in the bin.
    pub runs: usize,
    /// Detection probability.
    pub detection: Interval,
    /// Onset to detection, s.
    pub delay: Option<Spread>,
}

/// Isolation confusion counts.
#[derive(Clone, Debug, Serialize)]
pub struct Isolation {
    /// Row and column labels: `jJ actuator`, `jJ sensor`, then (columns only) `none`.
    pub labels: Vec<String>,
    /// counts[true][alarmed].
    pub counts: Vec<Vec<u64>>,
    /// Share of faulty runs whose first alarm names the true joint and kind.
    pub accuracy: Interval,
}

/// Identification of actuator faults on the faulty joint, at the end of the run. The online
/// identification runs while the scenario's own detector alarms, so a fault it never alarms
/// on is never identified.
#[derive(Clone, Debug, Serialize)]
pub struct Identification {
    /// Runs with a kind identified on the faulty joint.
    pub identified: Interval,
    /// Of those, the share identified with the class's kind (additive, loss).
    pub kind_right: Interval,
    /// |identified loss - true loss| (loss classes).
    pub loss_error: Option<Spread>,
    /// Onset to the time the loss estimate settled within 10 %, s (loss classes).
    pub settle: Option<Spread>,
}

/// The configured detector's verdict on one population.
#[derive(Clone, Debug, Serialize)]
pub struct Verdict {
    /// The observer.
    pub observer: String,
    /// The condition.
    pub condition: String,
    /// Per healthy hour, alarms from t = 0.
    pub false_alarms_per_hour: Option<Interval>,
    /// Per-run false-alarm probability.
    pub false_alarm_per_run: Interval,
    /// Detection probability of actuator faults on the faulty joint.
    pub actuator_detection: Interval,
    /// Onset to detection of actuator faults, s.
    pub actuator_delay: Option<Spread>,
}

/// One scored run, read from its row.
struct Scored<'a> {
    row: &'a Row,
    condition: usize,
    class: Option<usize>,
    joint: usize,
    size: f64,
    onset: f64,
    calibration: bool,
    /// Scored time, s.
    exposure: f64,
}

impl Report {
    /// The report of a campaign's rows.
    pub fn of(plan: &CampaignPlan, rows: &[Row]) -> Report {
        let spec = &plan.spec;
        let scored: Vec<Scored> = rows
            .iter()
            .filter(|r| r.t_end.is_some() && r.values.len() >= 7)
            .map(|r| {
                let v = &r.values;
                Scored { row: r, condition: v[0] as usize, class: (v[1] >= 1.0).then(|| v[1] as usize - 1), joint: v[2] as usize, size: v[3], onset: v[4], calibration: v[6] != 0.0, exposure: (r.t_end.unwrap_or(0.0) - spec.warmup).max(0.0) }
            })
            .collect();
        let failed = rows.iter().filter(|r| r.completed != Some(true)).count();
        let detectors = spec.detectors.iter().enumerate().map(|(d, g)| DetectorReport { observer: g.observer.clone(), threshold_mode: g.threshold_mode, statistic: g.statistic, unit: plan.unit(d).into(), thresholds: plan.thresholds(d).to_vec(), populations: (0..spec.conditions.len()).map(|c| population(plan, d, c, &scored)).collect() }).collect();
        let mut configured = Vec::new();
        for o in plan.observers() {
            for c in 0..spec.conditions.len() {
                configured.push(verdict(plan, &o, c, &scored));
            }
        }
        Report { schema: REPORT_SCHEMA, campaign: spec.name.clone(), runs: rows.len(), failed_runs: failed, duration: spec.duration, warmup: spec.warmup, confidence: CONFIDENCE, calibration_target: spec.calibration.target, detectors, configured_detector: configured }
    }
}

fn value(plan: &CampaignPlan, r: &Row, column: &str) -> Option<f64> {
    plan.col(column).and_then(|i| r.metrics.get(i).copied().flatten())
}

fn grid(plan: &CampaignPlan, d: usize, what: &str, k: usize) -> String {
    format!("grid_{what}_{}_t{}", plan.spec.detectors[d].label(), k + 1)
}

fn false_alarms_at(plan: &CampaignPlan, d: usize, k: usize, runs: &[&Scored]) -> FalseAlarms {
    let col = grid(plan, d, "false_alarms", k);
    let counts: Vec<u64> = runs.iter().map(|s| value(plan, s.row, &col).unwrap_or(0.0) as u64).collect();
    let events = counts.iter().sum();
    let with = counts.iter().filter(|&&c| c > 0).count() as u64;
    let hours: f64 = runs.iter().map(|s| s.exposure).sum::<f64>() / 3600.0;
    FalseAlarms { threshold: plan.thresholds(d)[k], events, per_hour: poisson_rate(events, hours, CONFIDENCE), runs_with_alarm: with, per_run: clopper_pearson(with, runs.len() as u64, CONFIDENCE) }
}

/// Detection time on the faulty joint at threshold k, s after the onset.
fn delay_at(plan: &CampaignPlan, d: usize, k: usize, s: &Scored) -> Option<f64> {
    value(plan, s.row, &grid(plan, d, "detection", k)).map(|t| t - s.onset)
}

fn roc(plan: &CampaignPlan, d: usize, healthy: &[&Scored], faulty: &[&Scored]) -> Roc {
    let points: Vec<RocPoint> = (0..plan.thresholds(d).len())
        .map(|k| {
            let fa = false_alarms_at(plan, d, k, healthy);
            let hit = faulty.iter().filter(|s| delay_at(plan, d, k, s).is_some()).count();
            RocPoint { threshold: plan.thresholds(d)[k], false_alarm: fa.per_run.estimate, detection: if faulty.is_empty() { 0.0 } else { hit as f64 / faulty.len() as f64 } }
        })
        .collect();
    Roc { auc: auc(&points), points }
}

fn population(plan: &CampaignPlan, d: usize, c: usize, scored: &[Scored]) -> PopulationReport {
    let spec = &plan.spec;
    let healthy: Vec<&Scored> = scored.iter().filter(|s| s.condition == c && s.class.is_none()).collect();
    let faulty: Vec<&Scored> = scored.iter().filter(|s| s.condition == c && s.class.is_some()).collect();
    let k_len = plan.thresholds(d).len();
    let false_alarms: Vec<FalseAlarms> = (0..k_len).map(|k| false_alarms_at(plan, d, k, &healthy)).collect();
    let calib: Vec<&Scored> = healthy.iter().copied().filter(|s| s.calibration).collect();
    let held: Vec<&Scored> = healthy.iter().copied().filter(|s| !s.calibration).collect();
    let chosen = (0..k_len).find(|&k| !calib.is_empty() && false_alarms_at(plan, d, k, &calib).per_run.estimate <= spec.calibration.target);
    let calibration = Calibrated {
        threshold: chosen.map(|k| plan.thresholds(d)[k]),
        calibration_runs: calib.len(),
        calibration_per_run: chosen.map(|k| false_alarms_at(plan, d, k, &calib).per_run),
        held_out_runs: held.len(),
        held_out_per_run: chosen.map(|k| false_alarms_at(plan, d, k, &held).per_run),
        held_out_per_hour: chosen.and_then(|k| false_alarms_at(plan, d, k, &held).per_hour),
    };
    let k = chosen.unwrap_or(k_len.saturating_sub(1));
    let classes = spec.faults.iter().enumerate().map(|(ci, _)| class_report(plan, d, k, ci, &healthy, &faulty)).collect();
    PopulationReport { condition: spec.conditions[c].name.clone(), healthy_runs: healthy.len(), healthy_hours: healthy.iter().map(|s| s.exposure).sum::<f64>() / 3600.0, false_alarms, calibration, classes, roc_all: roc(plan, d, &healthy, &faulty), isolation: isolation(plan, d, k, &faulty) }
}

fn class_report(plan: &CampaignPlan, d: usize, k: usize, ci: usize, healthy: &[&Scored], faulty: &[&Scored]) -> ClassReport {
    let f = &plan.spec.faults[ci];
    let runs: Vec<&Scored> = faulty.iter().copied().filter(|s| s.class == Some(ci)).collect();
    let delays: Vec<Option<f64>> = runs.iter().map(|s| delay_at(plan, d, k, s)).collect();
    let detected = delays.iter().flatten().count();
    let [lo, hi] = f.size;
    let edges: Vec<f64> = (0..=SIZE_BINS).map(|b| if hi > lo { lo * (hi / lo).powf(b as f64 / SIZE_BINS as f64) } else { lo }).collect();
    let bin_of = |size: f64| edges.windows(2).position(|w| size.abs() < w[1]).unwrap_or(SIZE_BINS - 1);
    let bins_for = |joint: Option<usize>| -> Vec<SizeBin> {
        (0..SIZE_BINS)
            .map(|b| {
                let ds: Vec<Option<f64>> = runs.iter().zip(&delays).filter(|(s, _)| bin_of(s.size) == b && joint.is_none_or(|j| s.joint == j)).map(|(_, d)| *d).collect();
                let hit = ds.iter().flatten().count();
                SizeBin { low: edges[b], high: edges[b + 1], runs: ds.len(), detection: clopper_pearson(hit as u64, ds.len() as u64, CONFIDENCE), delay: spread(&mut ds.iter().flatten().copied().collect::<Vec<_>>()) }
            })
            .collect()
    };
    let joints: Vec<usize> = if f.joints.is_empty() { (1..=plan.dof()).collect() } else { f.joints.clone() };
    let smallest = joints
        .iter()
        .map(|&j| {
            let bins = bins_for(Some(j));
            // From the largest bin down, while every bin with runs is detected in 95 % of them.
            let mut from = None;
            for b in bins.iter().rev() {
                if b.runs == 0 {
                    continue;
                }
                if b.detection.estimate >= 0.95 {
                    from = Some(b.low);
                } else {
                    break;
                }
            }
            (j, from)
        })
        .collect();
    let identification = (!f.kind.is_sensor()).then(|| {
        let o = &plan.spec.detectors[d].observer;
        let expect = if f.kind == ftc_core::campaign::FaultClassKind::Loss { 2.0 } else { 1.0 };
        let kind = |s: &Scored| value(plan, s.row, &format!("identified_kind_{o}_j{}", s.joint)).filter(|&k| k > 0.0);
        let identified = runs.iter().filter(|s| kind(s).is_some()).count();
        let right = runs.iter().filter(|s| kind(s) == Some(expect)).count();
        let loss = f.kind == ftc_core::campaign::FaultClassKind::Loss;
        Identification {
            identified: clopper_pearson(identified as u64, runs.len() as u64, CONFIDENCE),
            kind_right: clopper_pearson(right as u64, identified as u64, CONFIDENCE),
            loss_error: loss.then(|| spread(&mut runs.iter().filter_map(|s| value(plan, s.row, &format!("identified_loss_{o}_j{}", s.joint)).map(|l| (l - s.size).abs())).collect::<Vec<_>>())).flatten(),
            settle: loss.then(|| spread(&mut runs.iter().filter_map(|s| value(plan, s.row, &format!("loss_settled_{o}_j{}", s.joint)).map(|t| t - s.onset)).collect::<Vec<_>>())).flatten(),
        }
    });
    ClassReport {
        class: f.name.clone(),
        kind: if f.kind.is_sensor() { "sensor" } else { "actuator" }.into(),
        unit: f.kind.unit().into(),
        runs: runs.len(),
        detected,
        detection: clopper_pearson(detected as u64, runs.len() as u64, CONFIDENCE),
        delay: spread(&mut delays.iter().flatten().copied().collect::<Vec<_>>()),
        by_size: bins_for(None),
        smallest_detected_95: smallest,
        roc: roc(plan, d, healthy, &runs),
        identification,
    }
}

fn isolation(plan: &CampaignPlan, d: usize, k: usize, faulty: &[&Scored]) -> Isolation {
    let n = plan.dof();
    let o = &plan.spec.detectors[d].observer;
    let mut labels: Vec<String> = (1..=n).flat_map(|j| [format!("j{j} actuator"), format!("j{j} sensor")]).collect();
    let mut counts = vec![vec![0u64; 2 * n + 1]; 2 * n];
    let mut right = 0u64;
    for s in faulty {
        let Some(ci) = s.class else { continue };
        let sensor = plan.spec.faults[ci].kind.is_sensor();
        let truth = 2 * (s.joint.max(1) - 1) + usize::from(sensor);
        let alarmed = value(plan, s.row, &grid(plan, d, "first_joint", k)).map(|j| j as usize).filter(|j| (1..=n).contains(j));
        let col = match alarmed {
            Some(j) => 2 * (j - 1) + usize::from(value(plan, s.row, &format!("alarm_kind_{o}_j{j}")) == Some(2.0)),
            None => 2 * n,
        };
        if let Some(row) = counts.get_mut(truth) {
            row[col] += 1;
        }
        right += u64::from(col == truth);
    }
    labels.push("none".into());
    Isolation { labels, counts, accuracy: clopper_pearson(right, faulty.len() as u64, CONFIDENCE) }
}

fn verdict(plan: &CampaignPlan, o: &str, c: usize, scored: &[Scored]) -> Verdict {
    let n = plan.dof();
    let healthy: Vec<&Scored> = scored.iter().filter(|s| s.condition == c && s.class.is_none()).collect();
    let actuator: Vec<&Scored> = scored.iter().filter(|s| s.condition == c && s.class.is_some_and(|ci| !plan.spec.faults[ci].kind.is_sensor())).collect();
    let alarms = |s: &Scored| (1..=n).map(|j| value(plan, s.row, &format!("false_alarms_{o}_j{j}")).unwrap_or(0.0) as u64).sum::<u64>();
    let events: u64 = healthy.iter().map(|s| alarms(s)).sum();
    let with = healthy.iter().filter(|s| alarms(s) > 0).count() as u64;
    let hours: f64 = healthy.iter().map(|s| s.row.t_end.unwrap_or(0.0)).sum::<f64>() / 3600.0;
    let delays: Vec<Option<f64>> = actuator.iter().map(|s| value(plan, s.row, &format!("detection_time_{o}_j{}", s.joint)).map(|t| t - s.onset)).collect();
    Verdict {
        observer: o.into(),
        condition: plan.spec.conditions[c].name.clone(),
        false_alarms_per_hour: poisson_rate(events, hours, CONFIDENCE),
        false_alarm_per_run: clopper_pearson(with, healthy.len() as u64, CONFIDENCE),
        actuator_detection: clopper_pearson(delays.iter().flatten().count() as u64, actuator.len() as u64, CONFIDENCE),
        actuator_delay: spread(&mut delays.iter().flatten().copied().collect::<Vec<_>>()),
    }
}

fn ci(i: &Interval) -> String {
    format!("{:.3} [{:.3}, {:.3}]", i.estimate, i.lower, i.upper)
}

fn ci_opt(i: &Option<Interval>) -> String {
    i.as_ref().map_or("-".into(), ci)
}

fn delay(s: &Option<Spread>) -> String {
    s.as_ref().map_or("-".into(), |s| format!("{:.3} / {:.3} / {:.3}", s.median, s.p90, s.max))
}

impl Report {
    /// report.md: the tables a reader looks at first; report.json holds everything.
    pub fn markdown(&self) -> String {
        let mut m = format!("# Campaign `{}`\n\n{} runs of {} s ({} failed or stopped early); alarms scored from {} s; intervals at {} % (Clopper-Pearson for probabilities, exact Poisson for rates). A calibrated threshold at the grid's lowest value means the grid's lower end binds.\n\n", self.campaign, self.runs, self.duration, self.failed_runs, self.warmup, self.confidence * 100.0);
        m += "## The configured detector (the scenario's own `[detection]`: threshold, domain and dwell; alarms from t = 0)\n\n| observer | population | false alarms / h | P(false alarm per run) | P(detect actuator fault) | delay median / p90 / max, s |\n|---|---|---|---|---|---|\n";
        for v in &self.configured_detector {
            m += &format!("| {} | {} | {} | {} | {} | {} |\n", v.observer, v.condition, ci_opt(&v.false_alarms_per_hour), ci(&v.false_alarm_per_run), ci(&v.actuator_detection), delay(&v.actuator_delay));
        }
        for d in &self.detectors {
            let mode = if d.threshold_mode.is_fixed() { "" } else { ", adaptive: each threshold plus the bound of a healthy residual" };
            let tested = if d.statistic.is_residual() { "residual" } else { "loss statistic" };
            m += &format!("\n## Detector `{}` ({tested} in {}{mode}), threshold calibrated to P(false alarm per run) <= {}\n\n", d.label(), d.unit, self.calibration_target);
            m += "| population | healthy h | threshold | held-out P(FA per run) | held-out FA / h | AUC (all faults) | isolation accuracy |\n|---|---|---|---|---|---|---|\n";
            for p in &d.populations {
                let c = &p.calibration;
                m += &format!("| {} | {:.3} | {} | {} | {} | {:.3} | {} |\n", p.condition, p.healthy_hours, c.threshold.map_or("none in grid".into(), |t| format!("{t:.4}")), ci_opt(&c.held_out_per_run), ci_opt(&c.held_out_per_hour), p.roc_all.auc, ci(&p.isolation.accuracy));
            }
            m += "\n| population | class | runs | P(detect) | delay median / p90 / max, s | smallest size detected in 95 % (per joint) | AUC | identified / kind right |\n|---|---|---|---|---|---|---|---|\n";
            for p in &d.populations {
                for c in &p.classes {
                    let unit = if c.unit == "1" { String::new() } else { format!(" {}", c.unit) };
                    let smallest = c.smallest_detected_95.iter().map(|(j, s)| format!("j{j}: {}", s.map_or("-".into(), |v| format!("{v:.3}{unit}")))).collect::<Vec<_>>().join(", ");
                    let kind = c.identification.as_ref().map_or("-".into(), |i| format!("{} / {}", ci(&i.identified), ci(&i.kind_right)));
                    m += &format!("| {} | {} | {} | {} | {} | {} | {:.3} | {} |\n", p.condition, c.class, c.runs, ci(&c.detection), delay(&c.delay), smallest, c.roc.auc, kind);
                }
            }
        }
        m
    }
}
