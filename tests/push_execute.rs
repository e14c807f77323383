//! Execution with re-planning (issue 3 item 7) on the slide-finger scene.

use std::path::Path;

use spamplan::push::execute::{
    perturbed_world, plan_and_execute, ExecParams, ExecReport, Perturbation,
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
    plan_and_execute(
        &s.world,
        real,
        s.pusher.as_ref(),
        &start,
        &goal,
        &PushParams::default(),
        &rrt,
        &exec,
        5,
        &mut |_, _| {},
    )
    .unwrap()
}

#[test]
fn without_perturbation_execution_reproduces_the_plan() {
    let s = setup();
    let real = perturbed_world(&s.world, &Perturbation::NONE).unwrap();
    let r = trial(&s, &real, "0.0,0.0,0", "0.12,0.0,30", 6, 0);
    assert!(!r.executed.is_empty(), "the plan has pushes to execute");
    for (i, e) in r.executed.iter().enumerate() {
        let d = (e.observed.translation.vector - e.planned.translation.vector).norm();
        let a = e.observed.rotation.angle_to(&e.planned.rotation);
        assert!(
            d < 1e-9 && a < 1e-9,
            "push {i}: executed pose differs from the plan by {d} m, {a} rad"
        );
    }
    assert_eq!(r.replans, 0);
}

#[test]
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
