//! Geometry on SE(3): poses, the thesis's pose metric, rotation statistics and
//! the KD-tree over an object's point cloud.

pub mod cloud_tree;
pub mod pose;
pub mod sampling;
pub mod se3;

pub use cloud_tree::CloudTree;

/// Spheres (world centre, radius m) covering a body, e.g. one finger's links.
pub type Spheres = Vec<(nalgebra::Point3<f64>, f64)>;
pub use pose::{
    quaternion_distance, rot_angle, rot_angle_dot, rot_distance, trans_distance, GoalError,
    PoseError, PoseMetric, Satisfied,
};
