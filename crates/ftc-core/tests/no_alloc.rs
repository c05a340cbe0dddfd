//! The sample loop does not allocate: a counting global allocator sees the same number of
//! allocations for a 0.5 s run as for a 5 s run (10x the samples).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use ftc_core::scenario::{RunSpec, Scenario};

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

fn allocations_for(id: &str, duration: f64) -> usize {
    let spec = RunSpec::paper_runs().into_iter().find(|r| r.id == id).unwrap();
    let mut s = Scenario::builtin(&spec.scenario).unwrap();
    s.timing.duration = duration;
    let mut p = s.build(&spec).unwrap();
    let before = ALLOCS.load(Ordering::SeqCst);
    let r = p.simulate();
    let n = ALLOCS.load(Ordering::SeqCst) - before;
    assert!(r.stop.is_none());
    n
}

#[test]
fn the_sample_loop_does_not_allocate() {
    COUNTING.with(|c| c.set(true));
    for id in ["fault-gfxtsmc", "lumped-gfxtsmc", "fault-nftsmc", "fault-ctc"] {
        let short = allocations_for(id, 0.5);
        let long = allocations_for(id, 5.0);
        assert_eq!(short, long, "{id}: {short} allocations for 500 samples, {long} for 5000");
        assert!(short > 0, "the counter must see the set-up allocations");
    }
}
