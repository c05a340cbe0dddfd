//! `ftc tune`: a law's gains tuned by CMA-ES against a stated cost ([`cost`]) over a set of
//! scenarios, with a budget counted in runs so that every law gets the same. Each
//! generation's candidates run in parallel on the sweep engine's lockstep groups, whose
//! results do not depend on the thread count, so a seed gives the same report on any machine.

pub mod cmaes;
pub mod cost;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ftc_core::scenario::{Scenario, CONTROLLERS};
use ftc_core::sweep::{apply, Axis, Case};
use rayon::prelude::*;
use serde::Serialize;

use crate::jobs::{self, Job};
use crate::Error;
use cost::CostWeights;

/// The gains CMA-ES varies per law (positive, searched in log space), as the scenario key
/// paths `controllers.LAW.KEY`. Exponents and bounds with interval constraints (alpha, gam,
/// m1, m2, lam and p/q of nftsmc, asmc's mu and max_gain) and tde's m_bar stay as given (its
/// scale `m_bar_scale` is tuned).
pub const TUNABLE: [(&str, &[&str]); 8] = [
    ("ctc", &["kp", "kd"]),
    ("nftsmc", &["k1", "k2", "k", "c_s"]),
    ("gfxtsmc", &["k1", "k2", "big_gamma", "c_s", "lam1", "lam2"]),
    ("smc", &["lam", "k", "phi"]),
    ("stsmc", &["lam", "k1", "k2"]),
    ("asmc", &["lam", "phi", "k0", "k_bar", "eps"]),
    ("tde", &["kp", "kd", "m_bar_scale"]),
    ("adrc", &["omega_c", "omega_o"]),
];

/// The tunable keys of `law` as scenario key paths, or what laws there are.
pub fn tunable_paths(law: &str) -> Result<Vec<String>, Error> {
    let keys = TUNABLE.iter().find(|(l, _)| *l == law).map(|(_, k)| *k);
    let keys = keys.ok_or_else(|| Error::Option { flag: "law", value: law.into(), allowed: format!("one of {}", CONTROLLERS.join(", ")) })?;
    Ok(keys.iter().map(|k| format!("controllers.{law}.{k}")).collect())
}

/// A scenario to tune on and the folder its robot files are relative to.
#[derive(Clone, Debug)]
pub struct TuneScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its file's folder (`.` for a built-in one).
    pub base_dir: PathBuf,
}

impl TuneScenario {
    /// A built-in scenario by name, or else a scenario file; an error lists the built-ins.
    pub fn named(name_or_file: &str) -> Result<Self, Error> {
        if let Some(scenario) = Scenario::builtin(name_or_file) {
            return Ok(TuneScenario { scenario, base_dir: PathBuf::from(".") });
        }
        let path = Path::new(name_or_file);
        if !path.is_file() {
            let allowed = format!("a built-in scenario ({}) or an existing scenario file", ftc_core::scenario::SCENARIOS.join(", "));
            return Err(Error::Option { flag: "scenario", value: name_or_file.into(), allowed });
        }
        let base_dir = path.parent().map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        Ok(TuneScenario { scenario: crate::scenario_file::load_scenario(path)?, base_dir })
    }
}

/// What to tune and how much.
#[derive(Clone, Debug)]
pub struct Options {
    /// The law, one of [`CONTROLLERS`].
    pub law: String,
    /// At least one; the cost is the mean over them.
    pub scenarios: Vec<TuneScenario>,
    /// Runs of one scenario, the start point's included.
    pub budget: usize,
    /// CMA-ES's seed.
    pub seed: u64,
    /// The cost's weights.
    pub weights: CostWeights,
    /// The initial step size in log space (0.5: about a factor 1.6 per standard deviation).
    pub sigma0: f64,
}

impl Options {
    /// Defaults for everything but the law, the scenarios and the budget.
    pub fn new(law: &str, scenarios: Vec<TuneScenario>, budget: usize) -> Self {
        Options { law: law.into(), scenarios, budget, seed: 0, weights: CostWeights::default(), sigma0: 0.5 }
    }
}

/// One generation's line of the report.
#[derive(Clone, Debug, Serialize)]
pub struct Generation {
    /// 1-based.
    pub generation: usize,
    /// Candidates run (fewer in a last generation cut by the budget).
    pub candidates: usize,
    /// The best cost among them.
    pub best_cost: f64,
    /// The best cost so far, the start point's included.
    pub incumbent_cost: f64,
    /// The step size the candidates were drawn with.
    pub sigma: f64,
}

/// Gains and their cost.
#[derive(Clone, Debug, Serialize)]
pub struct Point {
    /// Key path -> value.
    pub gains: BTreeMap<String, f64>,
    /// Mean cost over the scenarios.
    pub cost: f64,
}

/// tune.json: everything needed to judge and repeat the tune (nothing from the clock).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The law tuned.
    pub law: String,
    /// The scenarios' names.
    pub scenarios: Vec<String>,
    /// What the cost is.
    pub cost_definition: &'static str,
    /// Its weights.
    pub weights: CostWeights,
    /// The budget given, in runs of one scenario.
    pub budget: usize,
    /// Runs made (at most the budget).
    pub evaluations: usize,
    /// CMA-ES's seed.
    pub seed: u64,
    /// Candidates per full generation.
    pub population: usize,
    /// Initial step size in log space.
    pub sigma0: f64,
    /// What a candidate that fails the scenario's validation gets.
    pub invalid_candidates: &'static str,
    /// The scenario's gains.
    pub start: Point,
    /// The best point run, the start's if nothing beat it.
    pub best: Point,
    /// Per generation.
    pub generations: Vec<Generation>,
}

/// The gains as the sweep engine's axes and case, to set with `apply`.
fn gains_case(paths: &[String], gains: &[f64], index: usize) -> (Vec<Axis>, Case) {
    let axes = paths.iter().zip(gains).map(|(p, x)| Axis { path: p.clone(), values: Some(vec![*x]), range: None, steps: None }).collect();
    (axes, Case { index, values: gains.to_vec() })
}

/// `scenario` with the gains of a report's [`Point`] set (its name kept).
pub fn with_gains(scenario: &Scenario, gains: &BTreeMap<String, f64>) -> Result<Scenario, Error> {
    let (paths, values): (Vec<String>, Vec<f64>) = gains.iter().map(|(p, x)| (p.clone(), *x)).unzip();
    let (axes, case) = gains_case(&paths, &values, 0);
    let mut s = apply(scenario, &axes, &case)?;
    s.name = scenario.name.clone();
    Ok(s)
}

/// `base` with the gains set, renamed `NAME-LAW-tuned` and running the law (GFxTSMC keeps the
/// scenario's observer or gets the FxTSOSMO; another law drops it).
pub fn tuned_scenario(base: &Scenario, law: &str, gains: &BTreeMap<String, f64>) -> Result<Scenario, Error> {
    let mut s = with_gains(base, gains)?;
    s.name = format!("{}-{law}-tuned", base.name);
    if s.run.controller != law {
        s.run.controller = law.into();
        s.run.observer = if law == "gfxtsmc" { s.run.observer.or(Some("fxtsosmo".into())) } else { None };
    }
    Ok(s)
}

/// The mean cost of each candidate (its gains) over the scenarios; a candidate whose gains
/// fail `Scenario::validate` costs +inf (CMA-ES ranks it last) and is not run.
fn costs(o: &Options, paths: &[String], candidates: &[Vec<f64>]) -> Vec<f64> {
    let mut jobs = Vec::new();
    let mut owner = Vec::new();
    let mut valid = vec![true; candidates.len()];
    for (c, gains) in candidates.iter().enumerate() {
        let (axes, case) = gains_case(paths, gains, c);
        let built: Option<Vec<Job>> = o
            .scenarios
            .iter()
            .map(|t| {
                let s = apply(&t.scenario, &axes, &case).ok().filter(|s| s.validate().is_ok())?;
                let mut spec = jobs::run_spec(&s, Some(o.law.clone()), None, Vec::new());
                // Monitors only watch: they change no cost, only the time a run takes.
                spec.monitors.clear();
                Some(Job { spec, scenario: s, base_dir: t.base_dir.clone() })
            })
            .collect();
        match built {
            Some(js) => {
                owner.extend(std::iter::repeat_n(c, js.len()));
                jobs.extend(js);
            }
            None => valid[c] = false,
        }
    }
    let metrics: Vec<f64> = jobs
        .par_chunks(crate::sweep::group_size(jobs.len()))
        .flat_map_iter(|g| {
            jobs::metrics_lockstep(g, None).into_iter().zip(g).map(|(m, j)| m.map_or(f64::INFINITY, |m| cost::run_cost(&m, j.scenario.timing.duration, j.scenario.timing.sample_period, &o.weights))).collect::<Vec<_>>()
        })
        .collect();
    let mut sums = vec![0.0; candidates.len()];
    for (c, m) in owner.into_iter().zip(metrics) {
        sums[c] += m;
    }
    let n = o.scenarios.len() as f64;
    sums.into_iter().zip(valid).map(|(s, v)| if v { s / n } else { f64::INFINITY }).collect()
}

fn point(paths: &[String], gains: &[f64], cost: f64) -> Point {
    Point { gains: paths.iter().zip(gains).map(|(p, x)| (p.clone(), *x)).collect(), cost }
}

/// Checks the options before any run: the law, the budget, the scenarios and their start gains.
fn check(o: &Options, paths: &[String]) -> Result<Vec<f64>, Error> {
    if o.scenarios.is_empty() {
        return Err(Error::Option { flag: "scenario", value: "none".into(), allowed: "give at least one built-in scenario or scenario file".into() });
    }
    if o.budget < o.scenarios.len() {
        let allowed = format!("at least {} (one run of each scenario at the start gains), in runs of one scenario", o.scenarios.len());
        return Err(Error::Option { flag: "budget", value: o.budget.to_string(), allowed });
    }
    o.weights.check()?;
    if !(o.sigma0.is_finite() && o.sigma0 > 0.0) {
        return Err(Error::Option { flag: "sigma0", value: o.sigma0.to_string(), allowed: "a finite number > 0".into() });
    }
    for t in &o.scenarios {
        t.scenario.validate()?;
    }
    let mut v = toml::Value::try_from(&o.scenarios[0].scenario).map_err(|e| Error::Input(e.to_string()))?;
    paths
        .iter()
        .map(|p| match ftc_core::sweep::value_at(&mut v, p)?.as_float() {
            Some(x) if x > 0.0 && x.is_finite() => Ok(x),
            x => Err(Error::Input(format!("{p} = {x:?}: a tunable gain must start positive and finite (it is searched in log space)"))),
        })
        .collect()
}

/// Tunes; the report is the same for the same options whatever the thread count.
pub fn tune(o: &Options) -> Result<Report, Error> {
    let paths = tunable_paths(&o.law)?;
    let start = check(o, &paths)?;
    let start_cost = costs(o, &paths, std::slice::from_ref(&start))[0];
    let mut used = o.scenarios.len();
    let mut best = (start_cost, start.clone());
    let mut es = cmaes::Cmaes::new(start.iter().map(|g| g.ln()).collect(), o.sigma0, o.seed);
    let mut generations = Vec::new();
    while used + o.scenarios.len() <= o.budget {
        let count = es.lambda().min((o.budget - used) / o.scenarios.len());
        let sigma = es.sigma();
        let xs = es.ask(count);
        let gains: Vec<Vec<f64>> = xs.iter().map(|x| x.iter().map(|v| v.exp()).collect()).collect();
        let fs = costs(o, &paths, &gains);
        used += count * o.scenarios.len();
        let (gen_best, i) = fs.iter().enumerate().fold((f64::INFINITY, 0), |(b, bi), (i, &f)| if f < b { (f, i) } else { (b, bi) });
        // The incumbent only changes for a strictly lower cost, so the start is kept on ties.
        if gen_best < best.0 {
            best = (gen_best, gains[i].clone());
        }
        if count == es.lambda() {
            es.tell(&xs, &fs);
        }
        generations.push(Generation { generation: generations.len() + 1, candidates: count, best_cost: gen_best, incumbent_cost: best.0, sigma });
    }
    Ok(Report {
        law: o.law.clone(),
        scenarios: o.scenarios.iter().map(|t| t.scenario.name.clone()).collect(),
        cost_definition: cost::DEFINITION,
        weights: o.weights,
        budget: o.budget,
        evaluations: used,
        seed: o.seed,
        population: es.lambda(),
        sigma0: o.sigma0,
        invalid_candidates: "cost +inf (ranked last by CMA-ES, never run)",
        start: point(&paths, &start, start_cost),
        best: point(&paths, &best.1, best.0),
        generations,
    })
}

/// Tunes and writes `out/tune.json` and `out/LAW-tuned.toml` (the first scenario with the
/// best gains).
pub fn run(o: &Options, out: &Path) -> Result<Report, Error> {
    let report = tune(o)?;
    let tuned = tuned_scenario(&o.scenarios[0].scenario, &o.law, &report.best.gains)?;
    std::fs::create_dir_all(out).map_err(Error::io("create", out))?;
    crate::output::write_json(&report, &out.join("tune.json"))?;
    let toml_path = out.join(format!("{}-tuned.toml", o.law));
    std::fs::write(&toml_path, tuned.to_toml()).map_err(Error::io("write", &toml_path))?;
    Ok(report)
}

/// The printed summary: start and tuned gains and costs.
pub fn table(r: &Report) -> String {
    let mut s = format!("{} on {}: {} runs of {} (seed {}, population {})\n", r.law, r.scenarios.join(", "), r.evaluations, r.budget, r.seed, r.population);
    s += &format!("cost: {}\n", r.cost_definition);
    s += &format!("{:<32} {:>12} {:>12}\n", "", "start", "tuned");
    for (k, v) in &r.start.gains {
        s += &format!("{:<32} {:>12.5e} {:>12.5e}\n", k, v, r.best.gains[k]);
    }
    s += &format!("{:<32} {:>12.5e} {:>12.5e}\n", "cost", r.start.cost, r.best.cost);
    s
}
