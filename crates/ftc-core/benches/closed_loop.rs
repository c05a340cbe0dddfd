//! Speed of the hot path: plant right-hand side, one plant sample, one control sample, one 40 s run.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use ftc_core::run::BuiltRun;
use ftc_core::control::{Controller, Reference};
use ftc_core::state::JointState;
use ftc_core::robot::RobotModel;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::trajectory::Trajectory;
use nalgebra::Vector3;

fn spec(id: &str) -> RunSpec {
    RunSpec::paper_runs().into_iter().find(|r| r.id == id).expect("paper run")
}

fn plant_rhs(c: &mut Criterion) {
    let x = JointState { q: Vector3::new(0.3, -0.7, 1.1), qd: Vector3::new(0.4, -0.2, 0.9) };
    let tau = Vector3::new(3.0, -20.0, 7.0);
    for (name, id) in [("paper-fault", "fault-gfxtsmc"), ("paper-lumped", "lumped-gfxtsmc")] {
        let s = Scenario::builtin(name).unwrap();
        let run = BuiltRun::akb(&s, &spec(id)).unwrap();
        // t = 25 s: every fault of the scenario is active.
        c.bench_function(&format!("plant_rhs/{name}"), |b| b.iter(|| run.plant.acceleration(black_box(25.0), black_box(&x), black_box(&tau))));
    }
    // One 1 ms sample of the plant: 10 RK4 substeps, 40 model evaluations.
    let run = BuiltRun::akb(&Scenario::paper_fault(), &spec("fault-gfxtsmc")).unwrap();
    c.bench_function("plant_sample/paper-fault", |b| b.iter(|| run.plant.integrate_sample(black_box(25.0), black_box(&x), black_box(&tau), 1e-4, 10)));
    // Four plants (four sweep cases) in lockstep over one sample, in SIMD lanes.
    let four: Vec<_> = (0..4).map(|_| BuiltRun::akb(&Scenario::paper_fault(), &spec("fault-gfxtsmc")).unwrap().plant).collect();
    let refs: Vec<_> = four.iter().collect();
    let xs: Vec<JointState<3>> = (0..4).map(|l| JointState { q: x.q.add_scalar(0.01 * l as f64), qd: x.qd }).collect();
    let taus = [tau; 4];
    c.bench_function("plant_sample_lanes/paper-fault-x4", |b| b.iter(|| ftc_core::plant::FaultyPlant::integrate_lanes(&refs, black_box(25.0), black_box(&xs), &taus, 1e-4, 10)));
    let robot = ftc_core::robot::Puma560Akb::new();
    c.bench_function("dynamics/puma560-akb", |b| b.iter(|| robot.dynamics(black_box(&x.q), black_box(&x.qd))));
}

fn control_sample(c: &mut Criterion) {
    let s = Scenario::paper_fault();
    let mut run = BuiltRun::akb(&s, &RunSpec { monitors: vec![], ..spec("fault-gfxtsmc") }).unwrap();
    let x = JointState { q: Vector3::new(0.3, -0.7, 1.1), qd: Vector3::new(0.4, -0.2, 0.9) };
    run.online.reset_with(&x.qd);
    // The online block's whole step: reference, model, observer, detector, identification, law.
    let mut t = 12.0;
    c.bench_function("control_sample/fxtsosmo+gfxtsmc", |b| {
        b.iter(|| {
            t += 1e-3;
            run.online.step(black_box(t), black_box(&x))
        })
    });
    let r: Reference<3> = run.online.trajectory().at(12.0);
    let mut ctl = ftc_core::control::NonsingularFixedTimeSmc::new(s.controllers.gfxtsmc);
    let d = run.online.nominal().dynamics(&x.q, &x.qd);
    c.bench_function("controller/gfxtsmc", |b| b.iter(|| ctl.torque(black_box(&x), &r, &d, &Vector3::zeros())));
}

fn full_run(c: &mut Criterion) {
    let mut g = c.benchmark_group("run_40s");
    g.sample_size(10);
    for id in ["fault-gfxtsmc", "fault-ctc", "lumped-gfxtsmc"] {
        let sp = spec(id);
        let s = Scenario::builtin(&sp.scenario).unwrap();
        g.bench_function(id, |b| {
            b.iter(|| {
                let mut p = BuiltRun::akb(&s, &sp).unwrap();
                p.simulate().recording.rows()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, plant_rhs, control_sample, full_run);
criterion_main!(benches);

