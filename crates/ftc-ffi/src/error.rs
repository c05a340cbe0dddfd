//! Status codes, the panic guard and the copy of messages into caller buffers: what every
//! entry point shares so that the ABI reports errors one way.

use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use ftc_core::online::Status;

/// Success.
pub const FTC_OK: c_int = 0;
/// A measured position or velocity is NaN or infinite; the safe torque was output.
pub const FTC_NON_FINITE_MEASUREMENT: c_int = 1;
/// A measured |q| or |q'| exceeds the scenario's `limits`; the safe torque was output.
pub const FTC_MEASUREMENT_OUT_OF_RANGE: c_int = 2;
/// The control law produced a non-finite torque; the safe torque was output.
pub const FTC_NON_FINITE_TORQUE: c_int = 3;
/// The nominal mass matrix at the measurement is singular; the safe torque was output.
pub const FTC_SINGULAR_MASS_MATRIX: c_int = 4;
/// An observer state turned non-finite. The torque of the step on which it happened is
/// valid; every later step returns this code and the safe torque until a reset.
pub const FTC_OBSERVER_DIVERGED: c_int = 5;
/// The interval since the previous step exceeded 1.1 sample periods but not the scenario's
/// `online.max_clock_gap` (a missed sample): the observers were caught up over it. The torque
/// is valid, to be applied as on FTC_OK.
pub const FTC_SAMPLES_MISSED: c_int = 6;
/// The step came less than 0.9 sample periods after the previous one. The torque is valid, to
/// be applied as on FTC_OK.
pub const FTC_EARLY_SAMPLE: c_int = 7;
/// t equals the previous step's time: nothing changed, the previous call's torque was output.
pub const FTC_REPEATED_TIMESTAMP: c_int = 8;
/// t is earlier than the previous step's time (or not finite): nothing changed, the safe
/// torque was output.
pub const FTC_BACKWARD_TIMESTAMP: c_int = 9;
/// The interval since the previous step exceeded `online.max_clock_gap` sample periods: the
/// safe torque was output and the controller reset (the observers restart from the next
/// measurement, at any later t).
pub const FTC_CLOCK_JUMP: c_int = 10;
/// A required pointer argument was NULL.
pub const FTC_ERR_NULL: c_int = -1;
/// The handle is not one this library created, or was freed (best-effort check).
pub const FTC_ERR_INVALID_HANDLE: c_int = -2;
/// The library panicked (a bug in ftc); the handle should be freed.
pub const FTC_ERR_PANIC: c_int = -3;
/// An argument is out of range (observer index, non-finite plant torque).
pub const FTC_ERR_ARGUMENT: c_int = -4;
/// The output buffer was too small; it holds the truncated, NUL-terminated text.
pub const FTC_ERR_TRUNCATED: c_int = -5;

/// The ABI's own codes with their messages (the step statuses come from ftc-core).
const ABI_MESSAGES: [(c_int, &CStr); 5] = [
    (FTC_ERR_NULL, c"a required pointer argument is NULL"),
    (FTC_ERR_INVALID_HANDLE, c"the handle is invalid (NULL, freed, or not created by ftc)"),
    (FTC_ERR_PANIC, c"internal error: ftc panicked; free the handle"),
    (FTC_ERR_ARGUMENT, c"an argument is out of range"),
    (FTC_ERR_TRUNCATED, c"the output buffer is too small; the text was truncated"),
];

const STATUSES: [Status; 11] = Status::ALL;

/// Step status messages as C strings, made once from `Status::describe` so the two never
/// disagree.
fn status_messages() -> &'static [std::ffi::CString] {
    static MESSAGES: std::sync::OnceLock<Vec<std::ffi::CString>> = std::sync::OnceLock::new();
    MESSAGES.get_or_init(|| STATUSES.iter().map(|s| std::ffi::CString::new(s.describe()).unwrap_or_default()).collect())
}

pub(crate) fn message(status: c_int) -> &'static CStr {
    if let Some((_, m)) = ABI_MESSAGES.iter().find(|(c, _)| *c == status) {
        return m;
    }
    match usize::try_from(status).ok().and_then(|i| status_messages().get(i)) {
        Some(m) => m.as_c_str(),
        None => c"unknown status code",
    }
}

/// Runs an entry point's body, turning a panic into `on_panic` (no unwinding across the ABI).
pub(crate) fn guard<T>(on_panic: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(on_panic)
}

/// Copies `text` into `buf` (capacity `len` bytes including the NUL), truncated at a UTF-8
/// boundary; returns false if it had to truncate. NULL or empty buffers receive nothing.
///
/// # Safety
/// `buf` is NULL or valid for `len` bytes of writes.
pub(crate) unsafe fn write_text(buf: *mut c_char, len: usize, text: &str) -> bool {
    if buf.is_null() || len == 0 {
        return text.is_empty();
    }
    let text = text.replace('\0', " ");
    let mut n = text.len().min(len - 1);
    while !text.is_char_boundary(n) {
        n -= 1;
    }
    // SAFETY: n < len bytes fit, and the NUL at index n is within the buffer.
    unsafe {
        std::ptr::copy_nonoverlapping(text.as_ptr(), buf.cast::<u8>(), n);
        *buf.add(n) = 0;
    }
    n == text.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_codes_match_the_online_block() {
        let ours = [
            FTC_OK,
            FTC_NON_FINITE_MEASUREMENT,
            FTC_MEASUREMENT_OUT_OF_RANGE,
            FTC_NON_FINITE_TORQUE,
            FTC_SINGULAR_MASS_MATRIX,
            FTC_OBSERVER_DIVERGED,
            FTC_SAMPLES_MISSED,
            FTC_EARLY_SAMPLE,
            FTC_REPEATED_TIMESTAMP,
            FTC_BACKWARD_TIMESTAMP,
            FTC_CLOCK_JUMP,
        ];
        assert_eq!(ours.len(), STATUSES.len());
        for (c, s) in ours.iter().zip(STATUSES) {
            assert_eq!(*c, s.code(), "{s:?}");
            assert_eq!(message(*c).to_str().unwrap(), s.describe());
        }
    }

    #[test]
    fn a_panic_becomes_its_code() {
        assert_eq!(guard(FTC_ERR_PANIC, || -> c_int { panic!("inside an entry point") }), FTC_ERR_PANIC);
    }

    #[test]
    fn truncation_keeps_utf8_and_the_nul() {
        let mut buf = [1 as c_char; 4];
        assert!(!unsafe { write_text(buf.as_mut_ptr(), 4, "ab\u{e9}") });
        assert_eq!(unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap(), "ab");
    }
}
