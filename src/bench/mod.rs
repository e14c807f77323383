//! The benchmark suites behind `spamplan bench`. Each suite is a module with a
//! `run(&Context) -> Result<()>` that writes its CSV and charts into `ctx.out`;
//! adding a suite means adding a module and a `SuiteName` variant.

pub mod meta;
pub mod physics;
pub mod plot;
pub mod push;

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
