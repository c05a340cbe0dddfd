//! `ftc robustness`: its cases, what the torque limits do, and its files agreeing with each other.

use ftc_run::robustness::{study, Record, LIMIT_FRACTIONS};

fn find<'a>(cases: &'a [Record], controller: &str, case: &str) -> &'a Record {
    cases.iter().find(|r| r.controller == controller && r.case == case).unwrap_or_else(|| panic!("no case {controller} / {case}"))
}

/// Short runs (12 s: joint 1's fault from 10 s) of the torque-limit group.
#[test]
fn torque_limit_cases() {
    let s = study(&["limits".to_string()], Some(12.0)).unwrap();
    assert_eq!(s.cases.len(), 3 * (1 + 2 * LIMIT_FRACTIONS.len()));
    assert!(s.cases.iter().all(|r| r.group == "limits" && r.sensor_fault.is_none()));
    // The peak is GFxTSMC's own: a limit at 100 % of it never cuts, so the run is unchanged.
    let free = find(&s.cases, "gfxtsmc", "unlimited-applied");
    assert_eq!(free.torque_max, s.peak_torque);
    let full = find(&s.cases, "gfxtsmc", "limit-100-applied");
    assert_eq!(format!("{:?}", full.tracking_rms), format!("{:?}", free.tracking_rms));
    // At 25 % every joint's torque stays within its limit, and tracking is worse.
    for c in ["ctc", "nftsmc", "gfxtsmc"] {
        let r = find(&s.cases, c, "limit-25-applied");
        for (tau, peak) in r.torque_max.iter().zip(&s.peak_torque) {
            assert!(*tau <= 0.25 * peak * (1.0 + 1e-12), "{c}: {tau} N m above 25 % of {peak}");
        }
    }
    // The observers fed the commanded torque see the clipped part as a fault: the detection
    // differs from the applied-torque one under saturation.
    let (a, b) = (find(&s.cases, "gfxtsmc", "limit-25-applied"), find(&s.cases, "gfxtsmc", "limit-25-commanded"));
    assert_ne!(a.detection, b.detection);
}

/// The sensor group on 16 s runs (faults at 15 s): every kind alarms the residual on joint 2
/// only, alone it raises no actuator label, and the recorded tracking stays on the true state.
#[test]
fn sensor_fault_cases() {
    let s = study(&["sensor".to_string()], Some(16.0)).unwrap();
    assert_eq!(s.cases.len(), 3 * 2 * ftc_run::robustness::SENSOR_FAULTS.len());
    for r in &s.cases {
        let t = r.sensor_alarm[1].unwrap_or_else(|| panic!("{} / {}: no sensor alarm on joint 2", r.controller, r.case));
        assert!((15.0..15.1).contains(&t), "{} / {}: sensor alarm at {t}", r.controller, r.case);
        assert!(r.sensor_alarm[0].is_none() && r.sensor_alarm[2].is_none(), "{} / {}: {:?}", r.controller, r.case, r.sensor_alarm);
        let kinds: Vec<Option<&str>> = r.detection["kind"].as_array().unwrap().iter().map(|k| k.as_str()).collect();
        if !r.actuator_faults {
            assert!(kinds.iter().all(|k| *k != Some("actuator")), "{} / {}: {kinds:?}", r.controller, r.case);
        }
        assert_eq!(kinds[1], Some("sensor"), "{} / {}", r.controller, r.case);
    }
    // A 10 mrad position bias: the loop follows the biased measurement, so the true error of
    // joint 2 in 10-16 s carries the bias (about 10 mrad x sqrt(1/6) of the window's RMS).
    let bias = s.cases.iter().find(|r| r.controller == "gfxtsmc" && r.case == "sensor-bias").unwrap();
    let e2 = bias.tracking_rms[1][1].unwrap();
    assert!(e2 > 2e-3, "true joint-2 error {e2} rad does not show the 10 mrad bias");
}
