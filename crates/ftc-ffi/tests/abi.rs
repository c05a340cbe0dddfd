//! The C ABI under misuse and faults: NULL pointers, invalid handles, bad scenario text and
//! non-finite measurements give error codes and messages, never a crash or a NaN torque; and
//! the diagnosis read through the ABI is the simulator's.

use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::{null, null_mut};

use ftc_core::scenario::{RunSpec, Scenario};
use ftc_ffi::*;

fn paper_fault() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper-fault.toml")).unwrap()
}

fn new_controller(text: &str) -> Result<*mut FtcController, String> {
    let text = CString::new(text).unwrap();
    let mut err = vec![0 as c_char; 8192];
    let h = unsafe { ftc_controller_new(text.as_ptr(), err.as_mut_ptr(), err.len()) };
    let msg = unsafe { CStr::from_ptr(err.as_ptr()) }.to_str().unwrap().to_string();
    if h.is_null() {
        Err(msg)
    } else {
        assert_eq!(msg, "");
        Ok(h)
    }
}

fn new_plant(text: &str) -> *mut FtcPlant {
    let text = CString::new(text).unwrap();
    let h = unsafe { ftc_plant_new(text.as_ptr(), null_mut(), 0) };
    assert!(!h.is_null());
    h
}

#[test]
fn null_pointers_and_handles_are_error_codes() {
    unsafe {
        assert!(ftc_controller_new(null(), null_mut(), 0).is_null());
        assert!(ftc_plant_new(null(), null_mut(), 0).is_null());
        assert_eq!(ftc_controller_dof(null()), 0);
        assert_eq!(ftc_controller_observer_count(null()), 0);
        assert!(ftc_controller_sample_period(null()).is_nan());
        assert_eq!(ftc_controller_reset(null_mut()), FTC_ERR_NULL);
        assert_eq!(ftc_controller_reset_with(null_mut(), [0.0; 3].as_ptr()), FTC_ERR_NULL);
        let mut tau = [7.0; 3];
        assert_eq!(ftc_controller_step(null_mut(), 0.0, [0.0; 3].as_ptr(), [0.0; 3].as_ptr(), tau.as_mut_ptr()), FTC_ERR_NULL);
        assert_eq!(ftc_controller_diagnosis(null(), 0, null_mut(), null_mut(), null_mut(), null_mut(), null_mut(), null_mut()), FTC_ERR_NULL);
        assert_eq!(ftc_controller_observer_name(null(), 0, null_mut(), 0), FTC_ERR_NULL);
        assert_eq!(ftc_plant_dof(null()), 0);
        assert_eq!(ftc_plant_intervals(null()), 0);
        assert!(ftc_plant_time(null()).is_nan());
        assert_eq!(ftc_plant_state(null(), null_mut(), null_mut()), FTC_ERR_NULL);
        assert_eq!(ftc_plant_step(null_mut(), null(), null_mut(), null_mut()), FTC_ERR_NULL);
        ftc_controller_free(null_mut());
        ftc_plant_free(null_mut());

        // Memory that is not a handle: refused by its missing mark, not trusted.
        let mut junk = vec![0u64; std::mem::size_of::<FtcController>() / 8 + 8];
        let fake = junk.as_mut_ptr().cast::<FtcController>();
        assert_eq!(ftc_controller_reset(fake), FTC_ERR_INVALID_HANDLE);
        assert_eq!(ftc_controller_dof(fake), 0);
        assert_eq!(ftc_plant_state(junk.as_mut_ptr().cast::<FtcPlant>(), null_mut(), null_mut()), FTC_ERR_INVALID_HANDLE);

        let c = new_controller(&paper_fault()).unwrap();
        // No measurement: the safe output (hold, zero before any good step), and an error.
        let mut tau = [f64::NAN; 3];
        assert_eq!(ftc_controller_step(c, 0.0, null(), [0.0; 3].as_ptr(), tau.as_mut_ptr()), FTC_ERR_NULL);
        assert_eq!(tau, [0.0; 3]);
        assert_eq!(ftc_controller_step(c, 0.0, [0.0; 3].as_ptr(), [0.0; 3].as_ptr(), null_mut()), FTC_OK);
        assert_eq!(ftc_controller_observer_name(c, 0, null_mut(), 16), FTC_ERR_NULL);
        let mut name = [0 as c_char; 4];
        assert_eq!(ftc_controller_observer_name(c, 0, name.as_mut_ptr(), name.len()), FTC_ERR_TRUNCATED);
        assert_eq!(CStr::from_ptr(name.as_ptr()).to_str().unwrap(), "fxt");
        assert_eq!(ftc_controller_observer_name(c, 9, name.as_mut_ptr(), name.len()), FTC_ERR_ARGUMENT);
        assert_eq!(ftc_controller_diagnosis(c, 2, null_mut(), null_mut(), null_mut(), null_mut(), null_mut(), null_mut()), FTC_ERR_ARGUMENT);
        ftc_controller_free(c);

        let p = new_plant(&paper_fault());
        assert_eq!(ftc_plant_step(p, [f64::NAN, 0.0, 0.0].as_ptr(), null_mut(), null_mut()), FTC_ERR_ARGUMENT);
        assert_eq!(ftc_plant_time(p), 0.0);
        ftc_plant_free(p);
    }
}

#[test]
fn a_bad_scenario_names_every_problem() {
    let text = paper_fault().replacen("gam = 0.75", "gam = 1.25", 1).replacen("kp = 200.0", "kp = 200.0\nki = 2.0", 1);
    assert_ne!(text, paper_fault(), "the scenario no longer has the fields this test breaks");
    let msg = new_controller(&text).unwrap_err();
    assert!(msg.contains("controllers.gfxtsmc.gam = 1.25: must lie in (0.5, 1)"), "{msg}");
    assert!(msg.contains("controllers.ctc.ki: unknown field `ki`"), "{msg}");
    // Exactly what `ftc run FILE` prints after "error: " (with the text named "scenario").
    assert_eq!(msg, Scenario::from_toml(&text, "scenario").unwrap_err().to_string());

    let short = CString::new(text.as_str()).unwrap();
    let mut err = [1 as c_char; 16];
    assert!(unsafe { ftc_plant_new(short.as_ptr(), err.as_mut_ptr(), err.len()) }.is_null());
    assert_eq!(unsafe { CStr::from_ptr(err.as_ptr()) }.to_bytes(), &msg.as_bytes()[..15]);

    let msg = new_controller("name = \"x\"\n[timing\n").unwrap_err();
    assert!(msg.contains("scenario:2: (syntax)"), "{msg}");
    let msg = new_controller(&paper_fault().replacen("builtin = \"puma560-akb\"", "dh = \"no/such/file.toml\"", 1)).unwrap_err();
    assert!(msg.contains("no/such/file.toml"), "{msg}");
}

#[test]
fn a_non_finite_measurement_outputs_the_safe_torque() {
    for (mode, hold) in [("hold", true), ("zero", false)] {
        let text = paper_fault().replacen("bad_measurement = \"hold\"", &format!("bad_measurement = \"{mode}\""), 1);
        assert!(text.contains(&format!("bad_measurement = \"{mode}\"")));
        let c = new_controller(&text).unwrap();
        let p = new_plant(&text);
        let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        unsafe {
            let h = ftc_controller_sample_period(c);
            for k in 0..100 {
                ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
                assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
                assert_eq!(ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut()), FTC_OK);
            }
            let good = tau;
            let mut bad = q;
            bad[1] = f64::NAN;
            let status = ftc_controller_step(c, 100.0 * h, bad.as_ptr(), qd.as_ptr(), tau.as_mut_ptr());
            assert_eq!(status, FTC_NON_FINITE_MEASUREMENT);
            assert_eq!(CStr::from_ptr(ftc_status_message(status)).to_str().unwrap(), "a measured position or velocity is not finite");
            assert!(tau.iter().all(|v| v.is_finite()), "{tau:?}");
            assert_eq!(tau, if hold { good } else { [0.0; 3] }, "{mode}");
            bad[1] = 1e9;
            assert_eq!(ftc_controller_step(c, 100.0 * h, bad.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_MEASUREMENT_OUT_OF_RANGE);
            assert_eq!(ftc_controller_reset(c), FTC_OK);
            assert_eq!(ftc_controller_step(c, 100.0 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            assert_eq!(ftc_controller_reset_with(c, null()), FTC_ERR_NULL);
            assert_eq!(ftc_controller_reset_with(c, qd.as_ptr()), FTC_OK);
            assert_eq!(ftc_controller_step(c, 100.0 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            ftc_controller_free(c);
            ftc_plant_free(p);
        }
    }
}

#[test]
fn every_status_code_has_a_message() {
    for code in [FTC_OK, FTC_NON_FINITE_MEASUREMENT, FTC_MEASUREMENT_OUT_OF_RANGE, FTC_NON_FINITE_TORQUE, FTC_SINGULAR_MASS_MATRIX, FTC_OBSERVER_DIVERGED, FTC_SAMPLES_MISSED, FTC_EARLY_SAMPLE, FTC_REPEATED_TIMESTAMP, FTC_BACKWARD_TIMESTAMP, FTC_CLOCK_JUMP, FTC_ERR_NULL, FTC_ERR_INVALID_HANDLE, FTC_ERR_PANIC, FTC_ERR_ARGUMENT, FTC_ERR_TRUNCATED, 99 as c_int] {
        let m = unsafe { CStr::from_ptr(ftc_status_message(code)) }.to_str().unwrap();
        assert!(!m.is_empty(), "{code}");
        assert_eq!(m == "unknown status code", code == 99, "{code}: {m}");
    }
    assert_eq!(unsafe { CStr::from_ptr(ftc_version()) }.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}

/// Through the fault onsets at 10 s (joint 1) and 20 s (joints 2, 3): every observer's
/// estimate, gain, alarm and identification read through the ABI equal the recording.
#[test]
fn the_diagnosis_is_the_simulators() {
    let text = paper_fault().replacen("duration = 40.0", "duration = 21.0", 1);
    let scenario = Scenario::from_toml(&text, "x").unwrap();
    let rec = ftc_core::run::BuiltRun::akb(&scenario, &RunSpec::of(&scenario)).unwrap().simulate().recording;
    let c = new_controller(&text).unwrap();
    let p = new_plant(&text);
    let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    unsafe {
        assert_eq!(ftc_controller_dof(c), 3);
        assert_eq!(ftc_plant_dof(p), 3);
        assert_eq!(ftc_controller_observer_count(c), 2);
        let h = ftc_controller_sample_period(c);
        let mut alarms = 0;
        for k in 0..=ftc_plant_intervals(p) {
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            for j in 0..2 {
                let mut name = [0 as c_char; 32];
                assert_eq!(ftc_controller_observer_name(c, j, name.as_mut_ptr(), name.len()), FTC_OK);
                let name = CStr::from_ptr(name.as_ptr()).to_str().unwrap();
                let (mut est, mut gain, mut alarm, mut kind, mut loss, mut loss_std) = ([0.0; 3], [0.0; 3], [0 as c_int; 3], [0 as c_int; 3], [0.0; 3], [0.0; 3]);
                let r = ftc_controller_diagnosis(c, j, est.as_mut_ptr(), gain.as_mut_ptr(), alarm.as_mut_ptr(), kind.as_mut_ptr(), loss.as_mut_ptr(), loss_std.as_mut_ptr());
                assert_eq!(r, FTC_OK);
                if k % 500 != 0 {
                    continue;
                }
                for i in 0..3 {
                    let col = |g: &str| rec.row(k)[rec.column_index(&format!("{name}.{g}{}", i + 1)).unwrap()];
                    assert_eq!(est[i], col("omega_hat"), "{name} joint {i} at sample {k}");
                    assert_eq!(gain[i], col("k"));
                    assert_eq!(alarm[i] as f64, col("alarm"));
                    assert_eq!(kind[i] as f64, col("kind"));
                    assert!(loss[i] == col("loss") || (loss[i].is_nan() && col("loss").is_nan()));
                    assert!(loss_std[i] == col("loss_std") || (loss_std[i].is_nan() && col("loss_std").is_nan()));
                    alarms += alarm[i];
                }
            }
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        assert!(alarms > 0, "no alarm through both fault onsets");
        assert!((ftc_plant_time(p) - 21.001).abs() < 1e-9);
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}

/// The caller's own loop over the ABI, joint 2's encoder stuck from 1 s (applied by the caller
/// before each step, as `[[sensor_faults]]` makes the simulator do): `each` sees the sample,
/// the controller after its step, the torque and the simulator's recording of `text` plus the
/// same fault.
fn loop_with_a_stuck_joint_2(text: &str, mut each: impl FnMut(usize, *mut FtcController, &[f64; 3], &ftc_core::sim::Recording)) -> *mut FtcController {
    use ftc_core::fault::{SensorFault, SensorFaultKind, SensorFaults};
    use ftc_core::state::JointState;
    use nalgebra::Vector3;
    let text = text.to_string() + "\n[[sensor_faults]]\nkind = \"stuck\"\njoint = 2\nonset = 1.0\n";
    let scenario = Scenario::from_toml(&text, "x").unwrap();
    let rec = ftc_core::run::BuiltRun::akb(&scenario, &RunSpec::of(&scenario)).unwrap().simulate().recording;
    let mut sensors = SensorFaults::<3>::new(&[SensorFault { joint: 1, onset: 1.0, kind: SensorFaultKind::Stuck }]);
    c_loop(
        &text,
        |t, q, qd| {
            let m = sensors.corrupt(t, &JointState { q: Vector3::from(*q), qd: Vector3::from(*qd) });
            (m.q.into(), m.qd.into())
        },
        |k, c, tau| each(k, c, tau, &rec),
    )
}

/// The caller's loop over the ABI with `text`'s controller and plant: `measure` turns the
/// plant's (t, q, q') into what the controller is given, `each` sees the sample, the
/// controller after its step and the torque; the controller is returned, the plant freed.
fn c_loop(text: &str, mut measure: impl FnMut(f64, &[f64; 3], &[f64; 3]) -> ([f64; 3], [f64; 3]), mut each: impl FnMut(usize, *mut FtcController, &[f64; 3])) -> *mut FtcController {
    let c = new_controller(text).unwrap();
    let p = new_plant(text);
    let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    unsafe {
        let h = ftc_controller_sample_period(c);
        for k in 0..=ftc_plant_intervals(p) {
            let t = k as f64 * h;
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            let (mq, mqd) = measure(t, &q, &qd);
            assert_eq!(ftc_controller_step(c, t, mq.as_ptr(), mqd.as_ptr(), tau.as_mut_ptr()), FTC_OK, "sample {k}");
            each(k, c, &tau);
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        ftc_plant_free(p);
    }
    c
}

/// The residual, its alarm and the labels read through the ABI equal the simulator's.
#[test]
fn the_sensor_diagnosis_is_the_simulators() {
    let (mut r, mut alarm, mut label) = ([0.0; 3], [0 as c_int; 3], [0 as c_int; 3]);
    let c = loop_with_a_stuck_joint_2(&paper_fault().replacen("duration = 40.0", "duration = 3.0", 1), |k, c, _, rec| unsafe {
        if k == 0 {
            assert_eq!(ftc_controller_sensor_diagnosis(null(), 0, null_mut(), null_mut(), null_mut()), FTC_ERR_NULL);
            assert_eq!(ftc_controller_sensor_diagnosis(c, 2, null_mut(), null_mut(), null_mut()), FTC_ERR_ARGUMENT);
        }
        assert_eq!(ftc_controller_sensor_diagnosis(c, 0, r.as_mut_ptr(), alarm.as_mut_ptr(), label.as_mut_ptr()), FTC_OK);
        for i in 0..3 {
            let col = |g: &str| rec.row(k)[rec.column_index(&format!("sensor.{g}{}", i + 1)).unwrap()];
            assert_eq!((r[i], alarm[i] as f64), (col("residual"), col("alarm")), "joint {} at sample {k}", i + 1);
        }
    });
    assert_eq!(alarm, [0, 1, 0], "the stuck joint alarms");
    assert_eq!(label[1], 2, "and is labelled sensor");
    unsafe { ftc_controller_free(c) };
}

/// The same with the accommodation on: the torque and the reconstructed channels read through
/// the ABI are the simulator's, sample by sample, and joint 2's position is reconstructed from
/// the stuck sample on.
#[test]
fn the_accommodation_is_the_simulators() {
    let (mut channel, mut since, mut stop) = ([0 as c_int; 3], [0.0; 3], [0 as c_int; 3]);
    let text = paper_fault().replacen("duration = 40.0", "duration = 2.0", 1).replacen("sensor_accommodation = \"off\"", "sensor_accommodation = \"reconstruct\"", 1);
    let c = loop_with_a_stuck_joint_2(&text, |k, c, tau, rec| unsafe {
        if k == 0 {
            assert_eq!(ftc_controller_reconstruction(null(), null_mut(), null_mut(), null_mut()), FTC_ERR_NULL);
        }
        assert_eq!(ftc_controller_reconstruction(c, channel.as_mut_ptr(), since.as_mut_ptr(), stop.as_mut_ptr()), FTC_OK);
        for i in 0..3 {
            let col = |g: &str| rec.row(k)[rec.column_index(&format!("{g}{}", i + 1)).unwrap()];
            assert_eq!((tau[i], channel[i] as f64), (col("tau"), col("sensor.reconstructed")), "joint {} at sample {k}", i + 1);
        }
    });
    assert_eq!(channel, [0, 1, 0], "joint 2's position is reconstructed");
    assert!(since[1] >= 1.0 && since[1] < 1.01 && since[0].is_nan(), "{since:?}");
    assert_eq!(stop, [0; 3], "a position reconstruction asks for no stop");
    unsafe { ftc_controller_free(c) };
}

/// The time-scaled reference under half the peak torque (the robustness study's `scaled-50`):
/// the torques and the path time read through the ABI are the simulator's, sample by sample,
/// and the block ends stopped, the hold within the limits.
#[test]
fn the_time_scaling_is_the_simulators() {
    let text = "torque_limit = [68.25, 64.25, 21.0]\n".to_string() + &paper_fault().replacen("duration = 40.0", "duration = 13.0", 1).replacen("time_scaling = \"off\"", "time_scaling = \"dynamic\"", 1);
    let scenario = Scenario::from_toml(&text, "x").unwrap();
    let rec = ftc_core::run::BuiltRun::akb(&scenario, &RunSpec::of(&scenario)).unwrap().simulate().recording;
    let c = new_controller(&text).unwrap();
    let p = new_plant(&text);
    let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let (mut path, mut speed, mut stopping, mut hold) = (0.0, 0.0, 0 as c_int, 0 as c_int);
    unsafe {
        assert_eq!(ftc_controller_time_scaling(null(), null_mut(), null_mut(), null_mut(), null_mut()), FTC_ERR_NULL);
        let h = ftc_controller_sample_period(c);
        for k in 0..=ftc_plant_intervals(p) {
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            assert_eq!(ftc_controller_time_scaling(c, &mut path, &mut speed, &mut stopping, &mut hold), FTC_OK);
            let col = |name: &str| rec.row(k)[rec.column_index(name).unwrap()];
            assert_eq!((tau, path, speed), ([col("tau1"), col("tau2"), col("tau3")], col("scaling.path_time"), col("scaling.speed")), "sample {k}");
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        assert!(stopping == 1 && hold == 1 && speed == 0.0 && path > 12.0 && path < 13.0, "stopped at path {path} s");
        ftc_plant_free(p);
        ftc_controller_free(c);
    }
    // Off, it says so: the path time is not defined.
    let c = new_controller(&paper_fault()).unwrap();
    unsafe {
        assert_eq!(ftc_controller_time_scaling(c, &mut path, &mut speed, &mut stopping, &mut hold), FTC_OK);
        assert!(path.is_nan() && (speed, stopping, hold) == (1.0, 0, 1));
        ftc_controller_free(c);
    }
}

/// A rigid-body-engine robot (the 6-joint `puma560`) goes through the same handles: the loop
/// over the ABI reproduces `ftc run`'s own run of that scenario.
#[test]
fn an_engine_robot_runs_through_the_abi() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/puma560-6dof-fault.toml")).unwrap();
    let text = text.replacen("duration = 40.0", "duration = 0.5", 1);
    let scenario = Scenario::from_toml(&text, "x").unwrap();
    let spec = RunSpec::of(&scenario);
    let robot = ftc_core::run::resolve_robot(&scenario, std::path::Path::new(".")).unwrap();
    let ftc_core::robot::ByArm::RigidBody6(mut run) = ftc_core::run::AnyRun::build(&scenario, &spec, &robot).unwrap() else { panic!("puma560 has 6 joints") };
    let rec = run.simulate().recording;
    let c = new_controller(&text).unwrap();
    let p = new_plant(&text);
    let (mut q, mut qd, mut tau) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    unsafe {
        assert_eq!((ftc_controller_dof(c), ftc_plant_dof(p)), (6, 6));
        let h = ftc_controller_sample_period(c);
        for k in 0..=ftc_plant_intervals(p) {
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            for i in 0..6 {
                assert_eq!(q[i], rec.row(k)[rec.column_index(&format!("q{}", i + 1)).unwrap()], "q{} at sample {k}", i + 1);
                assert_eq!(tau[i], rec.row(k)[rec.column_index(&format!("tau{}", i + 1)).unwrap()], "tau{} at sample {k}", i + 1);
            }
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        assert_eq!(ftc_plant_intervals(p) + 1, rec.rows());
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}

/// The bound of a healthy residual through the ABI: zeros without `[uncertainty]`; with a
/// declared dry friction of 5 N m per joint, the momentum residual's bound (N m) is exactly
/// that at every step, and the Omega_hat bound of the driving observer is positive.
#[test]
fn the_residual_bound_reads_through_the_abi() {
    let base = paper_fault().replacen("duration = 40.0", "duration = 0.5", 1).replacen("monitors = [\"fxtsmo\"]", "monitors = [\"fxtsmo\", \"momentum\"]", 1);
    let declared = format!("{base}\n[uncertainty]\nfrictionloss = [5.0, 5.0, 5.0]\n");
    for (text, declared) in [(base, false), (declared, true)] {
        let c = new_controller(&text).unwrap();
        let p = new_plant(&text);
        let (mut q, mut qd, mut tau, mut b) = ([0.0; 3], [0.0; 3], [0.0; 3], [f64::NAN; 3]);
        unsafe {
            assert_eq!(ftc_controller_residual_bound(null(), 2, b.as_mut_ptr()), FTC_ERR_NULL);
            assert_eq!(ftc_controller_residual_bound(c, 3, b.as_mut_ptr()), FTC_ERR_ARGUMENT);
            let h = ftc_controller_sample_period(c);
            for k in 0..=ftc_plant_intervals(p) {
                ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
                assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
                assert_eq!(ftc_controller_residual_bound(c, 2, b.as_mut_ptr()), FTC_OK);
                assert!(b.iter().all(|v| *v == if declared { 5.0 } else { 0.0 }), "momentum bound {b:?} at step {k} (declared: {declared})");
                assert_eq!(ftc_controller_residual_bound(c, 0, b.as_mut_ptr()), FTC_OK);
                assert!(b.iter().all(|v| if declared { *v > 0.0 } else { *v == 0.0 }), "Omega_hat bound {b:?} (declared: {declared})");
                ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
            }
            ftc_controller_free(c);
            ftc_plant_free(p);
        }
    }
}

/// The loss statistic through the ABI: NULL and a slot out of range refused; on
/// `paper-fault` from 22 s on, the driver's statistic of joints 2 and 3 (losses from 20 s)
/// exceeds 10, as the Rust block's own test holds.
#[test]
fn the_loss_statistic_reads_through_the_abi() {
    let text = paper_fault().replacen("duration = 40.0", "duration = 23.0", 1);
    let c = new_controller(&text).unwrap();
    let p = new_plant(&text);
    let (mut q, mut qd, mut tau, mut l) = ([0.0; 3], [0.0; 3], [0.0; 3], [f64::NAN; 3]);
    unsafe {
        assert_eq!(ftc_controller_loss_statistic(null(), 0, l.as_mut_ptr()), FTC_ERR_NULL);
        assert_eq!(ftc_controller_loss_statistic(c, 2, l.as_mut_ptr()), FTC_ERR_ARGUMENT);
        let h = ftc_controller_sample_period(c);
        for k in 0..=ftc_plant_intervals(p) {
            let t = k as f64 * h;
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            assert_eq!(ftc_controller_step(c, t, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            assert_eq!(ftc_controller_loss_statistic(c, 0, l.as_mut_ptr()), FTC_OK);
            if t >= 22.0 {
                assert!(l[1] > 10.0 && l[2] > 10.0, "at {t} s: {l:?}");
            }
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}

/// The momentum observer as a monitor through the ABI: its residual r (N m) is zero on the
/// healthy arm and carries the joint-1 fault once it acts (paper-fault: from 10 s).
#[test]
fn the_momentum_residual_reads_through_the_abi() {
    let text = paper_fault().replacen("duration = 40.0", "duration = 12.0", 1).replacen("monitors = [\"fxtsmo\"]", "monitors = [\"fxtsmo\", \"momentum\"]", 1);
    let c = new_controller(&text).unwrap();
    let p = new_plant(&text);
    let (mut q, mut qd, mut tau, mut r) = ([0.0; 3], [0.0; 3], [0.0; 3], [f64::NAN; 3]);
    unsafe {
        assert_eq!(ftc_controller_observer_count(c), 3);
        assert_eq!(ftc_controller_residual(null(), 2, r.as_mut_ptr()), FTC_ERR_NULL);
        assert_eq!(ftc_controller_residual(c, 3, r.as_mut_ptr()), FTC_ERR_ARGUMENT);
        let h = ftc_controller_sample_period(c);
        let (mut before, mut after) = (0.0f64, 0.0f64);
        for k in 0..=ftc_plant_intervals(p) {
            ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr());
            assert_eq!(ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()), FTC_OK);
            assert_eq!(ftc_controller_residual(c, 2, r.as_mut_ptr()), FTC_OK);
            let t = k as f64 * h;
            if (2.0..10.0).contains(&t) {
                before = before.max(r.iter().fold(0.0f64, |m, v| m.max(v.abs())));
            }
            if t >= 11.0 {
                after = after.max(r[0].abs());
            }
            ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut());
        }
        assert!(before < 0.5, "healthy arm: |r| up to {before} N m");
        assert!(after > 5.0 * before.max(0.1), "the joint-1 fault: |r1| up to {after} N m");
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}

/// Every control law named in `[run]` (the baselines the paper does not run included):
/// the torques a C loop over the ABI gets equal the simulator's bit for bit. A law that
/// uses a compensation is driven by the FxTSOSMO, the others by none.
#[test]
fn every_law_by_name_gives_the_simulators_torques() {
    for (law, observer) in [("ctc", None), ("nftsmc", None), ("smc", Some("fxtsosmo")), ("stsmc", Some("fxtsosmo")), ("asmc", Some("fxtsosmo")), ("tde", None), ("adrc", None)] {
        let run = format!("[run]\ncontroller = \"{law}\"\n{}monitors = [\"fxtsmo\"]\n", observer.map_or(String::new(), |o| format!("observer = \"{o}\"\n")));
        let text = paper_fault().replacen("duration = 40.0", "duration = 12.0", 1).replacen("[run]\ncontroller = \"gfxtsmc\"\nobserver = \"fxtsosmo\"\nmonitors = [\"fxtsmo\"]\n", &run, 1);
        let scenario = Scenario::from_toml(&text, "x").unwrap();
        assert_eq!(scenario.run.controller, law);
        let rec = ftc_core::run::BuiltRun::akb(&scenario, &RunSpec::of(&scenario)).unwrap().simulate().recording;
        let cols: Vec<usize> = (1..=3).map(|i| rec.column_index(&format!("tau{i}")).unwrap()).collect();
        let c = c_loop(
            &text,
            |_, q, qd| (*q, *qd),
            |k, _, tau| {
                for i in 0..3 {
                    assert_eq!(tau[i].to_bits(), rec.row(k)[cols[i]].to_bits(), "{law}: joint {} at sample {k}", i + 1);
                }
            },
        );
        unsafe { ftc_controller_free(c) };
    }
}
