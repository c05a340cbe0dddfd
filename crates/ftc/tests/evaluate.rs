//! `ftc evaluate` as a user meets it: every problem of a bad campaign file at once, the same
//! report bytes whatever the threads, shards and interruptions, and detectors that behave as
//! known in advance at the two ends of the fault size.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ftc(args: &[&str], threads: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ftc"));
    if let Some(t) = threads {
        c.env("RAYON_NUM_THREADS", t);
    }
    c.args(args).output().expect("run ftc")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-evaluate-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: &Output) {
    assert!(o.status.success(), "ftc failed: {}\n{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
}

const SMALL: &str = r#"
name = "small"
base = "paper-fault"
seed = 11
duration = 1.2
warmup = 0.3
onset = [0.5, 0.8]

[[detectors]]
observer = "fxtsosmo"
thresholds = [0.1, 100.0]
count = 8

[[detectors]]
observer = "momentum"
thresholds = [0.1, 100.0]
count = 8

[[conditions]]
name = "matched"

[[conditions]]
name = "noise"
noise = { position_std = [1e-4, 1e-4, 1e-4], velocity_std = [1e-3, 1e-3, 1e-3] }

[healthy]
runs = 6

[[faults]]
name = "step"
kind = "additive_step"
runs = 4
size = [5.0, 50.0]

[[faults]]
name = "drift"
kind = "drift"
runs = 2
size = [0.01, 0.1]
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn read(dir: &Path, f: &str) -> Vec<u8> {
    std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()))
}

#[test]
fn a_bad_campaign_gets_every_problem_at_once_with_its_line() {
    let d = tmp("bad");
    let text = SMALL.replace("duration = 1.2", "duration = -1.0").replace("count = 8\n\n[[detectors]]", "count = 0\ncolour = 3\n\n[[detectors]]").replace("observer = \"momentum\"", "observer = \"kalman\"").replace("size = [0.01, 0.1]", "size = [0.1, 0.01]");
    let file = write(&d, "bad.toml", &text);
    let o = ftc(&["evaluate", file.to_str().unwrap(), "--out", d.join("out").to_str().unwrap()], None);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let e = String::from_utf8_lossy(&o.stderr);
    let line = |needle: &str| text.lines().position(|l| l.trim_start().starts_with(needle)).unwrap() + 1;
    let f = file.display();
    for want in [
        format!("{f}:{}: detectors[0].colour: unknown field", line("colour")),
        format!("{f}:{}: duration", line("duration")),
        format!("{f}:{}: detectors[0].count", line("count = 0")),
        format!("{f}:{}: detectors[1].observer", line("observer = \"kalman\"")),
        format!("{f}:{}: faults[1].size", line("size = [0.1, 0.01]")),
    ] {
        assert!(e.contains(&want), "missing `{want}` in:\n{e}");
    }
    assert!(!d.join("out").exists(), "nothing may be written for a bad file");
    // A condition the base arm cannot take is found before any run, with its line.
    let text = SMALL.replace("name = \"noise\"\n", "name = \"noise\"\nplant = { payload = 2.0 }\n");
    let file = write(&d, "payload.toml", &text);
    let o = ftc(&["evaluate", file.to_str().unwrap(), "--out", d.join("out").to_str().unwrap()], None);
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let at = text.lines().position(|l| l.starts_with("plant = { payload")).unwrap() + 1;
    assert!(e.contains(&format!("{}:{at}: conditions[1].plant", file.display())) && e.contains("puma560-akb-links"), "{e}");
}

#[test]
fn the_report_is_the_same_bytes_whatever_the_threads_shards_and_interruptions() {
    let d = tmp("same");
    let file = write(&d, "small.toml", SMALL);
    let run = |out: &str, extra: &[&str], threads: &str| {
        let out = d.join(out);
        let mut args = vec!["evaluate", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        ok(&ftc(&args, Some(threads)));
        out
    };
    let one = run("one", &[], "1");
    let two = run("two", &[], "2");
    let s0 = run("s0", &["--shard", "0/2"], "2");
    let s1 = run("s1", &["--shard", "1/2"], "1");
    let merged = d.join("merged");
    ok(&ftc(&["evaluate", file.to_str().unwrap(), "--out", merged.to_str().unwrap(), "--merge", s0.to_str().unwrap(), s1.to_str().unwrap()], None));
    // An interrupted campaign: its partial file holds some whole rows and a torn one.
    let resumed = d.join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    let table = String::from_utf8(read(&one, "runs.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    let partial = format!("{}\n{}\n{}\n{}", lines[0], lines[3], lines[5], &lines[7][..lines[7].len() / 2]);
    std::fs::write(resumed.join("runs.partial.csv"), partial).unwrap();
    let refused = ftc(&["evaluate", file.to_str().unwrap(), "--out", resumed.to_str().unwrap()], None);
    assert_eq!(refused.status.code(), Some(2), "an unfinished campaign needs --resume");
    run("resumed", &["--resume"], "2");
    for f in ["runs.csv", "report.json", "report.md"] {
        let want = read(&one, f);
        for other in [&two, &merged, &resumed] {
            assert!(read(other, f) == want, "{f} differs in {}", other.display());
        }
    }
    for f in ["roc_fxtsosmo.svg", "detection_vs_size_momentum.svg", "delay_vs_size_fxtsosmo.svg"] {
        assert!(one.join("figures").join(f).is_file(), "figure {f}");
    }
    let report: serde_json::Value = serde_json::from_slice(&read(&one, "report.json")).unwrap();
    assert_eq!(report["runs"], 12);
    assert_eq!(report["detectors"][0]["populations"][0]["condition"], "matched");
}

/// At the two ends of the fault size the answer is known in advance: a fault of (almost) size
/// zero is detected no more often than a healthy run of the same population alarms; a huge
/// step is detected in every run within the dwell plus the observer's fixed-time bound T_o
/// (`ftc bounds`).
#[test]
fn tiny_faults_alarm_as_healthy_runs_and_huge_steps_always_and_at_once() {
    let d = tmp("ends");
    let text = SMALL
        .replace("[[conditions]]\nname = \"noise\"\nnoise = { position_std = [1e-4, 1e-4, 1e-4], velocity_std = [1e-3, 1e-3, 1e-3] }\n", "")
        .replace("runs = 6", "runs = 8")
        .replace("duration = 1.2\nwarmup = 0.3\nonset = [0.5, 0.8]", "duration = 2.0\nwarmup = 1.0\nonset = [1.2, 1.6]")
        .replace("name = \"step\"\nkind = \"additive_step\"\nruns = 4\nsize = [5.0, 50.0]", "name = \"tiny\"\nkind = \"additive_step\"\nruns = 8\nsize = [1e-9, 2e-9]")
        .replace("name = \"drift\"\nkind = \"drift\"\nruns = 2\nsize = [0.01, 0.1]", "name = \"huge\"\nkind = \"additive_step\"\nruns = 8\nsize = [2000.0, 3000.0]");
    let file = write(&d, "ends.toml", &text);
    let out = d.join("out");
    ok(&ftc(&["evaluate", file.to_str().unwrap(), "--out", out.to_str().unwrap()], None));
    let r: serde_json::Value = serde_json::from_slice(&read(&out, "report.json")).unwrap();
    let dwell = 0.02;
    let bounds = ftc(&["bounds", "--scenario", "paper-fault", "--json"], None);
    ok(&bounds);
    let bounds: serde_json::Value = serde_json::from_slice(&bounds.stdout).unwrap();
    let t_o = bounds["bounds"]["T_o_fxtsmo"]["value"].as_f64().expect("T_o of the FxTSMO");
    for det in r["detectors"].as_array().unwrap() {
        let p = &det["populations"][0];
        let healthy = p["false_alarms"].as_array().unwrap();
        let tiny = p["classes"][0]["roc"]["points"].as_array().unwrap();
        for (h, t) in healthy.iter().zip(tiny) {
            let upper = h["per_run"]["upper"].as_f64().unwrap();
            assert!(t["detection"].as_f64().unwrap() <= upper + 1e-12, "{}: a size-zero fault detected more often than healthy runs alarm at {}", det["observer"], h["threshold"]);
        }
        // At the threshold calibrated on the healthy runs, a 2000 N m step is seen in every run.
        let huge = &p["classes"][1];
        assert!(p["calibration"]["threshold"].is_number(), "{}: no threshold calibrated", det["observer"]);
        assert_eq!(huge["detected"], 8, "{} at {}", det["observer"], p["calibration"]["threshold"]);
        assert!(huge["delay"]["max"].as_f64().unwrap() <= dwell + t_o, "{}: {} beyond dwell + T_o = {}", det["observer"], huge["delay"], dwell + t_o);
    }
}

/// One observer scored at fixed and at adaptive thresholds on the same runs: on a plant with
/// the friction the campaign declares, no threshold of the grid gives the adaptive detector a
/// healthy run with a false alarm that the fixed one does not have; its columns, figures and
/// report carry its own label. An
/// adaptive detector without a declared uncertainty, or a bad bound, is refused with its line.
#[test]
fn an_adaptive_detector_beside_the_fixed_one_on_the_same_runs() {
    let d = tmp("adaptive");
    let text = SMALL
        .replace("duration = 1.2", "duration = 3.0")
        .replace("warmup = 0.3", "warmup = 1.0")
        .replace("onset = [0.5, 0.8]", "onset = [2.0, 2.5]")
        .replace("[[detectors]]\nobserver = \"momentum\"", "[[detectors]]\nobserver = \"fxtsosmo\"\nthreshold_mode = \"adaptive\"\nthresholds = [0.1, 100.0]\ncount = 8\n\n[[detectors]]\nobserver = \"momentum\"")
        .replace("name = \"noise\"\nnoise = { position_std = [1e-4, 1e-4, 1e-4], velocity_std = [1e-3, 1e-3, 1e-3] }", "name = \"friction\"\nplant = { damping = [2.0, 2.0, 2.0], frictionloss = [5.0, 5.0, 5.0] }")
        + "\n[uncertainty]\ndamping = [2.0, 2.0, 2.0]\nfrictionloss = [5.0, 5.0, 5.0]\n";
    let file = write(&d, "adaptive.toml", &text);
    let out = d.join("out");
    ok(&ftc(&["evaluate", file.to_str().unwrap(), "--out", out.to_str().unwrap()], None));
    let report: serde_json::Value = serde_json::from_slice(&read(&out, "report.json")).unwrap();
    let dets = report["detectors"].as_array().unwrap();
    assert_eq!(dets.len(), 3);
    assert_eq!(dets[1]["observer"], "fxtsosmo");
    assert_eq!(dets[1]["threshold_mode"], "adaptive");
    assert!(dets[0].get("threshold_mode").is_none(), "a fixed detector's report is as before");
    // The adaptive threshold is never below the fixed one, so a run it alarms the fixed one
    // alarms too (more raise events are possible: a varying threshold can split an excursion).
    let friction = |det: &serde_json::Value| det["populations"].as_array().unwrap().iter().find(|p| p["condition"] == "friction").unwrap()["false_alarms"].as_array().unwrap().iter().map(|f| f["runs_with_alarm"].as_u64().unwrap()).collect::<Vec<_>>();
    let (fixed, adaptive) = (friction(&dets[0]), friction(&dets[1]));
    assert!(fixed.iter().zip(&adaptive).all(|(f, a)| a <= f), "runs with a false alarm: fixed {fixed:?} adaptive {adaptive:?}");
    let header = String::from_utf8(read(&out, "runs.csv")).unwrap();
    let header = header.lines().next().unwrap();
    assert!(header.contains(",grid_false_alarms_fxtsosmo_t1,") && header.contains(",grid_false_alarms_fxtsosmo_adaptive_t1,"), "{header}");
    assert!(out.join("figures").join("roc_fxtsosmo_adaptive.svg").exists() && out.join("figures").join("roc_fxtsosmo.svg").exists());
    // Refusals, each with its line.
    let bad = text.replace("\n[uncertainty]\ndamping = [2.0, 2.0, 2.0]\nfrictionloss = [5.0, 5.0, 5.0]\n", "\n[uncertainty]\ndamping = [2.0, -2.0, 2.0]\nhold = 0.0\n");
    let f2 = write(&d, "bad-bound.toml", &bad);
    let e = ftc(&["evaluate", f2.to_str().unwrap(), "--out", d.join("x").to_str().unwrap()], None);
    let msg = String::from_utf8_lossy(&e.stderr);
    assert_eq!(e.status.code(), Some(2), "{msg}");
    let line = |t: &str, needle: &str| t.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    assert!(msg.contains(&format!("{}:{}: uncertainty.damping[1]", f2.display(), line(&bad, "damping = [2.0, -2.0"))), "{msg}");
    assert!(msg.contains(&format!("{}:{}: uncertainty.hold", f2.display(), line(&bad, "hold = 0.0"))), "{msg}");
    let none = text.replace("\n[uncertainty]\ndamping = [2.0, 2.0, 2.0]\nfrictionloss = [5.0, 5.0, 5.0]\n", "\n");
    let f3 = write(&d, "no-bound.toml", &none);
    let e = ftc(&["evaluate", f3.to_str().unwrap(), "--out", d.join("y").to_str().unwrap()], None);
    let msg = String::from_utf8_lossy(&e.stderr);
    assert!(e.status.code() == Some(2) && msg.contains(&format!("{}:{}: detectors[1].threshold_mode", f3.display(), line(&none, "threshold_mode"))) && msg.contains("[uncertainty]"), "{msg}");
}

/// An observer scored on its loss statistic beside its residual on the same runs: the report
/// names the statistic and its unit, the columns and figures carry the `_loss` label, and the
/// two detectors' outcomes are not copies of each other. A loss statistic with an adaptive
/// threshold is refused with its line.
/// Alarms raised in the warm-up are not scored: under +20 % motor inertia the paper's initial
/// error (0.1 rad) drives a healthy arm's momentum residual far above its level after the
/// transient. Scored from 0.3 s, no run has more false alarms than scored from 0 s at any
/// threshold, and some runs that alarm at 0.72 N m and above do so only in the transient.
#[test]
fn alarms_in_the_warmup_are_not_scored() {
    let d = tmp("warmup");
    let base = SMALL.replace("name = \"noise\"\nnoise = { position_std = [1e-4, 1e-4, 1e-4], velocity_std = [1e-3, 1e-3, 1e-3] }", "name = \"inertia\"\nplant = { armature_error = 0.2 }");
    let healthy_alarms = |warmup: &str| {
        let file = write(&d, &format!("w{warmup}.toml"), &base.replace("warmup = 0.3", &format!("warmup = {warmup}")));
        let out = d.join(format!("out{warmup}"));
        ok(&ftc(&["evaluate", file.to_str().unwrap(), "--out", out.to_str().unwrap()], None));
        let csv = String::from_utf8(read(&out, "runs.csv")).unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
        let (condition, class) = (col("condition"), col("class"));
        let alarms: Vec<usize> = (1..=8).map(|k| col(&format!("grid_false_alarms_momentum_t{k}"))).collect();
        let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').collect::<Vec<_>>()).filter(|r| r[condition] == "1.0" && r[class] == "0.0").map(|r| alarms.iter().map(|&c| r[c].parse::<f64>().unwrap()).collect()).collect();
        rows
    };
    let (from_zero, from_warmup) = (healthy_alarms("0.0"), healthy_alarms("0.3"));
    assert_eq!(from_zero.len(), 3, "half the healthy runs are under inertia");
    for (z, w) in from_zero.iter().zip(&from_warmup) {
        assert!(z.iter().zip(w).all(|(z, w)| w <= z), "scored from 0 s: {z:?}, from 0.3 s: {w:?}");
    }
    // When written, two of the three alarm only in the transient at 0.72 N m and above.
    let transient_only = from_zero.iter().zip(&from_warmup).filter(|(z, w)| z[2] > 0.0 && w[2..].iter().all(|&a| a == 0.0)).count();
    assert!(transient_only >= 2, "scored from 0 s: {from_zero:?}, from 0.3 s: {from_warmup:?}");
}

#[test]
fn a_loss_statistic_detector_beside_the_residual_one() {
    let d = tmp("loss-statistic");
    let text = SMALL.replace("[[detectors]]\nobserver = \"momentum\"", "[[detectors]]\nobserver = \"fxtsosmo\"\nstatistic = \"loss\"\nthresholds = [0.5, 50000.0]\ncount = 8\n\n[[detectors]]\nobserver = \"momentum\"");
    let file = write(&d, "loss.toml", &text);
    let out = d.join("out");
    ok(&ftc(&["evaluate", file.to_str().unwrap(), "--out", out.to_str().unwrap()], None));
    let report: serde_json::Value = serde_json::from_slice(&read(&out, "report.json")).unwrap();
    let dets = report["detectors"].as_array().unwrap();
    assert_eq!((dets[1]["observer"].as_str(), dets[1]["statistic"].as_str(), dets[1]["unit"].as_str()), (Some("fxtsosmo"), Some("loss"), Some("1")));
    assert!(dets[0].get("statistic").is_none(), "a residual detector's report is as before");
    let csv = String::from_utf8(read(&out, "runs.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (residual, loss) = (col("grid_false_alarms_fxtsosmo_t1"), col("grid_false_alarms_fxtsosmo_loss_t1"));
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert!(rows.iter().any(|r| r[residual] != r[loss]), "the loss statistic's outcomes copy the residual's");
    assert!(out.join("figures").join("roc_fxtsosmo_loss.svg").exists());
    let bad = text.replace("statistic = \"loss\"\n", "statistic = \"loss\"\nthreshold_mode = \"adaptive\"\n") + "\n[uncertainty]\nfrictionloss = [5.0, 5.0, 5.0]\n";
    let f2 = write(&d, "bad.toml", &bad);
    let e = ftc(&["evaluate", f2.to_str().unwrap(), "--out", d.join("x").to_str().unwrap()], None);
    let msg = String::from_utf8_lossy(&e.stderr);
    let line = bad.lines().position(|l| l.starts_with("statistic = ")).unwrap() + 1;
    assert!(e.status.code() == Some(2) && msg.contains(&format!("{}:{line}: detectors[1].statistic", f2.display())), "{msg}");
}

#[test]
fn a_shown_run_reruns_alone_to_the_campaigns_own_numbers() {
    let dir = tmp("show-run");
    let spec = write(&dir, "small.toml", SMALL);
    let out = dir.join("out");
    ok(&ftc(&["evaluate", spec.to_str().unwrap(), "--out", out.to_str().unwrap()], None));
    let csv = String::from_utf8(read(&out, "runs.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    // Every run, healthy and faulty, matched and under noise (the noise seed must come along,
    // also above TOML's largest integer).
    let mut quoted_seed = false;
    for index in 0..12 {
        let shown = ftc(&["evaluate", spec.to_str().unwrap(), "--show-run", &index.to_string()], None);
        ok(&shown);
        let text = String::from_utf8(shown.stdout).unwrap();
        quoted_seed |= text.contains("seed = \"");
        let file = write(&dir, &format!("run{index}.toml"), &text);
        let rerun = dir.join(format!("rerun{index}"));
        ok(&ftc(&["run", file.to_str().unwrap(), "--no-figures", "--out", rerun.to_str().unwrap()], None));
        let m: serde_json::Value = serde_json::from_slice(&read(&rerun, "metrics.json")).unwrap();
        let r = &m["runs"][0];
        let row: Vec<&str> = csv.lines().nth(index + 1).unwrap().split(',').collect();
        assert_eq!(row[col("case")].parse::<f64>().unwrap(), index as f64);
        let value = |name: &str| row[col(name)].parse::<f64>().unwrap();
        for j in 0..3 {
            assert_eq!(value(&format!("tracking_rms_j{}_w1", j + 1)).to_bits(), r["tracking_rms"][j][0].as_f64().unwrap().to_bits(), "run {index}, joint {}", j + 1);
            assert_eq!(value(&format!("torque_rms_j{}", j + 1)).to_bits(), r["torque_rms"][j].as_f64().unwrap().to_bits(), "run {index}, joint {}", j + 1);
        }
    }
    assert!(quoted_seed, "no run drew a seed above 2^63 - 1: the test no longer covers it");
    // Runs differ, and an index past the last run is named with the runs there are.
    let a = ftc(&["evaluate", spec.to_str().unwrap(), "--show-run", "6"], None).stdout;
    let b = ftc(&["evaluate", spec.to_str().unwrap(), "--show-run", "7"], None).stdout;
    assert_ne!(a, b);
    let bad = ftc(&["evaluate", spec.to_str().unwrap(), "--show-run", "12"], None);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--show-run: 12: the campaign has 12 runs, 0 to 11"), "{}", String::from_utf8_lossy(&bad.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
