//! `spamplan object check`: a shipped object passes, an edited grasp file
//! fails with the problem named, a broken one is one error line.

mod common;
use common::{one_error_line, spamplan, stdout_of};

use std::path::{Path, PathBuf};

/// A copy of the stapler (xml + grasp file) in `dir`, grasp text edited by `edit`.
fn copy_stapler(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/objects");
    let xml = dir.join("my_stapler.xml");
    std::fs::copy(src.join("stapler.xml"), &xml).unwrap();
    let toml = std::fs::read_to_string(src.join("stapler.grasp.toml")).unwrap();
    std::fs::write(dir.join("my_stapler.grasp.toml"), edit(toml)).unwrap();
    xml
}

#[test]
fn the_shipped_objects_pass_with_their_measurements() {
    let dir = tempfile::tempdir().unwrap();
    let check = |o: &str| {
        stdout_of(
            &spamplan(dir.path())
                .args(["object", "check", o])
                .output()
                .unwrap(),
        )
    };
    for o in ["jug", "coke_bottle", "spray_bottle"] {
        let out = check(o);
        assert!(out.contains("verdict      no problem found"), "{o}:\n{out}");
    }
    let out = check("stapler");
    for key in [
        "files valid",
        "grasp reachable in 36/36, home pose free in 36/36",
        "approach     open hand at the approach start",
        "open hand    at the target wrist pose",
        "closed hand",
        "thumb_dist_geom",
        "fingertips",
        "verdict      no problem found",
    ] {
        assert!(out.contains(key), "missing '{key}' in:\n{out}");
    }
}

#[test]
fn a_grasp_out_of_reach_is_a_named_problem() {
    let dir = tempfile::tempdir().unwrap();
    // the wrist 0.8 m above the stapler: out of the arm's reach over much of the region
    let xml = copy_stapler(dir.path(), |t| {
        t.replace(
            "wrist_pos = [0.02, -0.0305, 0.25]",
            "wrist_pos = [0.02, -0.0305, 0.8]",
        )
    });
    let o = spamplan(dir.path())
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("object my_stapler: 2 problem(s)"), "{err}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("the arm cannot reach the target grasp in") && out.contains("UNREACHABLE"),
        "{out}"
    );
}

#[test]
fn fingers_that_close_on_air_are_a_named_problem() {
    let dir = tempfile::tempdir().unwrap();
    // the wrist 6 cm higher: reachable, but the closed fingers miss the stapler
    let xml = copy_stapler(dir.path(), |t| {
        t.replace(
            "wrist_pos = [0.02, -0.0305, 0.25]",
            "wrist_pos = [0.02, -0.0305, 0.31]",
        )
    });
    let o = spamplan(dir.path())
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("object my_stapler: 1 problem(s)"), "{err}");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("the grasp closes on air"), "{out}");
}

#[test]
fn a_missing_grasp_file_is_one_error_line() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    std::fs::remove_file(dir.path().join("my_stapler.grasp.toml")).unwrap();
    let o = spamplan(dir.path())
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("my_stapler.grasp.toml"), "{err}");
}
