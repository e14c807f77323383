//! Issue 6 items 2–3: torque contact detection (thesis §7.3.4, Alg. 5) against
//! MuJoCo ground truth, and the contact belief update (§6.3.3, §6.4.4).

#[path = "common/contact_record.rs"]
mod contact_record;

use std::path::PathBuf;
use std::sync::Arc;

use contact_record::{
    random_trials, record_trial, score_trial, Recording, Score, TrajParams, TrialSpec,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use spamplan::belief::kernel::{resample, Kernel};
use spamplan::belief::observation::Touched;
use spamplan::belief::observation::{ObservationModel, ObservationParams};
use spamplan::belief::reset::PriorReset;
use spamplan::belief::update::{
    effective_sample_size, explains_contact, update, weigh, ContactObservation, UpdateParams,
};
use spamplan::belief::{Belief, Particle};
use spamplan::geometry::CloudTree;
use spamplan::grasp::execution::contact::{classify_detection, DetectorParams};
use spamplan::perception::{estimate, EstimateParams, Estimator, PoseError};
use spamplan::world::{GraspWorld, ObjectSpec};

const OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];
/// A detection is real / timely if a ground-truth contact began at most this long before it (s).
const LATENCY_WINDOW: f64 = 0.05;

fn world(name: &str) -> GraspWorld {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let obj = ObjectSpec::resolve(name, &root.join("mjcf/objects")).unwrap();
    GraspWorld::compose(
        &root.join("mjcf/grasp/robot.xml"),
        &obj,
        &Isometry3::identity(),
    )
    .unwrap()
}

fn record(w: &GraspWorld, t: &TrialSpec) -> (Recording, Recording) {
    let (a, b) = record_trial(w, t, &TrajParams::default()).unwrap();
    assert!(!a.contact_at_start && !b.contact_at_start, "{t:?}");
    (a, b)
}

#[test]
fn detector_fires_on_finger_contact_and_not_on_the_same_free_motion() {
    // Believed pose 3 cm too low and 2 cm off: the fingers hit the bottle on the approach.
    let w = world("coke_bottle");
    let spec = TrialSpec {
        object: "coke_bottle".into(),
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
        error: [0.02, 0.0, -0.03, 0.0],
    };
    let (with, free) = record(&w, &spec);
    let p = DetectorParams::default();
    let s = score_trial(&with, &p, LATENCY_WINDOW);
    let onset = s.first_onset.expect("the fingers touch the bottle");
    let first = with.truth[onset];
    eprintln!(
        "first contact at reading {onset} ({:?}), detection {:?}, latency {:?}",
        first, s.detection, s.latency
    );
    assert!(
        first.object && first.fingers.iter().any(|&f| f),
        "{first:?}"
    );
    assert!(s.timely && s.latency.unwrap() <= LATENCY_WINDOW, "{s:?}");
    assert!(s.finger_match, "{s:?}");
    // Same trajectory, object 3 m away: no contact, no detection.
    assert!(free.onsets().is_empty());
    assert!(free.detect(&p).is_none());
}

#[test]
fn detector_catches_the_guarded_close_on_the_true_pose() {
    let w = world("stapler");
    let spec = TrialSpec {
        object: "stapler".into(),
        x: 0.02,
        y: -0.03,
        yaw: 0.2,
        error: [0.0; 4],
    };
    let (with, free) = record(&w, &spec);
    let p = DetectorParams::default();
    let s = score_trial(&with, &p, LATENCY_WINDOW);
    eprintln!("exact belief: {s:?} (close starts at {})", with.close_start);
    assert!(
        s.first_onset.unwrap() >= with.close_start,
        "approach must be contact-free"
    );
    assert!(s.timely && s.true_detection, "{s:?}");
    assert!(free.detect(&p).is_none());
}

#[test]
fn precision_and_recall_on_a_held_out_seeded_set() {
    // Seed 7 (the threshold was calibrated on seed 1); 3 trials per object.
    let p = DetectorParams::default();
    let (mut with, mut free, mut quiet_free) = (Score::default(), Score::default(), 0);
    for name in OBJECTS {
        let w = world(name);
        for t in random_trials(&[name], 3, 7) {
            let Ok((a, b)) = record_trial(&w, &t, &TrajParams::default()) else {
                continue; // IK failure for this believed pose
            };
            if a.contact_at_start || b.contact_at_start {
                continue;
            }
            with.add(&a, &p, LATENCY_WINDOW);
            free.add(&b, &p, LATENCY_WINDOW);
            if b.onsets().is_empty() {
                quiet_free += 1;
                assert!(b.detect(&p).is_none(), "false alarm in free motion {t:?}");
            }
        }
    }
    eprintln!("with object: {}", with.summary());
    eprintln!(
        "free motion: {} ({quiet_free} contact-free)",
        free.summary()
    );
    assert!(with.recordings >= 8 && quiet_free >= 8);
    let mut all = with.clone();
    all.detections += free.detections;
    all.true_detections += free.true_detections;
    all.contacts += free.contacts;
    all.timely += free.timely;
    // Floors (documented in the report): measured 0.97 / 0.93 over 304 recordings.
    assert!(all.precision() >= 0.9, "{}", all.summary());
    assert!(all.recall() >= 0.85, "{}", all.summary());
    assert!(with.max_latency() <= LATENCY_WINDOW);
}

#[test]
fn table_contact_is_classified_as_environment() {
    use spamplan::grasp::execution::contact::Detection;
    let det = Detection {
        step: 10,
        time: 0.02,
        joints: vec![4, 7],
        fingers: [false, true, true, false, false],
        response: [0.0; 15],
    };
    // index tip 5 mm above the table, middle tip 8 cm up (on the object).
    let (obj, t) = classify_detection(&det, &[0.2, 0.005, 0.08, 0.2, 0.2], 0.0, 0.015);
    assert_eq!(t, Touched::Object);
    assert_eq!(obj, [false, false, true, false, false]);
    let (_, t) = classify_detection(&det, &[0.2, 0.005, 0.01, 0.2, 0.2], 0.0, 0.015);
    assert_eq!(t, Touched::Environment);
}

// ---- belief update on a synthetic box cloud (object frame: base at z = 0) ----

/// 10 cm cube centred at (0, 0, 0.05), 5 mm grid on the faces, outward normals.
fn cube_model() -> ObservationModel {
    let (h, n) = (0.05, 20);
    let (mut pts, mut nrm) = (Vec::new(), Vec::new());
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..=n {
                for j in 0..=n {
                    let a = -h + 2.0 * h * i as f64 / n as f64;
                    let b = -h + 2.0 * h * j as f64 / n as f64;
                    let mut p = Vector3::new(a, b, 0.0);
                    p = match axis {
                        0 => Vector3::new(sign * h, p.x, p.y),
                        1 => Vector3::new(p.x, sign * h, p.y),
                        _ => Vector3::new(p.x, p.y, sign * h),
                    };
                    let mut nn = Vector3::zeros();
                    nn[axis] = sign;
                    pts.push(Point3::from(p + Vector3::new(0.0, 0.0, h)));
                    nrm.push(nn);
                }
            }
        }
    }
    let tree = Arc::new(CloudTree::new(&pts, &nrm).unwrap());
    ObservationModel::new(tree, ObservationParams::default()).unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

/// The 10 cm cube under the update's sharp model (`CONTACT_OBSERVATION`: d_max = 3 cm).
fn sharp_cube_model() -> ObservationModel {
    ObservationModel::new(
        cube_model().cloud().clone(),
        spamplan::belief::observation::CONTACT_OBSERVATION,
    )
    .unwrap()
}

/// A fingertip at `p` with pad normal `n` (world).
fn tip(p: Vector3<f64>, n: Vector3<f64>) -> Isometry3<f64> {
    let r = UnitQuaternion::rotation_between(&Vector3::z(), &n).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    Isometry3::from_parts(Translation3::from(p), r)
}

/// A fingertip path that felt nothing, ending at its last pose.
fn quiet(path: Vec<Vec<Isometry3<f64>>>) -> ContactObservation {
    ContactObservation {
        fingers: Vec::new(),
        tips: path.last().unwrap().clone(),
        contact: vec![false],
        touched: Touched::Object,
        path,
    }
}

fn two(a: Isometry3<f64>, b: Isometry3<f64>) -> Belief {
    Belief::new(vec![
        Particle {
            pose: a,
            weight: 0.5,
        },
        Particle {
            pose: b,
            weight: 0.5,
        },
    ])
}

/// One tip touching the cube-at-origin's −x face from outside (pad normal +x).
fn side_touch() -> ContactObservation {
    ContactObservation {
        fingers: Vec::new(),
        tips: vec![tip(Vector3::new(-0.05, 0.0, 0.05), Vector3::x())],
        contact: vec![true],
        touched: Touched::Object,
        path: Vec::new(),
    }
}

#[test]
fn contact_consistent_with_a_raises_a_over_b() {
    let m = cube_model();
    // B 8 cm to −x: the tip is inside B, nearest face (+x) faces away from the pad.
    let mut b = two(at(0.0, 0.0, 0.0), at(-0.08, 0.0, 0.0));
    weigh(&mut b, &m, &side_touch(), &UpdateParams::default());
    let w = b.weights();
    eprintln!("weights after contact: {w:?}");
    assert!(w[0] > 100.0 * w[1], "{w:?}");
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
}

#[test]
fn no_contact_along_a_path_through_b_lowers_b() {
    let m = cube_model();
    let mut b = two(at(0.0, 0.0, 0.0), at(0.3, 0.0, 0.0));
    // A fingertip (pad down) descending through B's top face (z = 0.1) without contact.
    let path: Vec<Vec<Isometry3<f64>>> = (0..=60)
        .map(|k| {
            vec![tip(
                Vector3::new(0.3, 0.0, 0.16 - 0.001 * k as f64),
                -Vector3::z(),
            )]
        })
        .collect();
    let obs = quiet(path);
    let n = weigh(&mut b, &m, &obs, &UpdateParams::default());
    let w = b.weights();
    eprintln!("path readings {n}, weights {w:?}");
    assert!((6..=8).contains(&n), "1 cm subsampling of 6 cm: {n}");
    assert!(w[1] < 0.01 * w[0], "{w:?}");
}

#[test]
fn a_quiet_path_through_the_inside_of_b_lowers_b_only_with_the_free_space_test() {
    let m = sharp_cube_model();
    // a fingertip (pad sideways) moving down through B's middle, 2–5 cm deep
    // inside it: no surface within d_max faces the pad, so §6.4.1's model
    // alone cannot tell A from B
    let path: Vec<Vec<Isometry3<f64>>> = (0..=60)
        .map(|k| {
            vec![tip(
                Vector3::new(0.3, 0.0, 0.08 - 0.001 * k as f64),
                Vector3::x(),
            )]
        })
        .collect();
    let obs = quiet(path);
    let mut off = two(at(0.0, 0.0, 0.0), at(0.3, 0.0, 0.0));
    weigh(&mut off, &m, &obs, &UpdateParams::default());
    let w = off.weights();
    assert!(w[1] > 0.5 * w[0], "distance model alone: {w:?}");
    let free = UpdateParams {
        free_space_depth: spamplan::belief::update::FREE_SPACE_DEPTH,
        ..Default::default()
    };
    let mut on = two(at(0.0, 0.0, 0.0), at(0.3, 0.0, 0.0));
    weigh(&mut on, &m, &obs, &free);
    let w = on.weights();
    assert!(w[1] < 1e-6 * w[0], "free space: {w:?}");
    // the same path outside both leaves them equal with the test on
    let mut far = two(at(0.0, 0.0, 0.0), at(0.6, 0.0, 0.0));
    weigh(&mut far, &m, &obs, &free);
    let w = far.weights();
    assert!((w[0] - w[1]).abs() < 1e-9, "{w:?}");
}

#[test]
fn environment_contact_skips_the_update() {
    let m = cube_model();
    let mut b = two(at(0.0, 0.0, 0.0), at(-0.08, 0.0, 0.0));
    let before = b.clone();
    let mut obs = side_touch();
    obs.touched = Touched::Environment;
    let r = update(
        &mut b,
        &m,
        &obs,
        &UpdateParams::default(),
        &mut ChaCha8Rng::seed_from_u64(1),
    );
    assert!(r.skipped && !r.recovered);
    assert_eq!(b, before);
}

fn cloud_of(
    n: usize,
    centre: Isometry3<f64>,
    sigma: f64,
    w: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<Particle> {
    let p = UpdateParams {
        jitter_pos: sigma,
        jitter_rot: 0.02,
        ..Default::default()
    };
    (0..n)
        .map(|_| Particle {
            pose: spamplan::belief::update::jitter(&centre, &p, rng),
            weight: w,
        })
        .collect()
}

#[test]
fn resampling_keeps_count_favours_heavy_and_jitter_keeps_particles_distinct() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut ps = cloud_of(99, at(0.5, 0.0, 0.0), 0.05, 0.5 / 99.0, &mut rng);
    ps.push(Particle {
        pose: at(0.0, 0.0, 0.0),
        weight: 0.5,
    });
    let mut b = Belief::new(ps);
    assert!((effective_sample_size(&b) - 3.96).abs() < 0.05);
    resample(&mut b, &Kernel::isotropic(0.002, 0.01), &mut rng);
    assert_eq!(b.len(), 100);
    assert!((effective_sample_size(&b) - 100.0).abs() < 1e-9);
    let near = b
        .particles
        .iter()
        .filter(|p| p.pose.translation.vector.norm() < 0.01)
        .count();
    assert!(
        (49..=51).contains(&near),
        "copies of the heavy particle: {near}"
    );
    let min_gap = (0..100)
        .flat_map(|i| (i + 1..100).map(move |j| (i, j)))
        .map(|(i, j)| {
            let (a, c) = (b.particles[i].pose, b.particles[j].pose);
            (a.translation.vector - c.translation.vector).norm() + a.rotation.angle_to(&c.rotation)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        min_gap > 1e-5,
        "identical particles after resampling ({min_gap})"
    );
}

#[test]
fn degenerate_belief_recovers_around_the_contact() {
    let m = cube_model();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let obs = side_touch();
    let p = UpdateParams::default();
    // A contact 25 cm from every particle is not this object: skipped.
    let mut far = Belief::new(cloud_of(100, at(0.0, 0.25, 0.0), 0.01, 1.0, &mut rng));
    let before = far.clone();
    let r = update(&mut far, &m, &obs, &p, &mut rng);
    assert!(r.skipped && r.implausible && !r.recovered, "{r:?}");
    assert_eq!(far, before);
    // Truth at the origin; every particle 9.5 cm away (Fig. 7.14).
    let mut b = Belief::new(cloud_of(100, at(0.0, 0.095, 0.0), 0.01, 1.0, &mut rng));
    assert!(!explains_contact(&b, &m, &obs, &p));
    let r = update(&mut b, &m, &obs, &p, &mut rng);
    eprintln!("recovery: {r:?}");
    assert!(r.recovered && !r.skipped && b.len() == 100);
    // Most particles now have their surface at the fingertip.
    let t = obs.tips[0].translation.vector;
    let touching = b
        .particles
        .iter()
        .filter(|q| {
            let local = q.pose.inverse_transform_point(&t.into());
            m.cloud().nearest(&local).1 < 0.01
        })
        .count();
    assert!(touching >= 80, "{touching} of 100 within 1 cm");
    assert!(explains_contact(&b, &m, &obs, &p));
}

#[test]
fn contact_predicted_only_by_the_truth_fixes_a_two_mode_estimate() {
    let m = cube_model();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let truth = at(0.0, 0.0, 0.0);
    // Mode B (wrong, 8 cm to −x) is heavier: the estimate starts there.
    let mut ps = cloud_of(60, at(-0.08, 0.0, 0.0), 0.004, 1.0, &mut rng);
    ps.extend(cloud_of(40, truth, 0.004, 1.0, &mut rng));
    let mut b = Belief::new(ps);
    let ep = EstimateParams::default();
    let e0 = PoseError::between(
        &estimate(&b, Estimator::MeanShiftClustering, &ep)
            .unwrap()
            .pose,
        &truth,
    );
    let r = update(
        &mut b,
        &m,
        &side_touch(),
        &UpdateParams::default(),
        &mut rng,
    );
    let e1 = PoseError::between(
        &estimate(&b, Estimator::MeanShiftClustering, &ep)
            .unwrap()
            .pose,
        &truth,
    );
    eprintln!(
        "two modes: error {:.1} mm → {:.1} mm, ESS {:.1}, {r:?}",
        e0.trans * 1e3,
        e1.trans * 1e3,
        r.ess
    );
    assert!(!r.recovered);
    assert!(e0.trans > 0.06, "estimate must start on the wrong mode");
    assert!(e1.trans < 0.01 && e1.trans < e0.trans / 5.0);
    assert!(r.ess < 60.0);
}

#[test]
fn table_contact_is_ground_truth_environment_and_classified_so_from_tip_heights() {
    // Stapler grasp (fingertips ~3 cm above the table) believed 6 cm too low,
    // object removed: the fingers hit the table on the approach.
    let w = world("stapler");
    let spec = TrialSpec {
        object: "stapler".into(),
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
        error: [0.0, 0.0, -0.06, 0.0],
    };
    // (with the object the pre-grasp would already be inside it: use the free run only)
    let (_, free) = record_trial(&w, &spec, &TrajParams::default()).unwrap();
    assert!(!free.contact_at_start);
    let p = DetectorParams::default();
    let s = score_trial(&free, &p, LATENCY_WINDOW);
    let onset = s.first_onset.expect("the hand reaches the table");
    eprintln!("table: {:?} {s:?}", free.truth[onset]);
    assert_eq!(free.truth[onset].touched(), Some(Touched::Environment));
    assert!(s.timely, "{s:?}");
    // Real-loop classification: replay to the detection and read the tip heights.
    let det = free.detect(&p).unwrap();
    let tip_z = free.tip_z[det.step];
    let (_, t) = classify_detection(&det, &tip_z, 0.0, 0.015);
    assert_eq!(t, Touched::Environment, "tips {tip_z:?}");
}

#[test]
fn resample_move_pulls_particles_onto_the_contact_and_keeps_them_on_the_table() {
    use spamplan::belief::history::ObservationHistory;
    use spamplan::belief::moves::rejuvenate;
    use spamplan::belief::prior::PosePrior;
    let m = cube_model();
    let centre = Point3::new(0.0, 0.0, 0.05);
    // Camera fit at the truth (origin); prior σ 4 cm / 0.2 rad.
    let fitted = Belief::new(vec![Particle {
        pose: Isometry3::identity(),
        weight: 1.0,
    }]);
    let prior = PosePrior::new(&fitted, &centre, 0.04, 0.2).unwrap();
    let params = UpdateParams {
        moves: 15,
        ..UpdateParams::default()
    };
    let mut history = ObservationHistory::new(&m, &centre);
    history.push(&side_touch(), &params);
    // Particles on a 2 cm grid, ±6 cm about the truth: most miss the tip.
    let mut b = Belief::new(
        (-3..=3)
            .flat_map(|i| (-3..=3).map(move |j| (i, j)))
            .map(|(i, j)| Particle {
                pose: at(0.02 * i as f64, 0.02 * j as f64, 0.0),
                weight: 1.0,
            })
            .collect(),
    );
    let target = |b: &Belief| {
        b.particles
            .iter()
            .map(|p| prior.log_density(&p.pose) + history.log_likelihood(&m, &p.pose, &params))
            .sum::<f64>()
            / b.len() as f64
    };
    let mean_abs_x = |b: &Belief| {
        b.particles
            .iter()
            .map(|p| p.pose.translation.x.abs())
            .sum::<f64>()
            / b.len() as f64
    };
    let (t0, x0) = (target(&b), mean_abs_x(&b));
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let r = rejuvenate(&mut b, &prior, &history, &m, &params, &mut rng);
    let (t1, x1) = (target(&b), mean_abs_x(&b));
    eprintln!(
        "target {t0:.2} → {t1:.2}, mean |x| {x0:.4} → {x1:.4} m, acceptance {:.2}",
        r.acceptance()
    );
    assert_eq!(r.proposed, 2 * 15 * 49);
    assert!(r.accepted > 0);
    assert!(t1 > t0 + 1.0, "the moves raise the posterior: {t0} → {t1}");
    assert!(x1 < 0.5 * x0, "x pinned by the touched face: {x0} → {x1}");
    for p in &b.particles {
        assert!(p.pose.translation.z.abs() < 1e-12, "height kept");
        let up = p.pose.rotation * Vector3::z();
        assert!((up.z - 1.0).abs() < 1e-12, "upright kept");
    }
}

#[test]
fn the_bounded_history_likelihood_gives_up_only_below_its_bound_and_else_equals_the_full_one() {
    use spamplan::belief::history::ObservationHistory;
    let m = cube_model();
    let centre = Point3::new(0.0, 0.0, 0.05);
    let params = UpdateParams::default();
    let mut history = ObservationHistory::new(&m, &centre);
    history.push(&side_touch(), &params);
    history.push(&side_touch(), &params);
    let mut gave_up = 0;
    for i in -4..=4 {
        let pose = at(0.01 * i as f64, 0.0, 0.0);
        let full = history.log_likelihood(&m, &pose, &params);
        assert!(full.is_finite() && full < 0.0, "{full}");
        // never giving up: the same number, bit for bit
        let all = history.log_likelihood_unless(&m, &pose, &params, |_| false);
        assert_eq!(all.map(f64::to_bits), Some(full.to_bits()));
        // giving up below a floor: only when the full total is below it too
        for floor in [full - 1.0, full - 1e-9, full + 1e-9, full + 1.0] {
            match history.log_likelihood_unless(&m, &pose, &params, |b| b < floor) {
                None => {
                    assert!(full < floor, "gave up at {floor} on {full}");
                    gave_up += 1;
                }
                Some(l) => assert_eq!(l.to_bits(), full.to_bits()),
            }
        }
    }
    assert!(
        gave_up >= 9,
        "the floors above the total give up: {gave_up}"
    );
}

#[test]
fn a_fingers_signed_gap_is_negative_inside_the_object() {
    let m = cube_model();
    let pose = at(0.0, 0.0, 0.0);
    // spheres of radius 5 mm along x at z = 5 cm: 2 cm outside the +x face,
    // touching it, 2 cm inside it
    let finger = |x: f64| vec![(Point3::new(x, 0.0, 0.05), 0.005)];
    let out = m.finger_signed_gap(&finger(0.07), &pose);
    let touch = m.finger_signed_gap(&finger(0.055), &pose);
    let inside = m.finger_signed_gap(&finger(0.03), &pose);
    assert!((out - 0.015).abs() < 1e-9, "{out}");
    assert!(touch.abs() < 1e-9, "{touch}");
    assert!((inside + 0.025).abs() < 1e-9, "{inside}");
    // a finger is as close as its closest sphere
    let both = m.finger_signed_gap(&[finger(0.07)[0], finger(0.03)[0]], &pose);
    assert_eq!(both, inside);
    assert_eq!(m.finger_signed_gap(&[], &pose), f64::INFINITY);
}

/// `n` cubes evenly from x = `from` to `to` (m), equal weights.
fn cubes_along_x(from: f64, to: f64, n: usize) -> Belief {
    Belief::new(
        (0..n)
            .map(|i| Particle {
                pose: at(from + (to - from) * i as f64 / (n - 1) as f64, 0.0, 0.0),
                weight: 1.0,
            })
            .collect(),
    )
}

/// A pad (normal down) descending at x = 4 cm onto z = 10 cm, the cube's
/// top for every cube centred in x ∈ [−1, 9] cm, without contact.
fn quiet_descent_at_4cm() -> ContactObservation {
    quiet(
        (0..=60)
            .map(|k| {
                vec![tip(
                    Vector3::new(0.04, 0.0, 0.16 - 0.001 * k as f64),
                    -Vector3::z(),
                )]
            })
            .collect(),
    )
}

#[test]
fn a_filter_left_where_a_quiet_path_ruled_it_out_is_reset_to_the_prior_s_posterior() {
    let m = sharp_cube_model();
    let params = UpdateParams {
        prior_reset: true,
        ..Default::default()
    };
    // the prior: cubes over x ∈ [−6, +6] cm; the filter: all within 5 mm of +4 cm
    let prior = cubes_along_x(-0.06, 0.06, 121);
    let obs = quiet_descent_at_4cm();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut b = cubes_along_x(0.035, 0.045, 121);
    let mut reset = PriorReset::new(&prior);
    let r = update(&mut b, &m, &obs, &params, &mut rng);
    reset.observe(&m, &obs, r.ln_evidence, &params);
    eprintln!(
        "ln Ẑ prior {:.2}, filter {:.2}",
        reset.ln_prior_evidence(),
        reset.ln_filter_evidence()
    );
    assert!(reset.ln_prior_evidence() > reset.ln_filter_evidence() + 1.0);
    assert!(reset.check(&mut b, &at(0.04, 0.0, 0.0), 0.10, &params, &mut rng));
    assert_eq!(reset.resets(), 1);
    let xs: Vec<f64> = b.poses().iter().map(|p| p.translation.x).collect();
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let left = xs.iter().filter(|&&x| x < 0.0).count() as f64 / xs.len() as f64;
    eprintln!("after the reset: mean x {mean:.4}, share at x < 0 {left:.2}");
    // mostly the prior's samples the descent did not rule out (x < −1 cm),
    // where the filter had none
    assert!(mean < -0.01, "mean x {mean}");
    assert!(left > 0.6, "share at x < 0: {left}");
    // the filter's evidence restarts from the prior's
    assert_eq!(reset.ln_filter_evidence(), reset.ln_prior_evidence());

    // a filter that sits where the readings allow is left alone
    let mut healthy = cubes_along_x(-0.05, -0.03, 121);
    let before = healthy.clone();
    let mut reset = PriorReset::new(&prior);
    let r = update(&mut healthy, &m, &obs, &params, &mut rng);
    reset.observe(&m, &obs, r.ln_evidence, &params);
    assert!(reset.ln_filter_evidence() > reset.ln_prior_evidence());
    let after_update = healthy.clone();
    assert!(!reset.check(&mut healthy, &at(-0.04, 0.0, 0.0), 0.10, &params, &mut rng));
    assert_eq!(healthy, after_update);
    assert_ne!(healthy, before, "the update itself resampled");
}
