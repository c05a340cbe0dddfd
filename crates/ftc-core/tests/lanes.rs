//! Plants integrated together in SIMD lanes give, lane by lane, the bits of each plant alone.

use ftc_core::run::BuiltRun;
use ftc_core::fault::FaultKind;
use ftc_core::plant::FaultyPlant;
use ftc_core::state::JointState;
use ftc_core::robot::Puma560Akb;
use ftc_core::scenario::{RunSpec, Scenario};
use nalgebra::Vector3;

fn plant(base: fn() -> Scenario, id: &str, c: f64, onset: f64, rate: f64) -> FaultyPlant<Puma560Akb, 3> {
    let mut s = base();
    s.faults[0].profile.rate = rate;
    s.faults[1].profile.onset = onset;
    if let FaultKind::LossOfEffectiveness { c: cc } = &mut s.faults[1].kind {
        *cc = c;
    }
    let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap();
    BuiltRun::akb(&s, &spec).unwrap().plant
}

fn bits(r: &(JointState<3>, Vector3<f64>)) -> Vec<u64> {
    r.0.q.iter().chain(r.0.qd.iter()).chain(r.1.iter()).map(|v| v.to_bits()).collect()
}

fn check(base: fn() -> Scenario, id: &str) {
    let plants = [plant(base, id, 0.5, 20.0, 10.0), plant(base, id, 0.07, 19.94, 7.3), plant(base, id, 0.9, 12.0, 0.5), plant(base, id, 0.0, 30.0, 50.0)];
    let x: Vec<JointState<3>> = (0..4).map(|l| JointState { q: Vector3::new(0.3 + 0.1 * l as f64, -0.7, 1.1 - 0.2 * l as f64), qd: Vector3::new(0.4, -0.2 * l as f64, 0.9) }).collect();
    let tau: Vec<Vector3<f64>> = (0..4).map(|l| Vector3::new(3.0, -20.0 + l as f64, 7.0)).collect();
    // Before, across and after the onsets; partial groups of 1..=4 plants.
    for t in [5.0, 12.0, 19.9405, 25.0, 39.999] {
        for n in 1..=4 {
            let refs: Vec<&FaultyPlant<Puma560Akb, 3>> = plants[..n].iter().collect();
            let together = FaultyPlant::integrate_lanes(&refs, t, &x[..n], &tau[..n], 1e-4, 10);
            for l in 0..n {
                let alone = plants[l].integrate_sample(t, &x[l], &tau[l], 1e-4, 10);
                assert_eq!(bits(&together[l]), bits(&alone), "{id} t = {t}, {n} lanes, lane {l}");
            }
        }
    }
}

#[test]
fn lanes_equal_lone_plants_bit_for_bit() {
    check(Scenario::paper_fault, "fault-gfxtsmc");
}

#[test]
fn lanes_with_friction_and_disturbance_equal_lone_plants() {
    check(Scenario::paper_lumped, "lumped-gfxtsmc");
}
