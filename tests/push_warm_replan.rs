//! Warm re-planning (`--replan warm`, `push::rrt::Graft`) against real MuJoCo
//! on the slide-finger scene, with fixed seeds.

use std::sync::{Arc, OnceLock};

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use spamplan::geometry::Satisfied;
use spamplan::mujoco::Model;
use spamplan::push::rrt::{build_rrt_observed, settled_state, Graft, RrtProblem};
use spamplan::push::{build_rrt, Finger, Plan, PushParams, PushWorld, RrtParams, RrtStatus};

fn scene() -> (PushWorld, Finger) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/push/finger_polyflap.xml");
    let model = Arc::new(Model::from_file(path).expect("finger_polyflap.xml loads"));
    let finger = Finger::new(&model).expect("finger joints present");
    let world = PushWorld::new(model, finger.workspace()).expect("polyflap scene names present");
    (world, finger)
}

fn yawed(x: f64, y: f64, yaw_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians()),
    )
}

fn rrt() -> RrtParams {
    RrtParams {
        goal_bias: 0.3,
        max_iterations: Some(150),
        ..RrtParams::default()
    }
}

/// The execution's re-plan threshold (`ExecParams::deviation`'s default).
const TOLERANCE: Satisfied = Satisfied {
    trans: 0.03,
    rot_deg: 9.0,
};

/// A solved plan 15 cm and 45° from the start, with at least two pushes
/// (planned once for both tests).
fn old_plan(world: &PushWorld, finger: &Finger, goal: &Isometry3<f64>) -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let start = yawed(-0.1, 0.0, 0.0);
        let plan = build_rrt(
            world,
            finger,
            &start,
            goal,
            &PushParams::default(),
            &rrt(),
            1,
        )
        .unwrap();
        assert_eq!(plan.status, RrtStatus::Solved);
        assert!(plan.pushes() >= 2, "{} pushes", plan.pushes());
        plan
    })
}

/// The old plan's path as a graft joinable from step `first`.
fn graft_of(old: &Plan, first: usize) -> Graft {
    Graft {
        path: old.path.clone(),
        first,
        tolerance: TOLERANCE,
    }
}

/// A warm re-plan's problem towards `goal`, joining `graft` (seed 7).
fn warm_problem<'a>(
    world: &'a PushWorld,
    finger: &'a Finger,
    goal: &'a Isometry3<f64>,
    params: &'a PushParams,
    rrt: &'a RrtParams,
    graft: &'a Graft,
) -> RrtProblem<'a> {
    RrtProblem {
        world,
        pusher: finger,
        goal,
        push_params: params,
        params: rrt,
        seed: 7,
        graft: Some(graft),
    }
}

#[test]
fn a_warm_replan_near_the_old_path_joins_it_without_growing_a_tree() {
    let (world, finger) = scene();
    let goal = yawed(0.05, 0.0, 45.0);
    let old = old_plan(&world, &finger, &goal);
    // The executing world left the object 1 cm off the path's first node.
    let node = old.path[1].pose;
    let off = Isometry3::from_parts(
        Translation3::from(node.translation.vector + Vector3::new(0.01, 0.0, 0.0)),
        node.rotation,
    );
    let params = PushParams::default();
    let rrt_params = rrt();
    let (state, observed) = settled_state(&world, &finger, &off, &params).unwrap();
    let graft = graft_of(old, 1);
    let problem = warm_problem(&world, &finger, &goal, &params, &rrt_params, &graft);
    let plan = spamplan::push::rrt::build_rrt_from_state(&problem, &state, &mut |_| {}).unwrap();
    let j = plan
        .grafted
        .expect("the observed state is within the tolerance of a step");
    assert!(TOLERANCE.test(&observed, &old.path[j].pose));
    assert!(j >= 1 && j + 1 < old.path.len());
    assert_eq!(plan.status, RrtStatus::Solved);
    assert_eq!(plan.nodes.len(), 1, "no node was needed");
    assert_eq!(plan.path.len(), 1 + old.path.len() - (j + 1));
    for (new, was) in plan.path[1..].iter().zip(&old.path[j + 1..]) {
        assert_eq!(new.pose, was.pose);
        assert_eq!(new.checkpoints, was.checkpoints);
    }
    // The junction's push is tracked from the pose it was planned from.
    assert_eq!(plan.path[1].planned_from, Some(old.path[j].pose));
    assert_eq!(plan.goal_error.pose, old.goal_error.pose);
    // The junction's tracking is simulated, and its candidates count in the
    // 2-worker bound: between half the plan's steps and all of them.
    assert!(plan.sim_steps > 0, "the junction was checked in the model");
    assert!(plan.two_worker_steps <= plan.sim_steps);
    assert!(2 * plan.two_worker_steps >= plan.sim_steps);

    // Cold (no graft), the same root needs a tree of its own.
    let two = RrtParams {
        max_iterations: Some(2),
        ..rrt()
    };
    let cold = RrtProblem {
        graft: None,
        params: &two,
        ..problem
    };
    let plan = spamplan::push::rrt::build_rrt_from_state(&cold, &state, &mut |_| {}).unwrap();
    assert!(plan.grafted.is_none());
    assert!(plan.nodes.len() > 1);
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_warm_replan_from_off_the_path_grows_until_it_reaches_the_goal_or_a_step() {
    let (world, finger) = scene();
    let goal = yawed(0.05, 0.0, 45.0);
    let old = old_plan(&world, &finger, &goal);
    let params = PushParams::default();
    let rrt_params = rrt();
    // 6 cm beside the start, outside every step's tolerance.
    let start = yawed(-0.1, 0.06, 0.0);
    let (_, observed) = settled_state(&world, &finger, &start, &params).unwrap();
    assert!(old.path[..old.path.len() - 1]
        .iter()
        .all(|s| !TOLERANCE.test(&observed, &s.pose)));
    let graft = graft_of(old, 0);
    let problem = warm_problem(&world, &finger, &goal, &params, &rrt_params, &graft);
    let mut added = 0;
    let plan = build_rrt_observed(&problem, &start, &mut |_| added += 1).unwrap();
    assert_eq!(plan.status, RrtStatus::Solved);
    assert!(added >= 1);
    let new_part = plan.path.len() - plan.grafted.map_or(0, |j| old.path.len() - (j + 1));
    // The tree's own part ends at its last node: on a step or at the goal.
    let end = plan.path[new_part - 1].pose;
    match plan.grafted {
        Some(j) => {
            assert!(TOLERANCE.test(&end, &old.path[j].pose));
            assert_eq!(
                plan.path.last().unwrap().pose,
                old.path.last().unwrap().pose
            );
        }
        None => assert!(rrt().satisfied.test(&end, &goal)),
    }
    eprintln!(
        "warm from 6 cm beside: {} nodes, joined {:?}; the old plan had {} nodes",
        plan.nodes.len(),
        plan.grafted,
        old.nodes.len()
    );
}
