//! Paper figures (Figs. 2-10, plus Fig. 11 for the literal-fault divergence) as SVG and PNG.
//!
//! Series are decimated to the min and max of each of `BUCKETS` buckets before drawing: a 40 s
//! run has 40001 samples per series, far more than the ~1100 pixel columns of a plot, and pushing
//! them all through the rasteriser would blow the time budget of `ftc paper`. Keeping both
//! extremes keeps chattering visible as a band instead of silently smoothing it away.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use ftc_core::scenario::RunSpec;
use ftc_core::sim::Recording;
use ftc_run::jobs::RunOutput;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;
use rayon::prelude::*;

/// One simulation run handed to the figure renderer.
pub struct FigureRun<'a> {
    /// e.g. "fault-ctc", "lumped-gfxtsmc", "fault-literal-gfxtsmc"; figures look runs up by id.
    pub id: &'a str,
    /// "ctc" | "nftsmc" | "gfxtsmc"
    pub controller: &'a str,
    /// "paper-fault" | "paper-lumped" | "paper-fault-literal"
    pub scenario: &'a str,
    pub recording: &'a Recording,
    /// (joint index 0-based, onset time in s)
    pub fault_onsets: &'a [(usize, f64)],
    /// Observer names recorded in this run (column prefixes), driver first.
    pub observers: &'a [String],
}

#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error("the bundled DejaVuSans font could not be parsed")]
    Font,
    #[error("drawing {path}: {message}")]
    Draw { path: PathBuf, message: String },
    #[error("writing {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
}

pub(crate) const FONT: &str = "sans-serif";
/// About one min/max pair per pixel column of the widest plot area.
const BUCKETS: usize = 1600;
/// Larger magnitudes are treated like NaN: they would overflow the axis span computations.
const LIMIT: f64 = 1e300;
const REF: RGBColor = RGBColor(150, 150, 150);
const RED: RGBColor = RGBColor(214, 39, 40);
const BLUE: RGBColor = RGBColor(31, 119, 180);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREY: RGBColor = RGBColor(90, 90, 90);

/// A fresh machine has no system fonts: text renders only if the embedded font is registered.
pub(crate) fn ensure_font() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_ok()
    });
    ok.then_some(()).ok_or(FigureError::Font)
}

/// Polyline pieces; a bucket without any finite sample splits the line.
type Segments = Vec<Vec<(f64, f64)>>;

struct Line {
    label: String,
    color: RGBColor,
    width: u32,
    segments: Segments,
}

struct Marker {
    t: f64,
    label: String,
    color: RGBColor,
}

struct Panel {
    y_label: String,
    lines: Vec<Line>,
    markers: Vec<Marker>,
}

struct Figure {
    name: String,
    title: String,
    size: (u32, u32),
    grid: (usize, usize),
    x_label: String,
    x_range: (f64, f64),
    /// Upper-left legend, for figures whose action happens at the right end.
    legend_left: bool,
    panels: Vec<Panel>,
}

/// A run with every column already decimated (indexed like `recording.columns()`).
struct Run<'r, 'a> {
    info: &'r FigureRun<'a>,
    series: Vec<Segments>,
}

impl<'a> std::ops::Deref for Run<'_, 'a> {
    type Target = FigureRun<'a>;
    fn deref(&self) -> &FigureRun<'a> {
        self.info
    }
}

/// The figures of finished runs: Figs. 2-11 for the paper's runs present, and figures of
/// their own for any other run (`ftc run`); returns the paths written.
pub fn runs(runs: &[RunOutput], dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let onsets: Vec<Vec<(usize, f64)>> = runs.iter().map(|r| r.scenario.fault_times().iter().enumerate().filter_map(|(j, t)| t.map(|t| (j, t))).collect()).collect();
    let fig_runs: Vec<FigureRun> = runs
        .iter()
        .zip(&onsets)
        .map(|(r, on)| FigureRun { id: &r.spec.id, controller: &r.spec.controller, scenario: &r.spec.scenario, recording: &r.record.recording, fault_onsets: on, observers: &r.record.observers })
        .collect();
    let mut written = render_paper_figures(&fig_runs, dir)?;
    let paper: Vec<String> = RunSpec::paper_runs().into_iter().map(|r| r.id).collect();
    for f in fig_runs.iter().filter(|f| !paper.iter().any(|p| p == f.id)) {
        written.extend(render_run_figures(f, dir)?);
    }
    Ok(written)
}

/// Writes `NAME.svg` and `NAME.png` into `dir` for every figure whose runs are present (figures
/// without their runs are skipped) and returns the paths written, SVG before PNG, in figure order.
pub fn render_paper_figures(runs: &[FigureRun], dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    ensure_font()?;
    let runs: Vec<Run> =
        runs.par_iter().map(|info| Run { info, series: reduce(info.recording) }).collect();
    type Builder = fn(&[Run]) -> Option<Figure>;
    let builders: [Builder; 10] = [
        fig02_estimation,
        fig03_adaptive_gain,
        fig04_cartesian,
        |r| {
            let title = "Fig. 5  Joint tracking errors under faults";
            per_joint(r, "fig05_joint_errors", title, &FAULT, "e", None)
        },
        |r| torques(r, "fig06_torque_ctc", "fault-ctc", 6),
        |r| torques(r, "fig07_torque_nftsmc", "fault-nftsmc", 7),
        |r| torques(r, "fig08_torque_gfxtsmc", "fault-gfxtsmc", 8),
        |r| {
            let title = "Fig. 9  Joint tracking under the lumped disturbance";
            per_joint(r, "fig09_lumped_tracking", title, &LUMPED, "q", Some("q_d"))
        },
        |r| {
            let title = "Fig. 10  Joint tracking errors under the lumped disturbance";
            per_joint(r, "fig10_lumped_errors", title, &LUMPED, "e", None)
        },
        fig11_literal_divergence,
    ];
    let written = builders
        .par_iter()
        .filter_map(|build| build(&runs))
        .map(|fig| {
            let (svg, png) =
                (dir.join(format!("{}.svg", fig.name)), dir.join(format!("{}.png", fig.name)));
            let (a, b) = rayon::join(|| write_svg(&fig, &svg), || write_png(&fig, &png));
            a.and(b).map(|()| [svg, png])
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(written.into_iter().flatten().collect())
}

/// Figures of any one run (any number of joints): tracking, errors, torques and, with
/// observers, the estimates of Omega; named `<id>_<what>`.
pub fn render_run_figures(run: &FigureRun, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    ensure_font()?;
    let runs = [Run { info: run, series: reduce(run.recording) }];
    let id = run.id;
    let mut figs: Vec<Figure> = [
        per_joint(&runs, &format!("{id}_tracking"), &format!("{id}: joint tracking"), &[id], "q", Some("q_d")),
        per_joint(&runs, &format!("{id}_errors"), &format!("{id}: joint tracking errors"), &[id], "e", None),
        per_joint(&runs, &format!("{id}_torques"), &format!("{id}: control input"), &[id], "tau", None),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !run.observers.is_empty() {
        let r: Vec<&Run> = runs.iter().collect();
        let panels = joint_panels(
            &r,
            |i| axis_label(&runs[0], &format!("Omega_{i}"), &format!("omega{i}")),
            |i| {
                let mut lines: Vec<Line> = line(&runs[0], &format!("omega{i}"), "true Omega".into(), RGBColor(128, 128, 128), 3).into_iter().collect();
                for (k, o) in run.observers.iter().enumerate() {
                    lines.extend(line(&runs[0], &format!("{o}.omega_hat{i}"), estimate_label(o), observer_color(k), 1));
                }
                lines
            },
        );
        figs.extend(stacked(&format!("{id}_estimation"), format!("{id}: estimates of the lumped term"), &r, panels));
    }
    let written = figs
        .par_iter()
        .map(|fig| {
            let (svg, png) = (dir.join(format!("{}.svg", fig.name)), dir.join(format!("{}.png", fig.name)));
            let (a, b) = rayon::join(|| write_svg(fig, &svg), || write_png(fig, &png));
            a.and(b).map(|()| [svg, png])
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(written.into_iter().flatten().collect())
}

// ---------------------------------------------------------------- figure definitions

const FAULT: [&str; 3] = ["fault-ctc", "fault-nftsmc", "fault-gfxtsmc"];
const LUMPED: [&str; 2] = ["lumped-nftsmc", "lumped-gfxtsmc"];

fn find<'r, 'a>(runs: &'r [Run<'r, 'a>], id: &str) -> Option<&'r Run<'r, 'a>> {
    runs.iter().find(|r| r.id == id)
}

fn controller_style(c: &str) -> (String, RGBColor) {
    match c {
        "ctc" => ("CTC".into(), RED),
        "nftsmc" => ("NFTSMC".into(), BLUE),
        "gfxtsmc" => ("GFxTSMC".into(), GREEN),
        other => (other.to_uppercase(), ORANGE),
    }
}

fn observer_name(obs: &str) -> String {
    match obs {
        "fxtsosmo" => "FxTSOSMO".into(),
        "fxtsmo" => "FxTSMO".into(),
        other => other.to_uppercase(),
    }
}

/// Fig. 2 legend: the FxTSOSMO estimate is its state xi, the FxTSMO one is low-pass filtered.
fn estimate_label(obs: &str) -> String {
    match obs {
        "fxtsosmo" => "FxTSOSMO xi".into(),
        "fxtsmo" => "FxTSMO + LPF".into(),
        other => other.to_uppercase(),
    }
}

fn observer_color(k: usize) -> RGBColor {
    [RED, BLUE, ORANGE, GREEN][k % 4]
}

/// "e_1 [rad]"; dimensionless columns (gains) read "[-]" so every axis states its unit.
fn axis_label(run: &Run, symbol: &str, col: &str) -> String {
    let unit = run.recording.columns().iter().find(|c| c.name == col).map_or("", |c| c.unit);
    format!("{symbol} [{}]", if unit.is_empty() { "-" } else { unit })
}

fn line(run: &Run, col: &str, label: String, color: RGBColor, width: u32) -> Option<Line> {
    let segments = run.series.get(run.recording.column_index(col)?)?.clone();
    Some(Line { label, color, width, segments })
}

/// Reference / true signals: wide and grey, drawn first so tracking lines stay on top.
fn reference(run: &Run, col: &str, label: &str) -> Option<Line> {
    line(run, col, label.into(), REF, 4)
}

fn controller_line(run: &Run, col: &str) -> Option<Line> {
    let (label, color) = controller_style(run.controller);
    line(run, col, label, color, 2)
}

/// Onset markers of `joint` (all joints if None); simultaneous onsets share one line.
fn onset_markers(runs: &[&Run], joint: Option<usize>) -> Vec<Marker> {
    let mut onsets: Vec<(f64, usize)> = runs
        .iter()
        .flat_map(|r| r.fault_onsets.iter())
        .filter(|(j, t)| t.is_finite() && joint.is_none_or(|jj| jj == *j))
        .map(|&(j, t)| (t, j))
        .collect();
    onsets.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    onsets.dedup();
    let mut markers: Vec<Marker> = Vec::new();
    for (t, j) in onsets {
        match markers.last_mut() {
            Some(m) if m.t == t => m.label.push_str(&format!(", J{}", j + 1)),
            _ => markers.push(Marker { t, label: format!("fault J{}", j + 1), color: GREY }),
        }
    }
    markers
}

/// Last recorded time over `runs` (a diverged run stops early).
fn t_end(runs: &[&Run]) -> f64 {
    let last = |r: &&Run| {
        let rec = r.recording;
        Some(rec.row(rec.rows().checked_sub(1)?)[rec.column_index("t")?])
    };
    let end = runs.iter().filter_map(last).filter(|t| t.abs() <= LIMIT).fold(f64::NAN, f64::max);
    Some(end).filter(|e| *e > 0.0).unwrap_or(1.0)
}

/// Three stacked panels over the whole run duration.
fn stacked(name: &str, title: String, runs: &[&Run], panels: Vec<Panel>) -> Option<Figure> {
    let first = runs.first()?;
    let n = panels.len().max(1);
    Some(Figure {
        name: name.to_string(),
        title,
        size: (1200, (300 * n as u32).max(600)),
        grid: (n, 1),
        x_label: axis_label(first, "t", "t"),
        x_range: (0.0, t_end(runs)),
        legend_left: false,
        panels,
    })
}

/// Joints of the first run, from its `q1`, `q2`, ... columns.
fn joint_count(runs: &[&Run]) -> usize {
    runs.first().map_or(0, |r| (1..).take_while(|i| r.recording.column_index(&format!("q{i}")).is_some()).count())
}

/// One panel per joint with the joint's onsets; `lines(i)` builds the lines of joint i (1-based).
fn joint_panels(
    runs: &[&Run],
    y_label: impl Fn(usize) -> String,
    lines: impl Fn(usize) -> Vec<Line>,
) -> Vec<Panel> {
    (1..=joint_count(runs))
        .map(|i| Panel {
            y_label: y_label(i),
            lines: lines(i),
            markers: onset_markers(runs, Some(i - 1)),
        })
        .collect()
}

fn fig02_estimation(runs: &[Run]) -> Option<Figure> {
    let run = find(runs, "fault-gfxtsmc")?;
    let panels = joint_panels(
        &[run],
        |i| axis_label(run, &format!("Omega_{i}"), &format!("omega{i}")),
        |i| {
            let mut lines: Vec<Line> =
                reference(run, &format!("omega{i}"), "true Omega").into_iter().collect();
            for (k, obs) in run.observers.iter().enumerate() {
                let (col, label) = (format!("{obs}.omega_hat{i}"), estimate_label(obs));
                lines.extend(line(run, &col, label, observer_color(k), 2));
            }
            lines
        },
    );
    let title = "Fig. 2  Fault estimation: FxTSOSMO vs FxTSMO (GFxTSMC, paper fault)";
    stacked("fig02_estimation", title.into(), &[run], panels)
}

fn fig03_adaptive_gain(runs: &[Run]) -> Option<Figure> {
    let run = find(runs, "fault-gfxtsmc")?;
    // k multiplies sign(e_o) in xi' for the FxTSOSMO and in v' for the FxTSMO, so the units
    // differ: each legend entry carries its observer's unit.
    let unit = |o: &str, i: usize| run.recording.columns().iter().find(|c| c.name == format!("{o}.k{i}")).map_or("-", |c| c.unit);
    let panels = joint_panels(
        &[run],
        |i| format!("k_{i} [units in legend]"),
        |i| {
            let observers = run.observers.iter().enumerate();
            observers
                .filter_map(|(k, o)| {
                    line(run, &format!("{o}.k{i}"), format!("{} [{}]", observer_name(o), unit(o, i)), observer_color(k), 2)
                })
                .collect()
        },
    );
    let title = "Fig. 3  Adaptive observer gain k(t) (GFxTSMC, paper fault)";
    stacked("fig03_adaptive_gain", title.into(), &[run], panels)
}

fn fig04_cartesian(runs: &[Run]) -> Option<Figure> {
    let runs: Vec<&Run> = FAULT.iter().filter_map(|id| find(runs, id)).collect();
    let first = runs.first()?;
    let panels = ["x", "y", "z"]
        .iter()
        .map(|axis| {
            let mut lines: Vec<Line> =
                reference(first, &format!("{axis}_d"), "reference").into_iter().collect();
            lines.extend(runs.iter().filter_map(|run| controller_line(run, axis)));
            Panel {
                y_label: axis_label(first, axis, axis),
                lines,
                markers: onset_markers(&runs, None),
            }
        })
        .collect();
    let title = "Fig. 4  Cartesian tracking of the wrist centre under faults";
    stacked("fig04_cartesian", title.into(), &runs, panels)
}

/// `col{i}` of each present run per joint, over the optional reference `ref_col{i}`.
fn per_joint(
    runs: &[Run],
    name: &str,
    title: &str,
    ids: &[&str],
    col: &str,
    ref_col: Option<&str>,
) -> Option<Figure> {
    let runs: Vec<&Run> = ids.iter().filter_map(|id| find(runs, id)).collect();
    let first = runs.first()?;
    let panels = joint_panels(
        &runs,
        |i| axis_label(first, &format!("{col}_{i}"), &format!("{col}{i}")),
        |i| {
            let r = ref_col.and_then(|c| reference(first, &format!("{c}{i}"), "reference"));
            let mut lines: Vec<Line> = r.into_iter().collect();
            lines.extend(runs.iter().filter_map(|run| controller_line(run, &format!("{col}{i}"))));
            lines
        },
    );
    stacked(name, title.into(), &runs, panels)
}

fn torques(runs: &[Run], name: &str, id: &str, number: u32) -> Option<Figure> {
    let run = find(runs, id)?;
    let (label, _) = controller_style(run.controller);
    let title = format!("Fig. {number}  Control input of the {label} ({})", run.scenario);
    per_joint(runs, name, &title, &[id], "tau", None)
}

fn fig11_literal_divergence(runs: &[Run]) -> Option<Figure> {
    let run = find(runs, "fault-literal-gfxtsmc")?;
    let stop = t_end(&[run]);
    let mut panels = Vec::with_capacity(6);
    // Row-major grid: errors on the left, torques on the right.
    for i in 1..=3 {
        for col in ["e", "tau"] {
            let name = format!("{col}{i}");
            let mut markers = onset_markers(&[run], Some(i - 1));
            markers.push(Marker { t: stop, label: format!("stopped t = {stop:.3} s"), color: RED });
            let y_label = axis_label(run, &format!("{col}_{i}"), &name);
            panels.push(Panel {
                y_label,
                lines: controller_line(run, &name).into_iter().collect(),
                markers,
            });
        }
    }
    Some(Figure {
        name: "fig11_literal_divergence".into(),
        title: "Fig. 11  GFxTSMC under the literal fault (59): errors and torques until it stopped"
            .into(),
        size: (1600, 900),
        grid: (3, 2),
        x_label: axis_label(run, "t", "t"),
        // Slack so the stop marker is not hidden in the frame.
        x_range: (0.0, stop * 1.03),
        legend_left: true,
        panels,
    })
}

// ---------------------------------------------------------------- data reduction

/// Min/max decimation of every column against `t` into at most `2 * BUCKETS` points each, in
/// time order. All columns go in one sequential pass because the table is row-major: a strided
/// walk per column costs a cache miss per sample. NaN, infinities and |y| > LIMIT are skipped.
fn reduce(rec: &Recording) -> Vec<Segments> {
    let (n, w) = (rec.rows(), rec.width());
    let Some(jt) = rec.column_index("t") else {
        return vec![Vec::new(); w];
    };
    let b = if n <= 2 * BUCKETS { n } else { BUCKETS };
    let mut done: Vec<Segments> = vec![Vec::new(); w];
    let mut current: Vec<Vec<(f64, f64)>> = vec![Vec::with_capacity(2 * b); w];
    let mut min = vec![(0usize, f64::INFINITY); w];
    let mut max = vec![(0usize, f64::NEG_INFINITY); w];
    for k in 0..b {
        min.fill((0, f64::INFINITY));
        max.fill((0, f64::NEG_INFINITY));
        for i in k * n / b..(k + 1) * n / b {
            let row = rec.row(i);
            if row[jt].abs() > LIMIT || row[jt].is_nan() {
                continue;
            }
            for (j, &y) in row.iter().enumerate() {
                // The LIMIT test also rejects NaN (all comparisons with NaN are false).
                if y < min[j].1 && y.abs() <= LIMIT {
                    min[j] = (i, y);
                }
                if y > max[j].1 && y.abs() <= LIMIT {
                    max[j] = (i, y);
                }
            }
        }
        for j in 0..w {
            let (lo, hi) = (min[j], max[j]);
            if lo.1.is_finite() {
                let (first, second) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
                current[j].push((rec.row(first.0)[jt], first.1));
                if second.0 != first.0 {
                    current[j].push((rec.row(second.0)[jt], second.1));
                }
            } else if !current[j].is_empty() {
                done[j].push(std::mem::take(&mut current[j]));
            }
        }
    }
    for (d, c) in done.iter_mut().zip(current) {
        if !c.is_empty() {
            d.push(c);
        }
    }
    done
}

/// Data extent plus a margin; never empty, never non-finite.
fn y_range(panel: &Panel) -> (f64, f64) {
    let ys = panel.lines.iter().flat_map(|l| l.segments.iter().flatten()).map(|p| p.1);
    let (lo, hi) =
        ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| (lo.min(y), hi.max(y)));
    if lo > hi {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.08 * (hi - lo) } else { 0.1 * lo.abs().max(1e-3) };
    (lo - pad, hi + pad)
}

// ---------------------------------------------------------------- rendering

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

fn write_svg(fig: &Figure, path: &Path) -> Result<(), FigureError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, fig.size).into_drawing_area();
        draw_figure(&root, fig, false)
            .map_err(|message| FigureError::Draw { path: path.into(), message })?;
    }
    // Round joins keep min/max chatter bands free of miter spikes in SVG viewers.
    let svg = svg.replace("<polyline ", "<polyline stroke-linejoin=\"round\" ");
    std::fs::write(path, svg).map_err(|source| FigureError::Io { path: path.into(), source })
}

fn write_png(fig: &Figure, path: &Path) -> Result<(), FigureError> {
    // plotters encodes and writes the file in `present`, so its I/O errors arrive as Draw errors.
    let root = BitMapBackend::new(path, fig.size).into_drawing_area();
    draw_figure(&root, fig, true)
        .map_err(|message| FigureError::Draw { path: path.into(), message })
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    raster: bool,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let body = root.titled(&glyph_fix(&fig.title, raster), (FONT, 24)).map_err(err)?;
    for (area, panel) in body.split_evenly(fig.grid).iter().zip(&fig.panels) {
        draw_panel(area, fig, panel, raster).map_err(err)?;
    }
    root.present().map_err(err)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    panel: &Panel,
    raster: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let ((x0, x1), (y0, y1)) = (fig.x_range, y_range(panel));
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .margin_right(16)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(glyph_fix(&fig.x_label, raster))
        .y_desc(glyph_fix(&panel.y_label, raster))
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .x_labels(12)
        .y_labels(6)
        .x_label_formatter(&|v| tick_label(*v, x0, x1))
        .y_label_formatter(&|v| tick_label(*v, y0, y1))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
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
                let anno = chart.draw_series(LineSeries::new(
                    seg.iter().map(|&(x, y)| (x + dx, y + dy)),
                    style,
                ))?;
                if k == 0 && (i, j) == (0, 0) {
                    let legend = l.color.stroke_width(l.width);
                    anno.label(glyph_fix(&l.label, raster))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], legend));
                }
            }
        }
    }

    // Each label one line below the previous one, so markers close in time stay readable.
    for (row, m) in panel.markers.iter().filter(|m| m.t >= x0 && m.t <= x1).enumerate() {
        chart.draw_series(DashedLineSeries::new(
            [(m.t, y0), (m.t, y1)],
            6,
            4,
            m.color.stroke_width(1),
        ))?;
        // Labels near the right edge go left of their line so they are not cut off.
        let (dx, h) = if m.t - x0 > 0.8 * (x1 - x0) { (-4, HPos::Right) } else { (4, HPos::Left) };
        let style = (FONT, 14).into_font().color(&m.color).pos(Pos::new(h, VPos::Top));
        let label = Text::new(glyph_fix(&m.label, raster), (dx, 4 + 18 * row as i32), style);
        chart.draw_series(std::iter::once(EmptyElement::at((m.t, y1)) + label))?;
    }

    if panel.lines.iter().any(|l| !l.segments.is_empty()) {
        let pos = if fig.legend_left {
            SeriesLabelPosition::UpperLeft
        } else {
            SeriesLabelPosition::UpperRight
        };
        chart
            .configure_series_labels()
            .position(pos)
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftc_core::sim::recording::ColumnSpec;

    /// Every column the renderer reads, filled with sinusoids plus a step at t = 1 s, with a NaN,
    /// an infinity and an absurd magnitude mixed in (they must be skipped, not crash the plot).
    fn fake(observers: &[String], rows: usize) -> Recording {
        let mut cols = vec![("t".to_string(), "s")];
        for i in 1..=3 {
            for (c, u) in [
                ("q", "rad"),
                ("q_d", "rad"),
                ("e", "rad"),
                ("qd", "rad/s"),
                ("tau", "N m"),
                ("omega", "rad/s^2"),
            ] {
                cols.push((format!("{c}{i}"), u));
            }
            for o in observers {
                cols.extend([
                    (format!("{o}.omega_hat{i}"), "rad/s^2"),
                    (format!("{o}.k{i}"), ""),
                    (format!("{o}.alarm{i}"), ""),
                ]);
            }
        }
        cols.extend(["x", "y", "z", "x_d", "y_d", "z_d"].map(|c| (c.to_string(), "m")));
        let specs = cols.into_iter().map(|(name, unit)| ColumnSpec { name, unit }).collect();
        let mut rec = Recording::with_capacity(specs, rows);
        for r in 0..rows {
            let t = r as f64 * 0.01;
            let row = rec.push_row();
            for (j, v) in row.iter_mut().enumerate() {
                *v = (t * (1.0 + j as f64 * 0.1)).sin() + if t >= 1.0 { 0.5 } else { 0.0 };
            }
            row[0] = t;
            if r == rows / 2 {
                (row[1], row[2], row[3]) = (f64::NAN, f64::INFINITY, 1e308);
            }
        }
        rec
    }

    #[test]
    fn writes_non_empty_svg_and_png_and_skips_absent_runs() {
        let dir = std::env::temp_dir().join(format!("ftc-figures-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let observers = vec!["fxtsosmo".to_string(), "fxtsmo".to_string()];
        let (rec, short) = (fake(&observers, 300), fake(&observers, 120));
        let onsets = [(0usize, 1.0), (1, 2.0), (2, 2.0)];
        let run = |id: &'static str, controller, recording| FigureRun {
            id,
            controller,
            scenario: "paper-fault",
            recording,
            fault_onsets: &onsets,
            observers: &observers,
        };
        let runs = [
            run("fault-ctc", "ctc", &rec),
            run("fault-nftsmc", "nftsmc", &rec),
            run("fault-gfxtsmc", "gfxtsmc", &rec),
            run("lumped-nftsmc", "nftsmc", &rec),
            run("lumped-gfxtsmc", "gfxtsmc", &rec),
            run("fault-literal-gfxtsmc", "gfxtsmc", &short),
        ];
        let paths = render_paper_figures(&runs, &dir).expect("render");
        assert_eq!(paths.len(), 20);
        for p in &paths {
            let len = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 1000, "{} is empty or missing", p.display());
        }
        let only_ctc = render_paper_figures(&runs[..1], &dir).expect("render subset");
        let names: Vec<String> =
            only_ctc.iter().filter_map(|p| Some(p.file_stem()?.to_str()?.to_owned())).collect();
        assert_eq!(
            names,
            [
                "fig04_cartesian",
                "fig04_cartesian",
                "fig05_joint_errors",
                "fig05_joint_errors",
                "fig06_torque_ctc",
                "fig06_torque_ctc"
            ]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
