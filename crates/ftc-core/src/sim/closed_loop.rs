//! Sampled controller and observers with zero-order hold, RK4 plant sub-steps (SPEC section 3).

use nalgebra::SVector;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::recording::Recording;
use super::recorder::{Recorder, Sample};
use crate::fault::SensorFaults;
use crate::observer::{DetectionScore, DetectionSummary};
use crate::lanes::LANES;
use crate::online::{FaultTolerantController, Status, StepError, StepOutput};
use crate::plant::{DelayLine, Plant};
use crate::state::{DivergenceGuard, JointState, Timing};
use crate::robot::RobotModel;

/// Seeded Gaussian noise on the measured q and q' that the controller and observers see
/// (the plant and the recorded errors use the true state). Each run restarts the generator
/// from the seed, so a run is reproducible on its own.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasurementNoise<const N: usize> {
    /// Seed of the run's ChaCha8 generator.
    pub seed: u64,
    /// Standard deviation per joint, rad.
    pub position_std: SVector<f64, N>,
    /// Standard deviation per joint, rad/s.
    pub velocity_std: SVector<f64, N>,
}

impl<const N: usize> MeasurementNoise<N> {
    /// Noise of these standard deviations (rad, rad/s) from `seed`.
    pub fn new(seed: u64, position_std: SVector<f64, N>, velocity_std: SVector<f64, N>) -> Self {
        Self { seed, position_std, velocity_std }
    }

    fn measure(&self, rng: &mut rand::rngs::ChaCha8Rng, x: &JointState<N>) -> JointState<N> {
        let mut m = *x;
        for i in 0..N {
            let (a, b): (f64, f64) = (StandardNormal.sample(rng), StandardNormal.sample(rng));
            m.q[i] += self.position_std[i] * a;
            m.qd[i] += self.velocity_std[i] * b;
        }
        m
    }
}

/// Why a run ended before its duration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopReason {
    /// Sample time at which the problem was seen, s.
    pub time: f64,
    /// Signal name as in the recording, e.g. `qd2`, `tau3`, `fxtsosmo`.
    pub signal: String,
    /// The offending value (NaN where there is none).
    pub value: f64,
    /// One line for the user: what, where and when.
    pub message: String,
}

/// A run with every sample recorded.
pub struct SimResult<const N: usize> {
    /// Every signal of every sample up to the end or the stop.
    pub recording: Recording,
    /// Why the run ended early; None if it ran its duration.
    pub stop: Option<StopReason>,
    /// Per observer, in slot order: its name and detection summary.
    pub detection: Vec<(&'static str, DetectionSummary<N>)>,
    /// The controllers' model's joint ranges (qlim), for the metrics' `limit_violations` (a
    /// mismatched plant keeps them).
    pub joint_limits: [Option<[f64; 2]>; N],
}

/// How a run ended, whatever its recorder kept.
pub struct Outcome<const N: usize> {
    /// Why the run ended early; None if it ran its duration.
    pub stop: Option<StopReason>,
    /// Per observer, in slot order: its name and detection summary.
    pub detection: Vec<(&'static str, DetectionSummary<N>)>,
    /// The controller's model's joint ranges (qlim).
    pub joint_limits: [Option<[f64; 2]>; N],
}

fn check_state<const N: usize>(t: f64, x: &JointState<N>, guard: &DivergenceGuard) -> Option<StopReason> {
    for i in 0..N {
        for (name, v, bound) in [("q", x.q[i], guard.max_abs_position), ("qd", x.qd[i], guard.max_abs_velocity)] {
            if !v.is_finite() || v.abs() > bound {
                let signal = format!("{name}{}", i + 1);
                let what = if v.is_finite() { format!("left the bound |{signal}| <= {bound}") } else { "is not finite".into() };
                return Some(StopReason { time: t, message: format!("state diverged at t = {t:.4} s: {signal} = {v:.4e} {what}"), signal, value: v });
            }
        }
    }
    None
}

/// Why the online block refused a step, as a stop of the run.
fn stop_reason<M: RobotModel<N>, const N: usize>(t: f64, h: f64, online: &FaultTolerantController<M, N>, e: &StepError<N>) -> StopReason {
    let (signal, message) = match e.status {
        Status::NonFiniteTorque => {
            let signal = format!("tau{}", e.index + 1);
            let message = format!("controller {} produced {signal} = {} at t = {t:.4} s", online.controller_name(), e.value);
            (signal, message)
        }
        Status::SingularMassMatrix => ("M".into(), format!("nominal mass matrix is not positive definite at t = {t:.4} s")),
        Status::ObserverDiverged => {
            let name = online.observers()[e.index].name();
            (name.into(), format!("observer {name} state turned non-finite over [{t:.4}, {:.4}] s", t + h))
        }
        Status::SamplesMissed | Status::EarlySample | Status::RepeatedTimestamp | Status::BackwardTimestamp | Status::ClockJump => ("t".into(), format!("the controller's clock refused sample time t = {t:.4} s: {e}")),
        Status::NonFiniteMeasurement | Status::MeasurementOutOfRange | Status::Ok => {
            let signal = format!("measured joint {}", e.index + 1);
            (signal, format!("the controller refused the measurement at t = {t:.4} s: {e}"))
        }
    };
    StopReason { time: t, signal, value: e.value, message }
}

/// The loop's own state between two samples: with the online block (and the recorder), all
/// that continuing a run needs. Cloned, it continues a run under another plant that has acted
/// alike so far (a sweep's cases before their first differing fault).
#[derive(Debug)]
pub struct Checkpoint<const N: usize> {
    /// The next sample to run.
    next: usize,
    x: JointState<N>,
    rng: rand::rngs::ChaCha8Rng,
    /// The sensor faults' held values and noise generators.
    sensor_faults: SensorFaults<N>,
    /// The commands on their way to the plant (an actuation delay).
    delay: DelayLine<N>,
    scores: Vec<DetectionScore<N>>,
}

impl<const N: usize> Clone for Checkpoint<N> {
    /// ChaCha8Rng is not Clone: the copy is seeked to the same word of the same stream.
    fn clone(&self) -> Self {
        let mut rng = rand::rngs::ChaCha8Rng::from_seed(self.rng.get_seed());
        rng.set_stream(self.rng.get_stream());
        rng.set_word_pos(self.rng.get_word_pos());
        Self { next: self.next, x: self.x, rng, sensor_faults: self.sensor_faults.clone(), delay: self.delay.clone(), scores: self.scores.clone() }
    }
}

impl<const N: usize> Checkpoint<N> {
    /// Before sample 0: the online block reset, its observers started from x0's velocity.
    /// `fault_times` (true onsets per joint) only score the detector's alarms.
    /// `sensor_faults` corrupt the measurement after the noise, from their own fresh start.
    /// The plant receives each command `actuation_delay` samples late.
    pub fn start<M: RobotModel<N>>(online: &mut FaultTolerantController<M, N>, x0: JointState<N>, noise: Option<&MeasurementNoise<N>>, sensor_faults: &SensorFaults<N>, fault_times: [Option<f64>; N], actuation_delay: usize) -> Self {
        online.reset_with(&x0.qd);
        let rng = rand::rngs::ChaCha8Rng::seed_from_u64(noise.map_or(0, |n| n.seed));
        let mut sensor_faults = sensor_faults.clone();
        sensor_faults.reset();
        Self { next: 0, x: x0, rng, sensor_faults, delay: DelayLine::new(actuation_delay), scores: online.observers().iter().map(|_| DetectionScore::new(fault_times)).collect() }
    }

    /// Index k of the next sample to run (t_k = k h).
    pub fn next_sample(&self) -> usize {
        self.next
    }

    /// Scores the alarms from here on against other true onsets. Alarms already scored keep
    /// their verdict, which is right when every onset that differs lies after them.
    pub fn rescore(&mut self, fault_times: [Option<f64>; N]) {
        for s in &mut self.scores {
            s.set_fault_time(fault_times);
        }
    }

    /// How the run ended so far: `stop` and the detection scores per observer slot.
    pub fn outcome<M: RobotModel<N>>(&self, online: &FaultTolerantController<M, N>, stop: Option<StopReason>) -> Outcome<N> {
        let detection = online.observers().iter().zip(&self.scores).map(|(s, sc)| (s.name(), sc.summary().clone())).collect();
        Outcome { stop, detection, joint_limits: online.nominal().joint_limits() }
    }
}

/// What the online block decided at one sample, before the plant moves.
#[derive(Clone, Copy)]
struct Command<const N: usize> {
    t: f64,
    out: StepOutput<N>,
    /// The step on which an observer diverged: the run stops after this sample.
    diverged: Option<StepError<N>>,
}

/// One run of a loop that drives several: its blocks, borrowed for a stretch of samples.
pub struct LockstepRun<'a, P, M, S, const N: usize> {
    /// The true system.
    pub plant: &'a mut P,
    /// The fault-tolerant controller that drives it.
    pub online: &'a mut FaultTolerantController<M, N>,
    /// Noise on what the online block measures; None: exact.
    pub noise: Option<&'a MeasurementNoise<N>>,
    /// Where the run stands.
    pub at: &'a mut Checkpoint<N>,
    /// Receives every sample.
    pub recorder: &'a mut S,
    /// Why the run stopped, once it has.
    pub stop: Option<StopReason>,
}

/// How a sample left the run.
enum Flow {
    Next,
    Stop(StopReason),
    End,
}

impl<P: Plant<N>, M: RobotModel<N>, S: Recorder<N>, const N: usize> LockstepRun<'_, P, M, S, N> {
    /// Sample t_k up to the plant: the measurement (noise, sensor faults) and the online
    /// block's step, which computes tau_k and advances its observers over [t_k, t_k + h].
    fn command(&mut self, k: usize, h: f64, guard: &DivergenceGuard) -> Result<Command<N>, StopReason> {
        let (t, x) = (k as f64 * h, self.at.x);
        if let Some(s) = check_state(t, &x, guard) {
            return Err(s);
        }
        let meas = match self.noise {
            Some(n) => n.measure(&mut self.at.rng, &x),
            None => x,
        };
        let meas = self.at.sensor_faults.corrupt(t, &meas);
        let diverged = match self.online.step(t, &meas) {
            Ok(_) => None,
            Err(e) if e.status == Status::ObserverDiverged => Some(e),
            Err(e) => return Err(stop_reason(t, h, self.online, &e)),
        };
        Ok(Command { t, out: *self.online.output(), diverged })
    }

    /// Sample t_k after the plant gave x(t_k + h) and q''(t_k): the true Omega, the alarms'
    /// scores and the recorder's sample.
    fn conclude(&mut self, k: usize, h: f64, intervals: usize, c: &Command<N>, (x_next, qdd): (JointState<N>, SVector<f64, N>)) -> Flow {
        let (t, x, tau, r) = (c.t, self.at.x, c.out.tau, c.out.reference);
        // Omega is defined on the true state; with noise the observers' a_nom is not that.
        let omega = match self.noise {
            None => qdd - c.out.nominal_acceleration,
            Some(_) => qdd - self.online.nominal().dynamics(&x.q, &x.qd).nominal_acceleration(&tau).unwrap_or(c.out.nominal_acceleration),
        };
        for (score, slot) in self.at.scores.iter_mut().zip(self.online.observers()) {
            score.record(t, &slot.diagnosis().raised);
        }
        let (tool, tool_reference) = (self.plant.tool_position(&x.q), self.plant.tool_position(&r.q));
        self.recorder.record(&Sample { t, x: &x, reference: &r.q, tau: &tau, omega: &omega, tool: &tool, tool_reference: &tool_reference, observers: self.online.observers(), sensor: self.online.sensor_monitor(), reconstruction: self.online.accommodation().map(|a| a.joints()), time_scaling: self.online.time_scaling() });
        self.at.next = k + 1;
        if k == intervals {
            return Flow::End;
        }
        if let Some(e) = &c.diverged {
            return Flow::Stop(stop_reason(t, h, self.online, e));
        }
        self.at.x = x_next;
        Flow::Next
    }
}

/// Runs the closed loop over the samples from `at` up to (not including) `until`, or to the
/// end of the run, handing each to `recorder`; `at` is left before the first sample not run.
///
/// Each sample t_k: the online block measures, computes tau_k and its diagnosis, and advances
/// its observers over [t_k, t_k + h]; the plant integrates RK4 over the same interval with
/// tau_k held. Stops at the first non-finite or out-of-bound signal, keeping every sample
/// before it, and returns why.
#[allow(clippy::too_many_arguments)]
pub fn advance<P: Plant<N>, M: RobotModel<N>, S: Recorder<N>, const N: usize>(
    plant: &mut P,
    online: &mut FaultTolerantController<M, N>,
    timing: &Timing,
    guard: &DivergenceGuard,
    noise: Option<&MeasurementNoise<N>>,
    at: &mut Checkpoint<N>,
    until: usize,
    recorder: &mut S,
) -> Option<StopReason> {
    let mut run = [LockstepRun { plant, online, noise, at, recorder, stop: None }];
    advance_lockstep(&mut run, timing, guard, until);
    let [run] = run;
    run.stop
}

/// [`advance`] of up to [`LANES`] runs in lockstep, sample by sample: the same results, run
/// by run, as each alone, but plants that integrate in SIMD lanes ([`Plant::advance_lanes`])
/// move together (sweep cases). Runs not at the same sample, or more than LANES of them, go
/// one after the other. Each run's `stop` says why it stopped.
pub fn advance_lockstep<P: Plant<N>, M: RobotModel<N>, S: Recorder<N>, const N: usize>(runs: &mut [LockstepRun<'_, P, M, S, N>], timing: &Timing, guard: &DivergenceGuard, until: usize) {
    let Some(first) = runs.first().map(|r| r.at.next) else { return };
    if runs.len() > LANES || runs.iter().any(|r| r.at.next != first) {
        for r in runs.chunks_mut(1) {
            advance_lockstep(r, timing, guard, until);
        }
        return;
    }
    let (intervals, h) = (timing.intervals(), timing.sample_period);
    let mut active: [bool; LANES] = std::array::from_fn(|i| i < runs.len());
    for k in first..until.min(intervals + 1) {
        let mut commands: [Option<Command<N>>; LANES] = [None; LANES];
        for (i, r) in runs.iter_mut().enumerate() {
            if !active[i] {
                continue;
            }
            match r.command(k, h, guard) {
                Ok(c) => commands[i] = Some(c),
                Err(s) => {
                    r.stop = Some(s);
                    active[i] = false;
                }
            }
        }
        let mut idx = [0usize; LANES];
        let mut n = 0;
        for i in (0..runs.len()).filter(|&i| active[i]) {
            idx[n] = i;
            n += 1;
        }
        if n == 0 {
            break;
        }
        let t = k as f64 * h;
        // What reaches each plant over this sample: the command sent `delay` samples before.
        let mut applied: [SVector<f64, N>; LANES] = [SVector::zeros(); LANES];
        for &i in &idx[..n] {
            if let Some(c) = &commands[i] {
                let at = &mut runs[i].at;
                applied[i] = if k < intervals { at.delay.send(&c.out.tau) } else { at.delay.peek(&c.out.tau) };
            }
        }
        let tau = |i: usize| applied[i];
        let mut moved: [Option<(JointState<N>, SVector<f64, N>)>; LANES] = [None; LANES];
        if k < intervals && n > 1 {
            let plants: [&P; LANES] = std::array::from_fn(|l| &*runs[idx[l.min(n - 1)]].plant);
            let xs: [JointState<N>; LANES] = std::array::from_fn(|l| runs[idx[l.min(n - 1)]].at.x);
            let taus: [SVector<f64, N>; LANES] = std::array::from_fn(|l| tau(idx[l.min(n - 1)]));
            if let Some(r) = P::advance_lanes(&plants[..n], t, &xs[..n], &taus[..n], h, timing.plant_substeps) {
                for l in 0..n {
                    moved[idx[l]] = Some(r[l]);
                }
            }
        }
        for &i in &idx[..n] {
            let Some(c) = commands[i].take() else { continue };
            let r = &mut runs[i];
            let step = match moved[i] {
                Some(m) => m,
                // The plant's first RK4 stage is q''(t_k): the true Omega comes from it for free.
                None if k < intervals => r.plant.advance(t, &r.at.x, &applied[i], h, timing.plant_substeps),
                None => (r.at.x, r.plant.acceleration(t, &r.at.x, &applied[i])),
            };
            match r.conclude(k, h, intervals, &c, step) {
                Flow::Next => {}
                Flow::Stop(s) => {
                    r.stop = Some(s);
                    active[i] = false;
                }
                Flow::End => active[i] = false,
            }
        }
    }
}

/// Runs the closed loop from x0 to the end, handing every sample to `recorder`: the plant
/// and the online block reset first, so a run is reproducible on its own.
#[allow(clippy::too_many_arguments)]
pub fn simulate<P: Plant<N>, M: RobotModel<N>, S: Recorder<N>, const N: usize>(
    plant: &mut P,
    online: &mut FaultTolerantController<M, N>,
    timing: &Timing,
    guard: &DivergenceGuard,
    x0: JointState<N>,
    noise: Option<&MeasurementNoise<N>>,
    sensor_faults: &SensorFaults<N>,
    fault_times: [Option<f64>; N],
    actuation_delay: usize,
    recorder: &mut S,
) -> Outcome<N> {
    plant.reset();
    let mut at = Checkpoint::start(online, x0, noise, sensor_faults, fault_times, actuation_delay);
    let stop = advance(plant, online, timing, guard, noise, &mut at, timing.intervals() + 1, recorder);
    at.outcome(online, stop)
}
