//! The grasp part of `summary.md`: success, iterations, first-attempt success
//! and planning time per object and view condition, and the Table 6.1 listing.

use super::*;

pub(crate) fn grasp_section(
    s: &mut String,
    runs: &[GraspRunRow],
    iters: &[GraspIterationRow],
    order: &Order,
) {
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let objects = objects_in(runs, order);
    grasp_intro(s, &all, &objects, order);

    claims(s, runs, iters, order);
    displacement_section(s, runs, iters);

    for object in &objects {
        let rows: Vec<&GraspRunRow> = all
            .iter()
            .copied()
            .filter(|r| &r.object == object)
            .collect();
        object_table(s, object, &rows, order);
    }
    let _ = writeln!(s, "Pooled over all objects: `grasp_summary.png`.\n");
    table_6_1(s, runs, order);
}

/// The section's heading and the paragraph on the trials.
fn grasp_intro(s: &mut String, all: &[&GraspRunRow], objects: &[String], order: &Order) {
    let failed = trials(
        &all.iter()
            .copied()
            .filter(|r| r.coverage_pct.is_none())
            .collect::<Vec<_>>(),
    );
    let _ = writeln!(s, "## Grasping under pose uncertainty (thesis §7.4.2)\n");
    let n_views = views_in(all, order).len();
    let n_trials = trials(all);
    let per = n_trials as f64 / (objects.len() * n_views).max(1) as f64;
    let _ = writeln!(
        s,
        "{n_trials} trials: {} object(s) × {n_views} view condition(s) × {} trial(s); in each trial ELEMENTARY, MYCROFT and IR3ne run on the same perceived scenario. \
         Success = the hand converged to the target grasp on the true object (wrist within {} cm / {}°) and the object was lifted and held. Rates carry 95 % Wilson intervals, means 95 % Student-t intervals. \
         {failed} trial(s) had no usable perception (status `perception_error`); they count as failures of every strategy and are left out of means.\n",
        objects.len(),
        if per.fract() == 0.0 { format!("{per:.0}") } else { format!("{per:.1} (mean)") },
        GRASP_TOLERANCE_M * 100.0,
        GRASP_TOLERANCE_DEG,
    );
}

/// One object's table: a row per view condition (and "all") and strategy,
/// then its chart.
fn object_table(s: &mut String, object: &str, rows: &[&GraspRunRow], order: &Order) {
    let _ = writeln!(s, "### {object}\n");
    let _ = writeln!(
        s,
        "| views | coverage % | strategy | trials | success | 95 % CI | first attempt | mean iterations [95 % CI] | plan time / iteration (s) | plan time (s) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    for (views, cov, rs) in &conditions(rows, order) {
        for st in Strategy::ALL {
            strategy_row(s, views, cov, rs, st);
        }
    }
    let _ = writeln!(
        s,
        "\nChart: `{}`.\n",
        crate::bench::grasp::chart_name(object)
    );
}

/// One object's view conditions as (views, mean coverage text, rows), the
/// pooled "all" last.
fn conditions<'a>(
    rows: &[&'a GraspRunRow],
    order: &Order,
) -> Vec<(String, String, Vec<&'a GraspRunRow>)> {
    let mut conditions: Vec<(String, String, Vec<&GraspRunRow>)> = views_in(rows, order)
        .into_iter()
        .map(|v| {
            let rs: Vec<&GraspRunRow> = rows.iter().copied().filter(|r| r.views == v).collect();
            let cov = mean_coverage(&rs).map_or("–".into(), |c| format!("{c:.0}"));
            (v.to_string(), cov, rs)
        })
        .collect();
    conditions.push((
        "all".into(),
        mean_coverage(rows).map_or("–".into(), |c| format!("{c:.0}")),
        rows.to_vec(),
    ));
    conditions
}

/// The table row of strategy `st` in one view condition.
fn strategy_row(s: &mut String, views: &str, cov: &str, rs: &[&GraspRunRow], st: Strategy) {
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

/// A trial of the Table 6.1 listing: (trial, view condition index, object
/// index, object).
type TrialKey = (usize, usize, usize, String);

/// What the Table 6.1 listing sums up: single-attempt successes and the
/// MYCROFT and IR3ne iteration counts.
#[derive(Default)]
struct Table61Totals {
    single: usize,
    it_m: Vec<f64>,
    it_i: Vec<f64>,
}

/// Twelve trials in the shape of the thesis's Table 6.1, spread over
/// objects and view conditions (trial 0 of each condition first).
pub(crate) fn table_6_1(s: &mut String, runs: &[GraspRunRow], order: &Order) {
    let objects = objects_in(runs, order);
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let views = views_in(&all, order);
    let keys = table_6_1_keys(runs, &views, &objects);
    let _ = writeln!(s, "### Table 6.1-style listing ({} trials)\n", keys.len());
    let _ = writeln!(
        s,
        "Single attempt = ELEMENTARY; re-planning without / with information gain = MYCROFT / IR3ne (the thesis's ReGrasp / ReGrasp+IG, here re-planning from the current pose as in Ch. 7). ε = Ferrari–Canny grasp quality of the reached grasp (thesis nominal 0.006920); ✓ = success (converged to the target grasp and lifted), ✗ = not.\n"
    );
    let _ = writeln!(
        s,
        "| # | object | views | seed | initial error (mm / °) | single attempt | MYCROFT iterations | MYCROFT ε | IR3ne iterations | IR3ne ε |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|");
    let mut totals = Table61Totals::default();
    for (i, (trial, vi, _, object)) in keys.iter().enumerate() {
        let v = views[*vi];
        let rows: Vec<&GraspRunRow> = all
            .iter()
            .copied()
            .filter(|r| r.object == *object && r.views == v && r.trial == *trial)
            .collect();
        table_6_1_row(s, i, object, v, &rows, &mut totals);
    }
    let _ = writeln!(
        s,
        "| total | | | | | {}/{} | mean {} | | mean {} | |",
        totals.single,
        keys.len(),
        mean(&totals.it_m).map_or("–".into(), |m| format!("{m:.2}")),
        mean(&totals.it_i).map_or("–".into(), |m| format!("{m:.2}")),
    );
    let _ = writeln!(
        s,
        "\nThesis (Table 6.1, real robot): single attempt 7/12; ReGrasp mean 2.08 iterations; ReGrasp+IG mean 1.42.\n"
    );
}

/// The first twelve trials in (trial, view condition, object) order.
fn table_6_1_keys(runs: &[GraspRunRow], views: &[usize], objects: &[String]) -> Vec<TrialKey> {
    let mut keys: Vec<TrialKey> = runs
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
    keys
}

/// Row `i` of the Table 6.1 listing: the trial's `rows` (one per strategy),
/// added to `totals`.
fn table_6_1_row(
    s: &mut String,
    i: usize,
    object: &str,
    v: usize,
    rows: &[&GraspRunRow],
    totals: &mut Table61Totals,
) {
    let mark = |r: Option<&&GraspRunRow>| r.is_some_and(|r| r.success);
    let get = |st: Strategy| rows.iter().find(|r| r.strategy == st.name());
    let (e, m, ir) = (
        get(Strategy::ELEMENTARY),
        get(Strategy::MYCROFT),
        get(Strategy::IR3NE),
    );
    let any = rows[0];
    let init = match (any.initial_error_linear_m, any.initial_error_deg) {
        (Some(l), Some(d)) => format!("{:.1} / {d:.1}", l * 1e3),
        _ => any.status.clone(),
    };
    totals.single += mark(e) as usize;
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
        its(m, &mut totals.it_m),
        q(m),
        its(ir, &mut totals.it_i),
        q(ir),
    );
}
