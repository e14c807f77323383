//! Execution, lift and grasp quality (issue 6 items 1 and 5), real MuJoCo:
//! with the true pose known (one correct hypothesis) the plan executes to
//! the target grasp and the lift succeeds on every object; glued mode keeps
//! the object still; a contact monitor stops the arm; the ε-metric's
//! properties on hand-made grasps.

use std::path::Path;
use std::time::Instant;

use nalgebra::{Translation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::grasp::execution::contact::{ContactDetector, DetectorParams};
use spamplan::grasp::execution::execute::{
    execute, ramp_share, segment_profile, segment_steps, start_data, ExecParams, ExecStatus,
    NoMonitor, StepInfo, Verdict,
};
use spamplan::grasp::execution::lift::{finger_of_geom, fingers_touching, lift, LiftParams};
use spamplan::grasp::execution::quality::{epsilon, grasp_quality, GraspContact, QualityParams};
use spamplan::grasp::planning::cost::CostKind;
use spamplan::grasp::planning::ik::{solve, IkOptions};
use spamplan::grasp::planning::planner::PlannerParams;
use spamplan::grasp::planning::robot::config;
use spamplan::grasp::planning::space::PrmStatus;
use spamplan::grasp::scenario::Scenario;
use spamplan::world::joints::NUM_ARM;

const OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];

fn mjcf() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"))
}

fn scenario(name: &str) -> (Scenario, Vec<Vec<f64>>) {
    let s = Scenario::truth_only(name, mjcf(), 3).unwrap();
    let r = s.plan(CostKind::Plain, &PlannerParams::default(), 1);
    assert_eq!(r.status, PrmStatus::Exact, "{name}: {:?}", r.status);
    (s, r.trajectory)
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn true_pose_plan_reaches_the_grasp_and_lifts_every_object() {
    for name in OBJECTS {
        let t0 = Instant::now();
        let (s, traj) = scenario(name);
        let w = &s.world;
        let t_plan = t0.elapsed().as_secs_f64();
        let mut d = start_data(w, &traj[0]).unwrap();
        let e = execute(w, &mut d, &traj, &ExecParams::default(), &mut NoMonitor);
        assert_eq!(e.status, ExecStatus::Completed, "{name}");
        d.forward().unwrap();
        // the arm is at x̂_goal and the wrist where the grasp file puts it
        let goal = traj.last().unwrap();
        let arm_err = (0..NUM_ARM)
            .map(|i| (e.final_q[i] - goal[i]).abs())
            .fold(0.0, f64::max);
        let wrist = w.hand_base_pose(&d).unwrap();
        let want = s.truth * s.object.grasp.wrist_pose();
        let wrist_err = (wrist.translation.vector - want.translation.vector).norm();
        let moved =
            (w.object_pose(&d).unwrap().translation.vector - s.truth.translation.vector).norm();
        let touching = fingers_touching(w, &d, &finger_of_geom(w));
        let q = grasp_quality(w, &d, &QualityParams::default()).unwrap();
        let n_contacts = spamplan::grasp::execution::quality::hand_object_contacts(w, &d)
            .unwrap()
            .len();
        let t_exec = t0.elapsed().as_secs_f64() - t_plan;
        let l = lift(w, &mut d, &LiftParams::default());
        println!(
            "{name}: exec {:.2} s sim ({} steps, {t_exec:.2} s wall, plan {t_plan:.2} s); arm err {:.2} mrad, \
             wrist err {:.2} mm, object moved {:.1} mm, touching {touching:?}, table contact {}; \
             quality ε = {q:.3e} ({} contacts); lift {l:?} ({:.2} s wall)",
            e.time,
            e.steps,
            arm_err * 1e3,
            wrist_err * 1e3,
            moved * 1e3,
            e.touched_table(),
            n_contacts,
            t0.elapsed().as_secs_f64() - t_plan - t_exec
        );
        assert!(arm_err < 0.01, "{name}: arm off the goal by {arm_err} rad");
        assert!(wrist_err < 0.005, "{name}: wrist off by {wrist_err} m");
        assert!(!e.touched_table(), "{name}: the robot touched the table");
        // free object: the fingers arrive before the thumb and push it a
        // little (the jug ~2 cm); the grasp must still be reached
        assert!(moved < 0.03, "{name}: closing pushed the object {moved} m");
        assert!(
            touching[0] && touching[1..].iter().any(|&t| t),
            "{name}: {touching:?}"
        );
        assert!(l.success, "{name}: lift failed: {l:?}");
    }
}

/// The goal hand, then A1 turned by 0.06 rad: the closed hand sweeps sideways
/// through the object.
fn push_through(traj: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut t = traj.to_vec();
    let mut q = traj.last().unwrap().clone();
    q[0] += 0.06;
    t.push(q);
    t
}

#[test]
fn glued_object_does_not_move_under_contact() {
    let (s, traj) = scenario("jug");
    let w = &s.world;
    let traj = push_through(&traj);
    let mut moved = [0.0; 2];
    for (i, glued) in [false, true].into_iter().enumerate() {
        let mut d = start_data(w, &traj[0]).unwrap();
        let p0 = w.object_pose(&d).unwrap();
        let p = ExecParams {
            glued,
            ..ExecParams::default()
        };
        let e = execute(w, &mut d, &traj, &p, &mut NoMonitor);
        assert_eq!(e.status, ExecStatus::Completed);
        assert!(e.touched_object());
        let p1 = w.object_pose(&d).unwrap();
        moved[i] = (p1.translation.vector - p0.translation.vector).norm()
            + p1.rotation.angle_to(&p0.rotation) * 0.1;
    }
    println!(
        "jug pushed sideways: free moved {:.1} mm, glued {:.2e} m",
        moved[0] * 1e3,
        moved[1]
    );
    assert!(
        moved[0] > 0.005,
        "the free jug should be pushed: {}",
        moved[0]
    );
    assert!(moved[1] < 1e-9, "the glued jug moved {}", moved[1]);
}

#[test]
fn contact_monitor_stops_the_arm_within_a_few_steps() {
    // straight joint-space move from the pre-grasp to 6 cm past the grasp
    // along the approach (hand open): the palm runs into the jug's rim
    let s = Scenario::truth_only("jug", mjcf(), 3).unwrap();
    let w = &s.world;
    let d0 = w.new_data().unwrap();
    let g = &s.object.grasp;
    let opt = IkOptions::default();
    let ready = spamplan::world::joints::ARM_READY;
    let pre = solve(w, &d0, &(s.truth * g.pregrasp_wrist_pose()), &ready, &opt).unwrap();
    let deep = s.truth * g.wrist_pose() * Translation3::new(0.0, 0.0, 0.06);
    let past = solve(w, &d0, &deep, &pre, &opt).unwrap();
    let open = g.pregrasp.joints.to_array();
    let traj = vec![config(&pre, &open), config(&past, &open)];
    let mut d = start_data(w, &traj[0]).unwrap();
    let mut at_stop = None;
    let mut monitor = |i: &StepInfo| {
        if w.robot_object_contacts(i.data).unwrap().is_empty() {
            Verdict::Continue
        } else {
            at_stop = Some((i.step, w.hand_base_pose(i.data).unwrap()));
            Verdict::Stop
        }
    };
    let e = execute(w, &mut d, &traj, &ExecParams::default(), &mut monitor);
    assert_eq!(e.status, ExecStatus::Stopped);
    let (step, wrist) = at_stop.unwrap();
    assert_eq!(e.stop_step, Some(step));
    assert_eq!(e.first_object_contact().unwrap().first_step, step);
    d.forward().unwrap();
    let after = w.hand_base_pose(&d).unwrap();
    let drift = (after.translation.vector - wrist.translation.vector).norm();
    let rb = w.robot().unwrap();
    let arm_speed = rb
        .arm_joints
        .iter()
        .map(|&j| d.qvel()[w.model.jnt_dofadr()[j] as usize].abs())
        .fold(0.0, f64::max);
    let depth = e.contacts.iter().map(|c| c.max_depth).fold(0.0, f64::max);
    println!(
        "stopped at step {step} (progress {:.3}), wrist drift after stop {:.2} mm over {} steps, \
         arm speed at end {arm_speed:.4} rad/s, deepest contact {:.2} mm",
        e.progress,
        drift * 1e3,
        e.steps - step,
        depth * 1e3
    );
    assert!(e.progress < 0.99, "the move should be cut short");
    // the wrist was moving at ~0.25 m/s; the servos brake it within millimetres
    assert!(
        drift < 0.005,
        "the arm kept moving {drift} m after the stop"
    );
    assert!(
        arm_speed < 0.05,
        "the arm is still moving at {arm_speed} rad/s"
    );
}

/// Planned reaches in free space read no contact: the torque detector
/// (Alg. 5, calibrated on motions that start and end at rest) stays quiet
/// through every start and waypoint corner of a PRM plan's approach, also
/// for a motion that begins where the previous one stopped, as a re-plan
/// does. The object is held 3 m above its pose, out of reach.
#[test]
fn planned_approaches_without_the_object_read_no_contact() {
    for name in OBJECTS {
        let s = Scenario::truth_only(name, mjcf(), 3).unwrap();
        let r = s.plan(CostKind::Plain, &PlannerParams::default(), 1);
        assert_eq!(r.status, PrmStatus::Exact, "{name}: {:?}", r.status);
        let closing = r.closing_index.unwrap_or(r.trajectory.len() - 1);
        let approach = r.trajectory[..=closing].to_vec();
        let back: Vec<Vec<f64>> = approach.iter().rev().cloned().collect();
        // there and back in one motion: a corner that reverses every joint
        let round_trip: Vec<Vec<f64>> = approach.iter().chain(&back[1..]).cloned().collect();
        let margin = DetectorParams::default().threshold / 3.0;
        let motions = [&approach, &back, &round_trip];
        for (k, (peak, first)) in
            free_motion_responses(&s, &motions, ExecParams::default().ramp_time)
                .iter()
                .enumerate()
        {
            assert!(
                first.is_none(),
                "{name} motion {k}: a contact read at (step, progress, joints) {first:?}"
            );
            // and with a margin: the calibration's approaches respond ~1e-4 N m
            assert!(
                *peak < margin,
                "{name} motion {k}: the robot's own motion responds {peak:.2e} N m, within a factor 3 of the threshold"
            );
        }
        // without ramps (constant speed, the velocity jumping at starts and
        // corners) the same motions come within that factor
        let jumps = free_motion_responses(&s, &motions, 0.0);
        let peak = jumps.iter().map(|(p, _)| *p).fold(0.0, f64::max);
        assert!(
            peak > margin,
            "{name}: without ramps the motion responds only {peak:.2e} N m"
        );
    }
}

/// Runs `motions` one after the other with the object 3 m above its pose
/// and ramps of `ramp_time` s, after the servos settle under gravity (as
/// every episode does); per motion the detector's peak |response| and its
/// first detection. Asserts the motions complete without touching the object.
#[allow(clippy::type_complexity)]
fn free_motion_responses(
    s: &Scenario,
    motions: &[&Vec<Vec<f64>>],
    ramp_time: f64,
) -> Vec<(f64, Option<(usize, f64, Vec<&'static str>)>)> {
    let w = &s.world;
    let p = ExecParams {
        glued: true,
        ramp_time,
        ..ExecParams::default()
    };
    let mut d = start_data(w, &motions[0][0]).unwrap();
    let away = Translation3::new(0.0, 0.0, 3.0) * s.truth;
    d.set_free_joint_pose(w.object_joint, &away).unwrap();
    d.forward().unwrap();
    let settle = (p.settle_time / w.model.timestep()).round() as usize;
    d.step_n(settle).unwrap();
    let name = &s.object.name;
    motions
        .iter()
        .enumerate()
        .map(|(k, motion)| {
            let mut detector = ContactDetector::new(DetectorParams::default());
            let mut first = None;
            let mut peak: f64 = 0.0;
            let mut monitor = |i: &StepInfo| {
                if let Some(det) = detector.push(&i.torques) {
                    first.get_or_insert((i.step, i.progress, det.joint_names()));
                }
                peak = detector.response().iter().fold(peak, |m, x| m.max(x.abs()));
                Verdict::Continue
            };
            let e = execute(w, &mut d, motion, &p, &mut monitor);
            println!(
                "{name} motion {k}, ramps {ramp_time} s: {} waypoints, {} steps, peak response {peak:.2e} N m",
                motion.len(),
                e.steps
            );
            assert_eq!(e.status, ExecStatus::Completed, "{name} motion {k}");
            assert!(!e.touched_object(), "{name} motion {k} touched the object");
            (peak, first)
        })
        .collect()
}

#[test]
fn timing_follows_the_speed_limits_and_bad_targets_are_a_status() {
    let (s, traj) = scenario("stapler");
    let w = &s.world;
    let p = ExecParams {
        glued: true,
        ..ExecParams::default()
    };
    let dt = w.model.timestep();
    let want: usize = traj
        .windows(2)
        .map(|q| segment_steps(&q[0], &q[1], &p, dt))
        .sum::<usize>()
        + (p.settle_time / dt).round() as usize;
    let mut d = start_data(w, &traj[0]).unwrap();
    let e = execute(w, &mut d, &traj, &p, &mut NoMonitor);
    assert_eq!(e.status, ExecStatus::Completed);
    assert_eq!(e.steps, want);
    assert!((e.time - want as f64 * dt).abs() < 1e-9);
    // the commanded targets: the fastest arm joint peaks at (not above) its
    // limit, and every segment starts and ends at rest
    let mut v_peak: f64 = 0.0;
    for q in traj.windows(2) {
        let n = segment_steps(&q[0], &q[1], &p, dt);
        let ramp = ramp_share(n, &p, dt);
        let at = |k: usize| segment_profile(k as f64 / n as f64, ramp);
        for k in 1..=n {
            let ds = at(k) - at(k - 1);
            let v = (0..NUM_ARM)
                .map(|j| (q[1][j] - q[0][j]).abs() * ds / dt)
                .fold(0.0, f64::max);
            v_peak = v_peak.max(v);
        }
        let first = (0..NUM_ARM)
            .map(|j| (q[1][j] - q[0][j]).abs() * at(1) / dt)
            .fold(0.0, f64::max);
        assert!(
            n < 40 || first < 0.05 * p.arm_speed,
            "a segment starts at {first} rad/s"
        );
    }
    assert!(
        v_peak <= p.arm_speed + 1e-9 && v_peak > 0.9 * p.arm_speed,
        "{v_peak}"
    );
    // a NaN target: MuJoCo's warning becomes a status, not a panic
    let mut bad = traj.clone();
    let k = bad.len() - 1;
    bad[k][0] = f64::NAN;
    let mut d = start_data(w, &bad[0]).unwrap();
    let e = execute(w, &mut d, &bad, &p, &mut NoMonitor);
    println!("NaN target: {:?} after {} steps", e.status, e.steps);
    assert!(
        matches!(e.status, ExecStatus::SimulationError(_)),
        "{:?}",
        e.status
    );
    let e = execute(w, &mut d, &[], &p, &mut NoMonitor);
    assert!(matches!(e.status, ExecStatus::InvalidTrajectory(_)));
}

fn contact(pos: [f64; 3], normal: [f64; 3], mu: f64, torsion: f64) -> GraspContact {
    GraspContact {
        pos: Vector3::from(pos),
        normal: Vector3::from(normal).normalize(),
        mu,
        torsion,
    }
}

#[test]
fn antipodal_box_grasp_needs_friction_and_one_contact_is_never_closure() {
    let p = QualityParams::default();
    let c = Vector3::zeros();
    let two = |mu, tor| {
        [
            contact([0.05, 0.0, 0.0], [-1.0, 0.0, 0.0], mu, tor),
            contact([-0.05, 0.0, 0.0], [1.0, 0.0, 0.0], mu, tor),
        ]
    };
    let with = epsilon(&two(0.8, 0.005), &c, 0.05, &p);
    let without = epsilon(&two(0.0, 0.0), &c, 0.05, &p);
    let point_only = epsilon(
        &two(0.8, 0.005),
        &c,
        0.05,
        &QualityParams {
            soft_finger: false,
            ..p
        },
    );
    let one = epsilon(&two(0.8, 0.005)[..1], &c, 0.05, &p);
    println!("antipodal box: ε = {with:.5} (μ 0.8), {without} (μ 0), {point_only} (no torsion); one contact {one}");
    assert!(with > 0.0);
    assert_eq!(without, 0.0);
    // two point contacts cannot resist a torque about the line joining them
    assert_eq!(point_only, 0.0);
    assert_eq!(one, 0.0);
}

#[test]
fn adding_contacts_never_lowers_quality() {
    let p = QualityParams::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let h = 0.05;
    for _ in 0..5 {
        let mut contacts = Vec::new();
        let mut last = 0.0;
        for _ in 0..8 {
            // a point on a random face of a 10 cm cube, pushing inwards
            let axis = rng.gen_range(0..3);
            let sign = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let mut pos = [
                rng.gen_range(-h..h),
                rng.gen_range(-h..h),
                rng.gen_range(-h..h),
            ];
            pos[axis] = sign * h;
            let mut n = [0.0; 3];
            n[axis] = -sign;
            contacts.push(contact(pos, n, 0.5, 0.005));
            let e = epsilon(&contacts, &Vector3::zeros(), h, &p);
            assert!(
                e >= last - 1e-9,
                "{} contacts: ε {e} < {last}",
                contacts.len()
            );
            last = e;
        }
        assert!(last > 0.0, "8 random cube contacts should hold the cube");
    }
}
