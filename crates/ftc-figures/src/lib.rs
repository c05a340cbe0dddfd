//! ftc-figures: every figure of ftc, as SVG and PNG (plotters, text in the bundled DejaVu Sans
//! so that a fresh machine without system fonts still draws text): the paper's Figs. 2-11,
//! a run's own figures, a sweep's summary, and the robustness and settling studies.

#[cfg(test)]
mod check;
mod decimate;
mod error;
pub mod paper;
mod plot;
pub mod robustness;
pub mod settle;
pub mod sweep;
mod theme;

pub use error::FigureError;

use std::path::Path;

use ftc_run::jobs::RunOutput;
use ftc_run::sweep::{Layout, Row};

/// The figures ftc-run's writers draw in passing, drawn with plotters.
pub struct Plotters;

impl ftc_run::Figures for Plotters {
    fn runs(&self, runs: &[RunOutput], dir: &Path) -> Result<(), String> {
        paper::runs(runs, dir).map(|_| ()).map_err(|e| e.to_string())
    }

    fn sweep(&self, layout: &Layout, rows: &[Row], metric: &str, grid: bool, dir: &Path) -> Result<(), String> {
        sweep::render(layout, rows, metric, grid, dir).map(|_| ()).map_err(|e| e.to_string())
    }
}
