//! What every result row records about the run: seed, MuJoCo, host, commit.

use std::process::Command;

use serde::Serialize;

use crate::mujoco;

#[derive(Debug, Clone, Serialize)]
pub struct RunMeta {
    pub seed: u64,
    pub mujoco_version: String,
    pub host_cores: usize,
    pub threads: usize,
    pub git_commit: String,
}

impl RunMeta {
    pub fn collect(seed: u64, threads: usize) -> RunMeta {
        RunMeta {
            seed,
            mujoco_version: mujoco::version::string(),
            host_cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            threads,
            git_commit: git_commit(),
        }
    }
}

/// The commit the binary was built from (baked in by `build.rs`), with
/// "-dirty" when its sources had uncommitted changes at the build, or when
/// the checkout it was built in still exists, is at that commit and has
/// uncommitted changes outside `results/`, and with " (checkout now at C)"
/// when that checkout has moved on since the build.
pub fn git_commit() -> String {
    let built = env!("SPAMPLAN_GIT_COMMIT").to_string();
    let dir = env!("CARGO_MANIFEST_DIR");
    let run = |args: &[&str]| {
        Command::new("git")
            .args(args)
            .current_dir(dir)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
    };
    if built == "unknown" || !std::path::Path::new(dir).is_dir() {
        return built;
    }
    let base = built.strip_suffix("-dirty").unwrap_or(&built);
    match run(&["rev-parse", "--short=12", "HEAD"]) {
        Some(now) if now != base && !now.is_empty() => format!("{built} (checkout now at {now})"),
        Some(_) if base != built => built,
        Some(_) => {
            let dirty = run(&[
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                ".",
                ":!results",
            ])
            .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{built}-dirty")
            } else {
                built
            }
        }
        None => built,
    }
}

/// Each suite's own record of its last run in a results directory.
pub const SUITE_META: [(&str, &str); 2] =
    [("push", "push_meta.json"), ("grasp", "grasp_meta.json")];

/// Writes `dir/meta.json`: what wrote it (`command`, and the run's meta for
/// `bench`), the commit, MuJoCo version and host, and every suite's
/// `*_meta.json` found in `dir` (seed, parameters, its own run meta). `plot`
/// over a `meta.json` that records a run keeps that record and notes itself
/// in `redrawn_by`.
pub fn write_combined(
    dir: &std::path::Path,
    command: &str,
    run: Option<&RunMeta>,
) -> anyhow::Result<()> {
    use anyhow::Context as _;
    let mut suites = serde_json::Map::new();
    for (name, file) in SUITE_META {
        let p = dir.join(file);
        if let Ok(text) = std::fs::read_to_string(&p) {
            let v: serde_json::Value = serde_json::from_str(&text)
                .with_context(|| format!("{} is not JSON", p.display()))?;
            suites.insert(name.into(), v);
        }
    }
    if dir.join("physics.csv").exists() {
        suites.insert(
            "physics".into(),
            serde_json::json!({ "csv": "physics.csv", "note": "seed, MuJoCo version, host cores and commit are columns of every row" }),
        );
    }
    let p = dir.join("meta.json");
    let mut v = serde_json::json!({
        "written_by": command,
        "run": run,
        "git_commit": run.map_or_else(git_commit, |r| r.git_commit.clone()),
        "mujoco_version": mujoco::version::string(),
        "host_cores": std::thread::available_parallelism().map_or(1, |n| n.get()),
        "suites": suites,
    });
    // `plot` redraws what a run wrote: the run's own record stays, and the
    // redraw is noted beside it
    if run.is_none() && command == "plot" {
        let earlier: Option<serde_json::Value> = std::fs::read_to_string(&p)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
        if let Some(e) = earlier.filter(|e| !e["run"].is_null()) {
            let redrawn =
                serde_json::json!({ "command": command, "git_commit": v["git_commit"].clone() });
            for key in [
                "written_by",
                "run",
                "git_commit",
                "mujoco_version",
                "host_cores",
            ] {
                v[key] = e[key].clone();
            }
            v["redrawn_by"] = redrawn;
        }
    }
    std::fs::write(&p, serde_json::to_string_pretty(&v)?)
        .with_context(|| format!("cannot write {}", p.display()))?;
    Ok(())
}
