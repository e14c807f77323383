//! How much of MYCROFT's belief sits at the target grasp, before the first
//! plan and after the last contact update, on the grasp bench's 6 cm
//! scenarios (1 view, `--seed 1`): the ceiling any estimate of that belief
//! has. For every trial: the belief's mass whose target grasp lies within the
//! success tolerance (2 cm, 10°; [`grasp_error`]) of the target grasp on the
//! true object, the spread of the particles' positions along the object's own
//! axes (the truth's frame), and the share whose heading is within 10° of the
//! truth's. A belief that contains the truth but spreads along an axis the
//! contacts cannot measure leaves little mass at the target grasp, whichever
//! particle or mean the estimate picks. Beside it, whether the target grasp
//! at three estimates of the last belief is within tolerance: the
//! strategy's, the particles' mean and their mean-shift mode alone.
//!
//! `cargo run --release --example posterior_spread -- OBJECTS TRIALS CM [KERNEL]`
//! (defaults jug,coke_bottle,stapler,spray_bottle, 10, 6). KERNEL is the
//! update kernel's bandwidth: `silverman` (the default), `delta=0.98` (a
//! Liu–West discount factor on both blocks) or `rot-delta=0.98` (on the
//! rotation block only), optionally with `,mode=30` (a kernel per heading
//! mode); `moves=5` runs resample-move (the strategies' default) instead
//! of the sequential filter.

#[path = "common/sequential.rs"]
mod sequential;
use sequential::sequential_defaults;
use std::path::Path;

use anyhow::Result;
use nalgebra::{Isometry3, Vector3};
use rayon::prelude::*;
use spamplan::belief::kernel::Bandwidth;
use spamplan::belief::{Belief, Particle};
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::bench::stats::median;
use spamplan::geometry::se3::weighted_mean;
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::scoring::{converged, grasp_error};
use spamplan::grasp::strategy::BeliefSnapshot;
use spamplan::grasp::strategy::{Strategy, StrategyParams};
use spamplan::perception::calibration::Calibration;
use spamplan::perception::estimate::{estimate, Estimator};
use spamplan::perception::params::EstimateParams;
use spamplan::perception::truth::relative_yaw_deg;

/// What one belief says about the truth.
struct Shape {
    /// Weight whose target grasp is within tolerance of the true one.
    at_target: f64,
    /// Weighted std of the positions along the truth's x, y, z axes (cm).
    std_cm: Vector3<f64>,
    /// Weight whose heading is within 10° of the truth's.
    heading: f64,
}

fn shape(s: &Scenario, belief: &Belief, truth: &Isometry3<f64>) -> Shape {
    // positions in the truth's axes: their covariance's diagonal
    let (_, cov) = belief
        .moments(|p| truth.rotation.inverse() * p.pose.translation.vector)
        .unwrap_or_default();
    let total: f64 = belief.particles.iter().map(|p| p.weight).sum();
    let share = |keep: &dyn Fn(&Isometry3<f64>) -> bool| -> f64 {
        belief
            .particles
            .iter()
            .filter(|p| keep(&p.pose))
            .map(|p| p.weight)
            .sum::<f64>()
            / total
    };
    Shape {
        at_target: share(&|p| {
            let (lin, deg) = grasp_error(s, p, truth);
            converged(lin, deg)
        }),
        std_cm: cov.diagonal().map(f64::sqrt) * 100.0,
        heading: share(&|p| relative_yaw_deg(&p.rotation, &truth.rotation).abs() <= 10.0),
    }
}

/// One trial: the thesis's success, the contact updates, and the belief
/// before the first plan and after the last update.
struct Trial {
    success: bool,
    updates: usize,
    first: Shape,
    last: Shape,
    /// Whether the target grasp at three estimates of the last belief lies
    /// within tolerance: the strategy's, the belief's mean, the mean-shift mode.
    estimates: [bool; 3],
}

/// Whether the target grasp at the strategy's estimate after update `b`, at
/// the mean of its particles and at their mean-shift mode (of `belief`,
/// the update's particles) lies within the success tolerance of the target
/// grasp on the truth.
fn estimates(s: &Scenario, b: &BeliefSnapshot, belief: &Belief) -> [bool; 3] {
    let mean = weighted_mean(
        b.after.iter().map(|&p| (p, 1.0)),
        &b.estimate_after.rotation,
    )
    .unwrap_or(b.estimate_after);
    let mode = estimate(belief, Estimator::MeanShift, &EstimateParams::default())
        .map_or(b.estimate_after, |e| e.pose);
    [b.estimate_after, mean, mode].map(|e| {
        let (lin, deg) = grasp_error(s, &e, &b.truth);
        converged(lin, deg)
    })
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let objects = a
        .get(1)
        .map_or("jug,coke_bottle,stapler,spray_bottle", |s| s.as_str());
    let trials: usize = a.get(2).map_or(Ok(10), |s| s.parse())?;
    let cm: f64 = a.get(3).map_or(Ok(6.0), |s| s.parse())?;
    let calibration = Calibration::new(cm);
    let mut params = StrategyParams {
        keep_beliefs: true,
        ..sequential_defaults()
    };
    if let Some(k) = a.get(4) {
        for part in k.split(',') {
            match part.split_once('=') {
                None if part == "silverman" => {}
                Some(("delta", d)) => {
                    let b = Bandwidth::Discount(d.parse()?);
                    (
                        params.update.kernel_bandwidth,
                        params.update.kernel_bandwidth_rot,
                    ) = (b, b);
                }
                Some(("rot-delta", d)) => {
                    params.update.kernel_bandwidth_rot = Bandwidth::Discount(d.parse()?);
                }
                Some(("mode", d)) => params.update.kernel_mode_deg = d.parse()?,
                Some(("moves", k)) => params.update.moves = k.parse()?,
                _ => anyhow::bail!(
                    "kernel: `{part}` is not silverman, delta=D, rot-delta=D, mode=DEG or moves=K"
                ),
            }
        }
        println!(
            "`cargo run --release --example posterior_spread -- {} {trials} {cm} {k}`: the update's kernel with bandwidth {:?} on position and {:?} on rotation, mode {}°, {} resample-move sweeps (0: the sequential filter).\n",
            objects,
            params.update.kernel_bandwidth,
            params.update.kernel_bandwidth_rot,
            params.update.kernel_mode_deg,
            params.update.moves
        );
    }
    println!(
        "MYCROFT, 1 view, {cm} cm, trials 0–{}: per object the median over trials of the belief's",
        trials.saturating_sub(1)
    );
    println!(
        "mass at the target grasp (2 cm / 10°), its position spread along the object's x, y, z"
    );
    println!("axes and its mass within 10° of the true heading; first before the first plan, then");
    println!("after the last contact update (trials without an update keep the first).\n");
    println!("| object | success | updates | at target: first → last | last estimate at target: strategy's, mean, mean-shift | std x, y, z (cm): first → last | heading ±10°: first → last |");
    println!("|---|---|---|---|---|---|---|");
    for name in objects.split(',') {
        let mut m = ObjectModel::new(name, Path::new("mjcf"), model_seed(1, name))?;
        // the finger test's holding fingers, measured as the bench measures them
        if let Some(r) = holding::prepare(&mut m, &params, model_seed(1, name)) {
            eprintln!("{}", holding::report(name, &r));
        }
        let symmetric = m.symmetry.is_some();
        let rows: Vec<Trial> = (0..trials)
            .into_par_iter()
            .filter_map(|t| {
                let seed = trial_seed(1, name, 1, t);
                let s = Scenario::perceive_with(&m, Some(1), &calibration, seed).ok()?;
                let first = shape(&s, &s.belief, &s.truth);
                let o = run_strategy(&s, Strategy::MYCROFT, &params, seed);
                let updates: Vec<_> = o
                    .iterations
                    .iter()
                    .filter_map(|i| i.snapshot.as_ref())
                    .collect();
                let (last, estimates) = match updates.last() {
                    Some(b) => {
                        // the resampled belief: equal weights
                        let after = Belief::new(
                            b.after
                                .iter()
                                .map(|&pose| Particle { pose, weight: 1.0 })
                                .collect(),
                        );
                        (shape(&s, &after, &b.truth), estimates(&s, b, &after))
                    }
                    None => {
                        let e = o.converged();
                        (shape(&s, &s.belief, &s.truth), [e, e, e])
                    }
                };
                Some(Trial {
                    success: o.thesis_success(),
                    updates: updates.len(),
                    first,
                    last,
                    estimates,
                })
            })
            .collect();
        let med =
            |f: &dyn Fn(&Trial) -> f64| median(rows.iter().map(f).collect()).unwrap_or(f64::NAN);
        let within = |k: usize| rows.iter().filter(|r| r.estimates[k]).count();
        println!(
            "| {name} | {}/{} | {} | {:.0} % → {:.0} % | {}, {}, {} | {:.1}, {:.1}, {:.1} → {:.1}, {:.1}, {:.1} | {} |",
            rows.iter().filter(|r| r.success).count(),
            rows.len(),
            rows.iter().map(|r| r.updates).sum::<usize>(),
            100.0 * med(&|r| r.first.at_target),
            100.0 * med(&|r| r.last.at_target),
            within(0),
            within(1),
            within(2),
            med(&|r| r.first.std_cm.x),
            med(&|r| r.first.std_cm.y),
            med(&|r| r.first.std_cm.z),
            med(&|r| r.last.std_cm.x),
            med(&|r| r.last.std_cm.y),
            med(&|r| r.last.std_cm.z),
            if symmetric {
                "– (a solid of revolution)".to_string()
            } else {
                format!(
                    "{:.0} % → {:.0} %",
                    100.0 * med(&|r| r.first.heading),
                    100.0 * med(&|r| r.last.heading)
                )
            },
        );
    }
    Ok(())
}
