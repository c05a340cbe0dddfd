//! DH tables: serde form (as a TOML file will give it), inertia forms,
//! validation messages, prismatic joints, base/tool, built-ins, lock and
//! to_fixed errors.

use ftc_dynamics::{builtin, builtin_table, DhConvention, DhLink, DhTable, InertiaSpec, Model, ModelError, Placement, BUILTIN_NAMES};
use nalgebra::{DVector, Matrix4, SVector};

fn parse(json: &str) -> Result<DhTable, String> {
    serde_json::from_str(json).map_err(|e| e.to_string())
}

#[test]
fn builtins_build_and_names_match() {
    for name in BUILTIN_NAMES {
        let m = builtin(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(m.name(), *name);
        assert!(m.dof() >= 6);
    }
    assert!(builtin("nope").is_none());
    assert_eq!(builtin("panda").unwrap().dof(), 7);
    let a = builtin("puma560").unwrap().armature();
    let expected = [0.784029968642, 2.324814845, 0.576873331938, 0.19079062612368, 0.170706291657, 0.194064505668];
    for (x, y) in a.iter().zip(expected) {
        assert!((x - y).abs() < 1e-12, "{x} vs {y}");
    }
}

#[test]
fn serde_table_round_trips_and_inertia_forms_agree() {
    let table = builtin_table("puma560").unwrap();
    let json = serde_json::to_string(&table).unwrap();
    let back: DhTable = serde_json::from_str(&json).unwrap();
    assert_eq!(back, table);
    // Same link 2 inertia given as 3 values, 6 values and a 3x3 matrix.
    let forms = [
        r#"[0.13, 0.524, 0.539]"#,
        r#"[0.13, 0.524, 0.539, 0, 0, 0]"#,
        r#"[[0.13, 0, 0], [0, 0.524, 0], [0, 0, 0.539]]"#,
    ];
    let q = DVector::from_column_slice(&[0.1, 0.2, 0.3]);
    let mut ms = vec![];
    for f in forms {
        let t = parse(&format!(
            r#"{{"name": "t", "convention": "standard", "links": [
                {{"d": 0.5, "alpha": 1.5707963267948966, "I": [0, 0.35, 0]}},
                {{"a": 0.4318, "m": 17.4, "r": [-0.3638, 0.006, 0.2275], "I": {f}, "Jm": 2e-4, "G": 107.815}},
                {{"joint": "revolute", "a": 0.2, "m": 1.0, "r": [0.1, 0, 0], "I": [0.01, 0.01, 0.01, 0.001, 0.002, 0.003], "qlim": [-1, 1]}}
            ]}}"#
        ))
        .unwrap();
        let m = Model::from_dh(&t).unwrap();
        let mut d = ftc_dynamics::Data::new(&m);
        ms.push(m.mass_matrix(&mut d, &q).clone());
    }
    assert_eq!(ms[0], ms[1]);
    assert_eq!(ms[1], ms[2]);
}

#[test]
fn unknown_fields_are_rejected() {
    let e = parse(r#"{"name": "t", "links": [{"d": 1, "mass": 3}]}"#).unwrap_err();
    assert!(e.contains("mass"), "{e}");
    let e = parse(r#"{"name": "t", "links": [], "gravity_z": 3}"#).unwrap_err();
    assert!(e.contains("gravity_z"), "{e}");
    let e = parse(r#"{"name": "t", "convention": "craig", "links": []}"#).unwrap_err();
    assert!(e.contains("craig"), "{e}");
}

fn err(links: Vec<DhLink>) -> String {
    let e = Model::from_dh(&DhTable::new("bad", DhConvention::Standard, links)).unwrap_err();
    let s = e.to_string();
    println!("{s}");
    s
}

#[test]
fn invalid_tables_name_link_field_and_value() {
    let ok = || DhLink::revolute(0.1, 0.2, 0.0).mass(1.0, [0.0; 3]).inertia(InertiaSpec::diagonal(0.01, 0.01, 0.01));
    let s = err(vec![ok(), ok().mass(-3.0, [0.0; 3])]);
    assert!(s.contains("link 2") && s.contains("m = -3.0"), "{s}");
    let s = err(vec![ok().inertia(InertiaSpec::Values(vec![1.0, 2.0, 3.0, 4.0]))]);
    assert!(s.contains("link 1") && s.contains("I = ") && s.contains("6 values"), "{s}");
    let s = err(vec![ok(), ok(), ok().inertia(InertiaSpec::diagonal(0.01, -0.02, 0.01))]);
    assert!(s.contains("link 3") && s.contains("-0.02") && s.contains("semidefinite"), "{s}");
    let s = err(vec![ok().inertia(InertiaSpec::Matrix([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))]);
    assert!(s.contains("symmetric"), "{s}");
    let s = err(vec![ok().qlim(1.0, -1.0)]);
    assert!(s.contains("qlim") && s.contains("[1.0, -1.0]"), "{s}");
    let s = err(vec![DhLink { d: 0.3, ..DhLink::prismatic(0.0, 0.0, 0.0) }]);
    assert!(s.contains("link 1") && s.contains("d = 0.3") && s.contains("prismatic"), "{s}");
    let s = err(vec![ok().motor(-1e-4, 10.0)]);
    assert!(s.contains("Jm = -0.0001"), "{s}");
    let s = err(vec![DhLink::revolute(f64::NAN, 0.0, 0.0)]);
    assert!(s.contains("d = NaN"), "{s}");
    assert!(matches!(Model::from_dh(&DhTable::new("empty", DhConvention::Standard, vec![])), Err(ModelError::NoLinks(_))));
}

#[test]
fn prismatic_and_offsets_kinematics() {
    use std::f64::consts::FRAC_PI_2;
    // Standard DH: revolute about z0, then prismatic along z1 with theta = 0,
    // alpha1 = 0; offset 0.1 on the slide.
    let t = DhTable::new("rp", DhConvention::Standard, vec![DhLink::revolute(0.2, 0.5, -FRAC_PI_2), DhLink::prismatic(0.0, 0.0, 0.0).offset(0.1).mass(1.0, [0.0; 3]).inertia(InertiaSpec::diagonal(0.1, 0.1, 0.1))]);
    let m = Model::from_dh(&t).unwrap().to_fixed::<2>().unwrap();
    let q = SVector::<f64, 2>::new(FRAC_PI_2, 0.3);
    let p = m.end_effector_pose(&q);
    // Frame 2 = Rz(q1) Tz(0.2) Tx(0.5) Rx(-90°) · Tz(q2 + offset), built by hand.
    let f1 = ftc_dynamics::spatial::Iso::rot_z(FRAC_PI_2)
        .compose(&ftc_dynamics::spatial::Iso::translation(0.0, 0.0, 0.2))
        .compose(&ftc_dynamics::spatial::Iso::translation(0.5, 0.0, 0.0))
        .compose(&ftc_dynamics::spatial::Iso::rot_x(-FRAC_PI_2));
    let f2 = f1.compose(&ftc_dynamics::spatial::Iso::translation(0.0, 0.0, 0.4));
    assert!((p - f2.to_matrix4()).abs().max() < 1e-15, "{p} vs {}", f2.to_matrix4());
    // The slide's gravity force: weight along its axis.
    let g = m.gravity(&q);
    let z2 = f1.rot.column(2);
    assert!((g[1] - 9.81 * z2[2]).abs() < 1e-12, "{g}");
    // Mass matrix entry of the slide is its mass.
    assert!((m.mass_matrix(&q)[(1, 1)] - 1.0).abs() < 1e-15);
}

#[test]
fn base_tool_and_gravity() {
    let m = builtin("puma560").unwrap();
    let q = DVector::from_column_slice(&[0.1, 0.2, -0.3, 0.4, 0.5, 0.6]);
    let base = ftc_dynamics::spatial::Iso::from_xyz_rpy([1.0, 2.0, 0.5], [0.0, 0.0, 0.7]);
    let tool = ftc_dynamics::spatial::Iso::translation(0.0, 0.0, 0.1);
    let moved = m.clone().with_base(base).with_tool(tool);
    let expect: Matrix4<f64> = base.to_matrix4() * m.end_effector_pose(&q) * tool.to_matrix4();
    assert!((moved.end_effector_pose(&q) - expect).abs().max() < 1e-14);
    // A base turned about the vertical leaves the gravity torques unchanged.
    let (mut d1, mut d2) = (ftc_dynamics::Data::new(&m), ftc_dynamics::Data::new(&moved));
    assert!((m.gravity(&mut d1, &q) - moved.gravity(&mut d2, &q)).abs().max() < 1e-12);
    // Zero gravity: no gravity torque.
    let free = m.clone().with_gravity(nalgebra::Vector3::zeros());
    assert_eq!(free.gravity(&mut d1, &q).abs().max(), 0.0);
    // Table-level base/tool do the same as the builders.
    let mut t = builtin_table("puma560").unwrap();
    t.base = Some(Placement { xyz: [1.0, 2.0, 0.5], rpy: [0.0, 0.0, 0.7] });
    t.tool = Some(Placement { xyz: [0.0, 0.0, 0.1], rpy: [0.0; 3] });
    assert!((Model::from_dh(&t).unwrap().end_effector_pose(&q) - expect).abs().max() < 1e-14);
}

#[test]
fn lock_and_to_fixed_errors() {
    let m = builtin("puma560").unwrap();
    assert!(matches!(m.to_fixed::<5>(), Err(ModelError::DofMismatch { expected: 5, found: 6, .. })));
    assert_eq!(m.lock(&[(6, 0.0)]).unwrap_err(), ModelError::LockIndex { index: 6, dof: 6 });
    assert_eq!(m.lock(&[(1, 0.0), (1, 0.2)]).unwrap_err(), ModelError::LockDuplicate { index: 1 });
    assert!(matches!(m.lock(&[(2, f64::INFINITY)]), Err(ModelError::LockValue { index: 2, .. })));
    let all: Vec<(usize, f64)> = (0..6).map(|i| (i, 0.0)).collect();
    assert_eq!(m.lock(&all).unwrap_err(), ModelError::LockAll { dof: 6 });
    println!("{}", m.lock(&[(6, 0.0)]).unwrap_err());
    // Locking the first joint: its link joins the fixed base.
    let l = m.lock(&[(0, 0.5)]).unwrap();
    assert_eq!(l.dof(), 5);
    assert_eq!(l.joints()[0].name, "joint2");
    let q5 = DVector::from_column_slice(&[0.2, -0.3, 0.4, 0.5, 0.6]);
    let q6 = DVector::from_column_slice(&[0.5, 0.2, -0.3, 0.4, 0.5, 0.6]);
    assert!((l.end_effector_pose(&q5) - m.end_effector_pose(&q6)).abs().max() < 1e-14);
}
