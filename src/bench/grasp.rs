//! Grasp suite (thesis §7.4.2, Figs. 7.9–7.12): objects × view conditions
//! {1, 3, 5, 7} × T trials; in each trial one perceived scenario (object
//! dropped at a random stable pose, `views` random query views, the belief)
//! on which ELEMENTARY, MYCROFT and IR3ne all run from the same belief and
//! ground truth ([`run_trial`]), so the strategies are compared on identical
//! cases.
//!
//! Trials run in parallel, one per worker (`--threads`); each finished trial
//! is appended and flushed at once (iteration rows first, then its run rows,
//! which mark it as done), and at the end both CSVs are rewritten in the
//! canonical order (object, views as given, trial, strategy), so the files do
//! not depend on the thread count, on sharding or on interruptions.
//!
//! Outputs: `grasp_runs.csv`, `grasp_iterations.csv`, `grasp_meta.json`, the
//! charts `grasp_OBJECT.png` (one sheet per object, Figs. 7.9–7.12) and
//! `grasp_summary.png` (all objects pooled).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context as _, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::ompl_log::{OmplExperiment, OmplPlanner, OmplType};
use super::plot::{band_grid, BandSeries, Panel};
use super::stats::{mean_ci95, wilson95};
use super::sweep::{read_rows, read_shards, Appender, Shard};
use super::Context;
use crate::grasp::scenario::ObjectModel;
use crate::grasp::strategy::{Iteration, IterationEnd, Strategy, StrategyOutcome, StrategyParams};
use crate::grasp::trial::{run_trial, GraspTrial};
use crate::push::rng::derive_seed;

pub const RUNS_CSV: &str = "grasp_runs.csv";
pub const ITERATIONS_CSV: &str = "grasp_iterations.csv";
pub const META_JSON: &str = "grasp_meta.json";

/// The thesis's four objects (§7.4.2).
pub const DEFAULT_OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];
/// The thesis's view conditions: query clouds of 1, 3, 5 or 7 random views.
pub const DEFAULT_VIEWS: [usize; 4] = [1, 3, 5, 7];

/// Trials per object and view condition.
pub struct GraspSize;

impl GraspSize {
    /// `--quick`: one trial per condition (16 trials, about a minute on 2 cores).
    pub const QUICK: usize = 1;
    /// Default: two per condition (32 trials, a few minutes on 2 cores).
    pub const DEFAULT: usize = 2;
    /// `--full`: the thesis's 120 trials per object = 30 per view condition.
    pub const FULL: usize = 30;
}

/// One row of `grasp_runs.csv`: one strategy on one trial. Timing columns:
/// `plan_time_per_iteration_s`, `plan_time_s`, `total_time_s`; every other
/// column depends only on `--seed`. Errors: `linear` in metres, `quat` the
/// thesis's quaternion distance 1 − |⟨q, q′⟩| (Fig. 7.8), `deg` the rotation
/// angle; estimate errors are modulo the symmetry axis of a solid of revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspRunRow {
    pub object: String,
    pub views: usize,
    /// Share of the model surface the query covers (%); empty when perception failed.
    pub coverage_pct: Option<f64>,
    pub trial: usize,
    pub seed: u64,
    /// elementary | mycroft | ir3ne
    pub strategy: String,
    /// current (Ch. 7) | safe (Ch. 6)
    pub replan_from: String,
    /// Lifted and held with the grasp within tolerance of the true one.
    pub success: bool,
    /// Success with a single iteration (plan + execution).
    pub first_attempt_success: bool,
    pub iterations: usize,
    /// Iterations stopped by an unexpected contact.
    pub contacts: usize,
    /// Belief updates.
    pub updates: usize,
    pub initial_error_linear_m: Option<f64>,
    pub initial_error_quat: Option<f64>,
    pub initial_error_deg: Option<f64>,
    pub final_error_linear_m: Option<f64>,
    pub final_error_quat: Option<f64>,
    pub final_error_deg: Option<f64>,
    /// Wrist of the target grasp at the final estimate vs at the truth (§7.3.6).
    pub grasp_error_linear_m: Option<f64>,
    pub grasp_error_deg: Option<f64>,
    /// Ferrari–Canny ε of the reached grasp (empty: not reached).
    pub grasp_quality: Option<f64>,
    pub plan_time_per_iteration_s: f64,
    pub plan_time_s: f64,
    pub total_time_s: f64,
    /// success | lift_failed | iteration_limit | no_plan | unstable |
    /// perception_error: … | panic: …
    pub status: String,
}

/// One row of `grasp_iterations.csv`: one plan + execution (+ belief update).
/// Timing columns: `plan_time_s`, `time_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspIterationRow {
    pub object: String,
    pub views: usize,
    pub trial: usize,
    pub seed: u64,
    pub strategy: String,
    /// 1-based.
    pub iteration: usize,
    /// contact | grasp_reached | too_few_contacts | open_loop | no_plan | unstable
    pub end: String,
    /// Exact | Approximate | NoPath | InvalidGoal | InvalidStart
    pub plan_status: String,
    /// The detector stopped the approach (end = contact).
    pub contact: bool,
    /// Fingers that sensed contact, e.g. "thumb+index" ("none").
    pub fingers: String,
    /// What the sensed contact touched: object | environment | none.
    pub touched: String,
    /// MuJoCo's ground truth: a robot–object contact before the hand closed.
    pub truth_contact: bool,
    pub error_before_linear_m: f64,
    pub error_before_quat: f64,
    pub error_before_deg: f64,
    pub error_after_linear_m: f64,
    pub error_after_quat: f64,
    pub error_after_deg: f64,
    pub updated: bool,
    /// The update collapsed the belief and it was re-seeded.
    pub recovered: bool,
    /// Effective sample size before resampling.
    pub ess: f64,
    pub plan_samples: usize,
    pub path_length: f64,
    /// Σ(1 − J) over the planned part.
    pub information: f64,
    pub exec_steps: usize,
    pub plan_time_s: f64,
    pub time_s: f64,
}

/// Options of the grasp suite beyond the common ones.
#[derive(Debug, Clone)]
pub struct GraspOptions {
    /// Object names (mjcf/objects) or paths to NAME.xml.
    pub objects: Vec<String>,
    pub views: Vec<usize>,
    /// Trials per object and view condition.
    pub trials: usize,
    pub resume: bool,
    pub shard: Shard,
    pub ompl_log: Option<PathBuf>,
    pub params: StrategyParams,
}

impl GraspOptions {
    pub fn new(objects: Option<Vec<String>>, views: Option<Vec<usize>>, trials: usize) -> Self {
        GraspOptions {
            objects: objects.unwrap_or_else(|| DEFAULT_OBJECTS.map(String::from).to_vec()),
            views: views.unwrap_or_else(|| DEFAULT_VIEWS.to_vec()),
            trials,
            resume: false,
            shard: Shard::ALL,
            ompl_log: None,
            params: StrategyParams::default(),
        }
    }
}

/// The strategies every trial runs, in CSV order.
const STRATEGIES: [Strategy; 3] = Strategy::ALL;

/// One trial to run.
#[derive(Debug, Clone)]
struct Job {
    /// Position in the full sweep (object, views, trial): what `--shard` splits.
    index: usize,
    object: String,
    views: usize,
    trial: usize,
    seed: u64,
}

/// A trial's identity in the CSVs.
type Key = (String, usize, usize);

/// FNV-1a: a stable hash of an object name for seed derivation (seeds must
/// not change when objects are added, removed or reordered).
fn name_hash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Seed of trial `trial` of `object` with `views` views.
pub fn trial_seed(seed: u64, object: &str, views: usize, trial: usize) -> u64 {
    derive_seed(seed, &[30, name_hash(object), views as u64, trial as u64])
}

/// Seed of the object model (model cloud, surflet table) of `object`.
pub fn model_seed(seed: u64, object: &str) -> u64 {
    derive_seed(seed, &[31, name_hash(object)])
}

fn looks_like_path(s: &str) -> bool {
    s.ends_with(".xml") || s.contains('/') || s.contains(std::path::MAIN_SEPARATOR)
}

/// The name an object argument stands for: a bare name, or a path's file stem.
pub fn object_name(arg: &str) -> String {
    if looks_like_path(arg) {
        Path::new(arg)
            .file_stem()
            .map_or(arg.to_string(), |s| s.to_string_lossy().into_owned())
    } else {
        arg.to_string()
    }
}

/// Checks every object before anything runs or is written, so a typo is one
/// error line, not an error after minutes of other objects.
fn check_objects(objects: &[String], mjcf: &Path) -> Result<()> {
    let dir = mjcf.join("objects");
    let mut names = BTreeSet::new();
    for o in objects {
        if !names.insert(object_name(o)) {
            bail!("object '{}' is given twice in --objects", object_name(o));
        }
        if looks_like_path(o) {
            let p = Path::new(o);
            if !p.is_file() {
                bail!("object file {o} not found");
            }
            let grasp = p.with_extension("grasp.toml");
            if !grasp.is_file() {
                bail!("object {o} has no grasp file {} beside it", grasp.display());
            }
        } else if !dir.join(format!("{o}.xml")).is_file() {
            let mut known: Vec<String> = std::fs::read_dir(&dir)
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .filter_map(|e| {
                            let n = e.file_name().to_string_lossy().into_owned();
                            n.strip_suffix(".xml").map(String::from)
                        })
                        .filter(|n| dir.join(format!("{n}.grasp.toml")).is_file())
                        .collect()
                })
                .unwrap_or_default();
            known.sort();
            bail!(
                "unknown object '{o}' in --objects (known in {}: {})",
                dir.display(),
                known.join(", ")
            );
        }
    }
    Ok(())
}

/// Every job of the sweep, in canonical order.
fn all_jobs(seed: u64, opts: &GraspOptions) -> Vec<Job> {
    let mut jobs = Vec::new();
    for o in &opts.objects {
        let name = object_name(o);
        for &v in &opts.views {
            for t in 0..opts.trials {
                jobs.push(Job {
                    index: jobs.len(),
                    object: name.clone(),
                    views: v,
                    trial: t,
                    seed: trial_seed(seed, &name, v, t),
                });
            }
        }
    }
    jobs
}

/// (linear m, quaternion distance, degrees).
fn pe(e: &crate::perception::PoseError) -> (f64, f64, f64) {
    (e.linear, e.quaternion, e.angle_deg)
}

fn fingers_text(f: &[bool; 5]) -> String {
    let on: Vec<&str> = (0..5)
        .filter(|&i| f[i])
        .map(|i| crate::grasp::FINGERS[i])
        .collect();
    if on.is_empty() {
        "none".into()
    } else {
        on.join("+")
    }
}

fn iteration_row(job: &Job, st: Strategy, it: &Iteration) -> GraspIterationRow {
    let (b, a) = (pe(&it.error_before), pe(&it.error_after));
    GraspIterationRow {
        object: job.object.clone(),
        views: job.views,
        trial: job.trial,
        seed: job.seed,
        strategy: st.name().into(),
        iteration: it.index,
        end: it.end.name().into(),
        plan_status: format!("{:?}", it.plan_status),
        contact: it.end == IterationEnd::Contact,
        fingers: fingers_text(&it.fingers),
        touched: it
            .touched
            .map_or("none".into(), |t| format!("{t:?}").to_lowercase()),
        truth_contact: it.truth_contact,
        error_before_linear_m: b.0,
        error_before_quat: b.1,
        error_before_deg: b.2,
        error_after_linear_m: a.0,
        error_after_quat: a.1,
        error_after_deg: a.2,
        updated: it.updated,
        recovered: it.recovered,
        ess: it.ess,
        plan_samples: it.plan_samples,
        path_length: it.path_length,
        information: it.information,
        exec_steps: it.exec_steps,
        plan_time_s: it.plan_time,
        time_s: it.time,
    }
}

fn run_row(job: &Job, coverage: f64, o: &StrategyOutcome) -> GraspRunRow {
    let (i, f) = (pe(&o.initial_error), pe(&o.final_error));
    GraspRunRow {
        object: job.object.clone(),
        views: job.views,
        coverage_pct: Some(coverage * 100.0),
        trial: job.trial,
        seed: job.seed,
        strategy: o.strategy.name().into(),
        replan_from: o.replan_from.name().into(),
        success: o.success,
        first_attempt_success: o.first_attempt,
        iterations: o.n_iterations(),
        contacts: o
            .iterations
            .iter()
            .filter(|it| it.end == IterationEnd::Contact)
            .count(),
        updates: o.iterations.iter().filter(|it| it.updated).count(),
        initial_error_linear_m: Some(i.0),
        initial_error_quat: Some(i.1),
        initial_error_deg: Some(i.2),
        final_error_linear_m: Some(f.0),
        final_error_quat: Some(f.1),
        final_error_deg: Some(f.2),
        grasp_error_linear_m: Some(o.grasp_error_linear),
        grasp_error_deg: Some(o.grasp_error_deg),
        grasp_quality: o.quality,
        plan_time_per_iteration_s: o.plan_time_per_iteration(),
        plan_time_s: o.plan_time,
        total_time_s: o.total_time,
        status: o.status.name().into(),
    }
}

/// Rows of a trial that could not run (perception failed, or a panic): one
/// per strategy, counted as failures.
fn failed_rows(job: &Job, params: &StrategyParams, status: &str) -> Vec<GraspRunRow> {
    STRATEGIES
        .iter()
        .map(|st| GraspRunRow {
            object: job.object.clone(),
            views: job.views,
            coverage_pct: None,
            trial: job.trial,
            seed: job.seed,
            strategy: st.name().into(),
            replan_from: params.replan_from.name().into(),
            success: false,
            first_attempt_success: false,
            iterations: 0,
            contacts: 0,
            updates: 0,
            initial_error_linear_m: None,
            initial_error_quat: None,
            initial_error_deg: None,
            final_error_linear_m: None,
            final_error_quat: None,
            final_error_deg: None,
            grasp_error_linear_m: None,
            grasp_error_deg: None,
            grasp_quality: None,
            plan_time_per_iteration_s: 0.0,
            plan_time_s: 0.0,
            total_time_s: 0.0,
            status: status.to_string(),
        })
        .collect()
}

/// One line, no commas (a status cell).
fn one_line(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace(',', ";")
}

/// Runs one trial; every failure becomes rows with a status.
fn run_job(
    model: &ObjectModel,
    job: &Job,
    params: &StrategyParams,
) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>) {
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_trial(
            model,
            Some(job.views),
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

fn rows_of(job: &Job, trial: &GraspTrial) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>) {
    let mut runs = Vec::new();
    let mut iters = Vec::new();
    for o in &trial.outcomes {
        runs.push(run_row(job, trial.coverage, o));
        iters.extend(
            o.iterations
                .iter()
                .map(|it| iteration_row(job, o.strategy, it)),
        );
    }
    (runs, iters)
}

fn strategy_rank(name: &str) -> usize {
    STRATEGIES
        .iter()
        .position(|s| s.name() == name)
        .unwrap_or(usize::MAX)
}

fn rank<T: PartialEq>(list: &[T], x: &T) -> usize {
    list.iter().position(|y| y == x).unwrap_or(usize::MAX)
}

/// The canonical order of the CSVs: objects and views as listed (others
/// after, by name/number), then trial, strategy, iteration.
pub struct Order {
    pub objects: Vec<String>,
    pub views: Vec<usize>,
}

impl Order {
    fn key(
        &self,
        object: &str,
        views: usize,
        trial: usize,
    ) -> (usize, String, usize, usize, usize) {
        (
            rank(&self.objects, &object.to_string()),
            object.to_string(),
            rank(&self.views, &views),
            views,
            trial,
        )
    }

    pub fn sort(&self, runs: &mut [GraspRunRow], iters: &mut [GraspIterationRow]) {
        runs.sort_by_cached_key(|r| {
            (
                self.key(&r.object, r.views, r.trial),
                strategy_rank(&r.strategy),
            )
        });
        iters.sort_by_cached_key(|r| {
            (
                self.key(&r.object, r.views, r.trial),
                strategy_rank(&r.strategy),
                r.iteration,
            )
        });
    }

    /// The order recorded in a results directory's `grasp_meta.json`, if any.
    pub fn of_dir(dir: &Path) -> Option<Order> {
        let text = std::fs::read_to_string(dir.join(META_JSON)).ok()?;
        let v: serde_json::Value = serde_json::from_str(&text).ok()?;
        Some(Order {
            objects: serde_json::from_value(v.get("objects")?.clone()).ok()?,
            views: serde_json::from_value(v.get("views")?.clone()).ok()?,
        })
    }
}

/// Keeps only trials with a run row for every strategy (a run killed while
/// writing a trial leaves it incomplete), and their iteration rows.
fn complete_trials(
    runs: Vec<GraspRunRow>,
    iters: Vec<GraspIterationRow>,
) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>, BTreeSet<Key>) {
    let mut seen: BTreeMap<Key, BTreeSet<String>> = BTreeMap::new();
    let mut unique = Vec::new();
    for r in runs {
        let k = (r.object.clone(), r.views, r.trial);
        if seen.entry(k).or_default().insert(r.strategy.clone()) {
            unique.push(r);
        }
    }
    let done: BTreeSet<Key> = seen
        .into_iter()
        .filter(|(_, s)| s.len() == STRATEGIES.len())
        .map(|(k, _)| k)
        .collect();
    let runs: Vec<_> = unique
        .into_iter()
        .filter(|r| done.contains(&(r.object.clone(), r.views, r.trial)))
        .collect();
    let mut seen_it = BTreeSet::new();
    let iters: Vec<_> = iters
        .into_iter()
        .filter(|r| done.contains(&(r.object.clone(), r.views, r.trial)))
        .filter(|r| {
            seen_it.insert((
                r.object.clone(),
                r.views,
                r.trial,
                r.strategy.clone(),
                r.iteration,
            ))
        })
        .collect();
    (runs, iters, done)
}

/// Where finished trials go.
struct Sink {
    runs: Appender,
    iters: Appender,
    finished: usize,
    error: Option<anyhow::Error>,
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

fn progress_line(runs: &[GraspRunRow]) -> String {
    let Some(r0) = runs.first() else {
        return String::new();
    };
    let head = format!("{} {} view(s) trial {}", r0.object, r0.views, r0.trial);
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
                        if r.success { "ok" } else { r.status.as_str() },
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
    };
    // --resume: complete trials are done; rows of a trial cut by the
    // interruption are dropped so nothing is duplicated.
    let done = if opts.resume {
        let (runs, iters, done) = complete_trials(read_rows(&runs_path)?, read_rows(&iters_path)?);
        super::physics::write_csv(&iters_path, &iters)?;
        super::physics::write_csv(&runs_path, &runs)?;
        done
    } else {
        BTreeSet::new()
    };
    let jobs = all_jobs(ctx.seed, opts);
    let total_jobs = jobs.len();
    let pending: Vec<Job> = jobs
        .into_iter()
        .filter(|j| opts.shard.takes(j.index))
        .filter(|j| !done.contains(&(j.object.clone(), j.views, j.trial)))
        .collect();

    // One model per object with work to do, built in parallel, before any
    // file is truncated (a bad object file fails here).
    let pool = Context::pool(ctx.threads)?;
    let needed: Vec<(String, String)> = opts
        .objects
        .iter()
        .map(|o| (object_name(o), o.clone()))
        .filter(|(n, _)| pending.iter().any(|j| &j.object == n))
        .collect();
    let t_models = Instant::now();
    let models: BTreeMap<String, ObjectModel> = pool.install(|| {
        needed
            .par_iter()
            .map(|(name, arg)| {
                ObjectModel::new(arg, &ctx.mjcf, model_seed(ctx.seed, name))
                    .with_context(|| format!("object {arg}"))
                    .map(|m| (name.clone(), m))
            })
            .collect::<Result<BTreeMap<_, _>>>()
    })?;
    if !models.is_empty() {
        eprintln!(
            "grasp built {} object model(s) in {:.1} s",
            models.len(),
            t_models.elapsed().as_secs_f64()
        );
    }
    drop(pool);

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
    write_meta(ctx, opts, total_jobs)?;
    eprintln!(
        "grasp {} trial(s) to run ({} object(s) × {} view condition(s) × {} trial(s){}{}) on {} thread(s)",
        pending.len(),
        opts.objects.len(),
        opts.views.len(),
        opts.trials,
        if opts.shard.count > 1 {
            format!(", shard {}/{}", opts.shard.index, opts.shard.count)
        } else {
            String::new()
        },
        if done.is_empty() {
            String::new()
        } else {
            format!(", {} already done", done.len())
        },
        ctx.threads
    );

    // Workers pull jobs in canonical order; each has its own one-thread rayon
    // pool so nested parallel code inside a trial stays on its worker and
    // `--threads` bounds the CPU use.
    let clock = Instant::now();
    let next = AtomicUsize::new(0);
    let sink = Mutex::new(Sink {
        runs: runs_w,
        iters: iters_w,
        finished: 0,
        error: None,
    });
    let workers = ctx.threads.min(pending.len());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                let local = match Context::pool(1) {
                    Ok(p) => p,
                    Err(e) => {
                        sink.lock().unwrap().error.get_or_insert(e);
                        return;
                    }
                };
                loop {
                    if sink.lock().unwrap().error.is_some() {
                        return;
                    }
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(job) = pending.get(i) else { return };
                    let t0 = Instant::now();
                    let (runs, iters) =
                        local.install(|| run_job(&models[&job.object], job, &opts.params));
                    let mut s = sink.lock().unwrap();
                    if let Err(e) = s.write(&runs, &iters) {
                        s.error.get_or_insert(e);
                        return;
                    }
                    s.finished += 1;
                    let n = s.finished;
                    // Throughput so far; meaningless until every worker finished one.
                    let eta = if n < workers {
                        "–".to_string()
                    } else {
                        let per = clock.elapsed().as_secs_f64() / n as f64;
                        fmt_duration(per * (pending.len() - n) as f64)
                    };
                    eprintln!(
                        "grasp {n}/{} trials, ETA {eta}  {}; {:.1} s",
                        pending.len(),
                        progress_line(&runs),
                        t0.elapsed().as_secs_f64()
                    );
                }
            });
        }
    });
    let Sink {
        runs, iters, error, ..
    } = sink.into_inner().unwrap();
    drop((runs, iters));
    if let Some(e) = error {
        return Err(e);
    }

    // Canonical order on disk.
    let (mut runs, mut iters, _) = complete_trials(read_rows(&runs_path)?, read_rows(&iters_path)?);
    order.sort(&mut runs, &mut iters);
    super::physics::write_csv(&iters_path, &iters)?;
    super::physics::write_csv(&runs_path, &runs)?;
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

fn write_meta(ctx: &Context, opts: &GraspOptions, total_jobs: usize) -> Result<()> {
    let meta = serde_json::json!({
        "suite": "grasp",
        "meta": ctx.meta,
        "objects": opts.objects.iter().map(|o| object_name(o)).collect::<Vec<_>>(),
        "object_args": opts.objects,
        "views": opts.views,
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
    std::fs::write(
        ctx.out.join(META_JSON),
        serde_json::to_string_pretty(&meta)?,
    )
    .with_context(|| format!("cannot write {}", ctx.out.join(META_JSON).display()))?;
    Ok(())
}

fn summary_lines(runs: &[GraspRunRow]) {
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

/// The runs as one OMPL benchmark experiment with one planner section per
/// strategy; each run is one trial (object and view condition are per-run
/// properties: `object` indexes the list in the setup text).
pub fn ompl_experiment(
    runs: &[GraspRunRow],
    ctx: &Context,
    opts: &GraspOptions,
    total: f64,
) -> OmplExperiment {
    use OmplType::*;
    let objects: Vec<String> = {
        let mut v: Vec<String> = opts.objects.iter().map(|o| object_name(o)).collect();
        for r in runs {
            if !v.contains(&r.object) {
                v.push(r.object.clone());
            }
        }
        v
    };
    type Column = (&'static str, OmplType, fn(&GraspRunRow) -> Option<f64>);
    let props: Vec<Column> = vec![
        ("time", Real, |r| Some(r.plan_time_s)),
        ("solved", Boolean, |r| Some(r.success as u8 as f64)),
        ("first attempt success", Boolean, |r| {
            Some(r.first_attempt_success as u8 as f64)
        }),
        ("iterations", Integer, |r| Some(r.iterations as f64)),
        ("contacts", Integer, |r| Some(r.contacts as f64)),
        ("belief updates", Integer, |r| Some(r.updates as f64)),
        ("views", Integer, |r| Some(r.views as f64)),
        ("trial", Integer, |r| Some(r.trial as f64)),
        ("coverage", Real, |r| r.coverage_pct),
        ("initial linear error", Real, |r| r.initial_error_linear_m),
        ("final linear error", Real, |r| r.final_error_linear_m),
        ("initial rotational error", Real, |r| r.initial_error_quat),
        ("final rotational error", Real, |r| r.final_error_quat),
        ("grasp linear error", Real, |r| r.grasp_error_linear_m),
        ("grasp angular error", Real, |r| r.grasp_error_deg),
        ("grasp quality", Real, |r| r.grasp_quality),
        ("total time", Real, |r| Some(r.total_time_s)),
    ];
    let mut planners = Vec::new();
    for st in STRATEGIES {
        let rs: Vec<&GraspRunRow> = runs.iter().filter(|r| r.strategy == st.name()).collect();
        let mut run_values: Vec<Vec<Option<f64>>> = Vec::new();
        for r in &rs {
            let mut v = vec![Some(rank(&objects, &r.object) as f64)];
            v.extend(props.iter().map(|(_, _, f)| f(r)));
            run_values.push(v);
        }
        let mut properties = vec![("object".to_string(), Integer)];
        properties.extend(props.iter().map(|(n, t, _)| (n.to_string(), *t)));
        planners.push(OmplPlanner {
            name: format!("grasp_{}", st.label()),
            common: vec![
                (
                    "cost".into(),
                    match st {
                        Strategy::Ir3ne => "information_gain".into(),
                        _ => "plain".into(),
                    },
                ),
                ("replans".into(), st.replans().to_string()),
                ("replan_from".into(), opts.params.replan_from.name().into()),
                (
                    "max_iterations".into(),
                    opts.params.max_iterations.to_string(),
                ),
            ],
            properties,
            runs: run_values,
        });
    }
    OmplExperiment {
        name: "spamplan_grasp".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        properties: vec![
            (
                "trials_per_condition".into(),
                Integer,
                opts.trials as f64,
            ),
            ("objects".into(), Integer, objects.len() as f64),
            ("view_conditions".into(), Integer, opts.views.len() as f64),
            (
                "max_iterations".into(),
                Integer,
                opts.params.max_iterations as f64,
            ),
        ],
        host: std::env::var("HOSTNAME").unwrap_or_else(|_| "localhost".into()),
        date: format!(
            "unix {}",
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        ),
        setup: format!(
            "objects (per-run property object = index) {}\nviews {}\nmujoco {}\ncommit {}\nstrategy params {:?}",
            objects
                .iter()
                .enumerate()
                .map(|(i, o)| format!("{i}={o}"))
                .collect::<Vec<_>>()
                .join(" "),
            opts.views
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(" "),
            ctx.meta.mujoco_version,
            ctx.meta.git_commit,
            opts.params
        ),
        seed: ctx.seed,
        time_limit: 0.0,
        memory_limit: 0.0,
        total_time: total,
        planners,
    }
}

/// `spamplan merge` for the grasp suite: shard outputs → one results set in
/// the order a single run writes.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<bool> {
    let Some((runs, iters)) =
        read_shards::<GraspRunRow, GraspIterationRow>(dirs, RUNS_CSV, ITERATIONS_CSV)?
    else {
        return Ok(false);
    };
    let (mut runs, mut iters, _) = complete_trials(runs, iters);
    let meta_dir = dirs.iter().find(|d| d.join(META_JSON).exists());
    let order = meta_dir.and_then(|d| Order::of_dir(d)).unwrap_or(Order {
        objects: Vec::new(),
        views: Vec::new(),
    });
    order.sort(&mut runs, &mut iters);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    super::physics::write_csv(&out.join(RUNS_CSV), &runs)?;
    super::physics::write_csv(&out.join(ITERATIONS_CSV), &iters)?;
    if let Some(d) = meta_dir {
        let text = std::fs::read_to_string(d.join(META_JSON))?;
        let mut v: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", d.join(META_JSON).display()))?;
        v["shard"] = serde_json::json!("0/1");
        v["merged_from"] = serde_json::json!(dirs
            .iter()
            .map(|d| d.display().to_string())
            .collect::<Vec<_>>());
        std::fs::write(out.join(META_JSON), serde_json::to_string_pretty(&v)?)?;
    }
    charts(out, &runs, &order)?;
    Ok(true)
}

/// `spamplan plot` for the grasp suite: redraw the charts from the CSV alone.
pub fn replot(dir: &Path) -> Result<bool> {
    if !dir.join(RUNS_CSV).exists() {
        return Ok(false);
    }
    let runs: Vec<GraspRunRow> = read_rows(&dir.join(RUNS_CSV))?;
    let order = Order::of_dir(dir).unwrap_or(Order {
        objects: Vec::new(),
        views: Vec::new(),
    });
    charts(dir, &runs, &order)?;
    Ok(true)
}

/// Objects in `runs`, in `order`.
pub fn objects_in(runs: &[GraspRunRow], order: &Order) -> Vec<String> {
    let mut v: Vec<String> = runs.iter().map(|r| r.object.clone()).collect();
    v.sort_by_cached_key(|o| (rank(&order.objects, o), o.clone()));
    v.dedup();
    v
}

/// View conditions in `runs`, in `order`.
pub fn views_in(runs: &[&GraspRunRow], order: &Order) -> Vec<usize> {
    let mut v: Vec<usize> = runs.iter().map(|r| r.views).collect();
    v.sort_by_key(|x| (rank(&order.views, x), *x));
    v.dedup();
    v
}

/// Mean coverage (%) of the trials of one view condition (each trial once;
/// trials whose perception failed have none).
pub fn mean_coverage(rows: &[&GraspRunRow]) -> Option<f64> {
    let mut seen = BTreeSet::new();
    let c: Vec<f64> = rows
        .iter()
        .filter(|r| seen.insert((r.object.clone(), r.views, r.trial)))
        .filter_map(|r| r.coverage_pct)
        .collect();
    (!c.is_empty()).then(|| c.iter().sum::<f64>() / c.len() as f64)
}

const INITIAL_COLOR: usize = 3;

fn strategy_color(st: Strategy) -> usize {
    rank(&STRATEGIES, &st)
}

/// The four panels of Figs. 7.9–7.12 for `rows` (one object, or all pooled):
/// x = mean model coverage of each view condition; means with 95 % t
/// intervals, success rates with 95 % Wilson intervals.
fn figure_panels(rows: &[&GraspRunRow], order: &Order) -> Vec<Panel> {
    let conditions: Vec<(f64, Vec<&GraspRunRow>)> = views_in(rows, order)
        .into_iter()
        .filter_map(|v| {
            let rs: Vec<&GraspRunRow> = rows.iter().copied().filter(|r| r.views == v).collect();
            mean_coverage(&rs).map(|x| (x, rs))
        })
        .collect();
    let mut conditions = conditions;
    conditions.sort_by(|a, b| a.0.total_cmp(&b.0));
    let of = |st: Strategy, rs: &[&GraspRunRow]| -> Vec<GraspRunRow> {
        rs.iter()
            .filter(|r| r.strategy == st.name())
            .map(|r| (*r).clone())
            .collect()
    };
    // Means over the trials that ran (perception succeeded), clipped at 0:
    // every plotted quantity is non-negative.
    let mean_series =
        |label: String, color: usize, f: &dyn Fn(&[&GraspRunRow]) -> Vec<f64>| BandSeries {
            label,
            color: Some(color),
            points: conditions
                .iter()
                .filter_map(|(x, rs)| mean_ci95(&f(rs)).map(|(m, lo, hi)| (*x, m, lo.max(0.0), hi)))
                .collect(),
        };
    let per_strategy = |st: Strategy, g: fn(&GraspRunRow) -> Option<f64>| {
        move |rs: &[&GraspRunRow]| -> Vec<f64> {
            of(st, rs)
                .iter()
                .filter(|r| r.coverage_pct.is_some())
                .filter_map(g)
                .collect()
        }
    };
    // The initial estimate is shared by the strategies of a trial: count it once.
    let initial = |g: fn(&GraspRunRow) -> Option<f64>| {
        move |rs: &[&GraspRunRow]| -> Vec<f64> {
            let mut seen = BTreeSet::new();
            rs.iter()
                .filter(|r| seen.insert((r.object.clone(), r.views, r.trial)))
                .filter_map(|r| g(r))
                .collect()
        }
    };
    let replanning = [Strategy::Mycroft, Strategy::Ir3ne];
    let x_label = "model coverage (%)".to_string();
    let iterations = Panel {
        title: "(a) mean iterations".into(),
        x_label: x_label.clone(),
        y_label: "iterations".into(),
        series: replanning
            .iter()
            .map(|&st| {
                mean_series(
                    st.label().into(),
                    strategy_color(st),
                    &per_strategy(st, |r| Some(r.iterations as f64)),
                )
            })
            .collect(),
        y_range: None,
    };
    let success = Panel {
        title: "(b) success rate".into(),
        x_label: x_label.clone(),
        y_label: "success (%)".into(),
        series: STRATEGIES
            .iter()
            .map(|&st| BandSeries {
                label: st.label().into(),
                color: Some(strategy_color(st)),
                points: conditions
                    .iter()
                    .filter_map(|(x, rs)| {
                        let r = of(st, rs);
                        let k = r.iter().filter(|r| r.success).count();
                        wilson95(k, r.len())
                            .map(|(p, lo, hi)| (*x, p * 100.0, lo * 100.0, hi * 100.0))
                    })
                    .collect(),
            })
            .collect(),
        y_range: Some((-2.0, 102.0)),
    };
    let error_panel = |title: &str,
                       y_label: &str,
                       init: fn(&GraspRunRow) -> Option<f64>,
                       fin: fn(&GraspRunRow) -> Option<f64>| {
        let mut series = vec![mean_series(
            "initial estimate".into(),
            INITIAL_COLOR,
            &initial(init),
        )];
        for &st in &replanning {
            series.push(mean_series(
                format!("{} final", st.label()),
                strategy_color(st),
                &per_strategy(st, fin),
            ));
        }
        Panel {
            title: title.into(),
            x_label: x_label.clone(),
            y_label: y_label.into(),
            series,
            y_range: None,
        }
    };
    vec![
        iterations,
        success,
        error_panel(
            "(c) linear error: initial vs final",
            "mm",
            |r| r.initial_error_linear_m.map(|e| e * 1e3),
            |r| r.final_error_linear_m.map(|e| e * 1e3),
        ),
        error_panel(
            "(d) rotational error: initial vs final",
            "quaternion distance 1 − |⟨q, q′⟩|",
            |r| r.initial_error_quat,
            |r| r.final_error_quat,
        ),
    ]
}

/// Chart file of one object.
pub fn chart_name(object: &str) -> String {
    format!("grasp_{object}.png")
}

/// One sheet per object (Figs. 7.9–7.12) and one with all objects pooled.
pub fn charts(out: &Path, runs: &[GraspRunRow], order: &Order) -> Result<()> {
    if runs.is_empty() {
        return Ok(());
    }
    let trials_of = |rs: &[&GraspRunRow]| {
        rs.iter()
            .map(|r| (r.object.clone(), r.views, r.trial))
            .collect::<BTreeSet<_>>()
            .len()
    };
    for object in objects_in(runs, order) {
        let rows: Vec<&GraspRunRow> = runs.iter().filter(|r| r.object == object).collect();
        band_grid(
            &out.join(chart_name(&object)),
            &format!(
                "{object}: ELEMENTARY, MYCROFT, IR3ne vs model coverage ({} trials; means/rates with 95 % CI) — thesis Figs. 7.9–7.12",
                trials_of(&rows)
            ),
            &figure_panels(&rows, order),
            2,
        )?;
    }
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    band_grid(
        &out.join("grasp_summary.png"),
        &format!(
            "All objects pooled ({}; {} trials): means/rates with 95 % CI vs model coverage",
            objects_in(runs, order).join(", "),
            trials_of(&all)
        ),
        &figure_panels(&all, order),
        2,
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_depend_on_the_trial_not_on_the_list() {
        let a = trial_seed(1, "jug", 3, 0);
        assert_eq!(a, trial_seed(1, "jug", 3, 0));
        assert_ne!(a, trial_seed(1, "jug", 3, 1));
        assert_ne!(a, trial_seed(1, "jug", 5, 0));
        assert_ne!(a, trial_seed(1, "stapler", 3, 0));
        assert_ne!(a, trial_seed(2, "jug", 3, 0));
        assert_eq!(object_name("some/dir/mug.xml"), "mug");
        assert_eq!(object_name("jug"), "jug");
    }

    #[test]
    fn durations_read_like_a_clock() {
        assert_eq!(fmt_duration(35.2), "35s");
        assert_eq!(fmt_duration(100.0), "1m40s");
        assert_eq!(fmt_duration(7500.0), "2h05m");
    }
}
