//! Execution with re-planning (issue 3 item 7) on the slide-finger scene.

use std::path::Path;

use spamplan::push::execute::{
    perturbed_world, plan_and_execute, ExecParams, ExecReport, ExecTrial, Perturbation,
};
use spamplan::push::trial::{parse_pose, Robot, Setup};
use spamplan::push::{PushParams, PushWorld, RrtParams};

fn setup() -> Setup {
    Setup::load(
        Robot::Finger,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf"),
    )
    .unwrap()
}

/// Plans from `start` to `goal` (x,y,yaw) with `iterations` per plan and
/// executes in `real`, allowing `replans`.
fn trial(
    s: &Setup,
    real: &PushWorld,
    start: &str,
    goal: &str,
    iterations: usize,
    replans: usize,
) -> ExecReport {
    let start = parse_pose(start, &s.world).unwrap();
    let goal = parse_pose(goal, &s.world).unwrap();
    let rrt = RrtParams {
        max_iterations: Some(iterations),
        ..RrtParams::default()
    };
    let exec = ExecParams {
        max_replans: replans,
        ..ExecParams::default()
    };
    let trial = ExecTrial {
        world: &s.world,
        real,
        pusher: s.pusher.as_ref(),
        start: &start,
        goal: &goal,
        push_params: &PushParams::default(),
        rrt_params: &rrt,
        exec: &exec,
        seed: 5,
    };
    plan_and_execute(&trial, &mut |_, _| {}).unwrap()
}

/// Every executed push of a plan's path was the plan's own and landed on its
/// node (to 1e-9 m and rad); the only other pushes are the tracker's after a
/// path's end, aimed at the goal itself (the plans here are iteration-capped).
fn assert_executed_as_planned(r: &ExecReport, goal: &str, s: &Setup) {
    let goal = parse_pose(goal, &s.world).unwrap();
    let mut own = 0;
    for (i, e) in r.executed.iter().enumerate() {
        if e.reselected {
            assert_eq!(e.planned, goal, "push {i} was re-selected on the path");
            continue;
        }
        own += 1;
        let d = (e.observed.translation.vector - e.planned.translation.vector).norm();
        let a = e.observed.rotation.angle_to(&e.planned.rotation);
        assert!(
            d < 1e-9 && a < 1e-9,
            "push {i}: executed pose differs from the plan by {d} m, {a} rad"
        );
    }
    let path: usize = r.plans.iter().map(|p| p.pushes()).sum();
    assert_eq!(own, path, "every planned push was executed as planned");
}

#[test]
fn without_perturbation_execution_reproduces_the_plan() {
    let s = setup();
    let real = perturbed_world(&s.world, &Perturbation::NONE).unwrap();
    let r = trial(&s, &real, "0.0,0.0,0", "0.12,0.0,30", 6, 0);
    assert!(!r.executed.is_empty(), "the plan has pushes to execute");
    assert_executed_as_planned(&r, "0.12,0.0,30", &s);
    assert_eq!(r.replans, 0);
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_perturbed_world_disagrees_and_triggers_replanning() {
    let s = setup();
    // Much more friction and mass: pushes carry the object less far.
    let p = Perturbation {
        friction: 1.5,
        mass: 1.0,
    };
    let real = perturbed_world(&s.world, &p).unwrap();
    let m = &real.model;
    let g = s.world.flanges[0];
    assert!((m.geom_friction()[g * 3] - 2.5 * s.world.model.geom_friction()[g * 3]).abs() < 1e-12);
    let r = trial(&s, &real, "0.0,0.0,0", "0.12,0.05,60", 8, 2);
    let worst = r
        .executed
        .iter()
        .map(|e| (e.observed.translation.vector - e.planned.translation.vector).norm())
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-4,
        "perturbed physics should change the outcome of some push (worst {worst} m)"
    );
    assert_eq!(r.plans.len(), r.replans + 1);
    assert!(
        r.replans >= 1,
        "a deviation or an unreached goal must trigger a re-plan"
    );
    // The tracker re-selected pushes from where the object really was, each
    // predicted (in the planner's model) to bring it nearer its target node.
    let metric = s.world.metric();
    let reselected: Vec<_> = r
        .executed
        .iter()
        .enumerate()
        .filter(|(_, e)| e.reselected)
        .collect();
    assert_eq!(reselected.len(), r.reselected);
    assert!(
        r.reselected >= 1,
        "a missed node must be tracked with a fresh push"
    );
    for (i, e) in reselected {
        let before = if i == 0 {
            r.start
        } else {
            r.executed[i - 1].observed
        };
        let (now, predicted) = (
            metric.rho(&e.planned, &before),
            metric.rho(&e.planned, &e.predicted),
        );
        assert!(
            predicted < now,
            "push {i}: re-selected push predicted ρ {predicted} not below {now}"
        );
    }
}

#[test]
fn bad_perturbations_are_refused() {
    let s = setup();
    let err = perturbed_world(
        &s.world,
        &Perturbation {
            friction: -1.5,
            mass: 0.0,
        },
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("perturbation"), "{err}");
    assert!(perturbed_world(
        &s.world,
        &Perturbation {
            friction: f64::NAN,
            mass: 0.0
        }
    )
    .is_err());
}

/// The Katana's reach is its whole tip envelope, larger than the inset
/// workspace the planner keeps nodes in: a re-plan may start from an observed
/// pose between the two, a pose outside the reach is refused, and the
/// executing world loses the object only outside the reach.
#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn katana_replans_from_just_outside_the_workspace_but_not_outside_the_reach() {
    use spamplan::push::{build_rrt, PlanError};
    use std::sync::Arc;
    let model = Arc::new(
        spamplan::mujoco::Model::from_file(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/push/katana_polyflap.xml"),
        )
        .unwrap(),
    );
    let (world, arm) = PushWorld::katana(model).unwrap();
    let (ws, reach) = (world.workspace.sector.unwrap(), world.reach.sector.unwrap());
    assert!(reach.r_min < ws.r_min && reach.r_max > ws.r_max && reach.half_angle > ws.half_angle);
    let at = |r: f64| {
        let p = ws.at(r, 0.0, 0.0);
        parse_pose(&format!("{},{},30", p.x, p.y), &world).unwrap()
    };
    let between = at(0.5 * (reach.r_min + ws.r_min));
    let outside = at(reach.r_min - 0.02);
    let goal = at(0.5 * (ws.r_min + ws.r_max));
    assert!(!world.in_workspace(&between.translation.vector));
    assert!(world.in_reach(&between.translation.vector));
    let rrt = RrtParams {
        max_iterations: Some(4),
        ..RrtParams::default()
    };
    let params = PushParams::default();
    let plan = build_rrt(&world, &arm, &between, &goal, &params, &rrt, 3).unwrap();
    assert!(plan.nodes.len() > 1, "no push from the edge of the reach");
    for n in &plan.nodes[1..] {
        assert!(
            world.in_workspace(&n.pose.translation.vector),
            "node left the workspace"
        );
    }
    match build_rrt(&world, &arm, &outside, &goal, &params, &rrt, 3) {
        Err(PlanError::InvalidStart(m)) => assert!(m.contains("outside the pusher's reach"), "{m}"),
        other => panic!("expected InvalidStart, got {other:?}"),
    }
    let real = perturbed_world(&world, &Perturbation::uniform(0.1)).unwrap();
    assert!(real.in_workspace(&between.translation.vector));
    assert!(!real.in_workspace(&outside.translation.vector));
}

/// On the Katana, with no perturbation, every executed push lands exactly on
/// its planned node: each plan is rooted at the executing world's own state.
#[test]
fn katana_without_perturbation_execution_reproduces_the_plan() {
    let s = Setup::load(
        Robot::Katana,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf"),
    )
    .unwrap();
    let ws = s.world.workspace.sector.unwrap();
    let pose = |r: f64, az: f64, yaw: f64| {
        let p = ws.at(r, az, 0.0);
        format!("{},{},{yaw}", p.x, p.y)
    };
    let real = perturbed_world(&s.world, &Perturbation::NONE).unwrap();
    let goal = pose(0.36, 0.1, 40.0);
    let r = trial(&s, &real, &pose(0.30, -0.2, 0.0), &goal, 40, 0);
    assert!(r.executed.len() >= 3, "only {} pushes", r.executed.len());
    assert_executed_as_planned(&r, &goal, &s);
}
