//! `FtcController`: the scenario's online block (reference, observers, detector,
//! identification, control law, torque limits) stepped by the caller once per sample.

use std::ffi::{c_char, c_int};

use ftc_core::online::FaultTolerantController;
use ftc_core::robot::{Arm, ArmFamily, ByArm, RobotModel};
use ftc_core::state::JointState;
use ftc_core::{map_arm, with_arm};
use nalgebra::SVector;
use crate::error::*;
use crate::handle::{build, free, get, get_mut, Handle};

/// The online blocks: `ByArm<OnlineBlocks>` holds a [`FaultTolerantController`] of one arm
/// type, so a handle holds one value and every call is one match (`with_arm!`).
pub(crate) struct OnlineBlocks;

impl ArmFamily for OnlineBlocks {
    type Of<R: Arm<N>, const N: usize> = FaultTolerantController<R, N>;
}

/// The online block of whichever arm type.
pub(crate) type Online = ByArm<OnlineBlocks>;

/// An online fault-tolerant controller built from a scenario (opaque to C).
pub struct FtcController {
    mark: u64,
    pub(crate) online: Online,
}

impl Handle for FtcController {
    const MARK: u64 = 0x4654_432d_4354_524c;
    fn mark(&mut self) -> &mut u64 {
        &mut self.mark
    }
    fn is_live(&self) -> bool {
        self.mark == Self::MARK
    }
}

/// Builds the controller of a scenario's `[run]` from its TOML text (NUL-terminated UTF-8).
/// Robot files named in the scenario are read relative to the current directory.
///
/// Returns NULL on any problem and writes the full message into `err` (every problem of the
/// text, each with its line and key, as `ftc run FILE` prints them), NUL-terminated and
/// truncated to `err_len` bytes; `err` may be NULL. On success `err` receives "".
/// Observers start from the first measured velocity.
///
/// # Safety
/// `scenario_toml` is NULL or NUL-terminated; `err` is NULL or valid for `err_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_new(scenario_toml: *const c_char, err: *mut c_char, err_len: usize) -> *mut FtcController {
    // SAFETY: forwarded caller contract.
    unsafe { build(scenario_toml, err, err_len, "controller", |run| FtcController { mark: FtcController::MARK, online: map_arm!(run, p => p.online) }) }
}

/// Frees a controller (NULL is ignored). The handle must not be used afterwards.
///
/// # Safety
/// `h` is NULL or a live handle from `ftc_controller_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_free(h: *mut FtcController) {
    // SAFETY: forwarded caller contract.
    unsafe { free(h) }
}

/// Joint count N (the length of every per-joint array); 0 for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_dof(h: *const FtcController) -> usize {
    // SAFETY: forwarded caller contract.
    guard(0, || unsafe { get(h) }.map_or(0, |c| with_arm!(&c.online, o => o.dof())))
}

/// Control period h of the scenario, s (the caller steps at t = k h); NaN for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_sample_period(h: *const FtcController) -> f64 {
    // SAFETY: forwarded caller contract.
    guard(f64::NAN, || unsafe { get(h) }.map_or(f64::NAN, |c| with_arm!(&c.online, o => o.sample_period())))
}

/// Back to the initial state: detector, identification and held torque cleared; observers
/// restart from the next measured velocity.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_reset(h: *mut FtcController) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get_mut(h) } {
            Ok(c) => {
                with_arm!(&mut c.online, o => o.reset());
                FTC_OK
            }
            Err(e) => e,
        }
    })
}

/// As `ftc_controller_reset`, with the observers started now from the velocities `qd0`
/// (N doubles; v(0) = q'(0)) instead of the next measurement.
///
/// # Safety
/// `h` is NULL or a live handle; `qd0` NULL or valid for N reads.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_reset_with(h: *mut FtcController, qd0: *const f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get_mut(h) } {
            Ok(_) if qd0.is_null() => FTC_ERR_NULL,
            Ok(c) => {
                // SAFETY: `qd0` is non-NULL, so valid for N reads per the contract.
                with_arm!(&mut c.online, o => o.reset_with(&unsafe { read(qd0) }));
                FTC_OK
            }
            Err(e) => e,
        }
    })
}

/// # Safety
/// `p` is valid for N reads.
unsafe fn read<const N: usize>(p: *const f64) -> SVector<f64, N> {
    // SAFETY: per the contract.
    SVector::from_fn(|i, _| unsafe { *p.add(i) })
}

/// # Safety
/// `p` is NULL or valid for N writes.
unsafe fn write<const N: usize>(p: *mut f64, v: &SVector<f64, N>) {
    if !p.is_null() {
        // SAFETY: per the contract.
        unsafe { std::ptr::copy_nonoverlapping(v.as_ptr(), p, N) };
    }
}

/// # Safety
/// `q`, `qd` are NULL or valid for N reads; `tau_out` is NULL or valid for N writes.
unsafe fn step<R: RobotModel<N>, const N: usize>(o: &mut FaultTolerantController<R, N>, t: f64, q: *const f64, qd: *const f64, tau_out: *mut f64) -> c_int {
    let missing = q.is_null() || qd.is_null();
    // Without a measurement the block is still asked, with a non-finite one, so that the
    // caller gets exactly the safe output the scenario configures.
    // SAFETY: both pointers are non-NULL here, so valid for N reads per the contract.
    let x = if missing { JointState { q: SVector::repeat(f64::NAN), qd: SVector::repeat(f64::NAN) } } else { unsafe { JointState { q: read(q), qd: read(qd) } } };
    let (code, tau) = match o.step(t, &x) {
        Ok(tau) => (FTC_OK, tau),
        Err(e) => (e.status.code(), e.tau),
    };
    // SAFETY: per the contract.
    unsafe { write(tau_out, &tau) };
    if missing {
        FTC_ERR_NULL
    } else {
        code
    }
}

/// One control period at sample time `t` (s) with measured positions `q` and velocities `qd`
/// (N doubles each); writes the torque to apply into `tau_out` (N doubles) whenever it is
/// non-NULL, never NaN: on statuses 1..=4, 9, 10 and later 5s the safe output of the
/// scenario's `online.bad_measurement`, on the step where an observer diverges that step's
/// valid torque. The controller measures the interval since its previous step: within 10 % of
/// the sample period it returns 0; FTC_SAMPLES_MISSED (6) and FTC_EARLY_SAMPLE (7) come with
/// the control law's valid torque; FTC_REPEATED_TIMESTAMP (8) returns the previous call's
/// torque and changes nothing; FTC_BACKWARD_TIMESTAMP (9) and FTC_CLOCK_JUMP (10, which also
/// resets the controller) the safe output. Returns 0, a step status 1..=10, or a negative ABI
/// error (`q` or `qd` NULL: FTC_ERR_NULL with the safe output). Does not allocate.
///
/// # Safety
/// `h` is NULL or a live handle; `q`, `qd` are NULL or valid for N reads, `tau_out` NULL or
/// valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_controller_step(h: *mut FtcController, t: f64, q: *const f64, qd: *const f64, tau_out: *mut f64) -> c_int {
    let code = guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get_mut(h) } {
            // SAFETY: forwarded caller contract on the arrays.
            Ok(c) => with_arm!(&mut c.online, o => unsafe { step(o, t, q, qd, tau_out) }),
            Err(e) => e,
        }
    });
    if code == FTC_ERR_PANIC && !tau_out.is_null() {
        // SAFETY: as above; zero torque rather than whatever the panic left.
        let n = unsafe { ftc_controller_dof(h) };
        // SAFETY: tau_out is valid for N writes.
        unsafe { std::ptr::write_bytes(tau_out, 0, n) };
    }
    code
}
