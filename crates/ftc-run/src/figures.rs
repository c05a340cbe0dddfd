//! The figures ftc-run's writers draw in passing, so that every front writes the same files in
//! the same order: ftc-run draws nothing itself (no plotting dependency); `ftc-figures`
//! implements this trait, [`NoFigures`] draws none.

use std::path::Path;

use crate::jobs::RunOutput;
use crate::sweep::{Layout, Row};

/// Why a figure could not be drawn: the drawer's own error, whatever its type.
pub type FigureFailure = Box<dyn std::error::Error + Send + Sync>;

/// Draws figures into a folder.
pub trait Figures: Sync {
    /// The figures of finished runs (`ftc paper`, `ftc run`).
    fn runs(&self, runs: &[RunOutput], dir: &Path) -> Result<(), FigureFailure>;
    /// The summary figure of a sweep: `metric` against its axes (`grid`: a grid sweep).
    fn sweep(&self, layout: &Layout, rows: &[Row], metric: &str, grid: bool, dir: &Path) -> Result<(), FigureFailure>;
    /// The figures of a campaign's report (`ftc evaluate`): ROC curves, detection against
    /// size, delays. None by default.
    fn evaluation(&self, _report: &crate::evaluate::Report, _dir: &Path) -> Result<(), FigureFailure> {
        Ok(())
    }
}

/// Draws no figures.
pub struct NoFigures;

impl Figures for NoFigures {
    fn runs(&self, _runs: &[RunOutput], _dir: &Path) -> Result<(), FigureFailure> {
        Ok(())
    }
    fn sweep(&self, _layout: &Layout, _rows: &[Row], _metric: &str, _grid: bool, _dir: &Path) -> Result<(), FigureFailure> {
        Ok(())
    }
}
