//! Push suite (thesis §5.4.3): N ∈ {4, 8, 12} plus the naive RRT, T trials
//! each from random start/goal pairs drawn from the seed (the same T tasks for
//! every configuration, so they are compared on equal terms). Each trial plans
//! in the nominal scene and executes in a perturbed one, re-planning when the
//! two disagree.
//!
//! Trials run one at a time with their candidates in parallel, or side by
//! side, one per worker ([`Parallelism::Trials`]); a trial's rows depend only
//! on its seed either way.
//!
//! Outputs (appended and flushed as trials finish, so an interrupted run keeps
//! every finished trial, and rewritten in canonical order at the end): `push_runs.csv`, `push_nodes.csv`, `push_meta.json`,
//! and the charts `push_fig5_1.png` (translational and rotational error vs
//! nodes in the solution path), `push_fig5_2.png` (combined cost and
//! computation time vs nodes) and `push_replan_budget.png` (executed success
//! against the re-plan budget).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};
use serde::{Deserialize, Serialize};

use crate::bench::charts::{band_panels, mean_band, BandSeries, Panel};
use crate::bench::ompl_log::{OmplExperiment, OmplPlanner, OmplType};
use crate::bench::sweep::{read_rows, read_shards, Appender, Shard};
use crate::bench::Context;
use crate::push::execute::{ExecParams, ExecReport, Perturbation, ReplanMode, ReplanReason};
use crate::push::rrt::path_to;
use crate::push::task_set::{self, TaskSet};
use crate::push::trial::{run_trial, Config, Robot, Setup, Task, TrialSpec};
use crate::push::RrtParams;
use crate::seed::{derive_seed, stream};

mod charts;
mod ompl;
mod rows;
mod run;

pub use charts::*;
pub use ompl::*;
pub use rows::*;
pub use run::*;

/// Sizes of a push sweep.
#[derive(Debug, Clone, Copy)]
pub struct SweepSize {
    pub trials: usize,
    pub max_iterations: usize,
}

impl SweepSize {
    /// `--quick`: one trial per configuration, 6 RRT iterations per plan (a smoke test).
    pub const QUICK: SweepSize = SweepSize {
        trials: 1,
        max_iterations: 6,
    };
    /// Default: 2 trials per configuration, ≤ 300 RRT iterations per plan (minutes).
    pub const DEFAULT: SweepSize = SweepSize {
        trials: 2,
        max_iterations: 300,
    };
    /// `bench` with no suite (physics + push + grasp, the README's main job):
    /// one trial per configuration, ≤ 150 RRT iterations per plan, so the
    /// whole run takes minutes; `--suite push` alone uses [`Self::DEFAULT`].
    pub const ALL_SUITES: SweepSize = SweepSize {
        trials: 1,
        max_iterations: 150,
    };
    /// `--full`: the thesis's 10 trials per configuration; ≤ 1000 iterations per
    /// plan so a hopeless trial ends (ζ1 = 2000 nodes stays the node limit).
    pub const FULL: SweepSize = SweepSize {
        trials: 10,
        max_iterations: 1000,
    };
}

/// Options of the push suite beyond the common ones.
#[derive(Debug, Clone)]
pub struct PushOptions {
    pub robot: Robot,
    pub size: SweepSize,
    pub perturb: f64,
    /// How re-plans start (`--replan`).
    pub replan: ReplanMode,
    /// Random tasks or the hard set (`--tasks`).
    pub tasks: TaskSet,
    /// Cap on the RRT nodes of all plans of a trial (`--max-total-nodes`).
    pub max_total_nodes: Option<usize>,
    /// Labels of the configurations to run (`None`: all of [`Config::thesis`]).
    pub configs: Option<Vec<String>>,
    /// Continue from the CSVs in the output directory.
    pub resume: bool,
    pub shard: Shard,
    /// Also write the runs as an OMPL benchmark log.
    pub ompl_log: Option<PathBuf>,
    /// What runs side by side (`--parallel`).
    pub parallel: Parallelism,
}

/// What a push sweep runs in parallel on its `--threads` workers. Neither
/// changes a row outside the timing columns: a trial's result depends only
/// on its seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Parallelism {
    /// As many trials side by side as there are workers, each on its own
    /// thread, their candidate batches sharing the one pool of workers
    /// ([`crate::push::batches`]): while one trial waits for the slowest
    /// candidate of its batch, the workers run the other trials' candidates,
    /// and when the last trials run alone their batches get every worker.
    /// `planning_time_s` is then a wall time shared with the trials beside it.
    Trials,
    /// One trial at a time, its N candidate pushes spread over every worker
    /// (`spamplan push`'s way; the planner's own multi-thread speed).
    #[default]
    Candidates,
}

impl Parallelism {
    pub fn name(self) -> &'static str {
        match self {
            Parallelism::Trials => "trials",
            Parallelism::Candidates => "candidates",
        }
    }

    /// Trials planning at once on `threads` workers.
    pub fn side_by_side(self, threads: usize) -> usize {
        match self {
            Parallelism::Trials => threads.max(1),
            Parallelism::Candidates => 1,
        }
    }
}

impl PushOptions {
    /// Whether `--configs` selects this configuration.
    pub fn is_selected(&self, c: &Config) -> bool {
        self.configs.as_ref().map_or(true, |v| v.contains(&c.label))
    }

    /// The selected configurations, in the thesis's order.
    pub fn selected(&self) -> Vec<Config> {
        Config::thesis()
            .into_iter()
            .filter(|c| self.is_selected(c))
            .collect()
    }
}

/// The `configs` list of `push_meta.json`.
fn configs_json(configs: &[Config]) -> serde_json::Value {
    configs
        .iter()
        .map(|c| {
            serde_json::json!({
                "label": c.label, "n": c.push.n, "epsilon": c.push.epsilon,
                "zeta2": c.push.zeta2, "zeta3": c.push.zeta3,
            })
        })
        .collect()
}

pub const RUNS_CSV: &str = "push_runs.csv";
pub const NODES_CSV: &str = "push_nodes.csv";
pub const TASKS_CSV: &str = "push_tasks.csv";

/// The rows in the order a one-trial-at-a-time run writes them:
/// configuration (thesis order), trial; nodes by plan and node.
pub(crate) fn canonical(
    mut runs: Vec<PushRunRow>,
    mut nodes: Vec<PushNodeRow>,
) -> (Vec<PushRunRow>, Vec<PushNodeRow>) {
    runs.sort_by_key(|r| (config_rank(&r.config), r.trial));
    nodes.sort_by_key(|n| (config_rank(&n.config), n.trial, n.plan, n.node));
    (runs, nodes)
}

/// `spamplan merge` for the push suite: shard outputs → one results set in the
/// order a single run writes (configuration, trial; nodes by plan and node).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<bool> {
    crate::bench::identity::check_merge(dirs, "push_meta.json")?;
    let Some((mut runs, mut nodes)) =
        read_shards::<PushRunRow, PushNodeRow>(dirs, RUNS_CSV, NODES_CSV)?
    else {
        return Ok(false);
    };
    let mut seen = BTreeSet::new();
    runs.retain(|r| seen.insert((r.config.clone(), r.trial)));
    let mut seen_nodes = BTreeSet::new();
    nodes.retain(|n| seen_nodes.insert((n.config.clone(), n.trial, n.plan, n.node)));
    let (runs, nodes) = canonical(runs, nodes);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    crate::bench::record::write_csv(&out.join(RUNS_CSV), &runs)?;
    crate::bench::record::write_csv(&out.join(NODES_CSV), &nodes)?;
    if let Some(meta) = dirs
        .iter()
        .map(|d| d.join("push_meta.json"))
        .find(|p| p.exists())
    {
        std::fs::copy(meta, out.join("push_meta.json"))?;
    }
    // every shard lists every task
    if let Some(tasks) = dirs.iter().map(|d| d.join(TASKS_CSV)).find(|p| p.exists()) {
        std::fs::copy(tasks, out.join(TASKS_CSV))?;
    }
    charts(out, &runs, &nodes)?;
    Ok(true)
}

/// `spamplan plot` for the push suite: redraw the charts from the CSVs alone.
pub fn replot(dir: &Path) -> Result<bool> {
    if !dir.join(NODES_CSV).exists() {
        return Ok(false);
    }
    let nodes: Vec<PushNodeRow> = read_rows(&dir.join(NODES_CSV))?;
    let runs: Vec<PushRunRow> = if dir.join(RUNS_CSV).exists() {
        read_rows(&dir.join(RUNS_CSV))?
    } else {
        Vec::new()
    };
    charts(dir, &runs, &nodes)?;
    Ok(true)
}
