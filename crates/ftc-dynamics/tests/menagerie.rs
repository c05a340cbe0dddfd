//! The patterns of MuJoCo Menagerie's arm files (tests/fixtures): a base
//! fixed to the world with geoms and no `<inertial>`, an arm with a
//! two-finger gripper coupled by an `<equality>` (read with a tip), every
//! body's inertia from its geoms, and a mesh inertia that is refused. The
//! geom inertias are checked against the closed forms of solid bodies
//! (derived here independently of MuJoCo's way of writing them), through
//! the mass matrix of a one-joint arm: `M = I_axis` about the joint axis.

use nalgebra::{DVector, Vector3};

use crate::common::{fixture, fixture_text as text};
use crate::mjcf::worst;
use ftc_dynamics::{Branches, Data, InertiaChecks, LoadedModel, MjcfReadOptions, Model};

fn mjcf(xml: &str, tip: Option<&str>, branches: Branches) -> Result<LoadedModel, String> {
    Model::load_mjcf_str_with(xml, "test.xml", &MjcfReadOptions { tip: tip.map(str::to_string), branches, checks: InertiaChecks::Lenient }).map_err(|e| e.to_string())
}

fn has(notes: &[String], parts: &[&str]) -> bool {
    notes.iter().any(|n| parts.iter().all(|p| n.contains(p)))
}

#[test]
fn a_base_fixed_to_the_world_loads_whatever_its_geoms() {
    let l = Model::load_mjcf_file(&fixture("world_fixed.xml"), InertiaChecks::Lenient).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.model.dof(), 2);
    for b in ["'base'", "'mount'"] {
        assert!(has(&l.notes, &[b, "fixed to the world", "never enters M"]), "{b}: {:?}", l.notes);
    }
    // The base's geoms (a mesh among them) change nothing: the same arm without them.
    let bare = text("world_fixed.xml").replace(r#"<geom type="cylinder" size="0.06 0.05"/>"#, "").replace(r#"<geom type="mesh" mesh="base_shell"/>"#, "").replace(r#"<geom type="box" size="0.03 0.03 0.01"/>"#, "");
    let (dm, db) = worst(&l.model, &mjcf(&bare, None, Branches::Lock).unwrap().model);
    assert!(dm == 0.0 && db == 0.0, "{dm:e} {db:e}");
    // Once the base moves, its mesh matters and is refused.
    let moving = text("world_fixed.xml").replace(r#"<body name="base" pos="0 0 0.05">"#, r#"<body name="base" pos="0 0 0.05"><joint name="j0" axis="0 0 1"/>"#);
    let e = Model::load_mjcf_str(&moving, "moving.xml", InertiaChecks::Lenient).unwrap_err().to_string();
    assert!(e.starts_with("moving.xml:") && e.contains("'base'") && e.contains("mesh 'base_shell'") && e.contains("tetra.obj") && e.contains("<inertial>"), "{e}");
}

#[test]
fn a_gripper_needs_a_tip_and_its_fingers_become_a_payload() {
    let xml = text("gripper.xml");
    let e = mjcf(&xml, None, Branches::Lock).map(|_| ()).unwrap_err();
    assert!(e.contains(r#"<body name="hand">"#) && e.contains("left_finger") && e.contains("right_finger") && e.contains("--tip hand"), "{e}");
    let l = mjcf(&xml, Some("hand"), Branches::Lock).unwrap();
    assert_eq!(l.model.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(), ["j1", "j2", "j3"]);
    for f in ["'left_finger'", "'right_finger'"] {
        assert!(has(&l.notes, &[f, "locked at qpos0", "'link3'"]), "{f}: {:?}", l.notes);
    }
    assert!(has(&l.notes, &["<equality>", "locked or dropped"]), "{:?}", l.notes);
    let finger = 2700.0 * 8.0 * 0.01 * 0.005 * 0.025;
    assert!((l.model.total_mass() - (2.0 + 1.2 + 0.7 + 0.5 + 2.0 * finger)).abs() < 1e-12, "{}", l.model.total_mass());
    // Locked at qpos0 is where the file puts the fingers (the right one's ref included): the same
    // arm with the finger joints deleted, so the fingers are welded to the hand.
    let welded = xml.replace(r#"<joint name="finger_l"/>"#, "").replace(r#"<joint name="finger_r" axis="0 -1 0" ref="0.01"/>"#, "");
    assert!(welded.len() < xml.len() - 60);
    let w = mjcf(&welded, Some("hand"), Branches::Lock).unwrap();
    let (dm, db) = worst(&l.model, &w.model);
    assert!(dm < 1e-15 && db < 1e-15, "{dm:e} {db:e}");
    // Locked at qpos = 0 instead would put the right finger 0.01 m away: the check can tell.
    let at_zero = welded.replace(r#"pos="0 -0.02 0.06""#, r#"pos="0 -0.01 0.06""#);
    let (dz, _) = worst(&l.model, &mjcf(&at_zero, Some("hand"), Branches::Lock).unwrap().model);
    assert!(dz > 1e-9, "{dz:e}");
    // Dropped: the arm without the finger bodies at all.
    let d = mjcf(&xml, Some("hand"), Branches::Drop).unwrap();
    assert!(has(&d.notes, &["'left_finger'", "dropped"]) && has(&d.notes, &["'right_finger'", "dropped"]), "{:?}", d.notes);
    let start = xml.find(r#"<body name="left_finger""#).unwrap();
    let end = xml.rfind("</body>\n            </body>").unwrap();
    let fingerless = format!("{}{}", &xml[..start], &xml[end + "</body>\n".len()..]);
    let (dm, db) = worst(&d.model, &mjcf(&fingerless, None, Branches::Lock).unwrap().model);
    assert!(dm == 0.0 && db == 0.0, "{dm:e} {db:e}");
    // The end effector is the tip's site named ee.
    let q = DVector::from_vec(vec![0.3, -0.5, 0.8]);
    let p_site = l.model.end_effector_pose(&q);
    let tip_link3 = mjcf(&xml, Some("link3"), Branches::Lock).unwrap();
    assert!(has(&tip_link3.notes, &["'hand' and the bodies below it (joints finger_l, finger_r)", "locked"]), "{:?}", tip_link3.notes);
    assert!((p_site - tip_link3.model.end_effector_pose(&q)).abs().max() > 0.1);
    // A tip that is not a body says which bodies there are.
    let e = mjcf(&xml, Some("palm"), Branches::Lock).map(|_| ()).unwrap_err();
    assert!(e.contains(r#"tip "palm""#) && e.contains("hand") && e.contains("left_finger"), "{e}");
}

/// Mass and the moments about the body frame's x, y and z axes of `geoms`
/// (one body at the origin), from M of a one-joint arm about each axis.
fn moments(compiler: &str, geoms: &str) -> (f64, Vector3<f64>) {
    let mut i = Vector3::zeros();
    let mut m = 0.0;
    for (k, axis) in ["1 0 0", "0 1 0", "0 0 1"].iter().enumerate() {
        let xml = format!(r#"<mujoco><compiler angle="radian" {compiler}/><default><default class="c"><geom type="box" size="0.1 0.2 0.3" density="500"/></default></default><worldbody><body name="b"><joint axis="{axis}"/>{geoms}</body></worldbody></mujoco>"#);
        let l = mjcf(&xml, None, Branches::Lock).unwrap_or_else(|e| panic!("{e}\n{xml}"));
        let mut d = Data::new(&l.model);
        i[k] = l.model.mass_matrix(&mut d, &DVector::zeros(1))[(0, 0)];
        m = l.model.total_mass();
    }
    (m, i)
}

fn close(a: Vector3<f64>, b: Vector3<f64>) -> bool {
    (a - b).norm() <= 1e-12 * b.norm()
}

/// The parallel-axis term about x, y, z of mass `m` at `p`.
fn shift(m: f64, p: Vector3<f64>) -> Vector3<f64> {
    m * Vector3::new(p.y * p.y + p.z * p.z, p.x * p.x + p.z * p.z, p.x * p.x + p.y * p.y)
}

#[test]
fn each_primitive_geom_gives_the_solid_body_inertia() {
    let pi = std::f64::consts::PI;
    // Box by mass, offset: (b² + c²) m / 3 with half-sides, plus the parallel-axis term.
    let (m, i) = moments("", r#"<geom type="box" size="0.1 0.2 0.3" mass="2" pos="0.1 -0.2 0.3"/>"#);
    let p = Vector3::new(0.1, -0.2, 0.3);
    assert!(m == 2.0 && close(i, Vector3::new(0.04 + 0.09, 0.01 + 0.09, 0.01 + 0.04) * 2.0 / 3.0 + shift(2.0, p)), "{i}");
    // Sphere by the default density 1000, at an offset.
    let (m, i) = moments("", r#"<geom size="0.05" pos="0 0.3 0"/>"#);
    let ms = 1000.0 * 4.0 / 3.0 * pi * 0.05f64.powi(3);
    assert!((m - ms).abs() < 1e-15 && close(i, Vector3::repeat(0.4 * ms * 0.0025) + shift(ms, Vector3::new(0.0, 0.3, 0.0))), "{i}");
    // Cylinder along x by fromto: radius r, length 0.4, centre (0.2, 0, 0).
    let (m, i) = moments("", r#"<geom type="cylinder" fromto="0 0 0 0.4 0 0" size="0.03" mass="1.5"/>"#);
    let (r, l) = (0.03, 0.4);
    let side = 1.5 * (3.0 * r * r + l * l) / 12.0;
    assert!(m == 1.5 && close(i, Vector3::new(1.5 * r * r / 2.0, side, side) + shift(1.5, Vector3::new(0.2, 0.0, 0.0))), "{i}");
    // Capsule along z: a cylinder and two hemispheres (centroid 3r/8 from the flat face,
    // moment 83/320 m r² across about it), all of one density.
    let (r, h, rho) = (0.02, 0.1, 7800.0);
    let (mc, mh) = (rho * pi * r * r * h, rho * 2.0 / 3.0 * pi * r.powi(3));
    let d = h / 2.0 + 3.0 * r / 8.0;
    let across = mc * (3.0 * r * r + h * h) / 12.0 + 2.0 * (mh * 83.0 / 320.0 * r * r + mh * d * d);
    let along = mc * r * r / 2.0 + 2.0 * mh * 0.4 * r * r;
    let (m, i) = moments("", &format!(r#"<geom type="capsule" size="{r} {}" density="{rho}"/>"#, h / 2.0));
    assert!((m - (mc + 2.0 * mh)).abs() < 1e-15 && close(i, Vector3::new(across, across, along)), "{i} vs {across} {along}");
    // Ellipsoid by density, turned 90 degrees about z: its x and y moments swap.
    let (a, b, c) = (0.03, 0.02, 0.05);
    let me = 1200.0 * 4.0 / 3.0 * pi * a * b * c;
    let (m, i) = moments("", &format!(r#"<geom type="ellipsoid" size="{a} {b} {c}" density="1200" euler="0 0 1.5707963267948966"/>"#));
    assert!((m - me).abs() < 1e-15 && close(i, Vector3::new(me * (a * a + c * c), me * (b * b + c * c), me * (a * a + b * b)) / 5.0), "{i}");
    // A default class, a massless geom and a geom outside inertiagrouprange: only the class's box counts.
    let (m, i) = moments(r#"inertiagrouprange="0 2""#, r#"<geom class="c"/><geom size="1" mass="0"/><geom size="1" group="3"/>"#);
    let mb = 500.0 * 8.0 * 0.1 * 0.2 * 0.3;
    assert!((m - mb).abs() < 1e-12 && close(i, Vector3::new(0.04 + 0.09, 0.01 + 0.09, 0.01 + 0.04) * mb / 3.0), "{i}");
    // inertiafromgeom="true" replaces an <inertial>; "false" ignores the geoms.
    let inl = r#"<inertial pos="0 0 0" mass="3" diaginertia="1 1 1"/><geom class="c"/>"#;
    assert!((moments(r#"inertiafromgeom="true""#, inl).0 - mb).abs() < 1e-12);
    assert_eq!(moments(r#"inertiafromgeom="false""#, r#"<geom class="c"/>"#).0, 0.0);
    assert_eq!(moments("", inl).0, 3.0);
}

#[test]
fn what_needs_more_than_a_primitive_is_refused_naming_it() {
    let e = Model::load_mjcf_file(&fixture("refused_mesh_inertia.xml"), InertiaChecks::Lenient).unwrap_err().to_string();
    assert!(e.contains("refused_mesh_inertia.xml:10: <geom>:") && e.contains("body 'link1'") && e.contains("mesh 'tetra'") && e.contains("file './tetra.obj'") && e.contains("give body 'link1' an <inertial>"), "{e}");
    let one = |geom: &str| mjcf(&format!(r#"<mujoco><worldbody><body name="b"><joint/>{geom}</body></worldbody></mujoco>"#), None, Branches::Lock).map(|_| ()).unwrap_err();
    let e = one(r#"<geom type="box" mesh="shell"/>"#);
    assert!(e.contains("box geom fitted to a mesh") && e.contains("mesh 'shell'"), "{e}");
    let e = one(r#"<geom size="0.1" shellinertia="true"/>"#);
    assert!(e.contains("shellinertia") && e.contains("'b'"), "{e}");
    let e = one(r#"<geom type="capsule" size="0.1"/>"#);
    assert!(e.contains(r#"size="0.1""#) && e.contains("capsule needs 2"), "{e}");
    let e = one(r#"<geom type="box" size="0.1 -0.1 0.1"/>"#);
    assert!(e.contains("> 0"), "{e}");
    let e = one(r#"<geom size="0.1" density="-5"/>"#);
    assert!(e.contains(r#"density="-5""#), "{e}");
    let e = one(r#"<geom type="hfield"/>"#);
    assert!(e.contains(r#"type="hfield""#) && e.contains("sphere, capsule"), "{e}");
    // A mesh of mass 0 adds nothing and needs no reading; nor is a geom in a group outside the range looked at.
    assert!(mjcf(r#"<mujoco><worldbody><body name="b"><joint/><geom size="0.1"/><geom type="mesh" mesh="m" mass="0"/></body></worldbody></mujoco>"#, None, Branches::Lock).is_ok());
    assert!(mjcf(r#"<mujoco><compiler inertiagrouprange="0 2"/><worldbody><body name="b"><joint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/><body name="c"><geom type="mesh" mesh="m" group="4"/></body></body></worldbody></mujoco>"#, None, Branches::Lock).is_ok());
}
