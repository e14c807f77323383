//! Perception (Ch. 6–7): virtual depth views → oriented clouds → surflet-pair
//! model fitting → a particle belief ([`crate::belief`]) over the object pose →
//! one estimate.
//!
//! * [`camera`] — depth camera by `mj_ray`, segmentation by geom id, view layout,
//!   the grasp world's camera (robot geoms hidden) and where it looks.
//! * [`sensor`] — the depth sensor's per-ray model (Kinect v1 class): range,
//!   noise, quantisation, grazing cut-off, flying pixels.
//! * [`cloud`] — oriented clouds, PCA normals, voxels, model/query clouds, coverage.
//! * [`fitting`] — surflet-pair hash table and per-particle fitting (§6.3.2).
//! * [`estimate`](mod@estimate) — mean-shift (§6.3.2) and mean-shift + clustering (§7.3.1).
//! * [`ply`] — ASCII PLY export.
//! * [`params`] — every tunable with its default.
//! * [`model`] — the object model, built once per object: [`ObjectModel`].
//! * [`pipeline`] — one grasp-world trial end to end: [`place`], [`observe`], [`perceive`].
//! * [`truth`] — ground-truth analyses (symmetry, part visibility, yaw modes).
//!
//! ```no_run
//! use std::sync::Arc;
//! use rand::SeedableRng;
//! use rand_chacha::ChaCha8Rng;
//! use nalgebra::Point3;
//! use spamplan::mujoco::{Data, Model, ObjKind};
//! use spamplan::perception::*;
//!
//! let model = Arc::new(Model::from_file("tests/data/perception/jug.xml")?);
//! let body = model.id(ObjKind::Body, "object")?;
//! let joint = model.id(ObjKind::Joint, "object_free")?;
//! let mut data = Data::new(model)?;
//! let geoms = subtree_geoms(&data, body);
//! let p = PerceptionParams::default();
//! let cam = DepthCamera::new(p.camera.clone());
//! let mut rng = ChaCha8Rng::seed_from_u64(1);
//! // Model: 7 views at the canonical pose, object frame.
//! let canonical = data.free_joint_pose(joint)?;
//! let cloud = model_cloud(&data, &cam, &p.layout, &geoms, &canonical, &p.cloud, &mut rng);
//! let table = ModelTable::build(cloud, &p.fitting, 1);
//! // Query: 3 random views of the object wherever it is now (world frame).
//! data.forward()?;
//! let at = Point3::from(data.free_joint_pose(joint)?.translation.vector);
//! let scene = QueryScene {
//!     data: &data,
//!     camera: &cam,
//!     layout: &p.layout,
//!     object_geoms: &geoms,
//!     object_position: &at,
//! };
//! let (query, _views) = query_cloud(&scene, 3, &p.cloud, &mut rng);
//! let belief = table.belief(&query, 7);
//! let est = estimate(&belief, Estimator::MeanShiftClustering, &p.estimate).unwrap();
//! let weighted: Vec<_> = belief.particles.iter().map(|p| (p.pose, p.weight)).collect();
//! let hypotheses = spamplan::belief::hypotheses::Hypotheses::sample(&weighted, &est.pose, 5, &mut rng);
//! # let _ = hypotheses;
//! # Ok::<(), spamplan::mujoco::MjError>(())
//! ```

pub mod calibration;
pub mod camera;
pub mod cloud;
pub mod estimate;
pub mod fitting;
pub mod model;
pub mod params;
pub mod pipeline;
pub mod ply;
pub mod sensor;
pub mod symmetry;
pub mod truth;

pub use crate::geometry::PoseError;
pub use camera::{body_geoms, look_at, subtree_geoms, DepthCamera, View};
pub use cloud::{
    coverage, merge_views, model_cloud, pca_normals, query_cloud, query_views, Cloud, PointIndex,
    QueryScene,
};
pub use estimate::{estimate, Cluster, Estimate, Estimator};
pub use fitting::{pair_feature, pair_frame, ModelTable};
pub use model::{model_layout, ObjectModel};
pub use params::{
    CameraParams, CloudParams, EstimateParams, FittingParams, PerceptionParams, ViewLayout,
};
pub use pipeline::{observe, perceive, place, Estimated, Perception, Placed, Timings};
pub use ply::{ply_string, posed_top_particles, write_fit, write_ply};
pub use sensor::{PixelNoise, SensorModel};
