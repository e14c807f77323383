//! A perceived grasping task (§7.4.2): the object model built once, then per
//! trial the object dropped at a random stable pose, a partial query cloud of
//! `views` random views, the surflet-pair belief, its estimate and the k = 5
//! planning hypotheses. Every random draw comes from the seeds given.
//!
//! * [`ObjectModel`]: what depends only on the object — the model cloud
//!   (object frame, `model_views` views of the object alone), its KD-tree for
//!   collision and the observation model, the surflet-pair table, the
//!   symmetry axis of a solid of revolution. Built once per object and shared
//!   by every trial of a sweep.
//! * [`Scenario`]: one trial's world (object at the ground truth), belief and
//!   hypotheses.

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context as _, Result};
use nalgebra::{Isometry3, Unit, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::belief::hypotheses::{Hypotheses, DEFAULT_K};
use crate::belief::table::TableRest;
use crate::belief::{Belief, Particle};
use crate::geometry::CloudTree;
use crate::grasp::planning::cost::CostKind;
use crate::grasp::planning::planner::{plan_reach_to_grasp, PlanResult, PlannerParams};
use crate::perception::calibration::Calibration;
use crate::perception::pipeline::{camera_for, geoms_centre};
use crate::perception::symmetry::{discrete_symmetries, pose_error_modulo};
use crate::perception::truth::symmetry_axis;
use crate::perception::{
    coverage, estimate, model_cloud, query_cloud, subtree_geoms, Cloud, DepthCamera, Estimator,
    ModelTable, PerceptionParams, PoseError, QueryScene, ViewLayout,
};
use crate::seed::{derive_rng, stream};
use crate::world::grasp_world::GraspWorld;
use crate::world::object::ObjectSpec;

/// The model-cloud layout for `n` views: n − 1 around + 1 from above.
fn model_layout(n: u32) -> ViewLayout {
    ViewLayout {
        n_around: (n.max(2) - 1) as usize,
        ..ViewLayout::default()
    }
}

/// Everything that depends on the object alone (module doc).
pub struct ObjectModel {
    pub spec: ObjectSpec,
    /// Model cloud, object frame, with normals.
    pub model: Cloud,
    pub cloud: Arc<CloudTree>,
    /// The surflet-pair table over `model` (§7.3.1).
    pub table: ModelTable,
    /// Symmetry axis (object frame) if the object is a solid of revolution:
    /// its yaw is unobservable and rotational errors are taken modulo it.
    pub symmetry: Option<Unit<Vector3<f64>>>,
    /// The geometry's discrete symmetries (object frame, identity left out):
    /// errors are taken modulo them too ([`crate::perception::symmetry`]).
    pub turns: Vec<Isometry3<f64>>,
    /// The robot world with this object (placed at the origin).
    pub world: GraspWorld,
    /// The model cloud's rest height on the table (the belief's table constraint).
    pub rest: TableRest,
}

impl ObjectModel {
    /// Builds the model of `object` (name or path; `mjcf` = the scene
    /// directory) from `seed`.
    pub fn new(object: &str, mjcf: &Path, seed: u64) -> Result<ObjectModel> {
        let mjcf = crate::world::scenes::mjcf_dir(mjcf)?;
        let spec = ObjectSpec::resolve(object, &mjcf.join("objects"))?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let p = PerceptionParams::default();
        let cam = DepthCamera::new(p.camera.clone());
        let alone = GraspWorld::object_only(&spec)?;
        let d0 = alone.new_data()?;
        let geoms0 = subtree_geoms(&d0, alone.object_body);
        let model = model_cloud(
            &d0,
            &cam,
            &model_layout(spec.grasp.model_views),
            &geoms0,
            &alone.initial_pose,
            &p.cloud,
            &mut rng,
        );
        let cloud =
            Arc::new(CloudTree::new(&model.points, &model.normals).context("empty model cloud")?);
        let table = ModelTable::build(model.clone(), &p.fitting, seed);
        let world =
            GraspWorld::compose(&mjcf.join("grasp/robot.xml"), &spec, &Isometry3::identity())?;
        let symmetry = symmetry_axis(&world.model, &world.object_geoms);
        let turns = discrete_symmetries(&world.model, &world.object_geoms);
        // the object at rest in the middle of the placement region
        let mut d = world.new_data()?;
        let (rx, ry) = (world.region.x, world.region.y);
        let at_rest = world.place_at(&mut d, 0.5 * (rx.0 + rx.1), 0.5 * (ry.0 + ry.1), 0.0)?;
        let rest = TableRest::new(&model.points, &at_rest).context("empty model cloud")?;
        Ok(ObjectModel {
            spec,
            model,
            cloud,
            table,
            symmetry,
            turns,
            world,
            rest,
        })
    }

    /// Pose error of `estimate` against `truth`, modulo the symmetry axis and
    /// the discrete symmetries.
    pub fn error(&self, estimate: &Isometry3<f64>, truth: &Isometry3<f64>) -> PoseError {
        pose_error_modulo(estimate, truth, self.symmetry.as_ref(), &self.turns)
    }
}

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

    /// [`Scenario::perceive`] through a camera whose calibration error is
    /// drawn from `calibration` (one draw for all views of the trial, from its
    /// own stream of `seed`), the belief spread by the error's distribution.
    pub fn perceive_with(
        m: &ObjectModel,
        views: Option<usize>,
        calibration: &Calibration,
        seed: u64,
    ) -> Result<Scenario> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ stream::SCENARIO_VIEWS);
        let p = PerceptionParams::default();
        let world = m.world.clone();
        let mut data = world.new_data()?;
        let truth = world.place_random(&mut data, &mut rng)?;
        let world = GraspWorld {
            initial_pose: truth,
            ..world
        };
        data.forward()?;
        let base = Scenario {
            world,
            object: m.spec.clone(),
            truth,
            model: m.model.clone(),
            cloud: m.cloud.clone(),
            belief: Belief::new(vec![Particle {
                pose: truth,
                weight: 1.0,
            }]),
            hypotheses: Hypotheses::from_poses(vec![truth]),
            views: 0,
            coverage: 1.0,
            symmetry: m.symmetry,
            turns: m.turns.clone(),
            rest: m.rest.clone(),
            calibration: Calibration::exact(),
            calibration_error: Isometry3::identity(),
            truth_in_belief: true,
        };
        let Some(views) = views else {
            return Ok(base);
        };
        if views == 0 {
            bail!("--views must be at least 1");
        }
        // the perceive camera: robot geoms hidden, views aimed at the object's centre
        let cam = camera_for(&base.world, &p)?;
        let geoms = subtree_geoms(&data, base.world.object_body);
        let at = truth * geoms_centre(&base.world);
        let scene = QueryScene {
            data: &data,
            camera: &cam,
            layout: &p.layout,
            object_geoms: &geoms,
            object_position: &at,
        };
        let (query, _) = query_cloud(&scene, views, &p.cloud, &mut rng);
        if query.is_empty() {
            bail!("the query views saw no point of the object");
        }
        // what the robot receives: the query through the trial's calibration error
        let mut cal_rng = derive_rng(seed, &[stream::CALIBRATION]);
        let centre = geoms_centre(&base.world);
        let error = calibration.sample(&at, &mut cal_rng);
        let believed = query.transformed(&error);
        let fitted = m
            .table
            .belief(&believed, seed.wrapping_add(stream::SCENARIO_FITTING));
        let belief = m
            .rest
            .project(&calibration.spread(&fitted, &centre, &mut cal_rng));
        let hypotheses = hypotheses_of(&belief, &mut rng)?;
        Ok(Scenario {
            truth_in_belief: truth_in_belief(&belief, &truth),
            belief,
            hypotheses,
            views,
            coverage: coverage(&m.model, &query, &truth, p.cloud.coverage_radius),
            calibration: *calibration,
            calibration_error: error,
            ..base
        })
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
}

/// The estimate (mean-shift + clustering, §7.3.1) of `belief` and k = 5
/// hypotheses drawn from it (§6.3.1); a one-particle belief gives that
/// particle as the only hypothesis.
pub fn hypotheses_of(belief: &Belief, rng: &mut ChaCha8Rng) -> Result<Hypotheses> {
    if belief.len() == 1 {
        return Ok(Hypotheses::from_poses(vec![belief.particles[0].pose]));
    }
    let p = PerceptionParams::default();
    let est = estimate(belief, Estimator::MeanShiftClustering, &p.estimate)
        .context("the belief is empty: no pose estimate")?;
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
