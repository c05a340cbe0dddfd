//! The small plotting layer under every figure.
//!
//! Each figure is written twice, as SVG for the page and as PNG for a quick look, and the two
//! must never drift apart: so a figure is something that draws itself on any plotters backend
//! ([`Drawing`]), and [`write()`] alone turns it into both files. The paper's and a run's figures
//! are all of one kind (panels sharing a time axis, each with lines and dashed event markers),
//! so that kind is described as data ([`Figure`], [`Panel`], [`Line`], [`Marker`]) and drawn by
//! the code here; the catalogue in `paper.rs` then only says which columns of which runs each
//! figure shows. Sweeps and studies draw their own charts but go through the same writer.
//!
//! The raster backend needs two corrections the SVG viewer does not (see [`glyph_fix`] and the
//! note in `draw_panel`), which is why drawing is told whether it is rasterising.

use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::decimate::Segments;
use crate::theme::{self, font, size};
use crate::FigureError;

/// The pixel rectangle of one chart's plotting area (x range, y range), as plotters gives it.
pub(crate) type PlotArea = (Range<i32>, Range<i32>);

/// A figure that draws itself the same way on any plotters backend.
pub(crate) trait Drawing: Sync {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);

    /// Draws on a root already filled white; `raster` is true for the PNG. Returns where its
    /// charts' plotting areas are, so tests can look at what was drawn there.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        raster: bool,
    ) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>>;

    /// Whether SVG polylines get round joins: min/max chatter bands are full of needle-sharp
    /// corners whose miter joins spike out of them in SVG viewers.
    fn round_joins(&self) -> bool {
        false
    }
}

/// Writes `dir/NAME.svg` and `dir/NAME.png` (in parallel) and returns their paths, SVG first.
pub(crate) fn write(drawing: &impl Drawing, dir: &Path, name: &str) -> Result<[PathBuf; 2], FigureError> {
    let (svg, png) = (dir.join(format!("{name}.svg")), dir.join(format!("{name}.png")));
    let (a, b) = rayon::join(|| write_svg(drawing, &svg), || write_png(drawing, &png));
    a.and(b)?;
    Ok([svg, png])
}

fn write_svg(drawing: &impl Drawing, path: &Path) -> Result<(), FigureError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, drawing.size()).into_drawing_area();
        paint(drawing, &root, false).map_err(|message| FigureError::Draw { path: path.into(), message })?;
    }
    if drawing.round_joins() {
        svg = svg.replace("<polyline ", "<polyline stroke-linejoin=\"round\" ");
    }
    std::fs::write(path, svg).map_err(|source| FigureError::Io { path: path.into(), source })
}

fn write_png(drawing: &impl Drawing, path: &Path) -> Result<(), FigureError> {
    // plotters encodes and writes the file in `present`, so its I/O errors arrive as Draw errors.
    let root = BitMapBackend::new(path, drawing.size()).into_drawing_area();
    paint(drawing, &root, true).map(drop).map_err(|message| FigureError::Draw { path: path.into(), message })
}

/// White ground, the drawing, and `present` (which writes a PNG file).
pub(crate) fn paint<DB: DrawingBackend>(
    drawing: &impl Drawing,
    root: &DrawingArea<DB, Shift>,
    raster: bool,
) -> Result<Vec<PlotArea>, String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let areas = drawing.draw(root, raster).map_err(err)?;
    root.present().map_err(err)?;
    Ok(areas)
}

// ---------------------------------------------------------------- panels of lines and markers

/// One series of a panel.
pub(crate) struct Line {
    /// Legend text.
    pub(crate) label: String,
    pub(crate) color: RGBColor,
    /// Stroke width, pixels.
    pub(crate) width: u32,
    pub(crate) segments: Segments,
}

/// A dashed vertical line at an event (a fault's onset, the end of a diverged run), labelled.
pub(crate) struct Marker {
    /// Time of the event, s.
    pub(crate) t: f64,
    pub(crate) label: String,
    pub(crate) color: RGBColor,
}

/// One chart of a [`Figure`]; its y range fits its own lines.
pub(crate) struct Panel {
    pub(crate) y_label: String,
    /// Drawn in order, so the first lies underneath.
    pub(crate) lines: Vec<Line>,
    pub(crate) markers: Vec<Marker>,
}

/// Panels in a grid (row-major) under one title, sharing one x axis description and range.
pub(crate) struct Figure {
    /// File name without extension.
    pub(crate) name: String,
    pub(crate) title: String,
    pub(crate) size: (u32, u32),
    /// Rows and columns.
    pub(crate) grid: (usize, usize),
    pub(crate) x_label: String,
    pub(crate) x_range: (f64, f64),
    /// Upper-left legend, for figures whose action happens at the right end.
    pub(crate) legend_left: bool,
    pub(crate) panels: Vec<Panel>,
}

impl Figure {
    /// Panels stacked in one column over the theme's width, the theme's panel height each.
    pub(crate) fn stacked(name: String, title: String, x_label: String, x_range: (f64, f64), panels: Vec<Panel>) -> Self {
        let n = panels.len().max(1);
        let height = (theme::PANEL_HEIGHT * n as u32).max(theme::STACKED_MIN_HEIGHT);
        Figure { name, title, size: (theme::STACKED_WIDTH, height), grid: (n, 1), x_label, x_range, legend_left: false, panels }
    }
}

impl Drawing for Figure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        raster: bool,
    ) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let body = root.titled(&glyph_fix(&self.title, raster), font(size::TITLE))?;
        body.split_evenly(self.grid).iter().zip(&self.panels).map(|(area, panel)| draw_panel(area, self, panel, raster)).collect()
    }

    fn round_joins(&self) -> bool {
        true
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    panel: &Panel,
    raster: bool,
) -> Result<PlotArea, DrawingAreaErrorKind<DB::ErrorType>> {
    let ((x0, x1), (y0, y1)) = (fig.x_range, y_range(panel));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_right(16)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    theme::mesh(&mut chart.configure_mesh(), size::TEXT, size::AXIS)
        .x_desc(glyph_fix(&fig.x_label, raster))
        .y_desc(glyph_fix(&panel.y_label, raster))
        .x_labels(12)
        .y_labels(6)
        .x_label_formatter(&|v| tick_label(*v, x0, x1))
        .y_label_formatter(&|v| tick_label(*v, y0, y1))
        .draw()?;

    // The raster backend polygonises thick polylines with joins that explode at the needle-sharp
    // corners of min/max chatter bands (spikes across neighbouring panels), so there a thick line
    // is drawn as 1-px lines shifted by a pixel each; that is also cheaper than per-segment quads.
    let (w_px, h_px) = chart.plotting_area().dim_in_pixel();
    let px = ((x1 - x0) / f64::from(w_px.max(1)), (y1 - y0) / f64::from(h_px.max(1)));
    for l in &panel.lines {
        let (style, offsets) = if raster {
            (l.color.stroke_width(1), pixel_offsets(l.width))
        } else {
            (l.color.stroke_width(l.width), pixel_offsets(1))
        };
        for (k, seg) in l.segments.iter().enumerate() {
            for &(i, j) in offsets {
                let (dx, dy) = (f64::from(i) * px.0, f64::from(j) * px.1);
                let anno = chart.draw_series(LineSeries::new(seg.iter().map(|&(x, y)| (x + dx, y + dy)), style))?;
                if k == 0 && (i, j) == (0, 0) {
                    anno.label(glyph_fix(&l.label, raster)).legend(theme::swatch(l.color.stroke_width(l.width)));
                }
            }
        }
    }

    // Each label one line below the previous one, so markers close in time stay readable.
    for (row, m) in panel.markers.iter().filter(|m| m.t >= x0 && m.t <= x1).enumerate() {
        let (dash, gap) = theme::MARKER_DASH;
        chart.draw_series(DashedLineSeries::new([(m.t, y0), (m.t, y1)], dash, gap, m.color.stroke_width(theme::THIN)))?;
        // Labels near the right edge go left of their line so they are not cut off.
        let (dx, h) = if m.t - x0 > 0.8 * (x1 - x0) { (-4, HPos::Right) } else { (4, HPos::Left) };
        let style = font(size::TEXT).into_font().color(&m.color).pos(Pos::new(h, VPos::Top));
        let label = Text::new(glyph_fix(&m.label, raster), (dx, 4 + 18 * row as i32), style);
        chart.draw_series(std::iter::once(EmptyElement::at((m.t, y1)) + label))?;
    }

    if panel.lines.iter().any(|l| !l.segments.is_empty()) {
        let pos = if fig.legend_left { SeriesLabelPosition::UpperLeft } else { SeriesLabelPosition::UpperRight };
        theme::legend(&mut chart, pos, size::TEXT)?;
    }
    Ok(chart.plotting_area().get_pixel_range())
}

/// Data extent plus a margin; never empty, never non-finite.
fn y_range(panel: &Panel) -> (f64, f64) {
    let ys = panel.lines.iter().flat_map(|l| l.segments.iter().flatten()).map(|p| p.1);
    let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.08 * (hi - lo) } else { 0.1 * lo.abs().max(1e-3) };
    (lo - pad, hi + pad)
}

/// Precision suited to the axis span (plotters' finest tick step is a tenth of the span's
/// decade); scientific notation for huge or tiny magnitudes such as a diverging run's torques.
fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let (span, mag) = (hi - lo, lo.abs().max(hi.abs()));
    if v.abs() < span * 1e-9 {
        "0".into()
    } else if !(1e-3..1e5).contains(&mag) {
        format!("{v:.2e}")
    } else {
        let decimals = (1.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.decimals$}")
    }
}

/// plotters' ab_glyph rasteriser drops each glyph's left side bearing, so the negative bearing of
/// "J" makes it collide with the next character ("fault J2"); a hair space restores the gap.
/// SVG text is laid out by the viewer and stays untouched.
fn glyph_fix(text: &str, raster: bool) -> String {
    if raster {
        text.replace('J', "J\u{200A}")
    } else {
        text.to_string()
    }
}

/// Pixel shifts whose union approximates a line `width` pixels wide.
fn pixel_offsets(width: u32) -> &'static [(i32, i32)] {
    match width {
        0 | 1 => &[(0, 0)],
        2 => &[(0, 0), (1, 0), (0, 1)],
        _ => &[(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;

    fn sine(f: f64, gap: Option<Range<f64>>) -> Segments {
        let pts = (0..=400).map(|k| k as f64 * 0.025).map(|t| (t, (f * t).sin()));
        let mut segments = vec![Vec::new()];
        for (t, y) in pts {
            if gap.as_ref().is_some_and(|g| g.contains(&t)) {
                if !segments.last().is_some_and(Vec::is_empty) {
                    segments.push(Vec::new());
                }
            } else if let Some(s) = segments.last_mut() {
                s.push((t, y));
            }
        }
        segments.retain(|s| !s.is_empty());
        segments
    }

    fn panel(y_label: &str, lines: Vec<Line>) -> Panel {
        let markers = vec![Marker { t: 2.0, label: "fault J1".into(), color: theme::DARK_GREY }, Marker { t: 9.5, label: "stop".into(), color: theme::RED }];
        Panel { y_label: y_label.into(), lines, markers }
    }

    fn figure(panels: Vec<Panel>) -> Figure {
        Figure::stacked("synthetic".into(), "A synthetic figure".into(), "t [s]".into(), (0.0, 10.0), panels)
    }

    fn line(label: &str, color: RGBColor, width: u32, segments: Segments) -> Line {
        Line { label: label.into(), color, width, segments }
    }

    #[test]
    fn stacked_panels_of_lines_and_markers_are_drawn() {
        let fig = figure(vec![
            panel("a [rad]", vec![line("reference", theme::REFERENCE_GREY, 4, sine(1.0, None)), line("one", theme::BLUE, 2, sine(1.3, None))]),
            panel("b [N m]", vec![line("two", theme::GREEN, 2, sine(2.0, Some(4.0..5.0))), line("three", theme::RED, 1, sine(3.0, None))]),
        ]);
        assert_eq!((fig.size, fig.grid), ((theme::STACKED_WIDTH, theme::STACKED_MIN_HEIGHT), (2, 1)));
        let drawn = check::draw(&fig, "stacked");
        // Three coloured lines in the SVG, one of them in two pieces (the grey one is no data).
        drawn.assert_drawn("stacked", 2, 0.005, 4, &["A synthetic figure", "a [rad]", "b [N m]", "fault J1", "stop", "one", "three"]);
        assert!(drawn.svg.contains("<polyline stroke-linejoin=\"round\" "), "chatter bands need round joins in SVG");
        assert_eq!(legend_boxes(&drawn.svg), 2);
    }

    /// The frames of legend boxes in an SVG.
    fn legend_boxes(svg: &str) -> usize {
        let frame = format!("stroke=\"#{:02X}{:02X}{:02X}\"", theme::LEGEND_BORDER.0, theme::LEGEND_BORDER.1, theme::LEGEND_BORDER.2);
        svg.lines().filter(|l| l.starts_with("<rect") && l.contains(&frame)).count()
    }

    #[test]
    fn a_panel_without_data_gets_a_frame_and_no_legend() {
        let fig = figure(vec![panel("empty [-]", vec![line("nothing", theme::BLUE, 2, Vec::new())])]);
        let drawn = check::draw(&fig, "empty");
        assert_eq!(drawn.areas.len(), 1);
        assert!(drawn.ink(&drawn.areas[0]) < 0.002, "an empty panel has colour in it");
        assert!(!drawn.svg.contains("nothing"), "a legend entry for a line with no data");
        assert_eq!(legend_boxes(&drawn.svg), 0, "an empty legend box");
    }

    #[test]
    fn y_ranges_fit_the_data_with_a_margin_and_never_collapse() {
        let p = |ys: &[f64]| panel("", vec![line("", theme::BLUE, 1, vec![ys.iter().enumerate().map(|(i, &y)| (i as f64, y)).collect()])]);
        let (lo, hi) = y_range(&p(&[-1.0, 3.0]));
        assert!((lo + 1.32).abs() < 1e-12 && (hi - 3.32).abs() < 1e-12, "{lo} {hi}");
        assert_eq!(y_range(&p(&[2.0, 2.0])), (1.8, 2.2));
        assert_eq!(y_range(&p(&[])), (-1.0, 1.0));
    }

    #[test]
    fn tick_labels_follow_the_span() {
        assert_eq!(tick_label(0.2, 0.0, 1.0), "0.2");
        assert_eq!(tick_label(0.05, 0.0, 0.5), "0.05");
        assert_eq!(tick_label(12.0, 0.0, 40.0), "12");
        assert_eq!(tick_label(1e-13, -1.0, 1.0), "0");
        assert_eq!(tick_label(2.5e7, 0.0, 5e7), "2.50e7");
    }

    #[test]
    fn only_the_raster_gets_the_j_fix() {
        assert_eq!(glyph_fix("fault J2", true), "fault J\u{200A}2");
        assert_eq!(glyph_fix("fault J2", false), "fault J2");
    }
}
