//! The push suite as a sweep: shards merge into the single-machine result,
//! `--resume` completes a partial run without duplicates, and the CSVs do not
//! depend on the thread count (issue 3 item 9, issue 7 items 6–8).

use std::path::Path;

use assert_cmd::Command;

/// Runs `spamplan bench --suite push --quick --robot finger --trials 1` with
/// extra args. Each trial stops at 30 nodes over all its plans (status
/// `node_limit`, after 4 re-plans): the sweep's bookkeeping is under test
/// here, not whether the planner reaches the goal, and the cap halves the
/// test's time.
fn bench(out: &Path, extra: &[&str]) {
    let mut c = Command::cargo_bin("spamplan").unwrap();
    let o = c
        .args([
            "bench",
            "--suite",
            "push",
            "--quick",
            "--robot",
            "finger",
            "--trials",
            "1",
            "--seed",
            "3",
            "--max-total-nodes",
            "30",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// push_runs.csv without its timing columns (planning_time_s, steps_per_s,
/// mj_step_share, stepping_steps_per_s) and the thread count they ran on.
fn runs_without_timing(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("push_runs.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let skip: Vec<usize> = [
        "planning_time_s",
        "steps_per_s",
        "mj_step_share",
        "stepping_steps_per_s",
        "threads",
    ]
    .iter()
    .map(|c| header.iter().position(|h| h == c).unwrap())
    .collect();
    lines
        .map(|l| {
            l.split(',')
                .enumerate()
                .filter(|(i, _)| !skip.contains(i))
                .map(|(_, v)| v)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

fn node_keys(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("push_nodes.csv")).unwrap();
    // config … rho: the 11 columns before the timing column elapsed_s
    text.lines()
        .map(|l| l.split(',').take(11).collect::<Vec<_>>().join(","))
        .collect()
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn shards_merge_and_resume_reproduce_the_single_run() {
    let tmp = tempfile::tempdir().unwrap();
    let single = tmp.path().join("single");
    bench(
        &single,
        &[
            "--threads",
            "1",
            "--ompl-log",
            tmp.path().join("push.log").to_str().unwrap(),
        ],
    );
    let runs = runs_without_timing(&single);
    assert_eq!(runs.len(), 4, "4 configurations × 1 trial");
    for png in [
        "push_fig5_1.png",
        "push_fig5_2.png",
        "push_replan_budget.png",
    ] {
        assert!(single.join(png).exists(), "{png}");
    }
    // push_meta.json: the planner's steps/s next to mujoco-testspeed's.
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("push_meta.json")).unwrap())
            .unwrap();
    let speed = &meta["speed"];
    assert_eq!(speed["threads"], 1, "{speed}");
    assert_eq!(speed["scene"], "push/finger_polyflap.xml", "{speed}");
    assert!(
        speed["planner_steps_per_s"].as_f64().unwrap() > 1000.0,
        "{speed}"
    );
    let share = speed["mj_step_share"].as_f64().unwrap();
    assert!(share > 0.2 && share <= 1.0, "{speed}");
    let log = std::fs::read_to_string(tmp.path().join("push.log")).unwrap();
    assert!(
        log.contains("4 planners") && log.contains("push_N=8") && log.contains("time REAL"),
        "{log}"
    );
    // read back by the grammar ompl_benchmark_statistics.py follows
    let parsed = spamplan::bench::ompl_log::parse(&log).unwrap_or_else(|e| panic!("{e}\n{log}"));
    assert_eq!(parsed.seed, 3);
    assert_eq!(parsed.planners.len(), 4);
    for p in &parsed.planners {
        assert_eq!(p.runs.len(), 1, "{}", p.name);
        assert!(p.properties.contains(&(
            "solved".into(),
            spamplan::bench::ompl_log::OmplType::Boolean
        )));
    }

    // A selection of configurations: the same rows as in the whole sweep.
    let some = tmp.path().join("some");
    bench(&some, &["--configs", "nRRT, N=8"]);
    let want: Vec<String> = runs
        .iter()
        .filter(|r| r.starts_with("N=8,") || r.starts_with("nRRT,"))
        .cloned()
        .collect();
    assert_eq!(runs_without_timing(&some), want);
    // Resumed with one more configuration: the meta lists all three it holds.
    bench(&some, &["--configs", "N=4", "--resume"]);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(some.join("push_meta.json")).unwrap())
            .unwrap();
    let labels: Vec<&str> = meta["configs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["N=4", "N=8", "nRRT"]);

    // Shards on two threads + merge = the single run on one thread: the
    // rows depend neither on sharding, nor on the thread count, nor on what
    // runs side by side (two trials, or one trial's candidates).
    let (s0, s1, merged) = (
        tmp.path().join("s0"),
        tmp.path().join("s1"),
        tmp.path().join("merged"),
    );
    bench(
        &s0,
        &["--shard", "0/2", "--threads", "2", "--parallel", "trials"],
    );
    bench(&s1, &["--shard", "1/2", "--threads", "2"]);
    let speed = |dir: &Path| -> serde_json::Value {
        let meta: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("push_meta.json")).unwrap())
                .unwrap();
        meta["speed"].clone()
    };
    assert_eq!(speed(&s0)["trials_side_by_side"], 2, "{}", speed(&s0));
    assert_eq!(speed(&s1)["trials_side_by_side"], 1, "{}", speed(&s1));
    assert_eq!(
        runs_without_timing(&s0).len() + runs_without_timing(&s1).len(),
        4
    );
    let o = Command::cargo_bin("spamplan")
        .unwrap()
        .args([
            "merge",
            s0.to_str().unwrap(),
            s1.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(runs_without_timing(&merged), runs);
    assert_eq!(node_keys(&merged), node_keys(&single));

    // Resume a partial run (shard 0's output, plus a cut-off last line) to completion.
    let resumed = tmp.path().join("resumed");
    std::fs::create_dir_all(&resumed).unwrap();
    for f in ["push_runs.csv", "push_nodes.csv"] {
        std::fs::copy(s0.join(f), resumed.join(f)).unwrap();
    }
    let mut runs_csv = std::fs::read_to_string(resumed.join("push_runs.csv")).unwrap();
    runs_csv.push_str("N=8,0,12"); // an interrupted write
    std::fs::write(resumed.join("push_runs.csv"), runs_csv).unwrap();
    bench(&resumed, &["--resume"]);
    assert_eq!(
        runs_without_timing(&resumed),
        runs,
        "resume completes the sweep in the single run's order, with no repeats or duplicates"
    );
    assert_eq!(node_keys(&resumed), node_keys(&single));

    // `plot` redraws from the CSVs alone.
    std::fs::remove_file(merged.join("push_fig5_1.png")).unwrap();
    let o = Command::cargo_bin("spamplan")
        .unwrap()
        .args(["plot", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(merged.join("push_fig5_1.png").exists());
}

#[test]
fn bad_sweep_arguments_are_one_line_errors() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [
        vec!["bench", "--shard", "2/2"],
        vec!["bench", "--shard", "x"],
        vec!["bench", "--suite", "push", "--configs", "N=5"],
        vec!["merge", "/no/such/dir"],
        vec!["plot", "/no/such/dir"],
    ] {
        let o = Command::cargo_bin("spamplan")
            .unwrap()
            .current_dir(tmp.path())
            .args(&args)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}
