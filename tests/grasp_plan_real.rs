//! The reach-to-grasp planner on the real 21-DoF robot (issue 5): IK of every
//! grasp, a true-pose plan checked densely against the real object geoms, an
//! unreachable goal, and the `plan` CLI.

mod common;
use common::{one_error_line, spamplan};

use std::path::Path;

use nalgebra::{Isometry3, Point3};
use spamplan::belief::hypotheses::Hypotheses;
use spamplan::grasp::execution::verify::verify_trajectory;
use spamplan::grasp::planning::cost::CostKind;
use spamplan::grasp::planning::planner::{goal_config, start_config, PlannerParams};
use spamplan::grasp::planning::robot::{GraspRobot, NUM_PLANNING};
use spamplan::grasp::planning::space::{PrmStatus, ValidityChecker};
use spamplan::grasp::planning::{ik::IkOptions, planner::plan_reach_to_grasp};
use spamplan::grasp::scenario::Scenario;
use spamplan::mujoco::ObjKind;

fn mjcf() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"))
}

#[test]
fn grasp_ik_reachable_at_true_pose_for_every_object() {
    for name in ["jug", "coke_bottle", "stapler", "spray_bottle"] {
        let s = Scenario::truth_only(name, mjcf(), 3).unwrap();
        let g = goal_config(&s.world, &s.object, &s.truth, &IkOptions::default())
            .unwrap_or_else(|| panic!("{name}: grasp unreachable at {}", s.truth));
        assert_eq!(g.len(), NUM_PLANNING);
        // FK of the solution puts the wrist where the grasp file says
        let robot = GraspRobot::new(&s.world).unwrap();
        let mut d = s.world.new_data().unwrap();
        robot.write_qpos(&mut d, &g).unwrap();
        d.kinematics().unwrap();
        let w = s.world.hand_base_pose(&d).unwrap();
        let want = s.truth * s.object.grasp.wrist_pose();
        assert!(
            (w.translation.vector - want.translation.vector).norm() < 1e-3,
            "{name}: wrist {w} vs {want}"
        );
        // distal joints follow the middle joints in planning states
        let dist = s.world.distal_q(&d).unwrap();
        for f in 0..5 {
            assert_eq!(dist[f], g[6 + 3 * f + 2]);
        }
    }
}

#[test]
fn true_pose_plan_is_exact_and_collision_free_in_mujoco() {
    let s = Scenario::truth_only("jug", mjcf(), 1).unwrap();
    let r = s.plan(CostKind::Plain, &PlannerParams::default(), 1);
    println!("jug true-pose plan: {:?} {:?}", r.status, r.stats);
    assert_eq!(r.status, PrmStatus::Exact);
    assert_eq!(r.trajectory.first(), Some(&start_config(&s.object)));
    let c = verify_trajectory(&s.world, &s.truth, &r, 0.001).unwrap();
    println!("{c:?}");
    assert!(c.ok(), "dense check against the real jug: {c:?}");
    assert!(c.checked > 100);

    // rim grasp: at x_touch the thumb tip is inside the cloud's bounding box
    // (level 1 overlaps) yet the configuration is valid — level 2 decides
    let touch = &r.trajectory[r.trajectory.len() - 2];
    let robot = GraspRobot::new(&s.world).unwrap();
    let p = PlannerParams::default();
    let terminal = spamplan::grasp::planning::collision::CollisionParams {
        safety_radius: p.terminal_safety_radius,
        ..p.collision
    };
    let mut v = robot
        .validity(s.cloud.clone(), &s.truth, &terminal)
        .unwrap();
    assert!(v.valid(touch));
    v.robot.set_config(touch).unwrap();
    let all = v.robot.geom_poses();
    let (cc, pose) = v.cloud.as_ref().unwrap();
    let thumb = s.world.model.id(ObjKind::Geom, "thumb_dist_geom").unwrap();
    let slot = v.robot.geoms().iter().position(|&g| g == thumb).unwrap();
    let link = cc.links().iter().position(|l| l.geom == thumb).unwrap();
    let at = pose.inverse() * Point3::from(all[slot].translation.vector);
    let (lo, hi) = cc.cloud().aabb();
    assert!(
        (0..3).all(|k| at[k] > lo[k] && at[k] < hi[k]),
        "thumb tip {at} should be inside the jug cloud's box {lo} .. {hi}"
    );
    let poses: Vec<_> = cc
        .links()
        .iter()
        .map(|l| all[v.robot.geoms().iter().position(|&g| g == l.geom).unwrap()])
        .collect();
    assert_eq!(cc.link_contacts(&poses, pose)[link].points, 0);
}

#[test]
fn start_is_valid_and_far_object_is_invalid_goal() {
    let s = Scenario::truth_only("coke_bottle", mjcf(), 2).unwrap();
    let robot = GraspRobot::new(&s.world).unwrap();
    let mut v = robot
        .validity(s.cloud.clone(), &s.truth, &Default::default())
        .unwrap();
    assert!(v.valid(&start_config(&s.object)), "home start must be free");
    let far = Isometry3::translation(3.0, 0.0, 0.0);
    let r = plan_reach_to_grasp(
        &s.world,
        &s.object,
        &s.cloud,
        &Hypotheses::from_poses(vec![far]),
        CostKind::InformationGain,
        &PlannerParams::default(),
        1,
    );
    assert_eq!(r.status, PrmStatus::InvalidGoal);
    assert!(r.trajectory.is_empty());
    let none = Hypotheses {
        poses: vec![],
        variance: Default::default(),
    };
    let r = plan_reach_to_grasp(
        &s.world,
        &s.object,
        &s.cloud,
        &none,
        CostKind::Plain,
        &PlannerParams::default(),
        1,
    );
    assert_eq!(r.status, PrmStatus::InvalidGoal, "no hypotheses");
}

#[test]
fn cli_plan_writes_png_and_rejects_bad_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let m = mjcf().to_str().unwrap();
    let out = spamplan(dir.path())
        .args([
            "plan",
            "--object",
            "coke_bottle",
            "--views",
            "3",
            "--seed",
            "2",
            "--ig",
        ])
        .args(["--mjcf", m, "--out", "res"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("status"), "{text}");
    assert!(text.contains("Σ(1−J)"), "{text}");
    let png = dir.path().join("res/plan_coke_bottle_2.png");
    assert!(png.is_file() && std::fs::metadata(&png).unwrap().len() > 10_000);

    let out = spamplan(dir.path())
        .args(["plan", "--object", "teapot", "--mjcf", m])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("teapot") && err.contains("jug"), "{err}");
    let out = spamplan(dir.path())
        .args(["plan", "--views", "8", "--mjcf", m])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("--views") && err.contains("'8'"), "{err}");
    // --views 0 plans at the true pose, as `grasp --views 0` does
    let out = spamplan(dir.path())
        .args([
            "plan", "--object", "stapler", "--views", "0", "--mjcf", m, "--out", "res",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("estimate error 0.0 mm / 0.0°"), "{text}");
}

/// Where the hypotheses disagree (the jug seen from 1 view; the first of
/// seeds 5–12 whose IG and plain plans differ), the IG cost (eq. 6.6) plans
/// the same query as the plain one (eq. 6.5) to a different, valid
/// trajectory at a path length within 1.5× the plain one. Whether the IG
/// plan gathers more expected information Σ(1−J) is an empirical question,
/// judged over 20 seeds in results/grasp_plan_accept.txt, not by one seed
/// here: with the one contact model's 3 cm range it did in 3 of 20 (README,
/// "One contact model"), and with the Kinect sensor model's perception the
/// first differing seed gathers less (printed below).
#[test]
fn ig_plans_the_same_query_differently_at_a_bounded_length_where_hypotheses_disagree() {
    const MAX_LENGTH_RATIO: f64 = 1.5;
    let params = PlannerParams::default();
    // the first one-view jug scenario (seeds 5, 6, …) whose plans differ
    let found = (5u64..=12).find_map(|seed| {
        let s = Scenario::new("jug", mjcf(), 1, seed).unwrap();
        if s.hypotheses.k() < 2 {
            return None;
        }
        let plain = s.plan(CostKind::Plain, &params, seed);
        let ig = s.plan(CostKind::InformationGain, &params, seed);
        (plain.status == PrmStatus::Exact
            && ig.status == PrmStatus::Exact
            && plain.trajectory != ig.trajectory)
            .then_some((seed, plain, ig))
    });
    let (seed, plain, ig) = found.expect("IG and plain plans coincide on every seed 5–12");
    println!("seed {seed}\nplain {:?}\nig    {:?}", plain.stats, ig.stats);
    // the same query: same goal, same start
    assert_eq!(plain.goal, ig.goal);
    assert_eq!(plain.trajectory.first(), ig.trajectory.first());
    println!(
        "Σ(1−J): whole path IG {:.2} vs plain {:.2}; planned part IG {:.2} vs plain {:.2}",
        ig.stats.information,
        plain.stats.information,
        ig.stats.information_planned,
        plain.stats.information_planned
    );
    assert!(ig.stats.information > 0.0 && plain.stats.information > 0.0);
    assert!(
        ig.stats.path_length <= MAX_LENGTH_RATIO * plain.stats.path_length,
        "IG path {} rad vs plain {} rad",
        ig.stats.path_length,
        plain.stats.path_length
    );
}

/// The information-gain cost's finger-link model reads the hand as the
/// belief update does: the planning kinematics' finger spheres are
/// [`spamplan::world::grasp_world::GraspWorld::finger_spheres`] at the same
/// configuration, and at the grasp on the true stapler, whose holding
/// fingers touch it, J tells the truth from a pose 10 cm away, while at
/// home, far from both, J = 1.
#[test]
fn finger_link_ig_cost_reads_the_update_s_finger_spheres() {
    use spamplan::belief::observation::{
        ContactModel, ObservationModel, FITTED_FINGER_OBSERVATION,
    };
    use spamplan::grasp::planning::cost::{Cost, CostParams};
    use spamplan::grasp::planning::space::RobotFeatures;

    let s = Scenario::truth_only("stapler", mjcf(), 2).unwrap();
    let robot = GraspRobot::new(&s.world).unwrap();
    let g = goal_config(&s.world, &s.object, &s.truth, &IkOptions::default()).unwrap();
    let mut kin = robot.kinematics(true).unwrap();
    let f = kin.features(&g).unwrap();
    let mut d = s.world.new_data().unwrap();
    robot.write_qpos(&mut d, &g).unwrap();
    d.kinematics().unwrap();
    let want = s.world.finger_spheres(&d).unwrap();
    assert_eq!(f.fingers.len(), 5);
    for (got, want) in f.fingers.iter().zip(&want) {
        assert_eq!(got.len(), want.len());
        for ((a, ra), (b, rb)) in got.iter().zip(want) {
            assert!((a - b).norm() < 1e-12 && ra == rb, "{a} {ra} vs {b} {rb}");
        }
    }
    assert!(robot
        .kinematics(false)
        .unwrap()
        .features(&g)
        .unwrap()
        .fingers
        .is_empty());

    let obs = ObservationModel::new(s.cloud.clone(), FITTED_FINGER_OBSERVATION).unwrap();
    let away = Isometry3::translation(0.1, 0.0, 0.0) * s.truth;
    let cost = Cost::new(
        CostParams {
            kind: CostKind::InformationGain,
            contact_model: ContactModel::FingerLinks,
            ..CostParams::default()
        },
        vec![],
        Some((Hypotheses::from_poses(vec![s.truth, away]), obs)),
    );
    let j_grasp = cost.information(&f);
    let home = kin.features(&start_config(&s.object)).unwrap();
    let j_home = cost.information(&home);
    println!("J at the grasp {j_grasp:.3}, at home {j_home}");
    assert!(j_grasp < 0.5, "J at the grasp {j_grasp}");
    assert_eq!(j_home, 1.0);
}

/// The back-off tests' fixture: the jug at its true pose, a plain plan to
/// its grasp and the plan's closing waypoint, the robot and its joint
/// ranges, and an estimate 30 cm away (the hand is free of it anywhere
/// near the jug).
struct JugPlan {
    s: Scenario,
    traj: Vec<Vec<f64>>,
    closing: usize,
    robot: GraspRobot,
    ranges: Vec<(f64, f64)>,
    far: Isometry3<f64>,
}

fn jug_plan() -> JugPlan {
    let s = Scenario::truth_only("jug", mjcf(), 1).unwrap();
    let r = s.plan(CostKind::Plain, &PlannerParams::default(), 1);
    assert_eq!(r.status, PrmStatus::Exact);
    let closing = r.closing_index.expect("a grasp plan closes");
    let robot = GraspRobot::new(&s.world).unwrap();
    let ranges = robot.ranges().unwrap();
    let far = Isometry3::translation(0.3, 0.0, 0.0) * s.truth;
    JugPlan {
        s,
        traj: r.trajectory,
        closing,
        robot,
        ranges,
        far,
    }
}

/// After a closing on nothing, the back-off (§7.3.3) goes back through the
/// waypoint where the hand began to close before it looks for free space,
/// so the next plan starts with the hand open (the contact detector is
/// calibrated on approaches with open fingers; a hand reopening on the next
/// approach made it report contacts that were not there). Without the
/// closing, the back-off stops at the first free configuration: here the
/// stop itself is free of the far estimate, so the hand would stay closed.
#[test]
fn a_back_off_after_a_closing_reopens_the_hand_first() {
    use spamplan::grasp::execution::backoff::backoff_path;
    let p = jug_plan();
    let (s, traj, c) = (&p.s, &p.traj, p.closing);
    let (robot, ranges, far) = (&p.robot, &p.ranges, &p.far);
    assert!(c + 1 < traj.len() && traj[c] != traj[traj.len() - 1]);
    let back = |closing| backoff_path(&s.cloud, robot, traj, ranges, far, false, closing);

    let stays = back(None);
    assert_eq!(
        stays.first(),
        traj.last(),
        "the back-off starts at the stop"
    );
    assert!(!stays.contains(&traj[c]));
    let fingers = |q: &[f64]| q[NUM_PLANNING - 15..].to_vec();
    let closed = fingers(&traj[traj.len() - 1]);
    let gap = |q: &[f64]| {
        fingers(q)
            .iter()
            .zip(&closed)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let open_gap = gap(&traj[c]);
    assert!(
        open_gap > 0.1,
        "the closing moves a finger joint {open_gap} rad"
    );
    assert!(
        gap(stays.last().unwrap()) < 0.5 * open_gap,
        "without the closing waypoint the hand stays nearly closed"
    );

    let reopened = back(Some(c));
    assert_eq!(reopened.first(), traj.last());
    assert!(
        reopened.contains(&traj[c]),
        "the path passes the pre-closing waypoint"
    );
    assert!(
        gap(reopened.last().unwrap()) >= 0.9 * open_gap,
        "the next plan starts with the hand open"
    );
}

/// After an approach contact, the back-off returns at least to where the
/// robot was just before it (`CLEAR_BEFORE_DETECTION`), a configuration it
/// passed without touching, even when the updated estimate is so far off
/// that the stop itself looks free.
#[test]
fn a_back_off_after_an_approach_contact_passes_where_the_robot_was_clear() {
    use spamplan::grasp::execution::backoff::{backoff_path, executed_prefix};
    let p = jug_plan();
    let (s, traj, c) = (&p.s, &p.traj, p.closing);
    let (robot, ranges, far) = (&p.robot, &p.ranges, &p.far);
    assert!(c >= 1, "the approach has a segment before the closing");
    // stopped 80 % along the last approach segment; clear at 30 % of it
    let (stop, clear) = ((c - 1) as f64 + 0.8, (c - 1) as f64 + 0.3);
    let q_at = |p: f64| -> Vec<f64> {
        let (i, f) = (p.floor() as usize, p.fract());
        traj[i]
            .iter()
            .zip(&traj[i + 1])
            .map(|(a, b)| a + f * (b - a))
            .collect()
    };
    let (plain, none) = executed_prefix(traj, stop, &[], None);
    assert_eq!(none, None);
    assert_eq!(plain.last(), Some(&q_at(stop)));
    let (marked, at) = executed_prefix(traj, stop, &[], Some(clear));
    let at = at.expect("the mark is on the path");
    assert_eq!(marked[at], q_at(clear));
    assert_eq!(marked.len(), plain.len() + 1);
    assert_eq!(marked[at + 1], q_at(stop), "the mark comes before the stop");

    // where along the stop's segment a configuration lies (0 at waypoint
    // c − 1, 1 at c)
    let along = |q: &[f64]| -> f64 {
        let (a, b) = (&traj[c - 1], &traj[c]);
        let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
        let dot: f64 = q.iter().zip(a).zip(&d).map(|((q, a), d)| (q - a) * d).sum();
        dot / d.iter().map(|d| d * d).sum::<f64>()
    };
    let near = backoff_path(&s.cloud, robot, &plain, ranges, far, false, None);
    let end = along(near.last().expect("a back-off path"));
    assert!(
        end > 0.3 + 1e-6,
        "with the stop free of the estimate, the old back-off stays by the stop (it ends at {end:.3} of the segment)"
    );
    let back = backoff_path(&s.cloud, robot, &marked, ranges, far, false, Some(at));
    assert_eq!(back.first(), Some(&q_at(stop)));
    assert!(
        back.contains(&q_at(clear)),
        "the back-off passes where the robot was clear"
    );
}
