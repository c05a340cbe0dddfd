//! The summary figure of a sweep, so that a table of hundreds of cases can be read at a glance:
//! a metric against the first varied axis (a line through the points when the cases are a grid
//! over that one axis, points alone otherwise) or, for a grid over two or more axes, a heat map
//! over the first two, each cell the mean over the other axes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::sweep::{Layout, Row};

use crate::plot::{self, Drawing, PlotArea};
use crate::theme::{self, font, size};
use crate::FigureError;

/// Writes `DIR/sweep_<metric>.svg` and `.png`; the metric is a column name of the table.
pub fn render(layout: &Layout, rows: &[Row], metric: &str, grid: bool, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let metric_index = layout.metrics.iter().position(|c| c == metric).ok_or_else(|| FigureError::UnknownMetric { metric: metric.into(), columns: layout.metrics.clone() })?;
    theme::ensure_font()?;
    let figure = Summary { layout, rows, metric: metric_index, grid };
    Ok(plot::write(&figure, dir, &format!("sweep_{metric}"))?.into())
}

/// The figure: `metric` indexes `layout.metrics`; `grid` says the cases are a full grid.
struct Summary<'a> {
    layout: &'a Layout,
    rows: &'a [Row],
    metric: usize,
    grid: bool,
}

/// The extent of some values; a unit span around a single value, 0..1 for none.
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    if lo.is_finite() {
        if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) }
    } else {
        (0.0, 1.0)
    }
}

/// The distinct values, in order.
fn distinct(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

impl Drawing for Summary<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let (layout, metric) = (self.layout, self.metric);
        let name = &layout.metrics[metric];
        let pts: Vec<(Vec<f64>, f64)> = self.rows.iter().filter_map(|r| r.metrics[metric].filter(|v| v.is_finite()).map(|v| (r.values.clone(), v))).collect();
        let (x0, x1) = span(pts.iter().map(|p| p.0[0]));
        if layout.axes.len() >= 2 && self.grid {
            let (y0, y1) = span(pts.iter().map(|p| p.0[1]));
            let mut cells: BTreeMap<(u64, u64), (f64, usize)> = BTreeMap::new();
            for (v, m) in &pts {
                let c = cells.entry((v[0].to_bits(), v[1].to_bits())).or_insert((0.0, 0));
                c.0 += m;
                c.1 += 1;
            }
            let xs = distinct(pts.iter().map(|p| p.0[0]));
            let ys = distinct(pts.iter().map(|p| p.0[1]));
            // Half a cell's width: a quarter of the distance between its neighbours, half the spacing
            // at the edges.
            let half = |v: &[f64], i: usize| if v.len() > 1 { (v[(i + 1).min(v.len() - 1)] - v[i.saturating_sub(1)]) / if i == 0 || i + 1 == v.len() { 2.0 } else { 4.0 } } else { 0.5 };
            let (m0, m1) = span(cells.values().map(|(s, n)| s / *n as f64));
            let mut chart = ChartBuilder::on(root)
                .caption(format!("{name} (mean over other axes)"), font(size::CAPTION))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(x0 - half(&xs, 0)..x1 + half(&xs, xs.len().saturating_sub(1)), y0 - half(&ys, 0)..y1 + half(&ys, ys.len().saturating_sub(1)))?;
            theme::mesh(&mut chart.configure_mesh(), size::TEXT, size::TEXT).x_desc(layout.axes[0].as_str()).y_desc(layout.axes[1].as_str()).draw()?;
            let idx = |v: &[f64], x: f64| v.iter().position(|&a| a == x).unwrap_or(0);
            chart.draw_series(cells.iter().map(|((a, b), (s, n))| {
                let (x, y) = (f64::from_bits(*a), f64::from_bits(*b));
                let (hx, hy) = (half(&xs, idx(&xs, x)), half(&ys, idx(&ys, y)));
                let u = if m1 > m0 { (s / *n as f64 - m0) / (m1 - m0) } else { 0.5 };
                Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], theme::heat(u).filled())
            }))?;
            let note = format!("colour: {m0:.3e} (dark) .. {m1:.3e} (yellow)");
            root.draw(&Text::new(note, (20, root.dim_in_pixel().1 as i32 - 18), font(size::TEXT)))?;
            Ok(vec![chart.plotting_area().get_pixel_range()])
        } else {
            let (y0, y1) = span(pts.iter().map(|p| p.1));
            let pad = 0.05 * (y1 - y0);
            let mut chart = ChartBuilder::on(root)
                .caption(name.as_str(), font(size::CAPTION))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(80)
                .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
            theme::mesh(&mut chart.configure_mesh(), size::TEXT, size::TEXT).x_desc(layout.axes[0].as_str()).y_desc(name.as_str()).draw()?;
            let mut line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0[0], p.1)).collect();
            line.sort_by(|a, b| a.0.total_cmp(&b.0));
            if self.grid && layout.axes.len() == 1 {
                chart.draw_series(LineSeries::new(line.clone(), theme::BLUE.stroke_width(theme::LINE)))?;
            }
            chart.draw_series(line.iter().map(|&p| Circle::new(p, theme::POINT, theme::BLUE.filled())))?;
            Ok(vec![chart.plotting_area().get_pixel_range()])
        }
    }
}
