//! Scenario files: the shipped built-ins round-trip and run like the built-ins; bad files get
//! clear errors.

use std::path::PathBuf;
use std::process::{Command, Output};

use ftc_core::scenario::{Scenario, SCENARIOS};

fn ftc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftc")).args(args).output().expect("run ftc")
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ftc-scn-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn shipped_files_are_the_builtins_and_round_trip() {
    for name in SCENARIOS {
        let path = repo().join("scenarios").join(format!("{name}.toml"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let value = Scenario::from_toml(&text, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(value, Scenario::builtin(name).unwrap(), "{name}.toml differs from the built-in");
        assert_eq!(value.to_toml(), text, "{name}: file -> value -> file changed the text");
        let shown = ftc(&["scenario", "show", name]);
        assert_eq!(String::from_utf8(shown.stdout).unwrap(), text);
    }
}

#[test]
fn running_a_file_gives_the_builtins_metrics_byte_for_byte() {
    let d = tmp("same");
    let file = repo().join("scenarios/paper-lumped.toml");
    let a = ftc(&["run", file.to_str().unwrap(), "--out", d.join("a").to_str().unwrap(), "--no-figures"]);
    let b = ftc(&["run", "--scenario", "paper-lumped", "--out", d.join("b").to_str().unwrap(), "--no-figures"]);
    assert!(a.status.success() && b.status.success(), "{} {}", stderr(&a), stderr(&b));
    let ma = std::fs::read(d.join("a/metrics.json")).unwrap();
    let mb = std::fs::read(d.join("b/metrics.json")).unwrap();
    assert!(ma == mb, "metrics differ between the file and the built-in");
    std::fs::remove_dir_all(&d).ok();
}

/// `ftc scenario derive` applies the built-ins' rules: with the built-in's name it prints the
/// built-in, its description aside.
#[test]
fn derive_prints_the_derived_builtins() {
    for (name, robot) in [("panda-fault", "panda"), ("puma560-ranged-fault", "puma560")] {
        let o = ftc(&["scenario", "derive", "--robot", robot, "--name", name]);
        assert!(o.status.success(), "{}", stderr(&o));
        let derived = Scenario::from_toml(&String::from_utf8(o.stdout).unwrap(), name).unwrap_or_else(|e| panic!("{e}"));
        let builtin = Scenario::builtin(name).unwrap();
        assert_eq!(Scenario { description: builtin.description.clone(), ..derived }, builtin, "{name}");
    }
    let o = ftc(&["scenario", "derive", "--robot", "puma560-akb"]);
    assert!(!o.status.success() && stderr(&o).contains("puma560-akb"), "the closed form has no engine model to derive from");
}

fn run_file(d: &std::path::Path, name: &str, contents: &[u8]) -> Output {
    let f = d.join(name);
    std::fs::write(&f, contents).unwrap();
    ftc(&["run", f.to_str().unwrap(), "--out", d.join("out").to_str().unwrap(), "--no-figures"])
}

#[test]
fn bad_files_get_clear_errors() {
    let d = tmp("bad");
    let missing = ftc(&["run", d.join("nope.toml").to_str().unwrap(), "--out", d.join("o").to_str().unwrap()]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("cannot read scenario file") && stderr(&missing).contains("nope.toml"), "{}", stderr(&missing));

    let dir = ftc(&["run", d.to_str().unwrap(), "--out", d.join("o").to_str().unwrap()]);
    assert!(stderr(&dir).contains("is a directory"), "{}", stderr(&dir));

    let bin = run_file(&d, "bin.toml", &[0x7f, b'E', b'L', b'F', 0, 1, 2]);
    assert!(stderr(&bin).contains("binary file"), "{}", stderr(&bin));

    let big = d.join("big.toml");
    std::fs::File::create(&big).unwrap().set_len(100 << 20).unwrap();
    let o = ftc(&["run", big.to_str().unwrap(), "--out", d.join("o").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("104857600 bytes") && stderr(&o).contains("at most"), "{}", stderr(&o));

    let text = Scenario::paper_fault().to_toml();
    let bad = text.replacen("phi_f = 0.02", "phi_f = -0.02\nphi = 0.1", 1).replacen("dwell = 0.02", "dwell = 0.02\ncolour = \"red\"", 1);
    let o = run_file(&d, "bad.toml", bad.as_bytes());
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    let line = |needle: &str| bad.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    assert!(e.contains(&format!("bad.toml:{}: observers.fxtsmo.phi: unknown field `phi`", line("phi ="))), "{e}");
    assert!(e.contains(&format!("bad.toml:{}: detection.colour: unknown field", line("colour ="))), "{e}");
    assert!(e.contains(&format!("bad.toml:{}: observers.fxtsmo.phi_f: observers.fxtsmo.phi_f = -0.02: must be a finite number > 0", line("phi_f ="))), "{e}");
    assert!(!d.join("out").exists(), "no output for a bad file");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bounds_of_a_file_use_its_gains_and_refuse_bad_ones() {
    let d = tmp("bounds");
    let text = Scenario::paper_fault().to_toml().replacen("k1 = 3.0", "k1 = 6.0", 1);
    let f = d.join("k1.toml");
    std::fs::write(&f, &text).unwrap();
    let o = ftc(&["bounds", f.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    // T_s = 1/(k1 (alpha - 1)) + 1/(k2 (1 - gam)) with k1 = 6
    let t_s = v["bounds"]["T_s"]["value"].as_f64().unwrap();
    assert!((t_s - (1.0 / (6.0 * 0.75) + 1.0 / (3.0 * 0.25))).abs() < 1e-12, "{t_s}");
    assert_eq!(v["bounds"]["T_max"]["applicable"], false);
    assert!(v["bounds"]["T_max"]["value"].is_null());
    let bad = d.join("bad.toml");
    std::fs::write(&bad, text.replacen("gam = 0.75", "gam = 0.4", 1)).unwrap();
    let o = ftc(&["bounds", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("controllers.gfxtsmc.gam = 0.4: must lie in (0.5, 1)"), "{}", stderr(&o));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn the_fxtsosmo_travel_floor_follows_the_files_gains() {
    use ftc_core::bounds::{fxtsosmo_least_travel_time, GainStart};
    let d = tmp("travel");
    let mut s = Scenario::paper_fault();
    s.observers.fxtsosmo.adaptive.rho0 = 6.0;
    let f = d.join("rho0.toml");
    std::fs::write(&f, s.to_toml()).unwrap();
    let floor_at_1 = |args: &[&str]| {
        let o = ftc(args);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let t = &v["fxtsosmo_travel"];
        let row = t["rows"].as_array().unwrap().iter().find(|r| (r[0].as_f64().unwrap() - 1.0).abs() < 1e-9).expect("a row at L = 1");
        (GainStart { k: t["k"].as_f64().unwrap(), rho: 0.0, w_eq: t["w_eq"].as_f64().unwrap() }, row[1][0].as_f64().unwrap())
    };
    let (start, faster) = floor_at_1(&["bounds", f.to_str().unwrap(), "--json"]);
    let (_, paper) = floor_at_1(&["bounds", "--scenario", "paper-fault", "--json"]);
    assert_eq!(Some(faster), fxtsosmo_least_travel_time(&s.observers.fxtsosmo, start, 1.0, s.timing.sample_period, 10.0));
    assert!(faster < paper, "a larger rho0 lets xi move sooner: {faster} vs {paper} s");
    let text = String::from_utf8(ftc(&["bounds", "--scenario", "paper-fault"]).stdout).unwrap();
    assert!(text.contains("FxTSOSMO detection-delay floor") && text.contains(&format!("{paper:.3} s")), "{text}");
    std::fs::remove_dir_all(&d).ok();
}
