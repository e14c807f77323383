//! Closing the hand on a candidate (the second step of
//! [`super::synthesize`]): the arm holds the candidate's wrist pose with the
//! hand open beside the object at rest on the table; the hand servos then
//! close every finger together towards a fist while the object is held fixed
//! (the executor's `glued` mode, so the first finger cannot push it away
//! before the others arrive). Each finger's flexion angles at its first
//! contact with the object, plus an overshoot, become the grasp's joint
//! targets: the servos then press with torque = gain × overshoot. A finger
//! that never touches stays open.

use anyhow::Result;
use nalgebra::Isometry3;

use crate::grasp::execution::execute::{execute, start_data, ExecParams, StepInfo, Verdict};
use crate::grasp::execution::lift::{finger_of_geom, fingers_touching};
use crate::grasp::execution::quality::{grasp_quality, QualityParams};
use crate::grasp::planning::robot::config;
use crate::world::joints::{NUM_ARM, NUM_HAND};
use crate::world::object::HandJoints;
use crate::world::GraspWorld;

/// How the hand closes (units in the field docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosingParams {
    /// Flexion targets of the fist the fingers close towards (rad).
    pub fist: f64,
    /// Past first contact, the fingers' targets (rad): they barely push
    /// before the thumb arrives (the shipped grasps' rule).
    pub finger_overshoot: f64,
    /// Past first contact, the thumb's targets (rad): it squeezes the object
    /// against the fingers (5 N m/rad × 0.3 rad = 1.5 N m, the servo cap).
    pub thumb_overshoot: f64,
}

impl Default for ClosingParams {
    fn default() -> Self {
        ClosingParams {
            fist: 1.4,
            finger_overshoot: 0.04,
            thumb_overshoot: 0.3,
        }
    }
}

/// What closing found.
#[derive(Debug, Clone, PartialEq)]
pub struct Closed {
    /// The grasp's joint targets.
    pub joints: HandJoints,
    /// Fingers that touched the object (thumb first).
    pub touched: [bool; 5],
    /// Ferrari–Canny ε of the contacts with the hand closed on the fixed object.
    pub epsilon: f64,
}

/// Closes the hand at arm configuration `arm` (the candidate's wrist pose)
/// on the object resting at `pose` in `world` (module docs).
pub fn close_on(
    world: &GraspWorld,
    pose: &Isometry3<f64>,
    arm: &[f64; NUM_ARM],
    params: &ClosingParams,
) -> Result<Closed> {
    let world = GraspWorld {
        initial_pose: *pose,
        ..world.clone()
    };
    let open = [0.0; NUM_HAND];
    let mut fist = [0.0; NUM_HAND];
    for f in 0..5 {
        fist[3 * f + 1] = params.fist;
        fist[3 * f + 2] = params.fist;
    }
    let mut data = start_data(&world, &config(arm, &open))?;
    let fingers = finger_of_geom(&world);
    let mut first: [Option<(f64, f64)>; 5] = [None; 5];
    let mut monitor = |st: &StepInfo| -> Verdict {
        let touching = fingers_touching(&world, st.data, &fingers);
        if let Ok(q) = world.hand_q(st.data) {
            for f in 0..5 {
                if touching[f] && first[f].is_none() {
                    first[f] = Some((q[3 * f + 1], q[3 * f + 2]));
                }
            }
        }
        Verdict::Continue
    };
    let exec = ExecParams {
        glued: true,
        ..ExecParams::default()
    };
    let trajectory = [config(arm, &open), config(arm, &fist)];
    let _ = execute(&world, &mut data, &trajectory, &exec, &mut monitor);
    let epsilon = grasp_quality(&world, &data, &QualityParams::default()).unwrap_or(0.0);
    let mut q = [0.0; NUM_HAND];
    let limit = std::f64::consts::FRAC_PI_2;
    for (f, at) in first.iter().enumerate() {
        if let Some((prox, mid)) = at {
            let over = if f == 0 {
                params.thumb_overshoot
            } else {
                params.finger_overshoot
            };
            q[3 * f + 1] = (prox + over).min(limit);
            q[3 * f + 2] = (mid + over).min(limit);
        }
    }
    Ok(Closed {
        joints: HandJoints::from_array(&q),
        touched: first.map(|f| f.is_some()),
        epsilon,
    })
}
