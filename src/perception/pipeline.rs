//! The perception pipeline of one grasp trial (§6.2, §6.3.2, §7.3.1, §7.4.2):
//!
//! 1. the object's model cloud: `model_views` views (7; 5 for the coke bottle)
//!    of the object alone at its canonical pose, object frame — built once per
//!    object and parameters and cached for the process ([`object_model`]);
//! 2. the robot world (`mjcf/grasp/robot.xml`) with the object dropped at a
//!    random stable pose from the seed; the settled pose is the ground truth
//!    ([`place`]);
//! 3. a query of `k` random views of the 7-view layout (§7.4.2: 1, 3, 5 or 7
//!    of the 7 single views), robot geoms transparent to the camera;
//! 4. the belief (K particles, §6.3.2), one estimate (mean-shift §6.3.2 or
//!    mean-shift + clustering §7.3.1), its errors against the ground truth,
//!    model coverage and belief spread ([`observe`]).
//!
//! Every random draw comes from ChaCha8 streams of the trial seed (placement,
//! views and noise, belief), and the belief is thread-count independent, so a
//! [`Perception`] depends only on the seed and the parameters.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Instant;

use anyhow::{bail, ensure, Context as _, Result};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use rand::seq::index::sample;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::belief::particles::{Belief, Spread};
use crate::geometry::PoseError;
use crate::mujoco::{Data, ObjKind, State};
use crate::perception::camera::{DepthCamera, View};
use crate::perception::cloud::{coverage, merge_views, Cloud};
use crate::perception::estimate::{estimate, Estimate, Estimator};
use crate::perception::fitting::ModelTable;
use crate::perception::params::{PerceptionParams, ViewLayout};
use crate::perception::truth::{points_on_part, symmetric_mean_angle, symmetry_axis, yaw_modes};
use crate::world::scenes::default_robot_scene;
use crate::world::{GraspWorld, ObjectSpec};

/// Seed of the model scan's depth noise and of the pair table (fixed, so the
/// model is the same in every trial and the cache is sound).
const MODEL_SEED: u64 = 2016;

/// Query points within this distance (m) of a part's geoms count as seeing the
/// part: 2 voxels, about 5 σ of the depth noise.
pub const PART_RADIUS: f64 = 0.01;

/// The object model (§7.4.2): merged views at the canonical pose and the
/// surflet-pair table built over them.
pub struct ObjectModel {
    /// Object name (file stem).
    pub name: String,
    /// Views merged into the model (the grasp file's `model_views`).
    pub views: usize,
    /// The table; `table.model` is the model cloud (object frame).
    pub table: ModelTable,
    /// Where the cameras look, object frame (m): the centre of the geoms'
    /// bounding box, so tall objects are centred in the image.
    pub centre: Point3<f64>,
    /// Time to scan the model and build the table (ms).
    pub build_ms: f64,
}

impl ObjectModel {
    /// The model cloud (object frame).
    pub fn cloud(&self) -> &Cloud {
        &self.table.model
    }
}

/// The model's view layout for `views` views: `views − 1` around + 1 from above
/// (7 → the default 6 + 1; 5 → [`ViewLayout::five_views`]); 1 → from above only.
pub fn model_layout(base: &ViewLayout, views: usize) -> ViewLayout {
    ViewLayout {
        n_around: views.saturating_sub(1),
        top: views >= 1,
        ..base.clone()
    }
}

/// Geom groups the camera sees in `world`: all but the robot's (so a parked or
/// home-posed arm never occludes), unless `params.camera.geom_groups` is set.
pub fn camera_for(world: &GraspWorld, params: &PerceptionParams) -> Result<DepthCamera> {
    let mut cam = params.camera.clone();
    if cam.geom_groups.is_none() {
        let group = world.model.geom_group();
        let mut seen = [1u8; 6];
        if let Some(rb) = &world.robot {
            for &g in &rb.robot_geoms {
                seen[group[g].clamp(0, 5) as usize] = 0;
            }
        }
        if let Some(&g) = world
            .object_geoms
            .iter()
            .find(|&&g| seen[group[g].clamp(0, 5) as usize] == 0)
        {
            bail!(
                "object geom {g} shares geom group {} with the robot; the camera could not tell them apart",
                group[g]
            );
        }
        cam.geom_groups = Some(seen);
    }
    Ok(DepthCamera::new(cam))
}

/// Object-frame centre of the bounding box of `world`'s object geoms (m).
pub fn geoms_centre(world: &GraspWorld) -> Point3<f64> {
    let m = &world.model;
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(-f64::INFINITY),
    );
    for &g in &world.object_geoms {
        let p = Vector3::from_column_slice(&m.geom_pos()[3 * g..3 * g + 3]);
        let r = Vector3::repeat(m.geom_rbound()[g]);
        lo = lo.inf(&(p - r));
        hi = hi.sup(&(p + r));
    }
    Point3::from((lo + hi) / 2.0)
}

/// Key of the model cache: the object file and every parameter the model
/// depends on (camera, model layout, cloud processing, table bins).
fn model_key(object: &ObjectSpec, p: &PerceptionParams) -> String {
    let f = &p.fitting;
    format!(
        "{}|{:?}|{:?}|{:?}|{} {} {} {} {}",
        object.xml.display(),
        p.camera,
        p.layout,
        p.cloud,
        f.model_pairs,
        f.min_pair_dist,
        f.max_pair_dist,
        f.dist_bin,
        f.angle_bin_deg
    )
}

type Cache<T> = OnceLock<Mutex<HashMap<String, Arc<T>>>>;
static MODELS: Cache<ObjectModel> = OnceLock::new();
static WORLDS: Cache<GraspWorld> = OnceLock::new();

/// Gets or builds `key` in `cache`. The lock is held while building so two
/// threads never build the same entry twice.
fn cached<T>(
    cache: &'static Cache<T>,
    key: String,
    build: impl FnOnce() -> Result<T>,
) -> Result<(Arc<T>, bool)> {
    let mut map = cache
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(v) = map.get(&key) {
        return Ok((v.clone(), true));
    }
    let v = Arc::new(build()?);
    map.insert(key, v.clone());
    Ok((v, false))
}

/// The object's model (§7.4.2), built on first use and cached per object file
/// and parameters. Returns it and whether it came from the cache.
pub fn object_model(
    object: &ObjectSpec,
    params: &PerceptionParams,
) -> Result<(Arc<ObjectModel>, bool)> {
    cached(&MODELS, model_key(object, params), || {
        let t = Instant::now();
        let world = GraspWorld::object_only(object)?;
        let data = world.new_data()?;
        let canonical = world.object_pose(&data)?;
        let centre = geoms_centre(&world);
        let cam = camera_for(&world, params)?;
        let layout = model_layout(&params.layout, object.grasp.model_views as usize);
        let mut rng = ChaCha8Rng::seed_from_u64(MODEL_SEED);
        let views = cam.capture_layout(
            &data,
            &layout,
            &(canonical * centre),
            &world.object_geoms,
            &mut rng,
        );
        let cloud = merge_views(&views, &params.cloud).transformed(&canonical.inverse());
        // Re-voxelise in the object frame so the grid is the object's, not the world's.
        let cloud = cloud.voxel_downsample(params.cloud.voxel);
        ensure!(
            !cloud.is_empty(),
            "object {}: the model scan saw no point of the object",
            object.name
        );
        let table = ModelTable::build(cloud, &params.fitting, MODEL_SEED);
        Ok(ObjectModel {
            name: object.name.clone(),
            views: layout.len(),
            table,
            centre,
            build_ms: t.elapsed().as_secs_f64() * 1e3,
        })
    })
}

/// The robot world with `object`, compiled once per object file and cached.
pub fn robot_world(object: &ObjectSpec) -> Result<Arc<GraspWorld>> {
    let key = object.xml.display().to_string();
    Ok(cached(&WORLDS, key, || {
        GraspWorld::compose(&default_robot_scene()?, object, &Isometry3::identity())
    })?
    .0)
}

/// ChaCha8 on `stream` of `seed`: independent sub-sequences of one trial seed.
fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// The object dropped in the robot world and settled (§7.4.2: a new pose in
/// the dexterous workspace per trial). Robot at home.
pub struct Placed {
    pub world: Arc<GraspWorld>,
    pub data: Data,
    /// Settled object pose, object → world: the ground truth.
    pub truth: Isometry3<f64>,
    pub seed: u64,
    /// Simulated settling time (wall ms).
    pub settle_ms: f64,
}

/// Drops `object` at a random position and yaw of the placement region (from
/// stream 0 of `seed`) and simulates until it rests.
pub fn place(object: &ObjectSpec, seed: u64) -> Result<Placed> {
    let world = robot_world(object)?;
    let mut data = world.new_data()?;
    let t = Instant::now();
    let truth = world
        .place_random(&mut data, &mut stream(seed, 0))
        .with_context(|| format!("placing {} (seed {seed})", object.name))?;
    Ok(Placed {
        world,
        data,
        truth,
        seed,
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
            let pose = poses
                .get(i)
                .with_context(|| format!("view {i} is not in the {}-view layout", poses.len()))?;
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
    /// Building the model (0 and `model_cached` if it came from the cache).
    pub model_ms: f64,
    pub model_cached: bool,
    /// Dropping and settling the object.
    pub settle_ms: f64,
    /// Ray casting, one entry per query view.
    pub ray_ms: Vec<f64>,
    /// Normals + merging + downsampling the query.
    pub cloud_ms: f64,
    /// Building the belief (all particles).
    pub belief_ms: f64,
    /// The estimator.
    pub estimate_ms: f64,
}

/// Everything one perception trial produced.
pub struct Perception {
    /// The robot world and its settled state (robot at home, object at rest at
    /// `truth`), for a planner to continue from ([`Perception::new_data`]).
    pub world: Arc<GraspWorld>,
    pub state: State,
    pub model: Arc<ObjectModel>,
    pub seed: u64,
    /// Ground truth, object → world (the settled pose).
    pub truth: Isometry3<f64>,
    /// Query view indices into the 7-view layout (sorted) and their raw point counts.
    pub views: Vec<usize>,
    pub view_points: Vec<usize>,
    /// The query cloud as the robot received it (world frame, through the calibration error).
    pub query: Cloud,
    pub belief: Belief,
    pub estimator: Estimator,
    pub estimate: Estimate,
    /// Error of the estimate: linear (m), quaternion distance 1 − |⟨q, q_t⟩|
    /// (Fig. 7.8) and angle (degrees).
    pub error: PoseError,
    /// The same modulo spins about `symmetry` (equal to `error` without one).
    pub error_sym: PoseError,
    /// Object-frame axis of rotational symmetry, if the object is a solid of
    /// revolution (its yaw is then unobservable), see [`symmetry_axis`].
    pub symmetry: Option<Unit<Vector3<f64>>>,
    /// Model coverage ∈ [0, 1] (§7.4.2) at `params.cloud.coverage_radius`.
    pub coverage: f64,
    /// Belief spread about the estimate.
    pub spread: Spread,
    /// Weighted mean particle angle from the estimate modulo the symmetry (degrees).
    pub spread_angle_sym_deg: f64,
    pub timings: Timings,
}

/// The whole pipeline: model (cached), placement, `views` random views, belief
/// of `params.fitting.particles` particles, `estimator`. `views` ∈ 1..=7 (the
/// layout's size).
pub fn perceive(
    object: &ObjectSpec,
    views: usize,
    seed: u64,
    params: &PerceptionParams,
    estimator: Estimator,
) -> Result<Perception> {
    let (model, cached) = object_model(object, params)?;
    let placed = place(object, seed)?;
    let mut p = observe(&placed, &model, views, params, estimator)?;
    p.timings.model_cached = cached;
    p.timings.model_ms = if cached { 0.0 } else { model.build_ms };
    Ok(p)
}

/// Steps 3–4 on an already placed object: `views` random views (stream 1 of
/// the placement's seed), belief (seeded from it), estimate, errors.
pub fn observe(
    placed: &Placed,
    model: &Arc<ObjectModel>,
    views: usize,
    params: &PerceptionParams,
    estimator: Estimator,
) -> Result<Perception> {
    let seed = placed.seed;
    let sight = look(placed, model, views, params)?;
    let query = &sight.query;
    let (believed, belief, belief_ms) = believe(placed, model, query, params);
    let t = Instant::now();
    let est = estimate(&belief, estimator, &params.estimate).with_context(|| {
        format!(
            "{}: no query surflet pair matched the model ({} query points)",
            model.name,
            query.len()
        )
    })?;
    let estimate_ms = t.elapsed().as_secs_f64() * 1e3;
    let world = placed.world.clone();
    let symmetry = symmetry_axis(&world.model, &world.object_geoms);
    let truth = placed.truth;
    Ok(Perception {
        state: placed.data.save(),
        model: model.clone(),
        seed,
        truth,
        views: sight.which,
        view_points: sight.views.iter().map(|v| v.points.len()).collect(),
        error: crate::geometry::PoseError::between(&est.pose, &truth),
        error_sym: crate::perception::symmetry::pose_error_modulo(
            &est.pose,
            &truth,
            symmetry.as_ref(),
            &crate::perception::symmetry::discrete_symmetries(&world.model, &world.object_geoms),
        ),
        coverage: coverage(model.cloud(), query, &truth, params.cloud.coverage_radius),
        spread: belief.spread(&est.pose),
        spread_angle_sym_deg: symmetric_mean_angle(&belief, &est.pose, symmetry.as_ref()),
        symmetry,
        query: believed,
        belief,
        estimator,
        estimate: est,
        world,
        timings: Timings {
            settle_ms: placed.settle_ms,
            ray_ms: sight.ray_ms,
            cloud_ms: sight.cloud_ms,
            belief_ms,
            estimate_ms,
            ..Timings::default()
        },
    })
}

/// What the query views of step 3 saw.
struct Sight {
    /// View indices into the layout (sorted).
    which: Vec<usize>,
    views: Vec<View>,
    /// The merged query cloud (world frame, no calibration error).
    query: Cloud,
    /// Ray casting, one entry per view (ms).
    ray_ms: Vec<f64>,
    /// Merging the views (ms).
    cloud_ms: f64,
}

/// Step 3: `views` random views of the layout (stream 1 of the placement's
/// seed: the view indices, then the depth noise), merged into the query.
fn look(
    placed: &Placed,
    model: &ObjectModel,
    views: usize,
    params: &PerceptionParams,
) -> Result<Sight> {
    let n = params.layout.len();
    ensure!(
        (1..=n).contains(&views),
        "views must be in 1..={n}, got {views}"
    );
    let mut rng = stream(placed.seed, 1);
    let mut which = sample(&mut rng, n, views).into_vec();
    which.sort_unstable();
    let (captured, ray_ms) = placed.capture(model, params, &which, &mut rng)?;
    let t = Instant::now();
    let query = merge_views(&captured, &params.cloud);
    let cloud_ms = t.elapsed().as_secs_f64() * 1e3;
    ensure!(
        query.len() >= 2,
        "{}: views {which:?} saw {} point(s) of the object",
        model.name,
        query.len()
    );
    Ok(Sight {
        which,
        views: captured,
        query,
        ray_ms,
        cloud_ms,
    })
}

/// Step 4's belief: the query as the robot receives it (through the trial's
/// calibration error) and the belief fitted to it, spread by the calibration;
/// with the wall time (ms).
fn believe(
    placed: &Placed,
    model: &ObjectModel,
    query: &Cloud,
    params: &PerceptionParams,
) -> (Cloud, Belief, f64) {
    let seed = placed.seed;
    let t = Instant::now();
    let mut cal_rng = crate::seed::derive_rng(seed, &[crate::seed::stream::CALIBRATION]);
    let error = params
        .calibration
        .sample(&(placed.truth * model.centre), &mut cal_rng);
    let believed = query.transformed(&error);
    // A seed of its own for the belief: ModelTable uses streams 0..=K of it.
    let fitted = model
        .table
        .belief_with(&believed, seed ^ 0x9E37_79B9_7F4A_7C15, &params.fitting);
    let belief = params
        .calibration
        .spread(&fitted, &model.centre, &mut cal_rng);
    let belief_ms = t.elapsed().as_secs_f64() * 1e3;
    (believed, belief, belief_ms)
}

impl Perception {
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
