//! The study as a flat CSV (one row per case) and as a Markdown table.

use std::fmt::Write;

use super::{Record, Study, REPORTED_OBSERVER};

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:e}"))
}

/// Per joint, a field of the reported observer's detection (`time`, `false_alarms`, `kind`).
fn detection_field(r: &Record, field: &str, joints: usize) -> Vec<serde_json::Value> {
    let v = r.detection.get(field).and_then(|v| v.as_array()).cloned().unwrap_or_default();
    (0..joints).map(|i| v.get(i).cloned().unwrap_or(serde_json::Value::Null)).collect()
}

fn plain(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::Null => String::new(),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn joints(s: &Study) -> usize {
    s.peak_torque.len()
}

/// study.csv: one row per case.
pub fn csv(s: &Study) -> String {
    let (n, w) = (joints(s), s.windows.len());
    let mut head: Vec<String> = ["controller", "case", "group", "limit_fraction", "observer_torque", "sensor_fault", "actuator_faults", "accommodation", "time_scaling", "completed", "t_end", "path_time", "slowest_speed", "stopped_at", "hold_fits"].map(String::from).to_vec();
    for i in 1..=n {
        head.extend((1..=w).map(|k| format!("tracking_rms_j{i}_w{k}")));
    }
    for f in ["torque_max", "torque_chatter", "detection_time", "detection_kind", "false_alarms", "sensor_alarm", "reconstructed"] {
        head.extend((1..=n).map(|i| format!("{f}_j{i}")));
    }
    let mut out = head.join(",") + "\n";
    for r in &s.cases {
        let mut row = vec![
            r.controller.clone(),
            r.case.clone(),
            r.group.to_string(),
            opt(r.limit_fraction),
            r.observer_torque.clone(),
            r.sensor_fault.clone().unwrap_or_default(),
            r.actuator_faults.to_string(),
            r.accommodation.to_string(),
            r.time_scaling.to_string(),
            r.completed.to_string(),
            format!("{:e}", r.t_end),
            opt(r.scaling.map(|s| s.path_time)),
            opt(r.scaling.map(|s| s.slowest_speed)),
            opt(r.scaling.and_then(|s| s.stopped_at)),
            r.scaling.map_or(String::new(), |s| s.hold_fits.to_string()),
        ];
        for j in &r.tracking_rms {
            row.extend((0..w).map(|k| opt(j.get(k).copied().flatten())));
        }
        row.extend(r.torque_max.iter().map(|v| format!("{v:e}")));
        row.extend(r.torque_chatter.iter().map(|v| format!("{v:e}")));
        for f in ["time", "kind", "false_alarms"] {
            row.extend(detection_field(r, f, n).iter().map(plain));
        }
        row.extend(r.sensor_alarm.iter().map(|t| opt(*t)));
        row.extend(r.reconstructed.iter().map(|c| c.map_or("", |c| c.name()).to_string()));
        out += &(row.join(",") + "\n");
    }
    out
}

/// Detection per joint: the time and, where the diagnosis gives one, the kind.
fn detection_cell(r: &Record, n: usize) -> String {
    let (t, k) = (detection_field(r, "time", n), detection_field(r, "kind", n));
    t.iter()
        .zip(&k)
        .map(|(t, k)| match (t.as_f64(), k.as_str()) {
            (Some(t), Some(k)) => format!("{t:.2} {k}"),
            (Some(t), None) => format!("{t:.2}"),
            (None, Some(k)) => format!("- {k}"),
            (None, None) => "-".into(),
        })
        .collect::<Vec<_>>()
        .join(" / ")
}

/// study.md: the tables of the limits and the sensor faults.
pub fn markdown(s: &Study) -> String {
    let n = joints(s);
    let last = s.windows.len().saturating_sub(1);
    let win = s.windows.last().map_or(String::new(), |w| format!("{}-{} s", w[0], w[1]));
    let mut out = String::new();
    let _ = writeln!(out, "GFxTSMC peak |tau| on unlimited {}: {} N m. Tracking RMS in the last window ({win}) per joint, mrad; detection from the {REPORTED_OBSERVER} per joint (time s of the first alarm after the true onset, and the label of the joint's first alarm: `- sensor` is a joint labelled without an alarm after an onset), its false alarms per joint, the first alarm of the sensor-consistency residual per joint, and the channels the accommodation reconstructed per joint (cases `accommodated-*`). Cases `scaled-*` slow the reference to the limits: how far along its path it got, when it stopped; their errors are against that reference.\n", s.scenario, s.peak_torque.iter().map(|p| format!("{p:.1}")).collect::<Vec<_>>().join(" / "));
    let _ = writeln!(out, "| controller | case | completed | e RMS (mrad) | max abs tau (N m) | chatter (N m) | detection | false alarms | sensor alarm (s) | reconstructed |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for r in &s.cases {
        let e = r.tracking_rms.iter().map(|j| j.get(last).copied().flatten().map_or("-".into(), |v| format!("{:.3}", 1e3 * v))).collect::<Vec<_>>().join(" / ");
        let tau = r.torque_max.iter().map(|v| format!("{v:.0}")).collect::<Vec<_>>().join(" / ");
        let chat = r.torque_chatter.iter().map(|v| format!("{v:.2}")).collect::<Vec<_>>().join(" / ");
        let fa = detection_field(r, "false_alarms", n).iter().map(plain).collect::<Vec<_>>().join(" / ");
        let mut done = if r.completed { "yes".to_string() } else { format!("no ({:.2} s)", r.t_end) };
        if let Some(ts) = r.scaling {
            let stop = ts.stopped_at.map_or(String::new(), |t| format!(", stopped at {t:.2} s{}", if ts.hold_fits { "" } else { ", hold over the limits" }));
            done += &format!(" (path {:.2} s{stop})", ts.path_time);
        }
        let sensor = r.sensor_alarm.iter().map(|t| t.map_or("-".into(), |t| format!("{t:.3}"))).collect::<Vec<_>>().join(" / ");
        let rec = r.reconstructed.iter().map(|c| c.map_or("-", |c| c.name())).collect::<Vec<_>>().join(" / ");
        let _ = writeln!(out, "| {} | {} | {done} | {e} | {tau} | {chat} | {} | {fa} | {sensor} | {rec} |", r.controller, r.case, detection_cell(r, n));
    }
    out
}
