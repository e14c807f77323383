//! Fits the contact observation model to the simulated hand's detector.
//!
//! Runs MYCROFT at the 6 cm condition (1 view) on scenarios the bench never
//! uses (trial indices from 1000 on, `--seed 1`), with the fingertip model
//! in the update (the data the committed fit was made on), and at every contact
//! observation records, for each finger, whether the detector read contact
//! (y) and, against the *true* object pose and the robot's model cloud:
//! - the finger's gap, the least distance from its link spheres to the cloud
//!   minus the sphere's radius (the finger-link model);
//! - the fingertip pad's distance to the nearest cloud point and whether that
//!   point faces the pad (§6.4.1's fingertip model).
//!
//! It prints the detection rate per gap band and, for each model, the
//! log-likelihood of the readings under the current parameters and the
//! maximum-likelihood point of a grid over (η, λ, d_max), each reading's
//! probability clamped to [ε, 1 − ε] as in the update.
//!
//! `cargo run --release --example contact_model_fit -- [TRIALS_PER_OBJECT]`
//! (default 24; 4 objects, about 4 minutes on 2 cores).

#[path = "common/sequential.rs"]
mod sequential;
use sequential::sequential_defaults;
use std::path::Path;

use anyhow::Result;
use nalgebra::Vector3;
use rayon::prelude::*;
use spamplan::belief::observation::{
    ContactModel, ObservationModel, ObservationParams, CONTACT_OBSERVATION,
    FITTED_FINGER_OBSERVATION,
};
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::{Strategy, StrategyParams};
use spamplan::perception::calibration::Calibration;

const OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];
/// First trial index: the bench's trials are 0..trials, far below.
const FIRST_TRIAL: usize = 1000;

/// One finger at one observation.
#[derive(Clone, Copy)]
struct Reading {
    y: bool,
    /// Finger-link gap (m).
    gap: f64,
    /// Pad to nearest cloud point (m), and whether that point faces the pad.
    tip: f64,
    facing: bool,
}

/// Σ ln Pr(y) over `readings` for the finger-link (`links`) or fingertip model.
fn log_likelihood(readings: &[Reading], p: &ObservationParams, links: bool, eps: f64) -> f64 {
    readings
        .iter()
        .map(|r| {
            let hit = if links {
                p.hit_probability(r.gap)
            } else if r.facing {
                p.hit_probability(r.tip)
            } else {
                0.0
            };
            let pr = if r.y { hit } else { 1.0 - hit };
            pr.clamp(eps, 1.0 - eps).ln()
        })
        .sum()
}

/// The grid's maximum-likelihood parameters and their log-likelihood.
fn fit(readings: &[Reading], links: bool, eps: f64) -> (ObservationParams, f64) {
    let etas = [
        0.3, 0.4, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0,
    ];
    let lambdas = [0.0, 20.0, 50.0, 100.0, 200.0, 300.0, 500.0, 800.0, 1200.0];
    let d_maxes = [0.003, 0.005, 0.01, 0.015, 0.02, 0.03];
    let mut best = (CONTACT_OBSERVATION, f64::NEG_INFINITY);
    for &eta in &etas {
        for &lambda in &lambdas {
            for &d_max in &d_maxes {
                let p = ObservationParams { eta, lambda, d_max };
                let l = log_likelihood(readings, &p, links, eps);
                if l > best.1 {
                    best = (p, l);
                }
            }
        }
    }
    best
}

fn main() -> Result<()> {
    let trials: usize = std::env::args().nth(1).map_or(Ok(24), |s| s.parse())?;
    let calibration = Calibration::new(6.0);
    let params = StrategyParams {
        keep_beliefs: true,
        ..sequential_defaults()
            .with_contact_model(ContactModel::Fingertip)
            .with_information_model(ContactModel::Fingertip)
    };
    let mut readings = Vec::new();
    for name in OBJECTS {
        let m = ObjectModel::new(name, Path::new("mjcf"), model_seed(1, name))?;
        let om = ObservationModel::new(m.cloud.clone(), params.observation)?;
        let per_trial: Vec<Vec<Reading>> = (FIRST_TRIAL..FIRST_TRIAL + trials)
            .into_par_iter()
            .map(|t| {
                let seed = trial_seed(1, name, 1, t);
                let Ok(s) = Scenario::perceive_with(&m, Some(1), &calibration, seed) else {
                    return Vec::new();
                };
                let o = run_strategy(&s, Strategy::MYCROFT, &params, seed);
                let mut out = Vec::new();
                for b in o
                    .iterations
                    .iter()
                    .filter(|i| i.updated)
                    .filter_map(|i| i.snapshot.as_ref())
                {
                    for (j, f) in b.fingers.iter().enumerate() {
                        let (Some(tip), Some(&y)) = (b.tips.get(j), b.contact.get(j)) else {
                            continue;
                        };
                        let q = b
                            .truth
                            .inverse_transform_point(&tip.translation.vector.into());
                        let (i, d) = m.cloud.nearest(&q);
                        let pad = b.truth.rotation.inverse() * (tip.rotation * Vector3::z());
                        out.push(Reading {
                            y,
                            gap: om.finger_gap(f, &b.truth).0,
                            tip: d,
                            facing: pad.dot(&m.cloud.normals()[i]) < 0.0,
                        });
                    }
                }
                out
            })
            .collect();
        let n: usize = per_trial.iter().map(Vec::len).sum();
        eprintln!("{name}: {trials} trials, {n} finger readings");
        readings.extend(per_trial.into_iter().flatten());
    }
    let eps = params.update.epsilon;
    let hits = readings.iter().filter(|r| r.y).count();
    println!(
        "{} finger readings at contact observations, {hits} read contact ({} objects × {trials} MYCROFT runs at 6 cm, trials {FIRST_TRIAL}..)",
        readings.len(),
        OBJECTS.len()
    );
    println!("\n| finger gap to the true object | readings | read contact |");
    println!("|---|---|---|");
    let bands = [
        (f64::NEG_INFINITY, 0.0, "< 0 (inside the model)"),
        (0.0, 0.001, "0–1 mm"),
        (0.001, 0.003, "1–3 mm"),
        (0.003, 0.005, "3–5 mm"),
        (0.005, 0.01, "5–10 mm"),
        (0.01, 0.02, "1–2 cm"),
        (0.02, 0.03, "2–3 cm"),
        (0.03, f64::INFINITY, "≥ 3 cm"),
    ];
    for (lo, hi, label) in bands {
        let band: Vec<&Reading> = readings
            .iter()
            .filter(|r| r.gap >= lo && r.gap < hi)
            .collect();
        let y = band.iter().filter(|r| r.y).count();
        let rate = if band.is_empty() {
            String::new()
        } else {
            format!(" ({:.0} %)", 100.0 * y as f64 / band.len() as f64)
        };
        println!("| {label} | {} | {y}{rate} |", band.len());
    }
    let text = |p: &ObservationParams| {
        format!(
            "η = {}, λ = {} /m, d_max = {} cm",
            p.eta,
            p.lambda,
            p.d_max * 100.0
        )
    };
    println!("\n| model | parameters | log-likelihood |");
    println!("|---|---|---|");
    for (label, links) in [("fingertip pad (§6.4.1)", false), ("finger links", true)] {
        let current = log_likelihood(&readings, &CONTACT_OBSERVATION, links, eps);
        println!(
            "| {label} | {} (the default) | {current:.1} |",
            text(&CONTACT_OBSERVATION)
        );
        let (p, l) = fit(&readings, links, eps);
        println!("| {label} | {} (grid maximum) | {l:.1} |", text(&p));
    }
    let committed = log_likelihood(&readings, &FITTED_FINGER_OBSERVATION, true, eps);
    println!(
        "| finger links | {} (`FITTED_FINGER_OBSERVATION`) | {committed:.1} |",
        text(&FITTED_FINGER_OBSERVATION)
    );
    Ok(())
}
