//! The figures of `ftc settle`: how long the comparison systems of the paper's bounds and the
//! closed loop take to settle, against the initial error, next to the bounds.
//!
//! Both put the initial error on a log axis, because the bounds' point is that the settling time
//! stops growing with it; each puts several charts side by side, so their text is set a size
//! smaller than the one-chart figures'.

use std::path::{Path, PathBuf};

use ftc_core::bounds::comparison::ComparisonSystem;
use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::settle::{CaseRow, ComparisonRow, Options, MIN_ERROR, SETTINGS};

use crate::plot::{self, Drawing, PlotArea};
use crate::theme::{self, font, size, swatch, swatch_centre, SERIES};
use crate::FigureError;

/// Writes `settle_comparison` and `settle_closed_loop` into `dir`, as SVG and PNG, and returns
/// the paths, SVG before PNG. `t_max` is T_o + T_r + T_s evaluated as formulas, s.
pub fn render(dir: &Path, systems: &[ComparisonSystem], rows: &[ComparisonRow], cases: &[CaseRow], t_max: f64, opt: &Options) -> Result<Vec<PathBuf>, FigureError> {
    theme::ensure_font()?;
    let mut out = Vec::from(plot::write(&Comparison { systems, rows }, dir, "settle_comparison")?);
    out.extend(plot::write(&ClosedLoop { cases, t_max, opt }, dir, "settle_closed_loop")?);
    Ok(out)
}

/// `1e-3`, `1e0`, ... on decades; plotters puts log ticks on decades and their multiples.
fn log_label(v: f64) -> String {
    let d = v.log10();
    if (d - d.round()).abs() < 1e-6 {
        format!("1e{}", d.round() as i32)
    } else {
        String::new()
    }
}

/// The initial errors on the x axis of the comparison charts.
const Z0: std::ops::Range<f64> = 1e-3..1e8;

/// Settling time of each comparison system against its initial value: on the left the
/// fixed-time systems with their bounds, on the right fixed time against finite time and
/// asymptotic convergence.
struct Comparison<'a> {
    systems: &'a [ComparisonSystem],
    rows: &'a [ComparisonRow],
}

impl Comparison<'_> {
    fn measured<'a>(&'a self, name: &'a str) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
        self.rows.iter().filter(move |r| r.system == name).filter_map(|r| r.measured.map(|t| (r.z0, t)))
    }
}

impl Drawing for Comparison<'_> {
    fn size(&self) -> (u32, u32) {
        (1500, 640)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let title = "Settling time of the comparison systems vs initial error (|z| < 1e-9 for good)";
        let body = root.titled(title, font(size::CAPTION))?;
        let (left, right) = body.split_horizontally(760);
        let fixed: Vec<&ComparisonSystem> = self.systems.iter().filter(|s| s.bound.is_some()).collect();
        let y_top = fixed.iter().filter_map(|s| s.bound).fold(0.0, f64::max) * 1.12;
        let caption = "fixed-time systems: measured (points), bound (dashed), exact worst case (dotted)";
        let mut c = ChartBuilder::on(&left)
            .caption(caption, font(size::SUBCAPTION))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(Z0.log_scale(), 0.0..y_top)?;
        theme::mesh(&mut c.configure_mesh(), size::TEXT, size::SUBCAPTION)
            .x_desc("initial error z0")
            .y_desc("settling time [s]")
            .x_label_formatter(&|v| log_label(*v))
            .draw()?;
        for (s, col) in fixed.iter().zip(SERIES) {
            let b = s.bound.unwrap_or(f64::NAN);
            c.draw_series(LineSeries::new(self.measured(s.name), col.stroke_width(theme::LINE)))?
                .label(format!("{} (bound {b:.3} s)", s.description))
                .legend(swatch(col.stroke_width(theme::LINE)));
            c.draw_series(self.measured(s.name).map(|p| Circle::new(p, theme::POINT, col.filled())))?;
            let (dash, gap) = theme::DASHED;
            c.draw_series(DashedLineSeries::new([(Z0.start, b), (Z0.end, b)], dash, gap, col.stroke_width(theme::THIN)))?;
            if let Some(x) = s.exact_worst_case {
                let (dot, gap) = theme::DOTTED;
                c.draw_series(DashedLineSeries::new([(Z0.start, x), (Z0.end, x)], dot, gap, col.stroke_width(theme::THIN)))?;
            }
        }
        theme::legend(&mut c, SeriesLabelPosition::UpperLeft, size::LEGEND_DENSE)?;
        let left_area = c.plotting_area().get_pixel_range();

        let mut c = ChartBuilder::on(&right)
            .caption("fixed time vs finite time vs asymptotic", font(size::SUBCAPTION))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(Z0.log_scale(), (1e-3..1e3).log_scale())?;
        theme::mesh(&mut c.configure_mesh(), size::TEXT, size::SUBCAPTION)
            .x_desc("initial error z0")
            .y_desc("settling time [s]")
            .x_label_formatter(&|v| log_label(*v))
            .y_label_formatter(&|v| log_label(*v))
            .draw()?;
        // The sliding phase in the colour it has on the left.
        for (name, col) in ["sliding", "finite_time", "asymptotic"].into_iter().zip([SERIES[0], SERIES[4], SERIES[5]]) {
            let Some(s) = self.systems.iter().find(|s| s.name == name) else { continue };
            c.draw_series(LineSeries::new(self.measured(name), col.stroke_width(theme::LINE)))?
                .label(s.description.clone())
                .legend(swatch(col.stroke_width(theme::LINE)));
            c.draw_series(self.measured(name).map(|p| Circle::new(p, theme::POINT, col.filled())))?;
        }
        theme::legend(&mut c, SeriesLabelPosition::UpperLeft, size::TEXT_DENSE)?;
        Ok(vec![left_area, c.plotting_area().get_pixel_range()])
    }
}

/// The closed loop's settling time against the initial joint error, one chart per setting of
/// [`SETTINGS`], under the formula T_o + T_r + T_s.
struct ClosedLoop<'a> {
    cases: &'a [CaseRow],
    t_max: f64,
    opt: &'a Options,
}

impl Drawing for ClosedLoop<'_> {
    fn size(&self) -> (u32, u32) {
        (1500, 560)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let (cases, t_max) = (self.cases, self.t_max);
        let (eps, hi) = (self.opt.epsilon, self.opt.max_error);
        let title = format!("PUMA 560 closed loop: time until every |e_i| < {eps} rad for good, at start-up and after each later fault");
        let body = root.titled(&title, font(size::TITLE_LONG))?;
        // Headroom above the data for the legend; runs that never settle are drawn as crosses on a
        // line just above the data.
        let data_top = cases.iter().flat_map(|c| c.settle_all.iter().flatten()).fold(t_max, |m, &v| m.max(v)) * 1.1;
        let top = data_top * 1.4;
        let mut areas = Vec::with_capacity(SETTINGS.len());
        for (area, (setting, description)) in body.split_evenly((1, SETTINGS.len())).iter().zip(SETTINGS) {
            let mut c = ChartBuilder::on(area)
                .caption(description, font(size::TEXT))
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(55)
                .build_cartesian_2d((MIN_ERROR..hi).log_scale(), 0.0..top)?;
            theme::mesh(&mut c.configure_mesh(), size::TEXT_DENSE, size::TEXT)
                .x_desc("initial error max_i |e0_i| [rad]")
                .y_desc("settling time [s]")
                .x_label_formatter(&|v| log_label(*v))
                .draw()?;
            let line = format!("T_o + T_r + T_s = {t_max:.2} s (formula, not proven)");
            let (dash, gap) = theme::DASHED;
            let formula = SERIES[5].stroke_width(theme::LINE);
            c.draw_series(DashedLineSeries::new([(MIN_ERROR, t_max), (hi, t_max)], dash, gap, formula))?.label(line).legend(swatch(formula));
            let of = |controller: &'static str| cases.iter().filter(move |r| r.setting == setting && r.controller == controller);
            for (k, (controller, col)) in ["gfxtsmc", "nftsmc"].into_iter().map(|c| (c, theme::controller_color(c))).enumerate() {
                let settled: Vec<(f64, f64)> = of(controller).filter_map(|r| r.settle_all[0].map(|t| (r.magnitude, t))).collect();
                let missing: Vec<f64> = of(controller).filter(|r| r.settle_all[0].is_none()).map(|r| r.magnitude).collect();
                let label = if controller == "gfxtsmc" { "GFxTSMC + FxTSOSMO" } else { "NFTSMC" };
                c.draw_series(settled.iter().map(|&p| Circle::new(p, theme::POINT_LARGE, col.filled())))?
                    .label(format!("{label}: {} settled", settled.len()))
                    .legend(move |p| Circle::new(swatch_centre(p), theme::POINT_LARGE, col.filled()));
                if !missing.is_empty() {
                    let y = data_top * (1.0 - 0.03 * k as f64);
                    let cross = col.stroke_width(theme::LINE);
                    c.draw_series(missing.iter().map(|&m| Cross::new((m, y), theme::GLYPH, cross)))?
                        .label(format!("{label}: {} never settled / stopped", missing.len()))
                        .legend(move |p| Cross::new(swatch_centre(p), theme::GLYPH, cross));
                }
            }
            // After each later fault the convergence starts again: time since the onset.
            let first = cases.iter().find(|r| r.setting == setting);
            for w in 1..first.map_or(0, |r| r.windows.len()) {
                let pts: Vec<(f64, f64)> = of("gfxtsmc").filter_map(|r| r.settle_all[w].map(|t| (r.magnitude, t))).collect();
                let onset = first.map_or(0.0, |r| r.windows[w][0]);
                let nft = of("nftsmc").filter(|r| r.settle_all[w].is_some()).count();
                let col = SERIES[(2 + w) % SERIES.len()];
                c.draw_series(pts.iter().map(|&p| TriangleMarker::new(p, theme::GLYPH, col.filled())))?
                    .label(format!("GFxTSMC: recovery after the {onset} s fault, {} runs (NFTSMC: {nft})", pts.len()))
                    .legend(move |p| TriangleMarker::new(swatch_centre(p), theme::GLYPH, col.filled()));
            }
            theme::legend(&mut c, SeriesLabelPosition::UpperLeft, size::LEGEND_DENSE)?;
            areas.push(c.plotting_area().get_pixel_range());
        }
        Ok(areas)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;
    use ftc_core::bounds::comparison::Law;

    fn system(name: &'static str, bound: Option<f64>) -> ComparisonSystem {
        let description = format!("{name} system");
        ComparisonSystem { name, description, law: Law::Asymptotic { k: 1.0 }, bound, exact_worst_case: bound.map(|b| 0.8 * b), t_end: 10.0 }
    }

    /// Three fixed-time systems that level off under their bounds, and the two that do not.
    fn comparison() -> (Vec<ComparisonSystem>, Vec<ComparisonRow>) {
        let systems = vec![system("sliding", Some(1.5)), system("observer", Some(0.4)), system("reaching", Some(1.0)), system("finite_time", None), system("asymptotic", None)];
        let mut rows = Vec::new();
        for (k, s) in systems.iter().enumerate() {
            for i in 0..23 {
                let z0 = 10f64.powf(-3.0 + 0.5 * i as f64);
                let measured = match s.bound {
                    Some(b) => b * (0.3 + 0.1 * k as f64) * z0 / (1.0 + z0),
                    None => 0.2 * z0.powf(0.25 / k as f64) + 0.01,
                };
                rows.push(ComparisonRow { system: s.name, z0, measured: Some(measured), reference: None, tail: None, bound: s.bound, ratio: None });
            }
        }
        (systems, rows)
    }

    /// Two controllers in each setting over a few initial errors; NFTSMC never settles in the
    /// last setting, and paper-fault has two later faults to recover from.
    fn cases() -> Vec<CaseRow> {
        let mut cases = Vec::new();
        for (setting, _) in SETTINGS {
            let windows = if setting == "paper-fault" { vec![[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]] } else { vec![[0.0, 10.0]] };
            for controller in ["gfxtsmc", "nftsmc"] {
                for i in 0..5 {
                    let magnitude = MIN_ERROR * 10f64.powi(i);
                    let t = 0.5 + 0.2 * i as f64 + if controller == "nftsmc" { 1.0 } else { 0.0 };
                    let settled = !(controller == "nftsmc" && setting == "faults-at-0");
                    let settle_all = windows.iter().map(|_| settled.then_some(t)).collect();
                    cases.push(CaseRow {
                        case: i as usize,
                        setting,
                        controller,
                        e0: [magnitude; 3],
                        magnitude,
                        completed: true,
                        stop: None,
                        windows: windows.clone(),
                        settle: windows.iter().map(|_| [Some(t); 3]).collect(),
                        settle_all,
                        max_abs_error: windows.iter().map(|_| [magnitude; 3]).collect(),
                    });
                }
            }
        }
        cases
    }

    fn options() -> Options {
        Options { cases: 5, seed: 1, epsilon: 1e-3, max_error: 1.0, tolerance: 1e-9 }
    }

    #[test]
    fn the_comparison_figure_shows_every_system() {
        let (systems, rows) = comparison();
        let drawn = check::draw(&Comparison { systems: &systems, rows: &rows }, "settle_comparison");
        // A line per system and a point per row.
        let shapes = systems.len() + rows.len();
        drawn.assert_drawn("settle_comparison", 2, 0.01, shapes, &["Settling time of the comparison systems", "sliding system (bound 1.500 s)", "asymptotic system", "1e0"]);
    }

    #[test]
    fn the_closed_loop_figure_shows_every_setting() {
        let (cases, opt) = (cases(), options());
        let drawn = check::draw(&ClosedLoop { cases: &cases, t_max: 2.9, opt: &opt }, "settle_closed_loop");
        let texts = ["PUMA 560 closed loop", "NFTSMC: 5 never settled / stopped", "recovery after the 20 s fault, 5 runs (NFTSMC: 5)", "T_o + T_r + T_s = 2.90 s"];
        // Settled runs as points: 10 + 10 + 5 and 2 x 5 recoveries; crosses are polylines.
        drawn.assert_drawn("settle_closed_loop", 3, 0.002, 35, &texts);
    }

    #[test]
    fn render_writes_both_figures() {
        let dir = check::temp_dir("settle");
        let ((systems, rows), cases) = (comparison(), cases());
        let written = render(&dir, &systems, &rows, &cases, 2.9, &options()).expect("render");
        let names: Vec<&str> = written.iter().filter_map(|p| p.file_name()?.to_str()).collect();
        assert_eq!(names, ["settle_comparison.svg", "settle_comparison.png", "settle_closed_loop.svg", "settle_closed_loop.png"]);
        assert!(written.iter().all(|p| p.exists()));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
