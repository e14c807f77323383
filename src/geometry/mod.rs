//! Geometry on SE(3): poses, the thesis's pose metric, rotation statistics and
//! the KD-tree over an object's point cloud.

pub mod cloud_tree;
pub mod pose;
pub mod sampling;
pub mod se3;

pub use cloud_tree::CloudTree;

/// Spheres (world centre, radius m) covering a body, e.g. one finger's links.
pub type Spheres = Vec<(nalgebra::Point3<f64>, f64)>;

/// Appends to `out` spheres of `radius` along the axis (local z) of the
/// capsule at `pose` with half-length `half` (m), at most `spacing` apart,
/// both ends included: their union lies within
/// `radius − √(radius² − (spacing/2)²)` of the capsule's surface.
pub fn capsule_spheres(
    pose: &nalgebra::Isometry3<f64>,
    radius: f64,
    half: f64,
    spacing: f64,
    out: &mut Spheres,
) {
    let n = ((2.0 * half / spacing).ceil() as usize).max(1);
    for k in 0..=n {
        let z = -half + 2.0 * half * k as f64 / n as f64;
        out.push((pose * nalgebra::Point3::new(0.0, 0.0, z), radius));
    }
}
pub use pose::{
    quaternion_distance, rot_angle, rot_angle_dot, rot_distance, trans_distance, GoalError,
    PoseError, PoseMetric, Satisfied,
};
