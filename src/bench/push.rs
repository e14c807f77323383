//! Push suite (thesis §5.4.3): N ∈ {4, 8, 12} plus the naive RRT, T trials
//! each from random start/goal pairs drawn from the seed (the same T tasks for
//! every configuration, so they are compared on equal terms). Each trial plans
//! in the nominal scene and executes in a perturbed one, re-planning when the
//! two disagree.
//!
//! Outputs (appended and flushed trial by trial, so an interrupted run keeps
//! every finished trial): `push_runs.csv`, `push_nodes.csv`, `push_meta.json`,
//! and the charts `push_fig5_1.png` (translational and rotational error vs
//! nodes in the solution path) and `push_fig5_2.png` (combined cost and
//! computation time vs nodes).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{Context as _, Result};
use serde::{Deserialize, Serialize};

use super::ompl_log::{OmplExperiment, OmplPlanner, OmplType};
use super::plot::{band_panels, mean_band, BandSeries, Panel};
use super::sweep::{read_rows, read_shards, Appender, Shard};
use super::Context;
use crate::push::execute::{ExecParams, ExecReport, Perturbation};
use crate::push::rng::derive_seed;
use crate::push::rrt::path_to;
use crate::push::trial::{run_trial, Config, Robot, Setup, Task, TrialSpec};
use crate::push::RrtParams;

/// One row of `push_runs.csv`: one trial. Timing columns: `planning_time_s`,
/// `steps_per_s`, `mj_step_share`, `stepping_steps_per_s` (and `threads`, the
/// condition they were measured under).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PushRunRow {
    pub config: String,
    pub trial: usize,
    pub seed: u64,
    pub robot: String,
    /// The executed object pose satisfies the goal (6 cm, 9°) in the perturbed world.
    pub success: bool,
    /// The first plan reached the goal in the planner's own model (the thesis's
    /// §5.4.3 success: planning in simulation, no execution error).
    pub planned_success: bool,
    /// reached | replan_limit | lost_object | engine_error | plan_error: …
    pub status: String,
    /// Status of the first plan: Solved, NodeLimit, IterationLimit, TimeLimit.
    pub first_plan: String,
    /// RRT nodes over all plans (roots included).
    pub nodes: usize,
    /// RRT iterations over all plans.
    pub iterations: usize,
    /// Pushes on the first plan's path.
    pub planned_pushes: usize,
    /// Pushes executed in the real world.
    pub pushes: usize,
    pub replans: usize,
    /// Executed pushes the tracker chose in place of the plan's own (the plan's
    /// push carried along with the object, or a fresh one; `push::tracking`).
    #[serde(default)]
    pub reselected: usize,
    pub final_trans_err_m: f64,
    pub final_rot_err_deg: f64,
    pub final_rho: f64,
    pub start_trans_err_m: f64,
    pub start_rot_err_deg: f64,
    pub planning_time_s: f64,
    /// Every `mj_step` of planning (all plans), counted by the MuJoCo `Data`s.
    pub sim_steps: usize,
    /// `sim_steps / planning_time_s`: the planner's simulated steps per second
    /// of wall time (compare with `mujoco-testspeed`, see `push_meta.json`).
    pub steps_per_s: f64,
    pub perturb: f64,
    /// `mj_step` calls of executing the plans in the perturbed world (not in
    /// `sim_steps`: execution is not part of `planning_time_s`).
    #[serde(default)]
    pub exec_sim_steps: usize,
    /// Worker threads of the planner.
    #[serde(default)]
    pub threads: usize,
    /// Share of the workers' planning time spent inside `mj_step`:
    /// Σ step time / (threads × planning_time_s).
    #[serde(default)]
    pub mj_step_share: f64,
    /// Steps per second the `mj_step` calls alone ran at, summed over threads
    /// (threads × sim_steps / Σ step time): the planner's ceiling if nothing
    /// but stepping took time; compare with `mujoco-testspeed`.
    #[serde(default)]
    pub stepping_steps_per_s: f64,
}

/// One row of `push_nodes.csv`: one new RRT node (plus each plan's root).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PushNodeRow {
    pub config: String,
    pub trial: usize,
    pub seed: u64,
    /// 0 = the first plan, k = the k-th re-plan.
    pub plan: usize,
    pub node: usize,
    pub iteration: usize,
    /// Nodes on the path root → this node (root = 1): the x axis of Figs. 5.1–5.2.
    pub depth: usize,
    /// Whether the node lies on the plan's solution path.
    pub on_path: bool,
    pub trans_err_m: f64,
    pub rot_err_deg: f64,
    pub rho: f64,
    pub elapsed_s: f64,
    pub sim_steps: usize,
}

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

/// Turns a trial's report (planned on `threads` workers) into its CSV rows.
pub fn rows(
    spec: &TrialSpec,
    setup: &Setup,
    report: &ExecReport,
    threads: usize,
) -> (PushRunRow, Vec<PushNodeRow>) {
    let metric = setup.world.metric();
    let mut nodes = Vec::new();
    for (k, plan) in report.plans.iter().enumerate() {
        let on_path: std::collections::HashSet<usize> =
            path_to(&plan.nodes, plan.best_node).into_iter().collect();
        let root_err = metric.error(&plan.nodes[0].pose, &spec.task.goal);
        nodes.push(PushNodeRow {
            config: spec.config.label.clone(),
            trial: spec.trial,
            seed: spec.seed,
            plan: k,
            node: 0,
            iteration: 0,
            depth: 1,
            on_path: true,
            trans_err_m: root_err.trans,
            rot_err_deg: root_err.rot_deg,
            rho: root_err.rho,
            elapsed_s: 0.0,
            sim_steps: 0,
        });
        for r in &plan.records {
            nodes.push(PushNodeRow {
                config: spec.config.label.clone(),
                trial: spec.trial,
                seed: spec.seed,
                plan: k,
                node: r.node,
                iteration: r.iteration,
                depth: r.depth,
                on_path: on_path.contains(&r.node),
                trans_err_m: r.error.trans,
                rot_err_deg: r.error.rot_deg,
                rho: r.error.rho,
                elapsed_s: r.elapsed,
                sim_steps: r.sim_steps,
            });
        }
    }
    let start_err = metric.error(&spec.task.start, &spec.task.goal);
    let first = report.plans.first();
    let run = PushRunRow {
        config: spec.config.label.clone(),
        trial: spec.trial,
        seed: spec.seed,
        robot: setup.robot.name().into(),
        success: report.reached(),
        planned_success: first.is_some_and(|p| p.is_solved()),
        status: report.status.name().into(),
        first_plan: first.map_or("none".into(), |p| format!("{:?}", p.status)),
        nodes: report.plans.iter().map(|p| p.nodes.len()).sum(),
        iterations: report.plans.iter().map(|p| p.iterations).sum(),
        planned_pushes: first.map_or(0, |p| p.pushes()),
        pushes: report.executed.len(),
        replans: report.replans,
        reselected: report.reselected,
        final_trans_err_m: report.final_error.trans,
        final_rot_err_deg: report.final_error.rot_deg,
        final_rho: report.final_error.rho,
        start_trans_err_m: start_err.trans,
        start_rot_err_deg: start_err.rot_deg,
        planning_time_s: report.planning_time,
        sim_steps: report.planning_steps,
        steps_per_s: report.planning_steps as f64 / report.planning_time.max(1e-9),
        perturb: spec.perturbation.friction,
        exec_sim_steps: report.execution_steps,
        threads,
        mj_step_share: report.planning_step_time
            / (threads.max(1) as f64 * report.planning_time.max(1e-9)),
        stepping_steps_per_s: (threads.max(1) * report.planning_steps) as f64
            / report.planning_step_time.max(1e-9),
    };
    (run, nodes)
}

/// Options of the push suite beyond the common ones.
#[derive(Debug, Clone)]
pub struct PushOptions {
    pub robot: Robot,
    pub size: SweepSize,
    pub perturb: f64,
    /// Labels of the configurations to run (`None`: all of [`Config::thesis`]).
    pub configs: Option<Vec<String>>,
    /// Continue from the CSVs in the output directory.
    pub resume: bool,
    pub shard: Shard,
    /// Also write the runs as an OMPL benchmark log.
    pub ompl_log: Option<PathBuf>,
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

/// The planner's simulated steps per second against `mujoco-testspeed` on the
/// same scene and thread count (the `speed` object of `push_meta.json`).
///
/// `planner_steps_per_s` = Σ sim_steps / Σ planning_time over the trials
/// planned on `threads` workers. It splits into `mj_step_share` (the share of
/// the workers' planning time spent inside `mj_step`) times
/// `stepping_steps_per_s` (the rate of the `mj_step` calls alone): the first
/// is what the planner's own code costs, the second what the physics of the
/// pushes costs per step (contact-rich pushing needs more solver iterations
/// than `mujoco-testspeed`'s resting scene).
#[derive(Debug, Clone, Serialize)]
pub struct SpeedReport {
    pub scene: String,
    pub threads: usize,
    pub trials: usize,
    pub sim_steps: usize,
    pub planning_time_s: f64,
    pub planner_steps_per_s: f64,
    pub mj_step_share: f64,
    pub stepping_steps_per_s: f64,
    /// Best of the `mujoco-testspeed` runs before and after the sweep (steps/s
    /// summed over threads, as `physics.csv`); None if it is not installed.
    pub testspeed_steps_per_s: Option<f64>,
    /// planner_steps_per_s / testspeed_steps_per_s.
    pub ratio_vs_testspeed: Option<f64>,
    /// stepping_steps_per_s / testspeed_steps_per_s.
    pub stepping_ratio_vs_testspeed: Option<f64>,
    /// 1-minute load average before and after the sweep (the host is shared).
    pub load_average: [Option<f64>; 2],
}

impl SpeedReport {
    /// Aggregates the runs planned on `threads` workers.
    pub fn new(
        scene: &str,
        threads: usize,
        runs: &[PushRunRow],
        testspeed: Option<f64>,
        load_average: [Option<f64>; 2],
    ) -> SpeedReport {
        let runs: Vec<&PushRunRow> = runs
            .iter()
            .filter(|r| r.threads == threads && r.sim_steps > 0)
            .collect();
        let steps: usize = runs.iter().map(|r| r.sim_steps).sum();
        let time: f64 = runs.iter().map(|r| r.planning_time_s).sum();
        // Σ step time = Σ share · threads · planning time.
        let step_time: f64 = runs
            .iter()
            .map(|r| r.mj_step_share * threads as f64 * r.planning_time_s)
            .sum();
        let rate = steps as f64 / time.max(1e-9);
        let stepping = (threads * steps) as f64 / step_time.max(1e-9);
        let round3 = |x: f64| (x * 1000.0).round() / 1000.0;
        SpeedReport {
            scene: scene.into(),
            threads,
            trials: runs.len(),
            sim_steps: steps,
            planning_time_s: time,
            planner_steps_per_s: rate.round(),
            mj_step_share: round3(step_time / (threads as f64 * time.max(1e-9))),
            stepping_steps_per_s: stepping.round(),
            testspeed_steps_per_s: testspeed.map(f64::round),
            ratio_vs_testspeed: testspeed.map(|t| round3(rate / t)),
            stepping_ratio_vs_testspeed: testspeed.map(|t| round3(stepping / t)),
            load_average,
        }
    }

    /// One line for the log.
    pub fn line(&self) -> String {
        let vs = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{r:.2}×"));
        format!(
            "push  speed on {} thread(s): planner {:.0} steps/s, mj_step {:.0} % of worker time \
             (stepping alone {:.0} steps/s); mujoco-testspeed {} → {} (stepping alone {}); load {}",
            self.threads,
            self.planner_steps_per_s,
            self.mj_step_share * 100.0,
            self.stepping_steps_per_s,
            self.testspeed_steps_per_s
                .map_or("not installed".to_string(), |t| format!("{t:.0} steps/s")),
            vs(self.ratio_vs_testspeed),
            vs(self.stepping_ratio_vs_testspeed),
            self.load_average
                .iter()
                .map(|l| l.map_or("?".to_string(), |l| format!("{l:.2}")))
                .collect::<Vec<_>>()
                .join(" → ")
        )
    }
}

/// The 1-minute load average (Linux), for the record next to speed figures.
pub fn load_average() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Best of `repeats` runs of `mujoco-testspeed` on `scene` with `threads` threads.
pub fn best_testspeed(scene: &Path, threads: usize, steps: usize, repeats: usize) -> Option<f64> {
    (0..repeats)
        .filter_map(|_| super::physics::testspeed(scene, steps, threads))
        .reduce(f64::max)
}

pub fn run(ctx: &Context, opts: &PushOptions) -> Result<()> {
    let setup = Setup::load(opts.robot, &ctx.mjcf)?;
    let pool = Context::pool(ctx.threads)?;
    let runs_path = ctx.out.join(RUNS_CSV);
    let nodes_path = ctx.out.join(NODES_CSV);
    // --resume: trials with a run row are done; node rows of unfinished trials
    // (written before their run row) are dropped so nothing is duplicated.
    let done: BTreeSet<(String, usize)> = if opts.resume {
        let runs: Vec<PushRunRow> = read_rows(&runs_path)?;
        let done: BTreeSet<_> = runs.iter().map(|r| (r.config.clone(), r.trial)).collect();
        let nodes: Vec<PushNodeRow> = read_rows(&nodes_path)?;
        let kept: Vec<_> = nodes
            .into_iter()
            .filter(|n| done.contains(&(n.config.clone(), n.trial)))
            .collect();
        super::physics::write_csv(&nodes_path, &kept)?;
        done
    } else {
        BTreeSet::new()
    };
    let (mut runs, mut node_csv) = if opts.resume {
        (
            Appender::append(&runs_path)?,
            Appender::append(&nodes_path)?,
        )
    } else {
        (
            Appender::create(&runs_path)?,
            Appender::create(&nodes_path)?,
        )
    };
    let scene = ctx.mjcf.join(opts.robot.scene());
    let (ts_steps, ts_repeats) = if ctx.quick { (4_000, 1) } else { (20_000, 3) };
    let load_before = load_average();
    let testspeed_before = best_testspeed(&scene, ctx.threads, ts_steps, ts_repeats);
    let mut meta = serde_json::json!({
        "suite": "push",
        "meta": ctx.meta,
        "robot": opts.robot.name(),
        "trials_per_config": opts.size.trials,
        "max_iterations": opts.size.max_iterations,
        "perturb": opts.perturb,
        "configs": configs_json(&opts.selected()),
    });
    std::fs::write(
        ctx.out.join("push_meta.json"),
        serde_json::to_string_pretty(&meta)?,
    )?;
    // The same T tasks for every configuration.
    let tasks: Vec<Task> = (0..opts.size.trials)
        .map(|t| setup.random_task(derive_seed(ctx.seed, &[10, t as u64])))
        .collect::<Result<_>>()?;
    let clock = std::time::Instant::now();
    let mut job = 0;
    // `c` stays the thesis index, so a selection changes no seed.
    for (c, config) in Config::thesis().into_iter().enumerate() {
        if !opts.is_selected(&config) {
            continue;
        }
        for (t, task) in tasks.iter().enumerate() {
            job += 1;
            if !opts.shard.takes(job - 1) || done.contains(&(config.label.clone(), t)) {
                continue;
            }
            let spec = TrialSpec {
                config: config.clone(),
                trial: t,
                seed: derive_seed(ctx.seed, &[11, c as u64, t as u64]),
                task: *task,
                perturbation: Perturbation::uniform(opts.perturb),
                rrt: RrtParams {
                    max_iterations: Some(opts.size.max_iterations),
                    ..RrtParams::default()
                },
                exec: ExecParams::default(),
            };
            let result = pool.install(|| run_trial(&setup, &spec, &mut |_, _| {}));
            let (run, nodes) = match result {
                Ok(report) => rows(&spec, &setup, &report, ctx.threads),
                Err(e) => (
                    error_row(&spec, &setup, &e.to_string(), ctx.threads),
                    Vec::new(),
                ),
            };
            eprintln!(
                "push  {:<5} trial {:>2}  {:<12} nodes {:>4}  pushes {:>2} ({} re-selected)  re-plans {}  error {:.3} m / {:.1}°  {:.1} s",
                run.config, run.trial, run.status, run.nodes, run.pushes, run.reselected, run.replans,
                run.final_trans_err_m, run.final_rot_err_deg, run.planning_time_s
            );
            // Nodes first, then the run row that marks the trial as done.
            for n in &nodes {
                node_csv.push(n)?;
            }
            runs.push(&run)?;
        }
    }
    drop((runs, node_csv));
    let all_runs: Vec<PushRunRow> = read_rows(&runs_path)?;
    let all_nodes: Vec<PushNodeRow> = read_rows(&nodes_path)?;
    charts(&ctx.out, &all_nodes)?;
    summary_line(&all_runs);
    // Planner steps/s against mujoco-testspeed on the same scene and threads.
    let testspeed_after = best_testspeed(&scene, ctx.threads, ts_steps, ts_repeats);
    let speed = SpeedReport::new(
        opts.robot.scene(),
        ctx.threads,
        &all_runs,
        [testspeed_before, testspeed_after]
            .into_iter()
            .flatten()
            .reduce(f64::max),
        [load_before, load_average()],
    );
    eprintln!("{}", speed.line());
    meta["speed"] = serde_json::to_value(&speed)?;
    // A resumed run may add configurations to those already in the CSVs:
    // the meta lists every configuration the runs hold.
    let held: Vec<Config> = Config::thesis()
        .into_iter()
        .filter(|c| opts.is_selected(c) || all_runs.iter().any(|r| r.config == c.label))
        .collect();
    meta["configs"] = configs_json(&held);
    std::fs::write(
        ctx.out.join("push_meta.json"),
        serde_json::to_string_pretty(&meta)?,
    )?;
    if let Some(path) = &opts.ompl_log {
        let log = ompl_experiment(&all_runs, ctx, opts, clock.elapsed().as_secs_f64());
        std::fs::write(path, log.render())
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("push  wrote OMPL benchmark log {}", path.display());
    }
    Ok(())
}

/// The runs as an OMPL benchmark experiment: one planner per configuration.
pub fn ompl_experiment(
    runs: &[PushRunRow],
    ctx: &Context,
    opts: &PushOptions,
    total: f64,
) -> OmplExperiment {
    use OmplType::*;
    type Column = (&'static str, OmplType, fn(&PushRunRow) -> f64);
    let props: Vec<Column> = vec![
        ("time", Real, |r| r.planning_time_s),
        ("solved", Boolean, |r| r.success as u8 as f64),
        ("approximate solution", Boolean, |r| {
            (r.first_plan != "Solved") as u8 as f64
        }),
        ("solution difference", Real, |r| r.final_rho),
        ("graph states", Integer, |r| r.nodes as f64),
        ("iterations", Integer, |r| r.iterations as f64),
        ("pushes", Integer, |r| r.pushes as f64),
        ("replans", Integer, |r| r.replans as f64),
        ("reselected pushes", Integer, |r| r.reselected as f64),
        ("final translational error", Real, |r| r.final_trans_err_m),
        ("final rotational error", Real, |r| r.final_rot_err_deg),
        ("simulated steps", Integer, |r| r.sim_steps as f64),
    ];
    let planners = opts
        .selected()
        .iter()
        .map(|c| OmplPlanner {
            name: format!("push_{}", c.label),
            common: vec![
                ("N".into(), c.push.n.to_string()),
                ("epsilon".into(), c.push.epsilon.to_string()),
                ("zeta2".into(), c.push.zeta2.to_string()),
                ("zeta3".into(), c.push.zeta3.to_string()),
            ],
            properties: props.iter().map(|(n, t, _)| (n.to_string(), *t)).collect(),
            runs: runs
                .iter()
                .filter(|r| r.config == c.label)
                .map(|r| props.iter().map(|(_, _, f)| Some(f(r))).collect())
                .collect(),
        })
        .collect();
    OmplExperiment {
        name: "spamplan_push".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        properties: vec![
            ("trials_per_config".into(), Integer, opts.size.trials as f64),
            ("perturbation".into(), Real, opts.perturb),
        ],
        host: std::env::var("HOSTNAME").unwrap_or_else(|_| "localhost".into()),
        date: format!(
            "unix {}",
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        ),
        setup: format!(
            "robot {}\nmujoco {}\ncommit {}\nmax iterations per plan {}",
            opts.robot.name(),
            ctx.meta.mujoco_version,
            ctx.meta.git_commit,
            opts.size.max_iterations
        ),
        seed: ctx.seed,
        time_limit: 0.0,
        memory_limit: 0.0,
        total_time: total,
        planners,
    }
}

/// Canonical order of result rows: configuration as in [`Config::thesis`], then trial.
fn config_rank(label: &str) -> usize {
    Config::thesis()
        .iter()
        .position(|c| c.label == label)
        .unwrap_or(usize::MAX)
}

/// `spamplan merge` for the push suite: shard outputs → one results set in the
/// order a single run writes (configuration, trial; nodes by plan and node).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<bool> {
    let Some((mut runs, mut nodes)) =
        read_shards::<PushRunRow, PushNodeRow>(dirs, RUNS_CSV, NODES_CSV)?
    else {
        return Ok(false);
    };
    let mut seen = BTreeSet::new();
    runs.retain(|r| seen.insert((r.config.clone(), r.trial)));
    let mut seen_nodes = BTreeSet::new();
    nodes.retain(|n| seen_nodes.insert((n.config.clone(), n.trial, n.plan, n.node)));
    runs.sort_by_key(|r| (config_rank(&r.config), r.trial));
    nodes.sort_by_key(|n| (config_rank(&n.config), n.trial, n.plan, n.node));
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    super::physics::write_csv(&out.join(RUNS_CSV), &runs)?;
    super::physics::write_csv(&out.join(NODES_CSV), &nodes)?;
    if let Some(meta) = dirs
        .iter()
        .map(|d| d.join("push_meta.json"))
        .find(|p| p.exists())
    {
        std::fs::copy(meta, out.join("push_meta.json"))?;
    }
    charts(out, &nodes)?;
    Ok(true)
}

/// `spamplan plot` for the push suite: redraw the charts from the CSVs alone.
pub fn replot(dir: &Path) -> Result<bool> {
    if !dir.join(NODES_CSV).exists() {
        return Ok(false);
    }
    let nodes: Vec<PushNodeRow> = read_rows(&dir.join(NODES_CSV))?;
    charts(dir, &nodes)?;
    Ok(true)
}

fn error_row(spec: &TrialSpec, setup: &Setup, msg: &str, threads: usize) -> PushRunRow {
    let e = setup
        .world
        .metric()
        .error(&spec.task.start, &spec.task.goal);
    PushRunRow {
        config: spec.config.label.clone(),
        trial: spec.trial,
        seed: spec.seed,
        robot: setup.robot.name().into(),
        success: false,
        planned_success: false,
        status: format!("plan_error: {}", msg.replace(['\n', ','], " ")),
        first_plan: "none".into(),
        nodes: 0,
        iterations: 0,
        planned_pushes: 0,
        pushes: 0,
        replans: 0,
        reselected: 0,
        final_trans_err_m: e.trans,
        final_rot_err_deg: e.rot_deg,
        final_rho: e.rho,
        start_trans_err_m: e.trans,
        start_rot_err_deg: e.rot_deg,
        planning_time_s: 0.0,
        sim_steps: 0,
        steps_per_s: 0.0,
        perturb: spec.perturbation.friction,
        exec_sim_steps: 0,
        threads,
        mj_step_share: 0.0,
        stepping_steps_per_s: 0.0,
    }
}

fn summary_line(runs: &[PushRunRow]) {
    let mut by: BTreeMap<&str, (usize, usize, usize, usize)> = BTreeMap::new();
    for r in runs {
        let e = by.entry(r.config.as_str()).or_default();
        e.0 += r.success as usize;
        e.1 += r.planned_success as usize;
        e.2 += 1;
        e.3 += r.nodes;
    }
    for (c, (ok, planned, n, nodes)) in by {
        eprintln!(
            "push  {c:<5} executed success {ok}/{n}, first plan solved {planned}/{n}, mean nodes {:.1}",
            nodes as f64 / n.max(1) as f64
        );
    }
}

/// Figs. 5.1 and 5.2 from the node rows: per configuration, the mean (and a
/// ±1 sd band) over trials of each quantity at the k-th node of the first
/// plan's solution path.
pub fn charts(out: &Path, nodes: &[PushNodeRow]) -> Result<()> {
    let mut configs: Vec<&str> = Vec::new();
    for n in nodes {
        if !configs.contains(&n.config.as_str()) {
            configs.push(&n.config);
        }
    }
    let series = |f: &dyn Fn(&PushNodeRow) -> f64| -> Vec<BandSeries> {
        configs
            .iter()
            .map(|c| {
                let mut by_depth: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
                for n in nodes
                    .iter()
                    .filter(|n| n.config == *c && n.plan == 0 && n.on_path)
                {
                    by_depth.entry(n.depth).or_default().push(f(n));
                }
                BandSeries {
                    label: c.to_string(),
                    points: by_depth
                        .into_iter()
                        .filter_map(|(d, v)| mean_band(&v).map(|(m, lo, hi)| (d as f64, m, lo, hi)))
                        .collect(),
                    color: None,
                }
            })
            .collect()
    };
    let x = "nodes in the solution path";
    band_panels(
        &out.join("push_fig5_1.png"),
        "Fig. 5.1 — error to the goal along the solution path (mean ± sd over trials)",
        &[
            Panel {
                title: "(a) translational error".into(),
                x_label: x.into(),
                y_label: "m".into(),
                series: series(&|n| n.trans_err_m),
                y_range: None,
            },
            Panel {
                title: "(b) rotational error".into(),
                x_label: x.into(),
                y_label: "degrees".into(),
                series: series(&|n| n.rot_err_deg),
                y_range: None,
            },
        ],
    )?;
    band_panels(
        &out.join("push_fig5_2.png"),
        "Fig. 5.2 — combined cost and computation time along the solution path",
        &[
            Panel {
                title: "(a) combined cost ρ (eq. 5.4)".into(),
                x_label: x.into(),
                y_label: "ρ".into(),
                series: series(&|n| n.rho),
                y_range: None,
            },
            Panel {
                title: "(b) computation time".into(),
                x_label: x.into(),
                y_label: "s".into(),
                series: series(&|n| n.elapsed_s),
                y_range: None,
            },
        ],
    )?;
    Ok(())
}
