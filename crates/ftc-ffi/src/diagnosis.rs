//! Reading what the controller's observers say: their names and, per observer slot, the
//! fault estimate, adaptive gain, alarm and identification of the last step, and the sensor-fault
//! residual with each alarm's actuator / sensor label.

use std::ffi::{c_char, c_int};

use ftc_core::observer::{AlarmKind, IdentifiedKind};
use ftc_core::online::{FaultTolerantController, ReconstructedChannel};
use ftc_core::robot::RobotModel;

use ftc_core::with_arm;

use crate::controller::FtcController;
use crate::error::*;
use crate::handle::get;

/// Number of observer slots (driver first, then monitors, as in the scenario's `[run]`);
/// 0 for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_observer_count(h: *const FtcController) -> usize {
    // SAFETY: forwarded caller contract.
    guard(0, || unsafe { get(h) }.map_or(0, |c| with_arm!(&c.online, o => o.observers().len())))
}

/// The name of observer slot `i` (e.g. "fxtsosmo"), NUL-terminated into `buf` of `len`
/// bytes. Returns FTC_ERR_TRUNCATED if it did not fit, FTC_ERR_ARGUMENT for a bad index.
///
/// # Safety
/// `h` is NULL or a live handle; `buf` is NULL or valid for `len` bytes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_observer_name(h: *const FtcController, i: usize, buf: *mut c_char, len: usize) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        let c = match unsafe { get(h) } {
            Ok(c) => c,
            Err(e) => return e,
        };
        let Some(name) = with_arm!(&c.online, o => o.observers().get(i).map(|s| s.name())) else { return FTC_ERR_ARGUMENT };
        if buf.is_null() {
            return FTC_ERR_NULL;
        }
        // SAFETY: forwarded caller contract on `buf`.
        if unsafe { write_text(buf, len, name) } {
            FTC_OK
        } else {
            FTC_ERR_TRUNCATED
        }
    })
}

/// Per-joint outputs of `ftc_controller_diagnosis`; each pointer NULL or N elements.
struct DiagnosisOut {
    omega_hat: *mut f64,
    gain: *mut f64,
    alarm: *mut c_int,
    kind: *mut c_int,
    loss: *mut f64,
    loss_std: *mut f64,
}

/// # Safety
/// `p` is NULL or valid for writes at index `i`.
unsafe fn put<T>(p: *mut T, i: usize, v: T) {
    if !p.is_null() {
        // SAFETY: per the contract.
        unsafe { *p.add(i) = v };
    }
}

/// # Safety
/// Every non-NULL pointer of `out` is valid for N writes.
unsafe fn diagnosis<R: RobotModel<N>, const N: usize>(o: &FaultTolerantController<R, N>, observer: usize, out: &DiagnosisOut) -> c_int {
    let Some(slot) = o.observers().get(observer) else { return FTC_ERR_ARGUMENT };
    let d = slot.diagnosis();
    for i in 0..N {
        let id = &d.identification[i];
        // SAFETY: per the contract, and i < N.
        unsafe {
            put(out.omega_hat, i, d.estimate[i]);
            put(out.gain, i, d.gain[i]);
            put(out.alarm, i, c_int::from(d.alarm[i]));
            put(out.kind, i, IdentifiedKind::code(id.kind) as c_int);
            put(out.loss, i, id.loss);
            put(out.loss_std, i, id.loss_std);
        }
    }
    FTC_OK
}

/// What observer slot `observer` said at the last step, per joint (N elements each; any
/// pointer may be NULL when not wanted): the fault estimate Omega_hat (rad/s^2), the adaptive
/// gain, the alarm (0/1), the identified kind (0 none, 1 additive, 2 loss of effectiveness),
/// the identified loss fraction and its standard deviation. Zeros before the first step.
///
/// # Safety
/// `h` is NULL or a live handle; every non-NULL output is valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_diagnosis(
    h: *const FtcController,
    observer: usize,
    omega_hat: *mut f64,
    gain: *mut f64,
    alarm: *mut c_int,
    kind: *mut c_int,
    loss: *mut f64,
    loss_std: *mut f64,
) -> c_int {
    let out = DiagnosisOut { omega_hat, gain, alarm, kind, loss, loss_std };
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the outputs.
            Ok(c) => with_arm!(&c.online, o => unsafe { diagnosis(o, observer, &out) }),
            Err(e) => e,
        }
    })
}

/// # Safety
/// Every non-NULL output is valid for N writes.
unsafe fn sensor_diagnosis<R: RobotModel<N>, const N: usize>(o: &FaultTolerantController<R, N>, observer: usize, residual: *mut f64, alarm: *mut c_int, label: *mut c_int) -> c_int {
    let Some(slot) = o.observers().get(observer) else { return FTC_ERR_ARGUMENT };
    let m = o.sensor_monitor();
    for i in 0..N {
        // SAFETY: per the contract, and i < N.
        unsafe {
            put(residual, i, m.residual()[i]);
            put(alarm, i, c_int::from(m.alarm()[i]));
            put(label, i, AlarmKind::code(slot.diagnosis().kind[i]) as c_int);
        }
    }
    FTC_OK
}

/// The sensor-fault diagnosis at the last step, per joint (N elements each; any pointer may be
/// NULL): the consistency residual r = q_m(t) - q_m(t - W) - trapezoid integral of q'_m (rad),
/// its latched alarm (0/1), and the label of observer slot `observer`'s alarm on the joint
/// (0 none, 1 actuator, 2 sensor; a joint whose sensor alarmed is 2). Zeros before the first step.
///
/// # Safety
/// `h` is NULL or a live handle; every non-NULL output is valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_sensor_diagnosis(h: *const FtcController, observer: usize, residual: *mut f64, alarm: *mut c_int, label: *mut c_int) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the outputs.
            Ok(c) => with_arm!(&c.online, o => unsafe { sensor_diagnosis(o, observer, residual, alarm, label) }),
            Err(e) => e,
        }
    })
}

/// # Safety
/// Every non-NULL output is valid for N writes.
unsafe fn reconstruction<R: RobotModel<N>, const N: usize>(o: &FaultTolerantController<R, N>, channel: *mut c_int, since: *mut f64, safe_stop: *mut c_int) -> c_int {
    let joints = o.accommodation().map(|a| *a.joints());
    for i in 0..N {
        let j = joints.map(|j| j[i]).unwrap_or_default();
        // SAFETY: per the contract, and i < N.
        unsafe {
            put(channel, i, ReconstructedChannel::code(j.channel) as c_int);
            put(since, i, j.since.unwrap_or(f64::NAN));
            put(safe_stop, i, c_int::from(j.safe_stop));
        }
    }
    FTC_OK
}

/// The sensor-fault accommodation at the last step (`[online] sensor_accommodation =
/// "reconstruct"`), per joint (N elements each; any pointer may be NULL): the channels the
/// step used reconstructed instead of measured (0 none, 1 position, 2 velocity, 3 both), when
/// the joint's reconstruction began (s; NaN: never), and whether a reconstruction from the
/// model alone outlived `reconstruction_model_horizon`, so the block asks for a safe stop
/// (0/1). All zeros (and NaN) with the accommodation off or before the first step.
///
/// # Safety
/// `h` is NULL or a live handle; every non-NULL output is valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_reconstruction(h: *const FtcController, channel: *mut c_int, since: *mut f64, safe_stop: *mut c_int) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the outputs.
            Ok(c) => with_arm!(&c.online, o => unsafe { reconstruction(o, channel, since, safe_stop) }),
            Err(e) => e,
        }
    })
}

/// The time scaling of the block's reference at the last step (`[online] time_scaling =
/// "dynamic"`; any pointer may be NULL): the path time the reference stands at (s), its speed
/// ds/dt, whether the safe stop holds it (0/1; it holds until `ftc_controller_reset`) and
/// whether the torque at rest there fits the limits (0/1: where it does not, no law can hold
/// the arm). With the scaling off: NaN, 1, 0, 1.
///
/// # Safety
/// `h` is NULL or a live handle; every non-NULL output is valid for one write.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_time_scaling(h: *const FtcController, path_time: *mut f64, speed: *mut f64, stopping: *mut c_int, hold_fits: *mut c_int) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            Ok(c) => {
                let s = with_arm!(&c.online, o => o.time_scaling().copied());
                let (p, r, stop, hold) = s.map_or((f64::NAN, 1.0, false, true), |s| (s.path_time, s.speed, s.stopping, s.hold_fits));
                // SAFETY: per the contract, one element each.
                unsafe {
                    put(path_time, 0, p);
                    put(speed, 0, r);
                    put(stopping, 0, c_int::from(stop));
                    put(hold_fits, 0, c_int::from(hold));
                }
                FTC_OK
            }
            Err(e) => e,
        }
    })
}

/// # Safety
/// `residual` is NULL or valid for N writes.
/// Which per-joint vector of an observer's diagnosis a reader copies out.
#[derive(Clone, Copy)]
enum Vector {
    Residual,
    ResidualBound,
    LossStatistic,
}

unsafe fn observer_residual<R: RobotModel<N>, const N: usize>(o: &FaultTolerantController<R, N>, observer: usize, residual: *mut f64, which: Vector) -> c_int {
    let Some(slot) = o.observers().get(observer) else { return FTC_ERR_ARGUMENT };
    let d = slot.diagnosis();
    let v = match which {
        Vector::Residual => &d.residual,
        Vector::ResidualBound => &d.residual_bound,
        Vector::LossStatistic => &d.loss_statistic,
    };
    for i in 0..N {
        // SAFETY: per the contract, and i < N.
        unsafe { put(residual, i, v[i]) };
    }
    FTC_OK
}

/// Observer slot `observer`'s residual at the last step, per joint (N elements): Omega_hat
/// (rad/s^2) for the sliding-mode observers, the generalized-momentum residual r (N m, the
/// external joint torque it estimates) for `momentum`. Zeros before the first step.
///
/// # Safety
/// `h` is NULL or a live handle; `residual` is NULL or valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_residual(h: *const FtcController, observer: usize, residual: *mut f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the output.
            Ok(c) => with_arm!(&c.online, o => unsafe { observer_residual(o, observer, residual, Vector::Residual) }),
            Err(e) => e,
        }
    })
}

/// Observer slot `observer`'s bound of a healthy residual at the last step, per joint (N
/// elements), in the residual's unit: from the scenario's `[uncertainty]` (zeros without one);
/// with `detection.threshold_mode = "adaptive"` the detector's threshold is the configured one
/// plus this. Zeros before the first step.
///
/// # Safety
/// `h` is NULL or a live handle; `bound` is NULL or valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_residual_bound(h: *const FtcController, observer: usize, bound: *mut f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the output.
            Ok(c) => with_arm!(&c.online, o => unsafe { observer_residual(o, observer, bound, Vector::ResidualBound) }),
            Err(e) => e,
        }
    })
}

/// Observer slot `observer`'s loss statistic at the last step, per joint (N elements): the t
/// statistic of the loss fit `r = -beta z` over the identification's window, alarm or not (a
/// detection score for losses, thresholded like the residual). Zeros before the window has its
/// minimum weight.
///
/// # Safety
/// `h` is NULL or a live handle; `loss` is NULL or valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_loss_statistic(h: *const FtcController, observer: usize, loss: *mut f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            // SAFETY: forwarded caller contract on the output.
            Ok(c) => with_arm!(&c.online, o => unsafe { observer_residual(o, observer, loss, Vector::LossStatistic) }),
            Err(e) => e,
        }
    })
}
