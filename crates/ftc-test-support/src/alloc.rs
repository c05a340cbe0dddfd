//! A global allocator that counts the allocations of the threads that ask it to, so a test
//! can show that a loop allocates nothing. Each no-allocation test binary installs it:
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: ftc_test_support::alloc::CountingAllocator = ftc_test_support::alloc::CountingAllocator;
//! ```
//!
//! Counting is per thread: the test harness allocates on its own threads, and tests of one
//! binary run in parallel.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting allocations and reallocations of counting threads.
pub struct CountingAllocator;

thread_local! {
    // `const` thread-locals: reading them never allocates, so the allocator cannot recurse.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        // SAFETY: forwarded caller contract.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: forwarded caller contract.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        // SAFETY: forwarded caller contract.
        unsafe { System.realloc(p, l, n) }
    }
}

/// This thread counts its allocations from now on.
pub fn start_counting() {
    COUNTING.with(|c| c.set(true));
}

/// This thread stops counting.
pub fn stop_counting() {
    COUNTING.with(|c| c.set(false));
}

/// Allocations this thread made while counting, so far.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// `f`'s result and the allocations it made on this thread (counting on during `f`, restored
/// after). Only meaningful in a binary that installs [`CountingAllocator`].
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let was = COUNTING.with(Cell::get);
    start_counting();
    let before = allocations();
    let r = f();
    let n = allocations() - before;
    COUNTING.with(|c| c.set(was));
    (r, n)
}
