//! The settling-time study (`ftc settle`): is the settling time really independent of the
//! initial error?
//!
//! Part 1 simulates each bound's comparison system (ftc_core::bounds::comparison) from initial
//! errors 1e-3 .. 1e8 and sets the measured settling time against the bound. Part 2 runs the
//! PUMA 560 closed loop (GFxTSMC driven by the FxTSOSMO, and NFTSMC) from seeded random initial
//! errors, with and without faults, and measures when |e_i| enters [0, epsilon) for good.

use std::path::{Path, PathBuf};

use ftc_core::bounds::comparison::{log_space, paper_systems, ComparisonSystem};
use ftc_core::bounds::study::{enter_and_stay, initial_error};
use ftc_core::bounds::{fxtsosmo_best_k, joint_rates, ScenarioBounds};
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario, PAPER_JOINTS as N};
use rayon::prelude::*;
use serde::Serialize;

use crate::{Error, Progress};

/// What the study is asked to do.
pub struct Options {
    /// Random initial errors of the closed-loop study (each runs 2 controllers x 3 settings).
    pub cases: usize,
    /// Seed of the initial errors.
    pub seed: u64,
    /// Closed-loop band |e_i| < epsilon, rad.
    pub epsilon: f64,
    /// Largest initial joint error of the closed-loop study, rad (the smallest is 1e-3).
    pub max_error: f64,
    /// Comparison systems' tolerance |z| < tol.
    pub tolerance: f64,
}

/// One comparison-system run.
#[derive(Serialize, Clone)]
pub struct ComparisonRow {
    /// The comparison system.
    pub system: &'static str,
    /// Its initial value.
    pub z0: f64,
    /// Simulated time to |z| < tol for good, s.
    pub measured: Option<f64>,
    /// The same by closed form or quadrature, s.
    pub reference: Option<f64>,
    /// Upper bound on the time from the tolerance to 0, s.
    pub tail: Option<f64>,
    /// The settling-time bound, s.
    pub bound: Option<f64>,
    /// measured / bound.
    pub ratio: Option<f64>,
}

/// One comparison system's worst case against its bound.
#[derive(Serialize)]
pub struct SystemSummary<'a> {
    system: &'a ComparisonSystem,
    worst_measured: Option<f64>,
    /// worst measured / bound, and exact worst case / bound: how loose the bound is.
    worst_ratio: Option<f64>,
    exact_ratio: Option<f64>,
}

/// One closed-loop run.
#[derive(Serialize, Clone)]
pub struct CaseRow {
    /// The case's index.
    pub case: usize,
    /// Which of [`SETTINGS`].
    pub setting: &'static str,
    /// The control law.
    pub controller: &'static str,
    /// The initial joint error, rad.
    pub e0: [f64; N],
    /// max_i |e0_i|, rad.
    pub magnitude: f64,
    /// Whether the run reached its end.
    pub completed: bool,
    /// Why it stopped, if it did.
    pub stop: Option<String>,
    /// [start, end) of each window between fault onsets, s.
    pub windows: Vec<[f64; 2]>,
    /// Per window and joint: time since the window's start to enter |e_i| < epsilon for good.
    pub settle: Vec<[Option<f64>; N]>,
    /// Per window: the slowest joint (None if any joint never settles).
    pub settle_all: Vec<Option<f64>>,
    /// Per window and joint: max |e_i|, rad.
    pub max_abs_error: Vec<[f64; N]>,
}

/// The scenario variants of the closed-loop study.
/// The closed-loop settings: name and description.
pub const SETTINGS: [(&str, &str); 3] = [
    ("no-fault", "paper-fault without its faults, 10 s"),
    ("paper-fault", "paper-fault as specified (faults at 10 s and 20 s), 40 s"),
    ("faults-at-0", "paper-fault's faults with every onset moved to 0 s, 10 s"),
];
const CONTROLLERS: [(&str, Option<&str>); 2] = [("gfxtsmc", Some("fxtsosmo")), ("nftsmc", None)];

fn setting(name: &str) -> Scenario {
    let mut s = Scenario::builtin("paper-fault").expect("built-in scenario");
    match name {
        "no-fault" => {
            s.faults.clear();
            s.timing.duration = 10.0;
        }
        "faults-at-0" => {
            s.faults.iter_mut().for_each(|f| f.profile.onset = 0.0);
            s.timing.duration = 10.0;
        }
        _ => {}
    }
    s
}

/// Bad option values, before any work.
pub fn check(opt: &Options) -> Result<(), Error> {
    if opt.cases == 0 {
        return Err(Error::Option { flag: "--cases", value: "0".into(), allowed: "must be an integer >= 1".into() });
    }
    if !(opt.epsilon.is_finite() && opt.epsilon > 0.0) {
        return Err(Error::Option { flag: "--epsilon", value: opt.epsilon.to_string(), allowed: "must be a finite number > 0 (rad)".into() });
    }
    if !(opt.max_error.is_finite() && opt.max_error > MIN_ERROR) {
        return Err(Error::Option { flag: "--max-error", value: opt.max_error.to_string(), allowed: format!("must be a finite number > {MIN_ERROR} (rad)") });
    }
    Ok(())
}

/// Smallest initial joint error of the closed-loop study, rad.
pub const MIN_ERROR: f64 = 1e-3;

/// What the study found.
pub struct SettleStudy {
    /// The comparison systems of the paper's bounds.
    pub systems: Vec<ComparisonSystem>,
    /// Each system from each initial value.
    pub rows: Vec<ComparisonRow>,
    /// The closed-loop runs.
    pub cases: Vec<CaseRow>,
    /// T_o + T_r + T_s evaluated as formulas, s.
    pub t_max_formula: f64,
}

impl SettleStudy {
    /// Each system's worst case against its bound.
    pub fn summaries(&self) -> Vec<SystemSummary<'_>> {
        self.systems
            .iter()
            .map(|s| {
                let worst = self.rows.iter().filter(|r| r.system == s.name).filter_map(|r| r.measured).reduce(f64::max);
                SystemSummary { system: s, worst_measured: worst, worst_ratio: s.bound.zip(worst).map(|(b, w)| w / b), exact_ratio: s.bound.zip(s.exact_worst_case).map(|(b, x)| x / b) }
            })
            .collect()
    }
}

/// Runs the study; each closed-loop run is reported to `progress`.
pub fn study(opt: &Options, progress: &dyn Progress) -> Result<SettleStudy, Error> {
    let base = setting("paper-fault");
    let (g, o1, o2) = (base.controllers.gfxtsmc, base.observers.fxtsmo, base.observers.fxtsosmo);
    // The FxTSOSMO error is simulated at the SPEC's example: the smooth rate of joint 1's fault.
    let l = joint_rates(&base)[0].additive_smooth;
    let k = fxtsosmo_best_k(&o2, l).ok_or_else(|| Error::Input("no gain satisfies (23) for joint 1's smooth fault rate".into()))?;
    let systems = paper_systems(&g, &o1, &o2, l, k).map_err(|e| Error::Input(e.to_string()))?;
    let z0s = log_space(1e-3, 1e8, 4);
    let rows = comparison_rows(&systems, &z0s, opt.tolerance);

    // The closed loop is compared with T_o + T_r + T_s evaluated as formulas: T_o for the
    // start-up without faults (L = 0), T_r for g = 1. Not proven (g < 1, sat): said so below.
    let nofault = ScenarioBounds::of(&setting("no-fault"))?;
    let t_r_formula = ftc_core::bounds::reaching_phase(&g, N).map_err(|e| Error::Input(e.to_string()))?.value.unwrap_or(f64::NAN);
    let t_max_formula = nofault.t_o_fxtsosmo.value.unwrap_or(f64::NAN) + t_r_formula + nofault.t_s.value.unwrap_or(f64::NAN);
    let cases = closed_loop(opt, progress)?;
    Ok(SettleStudy { systems, rows, cases, t_max_formula })
}

/// Writes settle.json, comparison.csv and closed_loop.csv into `out`; returns settle.json's path.
pub fn write(st: &SettleStudy, opt: &Options, out: &Path) -> Result<PathBuf, Error> {
    let groups = summarise(&st.cases);
    let file = serde_json::json!({
        "schema": 1,
        "comparison": { "tolerance": opt.tolerance, "integration": "adaptive Dormand-Prince 5(4), rtol 1e-10, events located by bisection", "systems": st.summaries(), "rows": st.rows },
        "closed_loop": {
            "epsilon": opt.epsilon, "seed": opt.seed, "cases": opt.cases, "initial_error_range": [MIN_ERROR, opt.max_error],
            "settings": SETTINGS.iter().map(|(n, d)| serde_json::json!({"name": n, "description": d})).collect::<Vec<_>>(),
            "t_max_formula": st.t_max_formula,
            "t_max_note": "T_o (FxTSOSMO, L = 0) + T_r (g = 1) + T_s evaluated as formulas; not a proven bound for this loop (g_i < 1 near s = 0, sat_cs instead of sign)",
            "groups": groups, "rows": st.cases,
        },
    });
    let json = out.join("settle.json");
    std::fs::write(&json, serde_json::to_string_pretty(&file).map_err(|e| Error::Input(e.to_string()))? + "\n").map_err(Error::io("write", &json))?;
    write_csvs(out, &st.rows, &st.cases)?;
    Ok(json)
}

fn comparison_rows(systems: &[ComparisonSystem], z0s: &[f64], tol: f64) -> Vec<ComparisonRow> {
    let jobs: Vec<(&ComparisonSystem, f64)> = systems.iter().flat_map(|s| z0s.iter().map(move |&z| (s, z))).collect();
    jobs.par_iter()
        .map(|&(s, z0)| {
            let r = s.law.settle(z0, tol, s.t_end);
            let ratio = s.bound.zip(r.time).map(|(b, t)| t / b);
            ComparisonRow { system: s.name, z0, measured: r.time, reference: s.law.reference_time(z0, tol), tail: r.tail, bound: s.bound, ratio }
        })
        .collect()
}

fn closed_loop(opt: &Options, progress: &dyn Progress) -> Result<Vec<CaseRow>, Error> {
    type Job = (usize, &'static str, (&'static str, Option<&'static str>));
    let jobs: Vec<Job> =
        (0..opt.cases).flat_map(|i| SETTINGS.iter().flat_map(move |(s, _)| CONTROLLERS.iter().map(move |c| (i, *s, *c)))).collect();
    progress.start(jobs.len(), 0);
    let rows: Result<Vec<CaseRow>, Error> = jobs
        .par_iter()
        .map(|&(i, name, (controller, observer))| {
            let row = one_case(opt, i, name, controller, observer);
            progress.advance(1);
            row
        })
        .collect();
    progress.finish();
    rows
}

fn one_case(opt: &Options, case: usize, name: &'static str, controller: &'static str, observer: Option<&str>) -> Result<CaseRow, Error> {
    let mut s = setting(name);
    let e0 = initial_error(opt.seed, case, opt.cases, MIN_ERROR, opt.max_error);
    s.initial.position_offset = e0.to_vec();
    let run = RunSpec { id: format!("{name}-{controller}-{case}"), scenario: s.name.clone(), controller: controller.into(), observer: observer.map(Into::into), monitors: vec![] };
    let mut p = BuiltRun::akb(&s, &run)?;
    let result = p.simulate();
    let rec = &result.recording;
    let t = rec.column("t").unwrap_or_default();
    let e: Vec<Vec<f64>> = (1..=N).map(|j| rec.column(&format!("e{j}")).unwrap_or_default()).collect();
    // Windows between distinct fault onsets: each fault restarts the convergence.
    let end = s.timing.duration;
    let mut cuts: Vec<f64> = s.faults.iter().map(|f| f.profile.onset).filter(|&o| o > 0.0 && o < end).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let bounds: Vec<f64> = std::iter::once(0.0).chain(cuts).chain(std::iter::once(end)).collect();
    let windows: Vec<[f64; 2]> = bounds.windows(2).map(|w| [w[0], w[1]]).collect();
    let idx = |x: f64| t.partition_point(|&v| v < x - 1e-9);
    let (mut settle, mut settle_all, mut max_abs_error) = (vec![], vec![], vec![]);
    for (w, [a, b]) in windows.iter().enumerate() {
        let (from, to) = (idx(*a), if w + 1 == windows.len() { t.len() } else { idx(*b) });
        // A run that stopped early has not settled in a window it did not finish.
        let finished = result.stop.is_none() || t.last().is_some_and(|&l| l >= *b);
        let per: [Option<f64>; N] = std::array::from_fn(|j| if finished { enter_and_stay(&t, &e[j], opt.epsilon, from, to) } else { None });
        settle_all.push(per.iter().copied().collect::<Option<Vec<f64>>>().map(|v| v.into_iter().fold(0.0, f64::max)));
        settle.push(per);
        max_abs_error.push(std::array::from_fn(|j| e[j].get(from..to).unwrap_or(&[]).iter().fold(0.0f64, |m, v| m.max(v.abs()))));
    }
    let magnitude = e0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Ok(CaseRow { case, setting: name, controller, e0, magnitude, completed: result.stop.is_none(), stop: result.stop.map(|s| s.message), windows, settle, settle_all, max_abs_error })
}

/// Start-up settling per (setting, controller): spread, and medians per decade of |e0|.
#[derive(Serialize)]
struct Group {
    setting: &'static str,
    controller: &'static str,
    runs: usize,
    completed: usize,
    settled: usize,
    min: Option<f64>,
    median: Option<f64>,
    max: Option<f64>,
    /// Least-squares slope of the start-up settling time against log10 |e0|, s per decade.
    slope_per_decade: Option<f64>,
    /// [decade start, median settling time, count].
    by_decade: Vec<(f64, Option<f64>, usize)>,
    /// Per later window (after each fault onset): runs that re-settled, and their worst time.
    recovery: Vec<(f64, usize, Option<f64>)>,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

fn summarise(cases: &[CaseRow]) -> Vec<Group> {
    let mut out = Vec::new();
    for (setting, _) in SETTINGS {
        for (controller, _) in CONTROLLERS {
            let rows: Vec<&CaseRow> = cases.iter().filter(|r| r.setting == setting && r.controller == controller).collect();
            let pts: Vec<(f64, f64)> = rows.iter().filter_map(|r| r.settle_all[0].map(|t| (r.magnitude.log10(), t))).collect();
            let ts: Vec<f64> = pts.iter().map(|p| p.1).collect();
            let slope = (pts.len() >= 2).then(|| {
                let n = pts.len() as f64;
                let (mx, my) = (pts.iter().map(|p| p.0).sum::<f64>() / n, ts.iter().sum::<f64>() / n);
                pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / pts.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>()
            });
            let decades = (MIN_ERROR.log10().floor() as i32..pts.iter().map(|p| p.0.ceil() as i32).max().unwrap_or(0)).map(f64::from);
            let by_decade = decades
                .map(|d| {
                    let v: Vec<f64> = pts.iter().filter(|p| p.0 >= d && p.0 < d + 1.0).map(|p| p.1).collect();
                    (10f64.powf(d), median(v.clone()), v.len())
                })
                .collect();
            let windows = rows.first().map_or(0, |r| r.windows.len());
            let recovery = (1..windows)
                .map(|w| {
                    let v: Vec<f64> = rows.iter().filter_map(|r| r.settle_all[w]).collect();
                    (rows[0].windows[w][0], v.len(), v.iter().copied().reduce(f64::max))
                })
                .collect();
            out.push(Group {
                setting,
                controller,
                runs: rows.len(),
                completed: rows.iter().filter(|r| r.completed).count(),
                settled: ts.len(),
                min: ts.iter().copied().reduce(f64::min),
                median: median(ts.clone()),
                max: ts.iter().copied().reduce(f64::max),
                slope_per_decade: slope,
                by_decade,
                recovery,
            });
        }
    }
    out
}

fn opt_s(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

fn write_csvs(dir: &Path, rows: &[ComparisonRow], cases: &[CaseRow]) -> Result<(), Error> {
    let mut a = String::from("system,z0,measured [s],reference [s],tail [s],bound [s],measured/bound\n");
    for r in rows {
        a += &format!("{},{:e},{},{},{},{},{}\n", r.system, r.z0, opt_s(r.measured), opt_s(r.reference), opt_s(r.tail), opt_s(r.bound), opt_s(r.ratio));
    }
    let mut b = String::from("case,setting,controller,e0_1 [rad],e0_2 [rad],e0_3 [rad],magnitude [rad],completed,window_start [s],window_end [s],settle_1 [s],settle_2 [s],settle_3 [s],settle_all [s],max_e1 [rad],max_e2 [rad],max_e3 [rad]\n");
    for c in cases {
        for (w, win) in c.windows.iter().enumerate() {
            let s: Vec<String> = c.settle[w].iter().map(|v| opt_s(*v)).collect();
            let m: Vec<String> = c.max_abs_error[w].iter().map(|v| format!("{v:e}")).collect();
            b += &format!("{},{},{},{:e},{:e},{:e},{:e},{},{},{},{},{},{}\n", c.case, c.setting, c.controller, c.e0[0], c.e0[1], c.e0[2], c.magnitude, c.completed, win[0], win[1], s.join(","), opt_s(c.settle_all[w]), m.join(","));
        }
    }
    for (name, text) in [("comparison.csv", a), ("closed_loop.csv", b)] {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(Error::io("write", &path))?;
    }
    Ok(())
}

/// What `ftc settle` prints: each system's worst case against its bound, and the closed loop's
/// settling per setting and controller.
pub fn summary(st: &SettleStudy, opt: &Options) -> String {
    let (systems, groups, t_max) = (st.summaries(), summarise(&st.cases), st.t_max_formula);
    let mut out = String::new();
    let mut line = |l: String| {
        out.push_str(&l);
        out.push('\n');
    };
    line(format!("Comparison systems, z0 = 1e-3 .. 1e8, settled when |z| < {:e} for good", opt.tolerance));
    line(format!("{:<12} {:>12} {:>10} {:>12} {:>15} {:>15}", "system", "worst [s]", "bound [s]", "exact [s]", "worst/bound", "exact/bound"));
    for s in systems {
        line(format!("{:<12} {:>12} {:>10} {:>12} {:>15} {:>15}", s.system.name, opt_s(s.worst_measured), opt_s(s.system.bound), opt_s(s.system.exact_worst_case), opt_s(s.worst_ratio), opt_s(s.exact_ratio)));
    }
    line(format!("\nClosed loop, {} random initial errors |e0|_inf in [{MIN_ERROR}, {}] rad (q'(0) = 0, so e'(0) = -q_d'(0) = (0, {:.3}, 0) rad/s as in the scenario), settled when every |e_i| < {} rad for good", opt.cases, opt.max_error, std::f64::consts::PI / 5.0, opt.epsilon));
    line(format!("T_o + T_r + T_s = {t_max:.3} s as formulas (not a proven bound here: g_i < 1 near s = 0, sat instead of sign)"));
    line(format!("{:<12} {:<8} {:>5} {:>8} {:>8} {:>9} {:>9} {:>9} {:>10}  recovery after faults (settled, worst s)", "setting", "ctrl", "runs", "complete", "settled", "min [s]", "median", "max [s]", "s/decade"));
    for g in groups {
        let rec: Vec<String> = g.recovery.iter().map(|(t, n, w)| format!("{t} s: {n}/{}, {}", g.runs, opt_s(*w))).collect();
        line(format!(
            "{:<12} {:<8} {:>5} {:>8} {:>8} {:>9} {:>9} {:>9} {:>10}  {}",
            g.setting, g.controller, g.runs, g.completed, g.settled, opt_s(g.min), opt_s(g.median), opt_s(g.max), opt_s(g.slope_per_decade), rec.join("; ")
        ));
    }
    out
}
