//! The C ABI of ftc: the online fault-tolerant controller and a scenario's true plant behind
//! opaque handles, so a robot's control thread written in C or C++ runs the same block that
//! `ftc run` simulates.
//!
//! Every entry point is `extern "C"`, checks its pointers, and catches panics: nothing
//! unwinds into C. Status codes are `int`, 0 on success; positive codes are the online
//! block's step statuses, negative codes are ABI errors (NULL pointer, invalid handle, ...).
//!
//! Thread-safety: a handle may be used from one thread at a time (calls on the same handle
//! must not overlap); distinct handles are independent and may be used from different
//! threads concurrently. The header `include/ftc.h` is generated from this crate by cbindgen
//! (see `tests/header.rs`).

#![warn(missing_docs)]

mod controller;
mod diagnosis;
mod error;
mod handle;
mod plant;
mod scenario;

pub use controller::*;
pub use diagnosis::*;
pub use error::*;
pub use plant::*;

use std::ffi::{c_char, c_int, CStr};

/// The crate version, e.g. "0.1.0" (static storage; never free it).
#[no_mangle]
pub extern "C" fn ftc_version() -> *const c_char {
    const VERSION: &CStr = match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
        Ok(v) => v,
        Err(_) => panic!("the version has no interior NUL"),
    };
    VERSION.as_ptr()
}

/// A static, NUL-terminated English description of any status code this library returns
/// (never NULL; unknown codes get "unknown status code"; never free it).
#[no_mangle]
pub extern "C" fn ftc_status_message(status: c_int) -> *const c_char {
    error::message(status).as_ptr()
}
