//! `puma560` against the Robotics Toolbox reference file, 6 joints and the
//! wrist locked at 0 (3 joints), on both the fixed and the dynamic path.


use std::collections::BTreeMap;

use crate::common::{load, matrix, rel_err, rel_err_v, vector};
use ftc_dynamics::{builtin, Data, FixedModel};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

const TOL: f64 = 1e-9;

fn sv<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    SVector::from_column_slice(v.as_slice())
}

fn dm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn dv<const N: usize>(v: &SVector<f64, N>) -> DVector<f64> {
    DVector::from_column_slice(v.as_slice())
}

fn check_fixed<const N: usize>(
    errs: &mut BTreeMap<String, f64>,
    suffix: &str,
    model: &FixedModel<N>,
    rigid: &FixedModel<N>,
    s: &serde_json::Value,
    keys: [&str; 3],
) {
    let q: SVector<f64, N> = sv(&vector(&s[keys[0]]));
    let qd: SVector<f64, N> = sv(&vector(&s[keys[1]]));
    let qdd: SVector<f64, N> = sv(&vector(&s[keys[2]]));
    let mut put = |k: &str, e: f64| {
        // Reference key names: M3_rigid, tau3_rigid, ...
        let label = match k.split_once('_') {
            Some((a, b)) if !k.contains(' ') && k != "T_ee" => format!("{a}{suffix}_{b}"),
            _ if k == "T_ee" => format!("T_ee{suffix}"),
            _ => format!("{k}{suffix}"),
        };
        let e0 = errs.entry(label).or_insert(0.0);
        *e0 = e0.max(e);
    };
    put("M", rel_err(&dm(&model.mass_matrix(&q)), &matrix(&s[format!("M{suffix}")])));
    put("M_rigid", rel_err(&dm(&rigid.mass_matrix(&q)), &matrix(&s[format!("M{suffix}_rigid")])));
    put("cqd", rel_err_v(&dv(&model.coriolis(&q, &qd)), &vector(&s[format!("cqd{suffix}")])));
    put("G", rel_err_v(&dv(&model.gravity(&q)), &vector(&s[format!("G{suffix}")])));
    put("tau", rel_err_v(&dv(&model.rnea(&q, &qd, &qdd)), &vector(&s[format!("tau{suffix}")])));
    put("tau_rigid", rel_err_v(&dv(&rigid.rnea(&q, &qd, &qdd)), &vector(&s[format!("tau{suffix}_rigid")])));
    put("T_ee", rel_err(&dm(&model.end_effector_pose(&q)), &matrix(&s[format!("T_ee{suffix}")])));
    let bias = model.bias(&q, &qd);
    let cg = model.coriolis(&q, &qd) + model.gravity(&q);
    put("bias = cqd + G", rel_err_v(&dv(&bias), &dv(&cg)));
}

#[test]
fn puma560_matches_robotics_toolbox() {
    let reference = load("puma560_rtb.json");
    let samples = reference["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 100);
    let model = builtin("puma560").unwrap();
    let m6 = model.to_fixed::<6>().unwrap();
    let r6 = model.without_armature().to_fixed::<6>().unwrap();
    let locked = model.lock(&[(3, 0.0), (4, 0.0), (5, 0.0)]).unwrap();
    assert_eq!(locked.dof(), 3);
    let m3 = locked.to_fixed::<3>().unwrap();
    let r3 = locked.without_armature().to_fixed::<3>().unwrap();
    let mut errs = BTreeMap::new();
    let mut data = Data::new(&model);
    for s in samples {
        check_fixed(&mut errs, "", &m6, &r6, s, ["q", "qd", "qdd"]);
        check_fixed(&mut errs, "3", &m3, &r3, s, ["q3", "qd3", "qdd3"]);
        // Dynamic-size path on the same data.
        let (q, qd, qdd) = (vector(&s["q"]), vector(&s["qd"]), vector(&s["qdd"]));
        let e = [
            rel_err(model.mass_matrix(&mut data, &q), &matrix(&s["M"])),
            rel_err_v(model.rnea(&mut data, &q, &qd, &qdd), &vector(&s["tau"])),
            rel_err_v(model.coriolis(&mut data, &q, &qd), &vector(&s["cqd"])),
            rel_err_v(model.gravity(&mut data, &q), &vector(&s["G"])),
            rel_err(&model.end_effector_pose(&q).into_owned().resize(4, 4, 0.0), &matrix(&s["T_ee"])),
        ];
        let worst = e.iter().copied().fold(0.0, f64::max);
        let d = errs.entry("dynamic path (M, tau, cqd, G, T_ee)".to_string()).or_insert(0.0);
        *d = d.max(worst);
    }
    println!("puma560 vs RTB, max relative error |a-b|/max(1,|b|) over {} samples:", samples.len());
    for (k, e) in &errs {
        println!("  {k:<36} {e:.3e}");
    }
    for (k, e) in &errs {
        assert!(*e <= TOL, "{k}: max relative error {e:e} > {TOL:e}");
    }
    assert_eq!(errs.len(), 17);
}
