//! The perception pipeline of one grasp trial (§6.2, §6.3.2, §7.3.1, §7.4.2),
//! on an [`ObjectModel`] built once per object:
//!
//! 1. [`place`]: the object dropped in the robot world at a random stable pose;
//!    the settled pose is the ground truth;
//! 2. [`observe`]: `k` random views of the layout (§7.4.2: 1, 3, 5 or 7 of the
//!    7 single views), robot geoms transparent to the camera, aimed at the
//!    object's centre; merged into the query cloud; passed through the trial's
//!    camera-to-robot calibration error; fitted by the surflet-pair belief
//!    (§6.3.2), spread by the calibration's distribution and put at rest on
//!    the table;
//! 3. [`Perception::estimate`]: one estimate (mean-shift §6.3.2 or mean-shift
//!    + clustering §7.3.1) and its errors against the ground truth.
//!
//! The grasp bench, `spamplan grasp`, `spamplan perceive` and the examples all
//! run these steps. Every random draw comes from streams of the trial seed
//! (placement and views: `seed ^ SCENARIO_VIEWS`; calibration: its own derived
//! stream; fitting: `seed + SCENARIO_FITTING`), and the belief is thread-count
//! independent, so a [`Perception`] depends only on the seed and the parameters.

use std::time::Instant;

use anyhow::{bail, Result};
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::belief::particles::{Belief, Spread};
use crate::belief::prior::PosePrior;
use crate::geometry::PoseError;
use crate::mujoco::{Data, ObjKind, State};
use crate::perception::calibration::Calibration;
use crate::perception::camera::{camera_for, subtree_geoms, View};
use crate::perception::cloud::{coverage, merge_views, query_views, Cloud, QueryScene};
use crate::perception::estimate::{estimate, Estimate, Estimator};
use crate::perception::model::ObjectModel;
use crate::perception::params::PerceptionParams;
use crate::perception::truth::{points_on_part, symmetric_mean_angle, yaw_modes};
use crate::seed::{derive_rng, stream};
use crate::world::GraspWorld;

/// Query points within this distance (m) of a part's geoms count as seeing the
/// part: 2 voxels, about 5 σ of the depth noise.
pub const PART_RADIUS: f64 = 0.01;

/// Step 1: the object dropped in the robot world and settled (§7.4.2: a new
/// pose in the dexterous workspace per trial). Robot at home.
pub struct Placed {
    /// The robot world, its initial pose the ground truth.
    pub world: GraspWorld,
    pub data: Data,
    /// Settled object pose, object → world: the ground truth.
    pub truth: Isometry3<f64>,
    pub seed: u64,
    /// The trial's placement-and-views stream after the placement.
    rng: ChaCha8Rng,
    /// Simulated settling time (wall ms).
    pub settle_ms: f64,
}

/// Drops `model`'s object at a random position and yaw of the placement
/// region (from `seed ^ SCENARIO_VIEWS`) and simulates until it rests.
pub fn place(model: &ObjectModel, seed: u64) -> Result<Placed> {
    let t = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ stream::SCENARIO_VIEWS);
    let world = model.world.clone();
    let mut data = world.new_data()?;
    let truth = world.place_random(&mut data, &mut rng)?;
    let world = GraspWorld {
        initial_pose: truth,
        ..world
    };
    data.forward()?;
    Ok(Placed {
        world,
        data,
        truth,
        seed,
        rng,
        settle_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

impl Placed {
    /// Captures views `which` (indices into `params.layout`) of the object at
    /// its true pose, looking at the model's centre; with the wall time of each
    /// view (ms). Depth noise comes from `rng`.
    pub fn capture(
        &self,
        model: &ObjectModel,
        params: &PerceptionParams,
        which: &[usize],
        rng: &mut ChaCha8Rng,
    ) -> Result<(Vec<View>, Vec<f64>)> {
        let cam = camera_for(&self.world, params)?;
        let poses = params.layout.camera_poses(&(self.truth * model.centre));
        let mut views = Vec::with_capacity(which.len());
        let mut ms = Vec::with_capacity(which.len());
        for &i in which {
            let Some(pose) = poses.get(i) else {
                bail!("view {i} is not in the {}-view layout", poses.len());
            };
            let t = Instant::now();
            views.push(cam.capture(&self.data, pose, &self.world.object_geoms, rng));
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        Ok((views, ms))
    }
}

/// Wall-clock times of one trial (ms). Not part of the results: they vary
/// with the machine's load, the results do not.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Timings {
    /// Dropping and settling the object.
    pub settle_ms: f64,
    /// Ray casting, one entry per query view.
    pub ray_ms: Vec<f64>,
    /// Normals + merging + downsampling the query.
    pub cloud_ms: f64,
    /// Building the belief (all particles).
    pub belief_ms: f64,
}

/// What step 2 produced: the query as the robot received it and its belief.
pub struct Perception {
    /// The robot world and its settled state (robot at home, object at rest at
    /// `truth`), for a planner to continue from ([`Perception::new_data`]).
    pub world: GraspWorld,
    pub state: State,
    pub seed: u64,
    /// Ground truth, object → world (the settled pose).
    pub truth: Isometry3<f64>,
    /// Query view indices into the layout (sorted) and their raw point counts.
    pub views: Vec<usize>,
    pub view_points: Vec<usize>,
    /// The query cloud as the robot received it (world frame, through the calibration error).
    pub query: Cloud,
    /// The belief: fitted to `query`, spread by the calibration's
    /// distribution, every particle at rest on the table.
    pub belief: Belief,
    /// The belief as a density ([`PosePrior`]): the fitted particles at
    /// rest convolved with the calibration's distribution.
    pub prior: Option<PosePrior>,
    /// The calibration condition and its draw `E` (believed = E · true).
    pub calibration: Calibration,
    pub calibration_error: Isometry3<f64>,
    /// Model coverage ∈ [0, 1] (§7.4.2) at `params.cloud.coverage_radius`.
    pub coverage: f64,
    /// The trial's placement-and-views stream after the views (the planning
    /// hypotheses draw from it).
    pub rng: ChaCha8Rng,
    pub timings: Timings,
}

/// Step 2 on a placed object: `views` random views of `params.layout` (the
/// placement's stream: the view indices, then the depth noise), merged; the
/// calibration error of `params.calibration` (one draw for all views); the
/// belief of `params.fitting`, spread and put at rest on the table.
pub fn observe(
    placed: &Placed,
    model: &ObjectModel,
    views: usize,
    params: &PerceptionParams,
) -> Result<Perception> {
    let n = params.layout.len();
    if views == 0 {
        bail!("--views must be at least 1");
    }
    if views > n {
        bail!("--views must be in 1..={n}, got {views}");
    }
    let seed = placed.seed;
    let mut rng = placed.rng.clone();
    let cam = camera_for(&placed.world, params)?;
    let at = placed.truth * model.centre;
    let geoms = subtree_geoms(&placed.data, placed.world.object_body);
    let scene = QueryScene {
        data: &placed.data,
        camera: &cam,
        layout: &params.layout,
        object_geoms: &geoms,
        object_position: &at,
    };
    let (which, captured, ray_ms) = query_views(&scene, views, &mut rng);
    let t = Instant::now();
    let query = merge_views(&captured, &params.cloud);
    let cloud_ms = t.elapsed().as_secs_f64() * 1e3;
    if query.is_empty() {
        bail!("the query views saw no point of the object");
    }
    // what the robot receives: the query through the trial's calibration error
    let t = Instant::now();
    let mut cal_rng = derive_rng(seed, &[stream::CALIBRATION]);
    let calibration = params.calibration;
    let error = calibration.sample(&at, &mut cal_rng);
    let believed = query.transformed(&error);
    let fitted = model.table.belief_with(
        &believed,
        seed.wrapping_add(stream::SCENARIO_FITTING),
        &params.fitting,
    );
    let belief = model
        .rest
        .project(&calibration.spread(&fitted, &model.centre, &mut cal_rng));
    let prior = PosePrior::new(
        &model.rest.project(&fitted),
        &model.centre,
        calibration.sigma_m(),
        calibration.sigma_rad(),
    );
    let belief_ms = t.elapsed().as_secs_f64() * 1e3;
    Ok(Perception {
        world: placed.world.clone(),
        state: placed.data.save(),
        seed,
        truth: placed.truth,
        views: which,
        view_points: captured.iter().map(|v| v.points.len()).collect(),
        coverage: coverage(
            &model.model,
            &query,
            &placed.truth,
            params.cloud.coverage_radius,
        ),
        query: believed,
        belief,
        prior,
        calibration,
        calibration_error: error,
        rng,
        timings: Timings {
            settle_ms: placed.settle_ms,
            ray_ms,
            cloud_ms,
            belief_ms,
        },
    })
}

/// Steps 1–2: [`place`] then [`observe`] with the model's parameters.
pub fn perceive(model: &ObjectModel, views: usize, seed: u64) -> Result<Perception> {
    observe(&place(model, seed)?, model, views, &model.params)
}

/// Step 3: one estimate of the belief and its errors against the ground truth.
pub struct Estimated {
    pub estimator: Estimator,
    pub estimate: Estimate,
    /// Error of the estimate: linear (m), quaternion distance 1 − |⟨q, q_t⟩|
    /// (Fig. 7.8) and angle (degrees).
    pub error: PoseError,
    /// The same modulo the object's symmetries (equal to `error` without one).
    pub error_sym: PoseError,
    /// Belief spread about the estimate.
    pub spread: Spread,
    /// Weighted mean particle angle from the estimate modulo the symmetry axis (degrees).
    pub spread_angle_sym_deg: f64,
    /// Wall time of the estimator (ms).
    pub estimate_ms: f64,
}

impl Perception {
    /// Step 3 with `estimator` and `model.params.estimate`.
    pub fn estimate(&self, model: &ObjectModel, estimator: Estimator) -> Result<Estimated> {
        let t = Instant::now();
        let Some(est) = estimate(&self.belief, estimator, &model.params.estimate) else {
            bail!(
                "{}: no query surflet pair matched the model ({} query points)",
                model.name(),
                self.query.len()
            );
        };
        let estimate_ms = t.elapsed().as_secs_f64() * 1e3;
        Ok(Estimated {
            estimator,
            error: PoseError::between(&est.pose, &self.truth),
            error_sym: model.error(&est.pose, &self.truth),
            spread: self.belief.spread(&est.pose),
            spread_angle_sym_deg: symmetric_mean_angle(
                &self.belief,
                &est.pose,
                model.symmetry.as_ref(),
            ),
            estimate: est,
            estimate_ms,
        })
    }

    /// A fresh `Data` at the settled state (object at rest at `truth`, robot at home).
    pub fn new_data(&self) -> Result<Data> {
        let mut d = Data::new(self.world.model.clone())?;
        d.restore(&self.state)?;
        d.forward()?;
        Ok(d)
    }

    /// Object geoms whose name contains `part` (e.g. "handle").
    pub fn part_geoms(&self, part: &str) -> Vec<usize> {
        let m = &self.world.model;
        self.world
            .object_geoms
            .iter()
            .copied()
            .filter(|&g| m.name(ObjKind::Geom, g).is_some_and(|n| n.contains(part)))
            .collect()
    }

    /// Query points on the geoms named `*part*` at the ground truth (within
    /// [`PART_RADIUS`] and nearer to them than to the other geoms, see
    /// [`points_on_part`]); None if the object has no such geom.
    pub fn part_points(&self, part: &str) -> Option<usize> {
        let g = self.part_geoms(part);
        let others: Vec<usize> = self
            .world
            .object_geoms
            .iter()
            .copied()
            .filter(|o| !g.contains(o))
            .collect();
        (!g.is_empty()).then(|| {
            points_on_part(
                &self.world.model,
                &g,
                &others,
                &self.query,
                &self.truth,
                PART_RADIUS,
            )
        })
    }

    /// §7.5.1 "the handle of the jug is not visible": no query point near the
    /// handle geoms. None for objects without a handle.
    pub fn handle_hidden(&self) -> Option<bool> {
        self.part_points("handle").map(|n| n == 0)
    }

    /// Yaw modes of the belief relative to the truth (see [`yaw_modes`]).
    pub fn yaw_modes(&self, weighted: bool, min_share: f64) -> Vec<(f64, f64)> {
        yaw_modes(&self.belief, &self.truth, weighted, min_share)
    }

    /// Mean ray-casting time per view (ms).
    pub fn ray_ms_per_view(&self) -> f64 {
        let r = &self.timings.ray_ms;
        r.iter().sum::<f64>() / r.len().max(1) as f64
    }
}
