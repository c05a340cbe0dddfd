//! The sweep's result table: one row per case, the varied values and the metrics of each run,
//! written as CSV (and parsed back, for --resume and merging shards).

use ftc_core::metrics::RunMetrics;

/// A column's name in results.parquet: the CSV's, with every character outside [A-Za-z0-9_]
/// replaced by `_` (Parquet tools choke on dots in names).
pub fn column_name(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect()
}

/// Column layout, fixed by the base scenario (joints, windows, observers) and the axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The varied key paths, in the sweep file's order.
    pub axes: Vec<String>,
    /// The metric columns, in order.
    pub metrics: Vec<String>,
    dof: usize,
    windows: usize,
    observers: Vec<String>,
}

/// One case's results; `metrics` follows `Layout::metrics`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The case's index in the sweep.
    pub index: usize,
    /// One value per axis.
    pub values: Vec<f64>,
    /// Whether the run reached its end (None: it could not be built).
    pub completed: Option<bool>,
    /// Time of its last sample, s.
    pub t_end: Option<f64>,
    /// One value per metric column (None: not reached or absent).
    pub metrics: Vec<Option<f64>>,
    /// Why the run stopped or failed.
    pub error: Option<String>,
}

impl Layout {
    /// The columns for these axes, joints, windows and observers.
    pub fn new(axes: Vec<String>, dof: usize, windows: usize, observers: Vec<String>) -> Self {
        let mut m = Vec::new();
        for w in 1..=windows {
            m.push(format!("tracking_rms_mean_w{w}"));
        }
        for kind in ["tracking_rms", "tracking_max"] {
            for j in 1..=dof {
                for w in 1..=windows {
                    m.push(format!("{kind}_j{j}_w{w}"));
                }
            }
        }
        for w in 1..=windows {
            m.push(format!("cartesian_rms_w{w}"));
        }
        for o in &observers {
            for j in 1..=dof {
                for w in 1..=windows {
                    m.push(format!("estimation_rms_{o}_j{j}_w{w}"));
                }
            }
        }
        for kind in ["torque_rms", "torque_max", "torque_chatter"] {
            for j in 1..=dof {
                m.push(format!("{kind}_j{j}"));
            }
        }
        for o in &observers {
            for kind in ["detection_time", "false_alarms"] {
                for j in 1..=dof {
                    m.push(format!("{kind}_{o}_j{j}"));
                }
            }
        }
        Self { axes, metrics: m, dof, windows, observers }
    }

    /// The CSV header line (no newline).
    pub fn header(&self) -> String {
        let mut h = vec!["case".to_string()];
        h.extend(self.axes.iter().cloned());
        h.extend(["completed".to_string(), "t_end".to_string()]);
        h.extend(self.metrics.iter().cloned());
        h.push("error".into());
        h.join(",")
    }

    /// Metric values in column order; None where a window was not reached or a value is absent.
    pub fn metric_values(&self, m: &RunMetrics) -> Vec<Option<f64>> {
        let cell = |v: &Vec<Vec<Option<f64>>>, j: usize, w: usize| v.get(j).and_then(|r| r.get(w)).copied().flatten();
        let mut out = Vec::with_capacity(self.metrics.len());
        for w in 0..self.windows {
            let vals: Option<Vec<f64>> = (0..self.dof).map(|j| cell(&m.tracking_rms, j, w)).collect();
            out.push(vals.map(|v| v.iter().sum::<f64>() / v.len().max(1) as f64));
        }
        for v in [&m.tracking_rms, &m.tracking_max] {
            for j in 0..self.dof {
                for w in 0..self.windows {
                    out.push(cell(v, j, w));
                }
            }
        }
        for w in 0..self.windows {
            out.push(m.cartesian_rms.get(w).copied().flatten());
        }
        for o in &self.observers {
            let e = m.estimation_rms.get(o);
            for j in 0..self.dof {
                for w in 0..self.windows {
                    out.push(e.and_then(|e| cell(e, j, w)));
                }
            }
        }
        for v in [&m.torque_rms, &m.torque_max, &m.torque_chatter] {
            for j in 0..self.dof {
                out.push(v.get(j).copied());
            }
        }
        for o in &self.observers {
            let d = m.detection.get(o);
            for j in 0..self.dof {
                out.push(d.and_then(|d| d.time.get(j).copied().flatten()));
            }
            for j in 0..self.dof {
                out.push(d.and_then(|d| d.false_alarms.get(j).map(|&n| n as f64)));
            }
        }
        out
    }

    /// One row as a CSV line (no newline); the error cell is kept free of separators.
    pub fn format(&self, r: &Row) -> String {
        let mut b = ryu::Buffer::new();
        let mut f = |v: Option<f64>| v.map_or(String::new(), |x| b.format(x).to_string());
        let mut cells = vec![r.index.to_string()];
        cells.extend(r.values.iter().map(|v| f(Some(*v))));
        cells.push(r.completed.map_or(String::new(), |c| c.to_string()));
        cells.push(f(r.t_end));
        cells.extend(r.metrics.iter().map(|v| f(*v)));
        // The error is the last cell and kept free of separators, so lines split plainly.
        cells.push(r.error.as_deref().map_or(String::new(), |e| e.replace(['\n', '\r'], " | ").replace(',', ";").replace('"', "'")));
        cells.join(",")
    }

    /// Parses a line written by `format`; None for a truncated or foreign line.
    pub fn parse(&self, line: &str) -> Option<Row> {
        let cells: Vec<&str> = line.splitn(self.axes.len() + self.metrics.len() + 4, ',').collect();
        if cells.len() != self.axes.len() + self.metrics.len() + 4 {
            return None;
        }
        let opt = |s: &str| if s.is_empty() { Some(None) } else { s.parse::<f64>().ok().map(Some) };
        let index = cells[0].parse().ok()?;
        let a = self.axes.len();
        let values = cells[1..=a].iter().map(|s| s.parse::<f64>().ok()).collect::<Option<Vec<_>>>()?;
        let completed = match cells[a + 1] {
            "" => None,
            "true" => Some(true),
            "false" => Some(false),
            _ => return None,
        };
        let t_end = opt(cells[a + 2])?;
        let metrics = cells[a + 3..a + 3 + self.metrics.len()].iter().map(|s| opt(s)).collect::<Option<Vec<_>>>()?;
        let last = cells[a + 3 + self.metrics.len()];
        let error = (!last.is_empty()).then(|| last.to_string());
        Some(Row { index, values, completed, t_end, metrics, error })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_survive_format_and_parse() {
        let l = Layout::new(vec!["controllers.gfxtsmc.k1".into()], 3, 3, vec!["fxtsosmo".into()]);
        let r = Row { index: 7, values: vec![2.5], completed: Some(true), t_end: Some(40.0), metrics: (0..l.metrics.len()).map(|i| if i % 5 == 0 { None } else { Some(i as f64 * 0.1 + 1e-17) }).collect(), error: None };
        let line = l.format(&r);
        assert_eq!(l.parse(&line), Some(r.clone()));
        let e = Row { error: Some("bad, \"value\"\nhere".into()), completed: None, t_end: None, metrics: vec![None; l.metrics.len()], ..r };
        let back = l.parse(&l.format(&e)).unwrap();
        assert_eq!(back.error.as_deref(), Some("bad; 'value' | here"));
        assert_eq!(l.parse(&line[..line.len() / 2]), None);
        assert_eq!(l.header().split(',').count(), l.format(&e).split(',').count());
    }
}
