//! Bench CSV rows as column → text maps, for the examples that read a
//! results directory.

use std::collections::BTreeMap;

use anyhow::{Context, Result};

/// One CSV row: column name → cell.
pub type Row = BTreeMap<String, String>;

/// Every row of the CSV at `path`.
pub fn read(path: &str) -> Result<Vec<Row>> {
    let mut r = csv::Reader::from_path(path).with_context(|| path.to_string())?;
    r.deserialize().map(|x| x.map_err(Into::into)).collect()
}

/// Column `k` of `r` as a number (NaN when absent or empty).
pub fn num(r: &Row, k: &str) -> f64 {
    r.get(k).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
}

/// The bench's median ([`spamplan::bench::stats::median`]; NaN for none).
pub fn median(v: Vec<f64>) -> f64 {
    spamplan::bench::stats::median(v).unwrap_or(f64::NAN)
}

/// A run's identity in the iteration CSV: object, views, pose error,
/// estimator, trial, strategy.
pub fn run_key(r: &Row) -> [String; 6] {
    [
        "object",
        "views",
        "pose_error_cm",
        "estimator",
        "trial",
        "strategy",
    ]
    .map(|k| r[k].clone())
}
