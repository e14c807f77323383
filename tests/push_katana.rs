//! The Katana pusher on the real MuJoCo scene `mjcf/push/katana_polyflap.xml`
//! (thesis §5.3.2, §5.4.1): loading, IK in the envelope, servo tracking, a
//! physical push, and the approach check. No mocks, no timed assertions.

use std::sync::Arc;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::mujoco::{Data, MjError, Model, ObjKind};
use spamplan::push::{Katana, Pusher};

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/push/katana_polyflap.xml");

fn setup() -> (Arc<Model>, Katana, Data) {
    let model = Arc::new(Model::from_file(SCENE).expect("scene loads"));
    let arm = Katana::new(&model).expect("arm found by name");
    let data = Data::new(model.clone()).unwrap();
    (model, arm, data)
}

/// FK check: the tip centre `q` puts at, computed afresh on `scratch`.
fn fk(arm: &Katana, scratch: &mut Data, q: &[f64]) -> Vector3<f64> {
    arm.place(scratch, q);
    scratch.kinematics().unwrap();
    arm.tip_position(scratch)
}

#[test]
fn scene_loads_and_names_resolve() {
    let (model, arm, _) = setup();
    assert_eq!(arm.dof(), 5);
    assert!((arm.tip_radius() - 0.01).abs() < 1e-12);
    assert_eq!(model.nu(), 5);
    model.id(ObjKind::Joint, "polyflap_free").unwrap();
    // The finger scene has no arm: the constructor must say which name is missing.
    let finger = Model::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/mjcf/push/finger_polyflap.xml"
    ))
    .unwrap();
    match Katana::new(&finger) {
        Err(MjError::NameNotFound { name, .. }) => assert_eq!(name, "katana_j1"),
        other => panic!("expected NameNotFound, got {other:?}"),
    }
}

#[test]
fn home_pose_holds_under_gravity() {
    let (_, arm, mut data) = setup();
    arm.place(&mut data, &arm.home());
    data.forward().unwrap();
    let start = arm.tip_position(&data);
    assert!(start.z > 0.25, "home tip {start} should be parked high");
    let arm_contacts = data
        .contacts()
        .iter()
        .filter(|c| arm.is_arm_geom(c.geom1) || arm.is_arm_geom(c.geom2))
        .count();
    assert_eq!(arm_contacts, 0, "home pose touches something");
    data.step_n(500).unwrap();
    data.forward().unwrap();
    let drift = (arm.tip_position(&data) - start).norm();
    println!("home tip drift over 1 s: {:.3} mm", drift * 1e3);
    assert!(drift < 2e-3, "tip drifted {:.2} mm", drift * 1e3);
}

#[test]
fn ik_reaches_random_points_in_envelope() {
    let (_, arm, mut scratch) = setup();
    let env = arm.envelope;
    let mut rng = ChaCha8Rng::seed_from_u64(20160301);
    let (n, mut ok, mut down) = (400, 0, 0);
    let mut guess = arm.home();
    for _ in 0..n {
        let r = rng.gen_range(env.r_min..=env.r_max);
        let az = rng.gen_range(-env.half_angle..=env.half_angle);
        let z = rng.gen_range(env.z_min..=env.z_max);
        let p = arm.base() + Vector3::new(r * az.cos(), r * az.sin(), z);
        assert!(arm.in_envelope(&p));
        // Alternate between solving from home and from the previous answer,
        // as the planner does for push start and end points.
        let from = if rng.gen_bool(0.5) {
            arm.home()
        } else {
            guess.clone()
        };
        if let Some(q) = arm.solve_ik(&mut scratch, &p, &from) {
            let (lo, hi) = arm.limits();
            assert!(q
                .iter()
                .zip(lo.iter().zip(&hi))
                .all(|(v, (l, h))| l <= v && v <= h));
            let err = (fk(&arm, &mut scratch, &q) - p).norm();
            if err < 1e-3 {
                ok += 1;
            }
            if arm.finger_axis(&scratch).z < -0.5 {
                down += 1;
            }
            guess = q;
        }
    }
    println!("IK in envelope: {ok}/{n} within 1 mm, {down}/{n} with the finger ≥ 30° down");
    assert!(ok as f64 >= 0.95 * n as f64, "only {ok}/{n} solved");
    assert!(
        down as f64 >= 0.95 * n as f64,
        "finger not pointing down: {down}/{n}"
    );
}

#[test]
fn ik_fails_out_of_reach() {
    let (_, arm, mut scratch) = setup();
    let far = arm.base() + Vector3::new(0.9, 0.0, 0.05);
    assert!(!arm.in_envelope(&far));
    assert!(arm.solve_ik(&mut scratch, &far, &arm.home()).is_none());
    let high = arm.base() + Vector3::new(0.0, 0.0, 1.0);
    assert!(arm.solve_ik(&mut scratch, &high, &arm.home()).is_none());
}

/// Drives `traj` through the servos, moving ctrl linearly between waypoints
/// at `steps_per_wp` steps each, then holds the last one for 0.5 s; returns
/// the tip centre after every step, the settled one last.
fn track(
    arm: &Katana,
    data: &mut Data,
    traj: &[Vec<f64>],
    steps_per_wp: usize,
) -> Vec<Vector3<f64>> {
    arm.place(data, &traj[0]);
    data.forward().unwrap();
    let mut tips = Vec::new();
    for w in traj.windows(2) {
        for s in 1..=steps_per_wp {
            let t = s as f64 / steps_per_wp as f64;
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + (b - a) * t)
                .collect();
            arm.command(data, &q);
            data.step().unwrap();
            data.forward().unwrap();
            tips.push(arm.tip_position(data));
        }
    }
    for _ in 0..250 {
        data.step().unwrap();
    }
    data.forward().unwrap();
    tips.push(arm.tip_position(data));
    tips
}

fn dist_to_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
    (p - (a + ab * t)).norm()
}

#[test]
fn servos_track_a_line() {
    let (model, arm, mut scratch) = setup();
    let mut data = Data::new(model).unwrap();
    // 10 cm across the front of the base, clear of the polyflap at the origin.
    let a = arm.base() + Vector3::new(0.25, -0.05, 0.05);
    let b = arm.base() + Vector3::new(0.25, 0.05, 0.05);
    let start = arm.solve_ik(&mut scratch, &a, &arm.home()).unwrap();
    let traj = arm
        .line_trajectory(&mut scratch, &a, &b, 0.005, &start)
        .unwrap();
    // 5 mm per 50 steps (0.1 s): 5 cm/s, a slow push.
    let tips = track(&arm, &mut data, &traj, 50);
    let worst = tips
        .iter()
        .map(|p| dist_to_segment(p, &a, &b))
        .fold(0.0, f64::max);
    let final_err = (tips.last().unwrap() - b).norm();
    println!(
        "line tracking: worst {:.2} mm off the line, final {:.2} mm",
        worst * 1e3,
        final_err * 1e3
    );
    assert!(
        worst < 4e-3,
        "tip strayed {:.2} mm from the line",
        worst * 1e3
    );
    assert!(final_err < 2e-3, "final error {:.2} mm", final_err * 1e3);
}

#[test]
fn push_along_the_table_moves_the_polyflap() {
    let (model, arm, mut scratch) = setup();
    let mut data = Data::new(model.clone()).unwrap();
    let free = model.id(ObjKind::Joint, "polyflap_free").unwrap();
    let before = data.free_joint_pose(free).unwrap().translation.vector;
    // Into the upright flange (x = 0..5 mm) at 4 cm height, pushing away from the base.
    let a = Vector3::new(-0.06, 0.0, 0.04);
    let b = Vector3::new(0.08, 0.0, 0.04);
    assert!(arm.in_envelope(&a) && arm.in_envelope(&b));
    let start = arm.solve_ik(&mut scratch, &a, &arm.home()).unwrap();
    assert!(arm.approach_is_free(&mut scratch, &start).unwrap());
    let traj = arm
        .line_trajectory(&mut scratch, &a, &b, 0.005, &start)
        .unwrap();
    track(&arm, &mut data, &traj, 50);
    let after = data.free_joint_pose(free).unwrap().translation.vector;
    let moved = (after - before).norm();
    println!("push moved the polyflap {:.1} cm", moved * 1e2);
    assert!(moved > 0.03, "polyflap moved only {:.1} mm", moved * 1e3);
    assert!(!data.is_poisoned());
}

#[test]
fn approach_check_sees_table_and_object() {
    let (_, arm, mut scratch) = setup();
    // Clear: a point to the side of the base, away from the polyflap.
    let clear = arm.base() + Vector3::new(0.2, 0.15, 0.05);
    let q = arm.solve_ik(&mut scratch, &clear, &arm.home()).unwrap();
    assert!(arm.approach_is_free(&mut scratch, &q).unwrap());
    // Through the table: shoulder 103° forward, the arm straight, dives under the top.
    assert!(!arm
        .approach_is_free(&mut scratch, &[0.0, 1.8, 0.2, 0.0, 0.0])
        .unwrap());
    // Tip 2 cm under the table: the finger shaft is in the table too.
    let under = arm.base() + Vector3::new(0.3, 0.0, -0.02);
    let q = arm.solve_ik(&mut scratch, &under, &arm.home()).unwrap();
    assert!(!arm.approach_is_free(&mut scratch, &q).unwrap());
    // Tip inside the upright flange: the finger shaft above it crosses the flange.
    let inside = Vector3::new(0.0025, 0.0, 0.05);
    let q = arm.solve_ik(&mut scratch, &inside, &arm.home()).unwrap();
    assert!(!arm.approach_is_free(&mut scratch, &q).unwrap());
    // The scratch state is given back as it was: the polyflap still at the origin.
    let free = scratch.model().id(ObjKind::Joint, "polyflap_free").unwrap();
    assert!(
        scratch
            .free_joint_pose(free)
            .unwrap()
            .translation
            .vector
            .norm()
            < 1e-9
    );
}

#[test]
fn envelope_is_a_sector_in_front_of_the_base() {
    let (_, arm, _) = setup();
    let at = |r: f64, az: f64, z: f64| arm.base() + Vector3::new(r * az.cos(), r * az.sin(), z);
    assert!(arm.in_envelope(&at(0.32, 0.0, 0.05)));
    assert!(
        !arm.in_envelope(&at(0.10, 0.0, 0.05)),
        "too close to the base axis"
    );
    assert!(
        !arm.in_envelope(&at(0.55, 0.0, 0.05)),
        "beyond the outer radius"
    );
    assert!(!arm.in_envelope(&at(0.32, 2.0, 0.05)), "outside the sector");
    assert!(
        !arm.in_envelope(&at(0.32, 0.0, 0.20)),
        "too high above the table"
    );
    assert!(!arm.in_envelope(&at(0.32, 0.0, 0.0)), "tip in the table");
    // The polyflap's starting place is well inside.
    assert!(arm.in_envelope(&Vector3::new(0.05, 0.0, 0.05)));
}
