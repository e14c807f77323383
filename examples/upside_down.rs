//! Upside-down estimates of a box-shaped object from one view, before and
//! after the table constraint ([`spamplan::bench::grasp::upside_down`]): the
//! bench's one-view scenarios (`--seed 1`, exact calibration).
//!
//! `cargo run --release --example upside_down -- [OBJECT] [TRIALS]`
//! (defaults cereal_box, 20). Prints markdown.

use std::path::Path;

use anyhow::Result;
use spamplan::bench::grasp::upside_down::{one_view_trials, Trial, Verdict};

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("cereal_box", |s| s.as_str()).to_string();
    let trials: usize = a.get(2).map_or(Ok(20), |s| s.parse())?;
    let done = one_view_trials(&name, Path::new("mjcf"), 1, trials)?;
    let n = done.len();
    let row = |label: &str, of: &dyn Fn(&Trial) -> Verdict| {
        let count = |f: &dyn Fn(&Verdict) -> bool| done.iter().filter(|t| f(&of(t))).count();
        let mut e: Vec<f64> = done.iter().map(|t| of(t).error_m).collect();
        e.sort_by(f64::total_cmp);
        let median = e.get(e.len() / 2).copied().unwrap_or(f64::NAN);
        println!(
            "| {label} | {}/{n} | {}/{n} | {:.1} mm |",
            count(&|v| v.upside_down),
            count(&|v| v.sunk),
            1e3 * median
        );
    };
    println!(
        "# Upside-down estimates of {name}: one view, before and after the table constraint\n"
    );
    println!(
        "`cargo run --release --example upside_down -- {name} {trials}`: {n} of {trials} one-view trials perceived (the grasp bench's `--seed 1` scenarios, exact calibration), mean-shift + clustering.\n"
    );
    println!("| belief | upside down | sunk > 1 cm into the table | median linear error (modulo symmetry) |");
    println!("|---|---|---|---|");
    row("as fitted", &|t| t.fitted);
    row("at rest on the table (the bench's)", &|t| t.at_rest);
    Ok(())
}
