//! Ctrl-C (SIGINT) during a sweep: the run stops at once, every row already
//! written is complete, and `--resume` continues to exactly what an
//! uninterrupted run gives.
//!
//! Rows are appended one at a time and flushed ([`super::sweep::Appender`]),
//! each while holding [`row_guard`]. The handler takes the same lock before it
//! exits, so it never cuts a row in half; a trial whose rows were not all
//! written yet is simply run again by `--resume` (its seeds do not depend on
//! what ran before it).

use std::sync::{Mutex, MutexGuard, Once};

static ROWS: Mutex<()> = Mutex::new(());
static INSTALL: Once = Once::new();

/// Exit status of a run stopped by SIGINT (128 + 2, as shells report it).
pub const EXIT_INTERRUPTED: i32 = 130;

/// Held while one row is written and flushed.
pub fn row_guard() -> MutexGuard<'static, ()> {
    ROWS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Installs the SIGINT handler of a sweep (once per process). `what` names
/// the run in the message, e.g. "bench".
pub fn install(what: &'static str) {
    install_with(what, || {
        "the rows written so far are complete; run it again with --resume to continue".into()
    });
}

/// Installs a SIGINT handler (once per process) that prints
/// `error: WHAT interrupted (Ctrl-C): REPORT` with `report()` computed at
/// the interruption, and exits with [`EXIT_INTERRUPTED`].
pub fn install_with(what: &'static str, report: impl Fn() -> String + Send + 'static) {
    INSTALL.call_once(|| {
        let installed = ctrlc::set_handler(move || {
            let _rows = row_guard();
            eprintln!("\nerror: {what} interrupted (Ctrl-C): {}", report());
            std::process::exit(EXIT_INTERRUPTED);
        });
        if let Err(e) = installed {
            eprintln!("warning: no Ctrl-C handler ({e}); an interrupted run may leave a cut row, which --resume drops");
        }
    });
}
