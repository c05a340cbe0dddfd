//! The C example `examples/c/paper_fault_loop.c`, compiled with the system C compiler against
//! `include/ftc.h` and the static library cargo built for this test, closes the paper-fault
//! loop and prints the same trajectory (q and tau per sample) as ftc's own simulator.
//!
//! The scenario is `scenarios/paper-fault.toml` as committed: 40 s, 40 001 samples, every
//! fault of (59) active from 20 s (a few seconds at the test profile's opt-level).

use std::path::{Path, PathBuf};
use std::process::Command;

use ftc_core::scenario::{RunSpec, Scenario};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The static library of this build: cargo puts it next to the test's own dependency
/// artifacts (`target/<profile>/deps`) and copies it to `target/<profile>`; the newest wins.
fn static_lib() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let name = if cfg!(windows) { "ftc_ffi.lib" } else { "libftc_ffi.a" };
    let mut found: Vec<PathBuf> = [deps, deps.parent().unwrap()]
        .iter()
        .flat_map(|d| std::fs::read_dir(d).into_iter().flatten().flatten().map(|e| e.path()))
        .filter(|p| p.file_name().and_then(|f| f.to_str()).is_some_and(|f| f == name || (f.starts_with("libftc_ffi-") && f.ends_with(".a"))))
        .collect();
    found.sort_by_key(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
    found.pop().unwrap_or_else(|| panic!("no {name} near {}: build the ftc-ffi staticlib first (cargo build -p ftc-ffi)", deps.display()))
}

/// Compiles `examples/c/<source>` against the header and the static library into `out`.
fn compile(source: &str, out: &Path) {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let root = repo();
    let status = Command::new(&cc)
        .arg("-std=c99")
        .arg("-Wall")
        .arg("-Wextra")
        .arg("-Werror")
        .arg("-I")
        .arg(root.join("include"))
        .arg(root.join("examples/c").join(source))
        .arg(static_lib())
        .args(["-lpthread", "-ldl", "-lm"])
        .arg("-o")
        .arg(out)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler '{cc}' (set CC): {e}"));
    assert!(status.success(), "compiling examples/c/{source} failed");
}

#[test]
fn the_c_loop_reproduces_the_simulator() {
    let dir = std::env::temp_dir().join(format!("ftc-ffi-c-example-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("paper_fault_loop");
    compile("paper_fault_loop.c", &exe);
    let toml = repo().join("scenarios/paper-fault.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let out = Command::new(&exe).arg(&toml).current_dir(repo()).output().unwrap();
    assert!(out.status.success(), "the C example failed: {}", String::from_utf8_lossy(&out.stderr));
    let csv = String::from_utf8(out.stdout).unwrap();

    let scenario = Scenario::from_toml(&text, "paper-fault.toml").unwrap();
    let rec = ftc_core::run::BuiltRun::akb(&scenario, &RunSpec::of(&scenario)).unwrap().simulate().recording;
    let names = ["t", "q1", "q2", "q3", "tau1", "tau2", "tau3"];
    let cols: Vec<Vec<f64>> = names.iter().map(|n| rec.column(n).unwrap()).collect();

    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(names.join(",").as_str()));
    let mut rows = 0;
    let mut max_diff = 0.0f64;
    for (k, line) in lines.enumerate() {
        let vals: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(vals.len(), names.len(), "row {k}: {line}");
        for (j, v) in vals.iter().enumerate() {
            let d = (v - cols[j][k]).abs();
            assert!(d <= 1e-12, "row {k} {}: C {v:e}, Rust {:e}", names[j], cols[j][k]);
            max_diff = max_diff.max(d);
        }
        rows += 1;
    }
    assert_eq!(rows, rec.rows(), "the C loop printed {rows} samples, the simulator recorded {}", rec.rows());
    eprintln!("{rows} samples, max |C - Rust| = {max_diff:e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `examples/c/clock_statuses.c`: the clock's statuses reach C under their documented names
/// (FTC_REPEATED_TIMESTAMP, FTC_BACKWARD_TIMESTAMP, FTC_SAMPLES_MISSED, FTC_EARLY_SAMPLE,
/// FTC_CLOCK_JUMP), each with a finite torque; the program checks them and exits 1 otherwise.
#[test]
fn the_c_clock_statuses_are_the_documented_ones() {
    let dir = std::env::temp_dir().join(format!("ftc-ffi-c-clock-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("clock_statuses");
    compile("clock_statuses.c", &exe);
    let toml = std::fs::File::open(repo().join("scenarios/paper-fault.toml")).unwrap();
    let out = Command::new(&exe).stdin(toml).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "the C clock program failed: {}\n{stdout}", String::from_utf8_lossy(&out.stderr));
    let codes: Vec<&str> = stdout.lines().map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(codes, ["0", "0", "0", "8", "9", "0", "6", "7", "10", "0"]);
    assert!(stdout.contains("samples were missed"), "{stdout}");
    std::fs::remove_dir_all(&dir).ok();
}
