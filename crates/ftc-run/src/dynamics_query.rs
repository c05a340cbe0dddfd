//! Model inspection (`ftc dynamics`): one JSON line `{"q","qd","qdd"}` in, one JSON line
//! `{"M","cqd","G","tau"}` out, for scripts that inspect a model.

use ftc_core::robot::{Puma560Akb, Robot, RobotModel};
use ftc_dynamics::{Data, Model};
use nalgebra::{DVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::Error;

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
    m: Vec<Vec<f64>>,
    cqd: Vec<f64>,
    #[serde(rename = "G")]
    g: Vec<f64>,
    tau: Vec<f64>,
}

fn vector(line: usize, field: &str, v: Option<Vec<f64>>, n: usize) -> Result<Vec<f64>, Error> {
    let v = v.unwrap_or_else(|| vec![0.0; n]);
    if v.len() != n {
        return Err(Error::Input(format!("line {line}: \"{field}\" has {} values; the model has {n} joints", v.len())));
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(Error::Input(format!("line {line}: \"{field}\" holds {x}; values must be finite")));
    }
    Ok(v)
}

enum Evaluator {
    Akb(Puma560Akb),
    Engine(Model, Data),
}

impl Evaluator {
    fn dof(&self) -> usize {
        match self {
            Self::Akb(_) => 3,
            Self::Engine(m, _) => m.dof(),
        }
    }

    fn answer(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Answer {
        match self {
            Self::Akb(r) => {
                let (q, qd, qdd) = (Vector3::from_column_slice(q), Vector3::from_column_slice(qd), Vector3::from_column_slice(qdd));
                let (m, cqd, g) = r.terms(&q, &qd);
                let tau = r.inverse_dynamics(&q, &qd, &qdd);
                Answer { m: (0..3).map(|i| (0..3).map(|j| m[(i, j)]).collect()).collect(), cqd: cqd.as_slice().to_vec(), g: g.as_slice().to_vec(), tau: tau.as_slice().to_vec() }
            }
            Self::Engine(model, data) => {
                let n = model.dof();
                let (q, qd, qdd) = (DVector::from_column_slice(q), DVector::from_column_slice(qd), DVector::from_column_slice(qdd));
                let m = model.mass_matrix(data, &q).clone();
                let cqd = model.coriolis(data, &q, &qd).as_slice().to_vec();
                let g = model.gravity(data, &q).as_slice().to_vec();
                let tau = model.rnea(data, &q, &qd, &qdd).as_slice().to_vec();
                Answer { m: (0..n).map(|i| (0..n).map(|j| m[(i, j)]).collect()).collect(), cqd, g, tau }
            }
        }
    }
}

/// Answers queries about one robot's dynamics.
pub struct DynamicsQuery {
    eval: Evaluator,
}

impl DynamicsQuery {
    /// Queries of `robot` (the closed form, or the engine's model with a workspace).
    pub fn new(robot: Robot) -> Self {
        let eval = match robot {
            Robot::ClosedFormAkb => Evaluator::Akb(Puma560Akb::new()),
            Robot::RigidBody(m) => {
                let d = Data::new(&m);
                Evaluator::Engine(m, d)
            }
        };
        Self { eval }
    }

    /// The answer to line `k` (1-based) of the input, without newline; None for a blank line.
    pub fn answer(&mut self, k: usize, line: &str) -> Result<Option<String>, Error> {
        if line.trim().is_empty() {
            return Ok(None);
        }
        let n = self.eval.dof();
        let query: Query = serde_json::from_str(line).map_err(|e| Error::Input(format!("line {k}: expected {{\"q\":[{n} numbers],\"qd\":[..],\"qdd\":[..]}}: {e}")))?;
        let q = vector(k, "q", Some(query.q), n)?;
        let qd = vector(k, "qd", query.qd, n)?;
        let qdd = vector(k, "qdd", query.qdd, n)?;
        serde_json::to_string(&self.eval.answer(&q, &qd, &qdd)).map(Some).map_err(|e| Error::Input(e.to_string()))
    }
}
