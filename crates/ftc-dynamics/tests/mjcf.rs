//! MJCF export and import: every built-in exported and read back has the
//! same M and C qd + G (1e-9 of the norm) at random states; the fixture
//! with `<include>`, nested default classes, degrees and `eulerseq` loads as
//! MuJoCo resolves it (checked against the same arm written in radians with
//! no classes); refusals name file, line, element and value.

use std::path::PathBuf;


use crate::common::{fixture, fixture_text};
use ftc_dynamics::{builtin, to_mjcf, Data, InertiaChecks, Integrator, MjcfOptions, Model, BUILTIN_NAMES};
use nalgebra::DVector;

/// Deterministic pseudo-random states.
fn states(n: usize, count: usize) -> Vec<(DVector<f64>, DVector<f64>)> {
    let mut next = crate::common::uniform(0x9E3779B97F4A7C15);
    (0..count).map(|_| (DVector::from_fn(n, |_, _| 3.0 * next()), DVector::from_fn(n, |_, _| 2.0 * next()))).collect()
}

/// Largest ‖ΔM‖/‖M‖ and ‖Δbias‖/‖bias‖ (Frobenius / Euclidean) over random states.
pub fn worst(a: &Model, b: &Model) -> (f64, f64) {
    assert_eq!(a.dof(), b.dof());
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let (mut wm, mut wb) = (0.0f64, 0.0f64);
    for (q, qd) in states(a.dof(), 50) {
        let ma = a.mass_matrix(&mut da, &q).clone();
        let mb = b.mass_matrix(&mut db, &q).clone();
        wm = wm.max((&ma - &mb).norm() / ma.norm());
        let ba = a.bias(&mut da, &q, &qd).clone();
        let bb = b.bias(&mut db, &q, &qd).clone();
        wb = wb.max((&ba - &bb).norm() / ba.norm());
    }
    (wm, wb)
}

#[test]
fn every_builtin_survives_an_mjcf_round_trip() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for name in BUILTIN_NAMES {
        let model = builtin(name).unwrap();
        let opts = MjcfOptions { integrator: Integrator::Rk4, timestep: Some(1e-3), torque_limits: Some(vec![100.0; model.dof()]), ..Default::default() };
        let xml = to_mjcf(&model, &opts).unwrap();
        assert!(xml.contains("integrator=\"RK4\"") && xml.contains("ctrlrange=\"-100.0 100.0\"") && xml.contains("timestep=\"0.001\""), "{xml}");
        std::fs::write(dir.join(format!("{name}.xml")), &xml).unwrap();
        let back = Model::load_mjcf_str(&xml, name, InertiaChecks::Lenient).unwrap_or_else(|e| panic!("{name}: {e}\n{xml}"));
        let (m, b) = worst(&model, &back.model);
        println!("{name}: MJCF round trip, max ‖ΔM‖/‖M‖ {m:.2e}, max ‖Δbias‖/‖bias‖ {b:.2e}");
        assert!(m <= 1e-9 && b <= 1e-9, "{name}: {m:e} {b:e}");
        let q = DVector::from_element(model.dof(), 0.3);
        assert!((model.end_effector_pose(&q) - back.model.end_effector_pose(&q)).abs().max() < 1e-12, "{name}: end effector");
    }
}

#[test]
fn locked_and_urdf_models_round_trip_too() {
    let locked = builtin("puma560").unwrap().lock(&[(3, 0.4), (5, -1.0)]).unwrap();
    let back = Model::load_mjcf_str(&to_mjcf(&locked, &MjcfOptions::default()).unwrap(), "locked", InertiaChecks::Lenient).unwrap();
    let (m, b) = worst(&locked, &back.model);
    assert!(m <= 1e-9 && b <= 1e-9, "{m:e} {b:e}");
    for f in ["frame_only.urdf", "point_mass.urdf", "rod_plate.urdf"] {
        let model = Model::load_urdf_str(&fixture_text(f), &Default::default()).unwrap().model;
        let xml = to_mjcf(&model, &MjcfOptions::default()).unwrap();
        let back = Model::load_mjcf_str(&xml, f, InertiaChecks::Lenient).unwrap_or_else(|e| panic!("{f}: {e}\n{xml}"));
        let (m, b) = worst(&model, &back.model);
        println!("{f}: URDF -> MJCF -> model, max ‖ΔM‖/‖M‖ {m:.2e}, max ‖Δbias‖/‖bias‖ {b:.2e}");
        assert!(m <= 1e-9 && b <= 1e-9, "{f}: {m:e} {b:e}\n{xml}");
    }
}

#[test]
fn include_and_nested_defaults_resolve_as_mujoco_does() {
    let arm = Model::load_mjcf_file(&fixture("arm_classes.xml"), InertiaChecks::Lenient).unwrap();
    let plain = Model::load_mjcf_file(&fixture("arm_plain.xml"), InertiaChecks::Lenient).unwrap();
    assert_eq!(arm.model.dof(), 3);
    let j = arm.model.joints();
    // Class "wrist" (nested in "arm") overrides the axis, keeps the armature.
    assert_eq!(j[2].damping, 0.5);
    assert_eq!(j[0].frictionloss, 0.1);
    assert!((j[0].qlim.unwrap()[1] - 170f64.to_radians()).abs() < 1e-15, "range in degrees: {:?}", j[0].qlim);
    assert_eq!(arm.model.armature(), plain.model.armature());
    let (m, b) = worst(&plain.model, &arm.model);
    assert!(m <= 1e-12 && b <= 1e-12, "{m:e} {b:e}");
    let q = DVector::from_vec(vec![0.2, -0.4, 0.9]);
    assert!((arm.model.end_effector_pose(&q) - plain.model.end_effector_pose(&q)).abs().max() < 1e-12);
    assert!(arm.notes.iter().any(|n| n.contains("damping")), "{:?}", arm.notes);
    let exported = Model::load_mjcf_str(&to_mjcf(&plain.model, &MjcfOptions::default()).unwrap(), "exported", InertiaChecks::Lenient).unwrap();
    assert!(exported.notes.iter().any(|n| n.contains("<actuator>") && n.contains("ignored")), "{:?}", exported.notes);
}

fn refusal(xml: &str) -> String {
    let e = Model::load_mjcf_str(xml, "bad.xml", InertiaChecks::Lenient).unwrap_err().to_string();
    println!("{e}");
    e
}

const ONE: &str = r#"<mujoco><worldbody><body name="b1" pos="0 0 1"><joint name="j1" axis="0 1 0"/>INERTIAL</body></worldbody></mujoco>"#;

#[test]
fn refusals_name_file_body_and_value() {
    let e = refusal(&ONE.replace("INERTIAL", r#"<geom type="mesh" mesh="m"/>"#));
    assert!(e.contains("bad.xml:1") && e.contains("<geom>") && e.contains("'b1'") && e.contains("mesh 'm'") && e.contains("<inertial>"), "{e}");
    let e = refusal(&ONE.replace("INERTIAL", r#"<inertial pos="0 0 0" mass="-1" diaginertia="1 1 1"/>"#));
    assert!(e.contains("'b1'") && e.contains("mass=\"-1\""), "{e}");
    let e = refusal(&ONE.replace("INERTIAL", r#"<inertial pos="0 0 0" mass="1" diaginertia="1 1 3"/>"#));
    assert!(e.contains("'b1'") && e.contains("diaginertia=\"1 1 3\"") && e.contains("triangle"), "{e}");
    let e = refusal(&ONE.replace("INERTIAL", r#"<inertial pos="0 0 0" mass="1" fullinertia="1 1 1 2 0 0"/>"#));
    assert!(e.contains("'b1'") && e.contains("fullinertia") && e.contains("positive semidefinite"), "{e}");
    let e = refusal(&ONE.replace("INERTIAL", r#"<inertial pos="0 0 nan" mass="1" diaginertia="1 1 1"/>"#));
    assert!(e.contains("pos=\"0 0 nan\""), "{e}");
    let e = refusal(&ONE.replace(r#"<joint name="j1" axis="0 1 0"/>"#, r#"<joint name="j1" type="ball"/>"#).replace("INERTIAL", ""));
    assert!(e.contains("<joint name=\"j1\">") && e.contains("ball"), "{e}");
    let e = refusal(&ONE.replace(r#"axis="0 1 0""#, r#"axis="0 1 0" class="nope""#).replace("INERTIAL", ""));
    assert!(e.contains("nope") && e.contains("main"), "{e}");
    let e = refusal(r#"<mujoco><include file="x.xml"/></mujoco>"#);
    assert!(e.contains("x.xml") && e.contains("include"), "{e}");
    let e = refusal("<mujoco><worldbody></mujoco>");
    assert!(e.starts_with("bad.xml:") && e.contains("malformed XML"), "{e}");
    let e = refusal(&ONE.replace("<worldbody>", r#"<worldbody><body name="other"><joint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>"#).replace("INERTIAL", ""));
    assert!(e.contains("2 bodies with joints") && e.contains("other") && e.contains("b1"), "{e}");
    let e = Model::load_mjcf_file(&fixture("missing.xml"), InertiaChecks::Lenient).unwrap_err().to_string();
    assert!(e.contains("missing.xml") && e.contains("cannot read"), "{e}");
    // A body without inertial and without geoms is a massless frame.
    let ok = Model::load_mjcf_str(&ONE.replace("INERTIAL", r#"<body name="tip" pos="0.5 0 0"><inertial pos="0 0 0" mass="1" diaginertia="0 0 0"/></body>"#), "ok.xml", InertiaChecks::Lenient).unwrap();
    assert!(ok.notes.iter().any(|n| n.contains("'b1'") && n.contains("massless")), "{:?}", ok.notes);
    assert!(ok.notes.iter().any(|n| n.contains("'tip'") && n.contains("point mass")), "{:?}", ok.notes);
}
