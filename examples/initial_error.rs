//! Where a trial's initial estimate error comes from, at one calibration
//! condition: the calibration draw's displacement of the object, the fitted
//! estimate with an exact calibration, that estimate moved by the draw, and
//! the estimate of the belief the robot holds. Same trial seeds as the bench.
//!
//! `cargo run --release --example initial_error -- [pose_error_cm] [trials] [views] [objects…]`

use rayon::prelude::*;
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::perception::calibration::Calibration;
use spamplan::perception::camera::geoms_centre;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[v.len() / 2]
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let pe: f64 = args.first().map_or(Ok(6.0), |s| s.parse())?;
    let trials: usize = args.get(1).map_or(Ok(20), |s| s.parse())?;
    let views: usize = args.get(2).map_or(Ok(1), |s| s.parse())?;
    let objects: Vec<String> = if args.len() > 3 {
        args[3..].to_vec()
    } else {
        ["jug", "coke_bottle", "stapler", "spray_bottle"]
            .map(String::from)
            .to_vec()
    };
    let mjcf = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"));
    let cal = Calibration::new(pe);
    println!(
        "object,trial,calibration_cm,fit_exact_cm,fit_moved_cm,belief_estimate_cm,truth_in_belief"
    );
    for name in &objects {
        let m = ObjectModel::new(name, mjcf, model_seed(1, name))?;
        let rows: Vec<_> = (0..trials)
            .into_par_iter()
            .filter_map(|t| {
                let seed = trial_seed(1, name, views, t);
                let s0 =
                    Scenario::perceive_with(&m, Some(views), &Calibration::exact(), seed).ok()?;
                let s = Scenario::perceive_with(&m, Some(views), &cal, seed).ok()?;
                let c = s.truth * geoms_centre(&s.world);
                let cal_cm = (s.calibration_error * c - c).norm() * 100.0;
                let e0 = s.hypotheses.poses[0];
                let fit0 = s0.hypotheses.poses[0];
                let moved = s.calibration_error * fit0;
                Some((
                    t,
                    cal_cm,
                    s.error(&fit0, &s.truth).trans * 100.0,
                    s.error(&moved, &s.truth).trans * 100.0,
                    s.error(&e0, &s.truth).trans * 100.0,
                    s.truth_in_belief,
                ))
            })
            .collect();
        for r in &rows {
            println!(
                "{name},{},{:.2},{:.2},{:.2},{:.2},{}",
                r.0, r.1, r.2, r.3, r.4, r.5
            );
        }
        eprintln!(
            "{name}: {} trials; median calibration {:.1} cm, fit (exact) {:.1} cm, fit moved {:.1} cm, belief estimate {:.1} cm; truth in belief {}/{}",
            rows.len(),
            median(rows.iter().map(|r| r.1).collect()),
            median(rows.iter().map(|r| r.2).collect()),
            median(rows.iter().map(|r| r.3).collect()),
            median(rows.iter().map(|r| r.4).collect()),
            rows.iter().filter(|r| r.5).count(),
            rows.len()
        );
    }
    Ok(())
}
