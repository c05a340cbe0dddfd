//! Robot files people have (tests/fixtures): frame-only links, point masses,
//! rod and plate inertias, meshes and extension elements load by default,
//! each with a note; `--strict` (InertiaChecks::Strict) refuses the
//! degenerate ones as before; what no engine can use is refused by default
//! too, naming the link and the value.


use crate::common::fixture_text as text;
use ftc_dynamics::{InertiaChecks, Model, UrdfOptions};

fn load(name: &str, checks: InertiaChecks) -> Result<ftc_dynamics::LoadedModel, String> {
    Model::load_urdf_str(&text(name), &UrdfOptions { checks, ..Default::default() }).map_err(|e| e.to_string())
}

fn has(notes: &[String], parts: &[&str]) -> bool {
    notes.iter().any(|n| parts.iter().all(|p| n.contains(p)))
}

#[test]
fn each_pattern_loads_with_a_note() {
    let f = load("frame_only.urdf", InertiaChecks::Lenient).unwrap();
    assert_eq!(f.model.dof(), 4);
    assert!(has(&f.notes, &["'wrist_a'", "frame only"]) && has(&f.notes, &["'wrist_b'", "frame only"]), "{:?}", f.notes);
    let p = load("point_mass.urdf", InertiaChecks::Lenient).unwrap();
    assert_eq!(p.model.dof(), 3);
    assert!(has(&p.notes, &["'slider'", "point mass"]) && has(&p.notes, &["'bob'", "point mass"]), "{:?}", p.notes);
    let r = load("rod_plate.urdf", InertiaChecks::Lenient).unwrap();
    assert!(has(&r.notes, &["'rod'", "rod-like"]) && has(&r.notes, &["'plate'", "plate-like"]), "{:?}", r.notes);
    let e = load("extensions.urdf", InertiaChecks::Lenient).unwrap();
    assert_eq!(e.model.dof(), 2);
    for part in [&["package://my_robot/meshes/upper.stl"][..], &["meshes/upper_collision.stl"], &["<gazebo>", "2 times"], &["<ros2_control>"], &["<drake:acceleration> in <joint>"], &["<drake:proximity_properties> in <link>"]] {
        assert!(has(&e.notes, part), "{part:?} not in {:#?}", e.notes);
    }
    // <dynamics> is kept on the joint.
    assert_eq!((e.model.joints()[0].damping, e.model.joints()[0].frictionloss), (0.3, 0.05));
    // Every pattern is positive definite as a whole arm.
    for m in [&f.model, &p.model, &r.model, &e.model] {
        let mut d = ftc_dynamics::Data::new(m);
        let q = nalgebra::DVector::from_element(m.dof(), 0.3);
        assert!(m.mass_matrix(&mut d, &q).clone().cholesky().is_some(), "{}", m.name());
    }
}

#[test]
fn strict_keeps_the_physical_checks() {
    // Massless frames were always fine: zero mass with zero inertia.
    assert!(load("frame_only.urdf", InertiaChecks::Strict).is_ok());
    for (f, link) in [("point_mass.urdf", "'slider'"), ("rod_plate.urdf", "'rod'")] {
        let e = load(f, InertiaChecks::Strict).map(|_| ()).unwrap_err();
        assert!(e.contains(link) && e.contains("positive definite"), "{f}: {e}");
    }
}

#[test]
fn what_no_engine_can_use_is_refused_naming_link_and_value() {
    let xml = text("rod_plate.urdf");
    let refuse = |from: &str, to: &str| {
        assert!(xml.contains(from), "{from}");
        let e = Model::load_urdf_str(&xml.replace(from, to), &UrdfOptions::default()).unwrap_err().to_string();
        println!("{e}");
        e
    };
    let e = refuse("<mass value=\"0.8\"/>", "<mass value=\"-0.8\"/>");
    assert_eq!(e, "URDF link 'plate': mass = -0.8 kg; a mass must be finite and positive (a link with zero mass must also have zero inertia)");
    let e = refuse("<mass value=\"0.8\"/>", "<mass value=\"inf\"/>");
    assert!(e.contains("'plate'") && e.contains("inf"), "{e}");
    let e = refuse("ixx=\"0.003\" iyy=\"0.0045\" izz=\"0.0075\"", "ixx=\"0.003\" iyy=\"0.0045\" izz=\"0.0076\"");
    assert!(e.contains("'plate'") && e.contains("triangle") && e.contains("0.0076") && e.contains("1e-6"), "{e}");
    let e = refuse("ixx=\"0.003\" iyy=\"0.0045\" izz=\"0.0075\"", "ixx=\"0.003\" iyy=\"-0.0045\" izz=\"0.0075\"");
    assert!(e.contains("'plate'") && e.contains("positive semidefinite") && e.contains("-0.0045"), "{e}");
    // Within the stated tolerance (a plate printed with 6 digits) it loads.
    let ok = xml.replace("izz=\"0.0075\"", "izz=\"0.007500004\"");
    assert!(Model::load_urdf_str(&ok, &UrdfOptions::default()).is_ok());
}
