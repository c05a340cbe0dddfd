//! The robustness study's figures: tracking against the torque limit, how long the runs last
//! under it, and tracking per sensor fault kind. The cases are categories on the x axis and the
//! metric is on a log axis, since a tight limit or a bad sensor moves it by orders of magnitude.

use std::path::{Path, PathBuf};

use plotters::chart::SeriesLabelPosition;
use plotters::coord::Shift;
use plotters::prelude::*;

use ftc_run::robustness::{Record, Study, CONTROLLERS, LIMIT_FRACTIONS, SCALED_FRACTIONS, SENSOR_FAULTS};

use crate::plot::{self, Drawing, PlotArea};
use crate::theme::{self, font, size, swatch};
use crate::FigureError;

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
pub(crate) fn y_span(points: &[(f64, f64)]) -> (f64, f64) {
    let (lo, hi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.1), b.max(p.1)));
    if lo.is_finite() { (lo / 2.0, hi * 2.0) } else { (1e-6, 1.0) }
}

/// One series: legend text, colour, whether it is the main variant (filled points, a full
/// line) or the other one (rings, a thin pale line), and its points.
pub(crate) type Series = (String, RGBColor, bool, Vec<(f64, f64)>);

/// One figure: a metric per case over categories (torque limits, sensor fault kinds), a line
/// per controller and variant (points only without `lines`: categories with no order).
pub(crate) struct Chart<'a> {
    pub(crate) title: &'a str,
    pub(crate) y_desc: String,
    pub(crate) labels: Vec<String>,
    pub(crate) series: Vec<Series>,
    pub(crate) lines: bool,
}

impl Drawing for Chart<'_> {
    fn size(&self) -> (u32, u32) {
        (1100, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, _raster: bool) -> Result<Vec<PlotArea>, DrawingAreaErrorKind<DB::ErrorType>> {
        let labels = &self.labels;
        let all: Vec<(f64, f64)> = self.series.iter().flat_map(|s| s.3.iter().copied()).collect();
        let (y0, y1) = y_span(&all);
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, font(size::CAPTION))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..labels.len() as f64 - 0.5, (y0..y1).log_scale())?;
        let label = |x: &f64| {
            let i = x.round();
            if (x - i).abs() < 1e-9 && i >= 0.0 { labels.get(i as usize).cloned().unwrap_or_default() } else { String::new() }
        };
        theme::mesh(&mut chart.configure_mesh(), size::TEXT, size::TEXT)
            .x_labels(labels.len() * 4 + 1)
            .x_label_formatter(&label)
            .y_label_formatter(&|v: &f64| format!("{v:.0e}"))
            .y_desc(self.y_desc.as_str())
            .draw()?;
        for (name, color, main, pts) in &self.series {
            let style = if *main { color.stroke_width(theme::LINE) } else { color.mix(0.6).stroke_width(theme::THIN) };
            let drawn = chart.draw_series(LineSeries::new(if self.lines { pts.clone() } else { Vec::new() }, style))?;
            drawn.label(name.as_str()).legend(swatch(style));
            let point = if *main { color.filled() } else { color.stroke_width(theme::LINE) };
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, theme::POINT_LARGE, point)))?;
        }
        theme::legend(&mut chart, SeriesLabelPosition::UpperRight, size::TEXT)?;
        Ok(vec![chart.plotting_area().get_pixel_range()])
    }
}

fn limits_series(s: &Study, m: Metric) -> (Vec<String>, Vec<Series>) {
    let mut labels = vec!["unlimited".to_string()];
    labels.extend(LIMIT_FRACTIONS.iter().map(|f| format!("{:.0} % of peak", 100.0 * f)));
    let mut series = Vec::new();
    for (c, color) in CONTROLLERS.into_iter().map(|c| (c, theme::controller_color(c))) {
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
    for (c, color) in CONTROLLERS.into_iter().map(|c| (c, theme::controller_color(c))) {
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

/// The limits of the degradation cases, each law with its reference on the clock (rings, the
/// limits group's run, observers fed the applied torque) and time-scaled (filled).
fn degradation_series(s: &Study, m: Metric) -> (Vec<String>, Vec<Series>) {
    let labels: Vec<String> = SCALED_FRACTIONS.iter().map(|f| format!("{:.0} % of peak", 100.0 * f)).collect();
    let at = |r: &Record| r.limit_fraction.and_then(|f| SCALED_FRACTIONS.iter().position(|&x| x == f)).map(|i| i as f64);
    let mut series = Vec::new();
    for (c, color) in CONTROLLERS.into_iter().map(|c| (c, theme::controller_color(c))) {
        for scaled in [false, true] {
            let pts = s
                .cases
                .iter()
                .filter(|r| r.controller == c && if scaled { r.group == "degradation" } else { r.group == "limits" && r.observer_torque == "applied" })
                .filter_map(|r| Some((at(r)?, m.of(r, &s.windows)?)))
                .collect();
            series.push((format!("{c}, {}", if scaled { "reference time-scaled" } else { "reference on the clock" }), color, scaled, pts));
        }
    }
    (labels, series)
}

/// The sensor cases with the paper's actuator faults or without, each law without the
/// accommodation (rings) and with it (filled), the run without a sensor fault first (the same
/// run either way: no sensor alarm, nothing reconstructed).
fn accommodation_series(s: &Study, m: Metric, actuator: bool) -> (Vec<String>, Vec<Series>) {
    let mut labels = vec!["no sensor fault".to_string()];
    labels.extend(SENSOR_FAULTS.iter().map(|(k, _)| k.to_string()));
    let at = |r: &Record| labels.iter().position(|l| l == r.sensor_fault.as_deref().unwrap_or("no sensor fault")).map(|i| i as f64);
    let mut series = Vec::new();
    for (c, color) in CONTROLLERS.into_iter().map(|c| (c, theme::controller_color(c))) {
        for on in [false, true] {
            let pts = s
                .cases
                .iter()
                .filter(|r| r.controller == c && r.actuator_faults == actuator)
                .filter(|r| if on { r.group == "accommodation" } else { r.group == "sensor" || (r.group == "accommodation" && r.sensor_fault.is_none()) })
                .filter_map(|r| Some((at(r)?, m.of(r, &s.windows)?)))
                .collect::<Vec<_>>();
            let mut pts = pts;
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            series.push((format!("{c}, {}", if on { "reconstructed" } else { "measurement as it comes" }), color, on, pts));
        }
    }
    (labels, series)
}

/// Writes into `dir`, as SVG and PNG: `robustness_limits` (tracking before any fault, so
/// saturation alone), `robustness_limits_duration` (how long each run lasted),
/// `robustness_sensor` (tracking in the last window) and `robustness_accommodation` and
/// `robustness_accommodation_actuator` (the same without and with the accommodation, sensor
/// fault alone and with the actuator faults), `robustness_degradation` (how long the runs under
/// 50 % and 25 % limits last, reference on the clock or time-scaled), those of groups the
/// study ran; returns the
/// paths, SVG before PNG.
pub fn render(s: &Study, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    theme::ensure_font()?;
    let last = Metric::Tracking(s.windows.len().saturating_sub(1));
    let has = |g: &str| s.cases.iter().any(|r| r.group == g);
    let mut figs = Vec::new();
    if has("limits") {
        figs.push(("robustness_limits", "paper-fault under torque limits: before the faults", Metric::Tracking(0), limits_series(s, Metric::Tracking(0))));
        figs.push(("robustness_limits_duration", "paper-fault under torque limits: runs that diverge", Metric::Duration, limits_series(s, Metric::Duration)));
    }
    if has("sensor") {
        figs.push(("robustness_sensor", "sensor faults on joint 2 at 15 s", last, sensor_series(s, last)));
    }
    if has("accommodation") && has("sensor") {
        figs.push(("robustness_accommodation", "sensor faults on joint 2 at 15 s, alone: reconstructed or not", last, accommodation_series(s, last, false)));
        figs.push(("robustness_accommodation_actuator", "sensor faults on joint 2 at 15 s with the actuator faults: reconstructed or not", last, accommodation_series(s, last, true)));
    }
    if has("degradation") && has("limits") {
        figs.push(("robustness_degradation", "paper-fault under torque limits: reference on the clock or time-scaled", Metric::Duration, degradation_series(s, Metric::Duration)));
    }
    let mut written = Vec::new();
    for (name, title, metric, (labels, series)) in figs {
        written.extend(plot::write(&Chart { title, y_desc: metric.label(&s.windows), labels, series, lines: true }, dir, name)?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;

    const WINDOWS: [[f64; 2]; 3] = [[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]];

    fn record(controller: &str, group: &'static str, limit_fraction: Option<f64>, observer_torque: &str, sensor_fault: Option<&str>, actuator_faults: bool, rms: f64) -> Record {
        Record {
            controller: controller.into(),
            case: format!("{controller}-{group}"),
            group,
            limit_fraction,
            observer_torque: observer_torque.into(),
            sensor_fault: sensor_fault.map(Into::into),
            actuator_faults,
            accommodation: group == "accommodation",
            time_scaling: false,
            scaling: None,
            reconstructed: vec![None; 3],
            completed: true,
            t_end: 40.0 * limit_fraction.unwrap_or(1.0),
            tracking_rms: vec![WINDOWS.iter().map(|_| Some(rms)).collect(); 3],
            torque_max: vec![1.0; 3],
            torque_chatter: vec![0.0; 3],
            detection: Default::default(),
            sensor_alarm: vec![None; 3],
            stop: None,
        }
    }

    /// Every case of both groups, tracking worse the tighter the limit; the runs under a limit
    /// stop early, so their later windows are missing.
    fn study() -> Study {
        let mut cases = Vec::new();
        for (k, c) in CONTROLLERS.into_iter().enumerate() {
            let base = 1e-3 * (k + 1) as f64;
            cases.push(record(c, "limits", None, "applied", None, true, base));
            for f in LIMIT_FRACTIONS {
                for torque in ["applied", "commanded"] {
                    cases.push(record(c, "limits", Some(f), torque, None, true, base / f));
                }
            }
            for (i, (kind, _)) in SENSOR_FAULTS.iter().enumerate() {
                for actuator in [false, true] {
                    cases.push(record(c, "sensor", None, "applied", Some(kind), actuator, base * 3f64.powi(i as i32)));
                    cases.push(record(c, "accommodation", None, "applied", Some(kind), actuator, base));
                }
            }
            for actuator in [false, true] {
                cases.push(record(c, "accommodation", None, "applied", None, actuator, base));
            }
            for f in SCALED_FRACTIONS {
                cases.push(Record { time_scaling: true, ..record(c, "degradation", Some(f), "applied", None, true, base) });
            }
        }
        Study { schema: 2, scenario: "paper-fault".into(), peak_torque: vec![1.0; 3], windows: WINDOWS.to_vec(), cases }
    }

    #[test]
    fn each_figure_has_a_line_per_controller_and_variant() {
        let s = study();
        let last = Metric::Tracking(2);
        for (name, metric, (labels, series), points) in [
            ("limits", Metric::Tracking(0), limits_series(&s, Metric::Tracking(0)), [4, 4]),
            ("duration", Metric::Duration, limits_series(&s, Metric::Duration), [4, 4]),
            ("sensor", last, sensor_series(&s, last), [6, 6]),
            // The run without a sensor fault is on both lines.
            ("accommodation", last, accommodation_series(&s, last, false), [7, 7]),
            ("accommodation_actuator", last, accommodation_series(&s, last, true), [7, 7]),
            ("degradation", Metric::Duration, degradation_series(&s, Metric::Duration), [2, 2]),
        ] {
            assert_eq!(series.len(), 6, "{name}");
            // The unlimited run belongs to both variants' lines in the limits figures.
            let counts: Vec<usize> = series.iter().map(|s| s.3.len()).collect();
            assert_eq!(counts, points.repeat(3), "{name}: points per series");
            let chart = Chart { title: "synthetic study", y_desc: metric.label(&s.windows), labels: labels.clone(), series, lines: true };
            let drawn = check::draw(&chart, name);
            // A circle per point (the lines have fewer than ten points, too few to count).
            let shapes = counts.iter().sum::<usize>();
            drawn.assert_drawn(name, 1, 0.002, shapes, &["synthetic study", &labels[1], "ctc, "]);
        }
    }

    #[test]
    fn a_run_that_stopped_early_has_no_tracking_for_the_windows_it_missed() {
        let s = study();
        let r = s.cases.iter().find(|r| r.limit_fraction == Some(0.25)).expect("a limited case");
        assert_eq!(Metric::Tracking(0).of(r, &s.windows), Some(r.tracking_rms[0][0].expect("rms")));
        assert_eq!(Metric::Tracking(1).of(r, &s.windows), None, "window 10-20 s of a run that ended at 10 s");
        assert_eq!(Metric::Duration.of(r, &s.windows), Some(10.0));
    }

    #[test]
    fn render_writes_the_figures_of_the_groups_run() {
        let dir = check::temp_dir("robustness");
        let written = render(&study(), &dir).expect("render");
        let names: Vec<&str> = written.iter().filter_map(|p| p.file_stem()?.to_str()).collect();
        let want = ["robustness_limits", "robustness_limits_duration", "robustness_sensor", "robustness_accommodation", "robustness_accommodation_actuator", "robustness_degradation"];
        assert_eq!(names, want.iter().flat_map(|n| [*n, *n]).collect::<Vec<_>>());
        assert!(written.iter().all(|p| p.exists()));
        let mut sensor_only = study();
        sensor_only.cases.retain(|r| r.group == "sensor");
        let written = render(&sensor_only, &dir).expect("render");
        assert_eq!(written.iter().filter_map(|p| p.file_stem()?.to_str()).collect::<Vec<_>>(), ["robustness_sensor", "robustness_sensor"]);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
