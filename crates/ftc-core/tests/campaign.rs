//! A campaign's runs are drawn from (seed, index) alone, stay inside the joint limits, and
//! each builds into a valid run of the population and fault it says it is.

use ftc_core::campaign::{CampaignSpec, FaultClassKind};
use ftc_core::run::AnyRun;
use ftc_core::scenario::{RunSpec, Scenario};

fn spec() -> CampaignSpec {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../campaigns/paper-robust.toml")).unwrap();
    toml::from_str(&text).unwrap()
}

fn qlim(base: &Scenario) -> Vec<Option<[f64; 2]>> {
    let robot = ftc_core::run::resolve_robot(base, std::path::Path::new(".")).unwrap();
    AnyRun::build(base, &RunSpec::of(base), &robot).unwrap().joint_limits()
}

#[test]
fn the_default_campaign_is_valid_and_every_sampled_run_builds() {
    let c = spec();
    let base = Scenario::builtin("paper-fault").unwrap();
    assert_eq!(c.validate(&base), vec![]);
    assert!(c.healthy.runs >= 5000 && c.runs() - c.healthy.runs >= 5000, "the default campaign holds 5000 healthy and 5000 faulty runs");
    let qlim = qlim(&base);
    assert!(qlim.iter().all(Option::is_some), "the PUMA 560 has joint ranges");
    let robot = ftc_core::run::resolve_robot(&base, std::path::Path::new(".")).unwrap();
    // Every 37th run: all populations, classes and motion kinds are among them.
    let mut kinds = std::collections::BTreeSet::new();
    for index in (0..c.runs()).step_by(37) {
        let (s, labels) = c.draw(index, &base, &qlim).unwrap();
        let run = AnyRun::build(&s, &RunSpec::of(&s), &robot);
        assert!(run.is_ok(), "run {index} ({labels:?}): {:?}", run.err());
        assert_eq!(labels.class.is_none(), s.faults.is_empty() && s.sensor_faults.is_empty(), "run {index}");
        if let Some(c) = labels.class {
            let sensor = spec().faults[c].kind.is_sensor();
            assert_eq!(sensor, !s.sensor_faults.is_empty(), "run {index}");
            assert_eq!(labels.joint, Some(if sensor { s.sensor_faults[0].joint } else { s.faults[0].joint }));
        }
        kinds.insert(format!("{:?}", labels.motion));
    }
    assert_eq!(kinds.len(), 3, "{kinds:?}");
    assert!(c.draw(c.runs(), &base, &qlim).is_none(), "no run past the last");
}

#[test]
fn a_run_is_drawn_from_seed_and_index_alone() {
    let c = spec();
    let base = Scenario::builtin("paper-fault").unwrap();
    let qlim = qlim(&base);
    let (a, la) = c.draw(6123, &base, &qlim).unwrap();
    let _ = c.draw(17, &base, &qlim);
    let (b, lb) = c.draw(6123, &base, &qlim).unwrap();
    assert_eq!((a.to_toml(), la.values()), (b.to_toml(), lb.values()));
    let mut other = c.clone();
    other.seed += 1;
    assert_ne!(other.draw(6123, &base, &qlim).unwrap().0.to_toml(), a.to_toml(), "the seed changes the draws");
}

#[test]
fn sizes_stay_in_their_class_range_and_loss_is_unsigned() {
    let c = spec();
    let base = Scenario::builtin("paper-fault").unwrap();
    let qlim = qlim(&base);
    for index in (c.healthy.runs..c.runs()).step_by(11) {
        let (_, l) = c.draw(index, &base, &qlim).unwrap();
        let class = &c.faults[l.class.unwrap()];
        let [lo, hi] = class.size;
        if class.kind != FaultClassKind::Stuck {
            assert!((lo..=hi).contains(&l.size.abs()), "run {index}: {} outside {lo}..{hi}", l.size);
        }
        if class.kind == FaultClassKind::Loss {
            assert!(l.size > 0.0);
        }
        let onset = l.onset.unwrap();
        assert!((c.onset[0]..=c.onset[1]).contains(&onset));
    }
}

#[test]
fn the_calibration_split_is_spread_evenly() {
    let c = spec().calibration;
    let picked: Vec<bool> = (0..10).map(|p| c.calibrates(p)).collect();
    assert_eq!(picked, [false, true, false, true, false, true, false, true, false, true]);
    let third = ftc_core::campaign::Calibration { fraction: 1.0 / 3.0, ..c };
    assert_eq!((0..300).filter(|&p| third.calibrates(p)).count(), 100);
}
