//! The study's two figures: tracking against the torque limit, and per sensor fault kind.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::robustness::{Record, Study, CONTROLLERS, LIMIT_FRACTIONS, SENSOR_FAULTS};

use crate::theme::{ensure_font, FONT_FAMILY as FONT};

/// One colour per law of [`CONTROLLERS`], in its order.
const COLORS: [RGBColor; 3] = [RGBColor(31, 119, 180), RGBColor(214, 39, 40), RGBColor(44, 160, 44)];

/// What a figure plots per case.
#[derive(Clone, Copy)]
enum Metric {
    /// Mean over joints of window w's tracking RMS, rad (None if the run stopped before it ended).
    Tracking(usize),
    /// How long the run lasted, s.
    Duration,
}

impl Metric {
    fn of(self, r: &Record, windows: &[[f64; 2]]) -> Option<f64> {
        match self {
            Metric::Duration => Some(r.t_end),
            Metric::Tracking(w) => {
                if r.t_end < windows.get(w)?[1] - 1e-9 {
                    return None;
                }
                let v: Option<Vec<f64>> = r.tracking_rms.iter().map(|j| j.get(w).copied().flatten()).collect();
                v.map(|v| v.iter().sum::<f64>() / v.len() as f64).filter(|x| x.is_finite() && *x > 0.0)
            }
        }
    }

    fn label(self, windows: &[[f64; 2]]) -> String {
        match self {
            Metric::Duration => "time the run lasted (s)".into(),
            Metric::Tracking(w) => windows.get(w).map_or(String::new(), |[a, b]| format!("tracking RMS {a}-{b} s, mean over joints (rad)")),
        }
    }
}

/// A log axis around the points, a factor 2 of room each side.
fn y_span(points: &[(f64, f64)]) -> (f64, f64) {
    let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    if lo.is_finite() { (lo / 2.0, hi * 2.0) } else { (1e-6, 1.0) }
}

type Series = (String, RGBColor, bool, Vec<(f64, f64)>);

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, title: &str, y_desc: &str, labels: &[String], series: &[Series]) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.3.iter().copied()).collect();
    let (y0, y1) = y_span(&all);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(-0.5..labels.len() as f64 - 0.5, (y0..y1).log_scale())
        .map_err(e)?;
    let label = |x: &f64| {
        let i = x.round();
        if (x - i).abs() < 1e-9 && i >= 0.0 { labels.get(i as usize).cloned().unwrap_or_default() } else { String::new() }
    };
    chart
        .configure_mesh()
        .x_labels(labels.len() * 4 + 1)
        .x_label_formatter(&label)
        .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .draw()
        .map_err(e)?;
    for (name, color, filled, pts) in series {
        let style = if *filled { color.stroke_width(2) } else { color.mix(0.6).stroke_width(1) };
        chart.draw_series(LineSeries::new(pts.clone(), style)).map_err(e)?.label(name.as_str()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        let c = *color;
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 4, if *filled { c.filled() } else { c.stroke_width(2) }))).map_err(e)?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font((FONT, 14)).draw().map_err(e)?;
    root.present().map_err(e)
}

fn limits_series(s: &Study, m: Metric) -> (Vec<String>, Vec<Series>) {
    let mut labels = vec!["unlimited".to_string()];
    labels.extend(LIMIT_FRACTIONS.iter().map(|f| format!("{:.0} % of peak", 100.0 * f)));
    let mut series = Vec::new();
    for (c, color) in CONTROLLERS.into_iter().zip(COLORS) {
        for (torque, filled) in [("applied", true), ("commanded", false)] {
            let at = |r: &Record| match r.limit_fraction {
                None => Some(0.0),
                Some(f) => LIMIT_FRACTIONS.iter().position(|&x| x == f).map(|i| i as f64 + 1.0),
            };
            let pts = s
                .cases
                .iter()
                .filter(|r| r.group == "limits" && r.controller == c && (r.observer_torque == torque || r.limit_fraction.is_none()))
                .filter_map(|r| Some((at(r)?, m.of(r, &s.windows)?)))
                .collect();
            series.push((format!("{c}, observers fed {torque} torque"), color, filled, pts));
        }
    }
    (labels, series)
}

fn sensor_series(s: &Study, m: Metric) -> (Vec<String>, Vec<Series>) {
    let labels: Vec<String> = SENSOR_FAULTS.iter().map(|(k, _)| k.to_string()).collect();
    let mut series = Vec::new();
    for (c, color) in CONTROLLERS.into_iter().zip(COLORS) {
        for (actuator, filled) in [(false, false), (true, true)] {
            let pts = s
                .cases
                .iter()
                .filter(|r| r.group == "sensor" && r.controller == c && r.actuator_faults == actuator)
                .filter_map(|r| Some((labels.iter().position(|l| Some(l) == r.sensor_fault.as_ref())? as f64, m.of(r, &s.windows)?)))
                .collect();
            series.push((format!("{c}{}", if actuator { ", with the actuator faults" } else { ", sensor fault alone" }), color, filled, pts));
        }
    }
    (labels, series)
}

/// Writes into `dir`, as SVG and PNG: `robustness_limits` (tracking before any fault, so
/// saturation alone), `robustness_limits_duration` (how long each run lasted) and
/// `robustness_sensor` (tracking in the last window).
pub fn render(s: &Study, dir: &Path) -> Result<Vec<PathBuf>, String> {
    ensure_font().map_err(|e| e.to_string())?;
    let last = Metric::Tracking(s.windows.len().saturating_sub(1));
    let figs = [
        ("robustness_limits", "paper-fault under torque limits: before the faults", Metric::Tracking(0), limits_series(s, Metric::Tracking(0))),
        ("robustness_limits_duration", "paper-fault under torque limits: runs that diverge", Metric::Duration, limits_series(s, Metric::Duration)),
        ("robustness_sensor", "sensor faults on joint 2 at 15 s", last, sensor_series(s, last)),
    ];
    let mut written = Vec::new();
    for (name, title, metric, (labels, series)) in figs {
        let y = metric.label(&s.windows);
        let (svg, png) = (dir.join(format!("{name}.svg")), dir.join(format!("{name}.png")));
        draw(&SVGBackend::new(&svg, (1100, 700)).into_drawing_area(), title, &y, &labels, &series)?;
        draw(&BitMapBackend::new(&png, (1100, 700)).into_drawing_area(), title, &y, &labels, &series)?;
        written.extend([svg, png]);
    }
    Ok(written)
}
