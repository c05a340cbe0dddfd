//! Robot files through the CLI: `ftc robot show` as MJCF (built-ins and files), `--mjcf` inputs
//! of `ftc dynamics` / `ftc bench` / scenario files, `--verbose` notes, `--strict` refusals.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn ftc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).output().expect("run ftc")
}

fn fixture(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../ftc-dynamics/tests/fixtures").join(name).to_string_lossy().into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-robot-files-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn answer(args: &[&str], query: &str) -> serde_json::Value {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    c.stdin.take().unwrap().write_all(query.as_bytes()).unwrap();
    let o = c.wait_with_output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn close(a: &serde_json::Value, b: &serde_json::Value, key: &str) {
    let flat = |v: &serde_json::Value| -> Vec<f64> {
        match v[key].as_array().unwrap()[0].as_array() {
            Some(_) => v[key].as_array().unwrap().iter().flat_map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap())).collect(),
            None => v[key].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect(),
        }
    };
    let (x, y) = (flat(a), flat(b));
    let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt().max(1e-300);
    let diff = x.iter().zip(&y).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt();
    assert!(diff <= 1e-9 * norm, "{key}: {x:?} vs {y:?}");
}

#[test]
fn mjcf_of_every_builtin_gives_its_dynamics_back() {
    let d = tmp("mjcf");
    for (name, n) in [("puma560", 6), ("puma560-akb-links", 6), ("panda", 7)] {
        let o = ftc(&["robot", "show", name, "--mjcf", "--integrator", "rk4", "--torque-limits", "50"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let xml = String::from_utf8(o.stdout).unwrap();
        assert!(xml.contains("integrator=\"RK4\"") && xml.matches("<motor ").count() == n && xml.contains("ctrlrange=\"-50.0 50.0\""), "{xml}");
        let f = d.join(format!("{name}.xml"));
        std::fs::write(&f, xml).unwrap();
        let q: Vec<f64> = (0..n).map(|i| 0.3 * i as f64 - 0.7).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let query = serde_json::json!({"q": q, "qd": qd}).to_string() + "\n";
        let a = answer(&["dynamics", "--robot", name], &query);
        let b = answer(&["dynamics", "--mjcf", f.to_str().unwrap()], &query);
        for k in ["M", "cqd", "G"] {
            close(&b, &a, k);
        }
    }
    // The old output flag still works; a locked built-in exports too.
    assert!(String::from_utf8(ftc(&["robot", "show", "panda", "--urdf"]).stdout).unwrap().starts_with("<?xml"));
    let o = ftc(&["robot", "show", "puma560", "--lock", "4=0,5=0,6=0", "--mjcf"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).matches("<joint ").count() == 3);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn files_convert_and_report_notes() {
    let o = ftc(&["robot", "show", "--urdf-file", &fixture("extensions.urdf"), "--mjcf", "--verbose"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("note: URDF: ignored <gazebo>") && err.contains("package://my_robot/meshes/upper.stl"), "{err}");
    // URDF <dynamics> damping reaches the MJCF joint.
    assert!(String::from_utf8_lossy(&o.stdout).contains("damping=\"0.3\""));
    // Without --verbose no notes.
    assert!(ftc(&["robot", "show", "--urdf-file", &fixture("extensions.urdf"), "--mjcf"]).stderr.is_empty());
    let o = ftc(&["robot", "show", "--mjcf-file", &fixture("arm_classes.xml"), "--urdf"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // No DH table for files.
    let o = ftc(&["robot", "show", "--mjcf-file", &fixture("arm_classes.xml")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mjcf"));
}

#[test]
fn strict_refuses_and_names_the_link() {
    let q = "{\"q\":[0.1,0.2,0.3]}\n";
    let _ = answer(&["dynamics", "--urdf", &fixture("rod_plate.urdf")], q);
    let o = ftc(&["dynamics", "--urdf", &fixture("rod_plate.urdf"), "--strict"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("rod_plate.urdf") && e.contains("'rod'") && e.contains("[0.0, 0.1, 0.1"), "{e}");
    let o = ftc(&["bench", "--mjcf", &fixture("arm_classes.xml"), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn scenario_files_take_an_mjcf_robot() {
    let d = tmp("scenario");
    std::fs::write(d.join("puma.xml"), ftc(&["robot", "show", "puma560", "--mjcf"]).stdout).unwrap();
    let mut s = ftc_core::scenario::Scenario::builtin("paper-fault-rtb").unwrap();
    s.timing.duration = 0.3;
    s.robot = ftc_core::scenario::RobotSpec { builtin: None, dh: None, urdf: None, mjcf: Some("puma.xml".into()), tip_link: None, branches: None, lock: vec![(4, 0.0), (5, 0.0), (6, 0.0)] };
    let f = d.join("s.toml");
    std::fs::write(&f, s.to_toml()).unwrap();
    let out = d.join("out");
    let o = ftc(&["run", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--no-figures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(Path::new(&out.join("metrics.json")).exists());
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_gripper_loads_with_a_tip_and_branches_are_validated() {
    let g = fixture("gripper.xml");
    let q = "{\"q\":[0.1,0.2,0.3],\"qd\":[0,0,0]}\n";
    let o = ftc(&["dynamics", "--mjcf", &g]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("gripper.xml:") && e.contains("--tip hand"), "{e}");
    let locked = answer(&["dynamics", "--mjcf", &g, "--tip", "hand"], q);
    let dropped = answer(&["dynamics", "--mjcf", &g, "--tip", "hand", "--branches", "drop"], q);
    assert_eq!(locked["M"].as_array().unwrap().len(), 3);
    assert_ne!(locked["G"], dropped["G"]);
    let o = ftc(&["dynamics", "--mjcf", &g, "--branches", "drop"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--tip"));
    let o = ftc(&["dynamics", "--mjcf", &g, "--tip", "hand", "--branches", "sideways"]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("sideways") && e.contains("lock") && e.contains("drop"), "{e}");
    let o = ftc(&["dynamics", "--robot", "puma560", "--tip", "hand"]);
    assert!(!o.status.success());
    // The scenario's keys are checked like the rest.
    let mut s = ftc_core::scenario::Scenario::builtin("paper-fault-rtb").unwrap();
    s.robot = ftc_core::scenario::RobotSpec { builtin: None, dh: None, urdf: None, mjcf: Some("gripper.xml".into()), tip_link: Some("hand".into()), branches: Some("drop".into()), lock: vec![] };
    assert!(s.validate().is_ok(), "{:?}", s.validate());
    s.robot.branches = Some("sideways".into());
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("robot.branches") && e.contains("sideways") && e.contains("lock"), "{e}");
    s.robot.branches = Some("lock".into());
    s.robot.tip_link = None;
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("robot.branches") && e.contains("robot.tip_link"), "{e}");
}
