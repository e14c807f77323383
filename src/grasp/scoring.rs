//! How a strategy run is scored (§7.3.6): the grasp-configuration error
//! between the target grasp at the final estimate and at the truth, and its
//! printed form.

use nalgebra::{Isometry3, UnitQuaternion};

use crate::grasp::scenario::Scenario;
use crate::perception::PoseError;

/// Success tolerance (§7.3.6, a user-defined threshold in the thesis): the
/// reached grasp's wrist within 2 cm and 10° of the target grasp on the true
/// object.
pub const GRASP_TOLERANCE_M: f64 = 0.02;
pub const GRASP_TOLERANCE_DEG: f64 = 10.0;

/// The hand converged to the target grasp: a grasp-configuration error
/// ([`grasp_error`]) of `linear_m` (m) and `deg` (degrees) within
/// [`GRASP_TOLERANCE_M`] and [`GRASP_TOLERANCE_DEG`].
pub fn converged(linear_m: f64, deg: f64) -> bool {
    linear_m <= GRASP_TOLERANCE_M && deg <= GRASP_TOLERANCE_DEG
}

/// The grasp-configuration error (§7.3.6): wrist of the target grasp at
/// `est` vs at `truth`, translation (m) and rotation (degrees), taking the
/// best over the object's symmetries: every discrete turn
/// ([`Scenario::turns`], e.g. a box's half turns) and, for a solid of
/// revolution, every spin about its axis in 5° steps. A grasp equivalent to
/// the target under a symmetry of the object is the target grasp.
pub fn grasp_error(s: &Scenario, est: &Isometry3<f64>, truth: &Isometry3<f64>) -> (f64, f64) {
    let w = s.object.grasp.wrist_pose();
    let at_truth = truth * w;
    let spins: Vec<UnitQuaternion<f64>> = match &s.symmetry {
        Some(a) => (0..72)
            .map(|k| UnitQuaternion::from_axis_angle(a, k as f64 * 5f64.to_radians()))
            .collect(),
        None => vec![UnitQuaternion::identity()],
    };
    // a turn about the revolution axis is one of the spins already
    let about_axis = |t: &Isometry3<f64>| {
        s.symmetry
            .as_ref()
            .is_some_and(|a| (t.rotation * a.into_inner()).dot(a) > 1.0 - 1e-9)
    };
    let turns = std::iter::once(Isometry3::identity())
        .chain(s.turns.iter().copied().filter(|t| !about_axis(t)));
    let mut best = (f64::INFINITY, f64::INFINITY);
    for turn in turns {
        for spin in &spins {
            let e = est * turn * Isometry3::from_parts(Default::default(), *spin) * w;
            let lin = (e.translation.vector - at_truth.translation.vector).norm();
            let ang = e.rotation.angle_to(&at_truth.rotation).to_degrees();
            if lin + 0.001 * ang < best.0 + 0.001 * best.1 {
                best = (lin, ang);
            }
        }
    }
    best
}

/// Pose error helper for reports: "12.3 mm / 4.5°".
pub fn fmt_error(e: &PoseError) -> String {
    format!("{:.1} mm / {:.1}°", e.trans * 1e3, e.rot_deg)
}
