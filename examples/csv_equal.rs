//! Compares two results directories CSV by CSV, timing columns left out:
//! `cargo run --release --example csv_equal -- DIR_A DIR_B [--tolerance REL]`.
//! Prints one line per file (rows compared, or the first differing row and
//! column) and exits non-zero when any non-timing cell differs. With
//! `--tolerance REL`, numbers within REL relative difference count as equal,
//! and the columns where they differed at all are listed. Used to show that a
//! refactor left every result unchanged for the same seeds. When DIR_B's
//! file has columns DIR_A's lacks (a newer run with more columns), the
//! columns both have are compared and the added ones named.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};

/// The CSVs a run writes, each with its timing columns (they vary with load).
const FILES: [(&str, &[&str]); 5] = [
    (
        "physics.csv",
        &[
            "steps_per_s",
            "testspeed_steps_per_s",
            "ratio_vs_testspeed",
            "git_commit",
        ],
    ),
    (
        "push_runs.csv",
        &[
            "planning_time_s",
            "steps_per_s",
            "mj_step_share",
            "stepping_steps_per_s",
            "threads",
        ],
    ),
    ("push_nodes.csv", &["elapsed_s", "time_s"]),
    (
        "grasp_runs.csv",
        &["plan_time_per_iteration_s", "plan_time_s", "total_time_s"],
    ),
    ("grasp_iterations.csv", &["plan_time_s", "time_s"]),
];

/// Header and rows of `path`, without the columns in `skip`.
fn table(path: &Path, skip: &[&str]) -> Result<(Vec<String>, Vec<Vec<String>>)> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let header: Vec<String> = r.headers()?.iter().map(String::from).collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !skip.contains(&header[i].as_str()))
        .collect();
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec?;
        rows.push(
            keep.iter()
                .map(|&i| rec.get(i).unwrap_or("").to_string())
                .collect(),
        );
    }
    Ok((keep.iter().map(|&i| header[i].clone()).collect(), rows))
}

/// Compares one file of both directories; None when it is in neither.
fn compare(a: &Path, b: &Path, file: &str, skip: &[&str], tol: f64) -> Result<Option<bool>> {
    let (pa, pb) = (a.join(file), b.join(file));
    if !pa.exists() && !pb.exists() {
        return Ok(None);
    }
    let (ha, ra) = table(&pa, skip)?;
    let (hb, mut rb) = table(&pb, skip)?;
    let mut added: Vec<String> = Vec::new();
    if ha != hb {
        // B may add columns: compare A's, in A's order
        let Some(at): Option<Vec<usize>> =
            ha.iter().map(|c| hb.iter().position(|d| d == c)).collect()
        else {
            println!("{file}: columns differ:\n  {ha:?}\n  {hb:?}");
            return Ok(Some(false));
        };
        added = hb.iter().filter(|c| !ha.contains(c)).cloned().collect();
        rb = rb
            .into_iter()
            .map(|r| at.iter().map(|&i| r[i].clone()).collect())
            .collect();
    }
    if ra.len() != rb.len() {
        println!("{file}: {} vs {} rows", ra.len(), rb.len());
        return Ok(Some(false));
    }
    let close = |u: &str, v: &str| match (u.parse::<f64>(), v.parse::<f64>()) {
        (Ok(p), Ok(q)) => (p - q).abs() <= tol * p.abs().max(q.abs()),
        _ => false,
    };
    let mut near: Vec<&str> = Vec::new();
    for (k, (x, y)) in ra.iter().zip(&rb).enumerate() {
        for c in (0..x.len()).filter(|&c| x[c] != y[c] && close(&x[c], &y[c])) {
            if !near.contains(&ha[c].as_str()) {
                near.push(&ha[c]);
            }
        }
        if let Some(c) = (0..x.len()).find(|&c| x[c] != y[c] && !close(&x[c], &y[c])) {
            println!(
                "{file}: row {} differs in {}: {} vs {}",
                k + 1,
                ha[c],
                x[c],
                y[c]
            );
            return Ok(Some(false));
        }
    }
    println!(
        "{file}: {} rows × {} non-timing columns identical{}{}",
        ra.len(),
        ha.len(),
        if near.is_empty() {
            String::new()
        } else {
            format!(" (within {tol:e} relative in {})", near.join(", "))
        },
        if added.is_empty() {
            String::new()
        } else {
            format!("; the second adds {}", added.join(", "))
        }
    );
    Ok(Some(true))
}

fn main() -> Result<ExitCode> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut tol = 0.0;
    if let Some(i) = args.iter().position(|a| a == "--tolerance") {
        anyhow::ensure!(
            i + 1 < args.len(),
            "--tolerance needs a relative difference"
        );
        tol = args[i + 1]
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite() && *t >= 0.0)
            .with_context(|| {
                format!("--tolerance {}: not a relative difference ≥ 0", args[i + 1])
            })?;
        args.drain(i..=i + 1);
    }
    let dirs: Vec<PathBuf> = args.into_iter().map(PathBuf::from).collect();
    anyhow::ensure!(
        dirs.len() == 2,
        "usage: csv_equal DIR_A DIR_B [--tolerance REL]"
    );
    let mut same = true;
    for (file, skip) in FILES {
        if let Some(eq) = compare(&dirs[0], &dirs[1], file, skip, tol)? {
            same &= eq;
        }
    }
    Ok(if same {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
