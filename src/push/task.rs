//! Push tasks (thesis §5.4.1–5.4.2): a start and a goal pose of the polyflap.
//!
//! * [`PushTask::thesis_example`] — the task of Fig. 5.3 / 1.3: the goal is
//!   translated 28 cm and rotated 90° from the start, and the rotation is the
//!   one that tips the polyflap over from one flange onto the other;
//! * [`PushTask::random`] — random start and goal resting poses in the
//!   workspace, as in the 30 random trials of §5.4.3;
//! * [`PushTask::validate`] — the checks [`build_rrt`](crate::push::build_rrt) makes
//!   before planning, callable up front.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use crate::geometry::{rot_angle, trans_distance};

use crate::push::actions::uniform;
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::rrt::{resting_orientations, settled_state, validate_pose, PlanError};
use crate::push::world::PushWorld;
use crate::seed::{derive_rng, stream};

/// Translation of the Fig. 5.3 goal from its start (m), thesis §5.4.2.
pub const THESIS_TRANSLATION: f64 = 0.28;
/// Rotation of the Fig. 5.3 goal from its start (rad), thesis §5.4.2.
pub const THESIS_ROTATION: f64 = PI / 2.0;
/// [`PushTask::random`]: start and goal differ by at least this translation (m) ...
pub const RANDOM_MIN_TRANS: f64 = 0.10;
/// ... or at least this rotation (rad, 45°).
pub const RANDOM_MIN_ROT: f64 = PI / 4.0;
/// A drawn pose is used only if MuJoCo settles it within this distance (m) ...
const SETTLE_TOL_TRANS: f64 = 0.01;
/// ... and this rotation (rad, 3°): it really is a resting pose.
const SETTLE_TOL_ROT: f64 = 3.0 * PI / 180.0;
/// Draws of [`PushTask::random`] before it gives up.
const RANDOM_TRIES: usize = 200;

/// A start and a goal pose of the object frame (world frame; m, unit quaternions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushTask {
    pub start: Isometry3<f64>,
    pub goal: Isometry3<f64>,
}

impl PushTask {
    /// The Fig. 5.3 task (§5.4.2): "the goal pose is translated by 28 cm and
    /// rotated by 90 degrees", and the polyflap has to be tipped over.
    ///
    /// * Start: flange_a flat on the table, flange_b upright, the fold line at
    ///   the middle radius of the workspace, 14 cm to the right of the
    ///   workspace's centre line (for the Katana: azimuth −asin(0.14/r_mid)
    ///   about the base axis, i.e. −0.45 rad at r_mid = 0.32 m), with flange_a
    ///   pointing radially away from the base.
    /// * Goal: the start rotated by exactly 90° about the object's own y axis
    ///   (the fold line), `R_goal = R_start · R_y(−90°)`: flange_b flat
    ///   pointing back towards the base, flange_a upright — the other resting
    ///   class, so only a tip-over reaches it, never a slide or a yaw. Its
    ///   fold line is 28 cm from the start's, mirrored across the centre line
    ///   (azimuth +asin(0.14/r_mid)), on the table.
    ///
    /// For a box workspace (the slide finger) the centre line is the box's
    /// x axis through its centre and "radially" means +x.
    ///
    /// Errors if either pose is outside the workspace or does not rest there
    /// in MuJoCo (settled with `pusher` parked at home, within 1 cm / 3°).
    pub fn thesis_example(world: &PushWorld, pusher: &dyn Pusher) -> Result<PushTask, PlanError> {
        let half = THESIS_TRANSLATION / 2.0;
        let (p_start, p_goal, out) = match world.workspace.sector {
            Some(s) => {
                let r = 0.5 * (s.r_min + s.r_max);
                let az = (half / r).asin();
                let a = s.at(r, -az, 0.0);
                let b = s.at(r, az, 0.0);
                (a, b, -az)
            }
            None => {
                let r = world.workspace.region;
                let c = (r.min + r.max) / 2.0;
                (
                    Vector3::new(c.x, c.y - half, 0.0),
                    Vector3::new(c.x, c.y + half, 0.0),
                    0.0,
                )
            }
        };
        let q_start = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), out);
        let q_goal =
            q_start * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -THESIS_ROTATION);
        let task = PushTask {
            start: resting(world, p_start, q_start),
            goal: resting(world, p_goal, q_goal),
        };
        task.validate(world)?;
        let params = PushParams::default();
        for (x, wrap) in [
            (task.goal, PlanError::InvalidGoal as fn(String) -> PlanError),
            (task.start, PlanError::InvalidStart),
        ] {
            let (_, settled) = settled_state(world, pusher, &x, &params).map_err(|e| match e {
                PlanError::InvalidStart(m) => wrap(m),
                e => e,
            })?;
            if !rests_at(&x, &settled) {
                return Err(wrap(format!(
                    "{x:?} is not a resting pose (settles at {settled:?})"
                )));
            }
        }
        Ok(task)
    }

    /// A random task from `seed` (§5.4.3: "from a randomised starting pose,
    /// towards a randomly chosen goal pose"), on the two flat resting classes
    /// (flange_a flat or flange_b flat, the poses of the thesis's figures).
    /// Each pose: the object frame uniform over the workspace (x–y, rejection
    /// from its bounding box), a flat class chosen uniformly, a uniform yaw in
    /// [−π, π). Each is settled in MuJoCo with the pusher at home and kept only
    /// if it stays within 1 cm / 3° of the draw and inside the workspace; the
    /// settled pose is used. The goal is redrawn until it is at least 10 cm or
    /// 45° from the start. The result depends only on `seed`.
    ///
    /// Why not the inverted V as well (it is a resting class, and RANDOM_STATE
    /// of the RRT samples it for exploration): reaching it needs the object
    /// balanced onto both flange edges, which straight pushes rarely leave it
    /// in; with the Katana, 0 of 2 V goals were reached in 300 iterations
    /// (90° left over). [`PushTask::random_any`] includes it.
    pub fn random(
        world: &PushWorld,
        pusher: &dyn Pusher,
        seed: u64,
    ) -> Result<PushTask, PlanError> {
        random_in(world, pusher, seed, &resting_orientations()[..2])
    }

    /// As [`PushTask::random`], with all three resting classes (the inverted V too),
    /// as RANDOM_STATE draws them.
    pub fn random_any(
        world: &PushWorld,
        pusher: &dyn Pusher,
        seed: u64,
    ) -> Result<PushTask, PlanError> {
        random_in(world, pusher, seed, &resting_orientations())
    }

    /// The checks of `build_rrt`, before planning: both poses finite, unit
    /// rotations, inside the workspace (goal errors first, as `build_rrt`).
    pub fn validate(&self, world: &PushWorld) -> Result<(), PlanError> {
        validate_pose(world, &self.goal).map_err(PlanError::InvalidGoal)?;
        validate_pose(world, &self.start).map_err(PlanError::InvalidStart)
    }

    /// Translation (m) and rotation (degrees) from start to goal.
    pub fn separation(&self) -> (f64, f64) {
        (
            trans_distance(&self.start, &self.goal),
            rot_angle(&self.start.rotation, &self.goal.rotation).to_degrees(),
        )
    }
}

/// The random task of [`PushTask::random`] with the resting classes `classes`.
fn random_in(
    world: &PushWorld,
    pusher: &dyn Pusher,
    seed: u64,
    classes: &[UnitQuaternion<f64>],
) -> Result<PushTask, PlanError> {
    let mut rng = derive_rng(seed, &[stream::PUSH_TASK_POSES]);
    let params = PushParams::default();
    let region = world.workspace.region;
    let mut draw = || -> Result<Option<Isometry3<f64>>, PlanError> {
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), uniform(&mut rng, -PI, PI));
        let q = yaw * classes[rng.gen_range(0..classes.len())];
        let p = Vector3::new(
            uniform(&mut rng, region.min.x, region.max.x),
            uniform(&mut rng, region.min.y, region.max.y),
            0.0,
        );
        if !world.in_workspace(&p) {
            return Ok(None);
        }
        let x = resting(world, p, q);
        let (_, settled) = match settled_state(world, pusher, &x, &params) {
            Ok(s) => s,
            Err(PlanError::InvalidStart(_)) => return Ok(None),
            Err(e) => return Err(e),
        };
        let stays = rests_at(&x, &settled) && world.in_workspace(&settled.translation.vector);
        Ok(stays.then_some(settled))
    };
    let mut start = None;
    for _ in 0..RANDOM_TRIES {
        if let Some(x) = draw()? {
            start = Some(x);
            break;
        }
    }
    let start = start.ok_or_else(|| PlanError::InvalidStart("no resting start found".into()))?;
    for _ in 0..RANDOM_TRIES {
        let Some(goal) = draw()? else { continue };
        let far = trans_distance(&start, &goal) >= RANDOM_MIN_TRANS
            || rot_angle(&start.rotation, &goal.rotation) >= RANDOM_MIN_ROT;
        if far {
            return Ok(PushTask { start, goal });
        }
    }
    Err(PlanError::InvalidGoal(
        "no resting goal far enough from the start".into(),
    ))
}

/// Whether MuJoCo's settled pose is (within 1 cm / 3°) the pose it started from.
pub(crate) fn rests_at(x: &Isometry3<f64>, settled: &Isometry3<f64>) -> bool {
    trans_distance(x, settled) < SETTLE_TOL_TRANS
        && rot_angle(&x.rotation, &settled.rotation) < SETTLE_TOL_ROT
}

/// The pose with orientation `q` whose fold line is above `p` (x–y) and whose
/// lowest corner touches the table.
pub(crate) fn resting(
    world: &PushWorld,
    p: Vector3<f64>,
    q: UnitQuaternion<f64>,
) -> Isometry3<f64> {
    let z = world.rest_height(&q);
    Isometry3::from_parts(Translation3::new(p.x, p.y, z), q)
}
