//! The catalogue of run figures: which figure shows which columns of which runs.
//!
//! The paper's section 5 has six runs and Figs. 2-10 (plus Fig. 11 for the literal-fault
//! divergence); each figure is looked up here by the ids of the runs it needs and skipped when
//! they are absent, so a partial `ftc paper` still draws what it can. Any other run (`ftc run`)
//! gets figures of its own, for any number of joints. How a figure looks is not decided here:
//! the figures are data for `plot.rs`, in the colours and sizes of `theme.rs`.

use std::path::{Path, PathBuf};

use ftc_core::scenario::RunSpec;
use ftc_core::sim::Recording;
use ftc_run::jobs::RunOutput;
use plotters::style::RGBColor;
use rayon::prelude::*;

use crate::decimate::{self, Segments, BUCKETS, LIMIT};
use crate::plot::{self, Figure, Line, Marker, Panel};
use crate::theme::{self, BLUE, DARK_GREY, GREEN, ORANGE, RED};
use crate::FigureError;

/// One simulation run handed to the figure renderer.
pub struct FigureRun<'a> {
    /// e.g. "fault-ctc", "lumped-gfxtsmc", "fault-literal-gfxtsmc"; figures look runs up by id.
    pub id: &'a str,
    /// "ctc" | "nftsmc" | "gfxtsmc"
    pub controller: &'a str,
    /// "paper-fault" | "paper-lumped" | "paper-fault-literal"
    pub scenario: &'a str,
    /// Its samples, one column per signal, with a `t` column.
    pub recording: &'a Recording,
    /// (joint index 0-based, onset time in s)
    pub fault_onsets: &'a [(usize, f64)],
    /// Observer names recorded in this run (column prefixes), driver first.
    pub observers: &'a [String],
}

/// A run with every column already decimated for drawing (indexed like `recording.columns()`).
struct DecimatedRun<'r, 'a> {
    info: &'r FigureRun<'a>,
    series: Vec<Segments>,
}

impl<'r, 'a> DecimatedRun<'r, 'a> {
    fn new(info: &'r FigureRun<'a>) -> Self {
        DecimatedRun { info, series: decimate::min_max(info.recording, BUCKETS) }
    }
}

impl<'a> std::ops::Deref for DecimatedRun<'_, 'a> {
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
    theme::ensure_font()?;
    let runs: Vec<DecimatedRun> = runs.par_iter().map(DecimatedRun::new).collect();
    let figures: Vec<Figure> = PAPER_FIGURES.par_iter().filter_map(|build| build(&runs)).collect();
    write_all(&figures, dir)
}

/// Figures of any one run (any number of joints): tracking, errors, torques and, with
/// observers, the estimates of Omega; named `<id>_<what>`.
pub fn render_run_figures(run: &FigureRun, dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    theme::ensure_font()?;
    write_all(&run_figures(&DecimatedRun::new(run)), dir)
}

/// Both files of every figure, in parallel; the paths in figure order, SVG before PNG.
fn write_all(figures: &[Figure], dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let written = figures.par_iter().map(|fig| plot::write(fig, dir, &fig.name)).collect::<Result<Vec<_>, _>>()?;
    Ok(written.into_iter().flatten().collect())
}

// ---------------------------------------------------------------- runs, labels, lines

const FAULT: [&str; 3] = ["fault-ctc", "fault-nftsmc", "fault-gfxtsmc"];
const LUMPED: [&str; 2] = ["lumped-nftsmc", "lumped-gfxtsmc"];

fn find<'r, 'a>(runs: &'r [DecimatedRun<'r, 'a>], id: &str) -> Option<&'r DecimatedRun<'r, 'a>> {
    runs.iter().find(|r| r.id == id)
}

fn controller_style(c: &str) -> (String, RGBColor) {
    let name = match c {
        "ctc" => "CTC".into(),
        "nftsmc" => "NFTSMC".into(),
        "gfxtsmc" => "GFxTSMC".into(),
        other => other.to_uppercase(),
    };
    (name, theme::controller_color(c))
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

/// `e_1 [rad]`; dimensionless columns (gains) read `[-]` so every axis states its unit.
fn axis_label(run: &DecimatedRun, symbol: &str, col: &str) -> String {
    let unit = run.recording.columns().iter().find(|c| c.name == col).map_or("", |c| c.unit);
    format!("{symbol} [{}]", if unit.is_empty() { "-" } else { unit })
}

fn line(run: &DecimatedRun, col: &str, label: String, color: RGBColor, width: u32) -> Option<Line> {
    let segments = run.series.get(run.recording.column_index(col)?)?.clone();
    Some(Line { label, color, width, segments })
}

/// Reference / true signals: wide and grey, drawn first so tracking lines stay on top.
fn reference(run: &DecimatedRun, col: &str, label: &str) -> Option<Line> {
    line(run, col, label.into(), theme::REFERENCE_GREY, theme::REFERENCE_LINE)
}

fn controller_line(run: &DecimatedRun, col: &str) -> Option<Line> {
    let (label, color) = controller_style(run.controller);
    line(run, col, label, color, theme::LINE)
}

/// Onset markers of `joint` (all joints if None); simultaneous onsets share one line.
fn onset_markers(runs: &[&DecimatedRun], joint: Option<usize>) -> Vec<Marker> {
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
            _ => markers.push(Marker { t, label: format!("fault J{}", j + 1), color: DARK_GREY }),
        }
    }
    markers
}

/// Last recorded time over `runs` (a diverged run stops early).
fn t_end(runs: &[&DecimatedRun]) -> f64 {
    let last = |r: &&DecimatedRun| {
        let rec = r.recording;
        Some(rec.row(rec.rows().checked_sub(1)?)[rec.column_index("t")?])
    };
    let end = runs.iter().filter_map(last).filter(|t| t.abs() <= LIMIT).fold(f64::NAN, f64::max);
    Some(end).filter(|e| *e > 0.0).unwrap_or(1.0)
}

/// Stacked panels over the whole run duration.
fn stacked(name: &str, title: String, runs: &[&DecimatedRun], panels: Vec<Panel>) -> Option<Figure> {
    let x_label = axis_label(runs.first()?, "t", "t");
    Some(Figure::stacked(name.to_string(), title, x_label, (0.0, t_end(runs)), panels))
}

/// Joints of the first run, from its `q1`, `q2`, ... columns.
fn joint_count(runs: &[&DecimatedRun]) -> usize {
    runs.first().map_or(0, |r| (1..).take_while(|i| r.recording.column_index(&format!("q{i}")).is_some()).count())
}

/// One panel per joint with the joint's onsets; `lines(i)` builds the lines of joint i (1-based).
fn joint_panels(runs: &[&DecimatedRun], y_label: impl Fn(usize) -> String, lines: impl Fn(usize) -> Vec<Line>) -> Vec<Panel> {
    (1..=joint_count(runs)).map(|i| Panel { y_label: y_label(i), lines: lines(i), markers: onset_markers(runs, Some(i - 1)) }).collect()
}

// ---------------------------------------------------------------- the figures

/// A paper figure from the runs present; None if a run it needs is absent.
type Builder = fn(&[DecimatedRun]) -> Option<Figure>;

/// The paper's figures, in order.
const PAPER_FIGURES: [Builder; 10] = [
    fig02_estimation,
    fig03_adaptive_gain,
    fig04_cartesian,
    fig05_joint_errors,
    fig06_torque_ctc,
    fig07_torque_nftsmc,
    fig08_torque_gfxtsmc,
    fig09_lumped_tracking,
    fig10_lumped_errors,
    fig11_literal_divergence,
];

/// A run's own figures: tracking, errors, torques and, with observers, the estimates of Omega.
fn run_figures(run: &DecimatedRun) -> Vec<Figure> {
    let (runs, id) = (std::slice::from_ref(run), run.id);
    let mut figs: Vec<Figure> = [
        per_joint(runs, &format!("{id}_tracking"), &format!("{id}: joint tracking"), &[id], "q", Some("q_d")),
        per_joint(runs, &format!("{id}_errors"), &format!("{id}: joint tracking errors"), &[id], "e", None),
        per_joint(runs, &format!("{id}_torques"), &format!("{id}: control input"), &[id], "tau", None),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !run.observers.is_empty() {
        // Not Fig. 2's weights: these figures have always drawn a darker 3-px truth under 1-px
        // estimates.
        let panels = estimation_panels(run, (theme::TRUE_GREY, 3), theme::THIN);
        let title = format!("{id}: estimates of the lumped term");
        figs.extend(stacked(&format!("{id}_estimation"), title, &[run], panels));
    }
    figs
}

/// Per joint, the true Omega (colour and width `truth`) under each observer's estimate.
fn estimation_panels(run: &DecimatedRun, truth: (RGBColor, u32), estimate_width: u32) -> Vec<Panel> {
    joint_panels(
        &[run],
        |i| axis_label(run, &format!("Omega_{i}"), &format!("omega{i}")),
        |i| {
            let true_omega = line(run, &format!("omega{i}"), "true Omega".into(), truth.0, truth.1);
            let mut lines: Vec<Line> = true_omega.into_iter().collect();
            for (k, obs) in run.observers.iter().enumerate() {
                let (col, label) = (format!("{obs}.omega_hat{i}"), estimate_label(obs));
                lines.extend(line(run, &col, label, observer_color(k), estimate_width));
            }
            lines
        },
    )
}

fn fig02_estimation(runs: &[DecimatedRun]) -> Option<Figure> {
    let run = find(runs, "fault-gfxtsmc")?;
    let panels = estimation_panels(run, (theme::REFERENCE_GREY, theme::REFERENCE_LINE), theme::LINE);
    let title = "Fig. 2  Fault estimation: FxTSOSMO vs FxTSMO (GFxTSMC, paper fault)";
    stacked("fig02_estimation", title.into(), &[run], panels)
}

fn fig03_adaptive_gain(runs: &[DecimatedRun]) -> Option<Figure> {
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
                    let label = format!("{} [{}]", observer_name(o), unit(o, i));
                    line(run, &format!("{o}.k{i}"), label, observer_color(k), theme::LINE)
                })
                .collect()
        },
    );
    let title = "Fig. 3  Adaptive observer gain k(t) (GFxTSMC, paper fault)";
    stacked("fig03_adaptive_gain", title.into(), &[run], panels)
}

fn fig04_cartesian(runs: &[DecimatedRun]) -> Option<Figure> {
    let runs: Vec<&DecimatedRun> = FAULT.iter().filter_map(|id| find(runs, id)).collect();
    let first = runs.first()?;
    let panels = ["x", "y", "z"]
        .iter()
        .map(|axis| {
            let mut lines: Vec<Line> = reference(first, &format!("{axis}_d"), "reference").into_iter().collect();
            lines.extend(runs.iter().filter_map(|run| controller_line(run, axis)));
            Panel { y_label: axis_label(first, axis, axis), lines, markers: onset_markers(&runs, None) }
        })
        .collect();
    let title = "Fig. 4  Cartesian tracking of the wrist centre under faults";
    stacked("fig04_cartesian", title.into(), &runs, panels)
}

/// `col{i}` of each present run per joint, over the optional reference `ref_col{i}`.
fn per_joint(runs: &[DecimatedRun], name: &str, title: &str, ids: &[&str], col: &str, ref_col: Option<&str>) -> Option<Figure> {
    let runs: Vec<&DecimatedRun> = ids.iter().filter_map(|id| find(runs, id)).collect();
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

fn fig05_joint_errors(runs: &[DecimatedRun]) -> Option<Figure> {
    per_joint(runs, "fig05_joint_errors", "Fig. 5  Joint tracking errors under faults", &FAULT, "e", None)
}

fn torques(runs: &[DecimatedRun], name: &str, id: &str, number: u32) -> Option<Figure> {
    let run = find(runs, id)?;
    let (label, _) = controller_style(run.controller);
    let title = format!("Fig. {number}  Control input of the {label} ({})", run.scenario);
    per_joint(runs, name, &title, &[id], "tau", None)
}

fn fig06_torque_ctc(runs: &[DecimatedRun]) -> Option<Figure> {
    torques(runs, "fig06_torque_ctc", "fault-ctc", 6)
}

fn fig07_torque_nftsmc(runs: &[DecimatedRun]) -> Option<Figure> {
    torques(runs, "fig07_torque_nftsmc", "fault-nftsmc", 7)
}

fn fig08_torque_gfxtsmc(runs: &[DecimatedRun]) -> Option<Figure> {
    torques(runs, "fig08_torque_gfxtsmc", "fault-gfxtsmc", 8)
}

fn fig09_lumped_tracking(runs: &[DecimatedRun]) -> Option<Figure> {
    let title = "Fig. 9  Joint tracking under the lumped disturbance";
    per_joint(runs, "fig09_lumped_tracking", title, &LUMPED, "q", Some("q_d"))
}

fn fig10_lumped_errors(runs: &[DecimatedRun]) -> Option<Figure> {
    let title = "Fig. 10  Joint tracking errors under the lumped disturbance";
    per_joint(runs, "fig10_lumped_errors", title, &LUMPED, "e", None)
}

/// Fig. 11 is wider than the stacked figures: two columns of three panels.
const FIG11_SIZE: (u32, u32) = (1600, 900);

fn fig11_literal_divergence(runs: &[DecimatedRun]) -> Option<Figure> {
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
            panels.push(Panel { y_label, lines: controller_line(run, &name).into_iter().collect(), markers });
        }
    }
    Some(Figure {
        name: "fig11_literal_divergence".into(),
        title: "Fig. 11  GFxTSMC under the literal fault (59): errors and torques until it stopped".into(),
        size: FIG11_SIZE,
        grid: (3, 2),
        x_label: axis_label(run, "t", "t"),
        // Slack so the stop marker is not hidden in the frame.
        x_range: (0.0, stop * 1.03),
        legend_left: true,
        panels,
    })
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;
    use ftc_core::sim::recording::ColumnSpec;

    /// Every column the catalogue reads for `joints` joints, filled with sinusoids plus a step at
    /// t = 1 s, with a NaN, an infinity and an absurd magnitude mixed in (they must split or be
    /// skipped, not crash the plot).
    fn fake(observers: &[String], joints: usize, rows: usize) -> Recording {
        let mut cols = vec![("t".to_string(), "s")];
        for i in 1..=joints {
            for (c, u) in [("q", "rad"), ("q_d", "rad"), ("e", "rad"), ("qd", "rad/s"), ("tau", "N m"), ("omega", "rad/s^2")] {
                cols.push((format!("{c}{i}"), u));
            }
            for o in observers {
                cols.extend([(format!("{o}.omega_hat{i}"), "rad/s^2"), (format!("{o}.k{i}"), ""), (format!("{o}.alarm{i}"), "")]);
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

    fn observers() -> Vec<String> {
        vec!["fxtsosmo".to_string(), "fxtsmo".to_string()]
    }

    const ONSETS: [(usize, f64); 3] = [(0, 1.0), (1, 2.0), (2, 2.0)];

    fn run<'a>(id: &'a str, controller: &'a str, recording: &'a Recording, observers: &'a [String]) -> FigureRun<'a> {
        FigureRun { id, controller, scenario: "paper-fault", recording, fault_onsets: &ONSETS, observers }
    }

    /// The six runs of the paper on the same fake recording (Fig. 11's run is shorter).
    fn paper_runs<'a>(rec: &'a Recording, short: &'a Recording, observers: &'a [String]) -> Vec<FigureRun<'a>> {
        vec![
            run("fault-ctc", "ctc", rec, observers),
            run("fault-nftsmc", "nftsmc", rec, observers),
            run("fault-gfxtsmc", "gfxtsmc", rec, observers),
            run("lumped-nftsmc", "nftsmc", rec, observers),
            run("lumped-gfxtsmc", "gfxtsmc", rec, observers),
            run("fault-literal-gfxtsmc", "gfxtsmc", short, observers),
        ]
    }

    /// Lines per panel (the grey reference or truth counted, though it is no coloured data).
    fn lines_per_panel(fig: &Figure) -> Vec<usize> {
        fig.panels.iter().map(|p| p.lines.len()).collect()
    }

    #[test]
    fn every_paper_figure_shows_its_runs_columns() {
        let observers = observers();
        let (rec, short) = (fake(&observers, 3, 300), fake(&observers, 3, 120));
        let infos = paper_runs(&rec, &short, &observers);
        let runs: Vec<DecimatedRun> = infos.iter().map(DecimatedRun::new).collect();
        // Name, lines per panel, coloured data lines in the SVG (a NaN splits q1, q_d1 and e1 in
        // two, so a line of joint 1 of those counts twice), and the title's start.
        let expected: [(&str, [usize; 3], usize, &str); 10] = [
            ("fig02_estimation", [3, 3, 3], 6, "Fig. 2 "),
            ("fig03_adaptive_gain", [2, 2, 2], 6, "Fig. 3 "),
            ("fig04_cartesian", [4, 4, 4], 9, "Fig. 4 "),
            ("fig05_joint_errors", [3, 3, 3], 12, "Fig. 5 "),
            ("fig06_torque_ctc", [1, 1, 1], 3, "Fig. 6  Control input of the CTC"),
            ("fig07_torque_nftsmc", [1, 1, 1], 3, "Fig. 7  Control input of the NFTSMC"),
            ("fig08_torque_gfxtsmc", [1, 1, 1], 3, "Fig. 8  Control input of the GFxTSMC"),
            ("fig09_lumped_tracking", [3, 3, 3], 8, "Fig. 9 "),
            ("fig10_lumped_errors", [2, 2, 2], 8, "Fig. 10 "),
            ("fig11_literal_divergence", [1, 1, 1], 7, "Fig. 11 "),
        ];
        for (build, (name, lines, coloured, title)) in PAPER_FIGURES.iter().zip(expected) {
            let fig = build(&runs).unwrap_or_else(|| panic!("{name} not built"));
            assert_eq!(fig.name, name);
            let want: Vec<usize> = if name.starts_with("fig11") { vec![1; 6] } else { lines.to_vec() };
            assert_eq!(lines_per_panel(&fig), want, "{name}: lines per panel");
            let drawn = check::draw(&fig, name);
            drawn.assert_drawn(name, fig.panels.len(), 0.005, coloured, &[title, "t [s]", "fault J1"]);
        }
    }

    #[test]
    fn a_run_gets_its_own_figures_for_any_number_of_joints() {
        let observers = observers();
        let rec = fake(&observers, 6, 300);
        let info = FigureRun { id: "six", ..run("six", "gfxtsmc", &rec, &observers) };
        let figs = run_figures(&DecimatedRun::new(&info));
        let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["six_tracking", "six_errors", "six_torques", "six_estimation"]);
        // The joints' onsets: J1 at 1 s, J2 and J3 at 2 s; none for J4..J6.
        for (fig, lines) in figs.iter().zip([2, 1, 1, 3]) {
            assert_eq!(lines_per_panel(fig), vec![lines; 6], "{}", fig.name);
            assert_eq!(fig.size, (theme::STACKED_WIDTH, 6 * theme::PANEL_HEIGHT));
            let markers: Vec<usize> = fig.panels.iter().map(|p| p.markers.len()).collect();
            assert_eq!(markers, [1, 1, 1, 0, 0, 0], "{}", fig.name);
        }
        for fig in &figs {
            check::draw(fig, &fig.name).assert_drawn(&fig.name, 6, 0.005, 6, &["six: ", "t [s]", "_6 ["]);
        }
        let without: Vec<String> = Vec::new();
        let info = run("six", "gfxtsmc", &rec, &without);
        assert_eq!(run_figures(&DecimatedRun::new(&info)).len(), 3, "an estimation figure without observers");
    }

    #[test]
    fn writes_svg_and_png_of_the_figures_whose_runs_are_present() {
        let dir = check::temp_dir("paper");
        let observers = observers();
        let (rec, short) = (fake(&observers, 3, 300), fake(&observers, 3, 120));
        let runs = paper_runs(&rec, &short, &observers);
        let paths = render_paper_figures(&runs, &dir).expect("render");
        assert_eq!(paths.len(), 20);
        for p in &paths {
            let len = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
            assert!(len > 1000, "{} is empty or missing", p.display());
        }
        let only_ctc = render_paper_figures(&runs[..1], &dir).expect("render subset");
        let names: Vec<String> = only_ctc.iter().filter_map(|p| Some(p.file_name()?.to_str()?.to_owned())).collect();
        assert_eq!(
            names,
            ["fig04_cartesian.svg", "fig04_cartesian.png", "fig05_joint_errors.svg", "fig05_joint_errors.png", "fig06_torque_ctc.svg", "fig06_torque_ctc.png"]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
