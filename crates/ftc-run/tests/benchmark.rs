//! `ftc benchmark`: the same bytes whatever the threads, each condition the fault scenario
//! changed by its rule and in nothing else, tuned gains never worse than the given ones on the
//! scenario they were tuned on, the verdicts computed from the runs, bad input named.

use std::collections::BTreeMap;

use ftc_core::scenario::{peak_demand, peak_faulted_demand, Scenario};
use ftc_run::benchmark::conditions::{DRY_FRICTION_FRACTION, LIMIT_HEADROOM, NOISE, PAYLOAD, TUNE_TIME_SCALE, VISCOUS_REFERENCE_SPEED};
use ftc_core::observer::IdentifiedKind;
use ftc_run::benchmark::{self, Arm, DetectorRecord, Identified, Options, RunRecord, CONDITIONS};
use ftc_run::tune::{cost::CostWeights, TuneScenario};
use ftc_run::NoProgress;

/// paper-fault in 6 s, the faults at 2 s and 4 s.
fn short_fault() -> TuneScenario {
    let mut s = Scenario::paper_fault();
    s.name = "paper-fault-short".into();
    s.timing.duration = 6.0;
    for f in &mut s.faults {
        f.profile.onset = if f.joint == 1 { 2.0 } else { 4.0 };
    }
    s.windows = vec![[0.0, 2.0], [2.0, 4.0], [4.0, 6.0]];
    TuneScenario { scenario: s, base_dir: ".".into() }
}

fn small(budget: usize) -> Options {
    Options { arms: vec![short_fault()], laws: vec!["ctc".into(), "gfxtsmc".into()], conditions: vec!["fault".into(), "limits".into()], budget, seed: 3, weights: CostWeights::default() }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(f)
}

#[test]
fn the_benchmark_writes_the_same_bytes_on_one_thread_and_two() {
    let o = small(6);
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for (threads, dir) in [(1, &a), (2, &b)] {
        let r = in_pool(threads, || benchmark::benchmark(&o, &NoProgress)).unwrap();
        benchmark::write(&r, dir.path()).unwrap();
    }
    for f in ["benchmark.json", "runs.csv", "benchmark.md", "tuned/paper-fault-short-ctc.toml", "tuned/paper-fault-short-gfxtsmc.toml"] {
        let read = |d: &tempfile::TempDir| std::fs::read(d.path().join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(read(&a) == read(&b), "{f} differs between 1 and 2 threads");
    }
    // The tuned file is a scenario that runs the law with the tuned gains.
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(a.path().join("benchmark.json")).unwrap()).unwrap();
    let s = ftc_run::scenario_file::load_scenario(&a.path().join("tuned/paper-fault-short-ctc.toml")).unwrap();
    let kp = r["tuning"][0]["best"]["gains"]["controllers.ctc.kp"].as_f64().unwrap();
    assert_eq!((s.run.controller.as_str(), s.controllers.ctc.kp), ("ctc", kp));
}

#[test]
fn tuned_gains_are_never_worse_on_the_tuning_scenario_and_every_case_runs_both_sets() {
    let r = benchmark::benchmark(&small(8), &NoProgress).unwrap();
    assert_eq!(r.tuning.len(), 2);
    for t in &r.tuning {
        assert!(t.best.cost <= t.start.cost, "{}: {} -> {}", t.law, t.start.cost, t.best.cost);
        assert_eq!((t.evaluations, t.scenario.as_str()), (8, "paper-fault-short/tune"));
    }
    // arms x conditions x laws x {given, tuned}, in that order.
    assert_eq!(r.runs.len(), 2 * 2 * 2);
    let order: Vec<(&str, &str, &str)> = r.runs.iter().map(|x| (x.condition.as_str(), x.law.as_str(), x.gains)).collect();
    assert_eq!(order[..4], [("fault", "ctc", "given"), ("fault", "ctc", "tuned"), ("fault", "gfxtsmc", "given"), ("fault", "gfxtsmc", "tuned")]);
    // The given run is the scenario's own run: the same cost as a plain run of it.
    let plain = ftc_run::jobs::Job::builtin(ftc_run::jobs::run_spec(&short_fault().scenario, Some("ctc".into()), None, vec!["fxtsosmo".into(), "momentum".into()]), short_fault().scenario).metrics().unwrap();
    assert_eq!(r.runs[0].tracking_rms, plain.tracking_rms.iter().map(|j| j[2]).collect::<Vec<_>>());
    // Identification against the truth of paper-fault's faults, as the run's metrics say it.
    let id = &r.runs[0].detection["fxtsosmo"].identification;
    assert_eq!(id.iter().map(|i| (i.joint, i.true_kind, i.true_loss)).collect::<Vec<_>>(), [(1, IdentifiedKind::Additive, None), (2, IdentifiedKind::Loss, Some(0.5)), (3, IdentifiedKind::Loss, Some(0.35))]);
    let m = &plain.identification["fxtsosmo"];
    assert_eq!(id.iter().map(|i| (i.kind, i.loss)).collect::<Vec<_>>(), (0..3).map(|j| (m.kind[j], m.loss[j])).collect::<Vec<_>>());
}

#[test]
fn each_condition_is_the_fault_scenario_changed_by_its_rule_and_in_nothing_else() {
    for name in ["paper-fault", "panda-fault"] {
        let arm = Arm::new(TuneScenario::named(name).unwrap()).unwrap();
        let base = arm.scenario("fault").unwrap();
        let model = if name == "panda-fault" { ftc_dynamics::builtin("panda").unwrap() } else { ftc_core::run::lock(&ftc_dynamics::builtin("puma560-akb").unwrap(), &[(4, 0.0), (5, 0.0), (6, 0.0)]).unwrap() };
        assert_eq!(arm.demand, peak_demand(&model, &base.trajectory, base.timing.duration));
        assert_eq!(Some(arm.faulted_demand.clone()), peak_faulted_demand(&model, &base));
        for c in CONDITIONS {
            let mut s = arm.scenario(c).unwrap();
            s.validate().unwrap_or_else(|e| panic!("{name}/{c}: {e}"));
            assert_eq!(s.name, format!("{name}/{c}"));
            match c {
                "friction" => {
                    let p = s.plant.take().unwrap();
                    for i in 0..arm.joints {
                        assert_eq!(p.frictionloss[i], DRY_FRICTION_FRACTION * arm.demand[i]);
                        assert_eq!(p.damping[i] * VISCOUS_REFERENCE_SPEED, p.frictionloss[i]);
                    }
                }
                "payload" => {
                    assert_eq!(s.plant.take().unwrap().payload, PAYLOAD);
                    if name == "paper-fault" {
                        assert_eq!((s.robot.builtin.as_deref(), s.robot.lock.len()), (Some("puma560-akb-links"), 3), "the closed form carries no payload");
                        s.robot = base.robot.clone();
                    }
                }
                "noise" => {
                    let n = s.noise.take().unwrap();
                    assert_eq!((n.position_std, n.velocity_std), (vec![NOISE.0; arm.joints], vec![NOISE.1; arm.joints]));
                }
                "limits" => {
                    let l = s.torque_limit.take().unwrap();
                    assert_eq!(l, arm.faulted_demand.iter().map(|d| LIMIT_HEADROOM * d).collect::<Vec<_>>());
                    // The ideal demand is above the fault-free one where a fault acts.
                    assert!(arm.faulted_demand[1] > arm.demand[1] && arm.faulted_demand[2] > arm.demand[2]);
                }
                _ => {}
            }
            s.name = base.name.clone();
            assert_eq!(s, base, "{name}/{c} differs from the fault scenario beyond its rule");
        }
        let t = arm.tune_scenario().scenario;
        assert_eq!(t.timing.duration, TUNE_TIME_SCALE * base.timing.duration);
        assert!(t.faults.iter().zip(&base.faults).all(|(a, b)| a.profile.onset == TUNE_TIME_SCALE * b.profile.onset));
    }
}

/// Joint 1 has an additive fault, joint 2 a loss of 0.5; the identification says `kinds` and,
/// for a loss, 0.5 + `loss_error`.
fn run(law: &str, cost: f64, completed: bool, delays: Vec<Option<f64>>, alarms: u32, kinds: [Option<IdentifiedKind>; 2], loss_error: f64) -> RunRecord {
    let truth = [(IdentifiedKind::Additive, None), (IdentifiedKind::Loss, Some(0.5))];
    let identification = kinds.iter().zip(truth).enumerate().map(|(j, (kind, (true_kind, true_loss)))| Identified { joint: j + 1, true_kind, true_loss, kind: *kind, loss: (*kind == Some(IdentifiedKind::Loss)).then_some(0.5 + loss_error) }).collect();
    let detection: BTreeMap<String, DetectorRecord> = [("fxtsosmo".to_string(), DetectorRecord { delay: delays.into_iter().enumerate().map(|(j, d)| (j + 1, d)).collect(), false_alarms: vec![alarms, 0], healthy_seconds: vec![1800.0, 1800.0], identification })].into();
    RunRecord { arm: "a".into(), condition: "fault".into(), law: law.into(), gains: "given", completed, t_end: 1.0, stop: None, cost, tracking_rms: vec![Some(cost)], torque_rms: vec![1.0], torque_max: vec![1.0], chatter: vec![0.0], detection }
}

/// The verdicts from records whose answers are known: the stopped run is last whatever its
/// tracking, GFxTSMC's place counts from 1, detection pools the runs with exact intervals.
#[test]
fn the_summary_ranks_by_cost_and_pools_detection_exactly() {
    let laws: Vec<String> = ["ctc", "gfxtsmc", "tde"].map(String::from).to_vec();
    let (a, l) = (Some(IdentifiedKind::Additive), Some(IdentifiedKind::Loss));
    let runs = vec![run("ctc", 0.5, true, vec![Some(0.1), None], 1, [a, l], 0.25), run("gfxtsmc", 0.2, true, vec![Some(0.3), Some(0.2)], 0, [l, l], -0.125), run("tde", 101.0, false, vec![None, None], 2, [None, a], 0.0)];
    let s = benchmark::summarise(&runs, &laws);
    let k = &s.rankings[0];
    assert_eq!(k.order.iter().map(|p| p.law.as_str()).collect::<Vec<_>>(), ["gfxtsmc", "ctc", "tde"]);
    assert_eq!((k.gfxtsmc_place, k.best_tracking.clone()), (Some(1), Some(("gfxtsmc".to_string(), 0.2))));
    let w: Vec<(usize, usize)> = s.wins.iter().map(|w| (w.first, w.completed)).collect();
    assert_eq!(w, [(0, 1), (1, 1), (0, 0)]);
    let d = &s.detection[0];
    assert_eq!((d.faults, d.detected, d.false_alarms), (6, 3, 3));
    assert_eq!(d.healthy_joint_hours, 3.0);
    let delay = d.delay.unwrap();
    assert_eq!((delay.count, delay.median, delay.max), (3, 0.2, 0.3));
    let cp = ftc_run::evaluate::clopper_pearson(3, 6, 0.95);
    assert_eq!(d.detection_probability, cp);
    // 3 of 6: the exact interval is (0.1181, 0.8819), symmetric about 1/2.
    assert!((cp.lower - 0.118_117).abs() < 1e-5 && (cp.upper + cp.lower - 1.0).abs() < 1e-9, "{cp:?}");
    assert_eq!(d.false_alarm_rate.unwrap().estimate, 1.0);
    // Kinds right: ctc 2, gfxtsmc 1 (joint 2), tde 0; loss errors 0.25 and 0.125 (joint 2 of ctc
    // and gfxtsmc; gfxtsmc's joint 1 is no loss).
    assert_eq!(d.kind_right, ftc_run::evaluate::clopper_pearson(3, 6, 0.95));
    let e = d.loss_error.unwrap();
    assert_eq!((e.count, e.max), (2, 0.25));
}

#[test]
fn bad_options_name_the_field_the_value_and_what_is_allowed() {
    let e = |o: Options| benchmark::benchmark(&o, &NoProgress).unwrap_err().to_string();
    let msg = e(Options { laws: vec!["pid".into()], ..small(0) });
    assert!(msg.contains("law = pid") && msg.contains("gfxtsmc"), "{msg}");
    let msg = e(Options { conditions: vec!["wind".into()], ..small(0) });
    assert!(msg.contains("condition = wind") && msg.contains("friction"), "{msg}");
    let msg = e(Options { budget: 1, ..small(0) });
    assert!(msg.contains("budget = 1") && msg.contains("at least 2"), "{msg}");
    let msg = e(Options { weights: CostWeights { chatter: -1.0, ..CostWeights::default() }, ..small(0) });
    assert!(msg.contains("w-chatter = -1") && msg.contains(">= 0"), "{msg}");
    let msg = e(Options { arms: vec![], ..small(0) });
    assert!(msg.contains("arm = none"), "{msg}");
    let mut quintic = short_fault();
    quintic.scenario.trajectory = ftc_core::scenario::TrajectorySpec::Quintic { start: vec![-1.0, 0.0, -1.0], goal: vec![-0.9, 0.1, -0.9], t0: 0.0, duration: 1.0 };
    let msg = e(Options { arms: vec![quintic], ..small(0) });
    assert!(msg.contains("paper-fault-short") && msg.contains("harmonic"), "{msg}");
}
