//! `summary.md`: the results of a run in words and tables, regenerated from
//! the CSVs alone (by `bench`, `plot` and `merge`): per object and view
//! condition the grasp success rates with 95 % Wilson intervals, mean
//! iterations with 95 % t intervals, first-attempt success and planning
//! times; a Table 6.1-style listing of 12 trials; the thesis's claims, each
//! judged by a paired test on this run's scenarios; how often the robot had
//! moved the object before its last plan; and the push suite's headline
//! numbers when `push_runs.csv` is present.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context as _, Result};

use crate::bench::grasp::{
    conditions, estimators_in, mean_coverage, objects_in, of_primary_estimator, pe_key,
    primary_estimator, views_in, GraspIterationRow, GraspRunRow, Order, GRASP_TOLERANCE_DEG,
    GRASP_TOLERANCE_M, ITERATIONS_CSV, RUNS_CSV,
};
use crate::bench::push::{PushRunRow, PushTaskRow, RUNS_CSV as PUSH_RUNS_CSV, TASKS_CSV};
use crate::bench::stats::{mean_ci95, median, wilson95};
use crate::bench::sweep::read_rows;
use crate::grasp::strategy::Strategy;

mod claims;
mod displacement;
mod estimators;
mod grasp;
mod pose_error;
mod push;
mod push_tasks;
#[cfg(test)]
mod tests;

use claims::*;
pub use displacement::KNOCKED_OVER_DEG;
use displacement::*;
use estimators::*;
use grasp::*;
use pose_error::*;
use push::*;
use push_tasks::*;

pub const SUMMARY_MD: &str = "summary.md";

/// Writes `dir/summary.md` from the CSVs in `dir`; nothing when there are none.
pub fn write(dir: &Path) -> Result<()> {
    match compose(dir)? {
        Some(text) => write_text(dir, &text),
        None => Ok(()),
    }
}

/// The summary of the CSVs in `dir`, not yet written (None without runs):
/// every CSV it reads has parsed once this returns.
pub fn compose(dir: &Path) -> Result<Option<String>> {
    let grasp_runs: Vec<GraspRunRow> = read_rows(&dir.join(RUNS_CSV))?;
    let grasp_iters: Vec<GraspIterationRow> = read_rows(&dir.join(ITERATIONS_CSV))?;
    let push_runs: Vec<PushRunRow> = read_rows(&dir.join(PUSH_RUNS_CSV))?;
    if grasp_runs.is_empty() && push_runs.is_empty() {
        return Ok(None);
    }
    let order = Order::of_dir(dir).unwrap_or_else(Order::none);
    let mut text = render(&grasp_runs, &grasp_iters, &push_runs, &order, &header(dir));
    // a named task set (not random draws) gets its per-task table
    let tasks: Vec<PushTaskRow> = read_rows(&dir.join(TASKS_CSV))?;
    if !push_runs.is_empty() && tasks.iter().any(|t| !t.task.starts_with("random_")) {
        push_task_section(&mut text, &push_runs, &tasks);
    }
    Ok(Some(text))
}

/// Writes `text` (from [`compose`]) as `dir`'s summary.
pub fn write_text(dir: &Path, text: &str) -> Result<()> {
    let p = dir.join(SUMMARY_MD);
    std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))?;
    Ok(())
}

/// Seed and commit of the runs, from the suites' meta files.
fn header(dir: &Path) -> String {
    let mut parts = Vec::new();
    for (suite, file) in crate::bench::meta::SUITE_META {
        let Ok(text) = std::fs::read_to_string(dir.join(file)) else {
            continue;
        };
        let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
            continue;
        };
        let m = &v["meta"];
        parts.push(format!(
            "{suite}: seed {}, commit {}, MuJoCo {}, {} thread(s) on {} core(s)",
            m["seed"], m["git_commit"], m["mujoco_version"], m["threads"], m["host_cores"]
        ));
    }
    parts.join("; ").replace('"', "")
}

/// How many runs MuJoCo's warnings ended (a diverged or unstable
/// simulation is a status, never a measurement): grasp runs `unstable`, push
/// trials `engine_error`. Both count as failures in every table below.
fn simulation_health(s: &mut String, runs: &[GraspRunRow], push: &[PushRunRow]) {
    let unstable = runs.iter().filter(|r| r.status == "unstable").count();
    let engine = push
        .iter()
        .filter(|r| r.status.starts_with("engine_error") || r.status.contains("MuJoCo"))
        .count();
    let mut parts = Vec::new();
    if !runs.is_empty() {
        parts.push(format!(
            "{unstable} of {} grasp run(s) ended `unstable`",
            runs.len()
        ));
    }
    if !push.is_empty() {
        parts.push(format!(
            "{engine} of {} push trial(s) ended in a MuJoCo error or warning",
            push.len()
        ));
    }
    let _ = writeln!(
        s,
        "Simulation warnings: {} (a MuJoCo warning ends a run with that status; such runs count as failures).\n",
        parts.join("; ")
    );
}

fn pct(k: usize, n: usize) -> String {
    if n == 0 {
        "–".into()
    } else {
        format!("{k}/{n} ({:.0} %)", 100.0 * k as f64 / n as f64)
    }
}

fn wilson_text(k: usize, n: usize) -> String {
    wilson95(k, n).map_or("–".into(), |(_, lo, hi)| {
        format!("[{:.0}, {:.0}] %", lo * 100.0, hi * 100.0)
    })
}

/// Mean [95 % t interval] of a non-negative quantity (the interval's lower
/// end clipped at 0: with two trials t = 12.7 reaches far below it).
fn mean_text(v: &[f64], digits: usize) -> String {
    match mean_ci95(v) {
        None => "–".into(),
        Some((m, _, _)) if v.len() == 1 => format!("{m:.digits$}"),
        Some((m, lo, hi)) => format!("{m:.digits$} [{:.digits$}, {hi:.digits$}]", lo.max(0.0)),
    }
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Rows of strategy `st`.
fn of<'a>(rows: &[&'a GraspRunRow], st: Strategy) -> Vec<&'a GraspRunRow> {
    rows.iter()
        .copied()
        .filter(|r| r.strategy == st.name())
        .collect()
}

/// Rows whose trial perceived the object (strategies ran).
fn ran<'a>(rows: &[&'a GraspRunRow]) -> Vec<&'a GraspRunRow> {
    rows.iter()
        .copied()
        .filter(|r| r.coverage_pct.is_some())
        .collect()
}

fn successes(rows: &[&GraspRunRow]) -> usize {
    rows.iter().filter(|r| r.success).count()
}

fn first_attempts(rows: &[&GraspRunRow]) -> usize {
    rows.iter().filter(|r| r.first_attempt_success).count()
}

fn iterations(rows: &[&GraspRunRow]) -> Vec<f64> {
    ran(rows).iter().map(|r| r.iterations as f64).collect()
}

fn trials(rows: &[&GraspRunRow]) -> usize {
    rows.iter()
        .map(|r| (r.object.as_str(), r.views, r.trial))
        .collect::<BTreeSet<_>>()
        .len()
}

/// The whole document.
pub fn render(
    runs: &[GraspRunRow],
    iters: &[GraspIterationRow],
    push: &[PushRunRow],
    order: &Order,
    header: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Benchmark summary\n");
    let _ = writeln!(
        s,
        "Regenerated from the CSVs in this directory (`spamplan plot DIR` redraws it). {header}\n"
    );
    simulation_health(&mut s, runs, push);
    // several estimators: the sections below describe the primary one
    let all_runs = runs;
    let primary = primary_estimator(runs, order);
    let runs = &of_primary_estimator(runs, |r| &r.estimator, primary.as_deref());
    let iters = &of_primary_estimator(iters, |r| &r.estimator, primary.as_deref());
    if estimators_in(all_runs, order).len() > 1 {
        estimator_section(&mut s, all_runs, order);
    }
    let conditions = conditions(&runs.iter().collect::<Vec<_>>(), order);
    if conditions.len() > 1 {
        pose_error_overview(&mut s, runs, &conditions);
    }
    for &pe in &conditions {
        let r: Vec<GraspRunRow> = runs
            .iter()
            .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
            .cloned()
            .collect();
        let it: Vec<GraspIterationRow> = iters
            .iter()
            .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
            .cloned()
            .collect();
        if conditions.len() > 1 {
            let _ = writeln!(s, "# Calibration condition: median pose error {pe} cm\n");
        }
        grasp_section(&mut s, &r, &it, order);
    }
    if !push.is_empty() {
        push_section(&mut s, push);
    }
    s
}
