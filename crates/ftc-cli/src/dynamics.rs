//! `ftc dynamics`: JSON lines in, JSON lines out, for scripts that inspect the model.

use std::io::{BufRead, Write};

use ftc_core::robot::{Puma560Akb, RobotModel};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub const ROBOTS: [&str; 1] = ["puma560-akb"];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Query {
    q: Vec<f64>,
    #[serde(default)]
    qd: Option<Vec<f64>>,
    #[serde(default)]
    qdd: Option<Vec<f64>>,
}

#[derive(Serialize)]
struct Answer {
    #[serde(rename = "M")]
    m: [[f64; 3]; 3],
    cqd: [f64; 3],
    #[serde(rename = "G")]
    g: [f64; 3],
    tau: [f64; 3],
}

fn vector(line: usize, field: &str, v: Option<Vec<f64>>) -> Result<Vector3<f64>, String> {
    let v = v.unwrap_or_else(|| vec![0.0; 3]);
    if v.len() != 3 {
        return Err(format!("line {line}: \"{field}\" has {} values; the model has 3 joints", v.len()));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("line {line}: \"{field}\" holds {x}; values must be finite"));
    }
    Ok(Vector3::from_column_slice(&v))
}

pub fn serve(robot: &str) -> Result<(), String> {
    if !ROBOTS.contains(&robot) {
        return Err(format!("unknown robot '{robot}'; valid names: {}", ROBOTS.join(", ")));
    }
    let model = Puma560Akb::new();
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    for (i, line) in stdin.lock().lines().enumerate() {
        let n = i + 1;
        let line = line.map_err(|e| format!("line {n}: cannot read stdin: {e}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let query: Query = serde_json::from_str(&line).map_err(|e| format!("line {n}: expected {{\"q\":[3 numbers],\"qd\":[..],\"qdd\":[..]}}: {e}"))?;
        let q = vector(n, "q", Some(query.q))?;
        let qd = vector(n, "qd", query.qd)?;
        let qdd = vector(n, "qdd", query.qdd)?;
        let d = model.dynamics(&q, &qd);
        let tau = d.m * qdd + d.cqd + d.g;
        let answer = Answer { m: std::array::from_fn(|r| std::array::from_fn(|c| d.m[(r, c)])), cqd: d.cqd.into(), g: d.g.into(), tau: tau.into() };
        let text = serde_json::to_string(&answer).map_err(|e| e.to_string())?;
        writeln!(out, "{text}").map_err(|e| format!("cannot write stdout: {e}"))?;
    }
    out.flush().map_err(|e| format!("cannot write stdout: {e}"))
}
