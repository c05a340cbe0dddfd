//! Sensor-fault accommodation: the robustness study's sensor cases (joint 2 at 15 s, each kind,
//! each law, alone and with the paper's actuator faults) with the reconstruction on, against
//! the same run without the sensor fault; the channel each kind is isolated to; and the
//! actuator faults after a sensor fault labelled `actuator`.

use ftc_core::fault::{SensorFault, SensorFaultKind};
use ftc_core::metrics::RunMetrics;
use ftc_core::observer::{AlarmKind, IdentifiedKind};
use ftc_core::online::{ReconstructedChannel, SensorAccommodationMode};
use ftc_core::scenario::Scenario;
use ftc_core::sim::SimResult;

/// The study's kinds and sizes (`ftc robustness`), with the channel each must be isolated to.
fn kinds() -> [(&'static str, SensorFaultKind, ReconstructedChannel); 6] {
    use ReconstructedChannel::*;
    [
        ("bias", SensorFaultKind::Bias { value: 0.01 }, Position),
        ("stuck", SensorFaultKind::Stuck, Position),
        ("drift", SensorFaultKind::Drift { rate: 0.005 }, Position),
        ("scale", SensorFaultKind::Scale { factor: 0.05 }, Position),
        ("dropout", SensorFaultKind::Dropout { duration: 0.5 }, Both),
        ("velocity_noise", SensorFaultKind::VelocityNoise { std: 0.5, duration: 1.0, seed: 7 }, Velocity),
    ]
}

const LAWS: [&str; 3] = ["ctc", "nftsmc", "gfxtsmc"];

fn scenario(kind: Option<SensorFaultKind>, actuator: bool, mode: SensorAccommodationMode) -> Scenario {
    let mut s = Scenario::paper_fault();
    if !actuator {
        s.faults.clear();
    }
    s.online.sensor_accommodation = mode;
    s.sensor_faults = kind.into_iter().map(|kind| SensorFault { joint: 2, onset: 15.0, kind }).collect();
    s
}

/// As the study: GFxTSMC driven by the FxTSOSMO; CTC and NFTSMC with both observers as monitors.
fn run(s: &Scenario, controller: &str) -> (SimResult<3>, RunMetrics) {
    crate::common::run_law(s, controller, true)
}

/// True tracking RMS over all joints from 15 s to the end, and the peak |tau| of the run.
fn rms_and_peak(r: &SimResult<3>) -> (f64, f64) {
    let rec = &r.recording;
    let t = rec.column("t").unwrap();
    let (mut sum, mut n, mut peak) = (0.0, 0usize, 0.0f64);
    for i in 1..=3 {
        let (e, tau) = (rec.column(&format!("e{i}")).unwrap(), rec.column(&format!("tau{i}")).unwrap());
        for k in 0..t.len() {
            if t[k] >= 15.0 {
                sum += e[k] * e[k];
                n += 1;
            }
            peak = peak.max(tau[k].abs());
        }
    }
    ((sum / n as f64).sqrt(), peak)
}

/// Target: RMS within 2x and peak torque within 1.5x of the fault-free run where the channel
/// can be reconstructed from the other. The dropout freezes both channels for 0.5 s, so its
/// reconstruction is the model's alone: without the actuator faults the fault-free runs of CTC
/// and NFTSMC track to 5 and 0.9 microradians, which the open-loop half second does not; there
/// the bound is absolute (the book's accommodation table has the numbers).
#[test]
fn each_sensor_kind_is_accommodated_within_twice_the_fault_free_tracking_error() {
    for actuator in [false, true] {
        for law in LAWS {
            let (base, _) = run(&scenario(None, actuator, SensorAccommodationMode::Reconstruct), law);
            let (base_rms, base_peak) = rms_and_peak(&base);
            for (name, kind, channel) in kinds() {
                let (r, m) = run(&scenario(Some(kind), actuator, SensorAccommodationMode::Reconstruct), law);
                assert!(r.stop.is_none(), "{law} {name} actuator={actuator}: {:?}", r.stop);
                let (rms, peak) = rms_and_peak(&r);
                let label = format!("{law} {name} actuator={actuator}: rms {rms:.3e} (fault-free {base_rms:.3e}), peak {peak:.1} ({base_peak:.1})");
                assert!(peak <= 1.5 * base_peak, "{label}");
                if name == "dropout" && !actuator && law != "gfxtsmc" {
                    assert!(rms < 3e-5, "{label}");
                } else {
                    assert!(rms <= 2.0 * base_rms, "{label}");
                }
                assert_eq!(m.sensor_detection.reconstructed, vec![None, Some(channel), None], "{label}");
                assert!(m.sensor_detection.reconstructed_at[1].is_some_and(|t| (15.0..15.1).contains(&t)), "{label}: {:?}", m.sensor_detection.reconstructed_at);
            }
        }
    }
}

/// Without the accommodation the same faults cost far more: the cases above are not easy ones.
#[test]
fn without_the_accommodation_the_sensor_faults_cost_tracking() {
    for (name, kind, _) in kinds() {
        let (base, _) = run(&scenario(None, true, SensorAccommodationMode::Off), "gfxtsmc");
        let (r, m) = run(&scenario(Some(kind), true, SensorAccommodationMode::Off), "gfxtsmc");
        let (rms, base_rms) = (rms_and_peak(&r).0, rms_and_peak(&base).0);
        assert!(rms > 2.0 * base_rms, "{name}: {rms:.3e} against {base_rms:.3e}");
        assert!(m.sensor_detection.reconstructed.is_empty(), "{name}");
    }
}

/// The isolation after a sensor fault: with the channel reconstructed, the observers run on a
/// measurement that is right again, so the paper's losses on joints 2 and 3 at 20 s, after
/// joint 2's sensor fault at 15 s, are labelled `actuator` (with the accommodation off they are
/// `sensor`, `tests/sensor.rs`), and the driver's identification still sizes them.
#[test]
fn actuator_faults_after_a_sensor_fault_are_labelled_actuator() {
    for (name, kind, _) in kinds() {
        for law in ["ctc", "gfxtsmc"] {
            let (_, m) = run(&scenario(Some(kind), true, SensorAccommodationMode::Reconstruct), law);
            for (observer, d) in &m.detection {
                assert!(d.time.iter().all(Option::is_some), "{name} {law} {observer}: {:?}", d.time);
                assert_eq!(d.kind, vec![Some(AlarmKind::Actuator); 3], "{name} {law} {observer}");
            }
            if law == "gfxtsmc" {
                let id = &m.identification["fxtsosmo"];
                assert_eq!(&id.kind[1..], &[Some(IdentifiedKind::Loss); 2], "{name}");
                for (i, truth) in [(1, 0.5), (2, 0.35)] {
                    let loss = id.loss[i].unwrap();
                    assert!((loss - truth).abs() <= 0.1 * truth, "{name}: joint {} loss {loss} for {truth}", i + 1);
                }
            }
        }
    }
}

/// Off is the default; on, a run with no sensor alarm is the same run: paper-fault's metrics
/// are equal with the accommodation on and off.
#[test]
fn the_accommodation_is_off_by_default_and_changes_nothing_without_a_sensor_alarm() {
    assert_eq!(Scenario::paper_fault().online.sensor_accommodation, SensorAccommodationMode::Off);
    let (_, off) = run(&scenario(None, true, SensorAccommodationMode::Off), "gfxtsmc");
    let (_, on) = run(&scenario(None, true, SensorAccommodationMode::Reconstruct), "gfxtsmc");
    assert_eq!(serde_json::to_string(&off).unwrap(), serde_json::to_string(&on).unwrap());
}
