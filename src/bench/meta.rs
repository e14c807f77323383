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

/// Short commit of the source tree, with "-dirty" if it has uncommitted changes;
/// "unknown" outside a git checkout.
pub fn git_commit() -> String {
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
    match run(&["rev-parse", "--short=12", "HEAD"]) {
        Some(c) if !c.is_empty() => {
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
                format!("{c}-dirty")
            } else {
                c
            }
        }
        _ => "unknown".into(),
    }
}
