//! Perception (Ch. 6–7): virtual depth views → oriented clouds → surflet-pair
//! model fitting → a particle belief over the object pose → one estimate.
//!
//! * [`camera`] — depth camera by `mj_ray`, segmentation by geom id, view layout.
//! * [`cloud`] — oriented clouds, PCA normals, voxels, model/query clouds, coverage.
//! * [`fitting`] — surflet-pair hash table and per-particle fitting (§6.3.2).
//! * [`belief`] — weighted particles and their spread.
//! * [`estimate`] — mean-shift (§6.3.2) and mean-shift + clustering (§7.3.1).
//! * [`ply`] — ASCII PLY export.
//! * [`params`] — every tunable with its default.

pub mod belief;
pub mod camera;
pub mod cloud;
pub mod estimate;
pub mod fitting;
pub mod params;
pub mod ply;
pub mod se3;

pub use belief::{Belief, Particle, Spread};
pub use camera::{body_geoms, look_at, subtree_geoms, DepthCamera, View};
pub use cloud::{coverage, merge_views, model_cloud, pca_normals, query_cloud, Cloud, PointIndex};
pub use estimate::{estimate, pose_error, Cluster, Estimate, Estimator, PoseError};
pub use fitting::{pair_feature, pair_frame, ModelTable};
pub use params::{
    CameraParams, CloudParams, EstimateParams, FittingParams, PerceptionParams, ViewLayout,
};
pub use ply::{ply_string, posed_top_particles, write_fit, write_ply};
