//! The grasp suite as a sweep (issue 7): rows for every trial × strategy, CSVs
//! that do not depend on the thread count, shards that merge into the
//! single-machine result, a killed run that resumes to it without duplicates,
//! `plot` from the CSVs alone, an OMPL log the statistics script can read, and
//! one-line errors for bad input. Real trials (one object, two view
//! conditions, one trial each), no mocks.

mod common;

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Output;

use common::{one_error_line, spamplan};
use spamplan::bench::ompl_log;

const OBJECT: &str = "stapler";

/// `spamplan bench --suite grasp` on one object, one view, an exact and a
/// 6 cm calibration, one trial each.
fn bench_args(out: &Path) -> Vec<String> {
    [
        "bench",
        "--suite",
        "grasp",
        "--objects",
        OBJECT,
        "--views",
        "1",
        "--pose-error",
        "0,6",
        "--trials",
        "1",
        "--seed",
        "3",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.to_str().unwrap().to_string()])
    .collect()
}

fn bench(out: &Path, extra: &[&str]) -> Output {
    let o = spamplan(out.parent().unwrap())
        .args(bench_args(out))
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// A CSV as (header, rows) without the timing columns.
fn table(path: &Path, timing: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !timing.contains(&header[i].as_str()))
        .collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            keep.iter().map(|&i| rec[i].to_string()).collect()
        })
        .collect();
    (keep.iter().map(|&i| header[i].clone()).collect(), rows)
}

const RUN_TIMING: [&str; 3] = ["plan_time_per_iteration_s", "plan_time_s", "total_time_s"];
const ITERATION_TIMING: [&str; 2] = ["plan_time_s", "time_s"];

fn runs(dir: &Path) -> Vec<Vec<String>> {
    table(&dir.join("grasp_runs.csv"), &RUN_TIMING).1
}

fn iterations(dir: &Path) -> Vec<Vec<String>> {
    table(&dir.join("grasp_iterations.csv"), &ITERATION_TIMING).1
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name} missing: {header:?}"))
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn grasp_sweep_is_reproducible_shardable_and_resumable() {
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("grasp.log");

    // A single run on one thread: every trial × strategy has a row.
    let single = tmp.path().join("single");
    let o = bench(
        &single,
        &["--threads", "1", "--ompl-log", log.to_str().unwrap()],
    );
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("grasp 1/2 trials, ETA") && stderr.contains("grasp 2/2 trials, ETA"),
        "progress lines:\n{stderr}"
    );
    let (h, rows) = table(&single.join("grasp_runs.csv"), &RUN_TIMING);
    for c in [
        "object",
        "views",
        "pose_error_cm",
        "truth_in_belief",
        "lifted",
        "coverage_pct",
        "trial",
        "seed",
        "strategy",
        "replan_from",
        "success",
        "first_attempt_success",
        "iterations",
        "initial_error_linear_m",
        "initial_error_quat",
        "initial_error_deg",
        "final_error_linear_m",
        "final_error_quat",
        "final_error_deg",
        "grasp_error_linear_m",
        "grasp_error_deg",
        "grasp_quality",
        "status",
    ] {
        col(&h, c);
    }
    let keys: BTreeSet<(String, String, String)> = rows
        .iter()
        .map(|r| {
            (
                r[col(&h, "pose_error_cm")].clone(),
                r[col(&h, "trial")].clone(),
                r[col(&h, "strategy")].clone(),
            )
        })
        .collect();
    let want: BTreeSet<(String, String, String)> = ["0.0", "6.0"]
        .iter()
        .flat_map(|v| {
            ["elementary", "mycroft", "ir3ne"]
                .iter()
                .map(move |s| (v.to_string(), "0".to_string(), s.to_string()))
        })
        .collect();
    assert_eq!(rows.len(), 6, "2 trials × 3 strategies");
    assert_eq!(keys, want);
    // one seed per trial, shared by its strategies and its calibration
    // conditions (the same placement and views); coverage in (0, 100]
    for r in &rows {
        assert_eq!(r[col(&h, "object")], OBJECT);
        let same: Vec<_> = rows
            .iter()
            .filter(|q| q[col(&h, "views")] == r[col(&h, "views")])
            .collect();
        assert!(same
            .iter()
            .all(|q| q[col(&h, "seed")] == r[col(&h, "seed")]));
        if !r[col(&h, "status")].starts_with("perception_error") {
            let c: f64 = r[col(&h, "coverage_pct")].parse().unwrap();
            assert!(c > 0.0 && c <= 100.0, "coverage {c}");
        }
    }
    // the iteration rows add up to the runs' iteration counts
    let (hi, its) = table(&single.join("grasp_iterations.csv"), &ITERATION_TIMING);
    for r in &rows {
        let n = its
            .iter()
            .filter(|i| {
                i[col(&hi, "pose_error_cm")] == r[col(&h, "pose_error_cm")]
                    && i[col(&hi, "strategy")] == r[col(&h, "strategy")]
            })
            .count();
        assert_eq!(n.to_string(), r[col(&h, "iterations")], "{r:?}");
    }
    for i in &its {
        assert_eq!(
            i[col(&hi, "contact")] == "true",
            i[col(&hi, "end")] == "contact"
        );
    }
    for f in [
        "grasp_stapler.png",
        "grasp_summary.png",
        "summary.md",
        "grasp_meta.json",
        "meta.json",
    ] {
        assert!(single.join(f).exists(), "{f} missing");
    }
    let summary = std::fs::read_to_string(single.join("summary.md")).unwrap();
    for needle in [
        "### stapler",
        "Table 6.1",
        "1. **success(MYCROFT) > success(ELEMENTARY)**",
        "4. **",
    ] {
        assert!(summary.contains(needle), "{needle} missing:\n{summary}");
    }
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["suites"]["grasp"]["views"], serde_json::json!([1]));
    assert_eq!(
        meta["suites"]["grasp"]["pose_errors"],
        serde_json::json!([0.0, 6.0])
    );
    assert!(meta["git_commit"].is_string() && meta["mujoco_version"].is_string());

    // The OMPL log, read as ompl_benchmark_statistics.py reads it.
    let parsed = ompl_log::parse(&std::fs::read_to_string(&log).unwrap()).unwrap();
    assert_eq!(parsed.seed, 3);
    let names: Vec<&str> = parsed.planners.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["grasp_ELEMENTARY", "grasp_MYCROFT", "grasp_IR3ne"]);
    for (p, st) in parsed
        .planners
        .iter()
        .zip(["elementary", "mycroft", "ir3ne"])
    {
        assert_eq!(p.runs.len(), 2);
        for (name, ty) in [
            ("time", ompl_log::OmplType::Real),
            ("solved", ompl_log::OmplType::Boolean),
            ("iterations", ompl_log::OmplType::Integer),
            ("views", ompl_log::OmplType::Integer),
        ] {
            assert!(p.properties.contains(&(name.to_string(), ty)), "{name}");
        }
        let solved: Vec<bool> = p
            .column("solved")
            .unwrap()
            .iter()
            .map(|v| v == &Some(1.0))
            .collect();
        let csv_success: Vec<bool> = rows
            .iter()
            .filter(|r| r[col(&h, "strategy")] == st)
            .map(|r| r[col(&h, "success")] == "true")
            .collect();
        assert_eq!(solved, csv_success, "{st}");
    }

    // Two threads: identical rows (timing columns aside), in the same order.
    let two = tmp.path().join("two");
    bench(&two, &["--threads", "2"]);
    assert_eq!(runs(&two), runs(&single));
    assert_eq!(iterations(&two), iterations(&single));

    // Two shards merged = the single run.
    let (s0, s1, merged) = (
        tmp.path().join("s0"),
        tmp.path().join("s1"),
        tmp.path().join("merged"),
    );
    bench(&s0, &["--shard", "0/2", "--threads", "1"]);
    bench(&s1, &["--shard", "1/2", "--threads", "1"]);
    assert_eq!(runs(&s0).len() + runs(&s1).len(), 6);
    let o = spamplan(tmp.path())
        .args(["merge", s1.to_str().unwrap(), s0.to_str().unwrap(), "--out"])
        .arg(&merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(runs(&merged), runs(&single));
    assert_eq!(iterations(&merged), iterations(&single));
    assert!(merged.join("grasp_stapler.png").exists() && merged.join("summary.md").exists());

    // Interrupt a run after its first trial, cut its last lines, resume: the
    // uninterrupted result, no trial repeated or duplicated.
    let killed = tmp.path().join("killed");
    std::fs::create_dir_all(&killed).unwrap();
    let o = spamplan(tmp.path())
        .args(bench_args(&killed))
        .args(["--threads", "1", "--stop-after-trials", "1"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success()
            && err
                .trim_end()
                .ends_with("error: stopped after 1 trial(s) as asked"),
        "an interrupted run fails with its reason last:\n{err}"
    );
    let runs_csv = killed.join("grasp_runs.csv");
    let text = std::fs::read_to_string(&runs_csv).unwrap();
    assert!(
        text.ends_with('\n'),
        "a killed run leaves complete rows only"
    );
    let done = text.lines().count() - 1;
    assert_eq!(
        done, 3,
        "stopped after the first of two trials: one row per strategy"
    );
    for (f, cut) in [
        ("grasp_runs.csv", "stapler,3,74.8,0,87487730"),
        ("grasp_iterations.csv", "stapler,3,0,8748"),
    ] {
        let mut t = std::fs::read_to_string(killed.join(f)).unwrap();
        t.push_str(cut); // an interrupted write
        std::fs::write(killed.join(f), t).unwrap();
    }
    let o = bench(&killed, &["--resume", "--threads", "2"]);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("1 already done"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(runs(&killed), runs(&single), "resumed = uninterrupted");
    assert_eq!(iterations(&killed), iterations(&single));

    // Ctrl-C (SIGINT) once the first trial's rows are written: the run stops
    // with its reason, leaves whole rows, and resumes to the uninterrupted run.
    let stopped = tmp.path().join("sigint");
    std::fs::create_dir_all(&stopped).unwrap();
    let runs_csv = stopped.join("grasp_runs.csv");
    let mut args = bench_args(&stopped);
    args.extend(["--threads".to_string(), "1".to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (_, last) = common::interrupted_after_rows(tmp.path(), &args, &runs_csv, 3);
    assert!(
        last.starts_with("error: bench interrupted (Ctrl-C)"),
        "{last}"
    );
    let text = std::fs::read_to_string(&runs_csv).unwrap();
    assert!(text.ends_with('\n'), "whole rows only");
    bench(&stopped, &["--resume", "--threads", "2"]);
    assert_eq!(
        runs(&stopped),
        runs(&single),
        "resumed after Ctrl-C = uninterrupted"
    );
    assert_eq!(iterations(&stopped), iterations(&single));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(stopped.join("grasp_meta.json")).unwrap())
            .unwrap();
    assert_eq!(
        meta["held"]["trials"], 2,
        "the meta lists what the CSVs hold"
    );
    assert_eq!(meta["held"]["pose_errors"], serde_json::json!([0.0, 6.0]));

    // `plot` redraws every grasp chart and summary.md from the two CSVs alone.
    let bare = tmp.path().join("bare");
    std::fs::create_dir_all(&bare).unwrap();
    for f in ["grasp_runs.csv", "grasp_iterations.csv"] {
        std::fs::copy(merged.join(f), bare.join(f)).unwrap();
    }
    let o = spamplan(tmp.path())
        .args(["plot", bare.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["grasp_stapler.png", "grasp_summary.png"] {
        let png = std::fs::read(bare.join(f)).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{f}");
    }
    let redrawn = std::fs::read_to_string(bare.join("summary.md")).unwrap();
    assert!(redrawn.contains("### stapler") && redrawn.contains("Table 6.1"));
    // and in a full results directory it rewrites the same summary
    std::fs::remove_file(merged.join("summary.md")).unwrap();
    std::fs::remove_file(merged.join("grasp_stapler.png")).unwrap();
    let before = std::fs::read_to_string(single.join("summary.md")).unwrap();
    let o = spamplan(tmp.path())
        .args(["plot", single.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(single.join("summary.md")).unwrap(),
        before
    );
    // and keeps the run's record in meta.json, noting the redraw beside it
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(single.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["written_by"], "bench", "{meta}");
    assert!(meta["run"]["seed"].is_u64(), "{meta}");
    assert_eq!(meta["redrawn_by"]["command"], "plot", "{meta}");
    let o = spamplan(tmp.path())
        .args(["plot", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(merged.join("summary.md").exists() && merged.join("grasp_stapler.png").exists());
}

/// `bench --suite grasp` on the stapler, 1 view, exact calibration, one trial,
/// both estimators, into `out`, with `extra` flags.
fn estimators_run(out: &Path, extra: &[&str]) -> Output {
    let flags = format!("bench --suite grasp --objects {OBJECT} --views 1 --pose-error 0");
    spamplan(out.parent().unwrap())
        .args(flags.split(' '))
        .args(["--trials", "1", "--seed", "5"])
        .args([
            "--estimator",
            "meanshift,cluster",
            "--threads",
            "1",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn the_estimator_axis_pairs_scenarios_and_survives_shards_and_resume() {
    let tmp = tempfile::tempdir().unwrap();
    // Shards 0/2 and 1/2, merged.
    let shards: Vec<_> = (0..2).map(|i| tmp.path().join(format!("s{i}"))).collect();
    for (i, d) in shards.iter().enumerate() {
        let o = estimators_run(d, &["--shard", &format!("{i}/2")]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let merged = tmp.path().join("merged");
    let o = spamplan(tmp.path())
        .args([
            "merge",
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
        ])
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Stopped after the first trial (meanshift), then resumed.
    let resumed = tmp.path().join("resumed");
    let o = estimators_run(&resumed, &["--stop-after-trials", "1"]);
    assert!(!o.status.success());
    let o = estimators_run(&resumed, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(runs(&merged), runs(&resumed), "merged shards = resumed run");
    assert_eq!(iterations(&merged), iterations(&resumed));

    // One scenario, two estimators: the same seed, coverage and truth, in
    // the order listed; the estimate (and so the rest) may differ.
    let (h, rows) = table(&resumed.join("grasp_runs.csv"), &RUN_TIMING);
    assert_eq!(rows.len(), 6, "2 estimators × 3 strategies");
    let est: Vec<&str> = rows
        .iter()
        .map(|r| r[col(&h, "estimator")].as_str())
        .collect();
    assert_eq!(
        est,
        [
            "meanshift",
            "meanshift",
            "meanshift",
            "cluster",
            "cluster",
            "cluster"
        ]
    );
    for c in ["seed", "coverage_pct", "truth_in_belief", "strategy"] {
        for i in 0..3 {
            assert_eq!(rows[i][col(&h, c)], rows[i + 3][col(&h, c)], "{c}");
        }
    }
    let md = std::fs::read_to_string(resumed.join("summary.md")).unwrap();
    assert!(
        md.contains("## Pose estimators (thesis Fig. 7.8)")
            && md.contains("**meanshift vs cluster**"),
        "{md}"
    );
    assert!(
        md.contains("Wilcoxon p =") && md.contains("IR3ne success: meanshift"),
        "{md}"
    );
}

#[test]
fn bad_grasp_arguments_are_one_line_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("res");
    std::fs::create_dir_all(&out).unwrap();
    // an earlier run's rows must survive a rejected command
    std::fs::write(out.join("grasp_runs.csv"), "keep me\n").unwrap();
    let o = spamplan(tmp.path())
        .args([
            "bench",
            "--suite",
            "grasp",
            "--objects",
            "jug,nope",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(
        err.contains("unknown object 'nope'") && err.contains("stapler"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("grasp_runs.csv")).unwrap(),
        "keep me\n"
    );
    for args in [
        vec!["bench", "--suite", "grasp", "--shard", "3/2"],
        vec!["bench", "--suite", "grasp", "--views", "0"],
        vec!["bench", "--suite", "grasp", "--views", "1,8"],
        vec!["bench", "--suite", "grasp", "--views", "x"],
        vec!["bench", "--suite", "grasp", "--pose-error", "x"],
        vec!["bench", "--suite", "grasp", "--pose-error", "0,30"],
        vec!["bench", "--suite", "grasp", "--pose-error", "nan"],
        vec!["grasp", "--pose-error", "-1"],
        vec!["bench", "--suite", "grasp", "--estimator", "median"],
        vec!["bench", "--suite", "grasp", "--estimator", "cluster,"],
        vec!["grasp", "--estimator", "cluster,meanshift"],
        vec!["bench", "--suite", "grasp", "--objects", "jug,,stapler"],
    ] {
        let o = spamplan(tmp.path()).args(&args).output().unwrap();
        let err = one_error_line(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    }
    let empty = tmp.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let o = spamplan(tmp.path())
        .args(["merge", empty.to_str().unwrap(), "--out"])
        .arg(tmp.path().join("m"))
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("grasp_runs.csv"), "{err}");
}
