//! Upside-down estimates of an object from one view, before and after the
//! table constraint ([`crate::belief::table`]): the grasp bench's one-view
//! scenarios (exact calibration), each estimated twice with mean-shift +
//! clustering (§7.3.1), from the surflet-pair belief as fitted and from the
//! same belief put at rest on the table (what every trial uses). An
//! estimate is upside down when its object-frame vertical points below the
//! horizon, and sunk when its lowest model point is more than 1 cm below the
//! table's rest height.

use std::path::Path;

use anyhow::Result;
use nalgebra::{Isometry3, Vector3};
use rayon::prelude::*;

use crate::bench::grasp::{model_seed, trial_seed};
use crate::perception::estimate::{estimate, Estimator};
use crate::perception::model::ObjectModel;
use crate::perception::pipeline::perceive;
use crate::seed::stream;

/// How one estimate sits against the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The object's vertical points below the horizon.
    pub upside_down: bool,
    /// The lowest model point is more than 1 cm below the table's rest height.
    pub sunk: bool,
    /// Linear error modulo the object's symmetries (m).
    pub error_m: f64,
}

/// One perceived trial: the estimate from the belief as fitted, then from
/// the belief at rest on the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trial {
    pub fitted: Verdict,
    pub at_rest: Verdict,
}

/// The first `trials` one-view scenarios of `object` for bench seed `seed`
/// (trials whose perception fails are left out).
pub fn one_view_trials(object: &str, mjcf: &Path, seed: u64, trials: usize) -> Result<Vec<Trial>> {
    let m = ObjectModel::new(object, mjcf, model_seed(seed, object))?;
    let up = m.rest.orientation.inverse() * Vector3::z();
    let judge = |pose: &Isometry3<f64>, truth: &Isometry3<f64>| Verdict {
        upside_down: (pose.rotation * up).z < 0.0,
        sunk: m.rest.lowest_at(pose) < m.rest.lowest - 0.01,
        error_m: m.error(pose, truth).trans,
    };
    let rows: Vec<Option<Trial>> = (0..trials)
        .into_par_iter()
        .map(|t| {
            let trial = trial_seed(seed, object, 1, t);
            let p = perceive(&m, 1, trial).ok()?;
            let fitted = m.table.belief_with(
                &p.query,
                trial.wrapping_add(stream::SCENARIO_FITTING),
                &m.params.fitting,
            );
            let est = |b| estimate(b, Estimator::MeanShiftClustering, &m.params.estimate);
            Some(Trial {
                fitted: judge(&est(&fitted)?.pose, &p.truth),
                at_rest: judge(&est(&p.belief)?.pose, &p.truth),
            })
        })
        .collect();
    Ok(rows.into_iter().flatten().collect())
}
