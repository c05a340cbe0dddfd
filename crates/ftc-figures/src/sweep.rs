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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;

    /// A grid over the given axes' values with the metric `tracking_rms_mean_w1` = sum of the
    /// values squared; one case did not reach the metric and one has a non-finite value.
    fn sweep(axes: &[(&str, Vec<f64>)]) -> (Layout, Vec<Row>) {
        let layout = Layout::new(axes.iter().map(|a| a.0.to_string()).collect(), 1, 1, Vec::new());
        let mut values: Vec<Vec<f64>> = vec![Vec::new()];
        for (_, vs) in axes {
            values = values.into_iter().flat_map(|v| vs.iter().map(move |&x| [v.clone(), vec![x]].concat())).collect();
        }
        let rows = values
            .into_iter()
            .enumerate()
            .map(|(index, values)| {
                let m = match index {
                    1 => None,
                    2 => Some(f64::NAN),
                    _ => Some(values.iter().map(|v| v * v).sum::<f64>()),
                };
                let mut metrics = vec![None; layout.metrics.len()];
                metrics[0] = m;
                Row { index, values, completed: Some(true), t_end: Some(1.0), metrics, error: None }
            })
            .collect();
        (layout, rows)
    }

    fn steps(n: usize) -> Vec<f64> {
        (0..n).map(|i| 0.1 * i as f64).collect()
    }

    const METRIC: &str = "tracking_rms_mean_w1";

    #[test]
    fn one_axis_is_a_line_through_the_points_of_a_grid_and_points_alone_otherwise() {
        let (layout, rows) = sweep(&[("faults[1].c", steps(30))]);
        for grid in [true, false] {
            let drawn = check::draw(&Summary { layout: &layout, rows: &rows, metric: 0, grid }, "sweep_line");
            // 28 points with a value, and with a grid the line through them.
            let min_ink = if grid { 0.004 } else { 0.001 };
            drawn.assert_drawn("sweep_line", 1, min_ink, 28, &[METRIC, "faults[1].c"]);
            assert_eq!(drawn.coloured_shapes(), 28 + usize::from(grid), "grid {grid}");
        }
    }

    #[test]
    fn two_axes_of_a_grid_are_a_heat_map() {
        let (layout, rows) = sweep(&[("a", steps(6)), ("b", steps(5)), ("c", vec![1.0, 2.0])]);
        let drawn = check::draw(&Summary { layout: &layout, rows: &rows, metric: 0, grid: true }, "sweep_heat");
        // A cell per (a, b) pair: all 30 have a case with a value (the mean over c).
        drawn.assert_drawn("sweep_heat", 1, 0.8, 30, &["tracking_rms_mean_w1 (mean over other axes)", "colour: "]);
    }

    #[test]
    fn an_unknown_metric_is_an_error_that_lists_the_columns() {
        let dir = check::temp_dir("sweep");
        let (layout, rows) = sweep(&[("a", steps(3))]);
        let e = render(&layout, &rows, "nope", true, &dir).expect_err("unknown metric");
        assert!(matches!(e, FigureError::UnknownMetric { .. }));
        assert!(e.to_string().starts_with("unknown metric 'nope'; columns: tracking_rms_mean_w1, tracking_rms_j1_w1, "), "{e}");
        let written = render(&layout, &rows, METRIC, true, &dir).expect("render");
        assert_eq!(written, [dir.join("sweep_tracking_rms_mean_w1.svg"), dir.join("sweep_tracking_rms_mean_w1.png")]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
