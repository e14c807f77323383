//! Running the grasp sweep: workers pull trials in canonical order, append
//! each finished trial's rows, and the files are rewritten in canonical order
//! at the end.

use super::*;
use crate::grasp::holding;

/// Runs one trial with the run's `params` and belief size (`belief_draws`);
/// every failure becomes rows with a status.
pub(crate) fn run_job(
    model: &ObjectModel,
    job: &Job,
    params: &StrategyParams,
    belief_draws: usize,
) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>) {
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_trial(
            model,
            &TrialCondition {
                views: Some(job.views),
                calibration: Calibration {
                    draws: belief_draws,
                    ..Calibration::new(job.pose_error_cm)
                },
                estimator: job.estimator,
            },
            job.seed,
            &STRATEGIES,
            params,
            &mut |_, _| {},
        )
    }));
    match result {
        Ok(Ok((_, trial))) => rows_of(job, &trial),
        Ok(Err(e)) => (
            failed_rows(
                job,
                params,
                &format!("perception_error: {}", one_line(&format!("{e:#}"))),
            ),
            Vec::new(),
        ),
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            (
                failed_rows(job, params, &format!("panic: {}", one_line(&msg))),
                Vec::new(),
            )
        }
    }
}
/// Where finished trials go.
pub(crate) struct Sink {
    runs: Appender,
    iters: Appender,
    finished: usize,
}
impl Sink {
    /// Iteration rows first, then the run rows that mark the trial as done.
    fn write(&mut self, runs: &[GraspRunRow], iters: &[GraspIterationRow]) -> Result<()> {
        for r in iters {
            self.iters.push(r)?;
        }
        for r in runs {
            self.runs.push(r)?;
        }
        Ok(())
    }
}
/// "1m40s", "35s", "2h05m".
pub fn fmt_duration(secs: f64) -> String {
    let s = secs.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}
pub(crate) fn progress_line(runs: &[GraspRunRow]) -> String {
    let Some(r0) = runs.first() else {
        return String::new();
    };
    let head = format!(
        "{} {} view(s) {} cm {} trial {}",
        r0.object, r0.views, r0.pose_error_cm, r0.estimator, r0.trial
    );
    match r0.coverage_pct {
        None => format!("{head}: {}", r0.status),
        Some(c) => {
            let parts: Vec<String> = runs
                .iter()
                .map(|r| {
                    let label = r
                        .strategy
                        .parse::<Strategy>()
                        .map_or(r.strategy.clone(), |s| s.label().to_string());
                    format!(
                        "{label} {} ({} it)",
                        if r.success {
                            "ok"
                        } else if r.lifted {
                            // the executor's `success`: lifted, but not at the target grasp
                            "lifted off target"
                        } else {
                            r.status.as_str()
                        },
                        r.iterations
                    )
                })
                .collect();
            format!("{head} (coverage {c:.0} %): {}", parts.join(", "))
        }
    }
}
pub fn run(ctx: &Context, opts: &GraspOptions) -> Result<()> {
    anyhow::ensure!(
        !opts.objects.is_empty(),
        "--objects needs at least one object"
    );
    anyhow::ensure!(
        !opts.views.is_empty(),
        "--views needs at least one view count"
    );
    check_objects(&opts.objects, &ctx.mjcf)?;
    let runs_path = ctx.out.join(RUNS_CSV);
    let iters_path = ctx.out.join(ITERATIONS_CSV);
    let order = Order {
        objects: opts.objects.iter().map(|o| object_name(o)).collect(),
        views: opts.views.clone(),
        pose_errors: opts.pose_errors.clone(),
        estimators: opts
            .estimators
            .iter()
            .map(|e| e.name().to_string())
            .collect(),
    };
    let id = identity(ctx, opts)?;
    let done = if opts.resume {
        crate::bench::identity::check_resume(&ctx.out, META_JSON, &id)?;
        resumed_trials(&runs_path, &iters_path)?
    } else {
        BTreeSet::new()
    };
    let jobs = all_jobs(ctx.seed, opts);
    let total_jobs = jobs.len();
    let pending: Vec<Job> = jobs
        .into_iter()
        .filter(|j| opts.shard.takes(j.index))
        .filter(|j| !done.contains(&j.key()))
        .collect();
    let models = build_models(ctx, opts, &pending)?;

    let (runs_w, iters_w) = if opts.resume {
        (
            Appender::append(&runs_path)?,
            Appender::append(&iters_path)?,
        )
    } else {
        (
            Appender::create(&runs_path)?,
            Appender::create(&iters_path)?,
        )
    };
    write_meta(ctx, opts, total_jobs, &id, None)?;
    announce(ctx, opts, pending.len(), done.len());

    let clock = Instant::now();
    let sink = Sink {
        runs: runs_w,
        iters: iters_w,
        finished: 0,
    };
    run_pending(ctx, opts, &pending, &models, sink, clock)?;

    // Canonical order on disk.
    let (mut runs, mut iters, _) = complete_trials(read_rows(&runs_path)?, read_rows(&iters_path)?);
    order.sort(&mut runs, &mut iters);
    crate::bench::record::write_csv(&iters_path, &iters)?;
    crate::bench::record::write_csv(&runs_path, &runs)?;
    // A resumed run may hold more than this request: the meta says what.
    write_meta(ctx, opts, total_jobs, &id, Some(&runs))?;
    charts(&ctx.out, &runs, &order)?;
    summary_lines(&runs);
    if let Some(path) = &opts.ompl_log {
        let log = ompl_experiment(&runs, ctx, opts, clock.elapsed().as_secs_f64());
        std::fs::write(path, log.render())
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("grasp wrote OMPL benchmark log {}", path.display());
    }
    Ok(())
}

/// --resume: complete trials are done; rows of a trial cut by the
/// interruption are dropped so nothing is duplicated.
fn resumed_trials(runs_path: &Path, iters_path: &Path) -> Result<BTreeSet<Key>> {
    let (runs, iters, done) = complete_trials(read_rows(runs_path)?, read_rows(iters_path)?);
    crate::bench::record::write_csv(iters_path, &iters)?;
    crate::bench::record::write_csv(runs_path, &runs)?;
    Ok(done)
}

/// One model per object with work to do, built in parallel, before any
/// file is truncated (a bad object file fails here).
fn build_models(
    ctx: &Context,
    opts: &GraspOptions,
    pending: &[Job],
) -> Result<BTreeMap<String, ObjectModel>> {
    let pool = Context::pool(ctx.threads)?;
    let needed: Vec<(String, String)> = opts
        .objects
        .iter()
        .map(|o| (object_name(o), o.clone()))
        .filter(|(n, _)| pending.iter().any(|j| &j.object == n))
        .collect();
    let t_models = Instant::now();
    let mut models: BTreeMap<String, ObjectModel> = pool.install(|| {
        needed
            .par_iter()
            .map(|(name, arg)| {
                ObjectModel::new(arg, &ctx.mjcf, model_seed(ctx.seed, name))
                    .with_context(|| format!("object {arg}"))
                    .map(|m| (name.clone(), m))
            })
            .collect::<Result<BTreeMap<_, _>>>()
    })?;
    for (name, m) in models.iter_mut() {
        let seed = model_seed(ctx.seed, name);
        if let Some(r) = pool.install(|| holding::prepare(m, &opts.params, seed)) {
            eprintln!("grasp {}", holding::report(name, &r));
        }
    }
    if !models.is_empty() {
        eprintln!(
            "grasp built {} object model(s) in {:.1} s",
            models.len(),
            t_models.elapsed().as_secs_f64()
        );
    }
    drop(pool);
    Ok(models)
}

/// The log line of what the sweep is about to run.
fn announce(ctx: &Context, opts: &GraspOptions, pending: usize, done: usize) {
    eprintln!(
        "grasp {} trial(s) to run ({} object(s) × {} view condition(s) × {} pose-error condition(s) × {} estimator(s) × {} trial(s){}{}) on {} thread(s)",
        pending,
        opts.objects.len(),
        opts.views.len(),
        opts.pose_errors.len(),
        opts.estimators.len(),
        opts.trials,
        if opts.shard.count > 1 {
            format!(", shard {}/{}", opts.shard.index, opts.shard.count)
        } else {
            String::new()
        },
        if done == 0 {
            String::new()
        } else {
            format!(", {} already done", done)
        },
        ctx.threads
    );
}

/// The pending trials on `--threads` workers ([`crate::bench::workers`]),
/// each finished trial's rows appended as it ends. The first error (or
/// `--stop-after`) stops every worker after its current trial.
fn run_pending(
    ctx: &Context,
    opts: &GraspOptions,
    pending: &[Job],
    models: &BTreeMap<String, ObjectModel>,
    mut sink: Sink,
    clock: Instant,
) -> Result<()> {
    let workers = ctx.threads.min(pending.len());
    let run = |job: &Job| {
        let t0 = Instant::now();
        let (runs, iters) = run_job(&models[&job.object], job, &opts.params, opts.belief_draws);
        (runs, iters, t0.elapsed().as_secs_f64())
    };
    let finish = |(runs, iters, secs): (Vec<GraspRunRow>, Vec<GraspIterationRow>, f64)| {
        sink.write(&runs, &iters)?;
        sink.finished += 1;
        let n = sink.finished;
        anyhow::ensure!(
            opts.stop_after != Some(n),
            "stopped after {n} trial(s) as asked"
        );
        // Throughput so far; meaningless until every worker finished one.
        let eta = if n < workers {
            "–".to_string()
        } else {
            let per = clock.elapsed().as_secs_f64() / n as f64;
            fmt_duration(per * (pending.len() - n) as f64)
        };
        eprintln!(
            "grasp {n}/{} trials, ETA {eta}  {}; {secs:.1} s",
            pending.len(),
            progress_line(&runs),
        );
        Ok(())
    };
    use crate::bench::workers::{run_jobs, Workers};
    run_jobs(pending, workers, Workers::OneThreadPools, run, finish)
}

/// What decides the grasp rows (see [`crate::bench::identity`]): the seed,
/// the strategy parameters, the scene files, and every object file given by path.
pub(crate) fn identity(
    ctx: &Context,
    opts: &GraspOptions,
) -> Result<serde_json::Map<String, serde_json::Value>> {
    use crate::bench::identity::{content_hash, file_hash, tree_hash, OBJECT_PREFIX};
    let mut id = serde_json::Map::new();
    id.insert("seed".into(), ctx.seed.into());
    id.insert(
        "strategy_params".into(),
        content_hash(format!("{:?}", opts.params).as_bytes()).into(),
    );
    id.insert("mjcf".into(), tree_hash(&ctx.mjcf)?.into());
    // recorded only when not the default, so directories written before the
    // option existed keep their identity
    if opts.belief_draws != crate::perception::calibration::DEFAULT_DRAWS {
        id.insert("belief_draws".into(), opts.belief_draws.into());
    }
    // the belief update (`--moves`): absent is the sequential filter, the
    // only update of the directories written before the option existed
    if opts.params.update.moves != 0 {
        id.insert("moves".into(), opts.params.update.moves.into());
    }
    for o in opts.objects.iter().filter(|o| looks_like_path(o)) {
        let xml = Path::new(o);
        let both = format!(
            "{}{}",
            file_hash(xml)?,
            file_hash(&xml.with_extension("grasp.toml"))?
        );
        id.insert(format!("{OBJECT_PREFIX}{}", object_name(o)), both.into());
    }
    Ok(id)
}

pub(crate) fn write_meta(
    ctx: &Context,
    opts: &GraspOptions,
    total_jobs: usize,
    id: &serde_json::Map<String, serde_json::Value>,
    rows: Option<&[GraspRunRow]>,
) -> Result<()> {
    let mut meta = serde_json::json!({
        "suite": "grasp",
        "identity": id,
        "meta": ctx.meta,
        "objects": opts.objects.iter().map(|o| object_name(o)).collect::<Vec<_>>(),
        "object_args": opts.objects,
        "views": opts.views,
        "pose_errors": opts.pose_errors,
        "estimators": opts.estimators.iter().map(|e| e.name()).collect::<Vec<_>>(),
        "calibration": "per trial, believed = E · true; t ~ N(0, σ²I), σ = m/1.5382 cm; rotation vector ~ N(0, σ_r²I) about the object centre, σ_r = 2°/cm · σ (perception::calibration)",
        "belief_draws": opts.belief_draws,
        "belief_update": if opts.params.update.moves == 0 {
            "sequential filter".to_string()
        } else {
            format!("resample-move, {} sweeps per update", opts.params.update.moves)
        },
        "success_tolerance": {"linear_m": GRASP_TOLERANCE_M, "deg": GRASP_TOLERANCE_DEG},
        "trials_per_condition": opts.trials,
        "trials_total": total_jobs,
        "strategies": STRATEGIES.iter().map(|s| s.label()).collect::<Vec<_>>(),
        "max_iterations": opts.params.max_iterations,
        "replan_from": opts.params.replan_from.name(),
        "plan_attempts": opts.params.plan_attempts,
        "strategy_params": format!("{:?}", opts.params),
        "shard": format!("{}/{}", opts.shard.index, opts.shard.count),
        "seeds": "trial: derive_seed(seed, [30, fnv1a(object), views, trial]); object model: derive_seed(seed, [31, fnv1a(object)])",
    });
    if let Some(rows) = rows {
        meta["held"] = held(rows);
    }
    std::fs::write(
        ctx.out.join(META_JSON),
        serde_json::to_string_pretty(&meta)?,
    )
    .with_context(|| format!("cannot write {}", ctx.out.join(META_JSON).display()))?;
    Ok(())
}
/// What the CSVs hold, whatever the request: objects (first-seen order),
/// view and pose-error conditions, estimators, and trials (one per object ×
/// views × pose error × estimator × trial index).
fn held(rows: &[GraspRunRow]) -> serde_json::Value {
    let mut objects: Vec<&str> = Vec::new();
    for r in rows {
        if !objects.contains(&r.object.as_str()) {
            objects.push(&r.object);
        }
    }
    let views: BTreeSet<usize> = rows.iter().map(|r| r.views).collect();
    let mut pose_errors: Vec<f64> = rows.iter().map(|r| r.pose_error_cm).collect();
    pose_errors.sort_by(f64::total_cmp);
    pose_errors.dedup();
    let mut estimators: Vec<&str> = Vec::new();
    for r in rows {
        if !estimators.contains(&r.estimator.as_str()) {
            estimators.push(&r.estimator);
        }
    }
    let trials: BTreeSet<Key> = rows.iter().map(|r| r.key()).collect();
    serde_json::json!({
        "objects": objects,
        "views": views,
        "pose_errors": pose_errors,
        "estimators": estimators,
        "trials": trials.len(),
        "rows": rows.len(),
    })
}

pub(crate) fn summary_lines(runs: &[GraspRunRow]) {
    for st in STRATEGIES {
        let rs: Vec<&GraspRunRow> = runs.iter().filter(|r| r.strategy == st.name()).collect();
        let n = rs.len();
        let ok = rs.iter().filter(|r| r.success).count();
        let first = rs.iter().filter(|r| r.first_attempt_success).count();
        let ran: Vec<f64> = rs
            .iter()
            .filter(|r| r.coverage_pct.is_some())
            .map(|r| r.iterations as f64)
            .collect();
        eprintln!(
            "grasp {:<10} success {ok}/{n}, first attempt {first}/{n}, mean iterations {:.2}",
            st.label(),
            ran.iter().sum::<f64>() / ran.len().max(1) as f64
        );
    }
}
