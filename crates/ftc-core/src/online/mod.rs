//! The online fault-tolerant block: reference, driving observer, monitors, detector,
//! identification, controller and torque limits behind one `step(t, q, q')` per control period.
//!
//! This is what a robot's control thread, a co-simulation or ftc's own closed loop calls; the
//! simulator is only one of its users (`sim::advance` drives the plant with it). It holds no
//! plant and no faults. A step does, in the order of SPEC section 3: check the measurement
//! (and, with the accommodation on, replace a channel the sensor residual declared bad by its
//! reconstruction, `accommodation`); reference at t; nominal M and C q' + G at the
//! measurement; the controller's torque from the driving observer's current compensation;
//! clip to the torque and rate limits; the diagnosis at t (estimates, gains, alarms,
//! identification, the sensor-consistency residual and each alarm's actuator / sensor label);
//! then every observer advances over [t, t + h]
//! with the measured q' and this torque held (the applied one unless `observer_torque` says
//! otherwise), ready for the next step at t + h. The block measures its own clock (`clock`):
//! a step that comes late first catches the observers up, one that comes early advances them
//! less at its end, and repeated, backward or jumping sample times are refused with their own
//! [`Status`].
//! Fixed N, no allocation, no lock, no print, no panic; never a non-finite torque.

mod accommodation;
mod clock;
mod input_limits;
mod status;
mod time_scaling;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

pub use accommodation::{AccommodationParams, JointReconstruction, ReconstructedChannel, SensorAccommodation, SensorAccommodationMode};
pub use clock::{DEFAULT_MAX_CLOCK_GAP, JITTER, MAX_CLOCK_GAP_LIMIT, REGULAR};
pub use input_limits::{AntiWindup, InputLimits, ObserverTorque};
pub use status::{SafeOutput, Status, StepError};
pub use time_scaling::{DynamicTimeScaling, ScalingState, TimeScalingMode, TimeScalingParams};

use crate::control::{Controller, Reference};
use crate::observer::{classify, AlarmKind, DetectionDomain, FaultDetector, FaultIdentifier, FilteredResidualBound, HealthyResidualBound, IdentifiedKind, JointIdentification, Observer, ObserverInput, SensorConsistencyMonitor};
use crate::robot::{DynamicsTerms, RobotModel};
use crate::state::{DivergenceGuard, JointState};
use crate::trajectory::{AnyTrajectory, Trajectory};

/// Whether an observer's compensation drives the controller or it only watches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Its compensation is what the controller subtracts.
    Driver,
    /// It only diagnoses.
    Monitor,
}

/// What one observer says after a step, at the step's sample time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverDiagnosis<const N: usize> {
    /// Omega_hat, rad/s^2.
    pub estimate: SVector<f64, N>,
    /// What the observer's own detector tests, in its `residual_unit` (Omega_hat for the
    /// sliding-mode observers, the momentum residual r in N m for the momentum observer).
    pub residual: SVector<f64, N>,
    /// The adaptive gain k(t) of (26).
    pub gain: SVector<f64, N>,
    /// The bound of a healthy `residual` at this step, in its unit, from the scenario's
    /// `[uncertainty]` (zero without one; `observer::healthy_bound`). The detector adds it to
    /// its threshold when `detection.threshold_mode = "adaptive"`.
    pub residual_bound: SVector<f64, N>,
    /// The detector's alarms (Remark 3).
    pub alarm: [bool; N],
    /// Joints whose alarm rose at this step.
    pub raised: [bool; N],
    /// The fault identification per joint.
    pub identification: [JointIdentification; N],
    /// The loss statistic per joint, alarm or not (`FaultIdentifier::loss_statistic`: the t
    /// statistic of the window's loss fit): a detector's statistic beside the residual.
    pub loss_statistic: SVector<f64, N>,
    /// Each joint's alarm attributed to an actuator or a sensor fault (`observer::classify`).
    pub kind: [Option<AlarmKind>; N],
}

impl<const N: usize> Default for ObserverDiagnosis<N> {
    fn default() -> Self {
        Self { estimate: SVector::zeros(), residual: SVector::zeros(), residual_bound: SVector::zeros(), gain: SVector::zeros(), alarm: [false; N], raised: [false; N], identification: [JointIdentification::default(); N], loss_statistic: SVector::zeros(), kind: [None; N] }
    }
}

/// An observer with its detector and identifier.
pub struct ObserverSlot<const N: usize> {
    /// The observer.
    pub observer: Box<dyn Observer<N>>,
    /// Thresholds its estimate.
    pub detector: FaultDetector<N>,
    /// Identifies the faults its detector flags.
    pub identifier: FaultIdentifier<N>,
    /// Driver or monitor.
    pub role: Role,
    diagnosis: ObserverDiagnosis<N>,
    /// When each joint's alarm first rose since the reset.
    first_alarm: [Option<f64>; N],
    /// The healthy bound with the delay's response through the observer's own residual
    /// filter, for a linear observer when an uncertainty is declared (set by the block).
    filtered_bound: Option<FilteredResidualBound<N>>,
}

impl<const N: usize> ObserverSlot<N> {
    /// A slot with no diagnosis yet.
    pub fn new(observer: Box<dyn Observer<N>>, detector: FaultDetector<N>, identifier: FaultIdentifier<N>, role: Role) -> Self {
        Self { observer, detector, identifier, role, diagnosis: ObserverDiagnosis::default(), first_alarm: [None; N], filtered_bound: None }
    }

    /// The observer's name, e.g. `fxtsosmo`.
    pub fn name(&self) -> &'static str {
        self.observer.name()
    }

    /// What it said at the last step.
    pub fn diagnosis(&self) -> &ObserverDiagnosis<N> {
        &self.diagnosis
    }

    fn fork(&self) -> Option<Self> {
        Some(Self { observer: self.observer.fork()?, detector: self.detector.clone(), identifier: self.identifier.clone(), role: self.role, diagnosis: self.diagnosis, first_alarm: self.first_alarm, filtered_bound: self.filtered_bound.clone() })
    }
}

/// Everything else a step computed, for a loop that records or integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutput<const N: usize> {
    /// The applied torque (after the limits).
    pub tau: SVector<f64, N>,
    /// The control law's torque before the limits.
    pub commanded: SVector<f64, N>,
    /// Joints whose torque a limit cut at this step.
    pub saturated: [bool; N],
    /// The reference at the step's time.
    pub reference: Reference<N>,
    /// `M^-1 (tau - C q' - G)` at the measurement for the applied tau (what the observers were
    /// fed unless `observer_torque = commanded`).
    pub nominal_acceleration: SVector<f64, N>,
}

/// The observers' inputs of the last accepted step, owned: what a late step holds while it
/// catches the observers up over the gap.
#[derive(Clone, Copy, Debug)]
struct HeldInput<const N: usize> {
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    tau: SVector<f64, N>,
    dynamics: DynamicsTerms<N>,
    nominal_acceleration: SVector<f64, N>,
    momentum_drift: Option<SVector<f64, N>>,
    hold: [bool; N],
}

impl<const N: usize> HeldInput<N> {
    fn input(&self) -> ObserverInput<'_, N> {
        ObserverInput { q: &self.q, qd: &self.qd, tau: &self.tau, dynamics: &self.dynamics, nominal_acceleration: &self.nominal_acceleration, momentum_drift: self.momentum_drift.as_ref() }
    }
}

/// The fault-tolerant controller of Fig. 1 as one online block.
pub struct FaultTolerantController<M, const N: usize> {
    nominal: M,
    trajectory: AnyTrajectory<N>,
    controller: Box<dyn Controller<N>>,
    slots: Vec<ObserverSlot<N>>,
    driver: Option<usize>,
    /// Some observer needs `C^T q' - G` (the momentum observer): computed per step only then.
    needs_momentum_drift: bool,
    sensor: SensorConsistencyMonitor<N>,
    accommodation: Option<SensorAccommodation<N>>,
    time_scaling: Option<DynamicTimeScaling>,
    input_limits: InputLimits<N>,
    observer_torque: ObserverTorque,
    anti_windup: AntiWindup,
    guard: DivergenceGuard,
    sample_period: f64,
    safe_output: SafeOutput,
    healthy_bound: Option<HealthyResidualBound<M, N>>,
    adaptive_threshold: bool,
    detection_domain: DetectionDomain,
    /// Observers start from the first measured q' after a reset.
    fresh: bool,
    diverged: Option<usize>,
    last_tau: SVector<f64, N>,
    output: StepOutput<N>,
    /// The longest interval between steps the observers are caught up over, in periods h.
    max_clock_gap: f64,
    /// The last accepted step's time and the observers' inputs it held (None since a reset).
    previous: Option<(f64, HeldInput<N>)>,
    /// What the observers last advanced over in all, s (h on a regular clock).
    last_interval: f64,
}

/// How the block is put together (built from a scenario by `Scenario::online_controller`).
pub struct OnlineParts<M, const N: usize> {
    /// The controllers' and observers' model: M, C q' + G.
    pub nominal: M,
    /// q_d(t).
    pub trajectory: AnyTrajectory<N>,
    /// The control law.
    pub controller: Box<dyn Controller<N>>,
    /// The observers in slot order; the first [`Role::Driver`] drives the controller.
    pub observers: Vec<ObserverSlot<N>>,
    /// The sensor-fault residual of the measurements.
    pub sensor: SensorConsistencyMonitor<N>,
    /// Replaces a channel the monitor declares bad; None: the measurement is used as it comes.
    pub accommodation: Option<SensorAccommodation<N>>,
    /// Slows the block's own reference until it fits the torque limits; None: the reference
    /// runs on the clock. Needs `input_limits.torque`.
    pub time_scaling: Option<DynamicTimeScaling>,
    /// Torque magnitude and rate limits.
    pub input_limits: InputLimits<N>,
    /// Which torque the observers are fed.
    pub observer_torque: ObserverTorque,
    /// How (26) behaves on a saturated joint.
    pub anti_windup: AntiWindup,
    /// Measurements outside these bounds are refused (status 2).
    pub guard: DivergenceGuard,
    /// h, s: the period `step` is called at.
    pub sample_period: f64,
    /// The torque of a step that fails.
    pub safe_output: SafeOutput,
    /// The bound of a healthy residual, from the declared uncertainty; None: none declared.
    pub healthy_bound: Option<HealthyResidualBound<M, N>>,
    /// The detectors' thresholds grow by that bound (`threshold_mode = "adaptive"`).
    pub adaptive_threshold: bool,
    /// What the detectors' thresholds test (`detection.domain`).
    pub detection_domain: DetectionDomain,
    /// The longest interval between two steps, in periods h, that still counts as missed
    /// samples; longer is a clock jump (`online.max_clock_gap`, [`DEFAULT_MAX_CLOCK_GAP`]).
    pub max_clock_gap: f64,
}

impl<M: RobotModel<N>, const N: usize> FaultTolerantController<M, N> {
    /// The block from its parts, reset; observers start from the first measured q'.
    pub fn new(mut p: OnlineParts<M, N>) -> Self {
        let driver = p.observers.iter().position(|s| s.role == Role::Driver);
        if let Some(b) = &p.healthy_bound {
            for s in &mut p.observers {
                s.filtered_bound = s.observer.residual_bandwidth().map(|k| FilteredResidualBound::new(k, p.sample_period, s.observer.residual_unit(), b.actuation_delay()));
            }
        }
        let reference = p.trajectory.at(0.0);
        Self {
            nominal: p.nominal,
            trajectory: p.trajectory,
            controller: p.controller,
            needs_momentum_drift: p.observers.iter().any(|s| s.observer.needs_momentum_drift()),
            slots: p.observers,
            driver,
            sensor: p.sensor,
            accommodation: p.accommodation,
            time_scaling: p.time_scaling,
            input_limits: p.input_limits,
            observer_torque: p.observer_torque,
            anti_windup: p.anti_windup,
            guard: p.guard,
            sample_period: p.sample_period,
            safe_output: p.safe_output,
            healthy_bound: p.healthy_bound,
            adaptive_threshold: p.adaptive_threshold,
            detection_domain: p.detection_domain,
            fresh: true,
            diverged: None,
            last_tau: SVector::zeros(),
            output: StepOutput { tau: SVector::zeros(), commanded: SVector::zeros(), saturated: [false; N], reference, nominal_acceleration: SVector::zeros() },
            max_clock_gap: p.max_clock_gap,
            previous: None,
            last_interval: p.sample_period,
        }
    }

    /// A copy in the same state, observers and controller included; None if a block cannot
    /// be copied (see `Controller::fork`).
    pub fn fork(&self) -> Option<Self>
    where
        M: Clone,
    {
        Some(Self {
            nominal: self.nominal.clone(),
            trajectory: self.trajectory.clone(),
            controller: self.controller.fork()?,
            slots: self.slots.iter().map(ObserverSlot::fork).collect::<Option<_>>()?,
            needs_momentum_drift: self.needs_momentum_drift,
            sensor: self.sensor.clone(),
            accommodation: self.accommodation.clone(),
            time_scaling: self.time_scaling.clone(),
            driver: self.driver,
            input_limits: self.input_limits,
            observer_torque: self.observer_torque,
            anti_windup: self.anti_windup,
            guard: self.guard,
            sample_period: self.sample_period,
            safe_output: self.safe_output,
            healthy_bound: self.healthy_bound.clone(),
            adaptive_threshold: self.adaptive_threshold,
            detection_domain: self.detection_domain,
            fresh: self.fresh,
            diverged: self.diverged,
            last_tau: self.last_tau,
            output: self.output,
            max_clock_gap: self.max_clock_gap,
            previous: self.previous,
            last_interval: self.last_interval,
        })
    }

    /// Joint count N.
    pub fn dof(&self) -> usize {
        N
    }

    /// h, s.
    pub fn sample_period(&self) -> f64 {
        self.sample_period
    }

    /// The control law's name, e.g. `gfxtsmc`.
    pub fn controller_name(&self) -> &'static str {
        self.controller.name()
    }

    /// Whether the control law subtracts a driving observer's compensation.
    pub fn controller_uses_compensation(&self) -> bool {
        self.controller.uses_compensation()
    }

    /// Replaces the control law (e.g. with one written in Python), keeping observers and
    /// diagnosis.
    pub fn set_controller(&mut self, controller: Box<dyn Controller<N>>) {
        self.controller = controller;
    }

    /// q_d(t).
    pub fn trajectory(&self) -> &AnyTrajectory<N> {
        &self.trajectory
    }

    /// The controllers' and observers' model.
    pub fn nominal(&self) -> &M {
        &self.nominal
    }

    /// The observer slots, in order.
    pub fn observers(&self) -> &[ObserverSlot<N>] {
        &self.slots
    }

    /// The sensor-fault diagnosis: residual, latched alarm and its time per joint.
    pub fn sensor_monitor(&self) -> &SensorConsistencyMonitor<N> {
        &self.sensor
    }

    /// The sensor-fault accommodation: per joint, which channels are reconstructed; None when
    /// the scenario leaves it off.
    pub fn accommodation(&self) -> Option<&SensorAccommodation<N>> {
        self.accommodation.as_ref()
    }

    /// The time scaling of the reference: path time, speed, target, stopping; None when the
    /// scenario leaves it off.
    pub fn time_scaling(&self) -> Option<&ScalingState> {
        self.time_scaling.as_ref().map(DynamicTimeScaling::state)
    }

    /// What the last step computed besides the torque (after a refused step, `tau` is the safe
    /// torque and the rest is that of the last step that reached the diagnosis).
    pub fn output(&self) -> &StepOutput<N> {
        &self.output
    }

    /// The sample time of the last accepted step (None since a reset): the next step's
    /// interval is measured from it.
    pub fn last_step_time(&self) -> Option<f64> {
        self.previous.as_ref().map(|(t, _)| *t)
    }

    /// The time the observers advanced over at the last accepted step in all, catch-up
    /// included, s: exactly h on a regular clock, the measured interval otherwise.
    pub fn last_interval(&self) -> f64 {
        self.last_interval
    }

    /// `online.max_clock_gap`, in periods h.
    pub fn max_clock_gap(&self) -> f64 {
        self.max_clock_gap
    }

    /// Back to the initial state; observers restart from the next measured q', and the next
    /// step accepts any finite t.
    pub fn reset(&mut self) {
        self.fresh = true;
        self.diverged = None;
        self.previous = None;
        self.last_interval = self.sample_period;
        self.last_tau = SVector::zeros();
        self.controller.reset();
        self.sensor.reset();
        if let Some(a) = &mut self.accommodation {
            a.reset();
        }
        if let Some(ts) = &mut self.time_scaling {
            ts.reset();
        }
        if let Some(b) = &mut self.healthy_bound {
            b.reset();
        }
        for s in &mut self.slots {
            s.first_alarm = [None; N];
            s.detector.reset();
            s.identifier.reset();
            s.diagnosis = ObserverDiagnosis::default();
            if let Some(f) = &mut s.filtered_bound {
                f.reset();
            }
        }
    }

    /// As [`Self::reset`], with the observers started from `qd0` (v(0) = q'(0)) now.
    pub fn reset_with(&mut self, qd0: &SVector<f64, N>) {
        self.reset();
        for s in &mut self.slots {
            s.observer.reset(qd0);
        }
        self.fresh = false;
    }

    fn safe_torque(&self) -> SVector<f64, N> {
        match self.safe_output {
            SafeOutput::Hold => self.last_tau,
            SafeOutput::Zero => SVector::zeros(),
        }
    }

    fn fail(&mut self, status: Status, index: usize, value: f64) -> StepError<N> {
        let tau = self.safe_torque();
        self.output.tau = tau;
        StepError { status, index, value, tau }
    }

    fn check(&self, x: &JointState<N>) -> Option<(Status, usize, f64)> {
        for i in 0..N {
            for (v, bound) in [(x.q[i], self.guard.max_abs_position), (x.qd[i], self.guard.max_abs_velocity)] {
                if !v.is_finite() {
                    return Some((Status::NonFiniteMeasurement, i, v));
                }
                if v.abs() > bound {
                    return Some((Status::MeasurementOutOfRange, i, v));
                }
            }
        }
        None
    }

    /// One control period at sample time t with the reference of the block's trajectory (on
    /// the clock, or time-scaled to the torque limits).
    pub fn step(&mut self, t: f64, x: &JointState<N>) -> Result<SVector<f64, N>, StepError<N>> {
        let r = match (&mut self.time_scaling, &self.input_limits.torque) {
            (Some(ts), Some(limit)) => {
                // What the driver (or else the first observer) has identified so far: a loss
                // lowers its joint's limit; any other estimate (an additive fault, a kind not
                // decided yet) is compensation the torque at rest must carry.
                let (mut effectiveness, mut compensation) = (SVector::repeat(1.0), SVector::zeros());
                if let Some(s) = self.slots.get(self.driver.unwrap_or(0)) {
                    let d = &s.diagnosis;
                    for i in 0..N {
                        match d.identification[i].kind {
                            Some(IdentifiedKind::Loss) => effectiveness[i] = (1.0 - d.identification[i].loss).clamp(0.05, 1.0),
                            _ => compensation[i] = d.estimate[i],
                        }
                    }
                }
                // The path advances over the measured interval; a step the clock refuses
                // (repeated, backward, a jump) does not move it.
                let dt = match clock::tick(t, self.previous.as_ref().map(|(t, _)| *t), self.sample_period, self.max_clock_gap) {
                    clock::Tick::Run { interval, .. } => interval,
                    clock::Tick::Refuse { .. } => 0.0,
                };
                ts.reference(t, dt, &self.nominal, &self.trajectory, limit, &effectiveness, &compensation)
            }
            _ => self.trajectory.at(t),
        };
        self.step_with_reference(t, x, &r)
    }

    /// One control period with a reference given by the caller.
    pub fn step_with_reference(&mut self, t: f64, x: &JointState<N>, r: &Reference<N>) -> Result<SVector<f64, N>, StepError<N>> {
        if let Some(j) = self.diverged {
            return Err(self.fail(Status::ObserverDiverged, j, f64::NAN));
        }
        let h = self.sample_period;
        let (lead, interval, clock_status) = match clock::tick(t, self.last_step_time(), h, self.max_clock_gap) {
            clock::Tick::Run { lead, interval, status } => (lead, interval, status),
            clock::Tick::Refuse { status: Status::RepeatedTimestamp, value } => return Err(StepError { status: Status::RepeatedTimestamp, index: 0, value, tau: self.output.tau }),
            clock::Tick::Refuse { status: Status::ClockJump, value } => {
                // The drive holds what this step outputs: the rate limit starts from it.
                let tau = self.safe_torque();
                let scaling = self.time_scaling.take().map(|mut ts| {
                    ts.skip(value);
                    ts
                });
                self.reset();
                self.time_scaling = scaling;
                self.last_tau = tau;
                self.output.tau = tau;
                return Err(StepError { status: Status::ClockJump, index: 0, value, tau });
            }
            clock::Tick::Refuse { status, value } => return Err(self.fail(status, 0, value)),
        };
        if let Some((status, i, v)) = self.check(x) {
            return Err(self.fail(status, i, v));
        }
        if self.fresh {
            for s in &mut self.slots {
                s.observer.reset(&x.qd);
            }
            self.fresh = false;
        }
        if lead < 0.0 {
            if let Some(j) = self.catch_up(-lead) {
                self.diverged = Some(j);
                return Err(self.fail(Status::ObserverDiverged, j, f64::NAN));
            }
        }
        self.sensor.update_over(t, interval, &x.q, &x.qd);
        let reconstructed;
        let x = match &mut self.accommodation {
            Some(a) => {
                // The lumped estimate of the last step, from the driver or else the first observer.
                let omega = self.slots.get(self.driver.unwrap_or(0)).map_or(SVector::zeros(), |s| s.diagnosis.estimate);
                reconstructed = a.update(t, interval, x, &self.sensor, &self.output.nominal_acceleration, &omega);
                &reconstructed
            }
            None => x,
        };
        let d = self.nominal.dynamics(&x.q, &x.qd);
        let comp = match self.driver {
            Some(j) => self.slots[j].observer.compensation(&x.qd),
            None => SVector::zeros(),
        };
        self.controller.set_interval(interval);
        let commanded = self.controller.torque(x, r, &d, &comp);
        if let Some(i) = commanded.iter().position(|v| !v.is_finite()) {
            return Err(self.fail(Status::NonFiniteTorque, i, commanded[i]));
        }
        // The rate limit stays one period's: after a missed sample the drive held the previous
        // torque all along.
        let (tau, saturated) = self.input_limits.apply(&commanded, &self.last_tau, h);
        let Some(a_nom) = d.nominal_acceleration(&tau) else {
            return Err(self.fail(Status::SingularMassMatrix, 0, f64::NAN));
        };
        let (tau_fed, a_fed) = match self.observer_torque {
            ObserverTorque::Applied => (tau, a_nom),
            ObserverTorque::Commanded => (commanded, d.nominal_acceleration(&commanded).unwrap_or(a_nom)),
        };
        let hold = match self.anti_windup {
            AntiWindup::Conditional => saturated,
            AntiWindup::None => [false; N],
        };
        // The reference's acceleration stands for the arm's: a healthy arm tracks it, and
        // unlike the observers' estimate it does not grow with a fault (which would raise the
        // threshold with the fault it should reveal).
        if let Some(b) = &mut self.healthy_bound {
            b.update(&x.q, &x.qd, &r.qdd, &tau_fed, &d);
        }
        let accommodated = self.accommodation.is_some();
        let torque_domain = self.detection_domain == DetectionDomain::Torque;
        for s in &mut self.slots {
            let estimate = s.observer.estimate();
            let unit = s.observer.residual_unit();
            let (margin, residual_bound) = match (&self.healthy_bound, &mut s.filtered_bound) {
                (Some(b), Some(f)) => {
                    f.update(b);
                    (if torque_domain { *f.torque() } else { *f.acceleration() }, *f.in_unit(unit))
                }
                (Some(b), None) => (if torque_domain { *b.torque() } else { *b.acceleration() }, *b.in_unit(unit)),
                _ => (SVector::zeros(), SVector::zeros()),
            };
            let tested = if torque_domain { s.observer.fault_torque(&d.m) } else { estimate };
            let alarm = if self.adaptive_threshold { s.detector.update_with_margin(t, &tested, &margin) } else { s.detector.update(t, &tested) };
            let raised = *s.detector.raised();
            s.identifier.update(&d.m, &estimate, &x.qd, &tau_fed, &alarm, &raised);
            for (first, up) in s.first_alarm.iter_mut().zip(raised) {
                if up && first.is_none() {
                    *first = Some(t);
                }
            }
            let kind = std::array::from_fn(|i| classify(i, s.first_alarm[i], self.sensor.alarm_time(), self.sensor.window(), accommodated));
            s.diagnosis = ObserverDiagnosis { estimate, residual: s.observer.residual(), residual_bound, gain: s.observer.gain(), alarm, raised, identification: s.identifier.joints(), loss_statistic: SVector::from(*s.identifier.loss_statistic()), kind };
        }
        self.output = StepOutput { tau, commanded, saturated, reference: *r, nominal_acceleration: a_nom };
        self.last_tau = tau;
        let drift = self.needs_momentum_drift.then(|| self.nominal.momentum_drift(&x.q, &x.qd));
        let held = HeldInput { q: x.q, qd: x.qd, tau: tau_fed, dynamics: d, nominal_acceleration: a_fed, momentum_drift: drift, hold };
        // Early (lead > 0): the observers already stand lead past t; h - lead lands them at t + h.
        let (pieces, length) = if lead > 0.0 { clock::pieces(h - lead, h) } else { (1, h) };
        self.previous = Some((t, held));
        self.last_interval = interval;
        if let Some(j) = advance_observers(&mut self.slots, &held, pieces, length) {
            self.diverged = Some(j);
            return Err(StepError { status: Status::ObserverDiverged, index: j, value: f64::NAN, tau });
        }
        if clock_status == Status::Ok {
            Ok(tau)
        } else {
            Err(StepError { status: clock_status, index: 0, value: interval, tau })
        }
    }

    /// Advances every observer over `span` s with the last accepted step's inputs held (in
    /// pieces of at most h); the slot of an observer that turned non-finite, if one did.
    fn catch_up(&mut self, span: f64) -> Option<usize> {
        let (_, held) = self.previous.as_ref()?;
        let (pieces, length) = clock::pieces(span, self.sample_period);
        advance_observers(&mut self.slots, held, pieces, length)
    }
}

/// Advances every observer `pieces` times over `length` s with `held` inputs; the slot of the
/// first that turned non-finite (the later ones are left where they were).
fn advance_observers<const N: usize>(slots: &mut [ObserverSlot<N>], held: &HeldInput<N>, pieces: usize, length: f64) -> Option<usize> {
    let input = held.input();
    for (j, s) in slots.iter_mut().enumerate() {
        s.observer.hold_gain_growth(&held.hold);
        for _ in 0..pieces {
            s.observer.advance(length, &input);
        }
        if !s.observer.is_finite() {
            return Some(j);
        }
    }
    None
}
