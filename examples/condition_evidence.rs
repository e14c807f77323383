//! A grasp bench directory per calibration condition, from its CSVs:
//! - success of each strategy per view condition (pooled over objects);
//! - IR3ne's iterations against MYCROFT's on the same scenarios (more,
//!   fewer, tied; sign test);
//! - per object, what the contact updates did to the belief: the median
//!   ESS after each run's first update, the shares of updates after which
//!   the linear and the rotational error were smaller, MYCROFT's median
//!   final error, and how the object moved between an update and the next
//!   plan (the next row's `error_before` minus this row's `error_after`:
//!   median in degrees, and the share over 1 mm linear).
//!
//! `cargo run --release --example condition_evidence -- DIR`
//! (e.g. `results/grasp_full`).

use std::collections::{BTreeMap, BTreeSet};

use anyhow::{Context, Result};
use spamplan::bench::paired::{p_is, sign_test};

#[path = "common/csv_rows.rs"]
mod csv_rows;
use csv_rows::{median, num, read, run_key, Row};

fn main() -> Result<()> {
    let dir = std::env::args()
        .nth(1)
        .context("usage: condition_evidence DIR")?;
    let runs = read(&format!("{dir}/grasp_runs.csv"))?;
    let its = read(&format!("{dir}/grasp_iterations.csv"))?;
    let conditions: BTreeSet<String> = runs.iter().map(|r| r["pose_error_cm"].clone()).collect();
    for pe in &conditions {
        println!("pose error {pe} cm");
        let rs: Vec<&Row> = runs.iter().filter(|r| &r["pose_error_cm"] == pe).collect();
        success_by_views(&rs);
        iterations_paired(&rs);
        let is: Vec<&Row> = its.iter().filter(|r| &r["pose_error_cm"] == pe).collect();
        updates_by_object(&rs, &is);
    }
    Ok(())
}

fn success_by_views(rs: &[&Row]) {
    let views: BTreeSet<usize> = rs.iter().filter_map(|r| r["views"].parse().ok()).collect();
    for v in views {
        let line: Vec<String> = ["elementary", "mycroft", "ir3ne"]
            .iter()
            .map(|s| {
                let of: Vec<_> = rs
                    .iter()
                    .filter(|r| r["views"] == v.to_string() && r["strategy"] == *s)
                    .collect();
                let ok = of.iter().filter(|r| r["success"] == "true").count();
                format!("{s} {ok}/{}", of.len())
            })
            .collect();
        println!("  {v} view(s): {}", line.join(", "));
    }
}

fn iterations_paired(rs: &[&Row]) {
    let scenario = |r: &Row| run_key(r)[..5].to_vec();
    let mycroft: BTreeMap<Vec<String>, f64> = rs
        .iter()
        .filter(|r| r["strategy"] == "mycroft")
        .map(|r| (scenario(r), num(r, "iterations")))
        .collect();
    let (i, m): (Vec<f64>, Vec<f64>) = rs
        .iter()
        .filter(|r| r["strategy"] == "ir3ne")
        .filter_map(|r| {
            mycroft
                .get(&scenario(r))
                .map(|&m| (num(r, "iterations"), m))
        })
        .unzip();
    let t = sign_test(&i, &m);
    println!(
        "  IR3ne against MYCROFT iterations: more in {}, fewer in {}, tied {} (sign test {})",
        t.n_pos,
        t.n_neg,
        t.n_zero,
        p_is(t.p_value)
    );
}

fn updates_by_object(rs: &[&Row], is: &[&Row]) {
    let objects: BTreeSet<&str> = rs.iter().map(|r| r["object"].as_str()).collect();
    let index: BTreeMap<([String; 6], u64), &Row> = is
        .iter()
        .map(|r| ((run_key(r), num(r, "iteration") as u64), *r))
        .collect();
    for o in objects {
        let ups: Vec<&Row> = is
            .iter()
            .copied()
            .filter(|r| {
                r["object"] == o
                    && r["strategy"] != "elementary"
                    && r["contact"] == "true"
                    && r["updated"] == "true"
            })
            .collect();
        if ups.is_empty() {
            continue;
        }
        let smaller = |before: &str, after: &str| {
            ups.iter()
                .filter(|r| num(r, after) < num(r, before))
                .count()
        };
        let first_ess = median(
            ups.iter()
                .filter(|r| r["iteration"] == "1")
                .map(|r| num(r, "ess"))
                .collect(),
        );
        let (mut dev_deg, mut over_mm) = (Vec::new(), 0);
        for r in &ups {
            let next = index.get(&(run_key(r), num(r, "iteration") as u64 + 1));
            if let Some(n) = next {
                dev_deg.push(num(n, "error_before_deg") - num(r, "error_after_deg"));
                let d = num(n, "error_before_linear_m") - num(r, "error_after_linear_m");
                over_mm += usize::from(d.abs() > 0.001);
            }
        }
        let final_cm = median(
            rs.iter()
                .filter(|r| r["object"] == o && r["strategy"] == "mycroft")
                .map(|r| 100.0 * num(r, "final_error_linear_m"))
                .collect(),
        );
        println!(
            "  {o}: {} updates; first-update ESS median {first_ess:.1}; linear smaller {}, rotation smaller {}; MYCROFT final error median {final_cm:.1} cm; next plan − update: {:+.3}° median, linear over 1 mm {}/{}",
            ups.len(),
            smaller("error_before_linear_m", "error_after_linear_m"),
            smaller("error_before_quat", "error_after_quat"),
            median(dev_deg.clone()),
            over_mm,
            dev_deg.len(),
        );
    }
}
