//! The `spamplan` binary as a user runs it (issue 2).

mod common;
use common::{one_error_line, spamplan};

fn scene() -> String {
    format!(
        "{}/mjcf/push/finger_polyflap.xml",
        env!("CARGO_MANIFEST_DIR")
    )
}

#[test]
fn scene_prints_counts_and_speed() {
    let dir = tempfile::tempdir().unwrap();
    let out = spamplan(dir.path())
        .args(["scene", &scene()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "nq 10",
        "nv 9",
        "nbody 3",
        "ngeom 4",
        "nu 3",
        "nsensor 3",
        "timestep 0.002",
        "steps/s",
    ] {
        assert!(text.contains(key), "missing '{key}' in:\n{text}");
    }
    assert!(
        text.contains("500 steps"),
        "one simulated second is 500 steps:\n{text}"
    );
}

#[test]
fn bad_scene_files_are_one_line_errors_and_leave_no_log() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.xml");
    std::fs::write(&bad, "<mujoco><worldbody><geom size='.1'/>").unwrap();
    let out = spamplan(dir.path())
        .args(["scene", bad.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("bad.xml") && err.contains("XML"), "{err}");

    let out = spamplan(dir.path())
        .args(["scene", "missing.xml"])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("missing.xml"), "{err}");
    assert!(!dir.path().join("MUJOCO_LOG.TXT").exists());
}

#[test]
fn bad_flag_values_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["bench", "--threads", "zero"],
        vec!["bench", "--threads", "0"],
        vec!["bench", "--suite", "nope"],
        vec!["scene", &scene(), "--seconds", "-1"],
        vec!["frobnicate"],
    ] {
        let out = spamplan(dir.path()).args(&args).output().unwrap();
        let err = one_error_line(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    }
    let out = spamplan(dir.path())
        .args(["bench", "--mjcf", "/no/such/dir", "--quick"])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("/no/such/dir"), "{err}");
}

#[test]
fn every_subcommand_has_help() {
    let dir = tempfile::tempdir().unwrap();
    for sub in ["scene", "bench"] {
        let out = spamplan(dir.path()).args([sub, "--help"]).output().unwrap();
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
}

#[test]
fn bench_physics_writes_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("res");
    let out = spamplan(dir.path())
        .args([
            "bench",
            "--suite",
            "physics",
            "--quick",
            "--threads",
            "2",
            "--seed",
            "7",
            "--out",
        ])
        .arg(&out_dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("physics.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "scene",
        "threads",
        "steps_per_s",
        "seed",
        "mujoco_version",
        "host_cores",
        "git_commit",
    ] {
        assert!(header.contains(&col), "column {col} missing: {header:?}");
    }
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert!(rows
        .iter()
        .any(|r| r[col("scene")] == "push/finger_polyflap" && r[col("threads")] == "1"));
    assert!(rows.iter().any(|r| r[col("threads")] == "2"));
    for r in &rows {
        assert_eq!(r[col("seed")], "7");
        assert!(r[col("mujoco_version")].starts_with("2.2"));
        assert!(r[col("steps_per_s")].parse::<f64>().unwrap() > 1000.0);
    }
    let png = std::fs::read(out_dir.join("physics.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn push_rejects_bad_goals_before_planning() {
    let dir = tempfile::tempdir().unwrap();
    for (goal, needle) in [
        ("5,5,0", "outside the workspace"),
        ("nan,0,0", "finite"),
        ("0.1,0", "x,y,yaw"),
        ("0.1,0.0,0,q", "resting class"),
    ] {
        let out = spamplan(dir.path())
            .args(["push", "--goal", goal, "--out"])
            .arg(dir.path())
            .output()
            .unwrap();
        let err = one_error_line(&out);
        assert!(err.contains(needle), "goal {goal}: {err}");
    }
    assert!(
        !dir.path().join("push_trial.png").exists(),
        "nothing is planned for a bad goal"
    );
}

#[test]
fn push_trial_writes_nodes_and_picture() {
    let dir = tempfile::tempdir().unwrap();
    let out = spamplan(dir.path())
        .args([
            "push",
            "--seed",
            "2",
            "--start",
            "0,0,0",
            "--goal",
            "0.1,0.02,20",
            "--max-iterations",
            "4",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "status",
        "final error",
        "nodes",
        "pushes",
        "re-plans",
        "planning time",
        "steps/s",
    ] {
        assert!(text.contains(key), "missing '{key}':\n{text}");
    }
    let csv = std::fs::read_to_string(dir.path().join("push_trial_nodes.csv")).unwrap();
    assert!(csv.starts_with("config,trial,seed,plan,node"), "{csv}");
    assert!(csv.lines().count() >= 2);
    let png = std::fs::read(dir.path().join("push_trial.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
}

#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    // `spamplan scene FILE | head -0`: the reader is gone before the first line
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("spamplan"))
        .args(["scene", &scene()])
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(141), "{err}");
    assert!(err.is_empty(), "no error or panic text: {err}");
}
