//! Progress of long work (sweep cases, study runs), reported to the caller instead of printed:
//! the CLI draws a bar from it, the Python package ignores it.

/// Receives progress; called from worker threads, so it must be `Sync`. Never inside a
/// simulation's sample loop: at most once per finished run or group of runs.
pub trait Progress: Sync {
    /// The work has `total` items, `done` of them already finished (a resumed sweep).
    fn start(&self, total: usize, done: usize);
    /// `n` more items finished.
    fn advance(&self, n: usize);
    /// All done.
    fn finish(&self) {}
}

/// Reports nothing.
pub struct NoProgress;

impl Progress for NoProgress {
    fn start(&self, _total: usize, _done: usize) {}
    fn advance(&self, _n: usize) {}
}
