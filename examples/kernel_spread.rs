//! The resampling kernel's rotational spread on the bench's perceived
//! beliefs: for each scenario (1 view at the given calibration error), the
//! belief's weighted rotation spread about its heaviest particle and the
//! kernel's rotation σ (largest axis) that `belief::update` would apply.
//!
//! `cargo run --release --example kernel_spread -- OBJECT TRIALS CM`

use anyhow::Result;
use spamplan::belief::kernel::regularised_kernel;
use spamplan::belief::update::UpdateParams;
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::perception::calibration::Calibration;
use std::path::Path;

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("jug", |s| s.as_str());
    let trials: usize = a.get(2).map_or(Ok(6), |s| s.parse())?;
    let cm: f64 = a.get(3).map_or(Ok(6.0), |s| s.parse())?;
    let m = ObjectModel::new(name, Path::new("mjcf"), model_seed(1, name))?;
    let calibration = Calibration::new(cm);
    for t in 0..trials {
        let seed = trial_seed(1, name, 1, t);
        let s = Scenario::perceive_with(&m, Some(1), &calibration, seed)?;
        let k = regularised_kernel(&s.belief, &UpdateParams::default().kernel());
        let rot_sigma = (k.rot * k.rot.transpose())
            .symmetric_eigenvalues()
            .max()
            .sqrt();
        let pos_sigma = (k.pos * k.pos.transpose())
            .symmetric_eigenvalues()
            .max()
            .sqrt();
        let best = s.belief.best().unwrap().pose;
        let mut angles: Vec<f64> = s
            .belief
            .particles
            .iter()
            .map(|p| p.pose.rotation.angle_to(&best.rotation).to_degrees())
            .collect();
        angles.sort_by(f64::total_cmp);
        let truth_angle = s.truth.rotation.angle_to(&best.rotation).to_degrees();
        println!(
            "{name} trial {t}: particle angle to best median {:.1}° p90 {:.1}°; kernel σ rot {:.1}° pos {:.1} mm, shrink a {:.3}; truth {:.1}° from best",
            angles[angles.len() / 2],
            angles[angles.len() * 9 / 10],
            rot_sigma.to_degrees(),
            pos_sigma * 1e3,
            k.shrink.map_or(1.0, |s| s.a),
            truth_angle
        );
    }
    Ok(())
}
