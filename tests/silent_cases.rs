//! The inputs that used to give a silently wrong result: each is now one
//! error line naming the bad thing, before anything is written.

mod common;

use std::path::Path;

use common::{one_error_line, spamplan};

fn mjcf() -> String {
    format!("{}/mjcf", env!("CARGO_MANIFEST_DIR"))
}

/// A one-trial grasp sweep of the stapler with seed `seed` into `out`.
fn grasp_run(out: &Path, seed: &str, extra: &[&str]) -> std::process::Output {
    spamplan(out.parent().unwrap())
        .args([
            "bench",
            "--suite",
            "grasp",
            "--objects",
            "stapler",
            "--views",
            "1",
            "--pose-error",
            "0",
            "--trials",
            "1",
            "--threads",
            "1",
            "--seed",
            seed,
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
#[ignore = "slow (a minute): run with --include-ignored, as CI does"]
fn resume_and_merge_refuse_rows_of_another_seed() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert!(grasp_run(&a, "1", &[]).status.success());
    let before = std::fs::read(a.join("grasp_runs.csv")).unwrap();
    // resume with another seed: refused, rows untouched
    let err = one_error_line(&grasp_run(&a, "2", &["--resume"]));
    assert!(
        err.contains("seed = 1") && err.contains("seed = 2"),
        "{err}"
    );
    assert_eq!(std::fs::read(a.join("grasp_runs.csv")).unwrap(), before);
    // resume with another belief size: refused too
    let err = one_error_line(&grasp_run(&a, "1", &["--resume", "--belief-draws", "4"]));
    assert!(
        err.contains("belief_draws = (absent)") && err.contains("belief_draws = 4"),
        "{err}"
    );
    assert_eq!(std::fs::read(a.join("grasp_runs.csv")).unwrap(), before);
    // resume with the other belief update (the sequential filter): refused too
    let err = one_error_line(&grasp_run(&a, "1", &["--resume", "--moves", "0"]));
    assert!(
        err.contains("moves = (absent)") && err.contains("moves = 5"),
        "{err}"
    );
    assert_eq!(std::fs::read(a.join("grasp_runs.csv")).unwrap(), before);
    // merge of a seed-1 and a seed-2 directory: refused, nothing written
    assert!(grasp_run(&b, "2", &[]).status.success());
    let merged = dir.path().join("merged");
    let out = spamplan(dir.path())
        .args(["merge", a.to_str().unwrap(), b.to_str().unwrap(), "--out"])
        .arg(&merged)
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(
        err.contains("seed = 1") && err.contains("seed = 2"),
        "{err}"
    );
    assert!(!merged.join("grasp_runs.csv").exists());
}

#[test]
fn a_nan_in_a_grasp_file_is_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let objects = format!("{}/objects", mjcf());
    let xml = dir.path().join("nanstapler.xml");
    std::fs::copy(format!("{objects}/stapler.xml"), &xml).unwrap();
    let grasp = std::fs::read_to_string(format!("{objects}/stapler.grasp.toml")).unwrap();
    let line = grasp.lines().find(|l| l.starts_with("wrist_pos")).unwrap();
    let bad = grasp.replace(line, "wrist_pos = [nan, -0.0305, 0.25]");
    std::fs::write(dir.path().join("nanstapler.grasp.toml"), bad).unwrap();
    let out = spamplan(dir.path())
        .args(["grasp", "--object", xml.to_str().unwrap(), "--views", "0"])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(
        err.contains("nanstapler.grasp.toml") && err.contains("grasp.wrist_pos[0] = NaN"),
        "{err}"
    );
}

/// The one error line of `spamplan scene FILE` on MJCF text `xml` written to `dir/FILE`.
fn scene_error(dir: &Path, file: &str, xml: &str) -> String {
    std::fs::write(dir.join(file), xml).unwrap();
    one_error_line(&spamplan(dir).args(["scene", file]).output().unwrap())
}

#[test]
fn a_nan_mass_and_a_diverging_timestep_are_refused_at_load() {
    let dir = tempfile::tempdir().unwrap();
    let body = |attrs: &str, opt: &str| {
        format!(
            "<mujoco>{opt}\n<worldbody><geom type=\"plane\" size=\"1 1 0.1\"/>\n<body pos=\"0 0 0.2\"><freejoint/>\n<geom type=\"box\" size=\"0.05 0.05 0.05\" {attrs}/></body></worldbody></mujoco>"
        )
    };
    let err = scene_error(dir.path(), "nan.xml", &body("mass=\"nan\"", ""));
    assert!(
        err.contains("nan.xml") && err.contains("mass=\"nan\"") && err.contains("line 4"),
        "{err}"
    );
    let err = scene_error(
        dir.path(),
        "fast.xml",
        &body("", "<option timestep=\"5\"/>"),
    );
    assert!(
        err.contains("timestep=\"5\"") && err.contains("(0, 0.05] s"),
        "{err}"
    );
    let scene = format!("{}/push/finger_polyflap.xml", mjcf());
    let out = spamplan(dir.path())
        .args(["scene", &scene, "--seconds", "1e300"])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("--seconds 1e300"), "{err}");
}

#[test]
fn an_unwritable_ompl_log_is_refused_before_the_first_trial() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let t0 = std::time::Instant::now();
    let o = spamplan(dir.path())
        .args([
            "bench",
            "--suite",
            "grasp",
            "--objects",
            "stapler",
            "--trials",
            "1",
            "--out",
        ])
        .arg(&out)
        .args(["--ompl-log", "/nonexistent-dir/log.txt"])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("/nonexistent-dir/log.txt"), "{err}");
    assert!(
        !out.join("grasp_runs.csv").exists(),
        "a trial ran ({:?})",
        t0.elapsed()
    );
}

/// A copy of the shipped scenes whose `file` has gravity 1e300 m/s²: it
/// compiles, and the first step puts NaN into qacc.
fn diverging_scenes(dir: &Path, file: &str) -> std::path::PathBuf {
    let root = dir.join("mjcf");
    for sub in ["push", "grasp", "objects"] {
        std::fs::create_dir_all(root.join(sub)).unwrap();
        for e in std::fs::read_dir(Path::new(&mjcf()).join(sub)).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, root.join(sub).join(p.file_name().unwrap())).unwrap();
        }
    }
    let path = root.join(file);
    let xml = std::fs::read_to_string(&path).unwrap();
    assert!(xml.contains("<option "), "{file} has an <option>");
    std::fs::write(
        &path,
        xml.replacen("<option ", "<option gravity=\"0 0 -1e300\" ", 1),
    )
    .unwrap();
    root
}

#[test]
fn push_and_grasp_name_a_divergence_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let push = diverging_scenes(dir.path(), "push/katana_polyflap.xml");
    let out = dir.path().join("out");
    let o = spamplan(dir.path())
        .args(["push", "--mjcf", push.to_str().unwrap(), "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(
        err.contains("the simulation diverged") && err.contains("qacc"),
        "{err}"
    );
    assert!(
        !err.contains("start"),
        "not blamed on the start pose: {err}"
    );

    let dir = tempfile::tempdir().unwrap();
    let grasp = diverging_scenes(dir.path(), "grasp/robot.xml");
    let out = dir.path().join("out");
    let o = grasp_run(&out, "1", &["--mjcf", grasp.to_str().unwrap()]);
    let err = one_error_line(&o);
    assert!(err.contains("the simulation diverged"), "{err}");
    assert!(!out.join("grasp_runs.csv").exists());
}

#[test]
fn ctrl_c_during_push_reports_the_trial_so_far_and_keeps_its_nodes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let csv = out.join("push_trial_nodes.csv");
    let out_s = out.to_str().unwrap();
    let (_, last) = common::interrupted_after_rows(
        dir.path(),
        &["push", "--threads", "1", "--out", out_s],
        &csv,
        3,
    );
    assert!(
        last.starts_with("error: push interrupted (Ctrl-C): ")
            && last.contains("node(s) over 1 plan(s)"),
        "{last}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.ends_with('\n') && text.lines().count() >= 4, "{text}");
}
