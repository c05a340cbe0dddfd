//! Workspace for the dynamic-size path: allocated once per model by
//! [`Data::new`], then reused by every call so none allocates. Kept apart
//! from the model (as Pinocchio's `Data`) so one immutable model can be
//! shared while each thread computes in its own workspace.

use nalgebra::{DMatrix, DVector};

use crate::model::Model;
use crate::spatial::{Force, Inertia, Iso};

/// Scratch space and results of the dynamic-size algorithms on one model:
/// joint transforms, spatial forces, composite inertias, and the last
/// `tau`, `M`, `qdd` and Jacobian computed (the algorithms return references
/// into it). Made for a model by [`Data::new`]; using it with a model of
/// another size panics.
#[derive(Clone, Debug)]
pub struct Data {
    pub(crate) xs: Vec<Iso>,
    pub(crate) f: Vec<Force>,
    pub(crate) ic: Vec<Inertia>,
    pub(crate) tau: DVector<f64>,
    pub(crate) bias: DVector<f64>,
    pub(crate) qdd: DVector<f64>,
    pub(crate) m: DMatrix<f64>,
    pub(crate) jac: DMatrix<f64>,
}

impl Data {
    /// A workspace sized for `model` (its number of joints).
    pub fn new(model: &Model) -> Data {
        let n = model.dof();
        Data {
            xs: vec![Iso::IDENTITY; n],
            f: vec![Force::ZERO; n],
            ic: vec![Inertia::ZERO; n],
            tau: DVector::zeros(n),
            bias: DVector::zeros(n),
            qdd: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            jac: DMatrix::zeros(6, n),
        }
    }

    pub(crate) fn check(&self, model: &Model) {
        assert_eq!(self.xs.len(), model.dof(), "Data was made for a {}-joint model; '{}' has {}", self.xs.len(), model.name(), model.dof());
    }
}
