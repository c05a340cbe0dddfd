//! Figures of `ftc settle`, SVG and PNG, text in the bundled DejaVu Sans (a fresh machine has
//! no system fonts, so the raster backend would otherwise draw no text at all).

use std::path::{Path, PathBuf};

use ftc_core::bounds::comparison::ComparisonSystem;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use ftc_run::settle::{CaseRow, ComparisonRow, Options, MIN_ERROR, SETTINGS};

const FONT: &str = "sans-serif";
const COLORS: [RGBColor; 6] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(148, 103, 189), RGBColor(255, 127, 14), RGBColor(90, 90, 90)];

fn ensure_font() -> Result<(), String> {
    let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
    plotters::style::register_font(FONT, FontStyle::Normal, bytes).map_err(|_| "the bundled DejaVuSans font could not be parsed".to_string())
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

type Draw<'a> = &'a dyn Fn(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>;
type DrawPng<'a> = &'a dyn Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>;

/// Draws one figure to NAME.svg and NAME.png with the same code.
fn both(dir: &Path, name: &str, size: (u32, u32), draw_svg: Draw, draw_png: DrawPng) -> Result<Vec<PathBuf>, String> {
    let svg = dir.join(format!("{name}.svg"));
    let png = dir.join(format!("{name}.png"));
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw_svg(&root)?;
        root.present().map_err(|e| format!("drawing {}: {e}", svg.display()))?;
    }
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw_png(&root)?;
        root.present().map_err(|e| format!("drawing {}: {e}", png.display()))?;
    }
    Ok(vec![svg, png])
}

pub fn render(dir: &Path, systems: &[ComparisonSystem], rows: &[ComparisonRow], cases: &[CaseRow], t_max: f64, opt: &Options) -> Result<Vec<PathBuf>, String> {
    ensure_font()?;
    let mut out = both(dir, "settle_comparison", (1500, 640), &|r| comparison(r, systems, rows), &|r| comparison(r, systems, rows))?;
    out.extend(both(dir, "settle_closed_loop", (1500, 560), &|r| closed_loop(r, cases, t_max, opt), &|r| closed_loop(r, cases, t_max, opt))?);
    Ok(out)
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn series<'a>(rows: &'a [ComparisonRow], name: &'a str) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
    rows.iter().filter(move |r| r.system == name).filter_map(|r| r.measured.map(|t| (r.z0, t)))
}

fn comparison<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, systems: &[ComparisonSystem], rows: &[ComparisonRow]) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let body = root.titled("Settling time of the comparison systems vs initial error (|z| < 1e-9 for good)", (FONT, 22)).map_err(err)?;
    let (left, right) = body.split_horizontally(760);
    let fixed: Vec<&ComparisonSystem> = systems.iter().filter(|s| s.bound.is_some()).collect();
    let y_top = fixed.iter().filter_map(|s| s.bound).fold(0.0, f64::max) * 1.12;
    let mut c = ChartBuilder::on(&left)
        .caption("fixed-time systems: measured (points), bound (dashed), exact worst case (dotted)", (FONT, 15))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((1e-3..1e8).log_scale(), 0.0..y_top)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("initial error z0")
        .y_desc("settling time [s]")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .x_label_formatter(&|v| log_label(*v))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()
        .map_err(err)?;
    for (i, s) in fixed.iter().enumerate() {
        let col = COLORS[i];
        let b = s.bound.unwrap_or(f64::NAN);
        c.draw_series(LineSeries::new(series(rows, s.name), col.stroke_width(2)))
            .map_err(err)?
            .label(format!("{} (bound {b:.3} s)", s.description))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], col.stroke_width(2)));
        c.draw_series(series(rows, s.name).map(|p| Circle::new(p, 3, col.filled()))).map_err(err)?;
        c.draw_series(DashedLineSeries::new([(1e-3, b), (1e8, b)], 8, 5, col.stroke_width(1))).map_err(err)?;
        if let Some(x) = s.exact_worst_case {
            c.draw_series(DashedLineSeries::new([(1e-3, x), (1e8, x)], 2, 4, col.stroke_width(1))).map_err(err)?;
        }
    }
    c.configure_series_labels().position(SeriesLabelPosition::UpperLeft).label_font((FONT, 12)).background_style(WHITE.mix(0.9)).border_style(RGBColor(180, 180, 180)).draw().map_err(err)?;

    let mut c = ChartBuilder::on(&right)
        .caption("fixed time vs finite time vs asymptotic", (FONT, 15))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d((1e-3..1e8).log_scale(), (1e-3..1e3).log_scale())
        .map_err(err)?;
    c.configure_mesh()
        .x_desc("initial error z0")
        .y_desc("settling time [s]")
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 15))
        .x_label_formatter(&|v| log_label(*v))
        .y_label_formatter(&|v| log_label(*v))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()
        .map_err(err)?;
    for (i, name) in ["sliding", "finite_time", "asymptotic"].iter().enumerate() {
        let Some(s) = systems.iter().find(|s| s.name == *name) else { continue };
        let col = [COLORS[0], COLORS[4], COLORS[5]][i];
        c.draw_series(LineSeries::new(series(rows, name), col.stroke_width(2)))
            .map_err(err)?
            .label(s.description.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], col.stroke_width(2)));
        c.draw_series(series(rows, name).map(|p| Circle::new(p, 3, col.filled()))).map_err(err)?;
    }
    c.configure_series_labels().position(SeriesLabelPosition::UpperLeft).label_font((FONT, 13)).background_style(WHITE.mix(0.9)).border_style(RGBColor(180, 180, 180)).draw().map_err(err)?;
    Ok(())
}

fn closed_loop<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, cases: &[CaseRow], t_max: f64, opt: &Options) -> Result<(), String> {
    let (eps, hi) = (opt.epsilon, opt.max_error);
    root.fill(&WHITE).map_err(err)?;
    let title = format!("PUMA 560 closed loop: time until every |e_i| < {eps} rad for good, at start-up and after each later fault");
    let body = root.titled(&title, (FONT, 20)).map_err(err)?;
    // Headroom above the data for the legend; runs that never settle are drawn as crosses on a
    // line just above the data.
    let data_top = cases.iter().flat_map(|c| c.settle_all.iter().flatten()).fold(t_max, |m, &v| m.max(v)) * 1.1;
    let top = data_top * 1.4;
    for (area, (setting, description)) in body.split_evenly((1, SETTINGS.len())).iter().zip(SETTINGS) {
        let mut c = ChartBuilder::on(area)
            .caption(description, (FONT, 14))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .build_cartesian_2d((MIN_ERROR..hi).log_scale(), 0.0..top)
            .map_err(err)?;
        c.configure_mesh()
            .x_desc("initial error max_i |e0_i| [rad]")
            .y_desc("settling time [s]")
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .x_label_formatter(&|v| log_label(*v))
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()
            .map_err(err)?;
        let line = format!("T_o + T_r + T_s = {t_max:.2} s (formula, not proven)");
        c.draw_series(DashedLineSeries::new([(MIN_ERROR, t_max), (hi, t_max)], 8, 5, COLORS[5].stroke_width(2)))
            .map_err(err)?
            .label(line)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], COLORS[5].stroke_width(2)));
        for (k, controller) in ["gfxtsmc", "nftsmc"].iter().enumerate() {
            let col = COLORS[k];
            let rows: Vec<&CaseRow> = cases.iter().filter(|r| r.setting == setting && r.controller == *controller).collect();
            let settled: Vec<(f64, f64)> = rows.iter().filter_map(|r| r.settle_all[0].map(|t| (r.magnitude, t))).collect();
            let missing: Vec<f64> = rows.iter().filter(|r| r.settle_all[0].is_none()).map(|r| r.magnitude).collect();
            let label = if *controller == "gfxtsmc" { "GFxTSMC + FxTSOSMO" } else { "NFTSMC" };
            c.draw_series(settled.iter().map(|&p| Circle::new(p, 4, col.filled())))
                .map_err(err)?
                .label(format!("{label}: {} settled", settled.len()))
                .legend(move |(x, y)| Circle::new((x + 11, y), 4, col.filled()));
            if !missing.is_empty() {
                let y = data_top * (1.0 - 0.03 * k as f64);
                c.draw_series(missing.iter().map(|&m| Cross::new((m, y), 5, col.stroke_width(2))))
                    .map_err(err)?
                    .label(format!("{label}: {} never settled / stopped", missing.len()))
                    .legend(move |(x, y)| Cross::new((x + 11, y), 5, col.stroke_width(2)));
            }
        }
        // After each later fault the convergence starts again: time since the onset.
        let windows = cases.iter().find(|r| r.setting == setting).map_or(0, |r| r.windows.len());
        for w in 1..windows {
            let pts: Vec<(f64, f64)> = cases.iter().filter(|r| r.setting == setting && r.controller == "gfxtsmc").filter_map(|r| r.settle_all[w].map(|t| (r.magnitude, t))).collect();
            let onset = cases.iter().find(|r| r.setting == setting).map_or(0.0, |r| r.windows[w][0]);
            let nft = cases.iter().filter(|r| r.setting == setting && r.controller == "nftsmc" && r.settle_all[w].is_some()).count();
            let col = COLORS[2 + w];
            c.draw_series(pts.iter().map(|&p| TriangleMarker::new(p, 5, col.filled())))
                .map_err(err)?
                .label(format!("GFxTSMC: recovery after the {onset} s fault, {} runs (NFTSMC: {nft})", pts.len()))
                .legend(move |(x, y)| TriangleMarker::new((x + 11, y), 5, col.filled()));
        }
        c.configure_series_labels().position(SeriesLabelPosition::UpperLeft).label_font((FONT, 12)).background_style(WHITE.mix(0.9)).border_style(RGBColor(180, 180, 180)).draw().map_err(err)?;
    }
    Ok(())
}
