//! Upside-down estimates of a box-shaped object from one view, before and
//! after the table constraint (`belief::table`): the bench's one-view
//! scenarios (`--seed 1`, exact calibration), each estimated twice with
//! mean-shift + clustering, from the surflet-pair belief as fitted and from
//! the same belief put at rest on the table (what every trial uses). An
//! estimate is upside down when its object-frame vertical points below the
//! horizon, and sunk when its lowest model point is more than 1 cm below the
//! table's rest height.
//!
//! `cargo run --release --example upside_down -- [OBJECT] [TRIALS]`
//! (defaults cereal_box, 20). Prints markdown.

use std::path::Path;

use anyhow::Result;
use nalgebra::Vector3;
use rayon::prelude::*;
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::perception::estimate::estimate;
use spamplan::perception::model::ObjectModel;
use spamplan::perception::pipeline::perceive;
use spamplan::perception::Estimator;
use spamplan::seed::stream;

/// Upside down, sunk, and the symmetric linear error (m) of one estimate.
type Verdict = (bool, bool, f64);

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("cereal_box", |s| s.as_str()).to_string();
    let trials: usize = a.get(2).map_or(Ok(20), |s| s.parse())?;
    let m = ObjectModel::new(&name, Path::new("mjcf"), model_seed(1, &name))?;
    let up = m.rest.orientation.inverse() * Vector3::z();
    let judge = |pose: &nalgebra::Isometry3<f64>, truth: &nalgebra::Isometry3<f64>| -> Verdict {
        (
            (pose.rotation * up).z < 0.0,
            m.rest.lowest_at(pose) < m.rest.lowest - 0.01,
            m.error(pose, truth).trans,
        )
    };
    let rows: Vec<Option<(Verdict, Verdict)>> = (0..trials)
        .into_par_iter()
        .map(|t| {
            let seed = trial_seed(1, &name, 1, t);
            let p = perceive(&m, 1, seed).ok()?;
            let fitted = m.table.belief_with(
                &p.query,
                seed.wrapping_add(stream::SCENARIO_FITTING),
                &m.params.fitting,
            );
            let est = |b| estimate(b, Estimator::MeanShiftClustering, &m.params.estimate);
            let before = est(&fitted)?.pose;
            let after = est(&p.belief)?.pose;
            Some((judge(&before, &p.truth), judge(&after, &p.truth)))
        })
        .collect();
    let done: Vec<(Verdict, Verdict)> = rows.iter().flatten().copied().collect();
    let n = done.len();
    let count = |f: &dyn Fn(&(Verdict, Verdict)) -> bool| done.iter().filter(|r| f(r)).count();
    let median = |f: &dyn Fn(&(Verdict, Verdict)) -> f64| {
        let mut v: Vec<f64> = done.iter().map(f).collect();
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            f64::NAN
        } else {
            v[v.len() / 2]
        }
    };
    println!(
        "# Upside-down estimates of {name}: one view, before and after the table constraint\n"
    );
    println!(
        "`cargo run --release --example upside_down -- {name} {trials}`: {n} of {trials} one-view trials perceived (the grasp bench's `--seed 1` scenarios, exact calibration), mean-shift + clustering.\n"
    );
    println!("| belief | upside down | sunk > 1 cm into the table | median linear error (modulo symmetry) |");
    println!("|---|---|---|---|");
    println!(
        "| as fitted | {}/{n} | {}/{n} | {:.1} mm |",
        count(&|r| r.0 .0),
        count(&|r| r.0 .1),
        1e3 * median(&|r| r.0 .2)
    );
    println!(
        "| at rest on the table (the bench's) | {}/{n} | {}/{n} | {:.1} mm |",
        count(&|r| r.1 .0),
        count(&|r| r.1 .1),
        1e3 * median(&|r| r.1 .2)
    );
    Ok(())
}
