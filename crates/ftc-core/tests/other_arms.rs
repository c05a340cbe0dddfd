//! `paper-fault` carried to other arms (`Scenario::paper_fault_on`): the reference stays in the
//! model's ranges, the faults have the sizes the rule states, the paper's three laws run.

use ftc_core::run::{resolve_robot, AnyRun};
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::fault::FaultKind;
use ftc_core::trajectory::Trajectory;
use ftc_dynamics::Model;
use nalgebra::SVector;

/// The derived built-ins, their engine model and joint count.
const ARMS: [(&str, &str); 2] = [("panda-fault", "panda"), ("puma560-ranged-fault", "puma560")];

fn model(robot: &str) -> Model {
    ftc_dynamics::builtin(robot).unwrap()
}

/// Per joint at every sample of the run: q_d inside qlim, |q_d'| <= 1 rad/s, and q(0) inside.
fn walk<const N: usize>(s: &Scenario, m: &Model) -> Vec<(f64, f64)> {
    let traj = s.trajectory::<N>();
    let qlim: Vec<[f64; 2]> = m.joints().iter().map(|j| j.qlim.unwrap()).collect();
    let mut worst = vec![(f64::INFINITY, 0.0f64); N];
    for k in 0..=s.timing.intervals() {
        let r = traj.at(k as f64 * s.timing.sample_period);
        for i in 0..N {
            let margin = (r.q[i] - qlim[i][0]).min(qlim[i][1] - r.q[i]);
            worst[i] = (worst[i].0.min(margin), worst[i].1.max(r.qd[i].abs()));
        }
    }
    let q0 = traj.at(0.0).q + SVector::<f64, N>::from_column_slice(&s.initial.position_offset);
    for i in 0..N {
        assert!(q0[i] > qlim[i][0] && q0[i] < qlim[i][1], "{}: q{}(0) = {} outside {:?}", s.name, i + 1, q0[i], qlim[i]);
    }
    worst
}

#[test]
fn derived_references_stay_inside_joint_and_velocity_limits() {
    for (name, robot) in ARMS {
        let s = Scenario::builtin(name).unwrap();
        let m = model(robot);
        assert_eq!(s.timing.duration, 40.0);
        let worst = match m.dof() {
            7 => walk::<7>(&s, &m),
            6 => walk::<6>(&s, &m),
            n => panic!("{name}: {n} joints"),
        };
        for (i, (margin, speed)) in worst.iter().enumerate() {
            let [lo, hi] = m.joints()[i].qlim.unwrap();
            // Half of each half-range stays free: a quarter of the range on either side.
            assert!(*margin >= 0.25 * (hi - lo) - 1e-9 || *speed >= 1.0 - 1e-9, "{name} joint {}: margin {margin} of range [{lo}, {hi}]", i + 1);
            assert!(*margin > 0.0, "{name} joint {}: q_d leaves [{lo}, {hi}] by {}", i + 1, -margin);
            assert!(*speed <= 1.0 + 1e-9, "{name} joint {}: |q_d'| reaches {speed} rad/s > 1", i + 1);
        }
        // The run's own check agrees (the derived scenarios refuse a reference outside qlim).
        let robot_model = resolve_robot(&s, std::path::Path::new(".")).unwrap();
        AnyRun::build(&s, &RunSpec::of(&s), &robot_model).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

/// Peak |tau_1| of inverse dynamics along q_d at every control sample (the rule walks 10 ms).
fn peak_tau1<const N: usize>(s: &Scenario, m: &Model) -> f64 {
    let fixed = m.to_fixed::<N>().unwrap();
    let traj = s.trajectory::<N>();
    (0..=s.timing.intervals()).map(|k| traj.at(k as f64 * s.timing.sample_period)).map(|r| fixed.rnea(&r.q, &r.qd, &r.qdd)[0].abs()).fold(0.0, f64::max)
}

#[test]
fn fault_sizes_follow_the_rule() {
    for (name, robot) in ARMS {
        let s = Scenario::builtin(name).unwrap();
        let m = model(robot);
        let peak = if m.dof() == 7 { peak_tau1::<7>(&s, &m) } else { peak_tau1::<6>(&s, &m) };
        assert_eq!(s.faults.len(), 3, "{name}: one additive fault and two losses");
        let f1 = &s.faults[0];
        assert_eq!((f1.joint, f1.profile.onset), (1, 10.0));
        let FaultKind::AdditiveTorque { signal } = &f1.kind else { panic!("{name}: joint 1's fault is {:?}, not in N m", f1.kind) };
        // The signal's peak over a full period of its 0.5 rad/s terms.
        let size = (0..=12_566).map(|k| signal.eval(k as f64 * 1e-3).abs()).fold(0.0, f64::max);
        assert!((size - 0.5 * peak).abs() <= 0.01 * peak, "{name}: additive peak {size} N m, rule 0.5 x {peak} N m");
        // The paper's shape: 9 sin + 20.5 cos, scaled.
        let ratio = signal.terms[0].sin / 9.0;
        assert!((signal.terms[1].cos / 8.5 - ratio).abs() < 1e-12 && (signal.terms[2].cos / 12.0 - ratio).abs() < 1e-12);
        for (f, joint, c) in [(&s.faults[1], 2, 0.5), (&s.faults[2], 3, 0.35)] {
            assert_eq!((f.joint, f.profile.onset), (joint, 20.0), "{name}");
            assert!(matches!(f.kind, FaultKind::LossOfEffectiveness { c: got } if got == c), "{name}: joint {joint}: {:?}", f.kind);
        }
    }
}

/// The measured outcome, not a wish: on the 6-joint Puma560 the three laws finish; on the Panda
/// (RTB's model: no motor inertia, so M is small against the paper's acceleration-unit gains)
/// CTC finishes while NFTSMC and GFxTSMC diverge after the losses of effectiveness at 20 s.
/// The defaults stay untuned; results/other-arms.md says so.
#[test]
fn the_three_laws_on_the_derived_scenarios_end_as_measured() {
    // (scenario, law, Some(stop window) when the run is measured to stop).
    let expected: [(&str, &str, Option<[f64; 2]>); 6] = [
        ("panda-fault", "ctc", None),
        ("panda-fault", "nftsmc", Some([20.0, 25.0])),
        ("panda-fault", "gfxtsmc", Some([20.0, 40.0])),
        ("puma560-ranged-fault", "ctc", None),
        ("puma560-ranged-fault", "nftsmc", None),
        ("puma560-ranged-fault", "gfxtsmc", None),
    ];
    for (name, _) in ARMS {
        let s = Scenario::builtin(name).unwrap();
        let robot = resolve_robot(&s, std::path::Path::new(".")).unwrap();
        for spec in RunSpec::fault_runs(name, name) {
            let m = AnyRun::build(&s, &spec, &robot).unwrap().simulate(&spec, &s).metrics;
            let (_, _, stop) = expected.iter().find(|(n, l, _)| *n == name && *l == spec.controller).unwrap();
            match stop {
                None => assert!(m.completed, "{}: stopped at {} s ({:?})", spec.id, m.t_end, m.stop),
                Some([from, to]) => assert!(!m.completed && m.t_end > *from && m.t_end < *to, "{}: completed {} at {} s, measured to stop in ({from}, {to}) s", spec.id, m.completed, m.t_end),
            }
        }
    }
}

/// The ideal fault-tolerant demand against a second computation: CRBA's M and the bias at each
/// 10 ms of the trajectory's own evaluation, with an acceleration fault, a torque fault and a
/// loss put on by hand: `(M (q_d'' - phi) + b - f) / (1 - c gamma)`. Without faults it is the
/// fault-free demand exactly; a total loss is infinite.
#[test]
fn the_faulted_demand_is_the_faulted_plants_inverse_dynamics() {
    use ftc_core::fault::{Fault, TimeProfile, TrigSeries, TrigTerm};
    use ftc_core::scenario::{peak_demand, peak_faulted_demand};
    let mut s = Scenario::builtin("panda-fault").unwrap();
    let m = model("panda");
    let mut healthy = s.clone();
    healthy.faults.clear();
    assert_eq!(peak_faulted_demand(&m, &healthy).unwrap(), peak_demand(&m, &s.trajectory, s.timing.duration));
    let phi = TrigSeries { offset: 0.5, terms: vec![TrigTerm { sin: 2.0, cos: 0.0, omega: 0.7 }] };
    s.faults.push(Fault { joint: 4, profile: TimeProfile::exponential(5.0, 3.0), kind: FaultKind::Additive { signal: phi.clone() } });
    let got = peak_faulted_demand(&m, &s).unwrap();
    let fixed = m.to_fixed::<7>().unwrap();
    let traj = s.trajectory::<7>();
    let mut want = [0.0f64; 7];
    for k in 0..=4000 {
        let t = k as f64 * 0.01;
        let r = traj.at(t);
        let mut qdd = r.qdd;
        let mut f = SVector::<f64, 7>::zeros();
        let mut kept = SVector::<f64, 7>::repeat(1.0);
        for fault in &s.faults {
            let (j, g) = (fault.joint - 1, fault.profile.gamma(t));
            match &fault.kind {
                FaultKind::Additive { signal } => qdd[j] -= g * signal.eval(t),
                FaultKind::AdditiveTorque { signal } => f[j] += g * signal.eval(t),
                FaultKind::LossOfEffectiveness { c } => kept[j] *= 1.0 - c * g,
                FaultKind::LiteralTorqueProportional { .. } => unreachable!(),
            }
        }
        let tau = fixed.mass_matrix(&r.q) * qdd + fixed.bias(&r.q, &r.qd) - f;
        for i in 0..7 {
            want[i] = want[i].max(tau[i].abs() / kept[i]);
        }
    }
    for i in 0..7 {
        assert!((got[i] - want[i]).abs() <= 1e-9 * want[i].max(1.0), "joint {}: {} against {}", i + 1, got[i], want[i]);
    }
    s.faults.push(Fault { joint: 6, profile: TimeProfile { onset: 1.0, rate: 1.0, ramp: Some(0.0) }, kind: FaultKind::LossOfEffectiveness { c: 1.0 } });
    assert_eq!(peak_faulted_demand(&m, &s).unwrap()[5], f64::INFINITY);
}
