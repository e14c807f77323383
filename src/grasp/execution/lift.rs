//! [`lift`]: the success test of a reached grasp (§6.3.5, §7.3.6: "on the
//! real robot, the success of the grasp is evaluated by lifting the object").
//!
//! From the state an [`crate::grasp::execution::execute::execute`] left (target grasp reached,
//! object free):
//!
//! 1. **Squeeze** (balanced): the flexion targets (`prox`, `mid`) of the
//!    fingers touching the object are raised — the thumb's by
//!    [`LiftParams::squeeze`] Δ, each of the n other touching fingers' by
//!    Δ/n — clamped to the joint range, ramped over
//!    [`LiftParams::squeeze_time`], then held as long again. The fingers are
//!    already blocked by the object, so this only raises the servo torques
//!    (kp 5 N m/rad × overshoot, capped at the 1.5 N m force range): a firmer
//!    grip, not a different grasp. Balanced because the thumb alone opposes
//!    the fingers: raising every finger by Δ pushed tall free objects (the
//!    coke bottle) over before the lift.
//! 2. **Lift**: the wrist (hand_base) pose the arm is *commanded* to is moved
//!    straight up by [`LiftParams::height`]: arm IK at 1 cm steps (each
//!    seeded with the previous solution), targets interpolated per control
//!    step at [`LiftParams::speed`].
//! 3. **Hold** [`LiftParams::hold_time`] with the targets fixed.
//!
//! Success: the object rose with the hand (object z gain ≥
//! [`LiftParams::min_rise`]) and stayed in the hand for the whole hold: the
//! object–wrist distance changed by at most [`LiftParams::max_slip`], and at
//! the end of the hold at least two fingers, the thumb among them, touch it
//! (any finger link), and the object does not touch the table.

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Vector3};

use crate::grasp::execution::execute::set_targets;
use crate::grasp::planning::ik::{solve, IkOptions};
use crate::mujoco::{Data, ObjKind};
use crate::world::grasp_world::{GraspWorld, RobotIds};
use crate::world::joints::{FINGERS, NUM_ARM};

/// Tunables of [`lift`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftParams {
    /// Added to every flexion target (rad). 0.3 rad × 5 N m/rad = the 1.5 N m
    /// force cap: the servos press as hard as the DLR/HIT II can.
    pub squeeze: f64,
    /// Ramp time of the squeeze (s); held as long again before lifting.
    pub squeeze_time: f64,
    /// Wrist lift (m): 10 cm.
    pub height: f64,
    /// Wrist lift speed (m/s): slow, so inertia does not shake the object loose.
    pub speed: f64,
    /// Hold after the lift (s).
    pub hold_time: f64,
    /// Least object z gain for success (m).
    pub min_rise: f64,
    /// Largest change of the object–wrist distance during the hold (m).
    pub max_slip: f64,
    pub ik: IkOptions,
}

impl Default for LiftParams {
    fn default() -> Self {
        LiftParams {
            squeeze: 0.3,
            squeeze_time: 0.2,
            height: 0.10,
            speed: 0.05,
            hold_time: 2.0,
            min_rise: 0.08,
            max_slip: 0.01,
            ik: IkOptions::default(),
        }
    }
}

/// What [`lift`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftResult {
    pub success: bool,
    /// Object z gain from before the squeeze to the end of the hold (m).
    pub object_rise: f64,
    /// Wrist z gain over the same span (m).
    pub hand_rise: f64,
    /// Largest change of the object–wrist distance during the hold (m).
    pub slip: f64,
    /// Fingers (any link) touching the object at the end, [`FINGERS`] order.
    pub fingers_at_end: [bool; 5],
    /// Share of hold steps with the thumb and ≥ 1 other finger touching.
    pub grip_share: f64,
    /// Object touches the table at the end.
    pub on_table: bool,
    /// Why it is not a success, or a simulation/IK error; empty on success.
    pub note: String,
}

/// Finger index of each geom's body (`<finger>_prox/_mid/_dist`), or None.
pub fn finger_of_geom(world: &GraspWorld) -> Vec<Option<usize>> {
    let m = &world.model;
    (0..m.ngeom())
        .map(|g| {
            let name = m.name(ObjKind::Body, m.geom_bodyid()[g] as usize)?;
            FINGERS.iter().position(|f| {
                ["prox", "mid", "dist"]
                    .iter()
                    .any(|l| name == format!("{f}_{l}"))
            })
        })
        .collect()
}

/// Which fingers (any link) touch the object now.
pub fn fingers_touching(world: &GraspWorld, data: &Data, fingers: &[Option<usize>]) -> [bool; 5] {
    let mut out = [false; 5];
    for c in data.contacts() {
        let pair = [(c.geom1, c.geom2), (c.geom2, c.geom1)];
        for (f, o) in pair {
            if let Some(Some(i)) = fingers.get(f) {
                if world.object_geoms.contains(&o) {
                    out[*i] = true;
                }
            }
        }
    }
    out
}

fn grip(t: &[bool; 5]) -> bool {
    t[0] && t[1..].iter().any(|&x| x)
}

/// Squeezes, lifts and holds (see the module doc). `data` continues from
/// the reached grasp and is left in the final state. Errors (MuJoCo, IK)
/// are reported in [`LiftResult::note`] as a failure, never a panic.
pub fn lift(world: &GraspWorld, data: &mut Data, params: &LiftParams) -> LiftResult {
    let mut out = LiftResult {
        success: false,
        object_rise: 0.0,
        hand_rise: 0.0,
        slip: 0.0,
        fingers_at_end: [false; 5],
        grip_share: 0.0,
        on_table: false,
        note: String::new(),
    };
    if let Err(e) = run(world, data, params, &mut out) {
        out.success = false;
        out.note = format!("{e:#}");
    }
    out
}

/// Current servo targets of the 21 planning joints.
fn targets(world: &GraspWorld, data: &Data) -> Result<Vec<f64>> {
    let rb = world.robot()?;
    let c = data.ctrl();
    Ok(rb
        .arm_actuators
        .iter()
        .chain(rb.hand_actuators.iter())
        .map(|&a| c[a])
        .collect())
}

/// Arm waypoints lifting the commanded wrist pose by `height` in 1 cm steps.
fn lift_waypoints(
    world: &GraspWorld,
    data: &Data,
    arm: &[f64; NUM_ARM],
    height: f64,
    opt: &IkOptions,
) -> Result<Vec<[f64; NUM_ARM]>> {
    let mut scratch = data.clone();
    world.set_arm(&mut scratch, arm)?;
    scratch.kinematics()?;
    let w0: Isometry3<f64> = world.hand_base_pose(&scratch)?;
    let n = (height / 0.01).ceil().max(1.0) as usize;
    let mut seed = *arm;
    let mut out = vec![*arm];
    for k in 1..=n {
        let mut w = w0;
        w.translation.vector += Vector3::z() * height * k as f64 / n as f64;
        seed = solve(world, &scratch, &w, &seed, opt)
            .with_context(|| format!("lift IK at {:.3} m", height * k as f64 / n as f64))?;
        out.push(seed);
    }
    Ok(out)
}

fn run(world: &GraspWorld, data: &mut Data, p: &LiftParams, out: &mut LiftResult) -> Result<()> {
    let dt = world.model.timestep();
    let fingers = finger_of_geom(world);
    let rb = world.robot()?;
    data.forward()?;
    let obj_z0 = world.object_pose(data)?.translation.z;
    let hand_z0 = world.hand_base_pose(data)?.translation.z;
    // 1. squeeze: flexion targets + Δ, ramped
    let start = targets(world, data)?;
    let squeezed = squeezed_targets(world, rb, data, &start, &fingers, p.squeeze);
    squeeze(world, data, &start, &squeezed, p.squeeze_time, dt)?;
    // 2. lift: IK waypoints of the commanded wrist, interpolated at `speed`
    lift_wrist(world, data, &squeezed, p, dt)?;
    // 3. hold: object–wrist distance and grip every step
    let grip_share = hold(world, data, &fingers, p, dt, out)?;
    data.forward()?;
    out.grip_share = grip_share;
    out.fingers_at_end = fingers_touching(world, data, &fingers);
    out.object_rise = world.object_pose(data)?.translation.z - obj_z0;
    out.hand_rise = world.hand_base_pose(data)?.translation.z - hand_z0;
    out.on_table = object_on_table(world, data);
    judge(p, out);
    Ok(())
}

/// The servo targets `start` with the flexion targets (`prox`, `mid`) of the
/// fingers touching the object raised: the thumb's by `squeeze`, each of the
/// n other touching fingers' by `squeeze`/n, clamped to the control range.
fn squeezed_targets(
    world: &GraspWorld,
    rb: &RobotIds,
    data: &Data,
    start: &[f64],
    fingers: &[Option<usize>],
    squeeze: f64,
) -> Vec<f64> {
    let range = world.model.actuator_ctrlrange();
    let mut squeezed = start.to_vec();
    let touching = fingers_touching(world, data, fingers);
    let others = touching[1..].iter().filter(|&&t| t).count().max(1) as f64;
    for f in (0..5).filter(|&f| touching[f]) {
        // balanced pinch: the thumb gets Δ, the opposing fingers share it
        let delta = if f == 0 { squeeze } else { squeeze / others };
        for j in [1, 2] {
            let i = NUM_ARM + 3 * f + j;
            let a = rb.hand_actuators[3 * f + j];
            squeezed[i] = (start[i] + delta).clamp(range[2 * a], range[2 * a + 1]);
        }
    }
    squeezed
}

/// Ramps the targets `start` → `squeezed` over `squeeze_time`, then holds
/// them as long again.
fn squeeze(
    world: &GraspWorld,
    data: &mut Data,
    start: &[f64],
    squeezed: &[f64],
    squeeze_time: f64,
    dt: f64,
) -> Result<()> {
    let n_sq = ((squeeze_time / dt).round() as usize).max(1);
    for k in 1..=2 * n_sq {
        let s = (k as f64 / n_sq as f64).min(1.0);
        let q: Vec<f64> = start
            .iter()
            .zip(squeezed)
            .map(|(a, b)| a + s * (b - a))
            .collect();
        set_targets(world, data, &q)?;
        data.step()?;
    }
    Ok(())
}

/// Lifts the commanded wrist by `p.height` from the squeezed targets: arm IK
/// waypoints interpolated per control step at `p.speed`, hand targets kept.
fn lift_wrist(
    world: &GraspWorld,
    data: &mut Data,
    squeezed: &[f64],
    p: &LiftParams,
    dt: f64,
) -> Result<()> {
    let arm: [f64; NUM_ARM] = std::array::from_fn(|i| squeezed[i]);
    let hand: Vec<f64> = squeezed[NUM_ARM..].to_vec();
    let way = lift_waypoints(world, data, &arm, p.height, &p.ik)?;
    let seg_len = p.height / (way.len() - 1) as f64;
    let n_seg = ((seg_len / p.speed.max(1e-6) / dt).ceil() as usize).max(1);
    for w in way.windows(2) {
        for k in 1..=n_seg {
            let s = k as f64 / n_seg as f64;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + s * (b - a))
                .chain(hand.iter().copied())
                .collect();
            set_targets(world, data, &q)?;
            data.step()?;
        }
    }
    Ok(())
}

/// Holds the targets for `p.hold_time`: the largest change of the
/// object–wrist distance into `out.slip`; the share of steps with a grip.
fn hold(
    world: &GraspWorld,
    data: &mut Data,
    fingers: &[Option<usize>],
    p: &LiftParams,
    dt: f64,
    out: &mut LiftResult,
) -> Result<f64> {
    data.forward()?;
    let dist =
        |d: &Data| -> Result<f64> {
            Ok((world.object_pose(d)?.translation.vector
                - world.hand_base_pose(d)?.translation.vector)
                .norm())
        };
    let d0 = dist(data)?;
    let n_hold = ((p.hold_time / dt).round() as usize).max(1);
    let mut gripped = 0usize;
    for _ in 0..n_hold {
        data.step()?;
        out.slip = out.slip.max((dist(data)? - d0).abs());
        if grip(&fingers_touching(world, data, fingers)) {
            gripped += 1;
        }
    }
    Ok(gripped as f64 / n_hold as f64)
}

/// Does the object touch the table now?
fn object_on_table(world: &GraspWorld, data: &Data) -> bool {
    data.contacts().iter().any(|c| {
        let (a, b) = (c.geom1, c.geom2);
        (a == world.table_geom && world.object_geoms.contains(&b))
            || (b == world.table_geom && world.object_geoms.contains(&a))
    })
}

/// `out.success` and `out.note` from the measurements in `out`.
fn judge(p: &LiftParams, out: &mut LiftResult) {
    let mut why = Vec::new();
    if out.object_rise < p.min_rise {
        why.push(format!(
            "object rose {:.3} m < {:.3}",
            out.object_rise, p.min_rise
        ));
    }
    if out.slip > p.max_slip {
        why.push(format!("slipped {:.4} m > {:.4}", out.slip, p.max_slip));
    }
    if !grip(&out.fingers_at_end) {
        why.push(format!("fingers at end {:?}", out.fingers_at_end));
    }
    if out.on_table {
        why.push("object still on the table".into());
    }
    out.success = why.is_empty();
    out.note = why.join("; ");
}
