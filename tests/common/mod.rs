//! Helpers shared by the integration tests that run the `spamplan` binary.
#![allow(dead_code)]

use std::path::Path;
use std::process::Output;

use assert_cmd::Command;

/// The `spamplan` binary, run in `cwd`.
pub fn spamplan(cwd: &Path) -> Command {
    let mut c = Command::cargo_bin("spamplan").unwrap();
    c.current_dir(cwd);
    c
}

/// Asserts a failed run printed exactly one `error:` line and no panic; returns it.
pub fn one_error_line(out: &Output) -> String {
    assert!(!out.status.success(), "the command succeeded");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "expected one line, got:\n{err}"
    );
    assert!(err.starts_with("error:"), "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    err
}

/// Asserts a run succeeded; returns its stdout.
pub fn stdout_of(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).to_string()
}
