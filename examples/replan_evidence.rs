//! Why the re-planning strategies miss at a calibration condition, from a
//! grasp bench directory's CSVs: per object, the perception (median initial
//! error, truth in the belief, least coverage), a strategy's median estimate
//! error (linear cm, rotation °) before each plan, its runs that lifted
//! without converging (median final estimate and grasp errors), the sensed
//! fingers of the closings its failed and unconverged lifts came from, how
//! the iterations of its runs that ran out of them ended (and how many of
//! those runs had an approach stopped by a contact with the estimate already
//! within the grasp tolerance), how the iterations whose approach touched
//! the object ended, where the object was when each run's last plan began
//! (in place, moved more than the grasp tolerance, knocked over; runs
//! written with the displacement columns), the (re)plan time of the
//! re-planning strategies,
//! whether IR3ne's first plans gather more expected information Σ(1−J)
//! than MYCROFT's on the same scenarios, and the approach stops with no
//! MuJoCo contact before the closing (by the iteration before; how the
//! strategy's one-finger updates on them moved the estimate), and how the
//! iterations after an explained contact ended (an object contact whose
//! update kept at least 90 % of the effective sample size).
//!
//! `cargo run --release --example replan_evidence -- DIR [STRATEGY [TRIALS]]`
//! (e.g. `results/grasp_6cm_40 mycroft`; default mycroft); with TRIALS only
//! the trials numbered below it (e.g. 20: the first 20 per object).

use std::collections::BTreeMap;

use anyhow::{Context, Result};
use spamplan::bench::paired::{p_is, sign_test};
use spamplan::grasp::scoring::{GRASP_TOLERANCE_DEG, GRASP_TOLERANCE_M};
use spamplan::grasp::strategy::EXPLAINED_CONTACT_ESS;

#[path = "common/csv_rows.rs"]
mod csv_rows;
use csv_rows::{median, num, read, run_key, Row};

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let dir = a
        .get(1)
        .context("usage: replan_evidence DIR [STRATEGY [TRIALS]]")?;
    let strategy = a.get(2).map_or("mycroft", |s| s.as_str());
    let below: usize = match a.get(3) {
        Some(k) => k
            .parse()
            .with_context(|| format!("TRIALS {k:?} is not a count"))?,
        None => usize::MAX,
    };
    let first = |r: &Row| r["trial"].parse::<usize>().is_ok_and(|t| t < below);
    let runs: Vec<Row> = read(&format!("{dir}/grasp_runs.csv"))?
        .into_iter()
        .filter(first)
        .collect();
    let its: Vec<Row> = read(&format!("{dir}/grasp_iterations.csv"))?
        .into_iter()
        .filter(first)
        .collect();
    let mut objects: Vec<&str> = runs.iter().map(|r| r["object"].as_str()).collect();
    objects.dedup();
    for o in objects {
        let mine = |r: &&Row| r["object"] == o && r["strategy"] == strategy;
        let rs: Vec<&Row> = runs.iter().filter(mine).collect();
        let success = rs.iter().filter(|r| r["success"] == "true").count();
        let lifted = rs.iter().filter(|r| r["lifted"] == "true").count();
        println!(
            "{o}: {strategy} success {success}/{}, lifted {lifted}",
            rs.len()
        );
        let truth_in = rs.iter().filter(|r| r["truth_in_belief"] == "true").count();
        let coverage = rs
            .iter()
            .map(|r| num(r, "coverage_pct"))
            .fold(f64::INFINITY, f64::min);
        println!(
            "  perception: median initial error {:.2} cm, truth in belief {truth_in}/{}, least coverage {coverage:.1} %",
            median(rs.iter().map(|r| 100.0 * num(r, "initial_error_linear_m")).collect()),
            rs.len()
        );
        let mut by: BTreeMap<usize, Vec<&Row>> = BTreeMap::new();
        for i in its.iter().filter(mine) {
            by.entry(i["iteration"].parse()?).or_default().push(i);
        }
        let before: Vec<String> = by
            .iter()
            .map(|(k, v)| {
                let lin = median(
                    v.iter()
                        .map(|i| 100.0 * num(i, "error_before_linear_m"))
                        .collect(),
                );
                let rot = median(v.iter().map(|i| num(i, "error_before_deg")).collect());
                format!("{k}: {lin:.1} cm / {rot:.1}° ({})", v.len())
            })
            .collect();
        println!("  median error before plan (runs): {}", before.join(", "));
        // the last iteration of each run: where the object was when it began
        let mut last: BTreeMap<&str, &Row> = BTreeMap::new();
        for i in its.iter().filter(mine) {
            let e = last.entry(i["trial"].as_str()).or_insert(i);
            if num(i, "iteration") > num(e, "iteration") {
                *e = i;
            }
        }
        if last.values().all(|i| num(i, "object_moved_m").is_finite()) && !last.is_empty() {
            let mut n = [(0usize, 0usize); 3];
            for r in &rs {
                let Some(i) = last.get(r["trial"].as_str()) else {
                    continue;
                };
                let k = if num(i, "object_tilt_deg") > 45.0 {
                    2
                } else if num(i, "object_moved_m") > GRASP_TOLERANCE_M {
                    1
                } else {
                    0
                };
                n[k].0 += 1;
                n[k].1 += (r["success"] == "true") as usize;
            }
            let mut moved: Vec<f64> = last
                .values()
                .map(|i| 1000.0 * num(i, "object_moved_m"))
                .collect();
            moved.sort_by(f64::total_cmp);
            let p90 = moved[(moved.len() * 9 / 10).min(moved.len() - 1)];
            println!(
                "  object when the last plan began: moved a median {:.1} mm (90th percentile {p90:.1} mm); in place {} (success {}), moved > {} cm {} (success {}), knocked over {} (success {})",
                median(moved.clone()),
                n[0].0,
                n[0].1,
                GRASP_TOLERANCE_M * 100.0,
                n[1].0,
                n[1].1,
                n[2].0,
                n[2].1
            );
        }
        let lnc: Vec<&&Row> = rs
            .iter()
            .filter(|r| r["lifted"] == "true" && r["success"] == "false")
            .collect();
        let m = |k: &str, scale: f64| median(lnc.iter().map(|r| scale * num(r, k)).collect());
        if lnc.is_empty() {
            println!("  lifted, not converged: 0");
        } else {
            println!(
                "  lifted, not converged: {}; final estimate {:.1} cm / {:.1}°, grasp {:.1} cm / {:.1}°",
                lnc.len(),
                m("final_error_linear_m", 100.0),
                m("final_error_deg", 1.0),
                m("grasp_error_linear_m", 100.0),
                m("grasp_error_deg", 1.0)
            );
        }
        // the closing each lifted run lifted from, and the iterations of the
        // runs that ran out of them
        let trial_its = |r: &Row| -> Vec<&Row> {
            its.iter()
                .filter(|i| mine(i) && i["trial"] == r["trial"])
                .collect()
        };
        for (what, status, lifted) in [
            ("failed lifts", "lift_failed", "false"),
            ("lifted, not converged", "success", "true"),
        ] {
            let mut fingers: BTreeMap<String, Vec<f64>> = BTreeMap::new();
            for r in rs.iter().filter(|r| {
                r["status"] == status && r["lifted"] == lifted && r["success"] == "false"
            }) {
                if let Some(i) = trial_its(r)
                    .into_iter()
                    .rfind(|i| i["end"] == "grasp_reached")
                {
                    fingers
                        .entry(i["fingers"].clone())
                        .or_default()
                        .push(100.0 * num(i, "error_before_linear_m"));
                }
            }
            let parts: Vec<String> = fingers
                .iter()
                .map(|(f, e)| {
                    let lo = e.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    format!("{f} {} (estimate {lo:.1}–{hi:.1} cm off)", e.len())
                })
                .collect();
            if !parts.is_empty() {
                println!("  {what}, fingers of the closing: {}", parts.join(", "));
            }
        }
        let limit: Vec<&&Row> = rs
            .iter()
            .filter(|r| r["status"] == "iteration_limit")
            .collect();
        if !limit.is_empty() {
            let mut ends: BTreeMap<String, usize> = BTreeMap::new();
            for r in &limit {
                for i in trial_its(r) {
                    *ends.entry(i["end"].clone()).or_default() += 1;
                }
            }
            let e: Vec<String> = ends.iter().map(|(k, n)| format!("{k} {n}")).collect();
            println!(
                "  out of iterations: {} runs; their iterations ended: {}",
                limit.len(),
                e.join(", ")
            );
            // stopped by a contact with the estimate already within the
            // tolerance: the case `--close-near-grasp` lets through
            let within = |i: &Row| {
                num(i, "error_before_linear_m") <= GRASP_TOLERANCE_M
                    && num(i, "error_before_deg") <= GRASP_TOLERANCE_DEG
            };
            let near = limit
                .iter()
                .filter(|r| {
                    trial_its(r)
                        .iter()
                        .any(|i| i["end"] == "contact" && within(i))
                })
                .count();
            println!(
                "  out of iterations with an approach contact while the estimate was within {} cm / {}°: {near}",
                GRASP_TOLERANCE_M * 100.0,
                GRASP_TOLERANCE_DEG
            );
        }
        let mut touched: BTreeMap<String, usize> = BTreeMap::new();
        for i in its
            .iter()
            .filter(mine)
            .filter(|i| i["truth_contact"] == "true")
        {
            *touched.entry(i["end"].clone()).or_default() += 1;
        }
        let t: Vec<String> = touched.iter().map(|(k, n)| format!("{k} {n}")).collect();
        println!(
            "  iterations whose approach touched the object (truth_contact), by end: {}",
            t.join(", ")
        );
    }
    let plans: Vec<f64> = its
        .iter()
        .filter(|i| i["strategy"] != "elementary" && !i["plan_status"].is_empty())
        .map(|i| num(i, "plan_time_s"))
        .collect();
    let replanning = runs
        .iter()
        .filter(|r| r["strategy"] != "elementary")
        .count();
    println!(
        "(re)plans of the re-planning strategies: {}, mean {:.2} s, median {:.2} s, {:.1} per run",
        plans.len(),
        plans.iter().sum::<f64>() / plans.len().max(1) as f64,
        median(plans.clone()),
        plans.len() as f64 / replanning.max(1) as f64
    );
    first_plan_information(&its);
    stops_without_contact(&its, strategy);
    after_explained_contacts(&its);
    Ok(())
}

/// How the iteration after an explained contact ended, per re-planning
/// strategy: an approach stopped on an object contact whose update kept at
/// least [`EXPLAINED_CONTACT_ESS`] of the particles' effective sample size
/// (the belief's poses had predicted the contact alike;
/// `StrategyParams::pass_explained_contact`).
fn after_explained_contacts(its: &[Row]) {
    // the default belief's size (`--belief-draws 1`)
    let particles = spamplan::perception::params::FittingParams::default().particles as f64;
    let mut next = BTreeMap::<(String, String), usize>::new();
    for w in its.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a["strategy"] == "elementary" || run_key(a) != run_key(b) {
            continue;
        }
        let explained = a["end"] == "contact"
            && a["touched"] == "object"
            && a["updated"] == "true"
            && num(a, "ess") >= EXPLAINED_CONTACT_ESS * particles;
        if explained {
            *next
                .entry((a["strategy"].clone(), b["end"].clone()))
                .or_default() += 1;
        }
    }
    let parts: Vec<String> = next
        .iter()
        .map(|((s, end), n)| format!("{s} {end} {n}"))
        .collect();
    println!(
        "iterations after an explained contact (an object contact whose update kept >= {:.0} % of the ESS), by how they ended: {}",
        100.0 * EXPLAINED_CONTACT_ESS,
        if parts.is_empty() { "none".to_string() } else { parts.join(", ") }
    );
}

/// Approach stops (`end` = contact) of the re-planning strategies with no
/// robot–object contact in MuJoCo before the closing (`truth_contact`
/// false): how many, by how the run's iteration before ended, and for
/// `strategy` how its one-finger ones moved the estimate.
fn stops_without_contact(its: &[Row], strategy: &str) {
    let run = run_key;
    let (mut stops, mut by_before) = (0, BTreeMap::<String, usize>::new());
    let mut by_object = BTreeMap::<String, usize>::new();
    let (mut one, mut closer, mut change) = (0, 0, 0.0);
    let mut before: Option<&Row> = None;
    for i in its.iter().filter(|i| i["strategy"] != "elementary") {
        let previous = before.filter(|b| run(b) == run(i));
        before = Some(i);
        if i["end"] != "contact" {
            continue;
        }
        stops += 1;
        *by_object.entry(i["object"].clone()).or_default() += 1;
        if i["truth_contact"] == "true" {
            continue;
        }
        let after = previous.map_or("start", |b| b["end"].as_str());
        *by_before.entry(after.to_string()).or_default() += 1;
        if i["strategy"] == strategy && i["updated"] == "true" && !i["fingers"].contains('+') {
            let d = num(i, "error_after_linear_m") - num(i, "error_before_linear_m");
            one += 1;
            closer += usize::from(d < 0.0);
            change += d;
        }
    }
    let without: usize = by_before.values().sum();
    let b: Vec<String> = by_before
        .iter()
        .map(|(k, n)| format!("after {k} {n}"))
        .collect();
    let per: Vec<String> = by_object.iter().map(|(k, n)| format!("{k} {n}")).collect();
    println!(
        "approach stops of the re-planning strategies: {stops} ({}), without a MuJoCo contact before the closing {without} ({}); {strategy}'s one-finger updates on them: {closer}/{one} closer, mean change {:+.1} mm",
        per.join(", "),
        b.join(", "),
        1000.0 * change / one.max(1) as f64
    );
}

/// IR3ne's first plan against MYCROFT's on the same scenario (same belief,
/// same start): how often they differ (path length), and where they do,
/// which gathers more expected information Σ(1−J) by the cost's own
/// measure (the `information` column), with a sign test.
fn first_plan_information(its: &[Row]) {
    let key = |i: &Row| {
        (
            i["object"].clone(),
            i["views"].clone(),
            i["pose_error_cm"].clone(),
            i["estimator"].clone(),
            i["trial"].clone(),
        )
    };
    let first = |strategy: &str| -> BTreeMap<_, (f64, f64)> {
        its.iter()
            .filter(|i| i["strategy"] == strategy && i["iteration"] == "1")
            .filter(|i| i["plan_status"] == "Exact")
            .map(|i| (key(i), (num(i, "path_length"), num(i, "information"))))
            .collect()
    };
    let (m, r) = (first("mycroft"), first("ir3ne"));
    let pairs: Vec<((f64, f64), (f64, f64))> = m
        .iter()
        .filter_map(|(k, a)| r.get(k).map(|b| (*a, *b)))
        .collect();
    let differ: Vec<_> = pairs.iter().filter(|(a, b)| a.0 != b.0).collect();
    let ir3ne: Vec<f64> = differ.iter().map(|(_, b)| b.1).collect();
    let mycroft: Vec<f64> = differ.iter().map(|(a, _)| a.1).collect();
    let s = sign_test(&ir3ne, &mycroft);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "first plans, IR3ne against MYCROFT on the same scenario: {} of {} differ; where they do, Σ(1−J) IR3ne {:.2} against MYCROFT {:.2} (mean), IR3ne more in {}, less in {}, sign test {}",
        differ.len(),
        pairs.len(),
        mean(&ir3ne),
        mean(&mycroft),
        s.n_pos,
        s.n_neg,
        p_is(s.p_value)
    );
}
