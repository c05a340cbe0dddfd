//! The figures of a detection campaign's report, per detector: ROC curves (one panel per
//! population, one curve per fault class), detection probability against fault size and the
//! delay against size (one panel per fault class, one curve per population).

use std::path::{Path, PathBuf};

use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::evaluate::{DetectorReport, Report};

use crate::plot::{self, Drawing, PlotArea};
use crate::theme::{self, font, size};
use crate::FigureError;

/// Writes, per detector, `roc_<label>`, `detection_vs_size_<label>` and
/// `delay_vs_size_<label>` (SVG and PNG) into `dir` (the label: the observer, with `_adaptive`
/// for an adaptive detector).
pub fn render(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    theme::ensure_font()?;
    let mut out = Vec::new();
    for d in &report.detectors {
        for chart in [roc(d), by_size(d, false), by_size(d, true)] {
            out.extend(plot::write(&chart, dir, &chart.name)?);
        }
    }
    Ok(out)
}

/// Charts side by side, each with its own curves (points joined in x order).
struct Charts {
    name: String,
    title: String,
    x_label: String,
    y_label: String,
    log_x: bool,
    /// Fixed y range (probabilities) or None (fit the data).
    y_range: Option<(f64, f64)>,
    /// (panel title, curves: (label, points)).
    panels: Vec<(String, Vec<(String, Vec<(f64, f64)>)>)>,
}

fn roc(d: &DetectorReport) -> Charts {
    let panels = d
        .populations
        .iter()
        .map(|p| {
            let mut curves: Vec<(String, Vec<(f64, f64)>)> = p.classes.iter().map(|c| (c.class.clone(), c.roc.points.iter().map(|q| (q.false_alarm, q.detection)).collect())).collect();
            curves.push((format!("all (AUC {:.3})", p.roc_all.auc), p.roc_all.points.iter().map(|q| (q.false_alarm, q.detection)).collect()));
            (p.condition.clone(), curves)
        })
        .collect();
    Charts { name: format!("roc_{}", d.label()), title: format!("ROC of {} over its threshold grid", d.label()), x_label: "P(false alarm per healthy run)".into(), y_label: "P(detection)".into(), log_x: false, y_range: Some((0.0, 1.0)), panels }
}

fn by_size(d: &DetectorReport, delay: bool) -> Charts {
    let classes = d.populations.first().map_or(0, |p| p.classes.len());
    let panels = (0..classes)
        .map(|c| {
            let first = &d.populations[0].classes[c];
            let curves = d
                .populations
                .iter()
                .map(|p| {
                    let pts = p.classes[c]
                        .by_size
                        .iter()
                        .filter(|b| b.runs > 0)
                        .filter_map(|b| {
                            let x = (b.low * b.high).sqrt();
                            if delay { b.delay.as_ref().map(|s| (x, s.median)) } else { Some((x, b.detection.estimate)) }
                        })
                        .collect();
                    (p.condition.clone(), pts)
                })
                .collect();
            (format!("{} ({})", first.class, first.unit), curves)
        })
        .collect();
    let (what, file, y_label, y_range) = if delay { ("median detection delay", "delay_vs_size", "delay, s", None) } else { ("detection probability", "detection_vs_size", "P(detection)", Some((0.0, 1.0))) };
    Charts { name: format!("{file}_{}", d.label()), title: format!("{} of {} against fault size, at the calibrated threshold", what, d.label()), x_label: "|size| (bin centre)".into(), y_label: y_label.into(), log_x: true, y_range, panels }
}

const PANEL_WIDTH: u32 = 420;
const HEIGHT: u32 = 460;

impl Drawing for Charts {
    fn size(&self) -> (u32, u32) {
        (PANEL_WIDTH * self.panels.len().max(1) as u32, HEIGHT)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let root = root.titled(&self.title, font(size::TITLE_LONG))?;
        let mut areas = Vec::new();
        for (area, (title, curves)) in root.split_evenly((1, self.panels.len().max(1))).iter().zip(&self.panels) {
            let pts = curves.iter().flat_map(|(_, p)| p.iter());
            let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
            for &(x, y) in pts.filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_x || *x > 0.0)) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
            if !x0.is_finite() {
                (x0, x1, y0, y1) = (if self.log_x { 1.0 } else { 0.0 }, if self.log_x { 10.0 } else { 1.0 }, 0.0, 1.0);
            }
            if !self.log_x {
                (x0, x1) = (0.0, 1.0);
            } else if x1 <= x0 {
                (x0, x1) = (x0 / 2.0, x1 * 2.0);
            }
            let (y0, y1) = self.y_range.unwrap_or(if y1 > y0 { (0.0, y1 * 1.05) } else { (0.0, y0.max(1e-3) * 2.0) });
            let mut builder = ChartBuilder::on(area);
            builder.caption(title, font(size::SUBCAPTION)).margin(12).x_label_area_size(40).y_label_area_size(55);
            let style = |i: usize| theme::SERIES[i % theme::SERIES.len()];
            macro_rules! curves {
                ($chart:ident) => {{
                    theme::mesh(&mut $chart.configure_mesh(), size::TEXT_DENSE, size::TEXT).x_desc(self.x_label.as_str()).y_desc(self.y_label.as_str()).draw()?;
                    for (i, (label, p)) in curves.iter().enumerate() {
                        let mut p: Vec<(f64, f64)> = p.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite() && (!self.log_x || *x > 0.0)).collect();
                        p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
                        let c = style(i);
                        $chart.draw_series(LineSeries::new(p.clone(), c.stroke_width(theme::LINE)))?.label(label.as_str()).legend(move |xy| theme::swatch(c.stroke_width(theme::LINE))(xy));
                        $chart.draw_series(p.iter().map(|&q| Circle::new(q, theme::POINT, c.filled())))?;
                    }
                    theme::legend(&mut $chart, SeriesLabelPosition::LowerRight, size::LEGEND_DENSE)?;
                    areas.push($chart.plotting_area().get_pixel_range());
                }};
            }
            if self.log_x {
                let mut chart = builder.build_cartesian_2d((x0..x1).log_scale(), y0..y1)?;
                curves!(chart);
            } else {
                let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1)?;
                curves!(chart);
            }
        }
        Ok(areas)
    }
}
