//! The object model (§7.3.1, §7.4.2): everything perception needs that depends
//! on the object alone, built once per object and shared by every trial.
//!
//! * the model cloud: `model_views` depth views (7; 5 for the coke bottle) of
//!   the object alone on the table at its canonical pose, merged, object frame;
//! * its KD-tree (collision checks and the contact observation model);
//! * the surflet-pair table over it (the belief's fitting);
//! * the object's symmetries (a spin axis, discrete turns), so errors are
//!   taken modulo what the geometry cannot tell apart;
//! * the robot world with the object, and the model's rest height on the
//!   table (the belief's table constraint).
//!
//! Every random draw (the model scan's depth noise, the pair table) comes from
//! the one seed given; the same seed and parameters give the same model.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};
use nalgebra::{Isometry3, Point3, Unit, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::belief::table::TableRest;
use crate::geometry::{CloudTree, PoseError};
use crate::perception::camera::{camera_for, geoms_centre, subtree_geoms};
use crate::perception::cloud::{model_cloud, Cloud};
use crate::perception::fitting::ModelTable;
use crate::perception::params::{PerceptionParams, ViewLayout};
use crate::perception::symmetry::{discrete_symmetries, pose_error_modulo};
use crate::perception::truth::symmetry_axis;
use crate::world::grasp_world::GraspWorld;
use crate::world::object::ObjectSpec;

/// The model scan's view layout for `views` views: `views − 1` around the
/// object (at least one) + 1 from above (7 → the default 6 + 1).
pub fn model_layout(base: &ViewLayout, views: usize) -> ViewLayout {
    ViewLayout {
        n_around: views.max(2) - 1,
        ..base.clone()
    }
}

/// Everything that depends on the object alone (module doc).
pub struct ObjectModel {
    pub spec: ObjectSpec,
    /// Views merged into the model cloud.
    pub views: usize,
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
    /// Where the query cameras look, object frame (m): the centre of the
    /// geoms' bounding box, so tall objects are centred in the image.
    pub centre: Point3<f64>,
    /// The robot world with this object (placed at the origin).
    pub world: GraspWorld,
    /// The model cloud's rest height on the table (the belief's table constraint).
    pub rest: TableRest,
    /// The perception parameters every trial on this model uses.
    pub params: PerceptionParams,
    /// Time to scan the model and build the table (ms).
    pub build_ms: f64,
}

impl ObjectModel {
    /// The model of `object` (a name under `mjcf/objects` or a path; `mjcf` =
    /// the scene directory) with the default perception parameters, from `seed`.
    pub fn new(object: &str, mjcf: &Path, seed: u64) -> Result<ObjectModel> {
        let mjcf = crate::world::scenes::mjcf_dir(mjcf)?;
        let spec = ObjectSpec::resolve(object, &mjcf.join("objects"))?;
        ObjectModel::build(spec, &mjcf, PerceptionParams::default(), seed)
    }

    /// The model of `spec` in the scenes of `mjcf` with perception `params`,
    /// from `seed`.
    pub fn build(
        spec: ObjectSpec,
        mjcf: &Path,
        params: PerceptionParams,
        seed: u64,
    ) -> Result<ObjectModel> {
        let t = Instant::now();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let alone = GraspWorld::object_only(&spec)?;
        let cam = camera_for(&alone, &params)?;
        let d0 = alone.new_data()?;
        let geoms0 = subtree_geoms(&d0, alone.object_body);
        let layout = model_layout(&params.layout, spec.grasp.model_views as usize);
        let model = model_cloud(
            &d0,
            &cam,
            &layout,
            &geoms0,
            &alone.initial_pose,
            &params.cloud,
            &mut rng,
        );
        let cloud = Arc::new(
            CloudTree::new(&model.points, &model.normals).with_context(|| {
                format!(
                    "object {}: the model scan saw no point of the object",
                    spec.name
                )
            })?,
        );
        let table = ModelTable::build(model.clone(), &params.fitting, seed);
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
            views: layout.len(),
            model,
            cloud,
            table,
            symmetry,
            turns,
            centre: geoms_centre(&world),
            world,
            rest,
            params,
            build_ms: t.elapsed().as_secs_f64() * 1e3,
        })
    }

    /// The object's name (file stem).
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// Pose error of `estimate` against `truth`, modulo the symmetry axis and
    /// the discrete symmetries.
    pub fn error(&self, estimate: &Isometry3<f64>, truth: &Isometry3<f64>) -> PoseError {
        pose_error_modulo(estimate, truth, self.symmetry.as_ref(), &self.turns)
    }
}
