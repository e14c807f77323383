//! The benchmark suites behind `spamplan bench`. Each suite is a module with a
//! `run(&Context) -> Result<()>` that writes its CSV and charts into `ctx.out`;
//! adding a suite means adding a module and a `SuiteName` variant. After the
//! suites, `summary.md` ([`summary`]) and `meta.json` ([`meta`]) are rewritten
//! from what the directory holds.

pub mod grasp;
pub mod meta;
pub mod ompl_log;
pub mod physics;
pub mod plot;
pub mod push;
pub mod stats;
pub mod summary;
pub mod sweep;

use std::path::PathBuf;

use anyhow::{Context as _, Result};

use crate::cli::{BenchArgs, SuiteName};
use crate::scenes;
pub use meta::RunMeta;

/// Everything a suite needs to know about the run.
#[derive(Debug, Clone)]
pub struct Context {
    pub out: PathBuf,
    pub mjcf: PathBuf,
    pub threads: usize,
    pub seed: u64,
    pub quick: bool,
    pub meta: RunMeta,
    pub push: push::PushOptions,
    pub grasp: grasp::GraspOptions,
}

impl Context {
    pub fn new(a: &BenchArgs) -> Result<Context> {
        let threads = a
            .threads
            .map(|t| t as usize)
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        let mjcf = scenes::mjcf_dir(&a.mjcf)?;
        std::fs::create_dir_all(&a.out)
            .with_context(|| format!("cannot create output directory {}", a.out.display()))?;
        let shard = a.shard.unwrap_or(sweep::Shard::ALL);
        // One OMPL log per suite: FILE for a single suite; FILE_push.EXT and
        // FILE_grasp.EXT when `all` runs both (ompl_benchmark_statistics.py
        // reads one experiment per file).
        let ompl_log = |suite: &str| {
            a.ompl_log.as_ref().map(|p| {
                if a.suite == SuiteName::All {
                    suffixed(p, suite)
                } else {
                    p.clone()
                }
            })
        };
        let grasp_trials = a.trials.map_or(
            if a.quick {
                grasp::GraspSize::QUICK
            } else if a.full {
                grasp::GraspSize::FULL
            } else {
                grasp::GraspSize::DEFAULT
            },
            |t| t as usize,
        );
        let grasp = grasp::GraspOptions {
            resume: a.resume,
            shard,
            ompl_log: ompl_log("grasp"),
            ..grasp::GraspOptions::new(
                a.objects.clone().map(|o| o.0),
                a.views.clone().map(|v| v.0),
                grasp_trials,
            )
        };
        Ok(Context {
            out: a.out.clone(),
            mjcf,
            threads,
            seed: a.seed,
            quick: a.quick,
            meta: RunMeta::collect(a.seed, threads),
            push: push::PushOptions {
                robot: crate::app::robot(a.robot),
                size: {
                    let base = if a.quick {
                        push::SweepSize::QUICK
                    } else if a.full {
                        push::SweepSize::FULL
                    } else if a.suite == SuiteName::All {
                        push::SweepSize::ALL_SUITES
                    } else {
                        push::SweepSize::DEFAULT
                    };
                    push::SweepSize {
                        trials: a.trials.map_or(base.trials, |t| t as usize),
                        ..base
                    }
                },
                perturb: a.perturb,
                configs: a.configs.clone().map(|c| c.0),
                resume: a.resume,
                shard,
                ompl_log: ompl_log("push"),
            },
            grasp,
        })
    }

    /// A rayon pool with exactly `n` workers.
    pub fn pool(n: usize) -> Result<rayon::ThreadPool> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start worker threads")
    }
}

/// `dir/stem_suffix.ext` for `dir/stem.ext`.
fn suffixed(p: &std::path::Path, suffix: &str) -> PathBuf {
    let stem = p.file_stem().map_or("ompl".into(), |s| s.to_string_lossy());
    let name = match p.extension() {
        Some(e) => format!("{stem}_{suffix}.{}", e.to_string_lossy()),
        None => format!("{stem}_{suffix}"),
    };
    p.with_file_name(name)
}

/// Runs the chosen suite(s), then rewrites `meta.json` and `summary.md`
/// from what the output directory now holds.
pub fn run(ctx: &Context, suite: SuiteName) -> Result<()> {
    if matches!(suite, SuiteName::Physics | SuiteName::All) {
        physics::run(ctx)?;
    }
    if matches!(suite, SuiteName::Push | SuiteName::All) {
        push::run(ctx, &ctx.push)?;
    }
    if matches!(suite, SuiteName::Grasp | SuiteName::All) {
        grasp::run(ctx, &ctx.grasp)?;
    }
    meta::write_combined(&ctx.out, "bench", Some(&ctx.meta))?;
    summary::write(&ctx.out)?;
    Ok(())
}

/// `spamplan plot DIR`: every chart whose CSVs are in `dir`, `summary.md`,
/// and `meta.json` when the suites' meta files are there.
pub fn replot(dir: &std::path::Path) -> Result<()> {
    anyhow::ensure!(
        dir.is_dir(),
        "results directory {} not found",
        dir.display()
    );
    let mut drawn = 0;
    if physics::replot(dir)? {
        drawn += 1;
    }
    if push::replot(dir)? {
        drawn += 1;
    }
    if grasp::replot(dir)? {
        drawn += 1;
    }
    anyhow::ensure!(drawn > 0, "no benchmark CSVs in {}", dir.display());
    summary::write(dir)?;
    if std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .any(|e| e.file_name().to_string_lossy().ends_with("_meta.json"))
    {
        meta::write_combined(dir, "plot", None)?;
    }
    Ok(())
}

/// `spamplan merge DIR… --out OUT`.
pub fn merge(dirs: &[PathBuf], out: &std::path::Path) -> Result<()> {
    sweep::check_dirs(dirs)?;
    let pushed = push::merge(dirs, out)?;
    let grasped = grasp::merge(dirs, out)?;
    anyhow::ensure!(
        pushed || grasped,
        "no shard results (push_runs.csv, grasp_runs.csv) in the given directories"
    );
    meta::write_combined(out, "merge", None)?;
    summary::write(out)?;
    Ok(())
}
