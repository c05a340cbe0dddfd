//! `ftc tune`: reproducible whatever the threads, never worse than the start, lowers a real
//! cost within a small budget, and bad input named.

use ftc_core::scenario::Scenario;
use ftc_run::tune::{self, Options, TuneScenario};

/// paper-fault in 6 s: the three faults at 2 s, the cost's window after them.
fn short_fault() -> TuneScenario {
    let mut s = Scenario::paper_fault();
    s.name = "paper-fault-short".into();
    s.timing.duration = 6.0;
    for f in &mut s.faults {
        f.profile.onset = 2.0;
    }
    s.windows = vec![[0.0, 2.0], [2.0, 6.0]];
    TuneScenario { scenario: s, base_dir: ".".into() }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

#[test]
fn the_same_seed_writes_the_same_tune_json_on_one_thread_and_two() {
    let o = Options { seed: 5, ..Options::new("ctc", vec![short_fault()], 14) };
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    in_pool(1, || tune::run(&o, a.path())).unwrap();
    in_pool(2, || tune::run(&o, b.path())).unwrap();
    let read = |d: &tempfile::TempDir, f: &str| std::fs::read(d.path().join(f)).unwrap();
    assert_eq!(read(&a, "tune.json"), read(&b, "tune.json"));
    assert_eq!(read(&a, "ctc-tuned.toml"), read(&b, "ctc-tuned.toml"));
    let other = tune::tune(&Options { seed: 6, ..o }).unwrap();
    assert_ne!(serde_json::to_string(&other).unwrap().into_bytes(), read(&a, "tune.json"), "another seed, another search");
}

#[test]
fn a_small_ctc_tune_lowers_the_cost_and_never_rises_above_the_start() {
    let r = tune::tune(&Options::new("ctc", vec![short_fault()], 40)).unwrap();
    assert_eq!(r.evaluations, 40);
    assert!(r.best.cost < r.start.cost, "{} -> {}", r.start.cost, r.best.cost);
    assert!(r.generations.iter().all(|g| g.incumbent_cost <= r.start.cost));
    assert!(r.generations.windows(2).all(|w| w[1].incumbent_cost <= w[0].incumbent_cost));
    assert_eq!(r.start.gains["controllers.ctc.kp"], Scenario::paper_fault().controllers.ctc.kp);
}

#[test]
fn a_start_that_cannot_be_beaten_is_kept() {
    let only_start = tune::tune(&Options::new("tde", vec![short_fault()], 1)).unwrap();
    assert!(only_start.generations.is_empty() && only_start.evaluations == 1);
    assert_eq!((only_start.best.gains, only_start.best.cost), (only_start.start.gains, only_start.start.cost));
    // One wild candidate after the start: whatever it costs, the report's best is no worse.
    let r = tune::tune(&Options { sigma0: 3.0, ..Options::new("smc", vec![short_fault()], 2) }).unwrap();
    assert_eq!(r.generations.len(), 1);
    assert!(r.best.cost <= r.start.cost);
    if r.generations[0].best_cost >= r.start.cost {
        assert_eq!(r.best.gains, r.start.gains);
    }
}

#[test]
fn the_tuned_file_is_a_scenario_with_the_tuned_gains() {
    let d = tempfile::tempdir().unwrap();
    let r = tune::run(&Options::new("gfxtsmc", vec![short_fault()], 8), d.path()).unwrap();
    let s = ftc_run::scenario_file::load_scenario(&d.path().join("gfxtsmc-tuned.toml")).unwrap();
    assert_eq!(s.controllers.gfxtsmc.k1, r.best.gains["controllers.gfxtsmc.k1"]);
    assert_eq!(s.run.controller, "gfxtsmc");
    s.validate().unwrap();
}

#[test]
fn bad_input_names_the_field_the_value_and_what_is_allowed() {
    let e = tune::tune(&Options::new("pid", vec![short_fault()], 10)).unwrap_err().to_string();
    assert!(e.contains("law") && e.contains("pid") && e.contains("gfxtsmc"), "{e}");
    let e = tune::tune(&Options::new("ctc", vec![short_fault()], 0)).unwrap_err().to_string();
    assert!(e.contains("budget = 0") && e.contains("at least 1"), "{e}");
    let e = TuneScenario::named("paper-faults").unwrap_err().to_string();
    assert!(e.contains("scenario = paper-faults") && e.contains("paper-fault,"), "{e}");
    let e = tune::tune(&Options::new("ctc", Vec::new(), 10)).unwrap_err().to_string();
    assert!(e.contains("scenario"), "{e}");
}
