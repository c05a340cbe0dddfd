//! The one look of every figure: palette, font, text sizes, line widths, grid and legend.
//!
//! The paper's figures, a sweep's summary and the studies' figures end up side by side in the
//! book, so they should read as one set: the same colours, the same font, the same quiet grid and
//! the same legend box. Keeping all of it here means a plot file only says what it shows, never
//! how it looks, and a change of style is made once.
//!
//! The font is registered here, once per process: a fresh machine has no system fonts, so
//! without the bundled DejaVu Sans the raster backend would draw no text at all, and plotters
//! keeps registered fonts in one process-wide table, so there is nothing to gain from
//! registering it again for every figure.

use std::sync::OnceLock;

use plotters::chart::{ChartContext, MeshStyle, SeriesLabelPosition};
use plotters::coord::{ranged1d::Ranged, CoordTranslate};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::FigureError;

// ---------------------------------------------------------------- font

/// The family every text is set in; [`ensure_font`] maps it to the bundled DejaVu Sans.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

/// Registers the bundled DejaVu Sans as [`FONT_FAMILY`], once per process; every entry point
/// that draws calls it first.
pub(crate) fn ensure_font() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, bytes).is_ok()
    });
    ok.then_some(()).ok_or(FigureError::Font)
}

/// The theme's font at `size` pixels.
pub(crate) fn font(size: u32) -> (&'static str, u32) {
    (FONT_FAMILY, size)
}

/// Text sizes in pixels, by role. Figures with several charts abreast set their text a size or
/// two smaller so that tick labels and legends still fit their narrower charts.
pub(crate) mod size {
    /// The title above a figure's stacked panels.
    pub(crate) const TITLE: u32 = 24;
    /// The caption of a one-chart figure, or the title above two charts.
    pub(crate) const CAPTION: u32 = 22;
    /// A title as long as its figure is wide (above three charts).
    pub(crate) const TITLE_LONG: u32 = 20;
    /// Axis descriptions of the stacked panels.
    pub(crate) const AXIS: u32 = 16;
    /// The caption of one chart among two, and its axis descriptions.
    pub(crate) const SUBCAPTION: u32 = 15;
    /// Tick labels, legends and marker labels; captions of charts three abreast.
    pub(crate) const TEXT: u32 = 14;
    /// Tick labels of charts three abreast; a legend of few entries beside a denser one.
    pub(crate) const TEXT_DENSE: u32 = 13;
    /// Legends of many long entries.
    pub(crate) const LEGEND_DENSE: u32 = 12;
}

// ---------------------------------------------------------------- palette

/// The tab10 blue.
pub(crate) const BLUE: RGBColor = RGBColor(31, 119, 180);
/// The tab10 orange.
pub(crate) const ORANGE: RGBColor = RGBColor(255, 127, 14);
/// The tab10 green.
pub(crate) const GREEN: RGBColor = RGBColor(44, 160, 44);
/// The tab10 red.
pub(crate) const RED: RGBColor = RGBColor(214, 39, 40);
/// The tab10 purple.
pub(crate) const PURPLE: RGBColor = RGBColor(148, 103, 189);
/// A grey dark enough for thin marker lines and their labels.
pub(crate) const DARK_GREY: RGBColor = RGBColor(90, 90, 90);
/// Reference and true signals, drawn wide under the data they are compared with.
pub(crate) const REFERENCE_GREY: RGBColor = RGBColor(150, 150, 150);
/// The true value under a run's own estimates (a shade darker than [`REFERENCE_GREY`]).
pub(crate) const TRUE_GREY: RGBColor = RGBColor(128, 128, 128);
/// Grid lines: visible, but quieter than any data.
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);
/// The frame of a legend box.
pub(crate) const LEGEND_BORDER: RGBColor = RGBColor(180, 180, 180);

/// Colours for figures whose series are simply a list (systems, controllers of a study), in
/// the order they are handed out.
pub(crate) const SERIES: [RGBColor; 6] = [BLUE, RED, GREEN, PURPLE, ORANGE, DARK_GREY];

/// One colour per control law, in every figure family (the paper's figures set it: CTC red,
/// NFTSMC blue, GFxTSMC green); anything else orange.
pub(crate) fn controller_color(controller: &str) -> RGBColor {
    match controller {
        "ctc" => RED,
        "nftsmc" => BLUE,
        "gfxtsmc" => GREEN,
        _ => ORANGE,
    }
}

/// The colour map of heat maps: viridis, from dark (0) to yellow (1), legible in grey too.
pub(crate) fn heat(u: f64) -> RGBColor {
    ViridisRGB::get_color(u)
}

// ---------------------------------------------------------------- lines and markers

/// Data lines.
pub(crate) const LINE: u32 = 2;
/// Secondary lines: bounds, markers, lines under the main ones.
pub(crate) const THIN: u32 = 1;
/// Reference and true signals under the data.
pub(crate) const REFERENCE_LINE: u32 = 4;
/// Radius of a data point, pixels.
pub(crate) const POINT: u32 = 3;
/// Radius of a point that is the data itself (no line through it), pixels.
pub(crate) const POINT_LARGE: u32 = 4;
/// Size of crosses and triangles, pixels.
pub(crate) const GLYPH: u32 = 5;
/// Dash and gap of an event marker's line, pixels.
pub(crate) const MARKER_DASH: (i32, i32) = (6, 4);
/// Dash and gap of a bound drawn as a dashed line, pixels.
pub(crate) const DASHED: (i32, i32) = (8, 5);
/// Dash and gap of a second bound drawn dotted beside a dashed one, pixels.
pub(crate) const DOTTED: (i32, i32) = (2, 4);

// ---------------------------------------------------------------- shared figure sizes

/// Width of a figure of stacked panels, pixels.
pub(crate) const STACKED_WIDTH: u32 = 1200;
/// Height of one stacked panel, pixels.
pub(crate) const PANEL_HEIGHT: u32 = 300;
/// Least height of a figure of stacked panels, so that one or two panels are not squashed flat.
pub(crate) const STACKED_MIN_HEIGHT: u32 = 600;

// ---------------------------------------------------------------- grid and legend

/// The quiet grid: lines at the labelled ticks only, in [`GRID`], with tick labels at `label`
/// and axis descriptions at `axis` pixels.
pub(crate) fn mesh<'m, 'a, 'b, X, Y, DB>(
    mesh: &'m mut MeshStyle<'a, 'b, X, Y, DB>,
    label: u32,
    axis: u32,
) -> &'m mut MeshStyle<'a, 'b, X, Y, DB>
where
    X: Ranged,
    Y: Ranged,
    DB: DrawingBackend,
{
    mesh.label_style(font(label))
        .axis_desc_style(font(axis))
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID)
}

/// Draws the chart's legend in the theme's box: white, a little translucent, thin grey frame.
pub(crate) fn legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font(font(size))
        .background_style(WHITE.mix(0.85))
        .border_style(LEGEND_BORDER)
        .draw()
}

/// Length of a legend's line swatch, pixels.
pub(crate) const SWATCH: i32 = 24;

/// A legend entry's line swatch in `style`.
pub(crate) fn swatch(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + SWATCH, y)], style)
}

/// Where a legend entry's marker swatch goes: the middle of a line swatch.
pub(crate) fn swatch_centre((x, y): (i32, i32)) -> (i32, i32) {
    (x + SWATCH / 2, y)
}
