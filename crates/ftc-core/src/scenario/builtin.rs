//! The paper's scenarios of section 5 (SPEC section 2).

use std::f64::consts::{FRAC_PI_2, PI};

use super::*;
use super::derive::{fault, paper_additive_terms};
use crate::fault::{FaultKind, TrigTerm};

fn trig(sin: f64, cos: f64, omega: f64) -> TrigTerm {
    TrigTerm { sin, cos, omega }
}


fn joint1_fault() -> Fault {
    let signal = TrigSeries { offset: 0.0, terms: paper_additive_terms() };
    fault(1, 10.0, FaultKind::Additive { signal })
}

impl Scenario {
    /// The built-in scenario of that name, or None.
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "paper-fault" => Some(Self::paper_fault()),
            "paper-lumped" => Some(Self::paper_lumped()),
            "paper-fault-literal" => Some(Self::paper_fault_literal()),
            "paper-fault-rtb" => Some(Self::paper_fault_rtb()),
            "puma560-6dof-fault" => Some(Self::puma560_6dof_fault()),
            "panda-fault" => Self::paper_fault_on_builtin("panda-fault", "paper-fault carried to the 7-joint Panda: reference in its joint ranges, additive fault in N m", "panda"),
            "puma560-ranged-fault" => Self::paper_fault_on_builtin("puma560-ranged-fault", "paper-fault carried to the 6-joint Puma560 by panda-fault's rules: reference in its joint ranges", "puma560"),
            _ => None,
        }
    }

    fn paper_base(name: &str, description: &str, faults: Vec<Fault>, threshold: f64) -> Self {
        Self {
            name: name.into(),
            description: description.into(),
            windows: vec![[0.0, 10.0], [10.0, 20.0], [20.0, 40.0]],
            torque_limit: None,
            torque_rate_limit: None,
            robot: RobotSpec { builtin: Some("puma560-akb".into()), dh: None, urdf: None, mjcf: None, tip_link: None, branches: None, lock: vec![] },
            run: RunChoice { controller: "gfxtsmc".into(), observer: Some("fxtsosmo".into()), monitors: vec!["fxtsmo".into()] },
            trajectory: TrajectorySpec::Harmonic {
                omega: PI / 5.0,
                joints: vec![
                    HarmonicJoint { cos_amp: 1.0, sin_amp: 0.0, phase: 0.0, offset: -1.0 },
                    HarmonicJoint { cos_amp: 1.0, sin_amp: 0.0, phase: FRAC_PI_2, offset: 0.0 },
                    HarmonicJoint { cos_amp: 0.0, sin_amp: 1.0, phase: FRAC_PI_2, offset: -1.0 },
                ],
            },
            initial: InitialState { position_offset: vec![0.1, -0.1, 0.1], velocity: vec![0.0; PAPER_JOINTS] },
            timing: Timing::default(),
            guard: DivergenceGuard::default(),
            faults,
            sensor_faults: vec![],
            friction: None,
            disturbance: None,
            noise: None,
            plant: None,
            uncertainty: None,
            observers: ObserverConfig::default(),
            controllers: ControllerConfig::default(),
            detection: DetectionConfig { threshold: vec![threshold; PAPER_JOINTS], dwell: 0.02, identification_window: default_identification_window(), identification_nuisance_window: default_identification_nuisance_window(), identification_error_probability: default_identification_error_probability(), identification_correlation_time: default_identification_correlation_time(), identification_settle: default_identification_settle(), sensor_window: default_sensor_window(), sensor_threshold: default_sensor_threshold(), threshold_mode: ThresholdMode::Fixed, domain: DetectionDomain::Acceleration },
            online: OnlineConfig::default(),
            // (60) leaves the PUMA 560's joint ranges on joints 2 and 3 (q2_d up to 1 rad
            // against 0.785, q3_d down to -2 rad against -0.785, AKB angles); the paper does not
            // consider output constraints (its section 6), so its scenarios run and report them.
            joint_limits: JointLimitsConfig { reference: ReferenceCheck::Allow },
            outputs: Outputs::default(),
        }
    }

    /// (59): additive fault on joint 1, loss of effectiveness on joints 2 and 3.
    pub fn paper_fault() -> Self {
        let faults = vec![
            joint1_fault(),
            fault(2, 20.0, FaultKind::LossOfEffectiveness { c: 0.5 }),
            fault(3, 20.0, FaultKind::LossOfEffectiveness { c: 0.35 }),
        ];
        Self::paper_base("paper-fault", "Faults (59), no friction, no disturbance (paper Figs. 2-8)", faults, 2.0)
    }

    /// (59) with -c tau added to the acceleration as (1) prints it (SPEC erratum): diverges.
    pub fn paper_fault_literal() -> Self {
        let faults = vec![
            joint1_fault(),
            fault(2, 20.0, FaultKind::LiteralTorqueProportional { c: 0.5 }),
            fault(3, 20.0, FaultKind::LiteralTorqueProportional { c: 0.35 }),
        ];
        Self::paper_base("paper-fault-literal", "Faults (59) read literally as accelerations -c tau; expected to diverge near 20.2-20.7 s", faults, 2.0)
    }

    /// `paper-fault` on the Robotics Toolbox `Puma560` (rigid-body engine) with the wrist locked
    /// at 0: the same physical motion in RTB's angles, `q_rtb = q_akb - (0, pi, pi)` (SPEC
    /// section 1). RTB's inertial parameters differ from AKB's (motor inertia most), so the
    /// numbers differ from `paper-fault`'s.
    pub fn paper_fault_rtb() -> Self {
        let mut s = Self::paper_fault();
        s.name = "paper-fault-rtb".into();
        s.description = "paper-fault on the Robotics Toolbox Puma560, wrist locked at 0, same physical motion in RTB angles".into();
        s.robot = RobotSpec { builtin: Some("puma560".into()), dh: None, urdf: None, mjcf: None, tip_link: None, branches: None, lock: vec![(4, 0.0), (5, 0.0), (6, 0.0)] };
        if let TrajectorySpec::Harmonic { joints, .. } = &mut s.trajectory {
            joints[1].offset -= PI;
            joints[2].offset -= PI;
        }
        s
    }

    /// All six joints of the Robotics Toolbox `Puma560`: the arm follows `paper-fault-rtb`'s
    /// motion and faults, the wrist swings 0.3 rad about q5 = 0.5 (away from the q5 = 0 wrist
    /// singularity).
    pub fn puma560_6dof_fault() -> Self {
        let mut s = Self::paper_fault_rtb();
        s.name = "puma560-6dof-fault".into();
        s.description = "Six-joint Robotics Toolbox Puma560: paper-fault's arm motion and faults, wrist joints moving".into();
        s.robot.lock.clear();
        if let TrajectorySpec::Harmonic { joints, .. } = &mut s.trajectory {
            joints.push(HarmonicJoint { cos_amp: 0.3, sin_amp: 0.0, phase: 0.0, offset: -0.3 });
            joints.push(HarmonicJoint { cos_amp: 0.3, sin_amp: 0.0, phase: FRAC_PI_2, offset: 0.5 });
            joints.push(HarmonicJoint { cos_amp: 0.0, sin_amp: 0.3, phase: 0.0, offset: 0.0 });
        }
        s.initial = InitialState { position_offset: vec![0.1, -0.1, 0.1, 0.05, -0.05, 0.05], velocity: vec![0.0; 6] };
        s.detection.threshold = vec![2.0; 6];
        s
    }

    /// (61)-(63): friction, disturbance and 70 % loss of effectiveness on every joint.
    pub fn paper_lumped() -> Self {
        let faults = (1..=PAPER_JOINTS).map(|j| fault(j, if j == 1 { 10.0 } else { 20.0 }, FaultKind::LossOfEffectiveness { c: 0.7 })).collect();
        let mut s = Self::paper_base("paper-lumped", "Friction (61), disturbance (62), faults (63) (paper Figs. 9-10)", faults, 5.0);
        let fr = |viscous, position_amplitude, position_frequency, position_joint, velocity_sine| FrictionTerm { viscous, position_amplitude, position_frequency, position_joint, velocity_sine };
        s.friction = Some(vec![fr(1.5, 1.0, 3.0, 1, 1.5), fr(1.5, -2.0, 2.0, 1, 1.3), fr(-1.2, -2.0, 1.0, 3, 1.13)]);
        // sin t cos t = sin(2t)/2 and cos^2 t = (1 + cos 2t)/2.
        s.disturbance = Some(vec![
            TrigSeries { offset: 0.0, terms: vec![trig(0.0, 2.4, 1.0), trig(0.75, 0.0, 2.0)] },
            TrigSeries { offset: 0.75, terms: vec![trig(0.0, 0.75, 2.0), trig(0.0, 3.0, 1.0)] },
            TrigSeries { offset: 0.0, terms: vec![trig(2.5, 0.0, 1.0), trig(-1.1, 0.0, 2.0)] },
        ]);
        s
    }
}
