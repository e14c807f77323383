//! Two grasp bench runs on the same scenarios (same seed, objects, views,
//! pose errors and trials; e.g. one with an option and one without),
//! compared trial by trial: per strategy, success in each, the discordant
//! pairs with the exact McNemar test and a 95 % interval on the difference,
//! mean iterations with the sign test, and success per object.
//!
//! `cargo run --release --example grasp_runs_paired -- DIR_A DIR_B [FIRST_TRIAL [POSE_ERROR_CM]]`
//! (e.g. `results/grasp_6cm_40 results/grasp_6cm_40_no_holding`); with
//! FIRST_TRIAL only the trials numbered from it on are paired (e.g. 10:
//! leave out the first 10 per object, those a study was designed on); with
//! POSE_ERROR_CM only that calibration condition's (e.g. `0 6`: the 6 cm
//! trials of a sweep over pose errors).

use std::collections::BTreeMap;

use anyhow::{bail, Context, Result};
use spamplan::bench::paired::{mcnemar_exact, p_is, paired_proportion_diff_ci95, sign_test};

type Row = BTreeMap<String, String>;

fn read(dir: &str) -> Result<Vec<Row>> {
    let path = format!("{dir}/grasp_runs.csv");
    let mut r = csv::Reader::from_path(&path).with_context(|| path.clone())?;
    r.deserialize()
        .map(|x| x.map_err(Into::into))
        .collect::<Result<Vec<Row>>>()
        .with_context(|| path)
}

/// A trial's scenario and strategy: what pairs two runs' rows.
fn key(r: &Row) -> (String, String, String, String, String, String) {
    let k = |c: &str| r.get(c).cloned().unwrap_or_default();
    (
        k("object"),
        k("views"),
        k("pose_error_cm"),
        k("estimator"),
        k("trial"),
        k("strategy"),
    )
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let (Some(da), Some(db)) = (a.get(1), a.get(2)) else {
        bail!("usage: grasp_runs_paired DIR_A DIR_B [FIRST_TRIAL [POSE_ERROR_CM]]");
    };
    let first: usize = match a.get(3) {
        Some(k) => k
            .parse()
            .with_context(|| format!("FIRST_TRIAL {k:?} is not a trial number"))?,
        None => 0,
    };
    let pose_error: Option<f64> = match a.get(4) {
        Some(k) => Some(
            k.parse()
                .with_context(|| format!("POSE_ERROR_CM {k:?} is not a number of cm"))?,
        ),
        None => None,
    };
    let from = |r: &Row| {
        r["trial"].parse::<usize>().is_ok_and(|t| t >= first)
            && pose_error.map_or(true, |pe| {
                r["pose_error_cm"]
                    .parse::<f64>()
                    .is_ok_and(|v| (v - pe).abs() < 1e-9)
            })
    };
    let (ra, rb) = (read(da)?, read(db)?);
    let b_of: BTreeMap<_, &Row> = rb.iter().map(|r| (key(r), r)).collect();
    let mut strategies: Vec<String> = ra.iter().map(|r| r["strategy"].clone()).collect();
    strategies.sort();
    strategies.dedup();
    // the same trial number is the same scenario only under the same seed:
    // checked on every matched row before anything is printed
    let matched = ra.iter().filter_map(|r| b_of.get(&key(r)).map(|b| (r, *b)));
    if let Some((x, y)) = matched
        .into_iter()
        .find(|(x, y)| x.get("seed") != y.get("seed"))
    {
        bail!(
            "{} {} view(s) {} cm trial {}: scenario seed {} in {da} but {} in {db}: the runs are not on the same scenarios (run them with the same --seed)",
            x["object"],
            x["views"],
            x["pose_error_cm"],
            x["trial"],
            x.get("seed").map_or("(none)", |s| s.as_str()),
            y.get("seed").map_or("(none)", |s| s.as_str()),
        );
    }
    let condition = pose_error.map_or(String::new(), |pe| format!(", pose error {pe} cm only"));
    println!("A = {da}, B = {db}; pairs matched by object, views, pose error, estimator and trial; trials from {first} on{condition}");
    for st in strategies {
        let pairs: Vec<(&Row, &Row)> = ra
            .iter()
            .filter(|r| r["strategy"] == st && from(r))
            .filter_map(|r| b_of.get(&key(r)).map(|b| (r, *b)))
            .collect();
        if pairs.is_empty() {
            continue;
        }
        let ok = |r: &Row| r["success"] == "true";
        let n = pairs.len();
        let (sa, sb) = (
            pairs.iter().filter(|p| ok(p.0)).count(),
            pairs.iter().filter(|p| ok(p.1)).count(),
        );
        let b = pairs.iter().filter(|p| ok(p.0) && !ok(p.1)).count();
        let c = pairs.iter().filter(|p| !ok(p.0) && ok(p.1)).count();
        let (d, lo, hi) = paired_proportion_diff_ci95(n, b, c);
        let it = |r: &Row| r["iterations"].parse::<f64>().unwrap_or(f64::NAN);
        let (ia, ib): (Vec<f64>, Vec<f64>) = pairs.iter().map(|p| (it(p.0), it(p.1))).unzip();
        let s = sign_test(&ia, &ib);
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        println!(
            "{st}: success A {sa}/{n}, B {sb}/{n}; discordant {b} vs {c}, {:+.0} pp [{:+.0}, {:+.0}], McNemar p = {:.4}; mean iterations A {:.2}, B {:.2}, sign test {}",
            d * 100.0,
            lo * 100.0,
            hi * 100.0,
            mcnemar_exact(b, c),
            mean(&ia),
            mean(&ib),
            p_is(s.p_value)
        );
        let mut objects: Vec<&str> = pairs.iter().map(|p| p.0["object"].as_str()).collect();
        objects.dedup();
        for o in objects {
            let of: Vec<&(&Row, &Row)> = pairs.iter().filter(|p| p.0["object"] == o).collect();
            println!(
                "  {o}: A {}/{n}, B {}/{n}",
                of.iter().filter(|p| ok(p.0)).count(),
                of.iter().filter(|p| ok(p.1)).count(),
                n = of.len()
            );
        }
    }
    Ok(())
}
