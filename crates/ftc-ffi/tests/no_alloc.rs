//! `ftc_controller_step` does not allocate: a counting global allocator sees no allocation
//! on the calling thread over thousands of steps (through the fault onsets) after
//! construction.

use std::ffi::CString;
use std::ptr::null_mut;

use ftc_ffi::*;
use ftc_test_support::alloc::{allocations, start_counting, stop_counting, CountingAllocator};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn stepping_the_controller_does_not_allocate() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper-fault.toml")).unwrap();
    let text = CString::new(text).unwrap();
    // Construction does allocate: proof that the counter sees this thread's allocations.
    start_counting();
    let c = unsafe { ftc_controller_new(text.as_ptr(), null_mut(), 0) };
    stop_counting();
    assert!(allocations() > 0, "the counting allocator saw nothing");
    let p = unsafe { ftc_plant_new(text.as_ptr(), null_mut(), 0) };
    assert!(!c.is_null() && !p.is_null());
    let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let h = unsafe { ftc_controller_sample_period(c) };
    let mut step_allocs = 0;
    start_counting();
    for k in 0..22_000 {
        unsafe { ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr()) };
        let before = allocations();
        let status = unsafe { ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()) };
        step_allocs += allocations() - before;
        assert_eq!(status, FTC_OK);
        unsafe { ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut()) };
    }
    // An error step (the safe output) does not allocate either.
    let before = allocations();
    let status = unsafe { ftc_controller_step(c, 22.0, [f64::NAN; 3].as_ptr(), qd.as_ptr(), tau.as_mut_ptr()) };
    step_allocs += allocations() - before;
    stop_counting();
    assert_eq!(status, FTC_NON_FINITE_MEASUREMENT);
    assert_eq!(step_allocs, 0, "ftc_controller_step allocated {step_allocs} times");
    unsafe {
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}
