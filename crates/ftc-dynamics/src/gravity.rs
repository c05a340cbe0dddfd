//! Gravity torque `G(q) = dV/dq`, the term gravity-compensating controllers
//! need alone: RNEA with `qd = qdd = 0` (velocity and acceleration terms
//! compiled out), i.e. the torque that holds the arm still.

use nalgebra::{DVector, SVector};

use crate::data::Data;
use crate::model::{FixedModel, Model};
use crate::rnea::fixed_run;

impl<const N: usize> FixedModel<N> {
    /// Gravity torque `G(q)` (N m or N): what holds the arm still at `q`.
    pub fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N> {
        fixed_run::<N, false, false>(self, q, &[], &[], &self.gravity)
    }
}

impl Model {
    /// Gravity torque `G(q)` into `data` (see [`FixedModel::gravity`]).
    pub fn gravity<'d>(&self, data: &'d mut Data, q: &DVector<f64>) -> &'d DVector<f64> {
        self.run::<false, false>(data, q, &[], &[], self.gravity)
    }
}
