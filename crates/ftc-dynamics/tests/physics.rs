//! Physics checks without reference data, on random states (proptest):
//!
//! * M symmetric positive definite;
//! * passivity: `Ṁ − 2C` skew-symmetric. `Ṁ` by central differences of CRBA
//!   along qd; `C` from RNEA alone: `c(u) = C(q, u) u` is a quadratic form in
//!   u whose symmetric bilinear form holds the Christoffel symbols, so column j
//!   of the Christoffel C is `½ (c(e_j + qd) − c(e_j) − c(qd))` (exact up to
//!   rounding). This ties RNEA's velocity terms to CRBA's M;
//! * Christoffel consistency: `G = ∂V/∂q` (central differences of the
//!   potential energy);
//! * inverse then forward dynamics returns qdd;
//! * the Jacobian matches finite differences of the point position and the
//!   link rotation;
//! * a locked model is the sub-block of the full one;
//! * energy is conserved by an unforced frictionless RK4 simulation, with the
//!   drift shrinking as dt⁴.

use ftc_dynamics::{builtin, Data, DhConvention, DhLink, DhTable, FixedModel, InertiaSpec, Model};
use nalgebra::{DVector, Matrix3, SMatrix, SVector, Vector3};
use proptest::prelude::*;

/// A 6-joint arm with a prismatic joint (Stanford-arm layout), physical inertias.
fn stanford_like() -> Model {
    use std::f64::consts::FRAC_PI_2;
    let i = |x: f64, y: f64, z: f64| InertiaSpec::diagonal(x, y, z);
    let links = vec![
        DhLink::revolute(0.412, 0.0, -FRAC_PI_2).mass(9.29, [0.0, 0.0175, -0.1105]).inertia(i(0.276, 0.255, 0.071)).motor(1e-4, 50.0),
        DhLink::revolute(0.154, 0.0, FRAC_PI_2).mass(5.01, [0.0, -1.054, 0.0]).inertia(i(0.108, 0.018, 0.100)),
        DhLink::prismatic(-FRAC_PI_2, 0.0, 0.0).offset(0.3).mass(4.25, [0.0, 0.0, -6.447]).inertia(i(2.51, 2.51, 0.006)).motor(5e-5, 30.0),
        DhLink::revolute(0.0, 0.0, -FRAC_PI_2).mass(1.08, [0.0, 0.092, -0.054]).inertia(i(0.002, 0.001, 0.001)),
        DhLink::revolute(0.0, 0.0, FRAC_PI_2).mass(0.63, [0.0, 0.0, 0.566]).inertia(i(0.003, 0.003, 0.0004)).offset(0.2),
        DhLink::revolute(0.263, 0.0, 0.0).mass(0.51, [0.0, 0.0, 1.554]).inertia(i(0.013, 0.013, 0.0003)),
    ];
    Model::from_dh(&DhTable::new("stanford-like", DhConvention::Standard, links)).unwrap()
}

fn models6() -> Vec<(String, FixedModel<6>)> {
    let mut v: Vec<(String, FixedModel<6>)> = ["puma560", "puma560-akb"].iter().map(|n| (n.to_string(), builtin(n).unwrap().to_fixed::<6>().unwrap())).collect();
    v.push(("puma560 rigid".into(), builtin("puma560").unwrap().without_armature().to_fixed().unwrap()));
    v.push(("stanford-like".into(), stanford_like().to_fixed().unwrap()));
    v
}

fn panda() -> FixedModel<7> {
    builtin("panda").unwrap().to_fixed::<7>().unwrap()
}

fn vec_strategy<const N: usize>(lim: f64) -> impl Strategy<Value = SVector<f64, N>> {
    proptest::collection::vec(-lim..lim, N).prop_map(|v| SVector::from_column_slice(&v))
}

fn scale<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    m.abs().max().max(1.0)
}

fn check_spd<const N: usize>(name: &str, m: &FixedModel<N>, q: &SVector<f64, N>) {
    let mm = m.mass_matrix(q);
    assert_eq!(mm, mm.transpose(), "{name}: M not symmetric");
    let eig = nalgebra::DMatrix::from_column_slice(N, N, mm.as_slice()).symmetric_eigenvalues();
    assert!(eig.min() > 0.0, "{name}: M not positive definite at q = {q:?}: eigenvalues {eig:?}");
}

/// Christoffel C from RNEA's velocity terms (see the module docs).
fn coriolis_matrix<const N: usize>(m: &FixedModel<N>, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N> {
    let c_qd = m.coriolis(q, qd);
    let mut c = SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let e = SVector::<f64, N>::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
        let col = (m.coriolis(q, &(e + qd)) - m.coriolis(q, &e) - c_qd) * 0.5;
        c.set_column(j, &col);
    }
    c
}

fn check_passivity<const N: usize>(name: &str, m: &FixedModel<N>, q: &SVector<f64, N>, qd: &SVector<f64, N>) {
    let h = 1e-5;
    let mdot = (m.mass_matrix(&(q + qd * h)) - m.mass_matrix(&(q - qd * h))) / (2.0 * h);
    let c = coriolis_matrix(m, q, qd);
    // C qd from the polarised C equals RNEA's C qd.
    let cq = c * qd;
    let rq = m.coriolis(q, qd);
    assert!((cq - rq).abs().max() <= 1e-9 * (1.0 + rq.abs().max()), "{name}: C qd {cq:?} vs rnea {rq:?}");
    let n = mdot - c * 2.0;
    let sym = (n + n.transpose()).abs().max();
    let tol = 1e-6 * scale(&m.mass_matrix(q)) * (1.0 + qd.abs().max());
    assert!(sym <= tol, "{name}: Mdot - 2C not skew: |N + N^T| = {sym:e} > {tol:e}");
}

fn check_gravity_gradient<const N: usize>(name: &str, m: &FixedModel<N>, q: &SVector<f64, N>) {
    let h = 1e-6;
    let g = m.gravity(q);
    for i in 0..N {
        let mut e = SVector::<f64, N>::zeros();
        e[i] = h;
        let fd = (m.potential_energy(&(q + e)) - m.potential_energy(&(q - e))) / (2.0 * h);
        assert!((fd - g[i]).abs() <= 1e-6 * (1.0 + g.abs().max()), "{name}: dV/dq{i} = {fd} vs G = {}", g[i]);
    }
}

fn check_roundtrip<const N: usize>(name: &str, m: &FixedModel<N>, q: &SVector<f64, N>, qd: &SVector<f64, N>, qdd: &SVector<f64, N>) {
    let tau = m.rnea(q, qd, qdd);
    let back = m.forward_dynamics(q, qd, &tau);
    let err = (back - qdd).abs().max();
    assert!(err <= 1e-8 * (1.0 + qdd.abs().max()), "{name}: qdd {qdd:?} -> tau -> {back:?}");
    // tau = M qdd + bias, and bias = C qd + G.
    let tau2 = m.mass_matrix(q) * qdd + m.bias(q, qd);
    assert!((tau - tau2).abs().max() <= 1e-10 * (1.0 + tau.abs().max()), "{name}: rnea vs M qdd + bias");
    let b2 = m.coriolis(q, qd) + m.gravity(q);
    assert!((m.bias(q, qd) - b2).abs().max() <= 1e-10 * (1.0 + b2.abs().max()), "{name}: bias vs C qd + G");
}

/// Rotation vector of a small rotation (from its skew part; an acos-based
/// log loses half the digits at angles ~1e-6).
fn rot_log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = (r - r.transpose()) * 0.5;
    Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)])
}

fn check_jacobian<const N: usize>(name: &str, m: &FixedModel<N>, q: &SVector<f64, N>, link: usize, p: &Vector3<f64>) {
    let j = m.jacobian(q, link, p);
    let h = 1e-6;
    for k in 0..N {
        let mut e = SVector::<f64, N>::zeros();
        e[k] = h;
        let dp = (m.point_position(&(q + e), link, p) - m.point_position(&(q - e), link, p)) / (2.0 * h);
        let r1 = m.link_pose(&(q + e), link).fixed_view::<3, 3>(0, 0).into_owned();
        let r0 = m.link_pose(&(q - e), link).fixed_view::<3, 3>(0, 0).into_owned();
        let dw = rot_log(&(r1 * r0.transpose())) / (2.0 * h);
        for r in 0..3 {
            assert!((j[(r, k)] - dp[r]).abs() < 1e-7, "{name}: J linear ({r},{k}) {} vs fd {}", j[(r, k)], dp[r]);
            assert!((j[(r + 3, k)] - dw[r]).abs() < 1e-7, "{name}: J angular ({r},{k}) {} vs fd {}", j[(r + 3, k)], dw[r]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn six_joint_models(q in vec_strategy::<6>(3.2), qd in vec_strategy::<6>(2.0), qdd in vec_strategy::<6>(2.0), link in 0usize..6, p in vec_strategy::<3>(0.3)) {
        for (name, m) in models6() {
            check_spd(&name, &m, &q);
            check_passivity(&name, &m, &q, &qd);
            check_gravity_gradient(&name, &m, &q);
            check_roundtrip(&name, &m, &q, &qd, &qdd);
            check_jacobian(&name, &m, &q, link, &p);
        }
    }

    #[test]
    fn panda_model(q in vec_strategy::<7>(3.0), qd in vec_strategy::<7>(2.0), qdd in vec_strategy::<7>(2.0), link in 0usize..7, p in vec_strategy::<3>(0.3)) {
        let m = panda();
        check_spd("panda", &m, &q);
        check_passivity("panda", &m, &q, &qd);
        check_gravity_gradient("panda", &m, &q);
        check_roundtrip("panda", &m, &q, &qd, &qdd);
        check_jacobian("panda", &m, &q, link, &p);
    }

    /// The fixed and the dynamic path give the same numbers.
    #[test]
    fn fixed_equals_dynamic(q in vec_strategy::<7>(3.0), qd in vec_strategy::<7>(2.0), qdd in vec_strategy::<7>(2.0)) {
        let model = builtin("panda").unwrap();
        let f = model.to_fixed::<7>().unwrap();
        let mut d = Data::new(&model);
        let (dq, dqd, dqdd) = (DVector::from_column_slice(q.as_slice()), DVector::from_column_slice(qd.as_slice()), DVector::from_column_slice(qdd.as_slice()));
        prop_assert_eq!(model.rnea(&mut d, &dq, &dqd, &dqdd).as_slice().to_vec(), f.rnea(&q, &qd, &qdd).as_slice().to_vec());
        prop_assert_eq!(model.mass_matrix(&mut d, &dq).as_slice().to_vec(), f.mass_matrix(&q).as_slice().to_vec());
        prop_assert_eq!(model.bias(&mut d, &dq, &dqd).as_slice().to_vec(), f.bias(&q, &qd).as_slice().to_vec());
        prop_assert_eq!(model.gravity(&mut d, &dq).as_slice().to_vec(), f.gravity(&q).as_slice().to_vec());
        let tau = f.rnea(&q, &qd, &qdd);
        let dtau = DVector::from_column_slice(tau.as_slice());
        prop_assert_eq!(model.forward_dynamics(&mut d, &dq, &dqd, &dtau).as_slice().to_vec(), f.forward_dynamics(&q, &qd, &tau).as_slice().to_vec());
        prop_assert_eq!(model.jacobian(&mut d, &dq, 4, &Vector3::new(0.1, 0.2, 0.3)).as_slice().to_vec(), f.jacobian(&q, 4, &Vector3::new(0.1, 0.2, 0.3)).as_slice().to_vec());
        prop_assert_eq!(model.end_effector_pose(&dq), f.end_effector_pose(&q));
    }

    /// Locking joints 2 and 5 (0-based 1, 4) of the Panda at random values:
    /// the reduced M is the sub-block of the full M, the reduced bias the
    /// sub-vector at zero locked velocity, and the end effector is unchanged.
    #[test]
    fn locked_model_is_sub_block(q in vec_strategy::<7>(3.0), qd in vec_strategy::<7>(2.0)) {
        let full = builtin("panda").unwrap();
        let f = full.to_fixed::<7>().unwrap();
        let red = full.lock(&[(1, q[1]), (4, q[4])]).unwrap().to_fixed::<5>().unwrap();
        let keep = [0, 2, 3, 5, 6];
        let mut qd0 = qd;
        qd0[1] = 0.0;
        qd0[4] = 0.0;
        let qr = SVector::<f64, 5>::from_fn(|i, _| q[keep[i]]);
        let qdr = SVector::<f64, 5>::from_fn(|i, _| qd[keep[i]]);
        let mf = f.mass_matrix(&q);
        let mr = red.mass_matrix(&qr);
        let bf = f.bias(&q, &qd0);
        let br = red.bias(&qr, &qdr);
        for i in 0..5 {
            prop_assert!((br[i] - bf[keep[i]]).abs() < 1e-10 * (1.0 + bf.abs().max()));
            for j in 0..5 {
                prop_assert!((mr[(i, j)] - mf[(keep[i], keep[j])]).abs() < 1e-12);
            }
        }
        prop_assert!((red.end_effector_pose(&qr) - f.end_effector_pose(&q)).abs().max() < 1e-12);
    }
}

fn rk4<const N: usize>(m: &FixedModel<N>, q: &mut SVector<f64, N>, qd: &mut SVector<f64, N>, dt: f64) {
    let zero = SVector::<f64, N>::zeros();
    let f = |q: &SVector<f64, N>, qd: &SVector<f64, N>| m.forward_dynamics(q, qd, &zero);
    let (k1q, k1v) = (*qd, f(q, qd));
    let (q2, v2) = (*q + k1q * (dt / 2.0), *qd + k1v * (dt / 2.0));
    let (k2q, k2v) = (v2, f(&q2, &v2));
    let (q3, v3) = (*q + k2q * (dt / 2.0), *qd + k2v * (dt / 2.0));
    let (k3q, k3v) = (v3, f(&q3, &v3));
    let (q4, v4) = (*q + k3q * dt, *qd + k3v * dt);
    let (k4q, k4v) = (v4, f(&q4, &v4));
    *q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
    *qd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
}

fn energy_drift<const N: usize>(m: &FixedModel<N>, q0: SVector<f64, N>, qd0: SVector<f64, N>, t_end: f64, steps: usize) -> (f64, f64) {
    let e = |q: &SVector<f64, N>, qd: &SVector<f64, N>| m.kinetic_energy(q, qd) + m.potential_energy(q);
    let (mut q, mut qd) = (q0, qd0);
    let e0 = e(&q, &qd);
    let dt = t_end / steps as f64;
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        rk4(m, &mut q, &mut qd, dt);
        worst = worst.max((e(&q, &qd) - e0).abs());
    }
    (worst, e0)
}

/// Unforced, frictionless: energy is constant; RK4's drift over 1 s shrinks by
/// ~2⁴ per halving of dt.
#[test]
fn energy_conservation_rk4_order() {
    type Run = Box<dyn Fn(usize) -> (f64, f64)>;
    let cases: Vec<(&str, Run)> = vec![
        ("puma560", Box::new(|n| energy_drift(&builtin("puma560").unwrap().to_fixed::<6>().unwrap(), SVector::from([0.3, -0.5, 1.0, 0.4, -0.8, 0.2]), SVector::from([1.0, -1.5, 2.0, 1.5, -2.0, 1.0]), 1.0, n))),
        ("puma560 rigid", Box::new(|n| energy_drift(&builtin("puma560").unwrap().without_armature().to_fixed::<6>().unwrap(), SVector::from([0.3, -0.5, 1.0, 0.4, -0.8, 0.2]), SVector::from([1.0, -1.5, 2.0, 1.5, -2.0, 1.0]), 1.0, n))),
        ("panda", Box::new(|n| energy_drift(&panda(), SVector::from([0.1, -0.3, 0.2, -2.0, 0.3, 1.8, 0.5]), SVector::from([0.5, -0.5, 1.0, 0.5, -1.0, 1.0, 0.5]), 1.0, n))),
        ("stanford-like", Box::new(|n| energy_drift(&stanford_like().to_fixed::<6>().unwrap(), SVector::from([0.3, -0.5, 0.2, 0.4, -0.8, 0.2]), SVector::from([1.0, -1.0, 0.5, 1.5, -2.0, 1.0]), 1.0, n))),
    ];
    for (name, run) in cases {
        let mut drifts = vec![];
        let mut e0 = 0.0;
        for steps in [250, 500, 1000, 2000] {
            let (d, e) = run(steps);
            drifts.push((1.0 / steps as f64, d));
            e0 = e;
        }
        let orders: Vec<f64> = drifts.windows(2).map(|w| (w[0].1 / w[1].1).log2()).collect();
        println!("{name}: E0 = {e0:.6} J; max |E - E0| over 1 s at dt = {:?}: {:?}; observed orders {:?}", drifts.iter().map(|d| d.0).collect::<Vec<_>>(), drifts.iter().map(|d| format!("{:.2e}", d.1)).collect::<Vec<_>>(), orders.iter().map(|o| format!("{o:.2}")).collect::<Vec<_>>());
        assert!(drifts.last().unwrap().1 < 1e-6 * e0.abs().max(1.0), "{name}: drift {:e}", drifts.last().unwrap().1);
        for o in &orders {
            assert!((3.5..=4.6).contains(o), "{name}: observed order {o}");
        }
    }
}
