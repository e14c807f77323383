//! SAMPLE_RANDOM_ACTIONS(x, N), thesis §5.3.2.
//!
//! "First a pair of points are randomly generated, each from a uniform
//! distribution on two different surfaces of the object, neither of which is in
//! contact with any other surface. These are then linked along a straight line
//! path, which is extended away from the object in space by a fixed distance d
//! from each surface point. [...] converted into joint space via an inverse
//! kinematics solver, and a [...] path planner is used to generate the
//! trajectory in joint space."
//!
//! Our reading, where the text is silent:
//! * a face is one of the 12 box faces of the two flanges; points falling
//!   inside the other flange (internal to the L) are redrawn;
//! * the finger enters through the first face and leaves through the second
//!   (the line points into the object at p1 and out of it at p2), so the push
//!   goes *through* the object, and the tip's start is outside it: a ray from
//!   the start along the line must first hit the object;
//! * the tip centre follows the line; lines that would drive the tip into the
//!   table are not candidates;
//! * the approach is the pusher's own collision-free check
//!   ([`Pusher::approach_is_free`]) run on a scratch `Data` restored from the
//!   node's full state, so the object (and table) are where the push will
//!   meet them; only the pusher's joints are moved; the joint-space push is the pusher's
//!   `line_trajectory`, so pushes that leave the reach anywhere are dropped.
//!
//! Bit-level history: MuJoCo 2.2.2's `mj_kinematics` renormalises the free
//! joint's quaternion in `qpos` in place, and that is not idempotent in the
//! last bit (a settled state's quaternion can flip between two neighbouring
//! values on every call). Face points come from geom poses, so a candidate's
//! last bits depend on how many kinematics passes (IK, sweeps, re-parking)
//! the scratch `Data` saw since its restore. That is deterministic — the same
//! seed makes the same calls on any thread count — and is kept as it is:
//! code that replaces an `mj_forward` here by a cheaper call keeps exactly one
//! `mj_kinematics` in its place, so candidates stay bitwise the same.

use nalgebra::Vector3;
use rand::seq::SliceRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::mujoco::{Data, MjResult, State};

use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::world::{Face, PushWorld, SurfacePoint};
use crate::seed::derive_rng;

/// One candidate push u: a straight fingertip line through the object.
#[derive(Debug, Clone, PartialEq)]
pub struct Push {
    /// Entry point on the first face (world frame, m) and its face.
    pub entry: SurfacePoint,
    /// Exit point on the second face.
    pub exit: SurfacePoint,
    /// Tip centre at the start: `entry − d·dir`.
    pub start: Vector3<f64>,
    /// Tip centre at the end: `exit + d·dir`.
    pub end: Vector3<f64>,
    /// Joint-space waypoints from start to end (first = IK of start, last = IK of end).
    pub waypoints: Vec<Vec<f64>>,
}

impl Push {
    /// Unit direction of the push line.
    pub fn direction(&self) -> Vector3<f64> {
        (self.end - self.start).normalize()
    }

    /// Length of the tip's path (m).
    pub fn length(&self) -> f64 {
        (self.end - self.start).norm()
    }

    pub fn q_start(&self) -> &[f64] {
        &self.waypoints[0]
    }

    pub fn q_end(&self) -> &[f64] {
        self.waypoints.last().map(|q| q.as_slice()).unwrap_or(&[])
    }
}

/// Minimum |cos| between the push line and the entry/exit face normals: the
/// line must really enter/leave through the face, not graze it.
const MIN_FACE_COS: f64 = 0.1;
/// Surface points closer than this (m) give no usable line.
const MIN_POINT_GAP: f64 = 0.005;

/// Prepares `scratch` at `state` with the pusher parked at home, and lists the
/// faces that touch nothing. Returns the free faces.
pub fn free_faces(
    world: &PushWorld,
    pusher: &dyn Pusher,
    scratch: &mut Data,
    state: &State,
) -> MjResult<Vec<Face>> {
    scratch.restore(state)?;
    pusher.place(scratch, &pusher.home());
    // Contacts only (no constraint solve): all that touching_faces reads.
    scratch.collision()?;
    let touching = world.touching_faces(scratch)?;
    Ok(Face::all()
        .into_iter()
        .filter(|f| !touching[f.index()])
        .collect())
}

/// One attempt at a push from two random free faces; `None` if this draw is not
/// a candidate (inside the L, tangent line, into the table, unreachable, or the
/// approach collides). `scratch` must hold the state with the pusher at home
/// (see [`free_faces`]); the pusher's joints in it are overwritten.
pub fn try_random_push(
    world: &PushWorld,
    pusher: &dyn Pusher,
    scratch: &mut Data,
    faces: &[Face],
    params: &PushParams,
    rng: &mut ChaCha8Rng,
) -> MjResult<Option<Push>> {
    // §5.3.2: two random points, each uniform on a different free face.
    let pair: Vec<Face> = faces.choose_multiple(rng, 2).copied().collect();
    if pair.len() < 2 {
        return Ok(None);
    }
    let (Some(p1), Some(p2)) = (
        world.sample_on_face(scratch, pair[0], rng)?,
        world.sample_on_face(scratch, pair[1], rng)?,
    ) else {
        return Ok(None);
    };
    line_push(world, pusher, scratch, p1, p2, params)
}

/// The push along the straight line from surface point `p1` (in) to `p2`
/// (out), extended by d beyond each, if it is a candidate: it enters and
/// leaves through the faces, stays clear of the table, meets the object
/// first, is reachable along its whole line and has a collision-free
/// approach. `scratch` as for [`try_random_push`].
pub fn line_push(
    world: &PushWorld,
    pusher: &dyn Pusher,
    scratch: &mut Data,
    p1: SurfacePoint,
    p2: SurfacePoint,
    params: &PushParams,
) -> MjResult<Option<Push>> {
    // Join them by a straight line through the object: in at p1, out at p2.
    let gap = p2.point - p1.point;
    if gap.norm() < MIN_POINT_GAP {
        return Ok(None);
    }
    let dir = gap.normalize();
    if dir.dot(&p1.normal) > -MIN_FACE_COS || dir.dot(&p2.normal) < MIN_FACE_COS {
        return Ok(None);
    }
    // Extend the line by d beyond each surface point.
    let start = p1.point - dir * params.extension;
    let end = p2.point + dir * params.extension;
    let lowest = start.z.min(end.z) - pusher.tip_radius();
    if lowest < world.table_top + params.table_clearance {
        return Ok(None);
    }
    // The start must lie outside the object with nothing in between: the
    // first thing a ray from the start meets along the line is the object.
    let first_hit = scratch.ray(&start, &dir, None, true, None);
    match first_hit {
        Some((dist, geom)) if world.is_object_geom(geom) && dist <= params.extension + 1e-6 => {}
        _ => return Ok(None),
    }
    // Both ends (and the line between) into joint space by IK.
    let home = pusher.home();
    let Some(q_start) = pusher.solve_ik(scratch, &start, &home) else {
        return Ok(None);
    };
    let Some(waypoints) =
        pusher.line_trajectory(scratch, &start, &end, params.waypoint_step, &q_start)
    else {
        return Ok(None);
    };
    // A collision-free approach to the start.
    if !pusher.approach_is_free(scratch, &q_start)? {
        return Ok(None);
    }
    Ok(Some(Push {
        entry: p1,
        exit: p2,
        start,
        end,
        waypoints,
    }))
}

/// Draws one candidate with up to `params.sample_attempts` attempts.
pub fn sample_random_action(
    world: &PushWorld,
    pusher: &dyn Pusher,
    scratch: &mut Data,
    state: &State,
    params: &PushParams,
    rng: &mut ChaCha8Rng,
) -> MjResult<Option<Push>> {
    let faces = free_faces(world, pusher, scratch, state)?;
    let home = pusher.home();
    for _ in 0..params.sample_attempts {
        if let Some(push) = try_random_push(world, pusher, scratch, &faces, params, rng)? {
            return Ok(Some(push));
        }
        // The pusher's joints may have moved during IK/approach checks: park it
        // again. Only poses matter to the next draw (face points, the ray,
        // IK), so kinematics suffices; nothing is stepped on `scratch` before
        // a restore. (One `mj_kinematics` per attempt, as the `mj_forward`
        // this replaces: it renormalises the object's quaternion in qpos,
        // which moves its last bits, so the number of calls shows in the
        // sampled points; see the module notes.)
        pusher.place(scratch, &home);
        scratch.kinematics()?;
    }
    Ok(None)
}

/// SAMPLE_RANDOM_ACTIONS(x, N): up to `n` candidate pushes at the state `state`
/// (the object at x). Candidate `i` draws from its own stream
/// `derive_rng(seed, [i])`, so the result is the same on any number of threads;
/// slots that found nothing in `params.sample_attempts` attempts are dropped
/// (order of the others is kept). Runs on the current rayon pool, one `Data`
/// per worker from the world's pool ([`PushWorld::with_data`]).
pub fn sample_random_actions(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    n: usize,
    params: &PushParams,
    seed: u64,
) -> MjResult<Vec<Push>> {
    let found: Vec<MjResult<Option<Push>>> = crate::push::batches::run(|| {
        (0..n)
            .into_par_iter()
            .map(|i| {
                world.with_data(|scratch| {
                    let mut rng = derive_rng(seed, &[i as u64]);
                    sample_random_action(world, pusher, scratch, state, params, &mut rng)
                })?
            })
            .collect()
    });
    let mut out = Vec::with_capacity(n);
    for r in found {
        if let Some(p) = r? {
            out.push(p);
        }
    }
    Ok(out)
}

/// A uniform draw in [lo, hi] (helper shared by the samplers).
pub(crate) fn uniform<R: Rng>(rng: &mut R, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        rng.gen_range(lo..=hi)
    } else {
        lo
    }
}
