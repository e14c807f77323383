//! Helpers shared by the integration tests that run the `spamplan` binary.
#![allow(dead_code)]

use std::path::Path;
use std::process::Output;

use assert_cmd::Command;

/// A copy of the shipped stapler (xml + grasp file) in `dir` as
/// `my_stapler`, its grasp text edited by `edit`; returns the xml's path.
pub fn copy_stapler(dir: &Path, edit: impl Fn(String) -> String) -> std::path::PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/objects");
    let xml = dir.join("my_stapler.xml");
    std::fs::copy(src.join("stapler.xml"), &xml).unwrap();
    let toml = std::fs::read_to_string(src.join("stapler.grasp.toml")).unwrap();
    std::fs::write(dir.join("my_stapler.grasp.toml"), edit(toml)).unwrap();
    xml
}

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

/// Runs `spamplan ARGS` in `cwd`, sends it Ctrl-C (SIGINT) once `csv` holds
/// `rows` data rows, and returns its output after asserting it exited with
/// 130; its last stderr line is returned with it.
pub fn interrupted_after_rows(
    cwd: &Path,
    args: &[&str],
    csv: &Path,
    rows: usize,
) -> (Output, String) {
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("spamplan"))
        .current_dir(cwd)
        .args(args)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let written =
        || std::fs::read_to_string(csv).map_or(0, |t| t.lines().count().saturating_sub(1));
    while written() < rows {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before Ctrl-C"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    let kill = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(130), "{err}");
    let last = err.trim_end().lines().last().unwrap_or("").to_string();
    (o, last)
}
