//! Output constraints before a run: the reference q_d(t), at the run's sample times, against the
//! robot model's joint ranges (qlim).

use super::*;
use crate::robot::range_excess;
use crate::trajectory::Trajectory;

impl Scenario {
    /// Every joint whose reference leaves its qlim, with the worst sample, unless
    /// `joint_limits.reference = "allow"`. Joints without a qlim are not checked.
    pub fn check_reference_limits<const M: usize>(&self, qlim: &[Option<[f64; 2]>; M]) -> Result<(), ScenarioError> {
        if self.joint_limits.reference == ReferenceCheck::Allow {
            return Ok(());
        }
        let trajectory = self.trajectory::<M>();
        let h = self.timing.sample_period;
        // Per joint: worst excess, q_d there, t there.
        let mut worst = [(0.0f64, 0.0f64, 0.0f64); M];
        for k in 0..=self.timing.intervals() {
            let t = k as f64 * h;
            let q = trajectory.at(t).q;
            for (i, lim) in qlim.iter().enumerate() {
                if let Some(lim) = lim {
                    let x = range_excess(q[i], *lim);
                    if x > worst[i].0 {
                        worst[i] = (x, q[i], t);
                    }
                }
            }
        }
        let errors: Vec<FieldError> = (0..M)
            .filter(|&i| worst[i].0 > 0.0)
            .map(|i| {
                let ([lo, hi], (x, q, t)) = (qlim[i].unwrap_or_default(), worst[i]);
                FieldError {
                    field: format!("trajectory (joint {})", i + 1),
                    value: format!("{q:.4} rad (q_d{} at t = {t:.3} s)", i + 1),
                    allowed: format!("must stay in the robot model's qlim [{lo:.4}, {hi:.4}] rad (worst excess {x:.4} rad); set joint_limits.reference = \"allow\" to run anyway"),
                }
            })
            .collect();
        if errors.is_empty() {
            Ok(())
        } else {
            Err(ScenarioError::Invalid { scenario: self.name.clone(), errors })
        }
    }
}
