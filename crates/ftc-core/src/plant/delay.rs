//! Actuation delay: the plant receives the command of `d` samples before (a bus, a drive's
//! own loop), while the controller and observers believe their command acts at once. The
//! queue is part of a run's state (the closed loop's checkpoint), so a delayed run continues
//! from a copy and advances in lockstep like any other.

use std::collections::VecDeque;

use nalgebra::SVector;

/// `tau_applied(k) = tau(k - d)`; zero torque before the first command arrives (the drives
/// have received nothing yet). With `d = 0` every command passes straight through.
#[derive(Clone, Debug, PartialEq)]
pub struct DelayLine<const N: usize> {
    samples: usize,
    queue: VecDeque<SVector<f64, N>>,
}

impl<const N: usize> DelayLine<N> {
    /// A line of `samples` samples, holding zeros.
    pub fn new(samples: usize) -> Self {
        // One more than the delay, so the push before each pop never reallocates in the loop.
        let mut queue = VecDeque::with_capacity(samples + 1);
        queue.extend(std::iter::repeat_n(SVector::zeros(), samples));
        Self { samples, queue }
    }

    /// The delay, samples.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Sends `tau`; returns the command that reaches the plant over this sample.
    #[inline]
    pub fn send(&mut self, tau: &SVector<f64, N>) -> SVector<f64, N> {
        if self.samples == 0 {
            return *tau;
        }
        self.queue.push_back(*tau);
        self.queue.pop_front().unwrap_or(*tau)
    }

    /// What would reach the plant if `tau` were sent now, without sending it (the last
    /// sample's q'', after which nothing moves).
    pub fn peek(&self, tau: &SVector<f64, N>) -> SVector<f64, N> {
        self.queue.front().copied().unwrap_or(*tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(d: usize) -> (Vec<f64>, f64) {
        let mut line = DelayLine::<1>::new(d);
        line.send(&SVector::repeat(9.0));
        let mut line = DelayLine::<1>::new(d);
        let sent = (1..=5).map(|k| line.send(&SVector::repeat(k as f64))[0]).collect();
        (sent, line.peek(&SVector::repeat(6.0))[0])
    }

    #[test]
    fn the_plant_gets_the_command_of_d_samples_before() {
        assert_eq!(drive(0), (vec![1.0, 2.0, 3.0, 4.0, 5.0], 6.0));
        assert_eq!(drive(1), (vec![0.0, 1.0, 2.0, 3.0, 4.0], 5.0));
        assert_eq!(drive(3), (vec![0.0, 0.0, 0.0, 1.0, 2.0], 3.0));
    }
}
