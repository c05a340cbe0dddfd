//! Actuation delay: the plant receives the command of `d` samples before (a bus, a drive's
//! own loop), while the controller and observers believe their command acts at once.

use std::collections::VecDeque;

use nalgebra::{SVector, Vector3};

use super::Plant;
use crate::state::JointState;

/// `tau_applied(k) = tau(k - d)`; zero torque before the first command arrives (the drives
/// have received nothing yet). With `d = 0` every call passes straight through.
pub struct ActuationDelay<P, const N: usize> {
    inner: P,
    samples: usize,
    queue: VecDeque<SVector<f64, N>>,
}

impl<P: Plant<N>, const N: usize> ActuationDelay<P, N> {
    /// `inner` fed the command of `samples` samples before.
    pub fn new(inner: P, samples: usize) -> Self {
        // One more than the delay, so the push before each pop never reallocates in the loop.
        let mut queue = VecDeque::with_capacity(samples + 1);
        queue.extend(std::iter::repeat_n(SVector::zeros(), samples));
        Self {
            inner,
            samples,
            queue,
        }
    }

    /// The delayed plant.
    pub fn inner(&self) -> &P {
        &self.inner
    }

    fn applied(&self, tau: &SVector<f64, N>) -> SVector<f64, N> {
        self.queue.front().copied().unwrap_or(*tau)
    }
}

impl<P: Plant<N>, const N: usize> Plant<N> for ActuationDelay<P, N> {
    fn reset(&mut self) {
        self.queue.clear();
        self.queue
            .extend(std::iter::repeat_n(SVector::zeros(), self.samples));
        self.inner.reset();
    }

    #[inline]
    fn advance(
        &mut self,
        t: f64,
        x: &JointState<N>,
        tau: &SVector<f64, N>,
        h: f64,
        substeps: usize,
    ) -> (JointState<N>, SVector<f64, N>) {
        if self.samples == 0 {
            return self.inner.advance(t, x, tau, h, substeps);
        }
        self.queue.push_back(*tau);
        let applied = self.queue.pop_front().unwrap_or(*tau);
        self.inner.advance(t, x, &applied, h, substeps)
    }

    fn acceleration(&self, t: f64, x: &JointState<N>, tau: &SVector<f64, N>) -> SVector<f64, N> {
        self.inner.acceleration(t, x, &self.applied(tau))
    }

    fn tool_position(&self, q: &SVector<f64, N>) -> Vector3<f64> {
        self.inner.tool_position(q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Records the torque it was given; the state is the sample count.
    struct Probe(Vec<f64>);

    impl Plant<1> for Probe {
        fn advance(
            &mut self,
            _: f64,
            x: &JointState<1>,
            tau: &SVector<f64, 1>,
            _: f64,
            _: usize,
        ) -> (JointState<1>, SVector<f64, 1>) {
            self.0.push(tau[0]);
            (*x, *tau)
        }
        fn acceleration(
            &self,
            _: f64,
            _: &JointState<1>,
            tau: &SVector<f64, 1>,
        ) -> SVector<f64, 1> {
            *tau
        }
        fn tool_position(&self, _: &SVector<f64, 1>) -> Vector3<f64> {
            Vector3::zeros()
        }
    }

    fn drive(d: usize) -> (Vec<f64>, f64) {
        let mut p = ActuationDelay::new(Probe(vec![]), d);
        let x = JointState {
            q: SVector::zeros(),
            qd: SVector::zeros(),
        };
        p.advance(0.0, &x, &SVector::repeat(9.0), 1e-3, 1);
        p.reset();
        for k in 1..=5 {
            p.advance(0.0, &x, &SVector::repeat(k as f64), 1e-3, 1);
        }
        let last = p.acceleration(0.0, &x, &SVector::repeat(6.0))[0];
        (p.inner.0[1..].to_vec(), last)
    }

    #[test]
    fn the_plant_gets_the_command_of_d_samples_before_and_reset_forgets() {
        assert_eq!(drive(0), (vec![1.0, 2.0, 3.0, 4.0, 5.0], 6.0));
        assert_eq!(drive(1), (vec![0.0, 1.0, 2.0, 3.0, 4.0], 5.0));
        assert_eq!(drive(3), (vec![0.0, 0.0, 0.0, 1.0, 2.0], 3.0));
    }
}
