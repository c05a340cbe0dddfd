//! The `ftc` binary as a user meets it: exit codes, error messages, files, determinism.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn ftc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).output().expect("run ftc")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn unknown_names_exit_2_and_list_the_valid_ones() {
    let out = tmp("names");
    let o = ftc(&["run", "--scenario", "paper-nope", "--controller", "ctc", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("paper-nope") && e.contains("paper-fault") && e.contains("paper-lumped") && e.contains("paper-fault-literal"), "{e}");
    let o = ftc(&["run", "--scenario", "paper-fault", "--controller", "pid", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("gfxtsmc"), "{}", stderr(&o));
    let o = ftc(&["run", "--scenario", "paper-fault", "--controller", "gfxtsmc", "--observer", "kalman", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("fxtsosmo"), "{}", stderr(&o));
    assert!(!out.exists(), "nothing may be written for bad input");
}

#[test]
fn an_observer_cannot_drive_a_controller_that_takes_none() {
    let out = tmp("combo");
    let o = ftc(&["run", "--scenario", "paper-fault", "--controller", "ctc", "--observer", "fxtsosmo", "--out", out.to_str().unwrap(), "--no-figures"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--monitor"), "{}", stderr(&o));
}

#[test]
fn an_unwritable_output_folder_fails_before_any_simulation() {
    let base = tmp("unwritable");
    std::fs::create_dir_all(&base).unwrap();
    let file = base.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let out = file.join("sub");
    let start = std::time::Instant::now();
    let o = ftc(&["paper", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("cannot use output folder") && e.contains("a-file"), "{e}");
    assert!(start.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn the_literal_reading_stops_cleanly_with_partial_output() {
    let out = tmp("literal");
    let o = ftc(&["run", "--scenario", "paper-fault-literal", "--controller", "gfxtsmc", "--monitor", "fxtsmo", "--out", out.to_str().unwrap(), "--no-figures"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("stopped:"), "{stdout}");
    let m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    let run = &m["runs"][0];
    assert_eq!(run["completed"], false);
    let t_end = run["t_end"].as_f64().unwrap();
    assert!(t_end > 20.0 && t_end < 21.0, "{t_end}");
    let csv = std::fs::read_to_string(out.join("runs/paper-fault-literal-gfxtsmc.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(lines[0].starts_with("t [s],q1 [rad]"), "{}", lines[0]);
    assert_eq!(lines.len() - 1, (t_end * 1000.0).round() as usize + 1);
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    std::fs::remove_dir_all(&out).ok();
}

fn paper_metrics(threads: &str, out: &Path) -> Vec<u8> {
    let o = Command::new(env!("CARGO_BIN_EXE_ftc")).args(["paper", "--no-figures", "--out", out.to_str().unwrap()]).env("RAYON_NUM_THREADS", threads).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::read(out.join("metrics.json")).unwrap()
}

#[test]
fn paper_metrics_are_byte_identical_whatever_the_thread_count() {
    let (a, b) = (tmp("det1"), tmp("det2"));
    let one = paper_metrics("1", &a);
    let two = paper_metrics("2", &b);
    assert!(one == two, "metrics.json differs between 1 and 2 threads");
    // The same bytes as the golden file the core's own test holds the metrics to.
    let golden = ftc_test_support::repo_root().join("crates/ftc-core/tests/golden/paper_metrics.json");
    assert!(one == std::fs::read(&golden).unwrap(), "ftc paper's metrics.json differs from {}", golden.display());
    let m: serde_json::Value = serde_json::from_slice(&one).unwrap();
    assert_eq!(m["schema"], 1);
    let ids: Vec<&str> = m["runs"].as_array().unwrap().iter().map(|r| r["id"].as_str().unwrap()).collect();
    assert_eq!(ids, ["fault-ctc", "fault-nftsmc", "fault-gfxtsmc", "lumped-nftsmc", "lumped-gfxtsmc", "fault-literal-gfxtsmc"]);
    for r in m["runs"].as_array().unwrap() {
        assert_eq!(r["windows"], serde_json::json!([[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]]));
        assert_eq!(r["tracking_rms"].as_array().unwrap().len(), 3);
    }
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
}

#[test]
fn dynamics_answers_json_lines_and_names_bad_ones() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ftc")).args(["dynamics", "--robot", "puma560-akb"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(b"{\"q\":[0.1,0.2,0.3],\"qd\":[0.5,-0.5,1.0],\"qdd\":[1,2,3]}\n{\"q\":[0,0,0]}\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let lines: Vec<serde_json::Value> = String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2);
    let m = &lines[0]["M"];
    let tau = lines[0]["tau"].as_array().unwrap();
    // tau = M qdd + cqd + G, recomputed from the printed parts
    for i in 0..3 {
        let mq: f64 = (0..3).map(|j| m[i][j].as_f64().unwrap() * [1.0, 2.0, 3.0][j]).sum();
        let want = mq + lines[0]["cqd"][i].as_f64().unwrap() + lines[0]["G"][i].as_f64().unwrap();
        assert!((tau[i].as_f64().unwrap() - want).abs() < 1e-12);
    }
    assert_eq!(lines[1]["cqd"], serde_json::json!([0.0, 0.0, 0.0]));

    let mut child = Command::new(env!("CARGO_BIN_EXE_ftc")).args(["dynamics", "--robot", "puma560-akb"]).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(b"{\"q\":[0,0,0]}\n{\"q\":[1,2]}\n").unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("line 2") && stderr(&o).contains("\"q\" has 2 values"), "{}", stderr(&o));
}

#[test]
fn benchmark_writes_its_files_and_refuses_bad_arms_and_weights_before_running() {
    let out = tmp("benchmark");
    let o = ftc(&["benchmark", "--arm", "paper-fault", "--law", "ctc", "--condition", "fault", "--condition", "noise", "--budget", "0", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("benchmark.json")).unwrap()).unwrap();
    assert_eq!(r["runs"].as_array().unwrap().len(), 2);
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap().lines().count(), 3);
    assert!(String::from_utf8_lossy(&o.stdout).contains("## Rankings by cost"));
    assert!(!out.join("tuned").exists(), "no tuning, no tuned files");
    std::fs::remove_dir_all(&out).ok();
    let bad = tmp("benchmark-bad");
    let o = ftc(&["benchmark", "--arm", "panda-faults", "--out", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("panda-faults") && stderr(&o).contains("panda-fault,"), "{}", stderr(&o));
    let o = ftc(&["benchmark", "--arm", "paper-fault", "--w-torque=-1", "--budget", "0", "--out", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("w-torque = -1"), "{}", stderr(&o));
    assert!(!bad.exists(), "nothing may be written for bad input");
}
