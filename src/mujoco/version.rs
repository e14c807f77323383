//! Run-time check that the linked libmujoco is the 2.2 series we were built for.

use std::ffi::CStr;

use super::error::{MjError, MjResult};
use super::{ffi, handlers};

/// MuJoCo's version string, e.g. "2.2.2".
pub fn string() -> String {
    // SAFETY: mj_versionString returns a pointer to a static NUL-terminated string.
    unsafe { CStr::from_ptr(ffi::mj_versionString()) }
        .to_string_lossy()
        .into_owned()
}

/// `mj_version()`, e.g. 222 for 2.2.2.
pub fn number() -> i32 {
    // SAFETY: mj_version takes no arguments and only returns a constant.
    unsafe { ffi::mj_version() }
}

/// Errs unless the library is 2.2.x. Also installs the error hooks.
pub fn check() -> MjResult<()> {
    handlers::install();
    let v = number();
    if (220..230).contains(&v) {
        Ok(())
    } else {
        Err(MjError::Version { found: string() })
    }
}
