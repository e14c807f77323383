//! `spamplan bench`: the command-line request turned into a [`bench::Context`].

use std::path::PathBuf;

use anyhow::{Context as _, Result};

use crate::bench::{self, grasp, push, sweep, RunMeta, Suite};
use crate::cli::{BenchArgs, ParallelName, SuiteName};
use crate::push::task_set::{TaskSet, HARD};
use crate::push::trial::Config;
use crate::world::scenes;

pub fn run(a: BenchArgs) -> Result<()> {
    let ctx = context(&a)?;
    bench::interrupt::install("bench");
    bench::run(&ctx, suite(a.suite))
}

/// The suite a CLI name stands for.
pub fn suite(s: SuiteName) -> Suite {
    match s {
        SuiteName::Physics => Suite::Physics,
        SuiteName::Push => Suite::Push,
        SuiteName::Grasp => Suite::Grasp,
        SuiteName::All => Suite::All,
    }
}

/// The run's [`bench::Context`]: threads, output directory, shard, the
/// suites' sizes and options.
pub fn context(a: &BenchArgs) -> Result<bench::Context> {
    let configs = a.configs.as_ref().map(|c| push_configs(&c.0)).transpose()?;

    let threads = a
        .threads
        .map(|t| t as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let mjcf = scenes::mjcf_dir(&a.mjcf)?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create output directory {}", a.out.display()))?;
    let shard = a.shard.map_or(sweep::Shard::ALL, |s| sweep::Shard {
        index: s.index,
        count: s.count,
    });
    let grasp = grasp_options(a, shard);
    for suite in ["push", "grasp"] {
        if let Some(p) = ompl_log(a, suite) {
            super::probe_writable(&p).with_context(|| format!("--ompl-log {}", p.display()))?;
        }
    }
    Ok(bench::Context {
        out: a.out.clone(),
        mjcf,
        threads,
        seed: a.seed,
        quick: a.quick,
        meta: RunMeta::collect(a.seed, threads),
        push: push::PushOptions {
            robot: super::robot(a.robot),
            size: push_size(a),
            perturb: a.perturb,
            replan: a.replan,
            tasks: a.tasks,
            max_total_nodes: a.max_total_nodes.map(|n| n as usize),
            configs,
            resume: a.resume,
            shard,
            ompl_log: ompl_log(a, "push"),
            parallel: match a.parallel {
                ParallelName::Trials => push::Parallelism::Trials,
                ParallelName::Candidates => push::Parallelism::Candidates,
            },
        },
        grasp,
    })
}

/// One OMPL log per suite: FILE for a single suite; FILE_push.EXT and
/// FILE_grasp.EXT when `all` runs both (ompl_benchmark_statistics.py reads
/// one experiment per file).
fn ompl_log(a: &BenchArgs, suite: &str) -> Option<PathBuf> {
    a.ompl_log.as_ref().map(|p| {
        if a.suite == SuiteName::All {
            bench::suffixed(p, suite)
        } else {
            p.clone()
        }
    })
}

/// The grasp suite's options: its size (`--quick`, `--full` or `--trials`),
/// objects, views, pose errors, resumption and shard.
fn grasp_options(a: &BenchArgs, shard: sweep::Shard) -> grasp::GraspOptions {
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
        ompl_log: ompl_log(a, "grasp"),
        stop_after: a.stop_after_trials.map(|k| k as usize),
        ..grasp::GraspOptions::new(
            a.objects.clone().map(|o| o.0),
            a.views.clone().map(|v| v.0),
            grasp_trials,
        )
    };
    let mut params = grasp.params;
    super::grasp::terminal(&mut params, &a.terminal);
    super::grasp::sensing(&mut params, &a.sensing);
    let grasp = grasp::GraspOptions { params, ..grasp };
    let grasp = match &a.pose_error {
        Some(p) => grasp::GraspOptions {
            pose_errors: p.0.clone(),
            ..grasp
        },
        None => grasp,
    };
    let grasp = grasp::GraspOptions {
        belief_draws: a.belief_draws.unwrap_or(grasp.belief_draws),
        ..grasp
    };
    match &a.estimator {
        Some(e) => {
            let mut estimators = Vec::new();
            for x in e.iter().map(|&n| super::perceive::estimator(n)) {
                if !estimators.contains(&x) {
                    estimators.push(x);
                }
            }
            grasp::GraspOptions {
                estimators,
                ..grasp
            }
        }
        None => grasp,
    }
}

/// The push sweep's size (`--quick`, `--full`, the one for `all`, or the
/// default), with `--trials` overriding its trial count.
fn push_size(a: &BenchArgs) -> push::SweepSize {
    let base = if a.quick {
        push::SweepSize::QUICK
    } else if a.full {
        push::SweepSize::FULL
    } else if a.suite == SuiteName::All {
        push::SweepSize::ALL_SUITES
    } else {
        push::SweepSize::DEFAULT
    };
    // the hard set runs all its tasks unless --trials asks for fewer
    let trials = match a.tasks {
        TaskSet::Random => a.trials.map_or(base.trials, |t| t as usize),
        TaskSet::Hard => a
            .trials
            .map_or(HARD.len(), |t| (t as usize).min(HARD.len())),
    };
    push::SweepSize { trials, ..base }
}

/// `--configs`: the asked labels, checked and put in the thesis's order.
fn push_configs(asked: &[String]) -> Result<Vec<String>> {
    let known: Vec<String> = Config::thesis().into_iter().map(|c| c.label).collect();
    if let Some(bad) = asked.iter().find(|a| !known.contains(a)) {
        anyhow::bail!(
            "unknown push configuration '{bad}' (known: {})",
            known.join(", ")
        );
    }
    Ok(known.into_iter().filter(|k| asked.contains(k)).collect())
}
