//! Every figure of ftc, drawn with plotters as SVG (for the page) and PNG (for a quick look):
//! the paper's Figs. 2-11, a run's own figures, a sweep's summary, and the robustness and
//! settling studies.
//!
//! The figures live in a crate of their own so that the computations (ftc-run) and anything
//! built on them without figures do not pull in plotters and a font: ftc-run draws through the
//! [`ftc_run::Figures`] trait, which [`Plotters`] implements here, and the studies' commands call
//! [`settle::render`], [`robustness::render`] and [`benchmark::render`] directly. Text is set in the bundled DejaVu
//! Sans, because a fresh machine has no system fonts and the raster backend would otherwise
//! draw no text at all.
//!
//! Inside, one file has one job: `theme` (how every figure looks), `decimate` (min/max buckets
//! of long series), `plot` (panels of lines and markers, and the one writer of SVG and PNG),
//! `paper` (which figure shows which columns of which runs), and `sweep`, `settle` and
//! `robustness` (their own charts, on the theme and the writer).
#![warn(missing_docs)]

#[cfg(test)]
mod check;
pub mod benchmark;
mod decimate;
mod error;
pub mod evaluation;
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
use ftc_run::FigureFailure;

/// The figures ftc-run's writers draw in passing, drawn with plotters.
pub struct Plotters;

impl ftc_run::Figures for Plotters {
    fn runs(&self, runs: &[RunOutput], dir: &Path) -> Result<(), FigureFailure> {
        Ok(paper::runs(runs, dir).map(|_| ())?)
    }

    fn sweep(&self, layout: &Layout, rows: &[Row], metric: &str, grid: bool, dir: &Path) -> Result<(), FigureFailure> {
        Ok(sweep::render(layout, rows, metric, grid, dir).map(|_| ())?)
    }

    fn evaluation(&self, report: &ftc_run::evaluate::Report, dir: &Path) -> Result<(), FigureFailure> {
        Ok(evaluation::render(report, dir).map(|_| ())?)
    }
}
