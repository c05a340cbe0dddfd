//! One error type for the whole crate, so that a caller can tell a damaged build (the font) from
//! a bad request (the metric) and from a full disk (the path that failed), and so that no
//! function of the crate flattens its failure into a string before the caller decides how to
//! show it.

use std::path::PathBuf;

/// Why a figure was not written.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The bundled DejaVu Sans did not parse: the build is damaged.
    #[error("the bundled DejaVuSans font could not be parsed")]
    Font,
    /// plotters failed while drawing the figure at `path`; for a PNG this includes encoding and
    /// writing the file, which plotters does itself.
    #[error("drawing {path}: {message}")]
    Draw {
        /// The file being drawn.
        path: PathBuf,
        /// plotters' own message.
        message: String,
    },
    /// Writing an SVG file failed.
    #[error("writing {path}: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// What the file system said.
        source: std::io::Error,
    },
    /// A sweep figure was asked for a metric that is not a column of the table.
    #[error("unknown metric '{metric}'; columns: {}", .columns.join(", "))]
    UnknownMetric {
        /// The metric asked for.
        metric: String,
        /// The table's metric columns.
        columns: Vec<String>,
    },
}
