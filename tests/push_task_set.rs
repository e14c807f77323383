//! The hard push task set (`--tasks hard`, `push --task NAME`) on the real
//! Katana scene: every task rests where it is put and is the task its name
//! says; one runs end to end through the bench.

use std::sync::Arc;

mod common;

use assert_cmd::Command;
use common::{one_error_line, spamplan};
use spamplan::mujoco::Model;
use spamplan::push::task_set::{class_and_yaw, hard_task, pose_of, HARD};
use spamplan::push::{Katana, PushWorld};

fn scene() -> (PushWorld, Katana) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/push/katana_polyflap.xml");
    let model = Arc::new(Model::from_file(path).expect("katana_polyflap.xml loads"));
    PushWorld::katana(model).expect("arm and polyflap found by name")
}

#[test]
fn every_hard_task_rests_in_the_workspace_and_is_what_its_name_says() {
    let (world, arm) = scene();
    let s = world.workspace.sector.expect("a sector");
    let mut names: Vec<&str> = HARD.iter().map(|t| t.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), 10, "ten distinct names");
    for def in &HARD {
        let task = def
            .task(&world, &arm)
            .unwrap_or_else(|e| panic!("{}: {e}", def.name));
        task.validate(&world).unwrap();
        let (trans, rot) = task.separation();
        let (c0, y0) = class_and_yaw(&task.start);
        let (c1, y1) = class_and_yaw(&task.goal);
        assert_eq!(
            (c0, c1),
            (def.start.class, def.goal.class),
            "{}: the settled poses keep their resting classes",
            def.name
        );
        // the settled yaw is the one asked for, within the settling tolerance
        let asked = pose_of(&world, &def.goal).unwrap();
        let (_, y_asked) = class_and_yaw(&asked);
        let dyaw = ((y1 - y_asked + 540.0) % 360.0 - 180.0).abs();
        assert!(dyaw < 3.0, "{}: goal yaw {y1}° vs {y_asked}°", def.name);
        if def.name.contains("in_place") {
            assert!(trans < 0.02, "{}: in place, {trans} m", def.name);
        }
        if def.name.starts_with("yaw") {
            let turn = ((y1 - y0 + 540.0) % 360.0 - 180.0).abs();
            assert!((turn - def.goal.yaw_deg.abs()).abs() < 3.0, "{}", def.name);
        }
        if c0 != c1 {
            assert!(rot > 40.0, "{}: a tip-over turns {rot}°", def.name);
        }
        if def.start.u > 0.9 {
            let r = (task.start.translation.vector.xy() - s.centre).norm();
            assert!(r > s.r_max - 0.02, "{}: starts at r = {r} m", def.name);
        }
    }
    assert!(hard_task("yaw180_in_place").is_some() && hard_task("nothing").is_none());
}

#[test]
fn push_names_an_unknown_task_and_lists_the_known_ones() {
    let out = spamplan(env!("CARGO_MANIFEST_DIR").as_ref())
        .args(["push", "--task", "backflip", "--max-iterations", "1"])
        .output()
        .unwrap();
    let line = one_error_line(&out);
    assert!(line.contains("--task: unknown task 'backflip'"), "{line}");
    assert!(
        line.contains("yaw90_in_place") && line.contains("edge_yaw90"),
        "{line}"
    );
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn the_bench_runs_the_first_hard_task_and_reports_it_per_task() {
    let out = tempfile::tempdir().unwrap();
    Command::cargo_bin("spamplan")
        .unwrap()
        .args([
            "bench", "--suite", "push", "--tasks", "hard", "--trials", "1",
        ])
        .args(["--configs", "N=8", "--perturb", "0", "--replan", "warm"])
        .arg("--out")
        .arg(out.path())
        .assert()
        .success();
    let tasks = std::fs::read_to_string(out.path().join("push_tasks.csv")).unwrap();
    assert_eq!(tasks.lines().count(), 2, "{tasks}");
    assert!(tasks
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("0,yaw90_in_place,"));
    let runs = std::fs::read_to_string(out.path().join("push_runs.csv")).unwrap();
    let row = runs.lines().nth(1).unwrap();
    assert!(row.contains(",reached,"), "{row}");
    let summary = std::fs::read_to_string(out.path().join("summary.md")).unwrap();
    assert!(summary.contains("### Per task"), "{summary}");
    assert!(
        summary.contains("| yaw90_in_place | a 0° → a 90°"),
        "{summary}"
    );
}
