//! The push planner of thesis Ch. 5 against real MuJoCo on
//! `mjcf/push/finger_polyflap.xml`, with fixed seeds.

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use spamplan::geometry::{rot_angle, trans_distance};
use spamplan::mujoco::{Data, Model};
use spamplan::push::actions::free_faces;
use spamplan::push::local::Speculation;
use spamplan::push::rrt::settled_state;
use spamplan::push::{
    build_rrt, local_push_planner, sample_random_actions, simulate_action, Finger, PlanError,
    PushParams, PushWorld, Pusher, RrtParams, RrtStatus, SimStatus,
};

fn scene() -> (PushWorld, Finger) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/push/finger_polyflap.xml");
    let model = Arc::new(Model::from_file(path).expect("finger_polyflap.xml loads"));
    let finger = Finger::new(&model).expect("finger joints present");
    let world = PushWorld::new(model, finger.workspace()).expect("polyflap scene names present");
    (world, finger)
}

fn yawed(x: f64, y: f64, z: f64, yaw_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians()),
    )
}

fn start_pose() -> Isometry3<f64> {
    yawed(-0.1, 0.0, 0.0, 0.0)
}

#[test]
fn rho_is_zero_on_itself_symmetric_and_half_for_a_half_turn() {
    let (world, _) = scene();
    let m = world.metric();
    let a = start_pose();
    let b = yawed(0.05, 0.02, 0.0, 45.0);
    assert!(m.rho(&a, &a) < 1e-12);
    assert!((m.rho(&a, &b) - m.rho(&b, &a)).abs() < 1e-12);
    // 180° about z and no translation: rot = 1, so ρ = ½.
    let c = yawed(-0.1, 0.0, 0.0, 180.0);
    assert!((m.rho(&a, &c) - 0.5).abs() < 1e-9, "ρ = {}", m.rho(&a, &c));
    // L is the workspace diagonal: opposite corners are ½ apart translationally.
    let r = world.workspace.region;
    let lo = Isometry3::translation(r.min.x, r.min.y, r.min.z);
    let hi = Isometry3::translation(r.max.x, r.max.y, r.max.z);
    assert!((m.rho(&lo, &hi) - 0.5).abs() < 1e-9);
}

#[test]
fn sampled_actions_lie_on_free_faces_and_the_line_passes_through_the_object() {
    let (world, finger) = scene();
    let params = PushParams::default();
    let (state, _) = settled_state(&world, &finger, &start_pose(), &params).unwrap();
    let mut d = Data::new(world.model.clone()).unwrap();
    let free = free_faces(&world, &finger, &mut d, &state).unwrap();
    // Resting flat on flange_a: its bottom face (flange 0, −z) touches the table.
    assert!(!free
        .iter()
        .any(|f| f.flange == 0 && f.axis == 2 && !f.positive));
    assert!(free.len() >= 8 && free.len() < 12, "free faces: {free:?}");

    let pushes = sample_random_actions(&world, &finger, &state, 24, &params, 7).unwrap();
    assert!(
        pushes.len() >= 20,
        "only {} of 24 candidates found",
        pushes.len()
    );
    for p in &pushes {
        assert_ne!(p.entry.face, p.exit.face);
        assert!(free.contains(&p.entry.face) && free.contains(&p.exit.face));
        for sp in [&p.entry, &p.exit] {
            // The point lies on its face's plane (box half-size along its axis).
            let g = world.flanges[sp.face.flange];
            let pose = d.geom_pose(g).unwrap();
            let local = pose.inverse_transform_point(&sp.point.into());
            let half = world.model.geom_size()[g * 3 + sp.face.axis];
            assert!((local[sp.face.axis].abs() - half).abs() < 1e-9);
        }
        // Extended by d on both sides.
        assert!(((p.entry.point - p.start).norm() - params.extension).abs() < 1e-9);
        assert!(((p.end - p.exit.point).norm() - params.extension).abs() < 1e-9);
        // A ray along the line from the start meets the object first.
        let (dist, geom) = d
            .ray(&p.start, &p.direction(), None, true, None)
            .expect("ray hits");
        assert!(world.is_object_geom(geom), "ray hit geom {geom}");
        assert!(dist <= params.extension + 1e-6);
        // Reachable: the waypoints reproduce the line.
        assert!(p.waypoints.len() >= 2);
    }
}

#[test]
fn simulate_action_moves_the_object_and_the_result_is_settled() {
    let (world, finger) = scene();
    // Alg. 4 stops at the first rise of ρ; with an unbounded tolerance every push
    // runs to its end, so each one that touches the object must move it.
    let params = PushParams {
        rise_tolerance: f64::INFINITY,
        ..PushParams::default()
    };
    let (state, x) = settled_state(&world, &finger, &start_pose(), &params).unwrap();
    let pushes = sample_random_actions(&world, &finger, &state, 16, &params, 3).unwrap();
    let x_rand = yawed(0.0, 0.0, 0.0, 90.0);
    let mut d = Data::new(world.model.clone()).unwrap();
    let mut moved = 0;
    for p in &pushes {
        let out = simulate_action(&world, &finger, &mut d, &state, p, &x_rand, &params);
        assert!(
            !matches!(out.status, SimStatus::Engine(_)),
            "{:?}",
            out.status
        );
        assert!(out.steps > 0 && out.finger_path.len() > 2);
        if out.status == SimStatus::Moved {
            moved += 1;
            assert!(world.metric().rho(&x, &out.pose) >= params.min_effect);
            assert!((out.rho - world.metric().rho(&x_rand, &out.pose)).abs() < 1e-12);
            // Settled: the saved state has the object at rest and the finger home.
            d.restore(&out.state).unwrap();
            let (lin, ang) = world.object_speed(&d).unwrap();
            assert!(lin < params.settle.lin_speed && ang < params.settle.ang_speed);
            let q = finger.joints(&d);
            assert!(
                q.iter()
                    .zip(finger.home())
                    .all(|(a, b)| (a - b).abs() < 2e-3),
                "finger at {q:?}"
            );
            let dist = trans_distance(&x, &out.pose);
            assert!(
                dist < 0.3,
                "a {:.2} m push moved the object {dist} m",
                p.length()
            );
        } else {
            assert_eq!(
                out.pose, x,
                "a discarded push ({:?}) reports the start pose",
                out.status
            );
        }
    }
    // Some pushes only tilt flange_b, which falls back (NoEffect); most slide or turn it.
    assert!(
        moved >= 4,
        "only {moved} of {} pushes moved the object",
        pushes.len()
    );
}

#[test]
fn simulate_action_stops_at_the_first_rise_of_rho() {
    let (world, finger) = scene();
    let params = PushParams::default();
    let (state, x) = settled_state(&world, &finger, &start_pose(), &params).unwrap();
    let pushes = sample_random_actions(&world, &finger, &state, 8, &params, 3).unwrap();
    // x_rand = x: any motion raises ρ, so every push stops before it moves the object.
    let mut d = Data::new(world.model.clone()).unwrap();
    for p in &pushes {
        let out = simulate_action(&world, &finger, &mut d, &state, p, &x, &params);
        assert_eq!(out.status, SimStatus::NoEffect);
        assert_eq!(out.pose, x);
    }
}

fn small_budget() -> RrtParams {
    RrtParams {
        max_iterations: Some(3),
        ..RrtParams::default()
    }
}

/// Runs `f` on a rayon pool of `threads` workers.
fn on_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn same_seed_same_plan_on_one_and_two_threads() {
    let (world, finger) = scene();
    let params = PushParams {
        n: 4,
        ..PushParams::default()
    };
    let goal = yawed(0.05, 0.0, 0.0, 45.0);
    let run = |threads: usize| {
        on_threads(threads, || {
            build_rrt(
                &world,
                &finger,
                &start_pose(),
                &goal,
                &params,
                &small_budget(),
                11,
            )
            .unwrap()
        })
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.nodes.len(), b.nodes.len());
    assert!(a.nodes.len() > 1, "the tree never grew");
    for (na, nb) in a.nodes.iter().zip(&b.nodes) {
        assert_eq!(na.pose, nb.pose);
        assert_eq!(na.parent, nb.parent);
        assert_eq!(na.edge.len(), nb.edge.len());
    }
    assert_eq!(a.sim_steps, b.sim_steps);
    assert_eq!(a.candidates, b.candidates);
    // the 2-worker bound is counted in steps, so it is the same too, and it
    // lies between one worker (all steps) and a perfect split (half)
    assert_eq!(a.two_worker_steps, b.two_worker_steps);
    assert!(2 * a.two_worker_steps >= a.sim_steps && a.two_worker_steps < a.sim_steps);
}

/// The pipelined local planner (`spamplan::push::pipeline`) on two workers
/// starts batches on guesses, and its plans are still exactly the one-worker
/// plans, where no guess is ever made.
#[test]
fn guessed_batches_leave_every_local_plan_unchanged() {
    let (world, finger) = scene();
    let params = PushParams::default(); // N = 8, ζ2 = ζ3 = 3
    let (near, _) = settled_state(&world, &finger, &start_pose(), &params).unwrap();
    let targets = [
        yawed(0.05, 0.0, 0.0, 45.0),
        yawed(-0.1, 0.1, 0.0, 0.0),
        yawed(-0.2, -0.05, 0.0, -30.0),
    ];
    let plans = |threads: usize| {
        on_threads(threads, || {
            (0..6u64)
                .map(|k| {
                    let x_rand = &targets[k as usize % targets.len()];
                    local_push_planner(&world, &finger, &near, x_rand, &params, 100 + k).unwrap()
                })
                .collect::<Vec<_>>()
        })
    };
    let (one, two) = (plans(1), plans(2));
    let (mut guessed, mut pushes) = (Speculation::default(), 0);
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        let rhos =
            |p: &spamplan::push::LocalPlan| p.steps.iter().map(|s| s.rho).collect::<Vec<_>>();
        assert!(
            a.steps == b.steps,
            "local plan {k}: ρ along π {:?} on one worker, {:?} on two",
            rhos(a),
            rhos(b)
        );
        assert_eq!(
            (
                a.iterations,
                a.failures,
                a.candidates,
                a.sim_steps,
                a.two_worker_steps
            ),
            (
                b.iterations,
                b.failures,
                b.candidates,
                b.sim_steps,
                b.two_worker_steps
            )
        );
        assert_eq!(
            a.speculation,
            Speculation::default(),
            "one worker never guesses"
        );
        assert!(b.speculation.kept <= b.speculation.batches);
        assert!(b.iterations <= params.zeta2 + params.zeta3);
        guessed += b.speculation;
        pushes += a.steps.len();
    }
    assert!(pushes > 0, "no local plan found a useful push");
    assert!(
        guessed.batches > 0 && guessed.candidates > 0,
        "two workers never started a batch on a guess: {guessed:?}"
    );
}

#[test]
fn rrt_with_the_slide_finger_reaches_a_modest_goal() {
    let (world, finger) = scene();
    let params = PushParams::default(); // N = 8, ε = 0.01, ζ2 = ζ3 = 3
    let rrt = RrtParams {
        goal_bias: 0.3,
        max_iterations: Some(150),
        ..RrtParams::default()
    };
    let goal = yawed(0.05, 0.0, 0.0, 45.0); // 15 cm and 45° from the start
    let plan = build_rrt(&world, &finger, &start_pose(), &goal, &params, &rrt, 1).unwrap();
    eprintln!(
        "status {:?}: {} nodes, {} iterations, {} pushes on the path, error {:.3} m / {:.1}°, {:.1} s, {} steps",
        plan.status,
        plan.nodes.len(),
        plan.iterations,
        plan.pushes(),
        plan.goal_error.pose.trans,
        plan.goal_error.pose.rot_deg,
        plan.elapsed,
        plan.sim_steps
    );
    assert_eq!(plan.status, RrtStatus::Solved);
    let last = plan.path.last().unwrap().pose;
    assert!(trans_distance(&last, &goal) <= 0.06);
    assert!(rot_angle(&last.rotation, &goal.rotation).to_degrees() <= 9.0);
    assert_eq!(plan.records.len(), plan.nodes.len() - 1);
    assert!(plan.path.iter().skip(1).all(|s| s.push.is_some()));
}

#[test]
fn invalid_goals_are_errors_before_planning() {
    let (world, finger) = scene();
    let params = PushParams::default();
    let rrt = RrtParams::default();
    let nan = yawed(f64::NAN, 0.0, 0.0, 0.0);
    let far = yawed(2.0, 0.0, 0.0, 0.0);
    let not_unit = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0)),
    );
    for goal in [nan, far, not_unit] {
        let r = build_rrt(&world, &finger, &start_pose(), &goal, &params, &rrt, 0);
        assert!(
            matches!(r, Err(PlanError::InvalidGoal(_))),
            "{goal:?} gave {r:?}"
        );
    }
    let r = build_rrt(&world, &finger, &far, &start_pose(), &params, &rrt, 0);
    assert!(matches!(r, Err(PlanError::InvalidStart(_))));
    let _ = PI;
    let _ = finger.tip_radius();
}

#[test]
fn a_mujoco_warning_inside_a_push_discards_the_candidate() {
    let (world, finger) = scene();
    let params = PushParams::default();
    let (state, x) = settled_state(&world, &finger, &start_pose(), &params).unwrap();
    let mut push = sample_random_actions(&world, &finger, &state, 1, &params, 5)
        .unwrap()
        .remove(0);
    // A NaN joint target makes MuJoCo raise "bad number in ctrl" mid-push.
    for q in push.waypoints.iter_mut().skip(1) {
        q.iter_mut().for_each(|v| *v = f64::NAN);
    }
    let mut d = Data::new(world.model.clone()).unwrap();
    let out = simulate_action(&world, &finger, &mut d, &state, &push, &x, &params);
    assert!(
        matches!(out.status, SimStatus::Engine(_)),
        "{:?}",
        out.status
    );
    assert!(!out.is_candidate());
    assert_eq!(out.pose, x);
    // The same Data is usable again for the next candidate.
    let ok = simulate_action(
        &world,
        &finger,
        &mut d,
        &state,
        &push_clean(&world, &finger, &state),
        &x,
        &params,
    );
    assert!(
        !matches!(ok.status, SimStatus::Engine(_)),
        "{:?}",
        ok.status
    );
}

fn push_clean(
    world: &PushWorld,
    finger: &Finger,
    state: &spamplan::mujoco::State,
) -> spamplan::push::Push {
    sample_random_actions(world, finger, state, 1, &PushParams::default(), 5)
        .unwrap()
        .remove(0)
}
