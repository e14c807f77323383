//! Where MYCROFT's heading error comes from, update by update, on the grasp
//! bench's scenarios (1 view, `--seed 1`): for each contact update, the
//! estimate's rotation error before and after, and the share of the belief's
//! particles (after resampling, equal weights) within 15° of the truth's
//! rotation and within 15° of the new estimate's. A share near the truth that
//! falls means the update moves the belief away from the truth; one that
//! stays while the estimate's error grows means the estimate picks another
//! mode.
//!
//! MODEL is the contact model of both steps: `links` (the strategies'
//! default) or `fingertip`.
//!
//! `cargo run --release --example heading_drift -- OBJECT TRIALS CM MODEL`
//! (defaults jug, 10, 6, links).

#[path = "common/sequential.rs"]
mod sequential;
use sequential::sequential_defaults;
use std::path::Path;

use anyhow::Result;
use nalgebra::Isometry3;
use rayon::prelude::*;
use spamplan::belief::observation::ContactModel;
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::{Strategy, StrategyParams};
use spamplan::perception::calibration::Calibration;

/// Share of `poses` whose rotation is within `deg` of `reference`'s.
fn share_within(poses: &[Isometry3<f64>], reference: &Isometry3<f64>, deg: f64) -> f64 {
    let n = poses
        .iter()
        .filter(|p| p.rotation.angle_to(&reference.rotation).to_degrees() <= deg)
        .count();
    n as f64 / poses.len().max(1) as f64
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("jug", |s| s.as_str()).to_string();
    let trials: usize = a.get(2).map_or(Ok(10), |s| s.parse())?;
    let cm: f64 = a.get(3).map_or(Ok(6.0), |s| s.parse())?;
    let mut m = ObjectModel::new(&name, Path::new("mjcf"), model_seed(1, &name))?;
    let calibration = Calibration::new(cm);
    let model = match a.get(4).map_or("links", |s| s.as_str()) {
        "links" => ContactModel::FingerLinks,
        "fingertip" => ContactModel::Fingertip,
        other => anyhow::bail!("unknown contact model {other:?} (links or fingertip)"),
    };
    let params = StrategyParams {
        keep_beliefs: true,
        ..sequential_defaults()
            .with_contact_model(model)
            .with_information_model(model)
    };
    // the finger test's holding fingers, measured as the bench measures them
    if let Some(r) = holding::prepare(&mut m, &params, model_seed(1, &name)) {
        eprintln!("{}", holding::report(&name, &r));
    }
    let lines: Vec<Vec<String>> = (0..trials)
        .into_par_iter()
        .map(|t| {
            let seed = trial_seed(1, &name, 1, t);
            let Ok(s) = Scenario::perceive_with(&m, Some(1), &calibration, seed) else {
                return vec![format!("{name} trial {t}: no perception")];
            };
            let o = run_strategy(&s, Strategy::MYCROFT, &params, seed);
            let mut out = vec![format!(
                "{name} trial {t}: {} after {} iteration(s), initial {:.1} cm / {:.1}°, final {:.1} cm / {:.1}°; initial share near truth {:.0} %",
                o.status.name(),
                o.n_iterations(),
                o.initial_error.trans * 100.0,
                o.initial_error.rot_deg,
                o.final_error.trans * 100.0,
                o.final_error.rot_deg,
                100.0 * share_within(&s.belief.poses(), &s.truth, 15.0),
            )];
            for it in o.iterations.iter().filter(|i| i.updated) {
                let Some(b) = &it.snapshot else { continue };
                out.push(format!(
                    "  it {:>2}: rot error {:>5.1}° → {:>5.1}°, lin {:.1} → {:.1} cm; near truth {:>3.0} % → {:>3.0} %, near new estimate {:>3.0} %",
                    it.index,
                    it.error_before.rot_deg,
                    it.error_after.rot_deg,
                    it.error_before.trans * 100.0,
                    it.error_after.trans * 100.0,
                    100.0 * share_within(&b.before, &b.truth, 15.0),
                    100.0 * share_within(&b.after, &b.truth, 15.0),
                    100.0 * share_within(&b.after, &b.estimate_after, 15.0),
                ));
            }
            out
        })
        .collect();
    for l in lines.iter().flatten() {
        println!("{l}");
    }
    Ok(())
}
