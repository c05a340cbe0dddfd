//! No call on the fixed path (nor on the dynamic path with a `Data`)
//! allocates: a counting global allocator sees zero allocations across
//! thousands of calls. This file is its own test binary, so the allocator
//! counts only this thread's allocations between the two readings.

use ftc_dynamics::{builtin, Data};
use ftc_test_support::alloc::{allocations, start_counting, CountingAllocator};
use nalgebra::{DVector, SVector, Vector3};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn no_allocation_per_call() {
    start_counting();
    let model = builtin("puma560").unwrap();
    let f = model.to_fixed::<6>().unwrap();
    let mut data = Data::new(&model);
    let p = Vector3::new(0.0, 0.0, 0.1);
    let mut sink = 0.0;
    let (dq, dqd) = (DVector::from_element(6, 0.3), DVector::from_element(6, -0.2));
    let before = allocations();
    for k in 0..2000 {
        let x = k as f64 * 1e-3;
        let q = SVector::<f64, 6>::from_fn(|i, _| x + i as f64 * 0.1);
        let qd = SVector::<f64, 6>::from_fn(|i, _| 0.5 - x * i as f64);
        let tau = f.rnea(&q, &qd, &qd);
        sink += tau[0] + f.bias(&q, &qd)[1] + f.gravity(&q)[2] + f.coriolis(&q, &qd)[3];
        sink += f.mass_matrix(&q)[(1, 2)] + f.forward_dynamics(&q, &qd, &tau)[4];
        sink += f.end_effector_pose(&q)[(0, 3)] + f.point_position(&q, 3, &p)[0] + f.jacobian(&q, 5, &p)[(2, 4)] + f.link_pose(&q, 2)[(1, 1)];
        sink += f.kinetic_energy(&q, &qd) + f.potential_energy(&q);
        // Dynamic path: results live in `data`.
        sink += model.rnea(&mut data, &dq, &dqd, &dqd)[0] + model.bias(&mut data, &dq, &dqd)[1] + model.gravity(&mut data, &dq)[2];
        sink += model.mass_matrix(&mut data, &dq)[(0, 1)] + model.jacobian(&mut data, &dq, 4, &p)[(0, 0)];
        let tau_d = model.rnea(&mut data, &dq, &dqd, &dqd)[0];
        sink += tau_d + model.end_effector_pose(&dq)[(2, 3)] + model.kinetic_energy(&mut data, &dq, &dqd);
    }
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the loop", after - before);
    // The counter does see allocations.
    let v = std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > after && v.len() == 16);
}
