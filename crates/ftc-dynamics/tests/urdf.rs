//! URDF import/export: round trip of the built-in DH models, a hand-written
//! file with fixed joints, rotated frames and general axes checked against
//! an independent mass matrix (Σ Jᵀ I J), and the error messages.


use crate::common::{col, rel_err as rel};
use ftc_dynamics::spatial::Iso;
use ftc_dynamics::{builtin, to_urdf, Data, InertiaChecks, Model, ModelError, UrdfOptions};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Deterministic pseudo-random states (no extra dependency).
fn states(n: usize, count: usize) -> Vec<(DVector<f64>, DVector<f64>, DVector<f64>)> {
    let mut next = crate::common::uniform(0x2545F4914F6CDD1D);
    (0..count).map(|_| (DVector::from_fn(n, |_, _| 3.0 * next()), DVector::from_fn(n, |_, _| 2.0 * next()), DVector::from_fn(n, |_, _| 2.0 * next()))).collect()
}

fn compare(name: &str, a: &Model, b: &Model) -> f64 {
    assert_eq!(a.dof(), b.dof());
    let (mut da, mut db) = (Data::new(a), Data::new(b));
    let mut worst: f64 = 0.0;
    for (q, qd, qdd) in states(a.dof(), 50) {
        let e = [
            rel(&a.mass_matrix(&mut da, &q).clone(), b.mass_matrix(&mut db, &q)),
            rel(&col(a.bias(&mut da, &q, &qd)), &col(b.bias(&mut db, &q, &qd))),
            rel(&col(a.gravity(&mut da, &q)), &col(b.gravity(&mut db, &q))),
            rel(&col(a.rnea(&mut da, &q, &qd, &qdd)), &col(b.rnea(&mut db, &q, &qd, &qdd))),
            rel(&DMatrix::from_column_slice(4, 4, a.end_effector_pose(&q).as_slice()), &DMatrix::from_column_slice(4, 4, b.end_effector_pose(&q).as_slice())),
        ];
        worst = e.iter().copied().fold(worst, f64::max);
    }
    println!("{name}: URDF round trip, max relative difference in M, bias, G, tau, T_ee: {worst:.2e}");
    worst
}

#[test]
fn exported_urdf_reproduces_dh_models() {
    for name in ["puma560", "puma560-akb", "panda"] {
        let dh = builtin(name).unwrap();
        let xml = to_urdf(&dh);
        // RTB's PUMA tables have a massless link 1 with inertia (a rotor), which
        // the physical checks reject: load those with the relaxed checks.
        let physical = name == "panda";
        if !physical {
            let err = Model::from_urdf_str(&xml, None).unwrap_err();
            assert!(err.to_string().contains("link1"), "{err}");
        }
        let checks = if physical { InertiaChecks::Strict } else { InertiaChecks::PsdOnly };
        let back = Model::from_urdf_str_with(&xml, &UrdfOptions { checks, ..Default::default() }).unwrap_or_else(|e| panic!("{name}: {e}\n{xml}"));
        assert_eq!(back.armature(), dh.armature());
        assert!(compare(name, &dh, &back) <= 1e-9);
    }
    // Joint offsets and prismatic joints survive too.
    let locked = builtin("puma560").unwrap().lock(&[(3, 0.4), (5, -1.0)]).unwrap();
    let back = Model::from_urdf_str_with(&to_urdf(&locked), &UrdfOptions { checks: InertiaChecks::PsdOnly, ..Default::default() }).unwrap();
    assert!(compare("puma560 locked 4, 6", &locked, &back) <= 1e-9);
}

const LINK: &str = r#"<inertial><origin xyz="{c}" rpy="{r}"/><mass value="{m}"/><inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="{ixz}" iyz="{iyz}"/></inertial>"#;

struct L {
    m: f64,
    c: [f64; 3],
    rpy: [f64; 3],
    i: [f64; 6], // ixx iyy izz ixy ixz iyz
}

fn link_xml(name: &str, l: &L) -> String {
    let f = |v: [f64; 3]| format!("{} {} {}", v[0], v[1], v[2]);
    let body = LINK
        .replace("{c}", &f(l.c))
        .replace("{r}", &f(l.rpy))
        .replace("{m}", &l.m.to_string())
        .replace("{ixx}", &l.i[0].to_string())
        .replace("{iyy}", &l.i[1].to_string())
        .replace("{izz}", &l.i[2].to_string())
        .replace("{ixy}", &l.i[3].to_string())
        .replace("{ixz}", &l.i[4].to_string())
        .replace("{iyz}", &l.i[5].to_string());
    format!("<link name=\"{name}\">{body}</link>\n")
}

fn joint_xml(name: &str, kind: &str, parent: &str, child: &str, xyz: [f64; 3], rpy: [f64; 3], axis: [f64; 3]) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"{} {} {}\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"1\"/></joint>\n",
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], axis[0], axis[1], axis[2]
    )
}

/// Four links, revolute / continuous / prismatic / revolute with slanted
/// axes, rotated origins and rotated inertial frames.
fn links() -> Vec<L> {
    vec![
        L { m: 3.0, c: [0.01, 0.02, 0.15], rpy: [0.1, 0.2, 0.3], i: [0.05, 0.04, 0.03, 0.001, -0.002, 0.0005] },
        L { m: 2.0, c: [0.2, -0.01, 0.03], rpy: [-0.4, 0.1, 0.7], i: [0.01, 0.03, 0.035, 0.0, 0.001, 0.0] },
        L { m: 1.5, c: [0.0, 0.05, 0.1], rpy: [0.0, 0.0, 0.0], i: [0.02, 0.02, 0.005, 0.0, 0.0, 0.0] },
        L { m: 0.7, c: [0.03, 0.0, 0.02], rpy: [0.3, -0.2, 0.1], i: [0.002, 0.003, 0.004, 0.0002, 0.0, -0.0001] },
    ]
}

type J = (&'static str, [f64; 3], [f64; 3], [f64; 3]);

fn joints() -> Vec<J> {
    vec![
        ("revolute", [0.0, 0.0, 0.3], [0.0, 0.0, 0.2], [0.0, 0.0, 1.0]),
        ("continuous", [0.05, 0.1, 0.2], [1.2, -0.3, 0.5], [0.0, 1.0, 1.0]),
        ("prismatic", [0.3, 0.0, 0.0], [0.0, 0.4, 0.0], [1.0, 0.0, -0.5]),
        ("revolute", [0.0, 0.2, 0.1], [-0.7, 0.0, 0.9], [-1.0, 0.2, 0.1]),
    ]
}

fn arm_urdf(extra: &str) -> String {
    let mut s = String::from("<robot name=\"slanted\">\n<link name=\"world\"/>\n");
    let ls = links();
    for (k, (l, (kind, xyz, rpy, axis))) in ls.iter().zip(joints()).enumerate() {
        s += &link_xml(&format!("l{}", k + 1), l);
        let parent = if k == 0 { "world".to_string() } else { format!("l{k}") };
        s += &joint_xml(&format!("j{}", k + 1), kind, &parent, &format!("l{}", k + 1), xyz, rpy, axis);
    }
    s += extra;
    s += "</robot>\n";
    s
}

fn i_matrix(i: &[f64; 6]) -> Matrix3<f64> {
    Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2])
}

/// M = Σ_k m_k J_v,kᵀ J_v,k + J_ω,kᵀ I_k,world J_ω,k from the model's own
/// Jacobians at each link's centre of mass (a route independent of CRBA).
#[test]
fn urdf_general_axes_match_jacobian_mass_matrix() {
    let model = Model::from_urdf_str(&arm_urdf(""), None).unwrap();
    assert_eq!(model.dof(), 4);
    assert_eq!(model.joints()[1].qlim, None, "continuous joints have no limits");
    assert_eq!(model.joints()[2].kind, ftc_dynamics::JointKind::Prismatic);
    let mut data = Data::new(&model);
    let ls = links();
    for (q, qd, _) in states(4, 20) {
        let mut m_ref = DMatrix::<f64>::zeros(4, 4);
        for (k, l) in ls.iter().enumerate() {
            let c = Vector3::from(l.c);
            let j = model.jacobian(&mut data, &q, k, &c).clone();
            let pose = model.link_pose(&q, k);
            let r_link = pose.fixed_view::<3, 3>(0, 0).into_owned();
            let r_in = Iso::from_xyz_rpy([0.0; 3], l.rpy).rot;
            let iw = r_link * r_in * i_matrix(&l.i) * r_in.transpose() * r_link.transpose();
            let jv = j.rows(0, 3);
            let jw = j.rows(3, 3);
            m_ref += jv.transpose() * jv * l.m + jw.transpose() * iw * jw;
        }
        let m = model.mass_matrix(&mut data, &q).clone();
        assert!(rel(&m, &m_ref) < 1e-12, "M {m} vs Σ JᵀIJ {m_ref}");
        // Potential energy gradient = gravity torque.
        let g = model.gravity(&mut data, &q).clone();
        for i in 0..4 {
            let mut e = DVector::zeros(4);
            e[i] = 1e-6;
            let fd = (model.potential_energy(&(&q + &e)) - model.potential_energy(&(&q - &e))) / 2e-6;
            assert!((fd - g[i]).abs() < 1e-6, "dV/dq{i} {fd} vs {}", g[i]);
        }
        let _ = qd;
    }
}

/// A fixed joint merges its child into the parent: the same as locking the
/// joint of a model where it moves; links fixed to the root drop out; a
/// fixed tail carries the end effector.
#[test]
fn fixed_joints_merge_like_locking() {
    let moving = Model::from_urdf_str(&arm_urdf(""), None).unwrap();
    let xml_fixed = arm_urdf("").replace("<joint name=\"j3\" type=\"prismatic\"", "<joint name=\"j3\" type=\"fixed\"");
    let fixed = Model::from_urdf_str(&xml_fixed, None).unwrap();
    assert_eq!(fixed.dof(), 3);
    assert!(compare("fixed j3 vs locked j3", &moving.lock(&[(2, 0.0)]).unwrap(), &fixed) <= 1e-12);

    // Extra fixed links: a sensor on the root (dropped), a camera on l2 (merged),
    // a tool tail after l4 (merged, end effector at its end).
    let extra = [
        link_xml("sensor", &L { m: 5.0, c: [0.0; 3], rpy: [0.0; 3], i: [0.1, 0.1, 0.1, 0.0, 0.0, 0.0] }),
        joint_xml("sensor_mount", "fixed", "world", "sensor", [0.5, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0]),
        link_xml("camera", &L { m: 0.4, c: [0.01, 0.0, 0.02], rpy: [0.0, 0.3, 0.0], i: [0.001, 0.002, 0.002, 0.0, 0.0, 0.0] }),
        joint_xml("camera_mount", "fixed", "l2", "camera", [0.1, 0.05, 0.0], [0.2, 0.0, -0.4], [1.0, 0.0, 0.0]),
        link_xml("flange", &L { m: 0.2, c: [0.0, 0.0, 0.01], rpy: [0.0; 3], i: [1e-4, 1e-4, 1e-4, 0.0, 0.0, 0.0] }),
        joint_xml("flange_mount", "fixed", "l4", "flange", [0.0, 0.0, 0.08], [0.0, 0.0, 0.5], [1.0, 0.0, 0.0]),
        "<link name=\"tcp\"/>".to_string(),
        joint_xml("tcp_mount", "fixed", "flange", "tcp", [0.0, 0.0, 0.05], [0.3, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ]
    .concat();
    let with_extra = Model::from_urdf_str(&arm_urdf(&extra), None).unwrap();
    assert_eq!(with_extra.dof(), 4);
    // Same as making the extra links moving (continuous) joints locked at 0.
    let as_moving = arm_urdf(&extra.replace("type=\"fixed\"", "type=\"continuous\"").replace("sensor_mount\" type=\"continuous\"", "sensor_mount\" type=\"fixed\""));
    // To tip l4 the camera branch moves off the chain and the flange beyond the tip: locked at
    // 0, they are the fixed camera and flange again.
    let locked = Model::load_urdf_str(&as_moving, &UrdfOptions { tip_link: Some("l4".into()), ..Default::default() }).unwrap();
    assert!(locked.notes.iter().any(|n| n.contains("'camera_mount'") && n.contains("locked at 0") && n.contains("'l2'")), "{:?}", locked.notes);
    assert!(locked.notes.iter().any(|n| n.contains("'flange_mount'") && n.contains("flange_mount, tcp_mount") && n.contains("'l4'")), "{:?}", locked.notes);
    let (dm, db) = crate::mjcf::worst(&locked.model, &with_extra);
    assert!(dm < 1e-14 && db < 1e-14, "{dm:e} {db:e}");
    // Dropped, the camera and the flange take their mass with them.
    let dropped = Model::load_urdf_str(&as_moving, &UrdfOptions { tip_link: Some("l4".into()), branches: ftc_dynamics::Branches::Drop, ..Default::default() }).unwrap();
    assert!((dropped.model.total_mass() - (3.0 + 2.0 + 1.5 + 0.7)).abs() < 1e-12 && dropped.notes.iter().filter(|n| n.contains("dropped")).count() == 2, "{:?}", dropped.notes);
    // Without a tip the tree branches there: refused, naming the link to pass.
    let err = Model::from_urdf_str(&as_moving, None).unwrap_err();
    assert!(matches!(err, ModelError::Branching { ref link, .. } if link == "l2") && err.to_string().contains("--tip l2"), "{err}");
    let total = |m: &Model| m.total_mass();
    assert!((total(&with_extra) - (3.0 + 2.0 + 1.5 + 0.7 + 0.4 + 0.2)).abs() < 1e-12);
    // End effector at the tcp: tip given explicitly or found along the fixed tail.
    let tipped = Model::from_urdf_str(&arm_urdf(&extra), Some("tcp")).unwrap();
    let q = DVector::from_column_slice(&[0.3, -0.2, 0.1, 0.5]);
    assert_eq!(tipped.end_effector_pose(&q), with_extra.end_effector_pose(&q));
    let flange_tip = Model::from_urdf_str(&arm_urdf(&extra), Some("flange")).unwrap();
    let t_tcp = Iso::from_xyz_rpy([0.0, 0.0, 0.05], [0.3, 0.0, 0.0]).to_matrix4();
    assert!((flange_tip.end_effector_pose(&q) * t_tcp - tipped.end_effector_pose(&q)).abs().max() < 1e-14);
}

#[test]
fn transmission_armature_is_read() {
    let tr = r#"<transmission name="t2"><type>transmission_interface/SimpleTransmission</type><joint name="j2"/><actuator name="m2"><mechanicalReduction>50</mechanicalReduction><drake:rotor_inertia value="2e-4"/></actuator></transmission>"#;
    let xml = arm_urdf(tr).replace("<robot name=\"slanted\">", "<robot name=\"slanted\" xmlns:drake=\"http://drake.mit.edu\">");
    let m = Model::from_urdf_str(&xml, None).unwrap();
    let a = m.armature();
    assert!((a[1] - 2e-4 * 2500.0).abs() < 1e-15 && a[0] == 0.0, "{a:?}");
}

fn err_of(xml: &str) -> String {
    err_with(xml, InertiaChecks::Lenient)
}

fn err_with(xml: &str, checks: InertiaChecks) -> String {
    let e = Model::from_urdf_str_with(xml, &UrdfOptions { checks, ..Default::default() }).unwrap_err();
    let s = e.to_string();
    println!("{s}");
    s
}

#[test]
fn error_messages_name_the_culprit() {
    // Malformed XML.
    let s = err_of("<robot name=\"x\"><link name=\"a\"></robot>");
    assert!(s.starts_with("malformed URDF"), "{s}");
    // Unsupported joint types.
    for kind in ["floating", "planar"] {
        let s = err_of(&arm_urdf("").replace("name=\"j2\" type=\"continuous\"", &format!("name=\"j2\" type=\"{kind}\"")));
        assert!(s.contains("'j2'") && s.contains(kind), "{s}");
    }
    // Negative mass.
    let s = err_of(&arm_urdf("").replace("<mass value=\"2\"/>", "<mass value=\"-2\"/>"));
    assert!(s.contains("'l2'") && s.contains("-2"), "{s}");
    // Zero mass with inertia (only --strict refuses it).
    let s = err_with(&arm_urdf("").replace("<mass value=\"2\"/>", "<mass value=\"0\"/>"), InertiaChecks::Strict);
    assert!(s.contains("'l2'") && s.contains("mass = 0"), "{s}");
    // Triangle inequality: ixx + iyy < izz.
    let s = err_of(&arm_urdf("").replace("ixx=\"0.01\" iyy=\"0.03\" izz=\"0.035\"", "ixx=\"0.01\" iyy=\"0.03\" izz=\"0.05\""));
    assert!(s.contains("'l2'") && s.contains("triangle") && s.contains("0.05"), "{s}");
    // Not positive definite (strict), not positive semidefinite (default).
    let bad = arm_urdf("").replace("ixx=\"0.01\" iyy=\"0.03\" izz=\"0.035\"", "ixx=\"-0.01\" iyy=\"0.03\" izz=\"0.035\"");
    let s = err_with(&bad, InertiaChecks::Strict);
    assert!(s.contains("'l2'") && s.contains("positive definite") && s.contains("-0.01"), "{s}");
    let s = err_of(&bad);
    assert!(s.contains("'l2'") && s.contains("not positive semidefinite") && s.contains("-0.01"), "{s}");
    // Branching tree.
    let branch = link_xml("b", &L { m: 1.0, c: [0.0; 3], rpy: [0.0; 3], i: [0.01, 0.01, 0.01, 0.0, 0.0, 0.0] }) + &joint_xml("jb", "revolute", "l1", "b", [0.0; 3], [0.0; 3], [0.0, 0.0, 1.0]);
    let s = err_of(&arm_urdf(&branch));
    assert!(s.contains("'l1'") && s.contains("jb") && s.contains("j2"), "{s}");
    // Zero axis.
    let s = err_of(&arm_urdf("").replace("<axis xyz=\"0 1 1\"/>", "<axis xyz=\"0 0 0\"/>"));
    assert!(s.contains("'j2'") && s.contains("axis"), "{s}");
    // Unknown link.
    let s = err_of(&arm_urdf("").replace("<child link=\"l4\"/>", "<child link=\"nowhere\"/>"));
    assert!(s.contains("'j4'") && s.contains("nowhere"), "{s}");
    // Unknown tip.
    let e = Model::from_urdf_str(&arm_urdf(""), Some("hand")).unwrap_err().to_string();
    assert!(e.contains("'hand'"), "{e}");
}
