//! The benchmark suites behind `spamplan bench`. Each suite is a module with a
//! `run(&Context) -> Result<()>` that writes its CSV and charts into `ctx.out`;
//! adding a suite means adding a module and a `SuiteName` variant.

pub mod meta;
pub mod ompl_log;
pub mod physics;
pub mod plot;
pub mod push;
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
                    } else {
                        push::SweepSize::DEFAULT
                    };
                    push::SweepSize {
                        trials: a.trials.map_or(base.trials, |t| t as usize),
                        ..base
                    }
                },
                perturb: a.perturb,
                resume: a.resume,
                shard: a.shard.unwrap_or(sweep::Shard::ALL),
                ompl_log: a.ompl_log.clone(),
            },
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

/// Runs the chosen suite(s).
pub fn run(ctx: &Context, suite: SuiteName) -> Result<()> {
    if matches!(suite, SuiteName::Physics | SuiteName::All) {
        physics::run(ctx)?;
    }
    if matches!(suite, SuiteName::Push | SuiteName::All) {
        push::run(ctx, &ctx.push)?;
    }
    Ok(())
}

/// `spamplan plot DIR`: every chart whose CSVs are in `dir`.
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
    anyhow::ensure!(drawn > 0, "no benchmark CSVs in {}", dir.display());
    Ok(())
}

/// `spamplan merge DIR… --out OUT`.
pub fn merge(dirs: &[PathBuf], out: &std::path::Path) -> Result<()> {
    sweep::check_dirs(dirs)?;
    anyhow::ensure!(
        push::merge(dirs, out)?,
        "no shard results (push_runs.csv) in the given directories"
    );
    Ok(())
}
