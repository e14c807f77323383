//! A perceived grasping task (§7.4.2): the object model built once, then per
//! trial the object dropped at a random stable pose, a partial query cloud of
//! `views` random views, the surflet-pair belief, its estimate and the k = 5
//! planning hypotheses. Every random draw comes from the seeds given.
//!
//! A [`Scenario`] is one trial's world (object at the ground truth), belief
//! and hypotheses: the perception pipeline ([`crate::perception::pipeline`])
//! run on an [`ObjectModel`] built once per object and shared by every trial
//! of a sweep, plus the k = 5 planning hypotheses (§6.3.1).

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context as _, Result};
use nalgebra::{Isometry3, Unit, Vector3};
use rand_chacha::ChaCha8Rng;

use crate::belief::hypotheses::{Hypotheses, DEFAULT_K};
use crate::belief::prior::PosePrior;
use crate::belief::table::TableRest;
use crate::belief::{Belief, Particle};
use crate::geometry::CloudTree;
use crate::grasp::planning::cost::CostKind;
use crate::grasp::planning::planner::{plan_reach_to_grasp, PlanResult, PlannerParams};
use crate::perception::calibration::Calibration;
pub use crate::perception::model::ObjectModel;
use crate::perception::pipeline::{observe, place};
use crate::perception::symmetry::pose_error_modulo;
use crate::perception::{estimate, Cloud, EstimateParams, Estimator, PerceptionParams, PoseError};
use crate::world::grasp_world::GraspWorld;
use crate::world::object::ObjectSpec;

/// One perceived grasping task.
pub struct Scenario {
    pub world: GraspWorld,
    pub object: ObjectSpec,
    /// Ground-truth object pose (world).
    pub truth: Isometry3<f64>,
    /// Model cloud, object frame, with normals.
    pub model: Cloud,
    pub cloud: Arc<CloudTree>,
    /// The full particle belief (one particle at the truth for
    /// [`Scenario::truth_only`]), every particle at rest on the table.
    pub belief: Belief,
    /// The belief's perception prior as a density (None for perfect
    /// perception): the target of the resample-move step with the contacts.
    pub prior: Option<PosePrior>,
    /// The table constraint the belief keeps after every update.
    pub rest: TableRest,
    /// The k = 5 planning hypotheses (p¹ = estimate).
    pub hypotheses: Hypotheses,
    /// Query views and the share of the model they cover (0..1, at the cloud's
    /// coverage radius); 0 views = perfect perception.
    pub views: usize,
    pub coverage: f64,
    pub symmetry: Option<Unit<Vector3<f64>>>,
    /// The object's discrete symmetries ([`ObjectModel::turns`]).
    pub turns: Vec<Isometry3<f64>>,
    /// The calibration condition and its draw `E` (believed = E · true).
    pub calibration: Calibration,
    pub calibration_error: Isometry3<f64>,
    /// The truth is a plausible member of the belief: inside its 95 %
    /// position region or within [`PLAUSIBLE_RADIUS`] of a particle
    /// ([`truth_in_belief`]).
    pub truth_in_belief: bool,
    /// The estimator behind every estimate and hypothesis set of the trial,
    /// and its parameters.
    pub estimator: Estimator,
    pub estimate_params: EstimateParams,
}

impl Scenario {
    /// Perceives `object` (name or path) in a fresh world; `views` ≥ 1 query views.
    pub fn new(object: &str, mjcf: &Path, views: usize, seed: u64) -> Result<Scenario> {
        if views == 0 {
            bail!("--views must be at least 1");
        }
        let m = ObjectModel::new(object, mjcf, seed)?;
        Scenario::perceive(&m, Some(views), seed)
    }

    /// The same task with perfect perception: the model cloud and the true
    /// pose as the only hypothesis and the only particle (fast, for tests).
    pub fn truth_only(object: &str, mjcf: &Path, seed: u64) -> Result<Scenario> {
        let m = ObjectModel::new(object, mjcf, seed)?;
        Scenario::perceive(&m, None, seed)
    }

    /// One trial on a shared [`ObjectModel`]: the object dropped at a random
    /// stable pose from `seed`, then `views` random query views (None =
    /// perfect perception: one particle at the truth).
    pub fn perceive(m: &ObjectModel, views: Option<usize>, seed: u64) -> Result<Scenario> {
        Scenario::perceive_with(m, views, &Calibration::exact(), seed)
    }

    /// [`Scenario::perceive_with`] with the estimator `estimator` behind every
    /// estimate and hypothesis set of the trial (the belief does not depend on it).
    pub fn perceive_by(
        m: &ObjectModel,
        views: Option<usize>,
        calibration: &Calibration,
        estimator: Estimator,
        seed: u64,
    ) -> Result<Scenario> {
        let placed = place(m, seed)?;
        let base = Scenario {
            world: placed.world.clone(),
            object: m.spec.clone(),
            truth: placed.truth,
            model: m.model.clone(),
            cloud: m.cloud.clone(),
            belief: Belief::new(vec![Particle {
                pose: placed.truth,
                weight: 1.0,
            }]),
            prior: None,
            hypotheses: Hypotheses::from_poses(vec![placed.truth]),
            views: 0,
            coverage: 1.0,
            symmetry: m.symmetry,
            turns: m.turns.clone(),
            rest: m.rest.clone(),
            calibration: Calibration::exact(),
            calibration_error: Isometry3::identity(),
            truth_in_belief: true,
            estimator,
            estimate_params: m.params.estimate,
        };
        let Some(views) = views else {
            return Ok(base);
        };
        let params = PerceptionParams {
            calibration: *calibration,
            ..m.params.clone()
        };
        let mut seen = observe(&placed, m, views, &params)?;
        let hypotheses = base.hypotheses(&seen.belief, &mut seen.rng)?;
        Ok(Scenario {
            truth_in_belief: truth_in_belief(&seen.belief, &placed.truth),
            belief: seen.belief,
            prior: seen.prior,
            hypotheses,
            views,
            coverage: seen.coverage,
            calibration: seen.calibration,
            calibration_error: seen.calibration_error,
            ..base
        })
    }

    /// [`Scenario::perceive`] through a camera whose calibration error is
    /// drawn from `calibration` (one draw for all views of the trial, from its
    /// own stream of `seed`), the belief spread by the error's distribution.
    pub fn perceive_with(
        m: &ObjectModel,
        views: Option<usize>,
        calibration: &Calibration,
        seed: u64,
    ) -> Result<Scenario> {
        Scenario::perceive_by(m, views, calibration, Estimator::MeanShiftClustering, seed)
    }

    /// Plans with this scenario's hypotheses.
    pub fn plan(&self, kind: CostKind, params: &PlannerParams, seed: u64) -> PlanResult {
        plan_reach_to_grasp(
            &self.world,
            &self.object,
            &self.cloud,
            &self.hypotheses,
            kind,
            params,
            seed,
        )
    }

    /// Pose error of `estimate` against `truth`, modulo the symmetry axis and
    /// the discrete symmetries.
    pub fn error(&self, estimate: &Isometry3<f64>, truth: &Isometry3<f64>) -> PoseError {
        pose_error_modulo(estimate, truth, self.symmetry.as_ref(), &self.turns)
    }

    /// The estimate of `belief` by this scenario's estimator and k = 5
    /// hypotheses drawn from it ([`hypotheses_of`]).
    pub fn hypotheses(&self, belief: &Belief, rng: &mut ChaCha8Rng) -> Result<Hypotheses> {
        hypotheses_of(belief, self.estimator, &self.estimate_params, rng)
    }
}

/// The estimate of `belief` by `estimator` (mean-shift §6.3.2, or mean-shift
/// and clustering §7.3.1) and k = 5 hypotheses drawn from it (§6.3.1); a
/// one-particle belief gives that particle as the only hypothesis.
pub fn hypotheses_of(
    belief: &Belief,
    estimator: Estimator,
    params: &EstimateParams,
    rng: &mut ChaCha8Rng,
) -> Result<Hypotheses> {
    if belief.len() == 1 {
        return Ok(Hypotheses::from_poses(vec![belief.particles[0].pose]));
    }
    let est =
        estimate(belief, estimator, params).context("the belief is empty: no pose estimate")?;
    let particles: Vec<(Isometry3<f64>, f64)> = belief
        .particles
        .iter()
        .map(|q| (q.pose, q.weight))
        .collect();
    Ok(Hypotheses::sample(&particles, &est.pose, DEFAULT_K, rng)?)
}

/// Distance (m) within which a particle makes the truth plausible: the
/// contact observation model's tolerance scale (a fingertip pad).
pub const PLAUSIBLE_RADIUS: f64 = 0.01;

/// Whether `truth` is a plausible member of `belief`: its position inside the
/// belief's 95 % region (weighted mean and covariance of the particle
/// positions; squared Mahalanobis distance ≤ χ²₃(0.95) = 7.815), or within
/// [`PLAUSIBLE_RADIUS`] of a particle.
pub fn truth_in_belief(belief: &Belief, truth: &Isometry3<f64>) -> bool {
    let x = truth.translation.vector;
    if belief
        .particles
        .iter()
        .any(|p| (p.pose.translation.vector - x).norm() <= PLAUSIBLE_RADIUS)
    {
        return true;
    }
    if belief.particles.len() < 4 {
        return false;
    }
    let Some((mean, cov)) = belief.moments(|p| p.pose.translation.vector) else {
        return false;
    };
    cov.try_inverse()
        .is_some_and(|inv| ((x - mean).transpose() * inv * (x - mean))[0] <= 7.815)
}
