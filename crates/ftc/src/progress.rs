//! Progress bars on the terminal, for ftc-run's progress callbacks.

use ftc_run::Progress;
use indicatif::{ProgressBar, ProgressStyle};

/// An indicatif bar with the given template, made when the work starts.
pub struct Bar {
    bar: ProgressBar,
}

impl Bar {
    /// A bar drawn with `template` (indicatif's syntax).
    pub fn new(template: &str) -> Self {
        let bar = ProgressBar::new(0);
        bar.set_style(ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()));
        Self { bar }
    }
}

impl Progress for Bar {
    fn start(&self, total: usize, done: usize) {
        self.bar.set_length(total as u64);
        self.bar.set_position(done as u64);
    }

    fn advance(&self, n: usize) {
        self.bar.inc(n as u64);
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
