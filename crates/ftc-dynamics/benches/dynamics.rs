//! 6-joint PUMA 560 (RTB model, armature included): RNEA, mass matrix (CRBA),
//! forward dynamics (CRBA + RNEA bias + Cholesky), fixed-size path; plus the
//! dynamic-size path and the 7-joint Panda for comparison.
//! Run: `cargo bench -p ftc-dynamics` (one core, `taskset -c 0` if shared).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ftc_dynamics::{builtin, Data};
use nalgebra::{DVector, SVector, Vector3};

fn bench(c: &mut Criterion) {
    let model = builtin("puma560").unwrap();
    let f = model.to_fixed::<6>().unwrap();
    let q = SVector::<f64, 6>::from([0.3, -0.7, 1.1, 0.4, -0.9, 0.2]);
    let qd = SVector::<f64, 6>::from([0.5, -1.0, 1.5, 1.2, -0.8, 0.6]);
    let qdd = SVector::<f64, 6>::from([-0.3, 0.8, 0.2, -1.1, 0.9, 1.4]);
    let tau = f.rnea(&q, &qd, &qdd);
    let mut g = c.benchmark_group("puma560 fixed");
    g.bench_function("rnea", |b| b.iter(|| f.rnea(black_box(&q), black_box(&qd), black_box(&qdd))));
    g.bench_function("bias", |b| b.iter(|| f.bias(black_box(&q), black_box(&qd))));
    g.bench_function("gravity", |b| b.iter(|| f.gravity(black_box(&q))));
    g.bench_function("mass_matrix", |b| b.iter(|| f.mass_matrix(black_box(&q))));
    g.bench_function("forward_dynamics", |b| b.iter(|| f.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau))));
    g.bench_function("end_effector_pose", |b| b.iter(|| f.end_effector_pose(black_box(&q))));
    g.bench_function("jacobian", |b| b.iter(|| f.jacobian(black_box(&q), 5, black_box(&Vector3::zeros()))));
    g.finish();

    let mut data = Data::new(&model);
    let (dq, dqd, dqdd, dtau) = (DVector::from_column_slice(q.as_slice()), DVector::from_column_slice(qd.as_slice()), DVector::from_column_slice(qdd.as_slice()), DVector::from_column_slice(tau.as_slice()));
    let mut g = c.benchmark_group("puma560 dynamic");
    g.bench_function("rnea", |b| b.iter(|| model.rnea(&mut data, black_box(&dq), black_box(&dqd), black_box(&dqdd))[0]));
    g.bench_function("mass_matrix", |b| b.iter(|| model.mass_matrix(&mut data, black_box(&dq))[0]));
    g.bench_function("forward_dynamics", |b| b.iter(|| model.forward_dynamics(&mut data, black_box(&dq), black_box(&dqd), black_box(&dtau))[0]));
    g.finish();

    let panda = builtin("panda").unwrap().to_fixed::<7>().unwrap();
    let q7 = SVector::<f64, 7>::from([0.1, -0.3, 0.2, -2.0, 0.3, 1.8, 0.5]);
    let qd7 = SVector::<f64, 7>::from([0.5, -0.5, 1.0, 0.5, -1.0, 1.0, 0.5]);
    let tau7 = panda.rnea(&q7, &qd7, &qd7);
    let mut g = c.benchmark_group("panda fixed");
    g.bench_function("rnea", |b| b.iter(|| panda.rnea(black_box(&q7), black_box(&qd7), black_box(&qd7))));
    g.bench_function("mass_matrix", |b| b.iter(|| panda.mass_matrix(black_box(&q7))));
    g.bench_function("forward_dynamics", |b| b.iter(|| panda.forward_dynamics(black_box(&q7), black_box(&qd7), black_box(&tau7))));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
