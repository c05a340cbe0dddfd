//! The online block's clock: what the interval between two steps' sample times means.
//!
//! After a step at t_prev the observers stand at t_prev + h. The next step at t finds them
//! `lead = (t_prev + h) - t` ahead of it (behind when negative). A lead within rounding of zero
//! is the regular clock: everything runs exactly as with a caller that steps at t = k h. A late
//! step (lead < 0) first catches the observers up over -lead with the previous step's inputs
//! held; an early one (lead > 0) advances them over h - lead at its end, so that after every
//! accepted step they stand at t + h. The book's "The clock" (design/online-block.md) has the
//! table of cases.

use super::Status;

/// The jitter band: a measured interval within `(1 +- JITTER) h` is a normal step (status 0).
pub const JITTER: f64 = 0.1;

/// Default of `online.max_clock_gap`: the longest interval, in sample periods h, that the block
/// still catches up over (a missed sample); beyond it the step is a clock jump.
pub const DEFAULT_MAX_CLOCK_GAP: f64 = 10.0;

/// Allowed `online.max_clock_gap`, in sample periods: above the jitter band's `1 + JITTER`
/// (exclusive) and at most this (a catch-up costs one observer advance per period of the gap,
/// all inside one step).
pub const MAX_CLOCK_GAP_LIMIT: f64 = 1000.0;

/// |lead| at or below `REGULAR h` counts as zero: a regular clock.
pub const REGULAR: f64 = 1e-9;

/// How a step's sample time relates to the previous accepted one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Tick {
    /// The step runs: the observers stand `lead` s ahead of t (behind when negative; exactly 0
    /// on a regular clock), `interval` s after the previous step (exactly h on a regular
    /// clock); `status` is what it reports with its valid torque.
    Run { lead: f64, interval: f64, status: Status },
    /// The step is refused with this status (repeated, backward, jump); `value` is t - t_prev,
    /// or t itself when it is not finite.
    Refuse { status: Status, value: f64 },
}

/// The tolerance on |lead| for a regular clock: `REGULAR h`, or a few rounding units of t
/// when they are larger (at t = 86400 s one unit is 1.5e-11 s, above 1e-9 of a 1 ms period;
/// `(t_prev + h) - t` for t = k h carries up to about two of them).
fn regular_tolerance(t: f64, h: f64) -> f64 {
    (REGULAR * h).max(8.0 * f64::EPSILON * t.abs())
}

/// Classifies sample time t after the accepted step at `previous` (None: the first step since
/// a reset, which accepts any finite t), for period h and the largest gap `max_gap` (in h).
pub(crate) fn tick(t: f64, previous: Option<f64>, h: f64, max_gap: f64) -> Tick {
    if !t.is_finite() {
        return Tick::Refuse { status: Status::BackwardTimestamp, value: t };
    }
    let Some(p) = previous else {
        return Tick::Run { lead: 0.0, interval: h, status: Status::Ok };
    };
    let interval = t - p;
    if interval < 0.0 {
        return Tick::Refuse { status: Status::BackwardTimestamp, value: interval };
    }
    if interval == 0.0 {
        return Tick::Refuse { status: Status::RepeatedTimestamp, value: interval };
    }
    // A gap of exactly max_gap periods, as the caller's t = k h gives it, is still caught up.
    if interval > max_gap * h + regular_tolerance(t, h) {
        return Tick::Refuse { status: Status::ClockJump, value: interval };
    }
    let lead = (p + h) - t;
    if lead.abs() <= regular_tolerance(t, h) {
        return Tick::Run { lead: 0.0, interval: h, status: Status::Ok };
    }
    let status = if interval < (1.0 - JITTER) * h {
        Status::EarlySample
    } else if interval > (1.0 + JITTER) * h {
        Status::SamplesMissed
    } else {
        Status::Ok
    };
    Tick::Run { lead, interval, status }
}

/// Pieces of at most h that cover `span` s: (count, length). The observers' integrators are
/// tuned for one period; a catch-up over several takes one advance per period.
/// A span of k periods up to rounding takes k pieces, not k + 1.
pub(crate) fn pieces(span: f64, h: f64) -> (usize, f64) {
    let n = (span / h - REGULAR).ceil().max(1.0);
    (n as usize, span / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f64 = 1e-3;

    fn run(t: f64, p: f64) -> (f64, f64, Status) {
        match tick(t, Some(p), H, DEFAULT_MAX_CLOCK_GAP) {
            Tick::Run { lead, interval, status } => (lead, interval, status),
            other => panic!("refused: {other:?}"),
        }
    }

    fn refused(t: f64, p: f64) -> Status {
        match tick(t, Some(p), H, DEFAULT_MAX_CLOCK_GAP) {
            Tick::Refuse { status, .. } => status,
            other => panic!("ran: {other:?}"),
        }
    }

    #[test]
    fn a_regular_clock_is_exactly_h_for_a_day() {
        for k in [1_u64, 2, 3, 1000, 123_457, 3_600_000, 86_399_999, 86_400_000] {
            let (t, p) = (k as f64 * H, (k - 1) as f64 * H);
            assert_eq!(run(t, p), (0.0, H, Status::Ok), "k = {k}");
        }
    }

    #[test]
    fn each_case_of_the_table() {
        let p = 1.0;
        let (lead, dt, s) = run(p + 1.05 * H, p);
        assert_eq!(s, Status::Ok);
        assert!((lead + 0.05 * H).abs() < 1e-15 && (dt - 1.05 * H).abs() < 1e-15);
        assert_eq!(run(p + 0.95 * H, p).2, Status::Ok);
        assert_eq!(run(p + 0.5 * H, p).2, Status::EarlySample);
        assert_eq!(run(p + 3.0 * H, p).2, Status::SamplesMissed);
        assert_eq!(run(p + 10.0 * H, p).2, Status::SamplesMissed);
        assert_eq!(refused(p + 10.5 * H, p), Status::ClockJump);
        assert_eq!(refused(1e9, p), Status::ClockJump);
        assert_eq!(refused(p, p), Status::RepeatedTimestamp);
        assert_eq!(refused(p - H, p), Status::BackwardTimestamp);
        assert_eq!(refused(f64::NAN, p), Status::BackwardTimestamp);
        assert!(matches!(tick(f64::INFINITY, None, H, 10.0), Tick::Refuse { status: Status::BackwardTimestamp, .. }));
        assert_eq!(tick(7.25, None, H, 10.0), Tick::Run { lead: 0.0, interval: H, status: Status::Ok });
    }

    #[test]
    fn catch_up_pieces_are_at_most_one_period() {
        assert_eq!(pieces(0.4 * H, H), (1, 0.4 * H));
        assert_eq!(pieces(H, H), (1, H));
        assert_eq!(pieces(2.0 * H * (1.0 + 1e-15), H).0, 2, "rounding does not add a piece");
        let (n, len) = pieces(2.5 * H, H);
        assert_eq!(n, 3);
        assert!(len <= H && (n as f64 * len - 2.5 * H).abs() < 1e-15);
    }
}
