//! `ftc_controller_step` does not allocate: a counting global allocator sees no allocation
//! on the calling thread over thousands of steps (through the fault onsets) after
//! construction.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr::null_mut;
use std::sync::atomic::{AtomicUsize, Ordering};

use ftc_ffi::*;

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the test's own thread counts: the test harness allocates on other threads.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_the_controller_does_not_allocate() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper-fault.toml")).unwrap();
    let text = CString::new(text).unwrap();
    // Construction does allocate: proof that the counter sees this thread's allocations.
    COUNTING.with(|f| f.set(true));
    let c = unsafe { ftc_controller_new(text.as_ptr(), null_mut(), 0) };
    COUNTING.with(|f| f.set(false));
    assert!(ALLOCS.load(Ordering::SeqCst) > 0, "the counting allocator saw nothing");
    let p = unsafe { ftc_plant_new(text.as_ptr(), null_mut(), 0) };
    assert!(!c.is_null() && !p.is_null());
    let (mut q, mut qd, mut tau) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    let h = unsafe { ftc_controller_sample_period(c) };
    let mut step_allocs = 0;
    COUNTING.with(|f| f.set(true));
    for k in 0..22_000 {
        unsafe { ftc_plant_state(p, q.as_mut_ptr(), qd.as_mut_ptr()) };
        let before = ALLOCS.load(Ordering::SeqCst);
        let status = unsafe { ftc_controller_step(c, k as f64 * h, q.as_ptr(), qd.as_ptr(), tau.as_mut_ptr()) };
        step_allocs += ALLOCS.load(Ordering::SeqCst) - before;
        assert_eq!(status, FTC_OK);
        unsafe { ftc_plant_step(p, tau.as_ptr(), null_mut(), null_mut()) };
    }
    // An error step (the safe output) does not allocate either.
    let before = ALLOCS.load(Ordering::SeqCst);
    let status = unsafe { ftc_controller_step(c, 22.0, [f64::NAN; 3].as_ptr(), qd.as_ptr(), tau.as_mut_ptr()) };
    step_allocs += ALLOCS.load(Ordering::SeqCst) - before;
    COUNTING.with(|f| f.set(false));
    assert_eq!(status, FTC_NON_FINITE_MEASUREMENT);
    assert_eq!(step_allocs, 0, "ftc_controller_step allocated {step_allocs} times");
    unsafe {
        ftc_controller_free(c);
        ftc_plant_free(p);
    }
}
