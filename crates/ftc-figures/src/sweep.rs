//! Summary figure of a sweep: a metric against one varied axis (line or scatter) or, for a
//! grid over two or more axes, a heat map over the first two (mean over the others).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::sweep::{Layout, Row};

use crate::theme::{ensure_font, FONT_FAMILY as FONT};

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, layout: &Layout, rows: &[Row], metric: usize, grid: bool) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let name = &layout.metrics[metric];
    let pts: Vec<(Vec<f64>, f64)> = rows.iter().filter_map(|r| r.metrics[metric].filter(|v| v.is_finite()).map(|v| (r.values.clone(), v))).collect();
    let span = |it: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
        if lo.is_finite() { if hi > lo { (lo, hi) } else { (lo - 0.5, hi + 0.5) } } else { (0.0, 1.0) }
    };
    let (x0, x1) = span(&mut pts.iter().map(|p| p.0[0]));
    if layout.axes.len() >= 2 && grid {
        let (y0, y1) = span(&mut pts.iter().map(|p| p.0[1]));
        let mut cells: BTreeMap<(u64, u64), (f64, usize)> = BTreeMap::new();
        for (v, m) in &pts {
            let c = cells.entry((v[0].to_bits(), v[1].to_bits())).or_insert((0.0, 0));
            c.0 += m;
            c.1 += 1;
        }
        let xs: Vec<f64> = { let mut v: Vec<f64> = pts.iter().map(|p| p.0[0]).collect(); v.sort_by(f64::total_cmp); v.dedup(); v };
        let ys: Vec<f64> = { let mut v: Vec<f64> = pts.iter().map(|p| p.0[1]).collect(); v.sort_by(f64::total_cmp); v.dedup(); v };
        let half = |v: &[f64], i: usize| if v.len() > 1 { (v[(i + 1).min(v.len() - 1)] - v[i.saturating_sub(1)]) / if i == 0 || i + 1 == v.len() { 2.0 } else { 4.0 } } else { 0.5 };
        let (m0, m1) = span(&mut cells.values().map(|(s, n)| s / *n as f64));
        let mut chart = ChartBuilder::on(root)
            .caption(format!("{name} (mean over other axes)"), (FONT, 22))
            .margin(15).x_label_area_size(45).y_label_area_size(70)
            .build_cartesian_2d(x0 - half(&xs, 0)..x1 + half(&xs, xs.len().saturating_sub(1)), y0 - half(&ys, 0)..y1 + half(&ys, ys.len().saturating_sub(1)))
            .map_err(e)?;
        chart.configure_mesh().x_desc(layout.axes[0].as_str()).y_desc(layout.axes[1].as_str()).label_style((FONT, 14)).draw().map_err(e)?;
        let idx = |v: &[f64], x: f64| v.iter().position(|&a| a == x).unwrap_or(0);
        chart
            .draw_series(cells.iter().map(|((a, b), (s, n))| {
                let (x, y) = (f64::from_bits(*a), f64::from_bits(*b));
                let (hx, hy) = (half(&xs, idx(&xs, x)), half(&ys, idx(&ys, y)));
                let u = if m1 > m0 { (s / *n as f64 - m0) / (m1 - m0) } else { 0.5 };
                Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], ViridisRGB::get_color(u).filled())
            }))
            .map_err(e)?;
        root.draw(&Text::new(format!("colour: {m0:.3e} (dark) .. {m1:.3e} (yellow)"), (20, root.dim_in_pixel().1 as i32 - 18), (FONT, 14))).map_err(e)?;
    } else {
        let (y0, y1) = span(&mut pts.iter().map(|p| p.1));
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(root)
            .caption(name.as_str(), (FONT, 22))
            .margin(15).x_label_area_size(45).y_label_area_size(80)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(e)?;
        chart.configure_mesh().x_desc(layout.axes[0].as_str()).y_desc(name.as_str()).label_style((FONT, 14)).draw().map_err(e)?;
        let mut line: Vec<(f64, f64)> = pts.iter().map(|p| (p.0[0], p.1)).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        if grid && layout.axes.len() == 1 {
            chart.draw_series(LineSeries::new(line.clone(), BLUE.stroke_width(2))).map_err(e)?;
        }
        chart.draw_series(line.iter().map(|&p| Circle::new(p, 3, BLUE.filled()))).map_err(e)?;
    }
    root.present().map_err(e)
}

/// Writes `DIR/sweep_<metric>.svg` and `.png`; the metric is a column name of the table.
pub fn render(layout: &Layout, rows: &[Row], metric: &str, grid: bool, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let m = layout.metrics.iter().position(|c| c == metric).ok_or_else(|| format!("unknown metric '{metric}'; columns: {}", layout.metrics.join(", ")))?;
    ensure_font().map_err(|e| e.to_string())?;
    let svg = dir.join(format!("sweep_{metric}.svg"));
    let png = dir.join(format!("sweep_{metric}.png"));
    draw(&SVGBackend::new(&svg, (1000, 700)).into_drawing_area(), layout, rows, m, grid)?;
    draw(&BitMapBackend::new(&png, (1000, 700)).into_drawing_area(), layout, rows, m, grid)?;
    Ok(vec![svg, png])
}
