//! What controller and plant handles share: a mark that tells a live handle from a NULL, freed
//! or foreign pointer, construction from scenario text with the message written back, and a
//! NULL-safe free.

use std::ffi::{c_char, c_int};

use ftc_core::run::AnyRun;

use crate::error::*;

/// A type handed to C as an opaque pointer. `mark` is `MARK` while the handle is alive and 0
/// once freed, so a double free or a stale pointer is caught on a best-effort basis (reading
/// freed memory is still undefined behaviour; the check only makes the common mistake loud).
pub(crate) trait Handle: Sized {
    const MARK: u64;
    fn mark(&mut self) -> &mut u64;
    fn is_live(&self) -> bool;
}

/// # Safety
/// `h` is NULL or a pointer returned by this library's constructor for `H`, not yet freed.
pub(crate) unsafe fn get<'a, H: Handle>(h: *const H) -> Result<&'a H, c_int> {
    // SAFETY: per the contract, a non-NULL `h` points to an `H`.
    match unsafe { h.as_ref() } {
        None => Err(FTC_ERR_NULL),
        Some(x) if x.is_live() => Ok(x),
        Some(_) => Err(FTC_ERR_INVALID_HANDLE),
    }
}

/// # Safety
/// As [`get`], and no other reference to `*h` is in use (one thread at a time).
pub(crate) unsafe fn get_mut<'a, H: Handle>(h: *mut H) -> Result<&'a mut H, c_int> {
    // SAFETY: per the contract, a non-NULL `h` points to an `H`.
    match unsafe { h.as_mut() } {
        None => Err(FTC_ERR_NULL),
        Some(x) if x.is_live() => Ok(x),
        Some(_) => Err(FTC_ERR_INVALID_HANDLE),
    }
}

/// A new handle from scenario text via `make`, or NULL with the message in `err` ("" on
/// success); `what` names the handle in the message of a panic.
///
/// # Safety
/// `text` is NULL or NUL-terminated; `err` is NULL or valid for `err_len` bytes.
pub(crate) unsafe fn build<H: Handle>(text: *const c_char, err: *mut c_char, err_len: usize, what: &'static str, make: impl FnOnce(AnyRun) -> H) -> *mut H {
    let built = guard(Err(crate::scenario::BuildError::Panic(what)), || {
        // SAFETY: forwarded caller contract.
        unsafe { crate::scenario::prepare(text) }.map(make)
    });
    // SAFETY: forwarded caller contract on `err`.
    unsafe { write_text(err, err_len, &built.as_ref().err().map_or(String::new(), ToString::to_string)) };
    match built {
        Ok(x) => Box::into_raw(Box::new(x)),
        Err(_) => std::ptr::null_mut(),
    }
}

/// Frees a live handle; NULL and non-live pointers are ignored.
///
/// # Safety
/// `h` is NULL or a pointer from [`build`] for `H`, freed at most once.
pub(crate) unsafe fn free<H: Handle>(h: *mut H) {
    guard((), || {
        // SAFETY: forwarded caller contract.
        if let Ok(x) = unsafe { get_mut(h) } {
            *x.mark() = 0;
            // SAFETY: `h` came from Box::into_raw in `build`.
            drop(unsafe { Box::from_raw(h) });
        }
    })
}
