//! Routing of MuJoCo's `mju_error` / `mju_warning` into Rust.
//!
//! MuJoCo 2.2.2's default error path prints, waits on `getchar()` and calls
//! `exit(1)`; a handler that returns leaves the engine corrupted (see
//! shared/MUJOCO-2.2.md). Our handler never returns: it resumes a Rust unwind
//! carrying the message, which [`guard`] catches and turns into an `Err`.
//! Warnings get a handler too, only so that MuJoCo never writes
//! `MUJOCO_LOG.TXT`; they are surfaced by polling `mjData.warning` instead.

use std::cell::RefCell;
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use super::error::{MjError, MjResult};
use super::ffi;

/// Payload of the unwind started by [`error_hook`].
struct EnginePanic(String);

thread_local! {
    static LAST_WARNING: RefCell<Option<String>> = const { RefCell::new(None) };
}

static INSTALL: Once = Once::new();

fn message(msg: *const c_char) -> String {
    if msg.is_null() {
        return "(no message)".to_string();
    }
    // SAFETY: MuJoCo passes a NUL-terminated string that lives for the call.
    unsafe { CStr::from_ptr(msg) }
        .to_string_lossy()
        .into_owned()
}

unsafe extern "C-unwind" fn error_hook(msg: *const c_char) {
    // resume_unwind skips the panic hook: nothing is printed here.
    panic::resume_unwind(Box::new(EnginePanic(message(msg))));
}

unsafe extern "C-unwind" fn warning_hook(msg: *const c_char) {
    let text = message(msg);
    LAST_WARNING.with(|w| *w.borrow_mut() = Some(text));
}

/// Installs the hooks once per process, before any thread calls MuJoCo, and
/// the plane–cylinder collider fix (`super::collision`).
pub fn install() {
    INSTALL.call_once(|| {
        // SAFETY: the hooks are plain global function pointers; they are written
        // exactly once, inside a `Once`, before any MuJoCo call made by this crate.
        unsafe {
            ffi::mju_user_error = Some(error_hook);
            ffi::mju_user_warning = Some(warning_hook);
        }
        super::collision::install();
    });
}

/// The text of the last MuJoCo warning raised on this thread, if any (cleared on read).
pub fn take_last_warning() -> Option<String> {
    LAST_WARNING.with(|w| w.borrow_mut().take())
}

/// Runs `f`, which calls into MuJoCo, turning an `mju_error` inside it into
/// `Err(MjError::Engine)`. A genuine Rust panic inside `f` keeps unwinding.
pub fn guard<R>(call: &'static str, f: impl FnOnce() -> R) -> MjResult<R> {
    install();
    match panic::catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => Ok(r),
        Err(payload) => match payload.downcast::<EnginePanic>() {
            Ok(engine) => Err(MjError::Engine {
                call,
                message: engine.0,
            }),
            Err(other) => panic::resume_unwind(other),
        },
    }
}
