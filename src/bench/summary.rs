//! `summary.md`: the results of a run in words and tables, regenerated from
//! the CSVs alone (by `bench`, `plot` and `merge`): per object and view
//! condition the grasp success rates with 95 % Wilson intervals, mean
//! iterations with 95 % t intervals, first-attempt success and planning
//! times; a Table 6.1-style listing of 12 trials; the thesis's claims, each
//! marked "holds" or "does not hold" on this run's numbers; and the push
//! suite's headline numbers when `push_runs.csv` is present.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context as _, Result};

use super::grasp::{
    mean_coverage, objects_in, views_in, GraspIterationRow, GraspRunRow, Order, ITERATIONS_CSV,
    RUNS_CSV,
};
use super::push::{PushRunRow, RUNS_CSV as PUSH_RUNS_CSV};
use super::stats::{mean_ci95, wilson95};
use super::sweep::read_rows;
use crate::grasp::strategy::Strategy;

pub const SUMMARY_MD: &str = "summary.md";

/// Claim 3's reading of "≈ 2×" (Zito et al. 2019): a ratio of at least 1.5.
pub const FIRST_ATTEMPT_RATIO_THRESHOLD: f64 = 1.5;

/// Writes `dir/summary.md` from the CSVs in `dir`; nothing when there are none.
pub fn write(dir: &Path) -> Result<()> {
    let grasp_runs: Vec<GraspRunRow> = read_rows(&dir.join(RUNS_CSV))?;
    let grasp_iters: Vec<GraspIterationRow> = read_rows(&dir.join(ITERATIONS_CSV))?;
    let push_runs: Vec<PushRunRow> = read_rows(&dir.join(PUSH_RUNS_CSV))?;
    if grasp_runs.is_empty() && push_runs.is_empty() {
        return Ok(());
    }
    let order = Order::of_dir(dir).unwrap_or(Order {
        objects: Vec::new(),
        views: Vec::new(),
    });
    let text = render(&grasp_runs, &grasp_iters, &push_runs, &order, &header(dir));
    let p = dir.join(SUMMARY_MD);
    std::fs::write(&p, text).with_context(|| format!("cannot write {}", p.display()))?;
    Ok(())
}

/// Seed and commit of the runs, from the suites' meta files.
fn header(dir: &Path) -> String {
    let mut parts = Vec::new();
    for (suite, file) in super::meta::SUITE_META {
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

fn verdict(holds: bool) -> &'static str {
    if holds {
        "**holds**"
    } else {
        "**does not hold**"
    }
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
    if !runs.is_empty() {
        grasp_section(&mut s, runs, iters, order);
    }
    if !push.is_empty() {
        push_section(&mut s, push);
    }
    s
}

fn grasp_section(s: &mut String, runs: &[GraspRunRow], iters: &[GraspIterationRow], order: &Order) {
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let objects = objects_in(runs, order);
    let failed = trials(
        &all.iter()
            .copied()
            .filter(|r| r.coverage_pct.is_none())
            .collect::<Vec<_>>(),
    );
    let _ = writeln!(s, "## Grasping under pose uncertainty (thesis §7.4.2)\n");
    let n_views = views_in(&all, order).len();
    let n_trials = trials(&all);
    let per = n_trials as f64 / (objects.len() * n_views).max(1) as f64;
    let _ = writeln!(
        s,
        "{n_trials} trials: {} object(s) × {n_views} view condition(s) × {} trial(s); in each trial ELEMENTARY, MYCROFT and IR3ne run on the same perceived scenario. \
         Success = the object is lifted and held. Rates carry 95 % Wilson intervals, means 95 % Student-t intervals. \
         {failed} trial(s) had no usable perception (status `perception_error`); they count as failures of every strategy and are left out of means.\n",
        objects.len(),
        if per.fract() == 0.0 { format!("{per:.0}") } else { format!("{per:.1} (mean)") },
    );

    claims(s, runs, iters, order);

    for object in &objects {
        let rows: Vec<&GraspRunRow> = all
            .iter()
            .copied()
            .filter(|r| &r.object == object)
            .collect();
        let _ = writeln!(s, "### {object}\n");
        let _ = writeln!(
            s,
            "| views | coverage % | strategy | trials | success | 95 % CI | first attempt | mean iterations [95 % CI] | plan time / iteration (s) | plan time (s) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
        let mut conditions: Vec<(String, String, Vec<&GraspRunRow>)> = views_in(&rows, order)
            .into_iter()
            .map(|v| {
                let rs: Vec<&GraspRunRow> = rows.iter().copied().filter(|r| r.views == v).collect();
                let cov = mean_coverage(&rs).map_or("–".into(), |c| format!("{c:.0}"));
                (v.to_string(), cov, rs)
            })
            .collect();
        conditions.push((
            "all".into(),
            mean_coverage(&rows).map_or("–".into(), |c| format!("{c:.0}")),
            rows.clone(),
        ));
        for (views, cov, rs) in &conditions {
            for st in Strategy::ALL {
                let r = of(rs, st);
                let n = r.len();
                let k = successes(&r);
                let plan_it: Vec<f64> = ran(&r)
                    .iter()
                    .map(|r| r.plan_time_per_iteration_s)
                    .collect();
                let plan: Vec<f64> = ran(&r).iter().map(|r| r.plan_time_s).collect();
                let _ = writeln!(
                    s,
                    "| {views} | {cov} | {} | {n} | {} | {} | {} | {} | {} | {} |",
                    st.label(),
                    pct(k, n),
                    wilson_text(k, n),
                    pct(first_attempts(&r), n),
                    mean_text(&iterations(&r), 2),
                    mean(&plan_it).map_or("–".into(), |m| format!("{m:.2}")),
                    mean(&plan).map_or("–".into(), |m| format!("{m:.2}")),
                );
            }
        }
        let _ = writeln!(s, "\nChart: `{}`.\n", super::grasp::chart_name(object));
    }
    let _ = writeln!(s, "Pooled over all objects: `grasp_summary.png`.\n");
    table_6_1(s, runs, order);
}

/// The thesis's claims on this run's numbers.
fn claims(s: &mut String, runs: &[GraspRunRow], iters: &[GraspIterationRow], order: &Order) {
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let objects = objects_in(runs, order);
    let by_object =
        |o: &str| -> Vec<&GraspRunRow> { all.iter().copied().filter(|r| r.object == o).collect() };
    let _ = writeln!(s, "### The thesis's claims on this run\n");
    let _ = writeln!(
        s,
        "Verdicts compare point estimates; the 95 % intervals in the tables below say how far they can be trusted with this many trials.\n"
    );

    // (1) success(IR3ne) ≥ success(MYCROFT) > success(ELEMENTARY), per object.
    let mut lines = Vec::new();
    let mut holds1 = 0;
    for o in &objects {
        let rows = by_object(o);
        let rate = |st| {
            let r = of(&rows, st);
            (successes(&r), r.len())
        };
        let (e, m, i) = (
            rate(Strategy::Elementary),
            rate(Strategy::Mycroft),
            rate(Strategy::Ir3ne),
        );
        let f = |(k, n): (usize, usize)| k as f64 / n.max(1) as f64;
        let h = f(i) >= f(m) && f(m) > f(e);
        holds1 += h as usize;
        lines.push(format!(
            "  - {o}: IR3ne {}, MYCROFT {}, ELEMENTARY {} — {}",
            pct(i.0, i.1),
            pct(m.0, m.1),
            pct(e.0, e.1),
            verdict(h)
        ));
    }
    let _ = writeln!(
        s,
        "1. **success(IR3ne) ≥ success(MYCROFT) > success(ELEMENTARY) for every object** — {} (for {holds1} of {} objects)",
        verdict(holds1 == objects.len() && !objects.is_empty()),
        objects.len()
    );
    for l in lines {
        let _ = writeln!(s, "{l}");
    }

    // (2) mean iterations(IR3ne) ≤ mean iterations(MYCROFT), per object.
    let mut lines = Vec::new();
    let mut holds2 = 0;
    let mut tested2 = 0;
    for o in &objects {
        let rows = by_object(o);
        let (m, i) = (
            mean(&iterations(&of(&rows, Strategy::Mycroft))),
            mean(&iterations(&of(&rows, Strategy::Ir3ne))),
        );
        match (m, i) {
            (Some(m), Some(i)) => {
                tested2 += 1;
                holds2 += (i <= m) as usize;
                lines.push(format!(
                    "  - {o}: IR3ne {i:.2}, MYCROFT {m:.2} — {}",
                    verdict(i <= m)
                ));
            }
            _ => lines.push(format!("  - {o}: no trial ran")),
        }
    }
    let _ = writeln!(
        s,
        "2. **mean iterations(IR3ne) ≤ mean iterations(MYCROFT) for every object** (thesis Table 6.1: 1.42 vs 2.08) — {} (for {holds2} of {} objects)",
        verdict(holds2 == objects.len() && tested2 == objects.len() && tested2 > 0),
        objects.len()
    );
    for l in lines {
        let _ = writeln!(s, "{l}");
    }

    // (3) first-attempt success ratio IR3ne / ELEMENTARY.
    let fe = first_attempts(&of(&all, Strategy::Elementary));
    let fi = first_attempts(&of(&all, Strategy::Ir3ne));
    let n = of(&all, Strategy::Ir3ne).len();
    let (ratio_text, holds3) = if fe == 0 {
        if fi == 0 {
            (
                "undefined (no first-attempt success at all)".to_string(),
                false,
            )
        } else {
            (format!("∞ (ELEMENTARY 0/{n}, IR3ne {fi}/{n})"), true)
        }
    } else {
        let r = fi as f64 / fe as f64;
        (
            format!("{r:.2} (IR3ne {fi}/{n}, ELEMENTARY {fe}/{n})"),
            r >= FIRST_ATTEMPT_RATIO_THRESHOLD,
        )
    };
    let _ = writeln!(
        s,
        "3. **first-attempt success of IR3ne ≈ 2× ELEMENTARY's** (Zito et al. 2019; taken as a ratio ≥ {FIRST_ATTEMPT_RATIO_THRESHOLD}): ratio {ratio_text} — {}",
        verdict(holds3)
    );
    for o in &objects {
        let rows = by_object(o);
        let (e, i) = (
            first_attempts(&of(&rows, Strategy::Elementary)),
            first_attempts(&of(&rows, Strategy::Ir3ne)),
        );
        let r = if e == 0 {
            "–".to_string()
        } else {
            format!("{:.2}", i as f64 / e as f64)
        };
        let _ = writeln!(s, "  - {o}: IR3ne {i}, ELEMENTARY {e}, ratio {r}");
    }

    // (4) contact updates reduce the estimate error.
    let events: Vec<&GraspIterationRow> = iters.iter().filter(|r| r.contact && r.updated).collect();
    let lin = events
        .iter()
        .filter(|r| r.error_after_linear_m < r.error_before_linear_m)
        .count();
    let rot = events
        .iter()
        .filter(|r| r.error_after_quat < r.error_before_quat)
        .count();
    let both = events
        .iter()
        .filter(|r| {
            r.error_after_linear_m < r.error_before_linear_m
                && r.error_after_quat < r.error_before_quat
        })
        .count();
    let ne = events.len();
    if ne == 0 {
        let _ = writeln!(
            s,
            "4. **a contact update leaves the estimate closer to the truth** (error after < before) — **not tested**: no contact led to a belief update in this run"
        );
    } else {
        let h = 2 * lin > ne && 2 * rot > ne;
        let _ = writeln!(
            s,
            "4. **a contact update leaves the estimate closer to the truth** (error after < before in most of the {ne} contact updates, linear and rotational): linear {}, rotational (quaternion distance) {}, both {} — {}",
            pct(lin, ne),
            pct(rot, ne),
            pct(both, ne),
            verdict(h)
        );
        for st in [Strategy::Mycroft, Strategy::Ir3ne] {
            let ev: Vec<_> = events.iter().filter(|r| r.strategy == st.name()).collect();
            let l = ev
                .iter()
                .filter(|r| r.error_after_linear_m < r.error_before_linear_m)
                .count();
            let q = ev
                .iter()
                .filter(|r| r.error_after_quat < r.error_before_quat)
                .count();
            let _ = writeln!(
                s,
                "  - {}: {} updates; linear improved {}, rotational improved {}",
                st.label(),
                ev.len(),
                pct(l, ev.len()),
                pct(q, ev.len())
            );
        }
    }
    let _ = writeln!(s);
}

/// Twelve trials in the shape of the thesis's Table 6.1, spread over
/// objects and view conditions (trial 0 of each condition first).
fn table_6_1(s: &mut String, runs: &[GraspRunRow], order: &Order) {
    let objects = objects_in(runs, order);
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let views = views_in(&all, order);
    let mut keys: Vec<(usize, usize, usize, String)> = runs
        .iter()
        .map(|r| {
            (
                r.trial,
                views
                    .iter()
                    .position(|v| *v == r.views)
                    .unwrap_or(usize::MAX),
                objects
                    .iter()
                    .position(|o| *o == r.object)
                    .unwrap_or(usize::MAX),
                r.object.clone(),
            )
        })
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    keys.truncate(12);
    let _ = writeln!(s, "### Table 6.1-style listing ({} trials)\n", keys.len());
    let _ = writeln!(
        s,
        "Single attempt = ELEMENTARY; re-planning without / with information gain = MYCROFT / IR3ne (the thesis's ReGrasp / ReGrasp+IG, here re-planning from the current pose as in Ch. 7). ε = Ferrari–Canny grasp quality of the reached grasp (thesis nominal 0.006920); ✓ = lifted.\n"
    );
    let _ = writeln!(
        s,
        "| # | object | views | seed | initial error (mm / °) | single attempt | MYCROFT iterations | MYCROFT ε | IR3ne iterations | IR3ne ε |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    let mark = |r: Option<&&GraspRunRow>| r.is_some_and(|r| r.success);
    let (mut single, mut it_m, mut it_i) = (0, Vec::new(), Vec::new());
    for (i, (trial, vi, _, object)) in keys.iter().enumerate() {
        let v = views[*vi];
        let rows: Vec<&GraspRunRow> = all
            .iter()
            .copied()
            .filter(|r| r.object == *object && r.views == v && r.trial == *trial)
            .collect();
        let get = |st: Strategy| rows.iter().find(|r| r.strategy == st.name());
        let (e, m, ir) = (
            get(Strategy::Elementary),
            get(Strategy::Mycroft),
            get(Strategy::Ir3ne),
        );
        let any = rows[0];
        let init = match (any.initial_error_linear_m, any.initial_error_deg) {
            (Some(l), Some(d)) => format!("{:.1} / {d:.1}", l * 1e3),
            _ => any.status.clone(),
        };
        single += mark(e) as usize;
        let its = |r: Option<&&GraspRunRow>, acc: &mut Vec<f64>| match r {
            Some(r) if r.coverage_pct.is_some() => {
                acc.push(r.iterations as f64);
                format!("{}{}", r.iterations, if r.success { " ✓" } else { " ✗" })
            }
            _ => "–".into(),
        };
        let q = |r: Option<&&GraspRunRow>| {
            r.and_then(|r| r.grasp_quality)
                .map_or("–".into(), |q| format!("{q:.4}"))
        };
        let _ = writeln!(
            s,
            "| {} | {object} | {v} | {} | {init} | {} | {} | {} | {} | {} |",
            i + 1,
            any.seed,
            if mark(e) { "✓" } else { "✗" },
            its(m, &mut it_m),
            q(m),
            its(ir, &mut it_i),
            q(ir),
        );
    }
    let _ = writeln!(
        s,
        "| total | | | | | {single}/{} | mean {} | | mean {} | |",
        keys.len(),
        mean(&it_m).map_or("–".into(), |m| format!("{m:.2}")),
        mean(&it_i).map_or("–".into(), |m| format!("{m:.2}")),
    );
    let _ = writeln!(
        s,
        "\nThesis (Table 6.1, real robot): single attempt 7/12; ReGrasp mean 2.08 iterations; ReGrasp+IG mean 1.42.\n"
    );
}

fn push_section(s: &mut String, push: &[PushRunRow]) {
    let _ = writeln!(s, "## Pushing (thesis §5.4.3)\n");
    let mut configs: Vec<&str> = Vec::new();
    for r in push {
        if !configs.contains(&r.config.as_str()) {
            configs.push(&r.config);
        }
    }
    let _ = writeln!(
        s,
        "| configuration | trials | executed success | 95 % CI | first plan reached the goal (§5.4.3) | mean nodes [95 % CI] | mean planning time (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for c in &configs {
        let rs: Vec<&PushRunRow> = push.iter().filter(|r| r.config == *c).collect();
        let n = rs.len();
        let ok = rs.iter().filter(|r| r.success).count();
        let planned = rs.iter().filter(|r| r.planned_success).count();
        let nodes: Vec<f64> = rs.iter().map(|r| r.nodes as f64).collect();
        let time: Vec<f64> = rs.iter().map(|r| r.planning_time_s).collect();
        let _ = writeln!(
            s,
            "| {c} | {n} | {} | {} | {} | {} | {} |",
            pct(ok, n),
            wilson_text(ok, n),
            pct(planned, n),
            mean_text(&nodes, 1),
            mean(&time).map_or("–".into(), |m| format!("{m:.1}")),
        );
    }
    let nodes = |naive: bool| -> Vec<f64> {
        push.iter()
            .filter(|r| (r.config == "nRRT") == naive)
            .map(|r| r.nodes as f64)
            .collect()
    };
    let _ = writeln!(s);
    if let (Some(rrt), Some(naive)) = (mean(&nodes(false)), mean(&nodes(true))) {
        let _ = writeln!(
            s,
            "Mean RRT nodes: push RRT (N = 4, 8, 12 pooled) {rrt:.1} vs naive RRT (nRRT, one push per extension) {naive:.1}.\n"
        );
    }
    let rrt: Vec<&PushRunRow> = push.iter().filter(|r| r.config != "nRRT").collect();
    if !rrt.is_empty() {
        let planned = rrt.iter().filter(|r| r.planned_success).count();
        let executed = rrt.iter().filter(|r| r.success).count();
        let p = rrt[0].perturb;
        let world = if rrt.iter().any(|r| r.perturb != p) {
            "executing worlds of several perturbations".to_string()
        } else if p == 0.0 {
            "executing world = the planner's physics, as in the thesis".to_string()
        } else {
            format!(
                "executing world's polyflap friction and mass × {:.2}",
                1.0 + p
            )
        };
        let _ = writeln!(
            s,
            "Thesis (§5.4.3): every planned and executed trial of N = 4, 8, 12 reaches the goal (30/30). This run ({world}): execution with re-planning reached it in {}, the first plan alone in {} — {}.\n",
            pct(executed, rrt.len()),
            pct(planned, rrt.len()),
            verdict(executed == rrt.len())
        );
    }
    let _ = writeln!(s, "Charts: `push_fig5_1.png`, `push_fig5_2.png`.\n");
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(
        object: &str,
        views: usize,
        trial: usize,
        st: Strategy,
        ok: bool,
        its: usize,
    ) -> GraspRunRow {
        GraspRunRow {
            object: object.into(),
            views,
            coverage_pct: Some(20.0 + 10.0 * views as f64),
            trial,
            seed: trial as u64,
            strategy: st.name().into(),
            replan_from: "current".into(),
            success: ok,
            first_attempt_success: ok && its == 1,
            iterations: its,
            contacts: its - 1,
            updates: its - 1,
            initial_error_linear_m: Some(0.01),
            initial_error_quat: Some(0.001),
            initial_error_deg: Some(5.0),
            final_error_linear_m: Some(0.005),
            final_error_quat: Some(0.0005),
            final_error_deg: Some(2.0),
            grasp_error_linear_m: Some(0.004),
            grasp_error_deg: Some(2.0),
            grasp_quality: ok.then_some(0.05),
            plan_time_per_iteration_s: 1.0,
            plan_time_s: its as f64,
            total_time_s: 2.0 * its as f64,
            status: if ok { "success" } else { "lift_failed" }.into(),
        }
    }

    fn update(strategy: Strategy, better: bool) -> GraspIterationRow {
        let (b, a) = if better { (0.01, 0.005) } else { (0.005, 0.01) };
        GraspIterationRow {
            object: "jug".into(),
            views: 1,
            trial: 0,
            seed: 0,
            strategy: strategy.name().into(),
            iteration: 1,
            end: "contact".into(),
            plan_status: "Exact".into(),
            contact: true,
            fingers: "index".into(),
            touched: "object".into(),
            truth_contact: true,
            error_before_linear_m: b,
            error_before_quat: b,
            error_before_deg: b,
            error_after_linear_m: a,
            error_after_quat: a,
            error_after_deg: a,
            updated: true,
            recovered: false,
            ess: 10.0,
            plan_samples: 1000,
            path_length: 1.0,
            information: 0.0,
            exec_steps: 100,
            plan_time_s: 1.0,
            time_s: 2.0,
        }
    }

    #[test]
    fn claims_are_judged_from_the_rows() {
        use Strategy::*;
        let mut runs = Vec::new();
        for (o, views) in [("jug", 1), ("jug", 3), ("stapler", 1)] {
            for t in 0..4 {
                // IR3ne 4/4 in 1-2 iterations, MYCROFT 3/4 in 2, ELEMENTARY 1/4
                runs.push(row(o, views, t, Elementary, t == 0, 1));
                runs.push(row(o, views, t, Mycroft, t > 0, 2));
                runs.push(row(o, views, t, Ir3ne, true, 1 + t % 2));
            }
        }
        // a trial whose perception failed: counted as a failure, left out of means
        for st in Strategy::ALL {
            let mut r = row("stapler", 1, 9, st, false, 1);
            r.coverage_pct = None;
            r.iterations = 0;
            r.status = "perception_error: the query views saw no point of the object".into();
            runs.push(r);
        }
        let iters = vec![
            update(Mycroft, true),
            update(Mycroft, true),
            update(Ir3ne, false),
        ];
        let order = Order {
            objects: vec!["jug".into(), "stapler".into()],
            views: vec![1, 3],
        };
        let md = render(&runs, &iters, &[], &order, "");
        let claim = |n: &str| {
            md.lines()
                .find(|l| l.starts_with(&format!("{n}. ")))
                .unwrap_or_else(|| panic!("claim {n} missing:\n{md}"))
                .to_string()
        };
        assert!(
            claim("1").ends_with("**holds** (for 2 of 2 objects)"),
            "{}",
            claim("1")
        );
        assert!(
            md.contains("stapler: IR3ne 4/5 (80 %), MYCROFT 3/5 (60 %), ELEMENTARY 1/5 (20 %)"),
            "{md}"
        );
        // IR3ne 1.5 mean iterations vs MYCROFT 2
        assert!(claim("2").contains("**holds**"), "{}", claim("2"));
        // first attempts: IR3ne 6 of 13 (t = 0, 2 in 3 conditions), ELEMENTARY 3
        assert!(
            claim("3").contains("ratio 2.00") && claim("3").ends_with("**holds**"),
            "{}",
            claim("3")
        );
        assert!(
            claim("4").contains("linear 2/3 (67 %)") && claim("4").ends_with("**holds**"),
            "{}",
            claim("4")
        );
        assert!(md.contains("1 trial(s) had no usable perception"), "{md}");
        // Table 6.1: trial 0 of every condition first, at most 12 trials
        let table: Vec<&str> = md
            .lines()
            .skip_while(|l| !l.starts_with("### Table 6.1"))
            .filter(|l| l.starts_with("| ") && !l.starts_with("| #"))
            .collect();
        assert_eq!(table.len(), 13, "12 trials + total:\n{}", table.join("\n"));
        assert!(
            table[0].starts_with("| 1 | jug | 1 |") && table[1].starts_with("| 2 | stapler | 1 |"),
            "{table:?}"
        );
        assert!(table[12].starts_with("| total |"), "{table:?}");

        // a run where the ordering fails says so
        let flipped: Vec<GraspRunRow> = runs
            .iter()
            .map(|r| GraspRunRow {
                success: r.strategy == "elementary",
                ..r.clone()
            })
            .collect();
        let md = render(&flipped, &[], &[], &order, "");
        assert!(
            md.contains("for every object** — **does not hold** (for 0 of 2 objects)"),
            "{md}"
        );
        assert!(md.contains("**not tested**"), "{md}");
    }
}
