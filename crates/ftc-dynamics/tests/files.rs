//! Robot files from disk (`files.rs`): every refusal's message, word for
//! word (they are the command-line tool's and must not drift), and that good
//! files load the same as the text loaders give.


use std::path::{Path, PathBuf};

use ftc_dynamics::{builtin, builtin_table, Branches, load_dh_file, load_mjcf_file, load_urdf_file, read_text, Data, DhTable, FileError, InertiaChecks, Model, RobotFileError, UrdfOptions, MAX_FILE_BYTES};
use crate::common::fixture;
use nalgebra::DVector;

/// A fresh folder for this test's files.
fn dir(test: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("files").join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn text_err(path: &Path, what: &str) -> String {
    read_text(path, what).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn read_text_refusals_have_the_cli_messages() {
    let d = dir("read_text");
    let sub = d.join("a folder");
    std::fs::create_dir(&sub).unwrap();
    assert_eq!(text_err(&sub, "DH table"), format!("{} is a directory; give a DH table file (TOML), e.g. from `ftc scenario show paper-fault > my.toml`", sub.display()));

    let big = write(&d, "big.urdf", &vec![b'a'; MAX_FILE_BYTES as usize + 1]);
    assert_eq!(text_err(&big, "URDF"), format!("{} is 1048577 bytes; a URDF file may be at most 1048576 bytes", big.display()));
    // At the limit it is read.
    let limit = write(&d, "limit.urdf", &vec![b'a'; MAX_FILE_BYTES as usize]);
    assert_eq!(read_text(&limit, "URDF").unwrap().len(), 1 << 20);

    let bin = write(&d, "table.toml", b"name = \"t\"\0links = []\n");
    assert_eq!(text_err(&bin, "DH table"), format!("{} is a binary file, not a TOML DH table file", bin.display()));

    let latin1 = write(&d, "latin1.toml", b"name = \"caf\xe9\"\n");
    assert_eq!(text_err(&latin1, "scenario"), format!("{} is not UTF-8 text (byte 11), not a TOML scenario file", latin1.display()));

    let missing = d.join("missing.urdf");
    let os = std::fs::metadata(&missing).unwrap_err();
    assert_eq!(text_err(&missing, "URDF"), format!("cannot read URDF file {}: {os}", missing.display()));
    if cfg!(unix) {
        assert!(text_err(&missing, "URDF").ends_with("No such file or directory (os error 2)"));
    }
    // The variants are typed: a caller can tell the reasons apart.
    assert!(matches!(read_text(&missing, "URDF"), Err(FileError::Read { .. })));
    assert!(matches!(read_text(&big, "URDF"), Err(FileError::TooLarge { bytes: 1048577, .. })));
    assert!(matches!(read_text(&latin1, "URDF"), Err(FileError::NotUtf8 { valid_up_to: 11, .. })));

    let good = write(&d, "good.toml", "name = \"ü\"\n".as_bytes());
    assert_eq!(read_text(&good, "DH table").unwrap(), "name = \"ü\"\n");
}

#[test]
fn dh_files_load_and_bad_ones_name_the_file() {
    let d = dir("dh");
    // The built-in table written as TOML loads to the built-in model.
    let table = builtin_table("puma560").unwrap();
    let p = write(&d, "puma.toml", toml::to_string(&table).unwrap().as_bytes());
    let m = load_dh_file(&p).unwrap();
    let q = DVector::from_vec(vec![0.1, 0.5, -0.3, 0.2, 0.4, -0.6]);
    let b = builtin("puma560").unwrap();
    assert_eq!(m.mass_matrix(&mut Data::new(&m), &q), b.mass_matrix(&mut Data::new(&b), &q));

    let text = "name = \"t\"\nlinks = [{ d = 1.0, mass = 3.0 }]\n";
    let bad_toml = write(&d, "bad.toml", text.as_bytes());
    let toml_msg = toml::from_str::<DhTable>(text).unwrap_err().to_string();
    assert!(toml_msg.contains("unknown field `mass`"), "{toml_msg}");
    let e = load_dh_file(&bad_toml).unwrap_err();
    assert!(matches!(e, RobotFileError::DhToml { .. }), "{e:?}");
    assert_eq!(e.to_string(), format!("{}: {toml_msg}", bad_toml.display()));

    let bad_model = write(&d, "negative.toml", b"name = \"bad\"\nlinks = [{ d = 0.1, m = -3.0 }]\n");
    assert_eq!(load_dh_file(&bad_model).unwrap_err().to_string(), format!("{}: DH table 'bad', link 1 (1-based): m = -3.0; a mass must be finite and >= 0 kg", bad_model.display()));

    let folder = d.join("tables");
    std::fs::create_dir(&folder).unwrap();
    assert_eq!(load_dh_file(&folder).unwrap_err().to_string(), format!("{} is a directory; give a DH table file (TOML), e.g. from `ftc scenario show paper-fault > my.toml`", folder.display()));
}

#[test]
fn urdf_files_load_and_bad_ones_name_the_file() {
    for name in ["frame_only.urdf", "point_mass.urdf", "rod_plate.urdf", "extensions.urdf"] {
        let path = fixture(name);
        let from_file = load_urdf_file(&path, None, Branches::Lock, InertiaChecks::Lenient).unwrap_or_else(|e| panic!("{e}"));
        let from_text = Model::load_urdf_str(&std::fs::read_to_string(&path).unwrap(), &UrdfOptions::default()).unwrap();
        assert_eq!((from_file.model.dof(), &from_file.notes), (from_text.model.dof(), &from_text.notes), "{name}");
    }
    // Strict checks reach the loader.
    let e = load_urdf_file(&fixture("point_mass.urdf"), None, Branches::Lock, InertiaChecks::Strict).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}: URDF link 'slider'", fixture("point_mass.urdf").display())), "{e}");
    // So does the tip.
    let e = load_urdf_file(&fixture("frame_only.urdf"), Some("nowhere"), Branches::Lock, InertiaChecks::Lenient).unwrap_err().to_string();
    assert_eq!(e, format!("{}: URDF: tip link 'nowhere' is not defined", fixture("frame_only.urdf").display()));

    let d = dir("urdf");
    let floating = write(&d, "floating.urdf", br#"<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#);
    let e = load_urdf_file(&floating, None, Branches::Lock, InertiaChecks::Lenient).unwrap_err();
    assert!(matches!(e, RobotFileError::Urdf { .. }), "{e:?}");
    assert_eq!(e.to_string(), format!("{}: URDF joint 'j' has type 'floating'; supported types: revolute, continuous, prismatic, fixed", floating.display()));
    let malformed = write(&d, "malformed.urdf", br#"<robot name="x"><link name="a"></robot>"#);
    let e = load_urdf_file(&malformed, None, Branches::Lock, InertiaChecks::Lenient).unwrap_err().to_string();
    assert!(e.starts_with(&format!("{}: malformed URDF: ", malformed.display())), "{e}");
    let bin = write(&d, "robot.urdf", b"<robot>\0</robot>");
    assert_eq!(load_urdf_file(&bin, None, Branches::Lock, InertiaChecks::Lenient).unwrap_err().to_string(), format!("{} is a binary file, not a TOML URDF file", bin.display()));
}

#[test]
fn mjcf_files_load_and_bad_ones_name_file_and_line() {
    for name in ["arm_classes.xml", "arm_plain.xml"] {
        let path = fixture(name);
        let from_file = load_mjcf_file(&path, None, Branches::Lock, InertiaChecks::Lenient).unwrap_or_else(|e| panic!("{e}"));
        let direct = Model::load_mjcf_file(&path, InertiaChecks::Lenient).unwrap();
        assert_eq!((from_file.model.dof(), &from_file.notes), (direct.model.dof(), &direct.notes), "{name}");
    }
    let d = dir("mjcf");
    let missing = d.join("missing.xml");
    let os = std::fs::read_to_string(&missing).unwrap_err();
    assert_eq!(load_mjcf_file(&missing, None, Branches::Lock, InertiaChecks::Lenient).unwrap_err().to_string(), format!("{}:0: <mujoco>: cannot read the file: {os}", missing.display()));
    let ball = write(&d, "ball.xml", b"<mujoco>\n<worldbody>\n<body name=\"b1\"><joint name=\"j1\" type=\"ball\"/></body>\n</worldbody>\n</mujoco>\n");
    let e = load_mjcf_file(&ball, None, Branches::Lock, InertiaChecks::Lenient).unwrap_err();
    assert!(matches!(e, RobotFileError::Mjcf(_)), "{e:?}");
    assert_eq!(e.to_string(), format!("{}:3: <joint name=\"j1\">: type=\"ball\": only hinge and slide joints make a serial arm", ball.display()));
}
