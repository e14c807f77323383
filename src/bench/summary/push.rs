//! The push part of `summary.md`: the sweep's headline numbers.

use super::*;

pub(crate) fn push_section(s: &mut String, push: &[PushRunRow]) {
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
    let mut threads: Vec<usize> = push.iter().map(|r| r.threads).collect();
    threads.sort_unstable();
    threads.dedup();
    let threads: Vec<String> = threads.iter().map(|t| t.to_string()).collect();
    let _ = writeln!(
        s,
        "\nPlanning times are wall seconds of each trial's planner on {} thread(s) (`threads` in `push_runs.csv`; with `--parallel trials` the trials beside it shared those threads, `push_meta.json`'s `speed.trials_side_by_side`).",
        threads.join(" or ")
    );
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
        let n = rrt.len();
        // H0: the executed success rate is at most 90 %; exact binomial tail P(X ≥ k).
        let p_value = binomial_tail(executed, n, 0.9);
        let _ = writeln!(
            s,
            "Thesis (§5.4.3): every planned and executed trial of N = 4, 8, 12 reaches the goal (30/30). This run ({world}): execution with re-planning reached it in {} {}, the first plan alone in {}. Exact binomial test of H0 \"the executed success rate is at most 90 %\": {} — {}.\n",
            pct(executed, n),
            wilson_text(executed, n),
            pct(planned, n),
            crate::bench::paired::p_is(p_value),
            if p_value < crate::bench::summary::claims::ALPHA {
                "supported (p < 0.05)"
            } else {
                "no detectable difference from 90 % at this size"
            }
        );
    }
    replan_budget(s, push, &configs);
    paired_push(s, push);
    friedman_push(s, push, &configs);
    let _ = writeln!(s, "Charts: `push_fig5_1.png`, `push_fig5_2.png`.\n");
}

/// P(X ≥ k) for X ~ Binomial(n, p).
fn binomial_tail(k: usize, n: usize, p: f64) -> f64 {
    let mut coef = 1.0; // C(n, i)
    let mut tail = 0.0;
    for i in 0..=n {
        if i > 0 {
            coef *= (n - i + 1) as f64 / i as f64;
        }
        if i >= k {
            tail += coef * p.powi(i as i32) * (1.0 - p).powi((n - i) as i32);
        }
    }
    tail.min(1.0)
}

/// Re-plan budgets of the executed-success table, per configuration.
pub const REPLAN_BUDGETS: [usize; 5] = [0, 1, 2, 5, 10];

/// Planned success (the first plan reached the goal in the planner's own
/// physics, the thesis's measure) and executed success within a re-plan
/// budget: a trial that reached the goal after r re-plans is a success for
/// every budget ≥ r. Capping re-plans at b only stops a trial earlier, and the
/// physics is deterministic, so the table is exact from one run with the
/// largest cap.
fn replan_budget(s: &mut String, push: &[PushRunRow], configs: &[&str]) {
    let _ = writeln!(
        s,
        "Executed success by re-plan budget (a trial counts within budget b when it reached the goal after at most b re-plans; 95 % Wilson intervals):\n"
    );
    let mut head =
        "| configuration | planned success (first plan, planner's physics) |".to_string();
    let mut rule = "|---|---|".to_string();
    for b in REPLAN_BUDGETS {
        head += &format!(" within {b} re-plan{} |", if b == 1 { "" } else { "s" });
        rule += "---|";
    }
    let _ = writeln!(s, "{head}\n{rule}");
    for c in configs {
        let rs: Vec<&PushRunRow> = push.iter().filter(|r| r.config == *c).collect();
        let n = rs.len();
        let planned = rs.iter().filter(|r| r.planned_success).count();
        let mut line = format!("| {c} | {} {} |", pct(planned, n), wilson_text(planned, n));
        for b in REPLAN_BUDGETS {
            let ok = rs.iter().filter(|r| r.success && r.replans <= b).count();
            line += &format!(" {} {} |", pct(ok, n), wilson_text(ok, n));
        }
        let _ = writeln!(s, "{line}");
    }
    let perturbs: BTreeSet<u64> = push.iter().map(|r| r.perturb.to_bits()).collect();
    let note = if perturbs.len() == 1 && push.first().is_some_and(|r| r.perturb == 0.0) {
        "This run executes in the planner's own physics (`--perturb 0`), the thesis's condition."
    } else {
        "This run executes in a perturbed world; the thesis's condition is `--perturb 0` (e.g. `results/push_full_p0`)."
    };
    let _ = writeln!(s, "\n{note}\n");
}

/// Friedman test across every configuration on the tasks all of them ran
/// (blocks = tasks), on the RRT nodes and the planning time.
fn friedman_push(s: &mut String, push: &[PushRunRow], configs: &[&str]) {
    use crate::bench::paired::friedman;
    if configs.len() < 3 {
        return;
    }
    let tasks: BTreeSet<usize> = push
        .iter()
        .map(|r| r.trial)
        .filter(|t| {
            configs
                .iter()
                .all(|c| push.iter().any(|r| r.config == *c && r.trial == *t))
        })
        .collect();
    if tasks.len() < 2 {
        return;
    }
    let value = |c: &str, t: usize, f: fn(&PushRunRow) -> f64| {
        push.iter()
            .find(|r| r.config == c && r.trial == t)
            .map_or(f64::NAN, f)
    };
    let _ = writeln!(
        s,
        "Friedman test across {} on the {} tasks all of them ran (H0: no configuration differs):\n",
        configs.join(", "),
        tasks.len()
    );
    for (what, f) in [
        (
            "nodes",
            (|r: &PushRunRow| r.nodes as f64) as fn(&PushRunRow) -> f64,
        ),
        ("planning time (s)", |r: &PushRunRow| r.planning_time_s),
    ] {
        let blocks: Vec<Vec<f64>> = tasks
            .iter()
            .map(|&t| configs.iter().map(|c| value(c, t, f)).collect())
            .collect();
        let (chi2, df, p) = friedman(&blocks);
        let _ = writeln!(
            s,
            "- {what}: χ² = {chi2:.2}, df = {df}, {} — {}",
            crate::bench::paired::p_is(p),
            if p < crate::bench::summary::claims::ALPHA {
                "the configurations differ (p < 0.05)"
            } else {
                "no detectable difference"
            }
        );
    }
    let _ = writeln!(s);
}

/// Paired comparisons of configurations on the same tasks (trial i of every
/// configuration has the same start and goal): Wilcoxon signed-rank on the
/// RRT nodes and the planning time, Holm-corrected over the comparisons.
fn paired_push(s: &mut String, push: &[PushRunRow]) {
    use crate::bench::paired::{hodges_lehmann_ci95, holm, verdict, wilcoxon_signed_rank};
    let by = |c: &str| -> BTreeMap<usize, &PushRunRow> {
        push.iter()
            .filter(|r| r.config == c)
            .map(|r| (r.trial, r))
            .collect()
    };
    let comparisons = [("nRRT", "N=8"), ("N=4", "N=8"), ("N=12", "N=8")];
    let mut lines = Vec::new();
    for (a, b) in comparisons {
        let (ra, rb) = (by(a), by(b));
        let common: Vec<usize> = ra.keys().filter(|k| rb.contains_key(k)).copied().collect();
        if common.is_empty() {
            continue;
        }
        for (what, f) in [
            (
                "nodes",
                (|r: &PushRunRow| r.nodes as f64) as fn(&PushRunRow) -> f64,
            ),
            ("planning time (s)", |r: &PushRunRow| r.planning_time_s),
        ] {
            let x: Vec<f64> = common.iter().map(|k| f(ra[k])).collect();
            let y: Vec<f64> = common.iter().map(|k| f(rb[k])).collect();
            let w = wilcoxon_signed_rank(&x, &y);
            let hl = hodges_lehmann_ci95(&x, &y);
            lines.push((
                a,
                b,
                what,
                common.len(),
                w.p_value,
                w.w_plus - w.w_minus,
                hl,
            ));
        }
    }
    if lines.is_empty() {
        return;
    }
    let adjusted = holm(&lines.iter().map(|l| l.4).collect::<Vec<_>>());
    let _ = writeln!(
        s,
        "Paired comparisons on the same tasks (Wilcoxon signed-rank, Holm-adjusted over the {} comparisons; difference = first − second, Hodges–Lehmann median and 95 % interval):\n",
        lines.len()
    );
    let _ = writeln!(s, "| comparison | measure | tasks | median difference [95 % CI] | p | Holm p | verdict on \"first > second\" |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for ((a, b, what, n, p, direction, hl), ph) in lines.into_iter().zip(adjusted) {
        let ci = hl.map_or("–".to_string(), |h| {
            format!("{:+.1} [{:+.1}, {:+.1}]", h.estimate, h.low, h.high)
        });
        let _ = writeln!(
            s,
            "| {a} vs {b} | {what} | {n} | {ci} | {} | {} | {} |",
            crate::bench::paired::p_text(p),
            crate::bench::paired::p_text(ph),
            verdict(ph, direction, crate::bench::summary::claims::ALPHA)
        );
    }
    let _ = writeln!(s);
}
