//! An installed `spamplan` needs no checkout: the shipped MJCF scenes and
//! objects are compiled in, and `--mjcf DIR` still overrides them.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Linux's errno for "text file busy".
const ETXTBSY: i32 = 26;

/// Runs `bin` in `cwd` (no `mjcf/` there) with `args`; its stderr on failure.
fn run(bin: &Path, cwd: &Path, args: &[&str]) -> String {
    // A binary copied just now can be "busy" for a moment: a process the
    // other test forks meanwhile holds the copy's write descriptor until it
    // execs (Linux ETXTBSY), so retry that error briefly.
    let mut tries = 0;
    let o = loop {
        match Command::new(bin).current_dir(cwd).args(args).output() {
            Err(e) if e.raw_os_error() == Some(ETXTBSY) && tries < 50 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            r => break r.unwrap(),
        }
    };
    assert!(
        o.status.success(),
        "{bin:?} {args:?} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr)
}

/// A true-pose ELEMENTARY trial on the shipped stapler, and what its log says.
const GRASP_TRIAL: (&[&str], &str) = (
    &[
        "grasp",
        "--object",
        "stapler",
        "--views",
        "0",
        "--strategy",
        "elementary",
        "--out",
        "out",
    ],
    "ELEMENTARY",
);

/// One view of the shipped stapler, perceived, and what its log says.
const PERCEIVE_STAPLER: (&[&str], &str) = (
    &[
        "perceive", "--object", "stapler", "--views", "1", "--out", "out",
    ],
    "stapler (model:",
);

/// What a binary needs to run from a directory without `mjcf/`: the physics
/// suite over every shipped scene, then `object_command` on the shipped
/// stapler (its model and grasp files), and `--mjcf` still overriding the
/// shipped tree.
fn works_without_a_checkout(bin: &Path, (object_command, expect): (&[&str], &str)) {
    let cwd = tempfile::tempdir().unwrap();
    assert!(!cwd.path().join("mjcf").exists());
    run(
        bin,
        cwd.path(),
        &["bench", "--suite", "physics", "--quick", "--out", "out"],
    );
    let csv = std::fs::read_to_string(cwd.path().join("out/physics.csv")).unwrap();
    for scene in [
        "push/katana_polyflap,",
        "push/finger_polyflap,",
        "grasp/robot,",
    ] {
        assert!(csv.contains(scene), "physics.csv lacks {scene}:\n{csv}");
    }
    let log = run(bin, cwd.path(), object_command);
    assert!(
        log.contains(expect),
        "{object_command:?} printed no {expect:?}:\n{log}"
    );
    // --mjcf still overrides the shipped tree
    let o = Command::new(bin)
        .current_dir(cwd.path())
        .args([
            "bench",
            "--suite",
            "physics",
            "--quick",
            "--mjcf",
            "no_such_dir",
            "--out",
            "o2",
        ])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("MJCF directory no_such_dir not found"));
}

#[test]
fn the_binary_runs_from_anywhere_on_its_shipped_scenes() {
    let bin_dir = tempfile::tempdir().unwrap();
    let bin = bin_dir.path().join("spamplan");
    std::fs::copy(assert_cmd::cargo::cargo_bin("spamplan"), &bin).unwrap();
    works_without_a_checkout(&bin, GRASP_TRIAL);
}

/// Copies the crate's sources (not `target/` or `results/`) to `to`.
fn copy_sources(from: &Path, to: &Path) {
    for entry in [
        "Cargo.toml",
        "Cargo.lock",
        "build.rs",
        "src",
        "mjcf",
        "benches",
        "examples",
        "tests",
    ] {
        let status = Command::new("cp")
            .args([
                "-r",
                from.join(entry).to_str().unwrap(),
                to.to_str().unwrap(),
            ])
            .status()
            .unwrap();
        assert!(status.success(), "copying {entry}");
    }
}

#[test]
#[ignore = "slow (a debug build of the crate): run with --include-ignored, as CI does"]
fn cargo_install_gives_a_binary_that_outlives_its_checkout() {
    let tmp = tempfile::tempdir().unwrap();
    let src = tmp.path().join("checkout");
    std::fs::create_dir_all(&src).unwrap();
    copy_sources(Path::new(env!("CARGO_MANIFEST_DIR")), &src);
    let root = tmp.path().join("root");
    // its own target directory under target/, kept between runs
    let target = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/install-test");
    let status = Command::new(env!("CARGO"))
        .args(["install", "--debug", "--locked", "--offline", "--path"])
        .arg(&src)
        .arg("--root")
        .arg(&root)
        .arg("--target-dir")
        .arg(&target)
        .status()
        .unwrap();
    assert!(status.success(), "cargo install failed");
    std::fs::remove_dir_all(&src).unwrap();
    // a debug build: a grasp trial takes minutes there (the release binary
    // above runs one); perceiving the stapler loads the same shipped files
    works_without_a_checkout(&root.join("bin/spamplan"), PERCEIVE_STAPLER);
}
