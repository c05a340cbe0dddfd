//! Sweeps: identical results whatever the thread count, after an interruption and --resume,
//! and when split into shards and merged.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use ftc_core::scenario::Scenario;

fn ftc(args: &[&str], threads: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).env("RAYON_NUM_THREADS", threads).output().expect("run ftc")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A 1.5 s version of paper-fault and a 2 x 3 grid over it.
fn files(d: &Path) -> PathBuf {
    let mut s = Scenario::paper_fault();
    s.timing.duration = 1.5;
    s.windows = vec![[0.0, 0.5], [0.5, 1.5]];
    std::fs::write(d.join("short.toml"), s.to_toml()).unwrap();
    let sweep = "name = \"t\"\nbase_file = \"short.toml\"\nmode = \"grid\"\n\n[[axes]]\npath = \"controllers.gfxtsmc.k1\"\nvalues = [2.0, 3.0]\n\n[[axes]]\npath = \"initial.position_offset[0]\"\nrange = [-0.2, 0.2]\nsteps = 3\n";
    let f = d.join("sweep.toml");
    std::fs::write(&f, sweep).unwrap();
    f
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn sweep_results_do_not_depend_on_threads_interruptions_or_shards() {
    let d = tmp("all");
    let f = files(&d);
    let f = f.to_str().unwrap();
    let out = |n: &str| d.join(n).to_str().unwrap().to_string();
    ok(&ftc(&["sweep", f, "--out", &out("full")], "2"));
    let full = std::fs::read_to_string(d.join("full/results.csv")).unwrap();
    assert_eq!(full.lines().count(), 7, "{full}");
    assert!(d.join("full/results.parquet").exists() && d.join("full/figures/sweep_tracking_rms_mean_w2.png").exists());
    assert!(!d.join("full/cases.partial.csv").exists());

    ok(&ftc(&["sweep", f, "--out", &out("one")], "1"));
    assert_eq!(std::fs::read_to_string(d.join("one/results.csv")).unwrap(), full, "thread count changed the results");

    // An interrupted sweep: two finished rows and a torn third line.
    std::fs::create_dir_all(d.join("resumed")).unwrap();
    let lines: Vec<&str> = full.lines().collect();
    let partial = format!("{}\n{}\n{}\n{}", lines[0], lines[4], lines[2], &lines[5][..10]);
    std::fs::write(d.join("resumed/cases.partial.csv"), partial).unwrap();
    let refused = ftc(&["sweep", f, "--out", &out("resumed")], "2");
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    let r = ftc(&["sweep", f, "--out", &out("resumed"), "--resume"], "2");
    ok(&r);
    assert!(String::from_utf8_lossy(&r.stdout).contains("(4 run now"), "{}", String::from_utf8_lossy(&r.stdout));
    assert_eq!(std::fs::read_to_string(d.join("resumed/results.csv")).unwrap(), full, "resume changed the results");

    ok(&ftc(&["sweep", f, "--out", &out("s0"), "--shard", "0/2"], "2"));
    ok(&ftc(&["sweep", f, "--out", &out("s1"), "--shard", "1/2"], "2"));
    assert_eq!(std::fs::read_to_string(d.join("s0/results.csv")).unwrap().lines().count(), 4);
    ok(&ftc(&["sweep-merge", f, "--out", &out("merged"), &out("s0"), &out("s1")], "2"));
    assert_eq!(std::fs::read_to_string(d.join("merged/results.csv")).unwrap(), full, "merged shards differ from the full sweep");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_axes_and_files_are_reported() {
    let d = tmp("bad");
    files(&d);
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "name = \"b\"\nbase_file = \"short.toml\"\nmode = \"grid\"\ncolour = 1\n[[axes]]\npath = \"x\"\nvalues = [1.0]\n").unwrap();
    let o = ftc(&["sweep", bad.to_str().unwrap(), "--out", d.join("o").to_str().unwrap()], "2");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown field `colour`"), "{}", String::from_utf8_lossy(&o.stderr));

    // A path that names no number of the base scenario fails the sweep before any case runs.
    std::fs::write(&bad, "name = \"b\"\nbase_file = \"short.toml\"\nmode = \"grid\"\n[[axes]]\npath = \"controllers.gfxtsmc.kk\"\nvalues = [1.0]\n").unwrap();
    let o = ftc(&["sweep", bad.to_str().unwrap(), "--out", d.join("o2").to_str().unwrap()], "2");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("axis 'controllers.gfxtsmc.kk': no key 'kk'"), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!d.join("o2/cases.partial.csv").exists());

    let o = ftc(&["sweep", bad.to_str().unwrap(), "--out", d.join("o3").to_str().unwrap(), "--shard", "3/2"], "2");
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&d).ok();
}

/// The library's per-case runner (what the Python package and distributed executors call):
/// the cases asked for, in the order asked, equal to the CLI's results.csv rows.
#[test]
fn cases_run_on_their_own_equal_the_full_sweep() {
    let d = tmp("cases");
    let f = files(&d);
    let out = d.join("out");
    ok(&ftc(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()], "2"));
    let loaded = ftc_run::sweep::load(&f).unwrap();
    let rows = ftc_run::sweep::run_cases(&loaded, &[4, 1]).unwrap();
    assert_eq!(rows.iter().map(|r| r.index).collect::<Vec<_>>(), vec![4, 1]);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(loaded.layout.format(&rows[0]), lines[1 + 4]);
    assert_eq!(loaded.layout.format(&rows[1]), lines[1 + 1]);
    let e = ftc_run::sweep::run_cases(&loaded, &[6]).err().unwrap().to_string();
    assert!(e.contains("case 6 does not exist; the sweep has 6 cases"), "{e}");
}
