//! Push tasks and planning with the Katana as the pusher (thesis §5.4.1–5.4.3)
//! on the real scene `mjcf/push/katana_polyflap.xml`, with fixed seeds.

use std::sync::Arc;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use spamplan::geometry::{rot_angle, trans_distance};
use spamplan::mujoco::Model;
use spamplan::push::{
    build_rrt, Katana, PlanError, PushParams, PushTask, PushWorld, Pusher, RrtParams,
};

fn scene() -> (PushWorld, Katana) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/push/katana_polyflap.xml");
    let model = Arc::new(Model::from_file(path).expect("katana_polyflap.xml loads"));
    PushWorld::katana(model).expect("arm and polyflap found by name")
}

/// World direction of an object-frame axis.
fn axis(x: &Isometry3<f64>, v: Vector3<f64>) -> Vector3<f64> {
    x.rotation * v
}

#[test]
fn katana_workspace_is_the_sector_inside_the_tip_envelope() {
    let (world, arm) = scene();
    let s = world
        .workspace
        .sector
        .expect("the Katana workspace is a sector");
    assert!((s.centre - arm.base().xy()).norm() < 1e-12);
    assert!(s.r_min > arm.envelope.r_min && s.r_max < arm.envelope.r_max);
    assert!(s.half_angle < arm.envelope.half_angle);
    // L is the sector's outer chord (plus the height range), not the box diagonal.
    let chord = 2.0 * s.r_max * s.half_angle.sin();
    let dz = world.workspace.region.max.z - world.workspace.region.min.z;
    assert!((world.workspace.l() - chord.hypot(dz)).abs() < 1e-4);
    // Object frames resting on the table (z = 0) are inside; the tip envelope
    // alone (z ≥ 12 mm) would have rejected them.
    let p = s.at(0.32, 0.0, 0.0);
    assert!(world.in_workspace(&p) && !arm.in_envelope(&p));
    assert!(!world.in_workspace(&s.at(0.15, 0.0, 0.0)));
}

#[test]
fn thesis_example_is_a_28_cm_90_degree_tip_over_inside_the_workspace() {
    let (world, arm) = scene();
    let task = PushTask::thesis_example(&world, &arm).expect("Fig. 5.3 task is valid");
    task.validate(&world).unwrap();
    let (dt, dr) = task.separation();
    assert!((dt - 0.28).abs() < 1e-3, "translated {dt} m");
    assert!((dr - 90.0).abs() < 1e-6, "rotated {dr}°");
    // Start: flange_a flat (object z up). Goal: flange_b flat (object x up),
    // i.e. the other resting class: a yaw alone never reaches it.
    assert!(axis(&task.start, Vector3::z()).z > 0.999);
    assert!(axis(&task.goal, Vector3::x()).z > 0.999);
    for x in [task.start, task.goal] {
        assert!(world.in_workspace(&x.translation.vector));
        assert!(
            x.translation.vector.z.abs() < 1e-6,
            "fold line on the table"
        );
    }
    // Mirror images across the workspace's centre line (the base's +x axis).
    let (a, b) = (task.start.translation.vector, task.goal.translation.vector);
    assert!((a.y + b.y).abs() < 1e-9 && (a.x - b.x).abs() < 1e-9);
}

#[test]
fn random_tasks_are_valid_far_apart_and_reproducible() {
    let (world, arm) = scene();
    let mut seen = Vec::new();
    for seed in 1..=4u64 {
        let task = PushTask::random(&world, &arm, seed).expect("a random task");
        task.validate(&world).unwrap();
        let (dt, dr) = task.separation();
        assert!(dt >= 0.10 || dr >= 45.0, "seed {seed}: {dt} m, {dr}°");
        for x in [task.start, task.goal] {
            let q = x.rotation.quaternion();
            assert!((q.norm() - 1.0).abs() < 1e-9);
            assert!(world.in_workspace(&x.translation.vector));
            // A flat resting class: flange_a (object z up) or flange_b (object x up) down.
            let up = x.rotation.inverse() * Vector3::z();
            assert!(up.z > 0.99 || up.x > 0.99, "seed {seed}: {x:?} not flat");
        }
        assert_eq!(PushTask::random(&world, &arm, seed).unwrap(), task);
        assert!(!seen.contains(&task), "seed {seed} repeats a task");
        seen.push(task);
    }
    // All three classes: still valid and reproducible.
    let any = PushTask::random_any(&world, &arm, 2).unwrap();
    any.validate(&world).unwrap();
    assert_eq!(PushTask::random_any(&world, &arm, 2).unwrap(), any);
}

#[test]
fn invalid_goals_and_starts_are_errors_before_planning() {
    let (world, arm) = scene();
    let good = PushTask::thesis_example(&world, &arm).unwrap();
    let s = world.workspace.sector.unwrap();
    let at = |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), good.goal.rotation);
    let nan = at(Vector3::new(f64::NAN, 0.0, 0.0));
    let behind = at(arm.base() - Vector3::new(0.2, 0.0, 0.0));
    let too_close = at(s.at(0.1, 0.0, 0.0));
    let off_sector = at(s.at(0.32, 1.2, 0.0));
    let not_unit = Isometry3::from_parts(
        good.goal.translation,
        UnitQuaternion::new_unchecked(Quaternion::new(0.5, 0.0, 0.0, 0.0)),
    );
    let (params, rrt) = (PushParams::default(), RrtParams::default());
    for goal in [nan, behind, too_close, off_sector, not_unit] {
        let task = PushTask { goal, ..good };
        assert!(matches!(
            task.validate(&world),
            Err(PlanError::InvalidGoal(_))
        ));
        let r = build_rrt(&world, &arm, &task.start, &goal, &params, &rrt, 0);
        assert!(
            matches!(r, Err(PlanError::InvalidGoal(_))),
            "{goal:?} gave {r:?}"
        );
    }
    let task = PushTask {
        start: off_sector,
        ..good
    };
    assert!(matches!(
        task.validate(&world),
        Err(PlanError::InvalidStart(_))
    ));
}

#[test]
fn a_short_katana_run_on_the_thesis_task_makes_progress_and_stays_in_reach() {
    let (world, arm) = scene();
    let task = PushTask::thesis_example(&world, &arm).unwrap();
    let rrt = RrtParams {
        max_iterations: Some(8),
        ..RrtParams::default()
    };
    let params = PushParams::default(); // N = 8, thesis ε, ζ2, ζ3
    let plan = build_rrt(&world, &arm, &task.start, &task.goal, &params, &rrt, 1).unwrap();
    let start_rho = world.metric().rho(&task.start, &task.goal);
    eprintln!(
        "{:?}: {} nodes, {} pushes, ρ {start_rho:.3} → {:.3} ({:.1} cm, {:.1}°), {:.1} s, {} steps",
        plan.status,
        plan.nodes.len(),
        plan.pushes(),
        plan.goal_error.rho,
        plan.goal_error.pose.trans * 100.0,
        plan.goal_error.pose.rot_deg,
        plan.elapsed,
        plan.sim_steps
    );
    assert!(plan.nodes.len() > 1, "the tree never grew");
    assert!(plan.goal_error.rho < start_rho - 0.01, "no progress");
    // §5.4.1: no node, and no pose on any edge, leaves the arm's reach.
    for n in &plan.nodes {
        assert!(world.in_workspace(&n.pose.translation.vector));
        for step in &n.edge {
            assert!(world.in_workspace(&step.pose.translation.vector));
            assert!(step.push.waypoints.iter().all(|q| q.len() == arm.dof()));
        }
    }
    // The records' errors are those of the nodes.
    for r in &plan.records {
        let n = &plan.nodes[r.node];
        assert!((r.error.pose.trans - trans_distance(&n.pose, &task.goal)).abs() < 1e-12);
        let deg = rot_angle(&n.pose.rotation, &task.goal.rotation).to_degrees();
        assert!((r.error.pose.rot_deg - deg).abs() < 1e-9);
    }
}

#[test]
fn katana_plans_do_not_depend_on_the_thread_count() {
    let (world, arm) = scene();
    let task = PushTask::random(&world, &arm, 3).unwrap();
    let params = PushParams {
        n: 4,
        ..PushParams::default()
    };
    let rrt = RrtParams {
        max_iterations: Some(3),
        ..RrtParams::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| build_rrt(&world, &arm, &task.start, &task.goal, &params, &rrt, 5).unwrap())
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.nodes.len(), b.nodes.len());
    for (na, nb) in a.nodes.iter().zip(&b.nodes) {
        assert_eq!(na.pose, nb.pose);
        assert_eq!(na.parent, nb.parent);
    }
    assert_eq!((a.sim_steps, a.candidates), (b.sim_steps, b.candidates));
}
