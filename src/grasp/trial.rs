//! One grasp trial = one perceived scenario (object at a random stable pose,
//! `views` random query views, the belief) on which every requested strategy
//! runs from the same belief and ground truth, so the strategies are
//! compared on identical cases (§7.4.2).

use anyhow::Result;

use crate::grasp::episode::run_strategy_observed;
use crate::grasp::scenario::{ObjectModel, Scenario};
use crate::grasp::strategy::{Iteration, Strategy, StrategyOutcome, StrategyParams};
use crate::perception::calibration::Calibration;
use crate::perception::estimate::Estimator;

/// What a trial's perception is run under: the query views (None = perfect
/// perception), the camera's calibration error, and the pose estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrialCondition {
    pub views: Option<usize>,
    pub calibration: Calibration,
    pub estimator: Estimator,
}

/// What one trial measured.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspTrial {
    pub object: String,
    /// Query views (0 = perfect perception).
    pub views: usize,
    pub seed: u64,
    /// Share of the model the query covers (0..1).
    pub coverage: f64,
    /// The calibration condition: median pose error (cm).
    pub pose_error_cm: f64,
    pub estimator: Estimator,
    /// The truth is a plausible member of the initial belief.
    pub truth_in_belief: bool,
    pub outcomes: Vec<StrategyOutcome>,
}

/// Perceives the scenario of `seed` and runs `strategies` on it in order;
/// `observer(strategy, iteration)` sees every iteration as it ends.
pub fn run_trial(
    model: &ObjectModel,
    condition: &TrialCondition,
    seed: u64,
    strategies: &[Strategy],
    params: &StrategyParams,
    observer: &mut dyn FnMut(Strategy, &Iteration),
) -> Result<(Scenario, GraspTrial)> {
    let c = condition;
    let s = Scenario::perceive_by(model, c.views, &c.calibration, c.estimator, seed)?;
    let outcomes = strategies
        .iter()
        .map(|&st| run_strategy_observed(&s, st, params, seed, &mut |it| observer(st, it)))
        .collect();
    let trial = GraspTrial {
        object: model.spec.name.clone(),
        views: c.views.unwrap_or(0),
        seed,
        coverage: s.coverage,
        pose_error_cm: c.calibration.pose_error_cm,
        estimator: c.estimator,
        truth_in_belief: s.truth_in_belief,
        outcomes,
    };
    Ok((s, trial))
}
