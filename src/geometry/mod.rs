//! Geometry on SE(3): poses and the thesis's pose metric.

pub mod pose;

pub use pose::{rot_angle, rot_distance, trans_distance, PoseError, PoseMetric, Satisfied};
