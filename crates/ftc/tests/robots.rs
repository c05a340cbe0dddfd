//! Any arm through the CLI: 6-joint runs, locked wrists, `ftc dynamics` and `ftc bench` on
//! engine models.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

use ftc_core::scenario::Scenario;

fn ftc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).output().expect("run ftc")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-robot-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn short(name: &str, d: &std::path::Path) -> PathBuf {
    let mut s = Scenario::builtin(name).unwrap();
    s.timing.duration = 0.5;
    let f = d.join(format!("{name}.toml"));
    std::fs::write(&f, s.to_toml()).unwrap();
    f
}

fn metrics(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).unwrap()).unwrap()
}

#[test]
fn six_joint_and_locked_wrist_runs_complete() {
    let d = tmp("runs");
    let f = short("puma560-6dof-fault", &d);
    let o = ftc(&["run", f.to_str().unwrap(), "--out", d.join("six").to_str().unwrap(), "--no-figures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = metrics(&d.join("six"));
    assert_eq!(m["runs"][0]["completed"], true);
    assert_eq!(m["runs"][0]["tracking_rms"].as_array().unwrap().len(), 6);
    let f = short("paper-fault", &d);
    let o = ftc(&["run", f.to_str().unwrap(), "--robot", "puma560", "--lock", "4=0,5=0,6=0", "--out", d.join("locked").to_str().unwrap(), "--no-figures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(metrics(&d.join("locked"))["runs"][0]["tracking_rms"].as_array().unwrap().len(), 3);
    // Without the lock the 3-joint scenario does not fit the 6-joint arm, and says so.
    let o = ftc(&["run", f.to_str().unwrap(), "--robot", "puma560", "--out", d.join("bad").to_str().unwrap(), "--no-figures"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("must have 6 entries"), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn dynamics_of_the_engine_model_matches_the_toolbox_reference() {
    let data = ftc_test_support::reference::load("puma560_rtb.json");
    let s = &data["samples"][0];
    let mut child = Command::new(env!("CARGO_BIN_EXE_ftc")).args(["dynamics", "--robot", "puma560"]).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    let line = serde_json::json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"]}).to_string() + "\n";
    child.stdin.take().unwrap().write_all(line.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success());
    let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for (ours, theirs) in [("tau", "tau"), ("G", "G"), ("cqd", "cqd")] {
        for i in 0..6 {
            let (x, y) = (a[ours][i].as_f64().unwrap(), s[theirs][i].as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{ours}[{i}]: {x} vs {y}");
        }
    }
    let o = ftc(&["dynamics", "--robot", "puma560", "--lock", "9=0"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bench_reports_every_call_as_json() {
    let o = ftc(&["bench", "--robot", "puma560-akb", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["robot"], "puma560-akb");
    assert_eq!(v["dof"], 3);
    for k in ["rnea", "mass_matrix", "forward_dynamics", "sample_gfxtsmc_fxtsosmo"] {
        assert!(v["ns_per_call"][k].as_f64().unwrap() > 0.0, "{k}");
    }
}

#[test]
fn dh_and_urdf_files_give_the_builtins_dynamics() {
    let d = tmp("files");
    let query = b"{\"q\":[0.1,0.2,0.3,0.4,0.5,0.6,0.7],\"qd\":[0.3,-0.2,0.1,0.5,-0.4,0.2,0.1],\"qdd\":[1,0,-1,0.5,0,0.2,-0.3]}\n";
    let answer = |args: &[&str], q: &[u8]| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        c.stdin.take().unwrap().write_all(q).unwrap();
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    for (name, n) in [("puma560", 6), ("panda", 7)] {
        let q = format!("{}\n", {
            let v: serde_json::Value = serde_json::from_slice(query).unwrap();
            let cut = |k: &str| v[k].as_array().unwrap()[..n].to_vec();
            serde_json::json!({"q": cut("q"), "qd": cut("qd"), "qdd": cut("qdd")})
        });
        let dh = d.join(format!("{name}.dh.toml"));
        std::fs::write(&dh, ftc(&["robot", "show", name]).stdout).unwrap();
        let builtin = answer(&["dynamics", "--robot", name], q.as_bytes());
        assert_eq!(answer(&["dynamics", "--dh", dh.to_str().unwrap()], q.as_bytes()), builtin, "{name}: DH file differs from the built-in");
        if name == "panda" {
            let urdf = d.join("panda.urdf");
            std::fs::write(&urdf, ftc(&["robot", "show", name, "--urdf"]).stdout).unwrap();
            let u = answer(&["dynamics", "--urdf", urdf.to_str().unwrap()], q.as_bytes());
            for k in ["tau", "G", "cqd"] {
                for i in 0..n {
                    let (a, b) = (u[k][i].as_f64().unwrap(), builtin[k][i].as_f64().unwrap());
                    assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "URDF {k}[{i}]: {a} vs {b}");
                }
            }
        }
    }
    std::fs::remove_dir_all(&d).ok();
}
