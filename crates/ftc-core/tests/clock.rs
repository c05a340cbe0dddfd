//! The online block's clock: a regular clock keeps today's bits, late steps catch the
//! observers up with the previous inputs held, early steps advance them less, repeated,
//! backward and jumping sample times are refused; and a loop with ±10 % jitter tracks and
//! diagnoses as the regular one does.

use ftc_core::observer::{Observer, ObserverInput};
use ftc_core::online::{FaultTolerantController, Status, StepError};
use ftc_core::robot::RobotModel;
use ftc_core::run::BuiltRun;
use ftc_core::scenario::{RunSpec, Scenario};
use ftc_core::state::JointState;
use ftc_core::trajectory::Trajectory;
use nalgebra::SVector;

fn paper() -> (Scenario, RunSpec) {
    let s = Scenario::paper_fault();
    let run = RunSpec::paper_runs().into_iter().find(|r| r.id == "fault-gfxtsmc").unwrap();
    (s, run)
}

fn built() -> BuiltRun<ftc_core::robot::Puma560Akb, 3> {
    let (s, run) = paper();
    let mut p = BuiltRun::akb(&s, &run).unwrap();
    p.online.reset();
    p
}

/// The block after steps at t = 0, h, ..., 49 h on `state(k)`, and the last torque.
fn after_fifty_steps() -> (BuiltRun<ftc_core::robot::Puma560Akb, 3>, SVector<f64, 3>) {
    let mut p = built();
    let h = p.timing.sample_period;
    let mut last = SVector::zeros();
    for k in 0..50 {
        last = p.online.step(k as f64 * h, &state(k)).unwrap();
    }
    (p, last)
}

/// A state off the reference with some velocity, so that the observers move.
fn state(k: usize) -> JointState<3> {
    let a = k as f64 * 1e-3;
    JointState { q: SVector::from([0.1 + a, -0.2 + 0.5 * a, 0.3 - a]), qd: SVector::from([0.5 - a, 0.2, -0.3 + 2.0 * a]) }
}

fn bits<const N: usize>(v: &SVector<f64, N>) -> [u64; N] {
    std::array::from_fn(|i| v[i].to_bits())
}

fn estimates<M: RobotModel<3>>(b: &FaultTolerantController<M, 3>) -> Vec<[u64; 3]> {
    b.observers().iter().map(|s| bits(&s.diagnosis().estimate)).collect()
}

/// Copies of the block's observers as the last step left them (at its t + h).
fn copies<M: RobotModel<3>>(b: &FaultTolerantController<M, 3>) -> Vec<Box<dyn Observer<3>>> {
    b.observers().iter().map(|s| s.observer.fork().expect("the paper's observers fork")).collect()
}

/// `observers` advanced by hand in `pieces` (count, length), with the inputs the block fed
/// its own at its last step, at measurement x (the applied torque).
fn advanced_by_hand<M: RobotModel<3>>(observers: Vec<Box<dyn Observer<3>>>, b: &FaultTolerantController<M, 3>, x: &JointState<3>, pieces: &[(usize, f64)]) -> Vec<[u64; 3]> {
    let out = b.output();
    let d = b.nominal().dynamics(&x.q, &x.qd);
    let drift = b.nominal().momentum_drift(&x.q, &x.qd);
    observers
        .into_iter()
        .map(|mut o| {
            let input = ObserverInput { q: &x.q, qd: &x.qd, tau: &out.tau, dynamics: &d, nominal_acceleration: &out.nominal_acceleration, momentum_drift: o.needs_momentum_drift().then_some(&drift) };
            for &(n, length) in pieces {
                for _ in 0..n {
                    o.advance(length, &input);
                }
            }
            bits(&o.estimate())
        })
        .collect()
}

fn status<const N: usize>(r: &Result<SVector<f64, N>, StepError<N>>) -> Status {
    r.as_ref().err().map_or(Status::Ok, |e| e.status)
}

/// The paper's loop at t = k h late in a day (a reference given by the caller, as a robot
/// thread whose clock started long ago would) takes the regular path at every step: the same
/// torques and estimates, bit for bit, as the block stepped from t = 0.
#[test]
fn a_regular_clock_late_in_a_day_keeps_the_bits_of_one_from_zero() {
    let (mut a, mut b) = (built(), built());
    let h = a.timing.sample_period;
    let t0 = 86_000.0;
    for k in 0..2000 {
        let x = state(k);
        let r = a.online.trajectory().at(k as f64 * h);
        let ta = a.online.step_with_reference(k as f64 * h, &x, &r).unwrap();
        let tb = b.online.step_with_reference(t0 + k as f64 * h, &x, &r).unwrap();
        assert_eq!(bits(&ta), bits(&tb), "sample {k}");
        assert_eq!(estimates(&a.online), estimates(&b.online), "sample {k}");
        assert_eq!(b.online.last_interval().to_bits(), h.to_bits(), "sample {k} left the regular path");
    }
}

/// Jitter within ±10 %: status 0, and the observers advanced over the measured interval. An
/// early step finds its observers where the previous step left them (t_prev + h) and advances
/// them over h - lead at its end, so the next step finds them exactly there.
#[test]
fn jitter_is_ok_and_early_steps_advance_the_observers_less() {
    let (mut p, _) = after_fifty_steps();
    let b = &mut p.online;
    let h = b.sample_period();
    let t_prev = 49.0 * h;
    let early = t_prev + 0.93 * h;
    let before = copies(b);
    let want: Vec<[u64; 3]> = before.iter().map(|o| bits(&o.estimate())).collect();
    let r = b.step(early, &state(50));
    assert_eq!(status(&r), Status::Ok, "{r:?}");
    assert_eq!(estimates(b), want, "an early step sees the observers the previous step advanced");
    assert!((b.last_interval() - 0.93 * h).abs() < 1e-15);
    // Now the observers stand at early + h: a step exactly there is regular and finds them
    // advanced over h - lead = the measured interval 0.93 h.
    let lead = (t_prev + h) - early;
    let want = advanced_by_hand(before, b, &state(50), &[(1, h - lead)]);
    let r = b.step(early + h, &state(51));
    assert_eq!(status(&r), Status::Ok);
    assert_eq!(b.last_interval().to_bits(), h.to_bits());
    assert_eq!(estimates(b), want);
    // Early beyond the band: the torque is valid, its own status.
    let r = b.step(early + 1.5 * h, &state(52));
    let e = r.unwrap_err();
    assert_eq!(e.status, Status::EarlySample);
    assert!(e.status.torque_is_valid() && e.tau.iter().all(|v| v.is_finite()));
}

/// A missed sample: status 6 with the control law's torque, and the observers the step sees
/// are those of the previous step advanced over h and then over the gap (-lead), the previous
/// inputs held, exactly.
/// (The catch-up over 2 h runs as two advances of h.)
#[test]
fn a_missed_sample_catches_the_observers_up_with_the_previous_inputs_held() {
    let (mut p, _) = after_fifty_steps();
    let b = &mut p.online;
    let h = b.sample_period();
    // The previous step left the observers at 50 h; the step at 52 h advances them over 2 h.
    let gap = -((49.0 * h + h) - 52.0 * h);
    let want = advanced_by_hand(copies(b), b, &state(49), &[(2, gap / 2.0)]);
    let r = b.step(52.0 * h, &state(52));
    let e = r.unwrap_err();
    assert_eq!(e.status, Status::SamplesMissed);
    assert!(e.status.torque_is_valid());
    assert!((e.value - 3.0 * h).abs() < 1e-15, "the interval: {}", e.value);
    assert_eq!(estimates(b), want);
    assert_eq!(bits(&e.tau), bits(&b.output().tau), "the torque output is the law's, after the limits");
    // A gap of exactly max_clock_gap periods is still a missed sample, one beyond is a jump.
    assert_eq!(b.max_clock_gap(), 10.0);
    assert_eq!(status(&b.step(62.0 * h, &state(62))), Status::SamplesMissed);
    assert_eq!(status(&b.step(62.0 * h + 10.5 * h, &state(72))), Status::ClockJump);
}

/// A repeated timestamp changes nothing and returns the previous torque; a backward one
/// changes nothing and returns the safe torque; either way the next regular step is bit for bit
/// that of a block that never saw them.
#[test]
fn repeated_and_backward_timestamps_change_nothing() {
    let (mut p, last) = after_fifty_steps();
    let b = &mut p.online;
    let h = b.sample_period();
    let mut untouched = b.fork().unwrap();
    let e = b.step(49.0 * h, &state(60)).unwrap_err();
    assert_eq!((e.status, e.value), (Status::RepeatedTimestamp, 0.0));
    assert_eq!(bits(&e.tau), bits(&last), "a repeat returns the previous torque");
    let e = b.step(40.0 * h, &state(61)).unwrap_err();
    assert_eq!(e.status, Status::BackwardTimestamp);
    assert!(e.value < 0.0 && e.to_string().contains("t - t_prev"), "{e}");
    assert_eq!(bits(&e.tau), bits(&last), "the safe torque (hold) is the last good one");
    let e = b.step(f64::NAN, &state(61)).unwrap_err();
    assert_eq!(e.status, Status::BackwardTimestamp);
    assert_eq!(b.last_step_time(), Some(49.0 * h));
    for k in 50..80 {
        let (ta, tb) = (b.step(k as f64 * h, &state(k)).unwrap(), untouched.step(k as f64 * h, &state(k)).unwrap());
        assert_eq!(bits(&ta), bits(&tb), "sample {k}");
        assert_eq!(estimates(b), estimates(&untouched), "sample {k}");
    }
}

/// A jump beyond `max_clock_gap`: the safe torque, and the block reset: the next step, at
/// any later t, is that of a block reset at the jump.
#[test]
fn a_jump_outputs_the_safe_torque_and_resets_the_block() {
    let (mut p, last) = after_fifty_steps();
    let b = &mut p.online;
    let h = b.sample_period();
    let mut fresh = b.fork().unwrap();
    fresh.reset();
    let e = b.step(1e9, &state(50)).unwrap_err();
    assert_eq!(e.status, Status::ClockJump);
    assert!(!e.status.torque_is_valid());
    assert_eq!(bits(&e.tau), bits(&last), "hold: the last good torque");
    assert_eq!(b.last_step_time(), None);
    assert!(b.observers().iter().all(|s| !s.diagnosis().alarm.iter().any(|a| *a)));
    for k in 0..30 {
        let t = 1e9 + 0.5 + k as f64 * h;
        let (ta, tb) = (b.step(t, &state(k)), fresh.step(t, &state(k)));
        assert_eq!(status(&ta), status(&tb), "step {k}");
        assert_eq!(bits(&ta.unwrap()), bits(&tb.unwrap()), "step {k}");
    }
}

/// The calls of the brief: 1.0, then 0.5, again 0.5, then 1e9.
#[test]
fn the_irregular_calls_each_get_their_status() {
    let mut p = built();
    let b = &mut p.online;
    let x = state(0);
    assert_eq!(status(&b.step(1.0, &x)), Status::Ok);
    assert_eq!(status(&b.step(0.5, &x)), Status::BackwardTimestamp);
    assert_eq!(status(&b.step(0.5, &x)), Status::BackwardTimestamp);
    assert_eq!(status(&b.step(1.0, &x)), Status::RepeatedTimestamp);
    assert_eq!(status(&b.step(1e9, &x)), Status::ClockJump);
    assert_eq!(status(&b.step(1e9 + 1e-3, &x)), Status::Ok, "the first step after the jump's reset");
}

/// `online.max_clock_gap` outside (1.1, 1000] is refused with the field, value and range.
#[test]
fn max_clock_gap_is_validated() {
    for bad in [1.0, 1.1, 1001.0, f64::NAN] {
        let mut s = Scenario::paper_fault();
        s.online.max_clock_gap = bad;
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains("online.max_clock_gap") && e.contains("(1.1, 1000]"), "{bad}: {e}");
    }
    let mut s = Scenario::paper_fault();
    s.online.max_clock_gap = 3.0;
    s.validate().unwrap();
    let run = RunSpec::of(&s);
    let mut p = BuiltRun::akb(&s, &run).unwrap();
    let h = p.timing.sample_period;
    p.online.reset();
    p.online.step(0.0, &state(0)).unwrap();
    assert_eq!(status(&p.online.step(3.0 * h, &state(3))), Status::SamplesMissed);
    assert_eq!(status(&p.online.step(7.0 * h, &state(7))), Status::ClockJump);
}

/// Uniform in [-1, 1), seeded (xorshift64*): the test needs no generator crate's stream.
struct Jitter(u64);

impl Jitter {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * u - 1.0
    }
}

struct LoopSummary {
    rms_error: [f64; 3],
    detection: Vec<[Option<f64>; 3]>,
    kinds: Vec<[Option<ftc_core::observer::IdentifiedKind>; 3]>,
    losses: Vec<[f64; 3]>,
    statuses: std::collections::BTreeMap<i32, usize>,
}

/// paper-fault's loop on ftc's plant with the sample times t_k = k h + e_k, e_k uniform in
/// [-jitter h, jitter h]: the plant integrated over each measured interval [t_k, t_(k+1)] with
/// the torque held.
fn jittered_loop(jitter: f64, seed: u64) -> LoopSummary {
    let mut p = built();
    let (h, sub, duration) = (p.timing.sample_period, p.timing.plant_substeps, p.timing.duration);
    let samples = (duration / h).round() as usize;
    let mut rng = Jitter(seed);
    let times: Vec<f64> = (0..=samples).map(|k| if k == 0 { 0.0 } else { k as f64 * h + jitter * h * rng.next() }).collect();
    let mut x = p.x0;
    let (mut sq, mut n) = ([0.0; 3], 0.0);
    let mut first = vec![[None; 3]; p.online.observers().len()];
    let mut statuses = std::collections::BTreeMap::new();
    for k in 0..samples {
        let t = times[k];
        let r = p.online.step(t, &x);
        *statuses.entry(status(&r).code()).or_insert(0) += 1;
        let tau = match r {
            Ok(tau) => tau,
            Err(e) => e.tau,
        };
        let e = x.q - p.online.output().reference.q;
        if t > 1.0 {
            for i in 0..3 {
                sq[i] += e[i] * e[i];
            }
            n += 1.0;
        }
        for (f, s) in first.iter_mut().zip(p.online.observers()) {
            for (first, raised) in f.iter_mut().zip(s.diagnosis().raised) {
                if raised && first.is_none() && t >= 9.0 {
                    *first = Some(t);
                }
            }
        }
        let dt = times[k + 1] - t;
        x = p.plant.integrate_sample(t, &x, &tau, dt / sub as f64, sub).0;
    }
    let obs = p.online.observers();
    LoopSummary {
        rms_error: std::array::from_fn(|i| (sq[i] / n).sqrt()),
        detection: first,
        kinds: obs.iter().map(|s| std::array::from_fn(|i| s.diagnosis().identification[i].kind)).collect(),
        losses: obs.iter().map(|s| std::array::from_fn(|i| s.diagnosis().identification[i].loss)).collect(),
        statuses,
    }
}

/// ±10 % jitter of the sample interval (each sample time k h ± 5 % h, seeded) on paper-fault:
/// every step reports 0, the tracking error's RMS after the first second stays within 25 % of
/// the regular clock's, each fault is detected within 20 ms of the regular clock's detection,
/// and the identification names the same kinds with losses within 0.05. Why these bounds: the
/// jitter changes when the torque is sampled and how long it is held, an error of order
/// 5 % h of the loop's own discretisation (the tracking error at 1 kHz is itself a few
/// discretisation errors, so a quarter of it is a generous but failing bound); the detection
/// dwell is measured on t, but the estimate crosses the threshold a few samples earlier or
/// later (10 ms at most over five seeds tried, whose RMS errors stayed within 5 %), so 20 ms is
/// the bound.
#[test]
fn a_jittered_loop_tracks_and_diagnoses_as_the_regular_one() {
    let regular = jittered_loop(0.0, 1);
    let jittered = jittered_loop(0.049, 0x5eed);
    assert_eq!(regular.statuses.keys().copied().collect::<Vec<_>>(), vec![0]);
    assert_eq!(jittered.statuses.keys().copied().collect::<Vec<_>>(), vec![0], "{:?}", jittered.statuses);
    for i in 0..3 {
        let (a, b) = (regular.rms_error[i], jittered.rms_error[i]);
        eprintln!("joint {}: rms tracking error regular {a:e}, jittered {b:e}", i + 1);
        assert!((b - a).abs() <= 0.25 * a, "joint {}: rms error regular {a:e}, jittered {b:e}", i + 1);
    }
    for (j, (a, b)) in regular.detection.iter().zip(&jittered.detection).enumerate() {
        eprintln!("observer {j}: detection regular {a:?}, jittered {b:?}");
        for i in 0..3 {
            match (a[i], b[i]) {
                (Some(a), Some(b)) => assert!((a - b).abs() <= 0.02, "observer {j} joint {}: {a} vs {b}", i + 1),
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "observer {j} joint {}", i + 1),
            }
        }
    }
    assert_eq!(regular.kinds, jittered.kinds);
    for (a, b) in regular.losses.iter().zip(&jittered.losses) {
        eprintln!("losses regular {a:?}, jittered {b:?}");
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() <= 0.05 || (a[i].is_nan() && b[i].is_nan()), "{a:?} vs {b:?}");
        }
    }
}
