//! `ftc robustness` writes study.json, study.csv, study.md and its figures, one row per case.

#[test]
fn files_hold_one_row_per_case() {
    let dir = std::env::temp_dir().join(format!("ftc-robustness-{}", std::process::id()));
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ftc")).args(["robustness", "--out", dir.to_str().unwrap(), "--group", "limits", "--group", "sensor", "--group", "accommodation", "--duration", "2"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("study.json")).unwrap()).unwrap();
    let n = json["cases"].as_array().unwrap().len();
    let csv = std::fs::read_to_string(dir.join("study.csv")).unwrap();
    let widths: Vec<usize> = csv.lines().map(|l| l.split(',').count()).collect();
    assert_eq!(widths.len(), n + 1);
    assert!(widths.iter().all(|w| *w == widths[0]), "ragged CSV: {widths:?}");
    let md = std::fs::read_to_string(dir.join("study.md")).unwrap();
    assert_eq!(md.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| controller")).count(), n);
    let accommodated = json["cases"].as_array().unwrap().iter().filter(|c| c["accommodation"] == true).count();
    assert_eq!(accommodated, 3 * 2 * 7, "each law, alone and with the actuator faults, no sensor fault and the six kinds");
    for f in ["robustness_limits.svg", "robustness_limits.png", "robustness_sensor.svg", "robustness_accommodation.svg", "robustness_accommodation_actuator.png"] {
        assert!(dir.join("figures").join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

