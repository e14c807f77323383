//! The object poses the push RRT works on (Alg. 1, §5.3.1): validating a
//! goal or start, settling the object at a pose, and RANDOM_STATE over the
//! polyflap's resting classes.

use std::f64::consts::PI;
use std::time::Duration;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use crate::mujoco::{Data, State};
use crate::push::actions::uniform;
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::rrt::PlanError;
use crate::push::world::PushWorld;

/// Checks that a pose is finite, has a unit rotation (|q| within 1e-6 of 1)
/// and that its position lies in the world's workspace (for the finger: its
/// envelope; for the Katana: the sector of [`Katana::workspace`](crate::push::Katana::workspace)).
/// Goals, user-given starts and RRT nodes must pass this.
pub fn validate_pose(world: &PushWorld, x: &Isometry3<f64>) -> Result<(), String> {
    validate_in(
        x,
        |t| world.in_workspace(t),
        "the workspace (the pusher's reach)",
    )
}

/// [`validate_pose`] against the world's reach, which contains the workspace:
/// the root of a re-plan is the observed pose, which may lie a little outside
/// the workspace after an executed push ([`Katana::reach`](crate::push::Katana::reach)).
pub fn validate_start(world: &PushWorld, x: &Isometry3<f64>) -> Result<(), String> {
    validate_in(x, |t| world.in_reach(t), "the pusher's reach")
}

fn validate_in(
    x: &Isometry3<f64>,
    inside: impl Fn(&Vector3<f64>) -> bool,
    region: &str,
) -> Result<(), String> {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    if !t.iter().chain(q.coords.iter()).all(|v| v.is_finite()) {
        return Err(format!("pose has a non-finite component: {x:?}"));
    }
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(format!(
            "rotation is not a unit quaternion (|q| = {})",
            q.norm()
        ));
    }
    if !inside(&t) {
        return Err(format!(
            "position ({:.3}, {:.3}, {:.3}) m is outside {region}",
            t.x, t.y, t.z
        ));
    }
    Ok(())
}

/// The settled MuJoCo state with the object placed at `x` and the pusher at home.
pub fn settled_state(
    world: &PushWorld,
    pusher: &dyn Pusher,
    x: &Isometry3<f64>,
    params: &PushParams,
) -> Result<(State, Isometry3<f64>), PlanError> {
    settle_at(world, pusher, x, params).map(|s| (s.state, s.pose))
}

/// [`settled_state`] with what the settling cost.
pub(crate) struct Settled {
    pub state: State,
    pub pose: Isometry3<f64>,
    /// `mj_step` calls made and the wall time inside them.
    pub steps: usize,
    pub step_time: Duration,
}

pub(crate) fn settle_at(
    world: &PushWorld,
    pusher: &dyn Pusher,
    x: &Isometry3<f64>,
    params: &PushParams,
) -> Result<Settled, PlanError> {
    // A fresh Data (not a pooled one): the start state is built from the
    // model's defaults, not restored, so nothing may be left over in it.
    let mut d = Data::new(world.model.clone())?;
    d.set_free_joint_pose(world.object_joint, x)?;
    pusher.place(&mut d, &pusher.home());
    d.forward()?;
    let (settled, _) = world.settle(&mut d, &params.settle)?;
    if !settled {
        return Err(PlanError::InvalidStart(
            "the object does not come to rest at the start pose".into(),
        ));
    }
    Ok(Settled {
        pose: world.object_pose(&d)?,
        state: d.save(),
        steps: d.steps_taken() as usize,
        step_time: d.step_time(),
    })
}

/// The polyflap's stable resting orientations before yaw (see the module docs).
pub fn resting_orientations() -> [UnitQuaternion<f64>; 3] {
    let y = Vector3::y_axis();
    [
        UnitQuaternion::identity(), // flange_a flat, flange_b up
        UnitQuaternion::from_axis_angle(&y, -PI / 2.0), // flange_b flat, flange_a up
        UnitQuaternion::from_axis_angle(&y, 3.0 * PI / 4.0), // inverted V on both edges
    ]
}

/// The resting classes' letters, in the order of [`resting_orientations`]:
/// a (flange_a flat), b (flange_b flat), v (the inverted V).
pub const RESTING_CLASSES: [char; 3] = ['a', 'b', 'v'];

/// The resting orientation of class `c` ([`RESTING_CLASSES`]), if it is one.
pub fn resting_class(c: char) -> Option<UnitQuaternion<f64>> {
    let i = RESTING_CLASSES.iter().position(|&k| k == c)?;
    Some(resting_orientations()[i])
}

/// RANDOM_STATE(): a resting pose in the workspace (or `None` after `tries`).
pub fn random_state<R: Rng>(
    world: &PushWorld,
    tries: usize,
    rng: &mut R,
) -> Option<Isometry3<f64>> {
    let r = world.workspace.region;
    let rest = resting_orientations();
    for _ in 0..tries {
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), uniform(rng, -PI, PI));
        let q = yaw * rest[rng.gen_range(0..rest.len())];
        let p = Vector3::new(
            uniform(rng, r.min.x, r.max.x),
            uniform(rng, r.min.y, r.max.y),
            world.rest_height(&q),
        );
        if world.in_workspace(&p) {
            return Some(Isometry3::from_parts(Translation3::from(p), q));
        }
    }
    None
}
