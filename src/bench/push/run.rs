//! Running the push sweep: every selected configuration on the same random
//! tasks, the planner's speed next to `mujoco-testspeed`, and the summary line.

use super::*;

/// The planner's simulated steps per second against `mujoco-testspeed` on the
/// same scene and thread count (the `speed` object of `push_meta.json`).
///
/// The trials counted are those planned on the sweep's `threads` workers,
/// `side_by_side` at a time (`--parallel`: 1, or one per worker).
/// `planner_steps_per_s` = side_by_side · Σ sim_steps / Σ planning_time:
/// what the machine plans per second while every worker is busy (with
/// trials side by side, a trial that ends the sweep alone on every worker
/// is counted as if it still shared them, so the figure is then an upper
/// estimate and `sweep_steps_per_s` the lower one). It splits into
/// `mj_step_share` (the share of the workers' planning time spent inside
/// `mj_step`) times `stepping_steps_per_s` (the rate of the
/// `mj_step` calls alone, summed over the `threads` workers): the first is
/// what the planner's own code costs, the second what the physics of the
/// pushes costs per step (contact-rich pushing needs more solver iterations
/// than `mujoco-testspeed`'s resting scene). `sweep_steps_per_s` is the
/// whole sweep's throughput: the steps of the trials this invocation ran over
/// its wall time, idle workers at the end and execution included.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedReport {
    pub scene: String,
    pub threads: usize,
    /// Trials planning at once on the `threads` workers.
    pub trials_side_by_side: usize,
    pub trials: usize,
    pub sim_steps: usize,
    pub planning_time_s: f64,
    pub planner_steps_per_s: f64,
    pub mj_step_share: f64,
    pub stepping_steps_per_s: f64,
    /// Steps per wall second over the trials this invocation ran (None when
    /// it ran none, e.g. a resume of a finished sweep).
    pub sweep_steps_per_s: Option<f64>,
    /// Best of the `mujoco-testspeed` runs before and after the sweep (steps/s
    /// summed over threads, as `physics.csv`); None if it is not installed.
    pub testspeed_steps_per_s: Option<f64>,
    /// planner_steps_per_s / testspeed_steps_per_s.
    pub ratio_vs_testspeed: Option<f64>,
    /// stepping_steps_per_s / testspeed_steps_per_s.
    pub stepping_ratio_vs_testspeed: Option<f64>,
    /// sweep_steps_per_s / testspeed_steps_per_s.
    pub sweep_ratio_vs_testspeed: Option<f64>,
    /// 1-minute load average before and after the sweep (the host is shared).
    pub load_average: [Option<f64>; 2],
}

/// What the speed report is computed from besides the rows.
#[derive(Debug, Clone, Copy)]
pub struct SpeedInputs {
    pub threads: usize,
    pub side_by_side: usize,
    pub testspeed: Option<f64>,
    pub load_average: [Option<f64>; 2],
    /// (steps, wall seconds) of the trials this invocation ran.
    pub sweep: Option<(usize, f64)>,
}

impl SpeedReport {
    /// Aggregates the runs planned on the `threads` workers.
    pub fn new(scene: &str, runs: &[PushRunRow], inputs: SpeedInputs) -> SpeedReport {
        let SpeedInputs {
            threads,
            side_by_side,
            testspeed,
            load_average,
            sweep,
        } = inputs;
        let side_by_side = side_by_side.max(1);
        let runs: Vec<&PushRunRow> = runs
            .iter()
            .filter(|r| r.threads == threads && r.sim_steps > 0)
            .collect();
        let steps: usize = runs.iter().map(|r| r.sim_steps).sum();
        let time: f64 = runs.iter().map(|r| r.planning_time_s).sum();
        // Σ step time = Σ share · threads · planning time (the rows' share).
        let step_time: f64 = runs
            .iter()
            .map(|r| r.mj_step_share * threads as f64 * r.planning_time_s)
            .sum();
        let rate = side_by_side as f64 * steps as f64 / time.max(1e-9);
        // Worker seconds the counted trials had: their planning time, each
        // trial holding threads / side_by_side workers.
        let worker_time = time * threads as f64 / side_by_side as f64;
        let stepping = (threads * steps) as f64 / step_time.max(1e-9);
        let swept = sweep.map(|(s, t)| (s as f64 / t.max(1e-9)).round());
        let round3 = |x: f64| (x * 1000.0).round() / 1000.0;
        let vs = |x: Option<f64>| x.zip(testspeed).map(|(x, t)| round3(x / t));
        SpeedReport {
            scene: scene.into(),
            threads,
            trials_side_by_side: side_by_side,
            trials: runs.len(),
            sim_steps: steps,
            planning_time_s: time,
            planner_steps_per_s: rate.round(),
            mj_step_share: round3(step_time / worker_time.max(1e-9)),
            stepping_steps_per_s: stepping.round(),
            sweep_steps_per_s: swept,
            testspeed_steps_per_s: testspeed.map(f64::round),
            ratio_vs_testspeed: vs(Some(rate)),
            stepping_ratio_vs_testspeed: vs(Some(stepping)),
            sweep_ratio_vs_testspeed: vs(swept),
            load_average,
        }
    }

    /// One line for the log.
    pub fn line(&self) -> String {
        let vs = |r: Option<f64>| r.map_or("-".to_string(), |r| format!("{r:.2}×"));
        format!(
            "push  speed on {} thread(s), {} trial(s) at once: planner {:.0} steps/s, mj_step {:.0} % of worker time \
             (stepping alone {:.0} steps/s), sweep {}; mujoco-testspeed {} → {} (stepping alone {}, sweep {}); load {}",
            self.threads,
            self.trials_side_by_side,
            self.planner_steps_per_s,
            self.mj_step_share * 100.0,
            self.stepping_steps_per_s,
            self.sweep_steps_per_s
                .map_or("-".to_string(), |s| format!("{s:.0} steps/s")),
            self.testspeed_steps_per_s
                .map_or("not installed".to_string(), |t| format!("{t:.0} steps/s")),
            vs(self.ratio_vs_testspeed),
            vs(self.stepping_ratio_vs_testspeed),
            vs(self.sweep_ratio_vs_testspeed),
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
        .filter_map(|_| crate::bench::physics::testspeed(scene, steps, threads))
        .reduce(f64::max)
}
pub fn run(ctx: &Context, opts: &PushOptions) -> Result<()> {
    let setup = Setup::load(opts.robot, &ctx.mjcf)?;
    let pool = Context::pool(ctx.threads)?;
    let runs_path = ctx.out.join(RUNS_CSV);
    let nodes_path = ctx.out.join(NODES_CSV);
    let id = identity(ctx, opts)?;
    let done = if opts.resume {
        crate::bench::identity::check_resume(&ctx.out, "push_meta.json", &id)?;
        resumed_trials(&runs_path, &nodes_path)?
    } else {
        BTreeSet::new()
    };
    let mut csvs = SweepCsvs::open(opts.resume, &runs_path, &nodes_path)?;
    let baseline = SpeedBaseline::measure(ctx, opts);
    let mut meta = serde_json::json!({
        "suite": "push",
        "identity": id,
        "meta": ctx.meta,
        "robot": opts.robot.name(),
        "trials_per_config": opts.size.trials,
        "max_iterations": opts.size.max_iterations,
        "perturb": opts.perturb,
        "replan": opts.replan.name(),
        "parallel": opts.parallel.name(),
        "tasks": opts.tasks.name(),
        "max_total_nodes": opts.max_total_nodes,
        "configs": configs_json(&opts.selected()),
    });
    write_meta(ctx, &meta)?;
    // The same T tasks for every configuration.
    let tasks: Vec<Task> = match opts.tasks {
        TaskSet::Random => (0..opts.size.trials)
            .map(|t| setup.random_task(derive_seed(ctx.seed, &[stream::PUSH_TASK, t as u64])))
            .collect::<Result<_>>()?,
        TaskSet::Hard => setup.hard_tasks(opts.size.trials)?,
    };
    write_tasks(&ctx.out.join(TASKS_CSV), opts.tasks, &tasks)?;
    let clock = std::time::Instant::now();
    let mut job = 0;
    let mut specs = Vec::new();
    // `c` stays the thesis index, so a selection changes no seed.
    for (c, config) in Config::thesis().into_iter().enumerate() {
        if !opts.is_selected(&config) {
            continue;
        }
        for (t, task) in tasks.iter().enumerate() {
            job += 1;
            if opts.shard.takes(job - 1) && !done.contains(&(config.label.clone(), t)) {
                specs.push(trial_spec(ctx, opts, c, &config, t, task));
            }
        }
    }
    let threads = ctx.threads;
    let mut sweep_steps = 0;
    let mut write = |(run, nodes): (PushRunRow, Vec<PushNodeRow>)| {
        sweep_steps += run.sim_steps;
        csvs.push(&run, &nodes)
    };
    match opts.parallel {
        Parallelism::Candidates => {
            for spec in &specs {
                write(pool.install(|| run_one(&setup, spec, threads)))?;
            }
        }
        Parallelism::Trials => {
            use crate::bench::workers::{run_jobs, Workers};
            let pool = std::sync::Arc::new(pool);
            run_jobs(
                &specs,
                opts.parallel.side_by_side(threads),
                Workers::Plain,
                |spec| crate::push::batches::on_pool(&pool, || run_one(&setup, spec, threads)),
                write,
            )?
        }
    }
    let sweep_time = clock.elapsed().as_secs_f64();
    drop(csvs);
    // Canonical order on disk (trials side by side finish in any order).
    let (all_runs, all_nodes) = canonical(read_rows(&runs_path)?, read_rows(&nodes_path)?);
    crate::bench::record::write_csv(&nodes_path, &all_nodes)?;
    crate::bench::record::write_csv(&runs_path, &all_runs)?;
    let all_runs: Vec<PushRunRow> = read_rows(&runs_path)?;
    let all_nodes: Vec<PushNodeRow> = read_rows(&nodes_path)?;
    charts(&ctx.out, &all_runs, &all_nodes)?;
    summary_line(&all_runs);
    let sweep = (!specs.is_empty()).then_some((sweep_steps, sweep_time));
    let speed = baseline.report(ctx, opts, &all_runs, sweep);
    eprintln!("{}", speed.line());
    meta["speed"] = serde_json::to_value(&speed)?;
    // A resumed run may add configurations to those already in the CSVs:
    // the meta lists every configuration the runs hold.
    let held: Vec<Config> = Config::thesis()
        .into_iter()
        .filter(|c| opts.is_selected(c) || all_runs.iter().any(|r| r.config == c.label))
        .collect();
    meta["configs"] = configs_json(&held);
    write_meta(ctx, &meta)?;
    if let Some(path) = &opts.ompl_log {
        let log = ompl_experiment(&all_runs, ctx, opts, clock.elapsed().as_secs_f64());
        std::fs::write(path, log.render())
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("push  wrote OMPL benchmark log {}", path.display());
    }
    Ok(())
}

/// What decides the push rows (see [`crate::bench::identity`]): seed,
/// robot, perturbation, the re-plan cap and the scene files.
fn identity(
    ctx: &Context,
    opts: &PushOptions,
) -> Result<serde_json::Map<String, serde_json::Value>> {
    let mut id = serde_json::Map::new();
    id.insert("seed".into(), ctx.seed.into());
    id.insert("robot".into(), opts.robot.name().into());
    id.insert("perturb".into(), opts.perturb.into());
    // absent = cold, so the runs written before `--replan` existed still resume
    if opts.replan != ReplanMode::Cold {
        id.insert("replan".into(), opts.replan.name().into());
    }
    if opts.tasks != TaskSet::Random {
        id.insert("tasks".into(), opts.tasks.name().into());
    }
    if let Some(n) = opts.max_total_nodes {
        id.insert("max_total_nodes".into(), n.into());
    }
    id.insert("max_iterations".into(), opts.size.max_iterations.into());
    id.insert(
        "mjcf".into(),
        crate::bench::identity::tree_hash(&ctx.mjcf)?.into(),
    );
    Ok(id)
}

/// --resume: trials with a run row are done; node rows of unfinished trials
/// (written before their run row) are dropped so nothing is duplicated.
fn resumed_trials(runs_path: &Path, nodes_path: &Path) -> Result<BTreeSet<(String, usize)>> {
    let runs: Vec<PushRunRow> = read_rows(runs_path)?;
    let done: BTreeSet<_> = runs.iter().map(|r| (r.config.clone(), r.trial)).collect();
    let nodes: Vec<PushNodeRow> = read_rows(nodes_path)?;
    let kept: Vec<_> = nodes
        .into_iter()
        .filter(|n| done.contains(&(n.config.clone(), n.trial)))
        .collect();
    crate::bench::record::write_csv(nodes_path, &kept)?;
    Ok(done)
}

/// The sweep's run and node CSVs, written as trials finish.
struct SweepCsvs {
    runs: Appender,
    nodes: Appender,
}

impl SweepCsvs {
    /// Appending to the CSVs (`resume`) or created afresh.
    fn open(resume: bool, runs_path: &Path, nodes_path: &Path) -> Result<SweepCsvs> {
        let (runs, nodes) = if resume {
            (Appender::append(runs_path)?, Appender::append(nodes_path)?)
        } else {
            (Appender::create(runs_path)?, Appender::create(nodes_path)?)
        };
        Ok(SweepCsvs { runs, nodes })
    }

    /// Nodes first, then the run row that marks the trial as done.
    fn push(&mut self, run: &PushRunRow, nodes: &[PushNodeRow]) -> Result<()> {
        for n in nodes {
            self.nodes.push(n)?;
        }
        self.runs.push(run)
    }
}

/// `mujoco-testspeed` and the load average before the sweep, for the speed
/// report after it.
struct SpeedBaseline {
    scene: PathBuf,
    steps: usize,
    repeats: usize,
    testspeed: Option<f64>,
    load: Option<f64>,
}

impl SpeedBaseline {
    fn measure(ctx: &Context, opts: &PushOptions) -> SpeedBaseline {
        let scene = ctx.mjcf.join(opts.robot.scene());
        let (steps, repeats) = if ctx.quick { (4_000, 1) } else { (20_000, 3) };
        let load = load_average();
        let testspeed = best_testspeed(&scene, ctx.threads, steps, repeats);
        SpeedBaseline {
            scene,
            steps,
            repeats,
            testspeed,
            load,
        }
    }

    /// Planner steps/s against mujoco-testspeed on the same scene and threads
    /// (the best of the runs before and after the sweep).
    fn report(
        &self,
        ctx: &Context,
        opts: &PushOptions,
        runs: &[PushRunRow],
        sweep: Option<(usize, f64)>,
    ) -> SpeedReport {
        let testspeed_after = best_testspeed(&self.scene, ctx.threads, self.steps, self.repeats);
        let inputs = SpeedInputs {
            threads: ctx.threads,
            side_by_side: opts.parallel.side_by_side(ctx.threads),
            testspeed: [self.testspeed, testspeed_after]
                .into_iter()
                .flatten()
                .reduce(f64::max),
            load_average: [self.load, load_average()],
            sweep,
        };
        SpeedReport::new(opts.robot.scene(), runs, inputs)
    }
}

fn write_meta(ctx: &Context, meta: &serde_json::Value) -> Result<()> {
    std::fs::write(
        ctx.out.join("push_meta.json"),
        serde_json::to_string_pretty(meta)?,
    )?;
    Ok(())
}

/// Trial `t` of configuration `c` (its thesis index) on `task`.
fn trial_spec(
    ctx: &Context,
    opts: &PushOptions,
    c: usize,
    config: &Config,
    t: usize,
    task: &Task,
) -> TrialSpec {
    TrialSpec {
        config: config.clone(),
        trial: t,
        seed: derive_seed(ctx.seed, &[stream::PUSH_TRIAL, c as u64, t as u64]),
        task: *task,
        perturbation: Perturbation::uniform(opts.perturb),
        rrt: RrtParams {
            max_iterations: Some(opts.size.max_iterations),
            ..RrtParams::default()
        },
        exec: ExecParams {
            replan: opts.replan,
            max_total_nodes: opts.max_total_nodes,
            ..ExecParams::default()
        },
    }
}

/// One trial on the current rayon pool (`threads` workers), its rows (an
/// error row if it failed) after its log line.
fn run_one(setup: &Setup, spec: &TrialSpec, threads: usize) -> (PushRunRow, Vec<PushNodeRow>) {
    let (run, nodes, why) = match run_trial(setup, spec, &mut |_, _| {}) {
        Ok(report) => {
            let (run, nodes) = rows(spec, setup, &report, threads);
            (run, nodes, replan_tally(&report.replan_reasons))
        }
        Err(e) => (
            error_row(spec, setup, &e.to_string(), threads),
            Vec::new(),
            String::new(),
        ),
    };
    eprintln!(
        "push  {:<5} trial {:>2}  {:<12} nodes {:>4}  pushes {:>2} ({} re-selected)  re-plans {}{why}  error {:.3} m / {:.1}°  {:.1} s",
        run.config, run.trial, run.status, run.nodes, run.pushes, run.reselected, run.replans,
        run.final_trans_err_m, run.final_rot_err_deg, run.planning_time_s
    );
    (run, nodes)
}

/// " (missed node ×2, predicted miss ×1)": why the trial re-planned, for the log.
fn replan_tally(reasons: &[ReplanReason]) -> String {
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for r in reasons {
        let kind = match r {
            ReplanReason::NothingToExecute => "nothing to execute",
            ReplanReason::MissedNode { .. } => "missed node",
            ReplanReason::NoPushNearer => "no push nearer",
            ReplanReason::PredictedMiss => "predicted miss",
        };
        match counts.iter_mut().find(|(k, _)| *k == kind) {
            Some(c) => c.1 += 1,
            None => counts.push((kind, 1)),
        }
    }
    if counts.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = counts.iter().map(|(k, n)| format!("{k} ×{n}")).collect();
    format!(" ({})", parts.join(", "))
}

pub(crate) fn summary_line(runs: &[PushRunRow]) {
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

/// `push_tasks.csv`: every task of the sweep, trial by trial (the same for
/// every configuration and shard).
fn write_tasks(path: &Path, set: TaskSet, tasks: &[Task]) -> Result<()> {
    let rows: Vec<PushTaskRow> = tasks
        .iter()
        .enumerate()
        .map(|(t, task)| {
            let name = match set {
                TaskSet::Random => format!("random_{t}"),
                TaskSet::Hard => task_set::HARD[t].name.to_string(),
            };
            PushTaskRow::new(t, name, task)
        })
        .collect();
    crate::bench::record::write_csv(path, &rows)
}
