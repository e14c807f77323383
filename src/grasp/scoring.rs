//! How a strategy run is scored (§7.3.6): the grasp-configuration error
//! between the target grasp at the final estimate and at the truth, and its
//! printed form.

use nalgebra::{Isometry3, UnitQuaternion};

use crate::grasp::scenario::Scenario;
use crate::perception::PoseError;

/// The grasp-configuration error (§7.3.6): wrist of the target grasp at
/// `est` vs at `truth`, translation (m) and rotation (degrees), taking the
/// best spin about the symmetry axis of a solid of revolution.
pub fn grasp_error(s: &Scenario, est: &Isometry3<f64>, truth: &Isometry3<f64>) -> (f64, f64) {
    let w = s.object.grasp.wrist_pose();
    let at_truth = truth * w;
    let spins: Vec<f64> = match s.symmetry {
        Some(_) => (0..72).map(|k| k as f64 * 5f64.to_radians()).collect(),
        None => vec![0.0],
    };
    let mut best = (f64::INFINITY, f64::INFINITY);
    for phi in spins {
        let spin = match &s.symmetry {
            Some(a) => UnitQuaternion::from_axis_angle(a, phi),
            None => UnitQuaternion::identity(),
        };
        let e = est * Isometry3::from_parts(Default::default(), spin) * w;
        let lin = (e.translation.vector - at_truth.translation.vector).norm();
        let ang = e.rotation.angle_to(&at_truth.rotation).to_degrees();
        if lin + 0.001 * ang < best.0 + 0.001 * best.1 {
            best = (lin, ang);
        }
    }
    best
}

/// Pose error helper for reports: "12.3 mm / 4.5°".
pub fn fmt_error(e: &PoseError) -> String {
    format!("{:.1} mm / {:.1}°", e.trans * 1e3, e.rot_deg)
}
