//! [`plan_reach_to_grasp`]: one reach-to-grasp trajectory of the 21-DoF robot
//! for the target grasp at the estimate p¹ (§6.3–6.4, §7.3.5).
//!
//! ```text
//! x_root  = arm home (ARM_HOME), hand at the pre-grasp opening
//! x̂_goal  = IK(p¹ · wrist_grasp) ⊕ grasp hand joints            (§6.4.1)
//! x_pre,a = IK(p¹ · (wrist_grasp + offset_a)) ⊕ pre-grasp hand, a = 0..A
//!           (offset_0 = the grasp file's pre-grasp offset, offset_1..A = it
//!           tilted by 30° about A = 6 axes around it: approach starts)
//! x_open  = x̂_goal's arm ⊕ pre-grasp hand                     (at the grasp, open)
//! x_touch = x̂_goal's arm, hand closed from pre-grasp towards the grasp as far
//!           as every intermediate hand is free of the cloud (at p¹)
//! trajectory = PRM(x_root → x_pre,a → x_open) → x_touch → x̂_goal
//! ```
//!
//! The hierarchical PRM of [`crate::grasp::planning::prm`] plans to x_open through the
//! approaches ([`crate::grasp::planning::prm::plan_with_approaches`]): each x_pre,a is a roadmap
//! node with the safety radius ρ, and its straight joint-space segment into
//! x_open is a fixed edge, a guarded move checked densely at the terminal
//! radius ρ_term (default −2 mm), priced by the same A* cost integrated along
//! the segment at the edge resolution. The target grasp puts the open fingers
//! 2–4 mm off the surface,
//! inside ρ = 5 mm; x_touch is also chosen under ρ_term. The last segment
//! closes the fingers onto the object. Closing (x_open → x_touch → x̂_goal,
//! arm still) is the only place where contact is expected: the target grasp
//! has the fingers just past first contact, so x̂_goal itself is "in
//! collision" with the cloud by design and cannot be a PRM node, and the
//! fingertips graze the surface (≤ 0.5 mm in MuJoCo) as they close. Collision
//! rule used by the acceptance checks ([`crate::grasp::execution::verify`]): **no robot–object
//! or robot–table contact while the arm moves (up to x_open); while the hand
//! closes (x_open → x̂_goal) only finger links (proximal, middle, distal) may
//! touch the object, nothing may touch the table.**
//!
//! Why several approaches (issue 5). With one fixed approach (the planner
//! before this change) the IG and plain trajectories coincided in 19/20 jug
//! 1-view scenarios (Σ(1−J) plain 42.29, IG 42.20, IG higher in 0/17): J < 1
//! only within d_max = 10 cm of the cloud, i.e. on the fixed approach and
//! closing segments and at x_pre, so the part the A* chose (home → x_pre) had
//! nothing informative to choose between. The thesis plans to x̂_goal itself
//! (Fig. 1.4: the IG approach direction changes with the uncertainty); here
//! the approach direction is in the roadmap, as a choice among A + 1 guarded
//! approaches, and the cost — plain or IG, nothing else differs — picks one.
//! The plain cost prefers the approach closest to home; the IG cost (α·J·d
//! integrated along the approach) prefers the one where the fingertips pass
//! the surface where the hypotheses disagree (on the jug: mostly the grasp
//! file's straight-down approach, where the fingers sweep the rim). Measured
//! over 20 seeds (results/grasp_plan_accept.txt): trajectories differ in
//! 10/20; over the 20 pairs (all exact) Σ(1−J) of the planned part plain
//! 9.51, IG 12.42 (whole path 34.90 vs 37.80), IG higher in 10/20, lower in
//! 0/20; path length per seed IG/plain median 1.00, max 1.02. Where they
//! coincide the cheapest approach of the plain cost is also the most
//! informative one, or the IG discount α·(1−J)·d (≤ ~3 cm on a 10 cm
//! approach) does not pay for the detour to another approach. (Before the
//! arm roadmap grew while unsolved, 2 of the 20 were Approximate for both.)
//!
//! Σ(1−J) is reported over the whole trajectory, densified at the PRM's edge
//! resolution, so plain and IG plans are compared on the same measure, and
//! over the part the planner chooses (x_root → x_open): the closing segment
//! is the same for every plan of one query.
//! Nothing here panics: failures are [`PrmStatus`] values.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};

use crate::belief::hypotheses::Hypotheses;
use crate::belief::observation::{ContactModel, ObservationModel};
use crate::geometry::CloudTree;
use crate::grasp::planning::collision::{MujocoKinematics, MujocoValidity};
use crate::grasp::planning::cost::{Cost, CostKind, CostParams};
use crate::grasp::planning::first_contact::{entropy, predict, ApproachChoice};
use crate::grasp::planning::ik::{solve_multi_or_miss, IkMiss, IkOptions};
use crate::grasp::planning::prm::{densify, plan_with_approaches, Plan, PrmParams};
use crate::grasp::planning::robot::{config, GraspRobot};
use crate::grasp::planning::space::{PrmStatus, RobotFeatures, ValidityChecker};
use crate::world::grasp_world::GraspWorld;
use crate::world::joints::{ARM_HOME, ARM_READY, NUM_ARM, NUM_HAND};
use crate::world::object::ObjectSpec;

pub use crate::grasp::planning::problem::{
    PlanFailure, PlanResult, PlanResultStats, PlannerParams, ReachProblem,
};

/// x_root: arm at home, hand at the pre-grasp opening.
pub fn start_config(object: &ObjectSpec) -> Vec<f64> {
    config(&ARM_HOME, &object.grasp.pregrasp.joints.to_array())
}

/// Arm IK (rad) for a wrist pose (world); `None` if unreachable.
pub fn arm_ik(
    world: &GraspWorld,
    wrist: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Option<[f64; NUM_ARM]> {
    arm_ik_or_miss(world, wrist, seed, opt).ok()
}

/// [`arm_ik`], with the closest approach when unreachable (None when
/// MuJoCo failed instead).
pub fn arm_ik_or_miss(
    world: &GraspWorld,
    wrist: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Result<[f64; NUM_ARM], Option<IkMiss>> {
    let data = world.new_data().map_err(|_| None)?;
    match solve_multi_or_miss(world, &data, wrist, seed, opt) {
        Ok(Ok(q)) => Ok(q),
        Ok(Err(miss)) => Err(Some(miss)),
        Err(_) => Err(None),
    }
}

/// x̂_goal for the grasp of `object` at pose `p` (world): IK of
/// `p · wrist_grasp` ⊕ the grasp's hand joints. `None` if unreachable.
pub fn goal_config(
    world: &GraspWorld,
    object: &ObjectSpec,
    p: &Isometry3<f64>,
    opt: &IkOptions,
) -> Option<Vec<f64>> {
    goal_config_or_miss(world, object, p, opt).ok()
}

/// [`goal_config`], with the IK's closest approach when unreachable.
fn goal_config_or_miss(
    world: &GraspWorld,
    object: &ObjectSpec,
    p: &Isometry3<f64>,
    opt: &IkOptions,
) -> Result<Vec<f64>, Option<IkMiss>> {
    let arm = arm_ik_or_miss(world, &(p * object.grasp.wrist_pose()), &ARM_READY, opt)?;
    Ok(config(&arm, &object.grasp.grasp.joints.to_array()))
}

fn failed(why: PlanFailure, goal: Option<Vec<f64>>, t0: Instant, checks: usize) -> PlanResult {
    let status = match why {
        PlanFailure::StartInCollision(_) | PlanFailure::RobotSetup => PrmStatus::InvalidStart,
        _ => PrmStatus::InvalidGoal,
    };
    PlanResult {
        status,
        trajectory: Vec::new(),
        closing_index: None,
        goal,
        why: Some(why),
        stats: PlanResultStats {
            collision_checks: checks,
            time: t0.elapsed().as_secs_f64(),
            ..Default::default()
        },
    }
}

/// Straight segment a → b free at `resolution` of every range (end points included)?
fn segment_free<V: ValidityChecker>(
    v: &mut V,
    a: &[f64],
    b: &[f64],
    ranges: &[(f64, f64)],
    resolution: f64,
) -> bool {
    densify(&[a.to_vec(), b.to_vec()], ranges, resolution)
        .iter()
        .all(|q| v.valid(q))
}

/// Plans a reach-to-grasp trajectory for `object` in `world` (see the module
/// doc). `cloud`: the object model cloud in the object frame, with normals
/// (for J); `hyps`: the planning hypotheses, `hyps.poses[0]` = p¹ (collision,
/// goal); `kind`: plain (eq. 6.5) or information-gain (eq. 6.6) cost. `seed`
/// drives the PRM. Never panics.
pub fn plan_reach_to_grasp(
    world: &GraspWorld,
    object: &ObjectSpec,
    cloud: &Arc<CloudTree>,
    hyps: &Hypotheses,
    kind: CostKind,
    params: &PlannerParams,
    seed: u64,
) -> PlanResult {
    let start = start_config(object);
    let problem = ReachProblem {
        world,
        object,
        cloud,
        hyps,
        kind,
        start: &start,
    };
    plan_reach_to_grasp_from(&problem, params, seed)
}

/// The collision checkers and kinematics of one plan, all at p¹.
struct Checkers {
    ranges: Vec<(f64, f64)>,
    /// At the safety radius ρ: roadmap nodes and edges, x_pre.
    validity: MujocoValidity,
    /// At ρ_term: the guarded approach lines and the closing.
    terminal: MujocoValidity,
    kin: MujocoKinematics,
}

impl Checkers {
    fn new(
        world: &GraspWorld,
        cloud: &Arc<CloudTree>,
        p1: &Isometry3<f64>,
        params: &PlannerParams,
    ) -> Option<Checkers> {
        let robot = GraspRobot::new(world).ok()?;
        let terminal_params = params.terminal_collision();
        let (Ok(ranges), Ok(validity), Ok(terminal), Ok(kin)) = (
            robot.ranges(),
            robot.validity(cloud.clone(), p1, &params.collision),
            robot.validity(cloud.clone(), p1, &terminal_params),
            robot.kinematics(params.cost.contact_model == ContactModel::FingerLinks),
        ) else {
            return None;
        };
        Some(Checkers {
            ranges,
            validity,
            terminal,
            kin,
        })
    }

    /// Validity checks of both checkers so far.
    fn checks(&self) -> usize {
        self.validity.checks() + self.terminal.checks()
    }
}

/// The configurations at the grasp (see the module doc).
struct GraspGoal {
    /// The pose the goal is planned at.
    p1: Isometry3<f64>,
    /// x̂_goal.
    goal: Vec<f64>,
    /// x̂_goal's arm.
    arm: [f64; NUM_ARM],
    /// x_open.
    open: Vec<f64>,
    /// x_touch (= x_open if the hand cannot close at all).
    touch: Vec<f64>,
}

/// x_open (x̂_goal's arm, the pre-grasp hand) and x_touch (the hand closed
/// from there as far as every intermediate hand is free at ρ_term, scanning
/// upward in `touch_steps` steps); `None` if x_open itself collides.
fn open_and_touch(
    object: &ObjectSpec,
    arm_goal: &[f64; NUM_ARM],
    terminal: &mut MujocoValidity,
    touch_steps: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let hand_pre = object.grasp.pregrasp.joints.to_array();
    let hand_grasp = object.grasp.grasp.joints.to_array();
    let at_t = |t: f64| {
        let hand: [f64; NUM_HAND] =
            std::array::from_fn(|i| hand_pre[i] + t * (hand_grasp[i] - hand_pre[i]));
        config(arm_goal, &hand)
    };
    let steps = touch_steps.max(1);
    let open = at_t(0.0);
    if !terminal.valid(&open) {
        return None;
    }
    let mut touch = open.clone();
    for s in 1..=steps {
        let q = at_t(s as f64 / steps as f64);
        if !terminal.valid(&q) {
            break;
        }
        touch = q;
    }
    Some((open, touch))
}

/// The plan without the roadmap: the straight guarded move `start` → x_open,
/// then the closing (x_touch, x̂_goal).
fn direct_plan(start: &[f64], at: GraspGoal, collision_checks: usize, t0: Instant) -> PlanResult {
    let mut traj = vec![start.to_vec(), at.open.clone()];
    if at.touch != at.open {
        traj.push(at.touch);
    }
    traj.push(at.goal.clone());
    let path_length = path_length(&traj);
    PlanResult {
        status: PrmStatus::Exact,
        trajectory: traj,
        closing_index: Some(1),
        goal: Some(at.goal),
        why: None,
        stats: PlanResultStats {
            collision_checks,
            time: t0.elapsed().as_secs_f64(),
            path_length,
            ..Default::default()
        },
    }
}

/// The x_pre candidates as (approach index, configuration): the grasp file's
/// approach start and its tilted alternatives, each IK seeded from the goal's
/// arm, valid at ρ, with a free approach line into x_open at ρ_term.
fn approach_starts(
    problem: &ReachProblem,
    params: &PlannerParams,
    at: &GraspGoal,
    chk: &mut Checkers,
) -> Vec<(usize, Vec<f64>)> {
    let grasp = &problem.object.grasp;
    let hand_pre = grasp.pregrasp.joints.to_array();
    let res = params.prm.edge_resolution;
    let mut pres: Vec<(usize, Vec<f64>)> = Vec::new();
    for (i, off) in approach_offsets(grasp.pregrasp.wrist_offset, params)
        .into_iter()
        .enumerate()
    {
        let mut w = grasp.wrist_pose();
        w.translation.vector += off;
        let q = arm_ik(problem.world, &(at.p1 * w), &at.arm, &params.ik)
            .map(|a| config(&a, &hand_pre))
            .filter(|q| chk.validity.valid(q))
            .filter(|q| segment_free(&mut chk.terminal, q, &at.open, &chk.ranges, res));
        if let Some(q) = q {
            pres.push((i, q));
        }
    }
    pres
}

/// The cost of `problem.kind` with the weights of `params.cost`, with the
/// hypotheses' information when the observation model can be built.
fn plan_cost(problem: &ReachProblem, params: &PlannerParams, ranges: &[(f64, f64)]) -> Cost {
    let info = ObservationModel::new(problem.cloud.clone(), params.observation)
        .ok()
        .map(|obs| (problem.hyps.clone(), obs));
    Cost::new(
        CostParams {
            kind: problem.kind,
            ..params.cost
        },
        ranges.to_vec(),
        info,
    )
}

/// The [`PlanResult`] of the PRM's plan `p` to x_open through the approaches
/// `pres`: an exact plan is completed by the closing (x_touch, x̂_goal), an
/// approximate one is kept as it is. Path length, information, checks and
/// time are left to the caller.
fn roadmap_result(p: Plan, pres: &[(usize, Vec<f64>)], at: GraspGoal) -> PlanResult {
    let mut out = PlanResult {
        status: p.status,
        trajectory: Vec::new(),
        closing_index: None,
        goal: Some(at.goal.clone()),
        why: (p.status == PrmStatus::InvalidStart).then_some(PlanFailure::StartInCollision(None)),
        stats: PlanResultStats {
            samples: p.stats.samples,
            edges: p.stats.edges,
            approaches: pres.len(),
            ..Default::default()
        },
    };
    match p.status {
        PrmStatus::Exact => {
            // the PRM path ends ... → x_pre(chosen) → x_open
            let traj = p.trajectory;
            let n = traj.len();
            out.stats.approach = (n >= 2)
                .then(|| pres.iter().find(|(_, q)| *q == traj[n - 2]))
                .flatten()
                .map(|(i, _)| *i);
            let mut traj = traj;
            out.closing_index = Some(traj.len() - 1);
            if at.touch != at.open {
                traj.push(at.touch);
            }
            traj.push(at.goal);
            out.trajectory = traj;
        }
        PrmStatus::Approximate => out.trajectory = p.trajectory,
        _ => {}
    }
    out
}

/// The first-contact choice ([`crate::grasp::planning::first_contact`]):
/// the approaches of `pres` whose guarded line x_pre → x_open has the
/// largest entropy of predicted first contact over the hypotheses, and
/// whether the direct guarded move start → x_open (a candidate when
/// `direct`) is at least as informative, and so taken. Candidates whose
/// prediction fails are left out; if every prediction fails, `pres` is
/// kept whole and the direct move taken when it is a candidate.
fn most_informative(
    problem: &ReachProblem,
    params: &PlannerParams,
    at: &GraspGoal,
    pres: &[(usize, Vec<f64>)],
    direct: bool,
    chk: &mut Checkers,
) -> (Vec<(usize, Vec<f64>)>, bool) {
    let res = params.prm.edge_resolution;
    let hyps = &problem.hyps.poses;
    let value = |from: &[f64], chk: &mut Checkers| {
        let line = densify(&[from.to_vec(), at.open.clone()], &chk.ranges, res);
        predict(
            &mut chk.terminal,
            &line,
            &at.goal,
            hyps,
            &params.first_contact,
        )
        .map(|p| entropy(&p))
    };
    let values: Vec<Option<f64>> = pres.iter().map(|(_, q)| value(q, chk)).collect();
    let direct_value = if direct {
        value(problem.start, chk)
    } else {
        None
    };
    let best = values
        .iter()
        .flatten()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if best == f64::NEG_INFINITY {
        return (pres.to_vec(), direct);
    }
    let tie = |v: f64| v >= best - 1e-12;
    if direct_value.is_some_and(tie) {
        return (Vec::new(), true);
    }
    let keep = pres
        .iter()
        .zip(&values)
        .filter(|(_, v)| v.is_some_and(tie))
        .map(|(p, _)| p.clone())
        .collect();
    (keep, false)
}

/// Σ(1 − J) over `traj` densified at `resolution`.
fn information(traj: &[Vec<f64>], cost: &Cost, chk: &mut Checkers, resolution: f64) -> f64 {
    densify(traj, &chk.ranges, resolution)
        .iter()
        .filter_map(|q| chk.kin.features(q))
        .map(|f| 1.0 - cost.information(&f))
        .sum()
}

/// [`plan_reach_to_grasp`] for `problem`, from `problem.start` instead of
/// x_root: the re-planning of §7.3.3, which continues from where the robot
/// stopped (or from where it withdrew to). `problem.start` must be valid for
/// the hypotheses' p¹, else the status is `InvalidStart`. `seed` drives the
/// PRM. Never panics.
pub fn plan_reach_to_grasp_from(
    problem: &ReachProblem,
    params: &PlannerParams,
    seed: u64,
) -> PlanResult {
    let t0 = Instant::now();
    let Some(p1) = problem.hyps.poses.first().copied() else {
        return failed(PlanFailure::NoHypothesis, None, t0, 0);
    };
    let Some(mut chk) = Checkers::new(problem.world, problem.cloud, &p1, params) else {
        return failed(PlanFailure::RobotSetup, None, t0, 0);
    };
    let res = params.prm.edge_resolution;
    // x̂_goal: IK of the grasp at p¹
    let goal = match goal_config_or_miss(problem.world, problem.object, &p1, &params.ik) {
        Ok(goal) => goal,
        Err(miss) => {
            return failed(
                PlanFailure::GoalUnreachable(miss),
                None,
                t0,
                chk.validity.checks(),
            )
        }
    };
    let arm: [f64; NUM_ARM] = std::array::from_fn(|i| goal[i]);
    let touch_steps = params.touch_steps;
    let Some((open, touch)) = open_and_touch(problem.object, &arm, &mut chk.terminal, touch_steps)
    else {
        let hand_pre = problem.object.grasp.pregrasp.joints.to_array();
        let overlap = chk.terminal.overlap(&config(&arm, &hand_pre));
        return failed(
            PlanFailure::GoalInCollision(overlap),
            Some(goal),
            t0,
            chk.terminal.checks(),
        );
    };
    let at = GraspGoal {
        p1,
        goal,
        arm,
        open,
        touch,
    };
    let direct = params.direct_from_start
        && segment_free(&mut chk.terminal, problem.start, &at.open, &chk.ranges, res);
    let by_contact = params.approach_choice == ApproachChoice::FirstContact
        && problem.kind == CostKind::InformationGain;
    if direct && !by_contact {
        return direct_plan(problem.start, at, chk.checks(), t0);
    }
    let all = approach_starts(problem, params, &at, &mut chk);
    let mut pres = all.clone();
    if by_contact {
        let (keep, direct_best) = most_informative(problem, params, &at, &all, direct, &mut chk);
        if direct_best {
            return direct_plan(problem.start, at, chk.checks(), t0);
        }
        pres = keep;
    }
    if pres.is_empty() {
        // no free approach line: the grasp cannot be reached without touching first
        return failed(PlanFailure::NoFreeApproach, Some(at.goal), t0, chk.checks());
    }
    let cost = plan_cost(problem, params, &chk.ranges);
    let prm = PrmParams { seed, ..params.prm };
    let roadmap = |pres: &[(usize, Vec<f64>)], chk: &mut Checkers| {
        let approaches: Vec<Vec<f64>> = pres.iter().map(|(_, q)| q.clone()).collect();
        plan_with_approaches(
            problem.start,
            &at.open,
            &approaches,
            &cost,
            &mut chk.validity,
            &mut chk.kin,
            &prm,
        )
    };
    let mut p = roadmap(&pres, &mut chk);
    if p.status != PrmStatus::Exact && pres.len() < all.len() {
        // the most informative approaches are not reached: all of them
        pres = all;
        p = roadmap(&pres, &mut chk);
    }
    let mut out = roadmap_result(p, &pres, at);
    if out.status == PrmStatus::InvalidStart {
        out.why = Some(PlanFailure::StartInCollision(
            chk.validity.overlap(problem.start),
        ));
    }
    out.stats.path_length = path_length(&out.trajectory);
    if cost.has_information() && !out.trajectory.is_empty() {
        out.stats.information = information(&out.trajectory, &cost, &mut chk, res);
        let planned = out.closing_index.map_or(out.trajectory.len(), |c| c + 1);
        out.stats.information_planned =
            information(&out.trajectory[..planned], &cost, &mut chk, res);
    }
    out.stats.collision_checks = chk.checks();
    out.stats.time = t0.elapsed().as_secs_f64();
    out
}

/// Σ‖Δq‖ over the straight joint-space segments of `traj` (rad).
fn path_length(traj: &[Vec<f64>]) -> f64 {
    traj.windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .sum()
}

/// The pre-grasp wrist offsets (object frame) offered as approaches: the
/// grasp file's `offset` first, then `offset` tilted by
/// [`PlannerParams::approach_tilt`] about `approach_azimuths` unit axes
/// perpendicular to it, evenly spread in azimuth (same length, so every
/// approach is as long in the workspace).
pub fn approach_offsets(offset: [f64; 3], params: &PlannerParams) -> Vec<Vector3<f64>> {
    let o = Vector3::from(offset);
    let mut out = vec![o];
    if o.norm() < 1e-9 || params.approach_azimuths == 0 || params.approach_tilt == 0.0 {
        return out;
    }
    let d = o.normalize();
    // e1, e2: an orthonormal basis of the plane perpendicular to o
    let helper = if d.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = d.cross(&helper).normalize();
    let e2 = d.cross(&e1);
    let n = params.approach_azimuths;
    for r in 1..=params.approach_rings {
        // successive rings are offset by half an azimuth step
        let shift = if r % 2 == 0 { 0.5 } else { 0.0 };
        for k in 0..n {
            let phi = std::f64::consts::TAU * (k as f64 + shift) / n as f64;
            let axis = Unit::new_normalize(e1 * phi.cos() + e2 * phi.sin());
            out.push(UnitQuaternion::from_axis_angle(&axis, r as f64 * params.approach_tilt) * o);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approach_offsets_keep_length_and_tilt() {
        let p = PlannerParams::default();
        let o = [0.0, 0.0, 0.1];
        let offs = approach_offsets(o, &p);
        assert_eq!(offs.len(), 1 + p.approach_azimuths * p.approach_rings);
        assert_eq!(offs[0], Vector3::from(o));
        for v in &offs[1..] {
            assert!((v.norm() - 0.1).abs() < 1e-12);
            assert!((v.angle(&offs[0]) - p.approach_tilt).abs() < 1e-9);
        }
        let none = PlannerParams {
            approach_azimuths: 0,
            ..p
        };
        assert_eq!(approach_offsets(o, &none).len(), 1);
    }
}
