//! `FtcPlant`: a scenario's true plant (its robot with the faults, friction and disturbance,
//! from its initial state x0) advanced one sample at a time exactly as `sim::advance` does,
//! so a C loop around `FtcController` reproduces an ftc run.

use std::ffi::{c_char, c_int};

use ftc_core::plant::FaultyPlant;
use ftc_core::robot::{Arm, ArmFamily, ByArm, RobotModel};
use ftc_core::run::BuiltRun;
use ftc_core::state::JointState;
use ftc_core::{map_arm, with_arm};
use nalgebra::SVector;
use crate::error::*;
use crate::handle::{build, free, get, get_mut, Handle};

/// The plant of one run type with its state and the scenario's timing.
pub(crate) struct PlantRun<R, const N: usize> {
    plant: FaultyPlant<R, N>,
    x: JointState<N>,
    /// Samples advanced so far; the time is k h (not a running sum, as in the simulator).
    k: usize,
    h: f64,
    substeps: usize,
    intervals: usize,
}

impl<R: RobotModel<N>, const N: usize> PlantRun<R, N> {
    fn new(p: BuiltRun<R, N>) -> Self {
        Self { plant: p.plant, x: p.x0, k: 0, h: p.timing.sample_period, substeps: p.timing.plant_substeps, intervals: p.timing.intervals() }
    }

    fn dof(&self) -> usize {
        N
    }

    fn time(&self) -> f64 {
        self.k as f64 * self.h
    }

    /// # Safety
    /// `q`, `qd` are NULL or valid for N writes.
    unsafe fn state(&self, q: *mut f64, qd: *mut f64) {
        for (p, v) in [(q, &self.x.q), (qd, &self.x.qd)] {
            if !p.is_null() {
                // SAFETY: per the contract.
                unsafe { std::ptr::copy_nonoverlapping(v.as_ptr(), p, N) };
            }
        }
    }

    /// # Safety
    /// `tau` is valid for N reads; `q`, `qd` are NULL or valid for N writes.
    unsafe fn step(&mut self, tau: *const f64, q: *mut f64, qd: *mut f64) -> c_int {
        // SAFETY: per the contract.
        let tau: SVector<f64, N> = SVector::from_fn(|i, _| unsafe { *tau.add(i) });
        if tau.iter().any(|v| !v.is_finite()) {
            return FTC_ERR_ARGUMENT;
        }
        let dt = self.h / self.substeps as f64;
        self.x = self.plant.integrate_sample(self.time(), &self.x, &tau, dt, self.substeps).0;
        self.k += 1;
        // SAFETY: per the contract.
        unsafe { self.state(q, qd) };
        FTC_OK
    }
}

/// The plants with their state: `ByArm<Plants>` holds a [`PlantRun`] of one arm type.
pub(crate) struct Plants;

impl ArmFamily for Plants {
    type Of<R: Arm<N>, const N: usize> = PlantRun<R, N>;
}

/// The plant of whichever arm type.
pub(crate) type Plant = ByArm<Plants>;

/// A scenario's true plant with its state (opaque to C).
pub struct FtcPlant {
    mark: u64,
    plant: Plant,
}

impl Handle for FtcPlant {
    const MARK: u64 = 0x4654_432d_504c_4e54;
    fn mark(&mut self) -> &mut u64 {
        &mut self.mark
    }
    fn is_live(&self) -> bool {
        self.mark == Self::MARK
    }
}

/// Builds the true plant of a scenario from its TOML text, at time 0 in the initial state
/// x0 (q_d(0) plus the scenario's offset, its initial velocity). Errors as
/// `ftc_controller_new`: NULL, with the full message in `err`.
///
/// # Safety
/// `scenario_toml` is NULL or NUL-terminated; `err` is NULL or valid for `err_len` bytes.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_new(scenario_toml: *const c_char, err: *mut c_char, err_len: usize) -> *mut FtcPlant {
    // SAFETY: forwarded caller contract.
    unsafe { build(scenario_toml, err, err_len, "plant", |run| FtcPlant { mark: FtcPlant::MARK, plant: map_arm!(run, p => PlantRun::new(p)) }) }
}

/// Frees a plant (NULL is ignored). The handle must not be used afterwards.
///
/// # Safety
/// `h` is NULL or a live handle from `ftc_plant_new`, freed at most once.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_free(h: *mut FtcPlant) {
    // SAFETY: forwarded caller contract.
    unsafe { free(h) }
}

/// Joint count N; 0 for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_dof(h: *const FtcPlant) -> usize {
    // SAFETY: forwarded caller contract.
    guard(0, || unsafe { get(h) }.map_or(0, |p| with_arm!(&p.plant, r => r.dof())))
}

/// Current time k h, s; NaN for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_time(h: *const FtcPlant) -> f64 {
    // SAFETY: forwarded caller contract.
    guard(f64::NAN, || unsafe { get(h) }.map_or(f64::NAN, |p| with_arm!(&p.plant, r => r.time())))
}

/// Sample intervals of the scenario's duration: a run samples at t = k h for k = 0..=this.
/// 0 for an invalid handle.
///
/// # Safety
/// `h` is NULL or a live handle.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_intervals(h: *const FtcPlant) -> usize {
    // SAFETY: forwarded caller contract.
    guard(0, || unsafe { get(h) }.map_or(0, |p| with_arm!(&p.plant, r => r.intervals)))
}

/// The true state: positions into `q_out`, velocities into `qd_out` (N doubles each; either
/// may be NULL). The scenario's `noise` is not added: measurement noise belongs to the
/// caller's sensors (a loop that wants it adds it before `ftc_controller_step`).
///
/// # Safety
/// `h` is NULL or a live handle; outputs NULL or valid for N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_state(h: *const FtcPlant, q_out: *mut f64, qd_out: *mut f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get(h) } {
            Ok(p) => {
                // SAFETY: forwarded caller contract on the outputs.
                with_arm!(&p.plant, r => unsafe { r.state(q_out, qd_out) });
                FTC_OK
            }
            Err(e) => e,
        }
    })
}

/// Advances one sample h with `tau` (N doubles, N m) held: the scenario's RK4 sub-steps,
/// the same integration as the simulator. Writes the new state like `ftc_plant_state`.
/// A non-finite torque is refused (FTC_ERR_ARGUMENT, state unchanged).
///
/// # Safety
/// `h` is NULL or a live handle; `tau` NULL or valid for N reads; outputs NULL or valid for
/// N writes.
#[no_mangle]
pub unsafe extern "C" fn ftc_plant_step(h: *mut FtcPlant, tau: *const f64, q_out: *mut f64, qd_out: *mut f64) -> c_int {
    guard(FTC_ERR_PANIC, || {
        // SAFETY: forwarded caller contract.
        match unsafe { get_mut(h) } {
            Ok(_) if tau.is_null() => FTC_ERR_NULL,
            // SAFETY: `tau` is non-NULL here; forwarded caller contract on the arrays.
            Ok(p) => with_arm!(&mut p.plant, r => unsafe { r.step(tau, q_out, qd_out) }),
            Err(e) => e,
        }
    })
}
