//! The explicit AKB model against `puma560_armstrong.json`, every field, 1e-9 relative.


use crate::common::*;
use ftc_core::robot::{Puma560Akb, RobotModel};
use nalgebra::Vector3;

fn check_sample(robot: &Puma560Akb, rigid: &Puma560Akb, q: &[f64], qd: &[f64], qdd: &[f64], s: &serde_json::Value, worst: &mut [f64; 7]) {
    let (q, qd, qdd) = (Vector3::from_column_slice(q), Vector3::from_column_slice(qd), Vector3::from_column_slice(qdd));
    let d = robot.dynamics(&q, &qd);
    let m: Vec<f64> = mat_of(&s["M"]).concat();
    let mr: Vec<f64> = mat_of(&s["M_rigid"]).concat();
    let ours_m: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| d.m[(i, j)]).collect();
    let dr = rigid.dynamics(&q, &qd);
    let ours_mr: Vec<f64> = (0..3).flat_map(|i| (0..3).map(move |j| (i, j))).map(|(i, j)| dr.m[(i, j)]).collect();
    let tau = robot.inverse_dynamics(&q, &qd, &qdd);
    let pose = robot.wrist_pose(&q);
    let t_ee: Vec<f64> = mat_of(&s["T_ee"]).concat();
    let ours_t: Vec<f64> = (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| pose[(i, j)]).collect();
    let errs = [
        max_rel_err(&ours_m, &m),
        max_rel_err(&ours_mr, &mr),
        max_rel_err(robot.coriolis(&q, &qd).as_slice(), &vec_of(&s["cqd"])),
        max_rel_err(robot.gravity(&q).as_slice(), &vec_of(&s["G"])),
        max_rel_err(tau.as_slice(), &vec_of(&s["tau"])),
        max_rel_err(&ours_t, &t_ee),
        0.0,
    ];
    for (w, e) in worst.iter_mut().zip(errs) {
        *w = w.max(e);
    }
}

#[test]
fn armstrong_closed_form_matches_reference_in_every_field() {
    let data = load_json("puma560_armstrong.json");
    let robot = Puma560Akb::new();
    let rigid = Puma560Akb::with_constants(Default::default(), false);
    let samples = data["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 100);
    let mut worst = [0.0f64; 7];
    for s in samples {
        let (qd, qdd) = (vec_of(&s["qd"]), vec_of(&s["qdd"]));
        check_sample(&robot, &rigid, &vec_of(&s["q"]), &qd, &qdd, s, &mut worst);
        let at = &s["at_rtb_pose"];
        check_sample(&robot, &rigid, &vec_of(&at["q_akb"]), &qd, &qdd, at, &mut worst);
    }
    let names = ["M", "M_rigid", "cqd", "G", "tau", "T_ee"];
    for (n, w) in names.iter().zip(worst) {
        eprintln!("max relative error {n}: {w:.2e}");
        assert!(w <= 1e-9, "{n}: max relative error {w:e} > 1e-9");
    }
}

#[test]
fn constants_match_reference_meta() {
    let data = load_json("puma560_armstrong.json");
    let ours = serde_json::to_value(ftc_core::robot::AkbConstants::default()).unwrap();
    assert_eq!(ours, data["meta"]["constants"], "AKB constants differ from the reference file");
}
