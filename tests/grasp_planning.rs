//! Grasp planning (§6.3–6.4, §7.3.5) on the test arm `tests/data/prm/arm.xml`:
//! point-cloud collision against brute force, the observation model, J, the
//! hypotheses and the hierarchical PRM. Seeded; no timed assertions.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::belief::hypotheses::Hypotheses;
use spamplan::belief::observation::{information_factor, ObservationModel, ObservationParams};
use spamplan::geometry::sampling::box_surface;
use spamplan::geometry::CloudTree;
use spamplan::grasp::planning::collision::{
    link_shapes_from_model, CloudCollision, CollisionParams, MujocoKinematics, MujocoRobot,
    MujocoValidity,
};
use spamplan::grasp::planning::cost::{Cost, CostKind, CostParams};
use spamplan::grasp::planning::prm::{densify, plan, PrmParams};
use spamplan::grasp::planning::space::Features;
use spamplan::grasp::planning::space::{PrmStatus, RobotFeatures, ValidityChecker};
use spamplan::mujoco::{Model, ObjKind};

const ARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/prm/arm.xml");
const JOINTS: [&str; 6] = ["j0", "j1", "j2", "j3", "jf1", "jf2"];

fn model() -> Arc<Model> {
    Arc::new(Model::from_file(ARM).expect("test arm loads"))
}

fn robot(m: &Arc<Model>) -> MujocoRobot {
    let joints: Vec<usize> = JOINTS
        .iter()
        .map(|n| m.id(ObjKind::Joint, n).unwrap())
        .collect();
    let base = m.id(ObjKind::Body, "base").unwrap();
    MujocoRobot::new(m.clone(), &joints, base).unwrap()
}

fn kinematics(m: &Arc<Model>) -> MujocoKinematics {
    MujocoKinematics {
        robot: robot(m),
        wrist_site: m.id(ObjKind::Site, "wrist").unwrap(),
        tip_sites: vec![
            m.id(ObjKind::Site, "tip_l").unwrap(),
            m.id(ObjKind::Site, "tip_r").unwrap(),
        ],
        finger_links: None,
    }
}

fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(
        rng.gen_range(-3.1..3.1),
        rng.gen_range(-1.5..1.5),
        rng.gen_range(-3.1..3.1),
    )
}

fn random_config(rng: &mut ChaCha8Rng, ranges: &[(f64, f64)]) -> Vec<f64> {
    ranges
        .iter()
        .map(|&(lo, hi)| rng.gen_range(lo..hi))
        .collect()
}

fn cloud_checker(
    m: &Arc<Model>,
    cloud: Arc<CloudTree>,
    params: &CollisionParams,
) -> CloudCollision {
    let r = robot(m);
    let links = link_shapes_from_model(m, r.geoms(), params).unwrap();
    CloudCollision::new(cloud, links, params)
}

#[test]
fn cloud_collision_matches_brute_force() {
    let m = model();
    let mut r = robot(&m);
    let params = CollisionParams::default();
    let (pts, nrm) = box_surface(Vector3::new(0.05, 0.04, 0.08), 0.01);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // a cloud with some interior points too, so deep penetrations occur
    let mut pts = pts;
    for _ in 0..200 {
        pts.push(Point3::new(
            rng.gen_range(-0.05..0.05),
            rng.gen_range(-0.04..0.04),
            rng.gen_range(-0.08..0.08),
        ));
    }
    let _ = nrm;
    let cloud = Arc::new(CloudTree::new(&pts, &[]).unwrap());
    let cc = cloud_checker(&m, cloud, &params);
    let ranges = r.ranges().to_vec();
    let (mut hits_fast, mut hits_brute, mut point_hits) = (0, 0, 0);
    for case in 0..300 {
        let q = random_config(&mut rng, &ranges);
        r.set_config(&q).unwrap();
        let poses = r.geom_poses();
        // object near a random link so that both outcomes occur
        let anchor = poses[rng.gen_range(0..poses.len())].translation.vector;
        let off = Vector3::new(
            rng.gen_range(-0.15..0.15),
            rng.gen_range(-0.15..0.15),
            rng.gen_range(-0.15..0.15),
        );
        let obj =
            Isometry3::from_parts(Translation3::from(anchor + off), random_rotation(&mut rng));
        let fast = cc.link_contacts(&poses, &obj);
        let brute = cc.link_contacts_brute_force(&poses, &obj);
        for (l, (f, b)) in fast.iter().zip(&brute).enumerate() {
            assert_eq!(
                f.points, b.points,
                "case {case} link {l}: tree+box found {} penetrating points, brute force {}",
                f.points, b.points
            );
            if b.points > 0 {
                assert_eq!(f.max_penetration, b.max_penetration, "case {case} link {l}");
            }
            point_hits += b.points;
        }
        let c = cc.collides(&poses, &obj);
        assert_eq!(c, cc.collides_brute_force(&poses, &obj), "case {case}");
        hits_fast += c as usize;
        hits_brute += brute.iter().any(|b| b.points > 0) as usize;
    }
    assert_eq!(hits_fast, hits_brute);
    assert!(
        hits_fast > 30 && hits_fast < 270,
        "test should exercise both outcomes, got {hits_fast}/300 collisions"
    );
    assert!(point_hits > 0);
}

#[test]
fn configuration_inside_cloud_rejected_far_accepted() {
    let m = model();
    let params = CollisionParams::default();
    let (pts, _) = box_surface(Vector3::new(0.05, 0.05, 0.05), 0.01);
    let cloud = Arc::new(CloudTree::new(&pts, &[]).unwrap());
    let q = vec![0.0, 0.3, 0.5, 0.3, 0.0, 0.0];
    let mut r = robot(&m);
    assert!(
        !r.mujoco_collides(&q),
        "test configuration must be free of table/self contacts"
    );
    r.set_config(&q).unwrap();
    let palm = m.id(ObjKind::Geom, "g_palm").unwrap();
    let at_palm = r.data().geom_pose(palm).unwrap();
    let far = Isometry3::translation(3.0, 3.0, 3.0);

    let mut inside = MujocoValidity::new(
        robot(&m),
        Some((cloud_checker(&m, cloud.clone(), &params), at_palm)),
    )
    .unwrap();
    assert!(
        !inside.valid(&q),
        "a cloud around the palm must be a collision"
    );
    let mut away =
        MujocoValidity::new(robot(&m), Some((cloud_checker(&m, cloud, &params), far))).unwrap();
    assert!(away.valid(&q), "a cloud 3 m away must not be a collision");
    assert_eq!(away.checks(), 1);
    // the table: arm folded down into it
    assert!(
        !away.valid(&[0.0, 1.8, 1.5, 0.0, 0.0, 0.0]),
        "table contact must be rejected"
    );
}

fn plane_cloud() -> Arc<CloudTree> {
    let mut pts = Vec::new();
    for i in -10..=10 {
        for j in -10..=10 {
            pts.push(Point3::new(i as f64 * 0.01, j as f64 * 0.01, 0.0));
        }
    }
    let nrm = vec![Vector3::z(); pts.len()];
    Arc::new(CloudTree::new(&pts, &nrm).unwrap())
}

#[test]
fn observation_model_range_and_facing() {
    // the smooth model: its 10 cm range holds the distances below
    let obs = ObservationModel::new(
        plane_cloud(),
        spamplan::belief::observation::SMOOTH_OBSERVATION,
    )
    .unwrap();
    let p = obs.params;
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let at =
        |z: f64, r: UnitQuaternion<f64>| Isometry3::from_parts(Translation3::new(0.0, 0.0, z), r);
    let id = Isometry3::identity();
    let l = obs.contact_likelihood(&at(0.05, down), &id);
    assert!(
        (l - p.eta * (-p.lambda * 0.05).exp()).abs() < 1e-12,
        "likelihood {l}"
    );
    assert_eq!(
        obs.contact_likelihood(&at(p.d_max + 0.01, down), &id),
        0.0,
        "beyond d_max"
    );
    assert_eq!(
        obs.contact_likelihood(&at(0.05, UnitQuaternion::identity()), &id),
        0.0,
        "pad facing away from the surface normal"
    );
    // a hypothesis that lifts the plane by 4 cm brings it closer to the pad
    let lifted = Isometry3::translation(0.0, 0.0, 0.04);
    let l2 = obs.contact_likelihood(&at(0.05, down), &lifted);
    assert!((l2 - p.eta * (-p.lambda * 0.01).exp()).abs() < 1e-12);

    // the one-tree query equals the brute-force scan over posed clouds
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let tips: Vec<_> = (0..2)
            .map(|_| {
                Isometry3::from_parts(
                    Translation3::new(
                        rng.gen_range(-0.15..0.15),
                        rng.gen_range(-0.15..0.15),
                        rng.gen_range(-0.12..0.12),
                    ),
                    random_rotation(&mut rng),
                )
            })
            .collect();
        let pose = Isometry3::from_parts(
            Translation3::new(rng.gen_range(-0.03..0.03), 0.0, rng.gen_range(-0.03..0.03)),
            random_rotation(&mut rng),
        );
        let a = obs.h(&tips, &pose);
        let b = obs.h_brute_force(&tips, &pose);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9, "tree {x} vs brute force {y}");
        }
    }
}

/// The bounding-box shortcuts of the observation model give the numbers
/// of the plain queries, bit for bit: the box distance never exceeds the
/// nearest point's, a fingertip is scored as the nearest point says, and a
/// finger's likelihood is `hit_probability` of its full gap.
#[test]
fn box_bounds_leave_every_likelihood_unchanged() {
    let (pts, nrm) = box_surface(Vector3::new(0.03, 0.03, 0.1), 0.005);
    let tree = Arc::new(CloudTree::new(&pts, &nrm).unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let mut skipped = 0;
    for params in [
        spamplan::belief::observation::FITTED_FINGER_OBSERVATION,
        spamplan::belief::observation::CONTACT_OBSERVATION,
    ] {
        let obs = ObservationModel::new(tree.clone(), params).unwrap();
        for _ in 0..2000 {
            let pose = Isometry3::from_parts(
                Translation3::new(rng.gen_range(-0.03..0.03), rng.gen_range(-0.03..0.03), 0.0),
                random_rotation(&mut rng),
            );
            let p = Point3::new(
                rng.gen_range(-0.08..0.08),
                rng.gen_range(-0.08..0.08),
                rng.gen_range(-0.14..0.14),
            );
            let q = pose.inverse_transform_point(&p);
            let (i, d) = tree.nearest(&q);
            let b = tree.box_distance(&q);
            assert!(
                b <= d + 1e-12,
                "box distance {b} above the nearest point's {d}"
            );
            let tip =
                Isometry3::from_parts(Translation3::from(p.coords), random_rotation(&mut rng));
            let facing =
                (tip.rotation * Vector3::z()).dot(&(pose.rotation * tree.normals()[i])) < 0.0;
            let plain = if facing {
                params.hit_probability(d)
            } else {
                0.0
            };
            assert_eq!(
                obs.contact_likelihood(&tip, &pose).to_bits(),
                plain.to_bits()
            );
            if b - 1e-9 > params.d_max {
                skipped += 1;
            }
            // a finger: four spheres along a random direction
            let dir = random_rotation(&mut rng) * Vector3::x();
            let spheres: Vec<(Point3<f64>, f64)> = (0..4)
                .map(|k| (p + dir * (0.012 * k as f64), 0.009 - 0.001 * k as f64))
                .collect();
            let gap = obs.finger_gap(&spheres, &pose).0;
            assert_eq!(
                obs.finger_likelihood(&spheres, &pose).to_bits(),
                params.hit_probability(gap).to_bits(),
                "finger gap {gap}"
            );
        }
    }
    assert!(skipped > 500, "the box skipped only {skipped} queries");
}

#[test]
fn information_factor_one_for_identical_hypotheses() {
    assert_eq!(information_factor(&[vec![0.3, 0.0]]), 1.0);
    assert_eq!(information_factor(&vec![vec![0.3, 0.7]; 5]), 1.0);
    let obs = ObservationModel::new(plane_cloud(), ObservationParams::default()).unwrap();
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let f = Features {
        wrist: Isometry3::translation(0.0, 0.0, 0.1),
        fingertips: vec![Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.03),
            down,
        )],
        fingers: Vec::new(),
    };
    let same = Hypotheses::from_poses(vec![Isometry3::identity(); 5]);
    let cost = Cost::new(CostParams::default(), vec![], Some((same, obs.clone())));
    assert_eq!(
        cost.information(&f),
        1.0,
        "identical hypotheses tell nothing apart"
    );
    let differ = Hypotheses::from_poses(
        (0..5)
            .map(|i| Isometry3::translation(0.0, 0.0, 0.02 * i as f64 - 0.04))
            .collect(),
    );
    let cost = Cost::new(CostParams::default(), vec![], Some((differ, obs)));
    let j = cost.information(&f);
    assert!(j < 1.0 && j > 0.0, "J = {j} should be in (0, 1)");
}

#[test]
fn hypotheses_sampled_from_belief_reproducibly() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let belief: Vec<(Isometry3<f64>, f64)> = (0..500)
        .map(|_| {
            (
                Isometry3::translation(rng.gen_range(-0.05..0.05), rng.gen_range(-0.02..0.02), 0.0),
                rng.gen_range(0.0..1.0),
            )
        })
        .collect();
    let est = Isometry3::translation(0.01, 0.0, 0.0);
    let a = Hypotheses::sample(&belief, &est, 5, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
    let b = Hypotheses::sample(&belief, &est, 5, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
    assert_eq!(a, b, "same seed, same hypotheses");
    assert_eq!(a.k(), 5);
    assert_eq!(*a.estimate(), est, "p¹ is the estimate");
    assert!(
        a.variance[0] > a.variance[2],
        "x spread larger than the (floored) z spread"
    );
    assert!(Hypotheses::sample(&[], &est, 5, &mut rng).is_err());
    assert!(Hypotheses::sample(&belief, &est, 0, &mut rng).is_err());
}

/// The pillar scene: a 10×10×30 cm box cloud standing between start and goal.
struct Scene {
    m: Arc<Model>,
    cloud: Arc<CloudTree>,
    pose: Isometry3<f64>,
    start: Vec<f64>,
    goal: Vec<f64>,
}

fn pillar_scene() -> Scene {
    let m = model();
    let (pts, nrm) = box_surface(Vector3::new(0.05, 0.05, 0.15), 0.01);
    Scene {
        m,
        cloud: Arc::new(CloudTree::new(&pts, &nrm).unwrap()),
        pose: Isometry3::translation(0.5, 0.0, 0.15),
        start: vec![-0.8, 1.0, 1.2, 0.2, 0.0, 0.0],
        goal: vec![0.8, 1.0, 1.2, 0.2, 0.4, -0.4],
    }
}

fn validity(s: &Scene, pose: Isometry3<f64>) -> MujocoValidity {
    let params = CollisionParams::default();
    MujocoValidity::new(
        robot(&s.m),
        Some((cloud_checker(&s.m, s.cloud.clone(), &params), pose)),
    )
    .unwrap()
}

fn prm_params() -> PrmParams {
    PrmParams {
        n_arm: 4,
        seed: 5,
        ..PrmParams::default()
    }
}

#[test]
fn prm_finds_collision_free_path_around_pillar() {
    let s = pillar_scene();
    let mut v = validity(&s, s.pose);
    let mut k = kinematics(&s.m);
    let ranges = robot(&s.m).ranges().to_vec();
    // the straight joint-space line goes through the pillar
    let straight = densify(&[s.start.clone(), s.goal.clone()], &ranges, 0.005);
    assert!(
        straight.iter().any(|q| !v.valid(q)),
        "scene must need a detour"
    );
    let cost = Cost::new(CostParams::default(), ranges.clone(), None);
    let p = plan(&s.start, &s.goal, &cost, &mut v, &mut k, &prm_params());
    println!("pillar plan: {:?}", p.stats);
    assert_eq!(p.status, PrmStatus::Exact, "stats {:?}", p.stats);
    assert_eq!(p.trajectory.first(), Some(&s.start));
    assert_eq!(p.trajectory.last(), Some(&s.goal));
    let mut check = validity(&s, s.pose);
    for (i, q) in densify(&p.trajectory, &ranges, 0.0005).iter().enumerate() {
        assert!(
            check.valid(q),
            "dense check {i} of the trajectory collides: {q:?}"
        );
    }
    // reproducible with the same seed
    let mut v2 = validity(&s, s.pose);
    let p2 = plan(
        &s.start,
        &s.goal,
        &cost,
        &mut v2,
        &mut kinematics(&s.m),
        &prm_params(),
    );
    assert_eq!(p.trajectory, p2.trajectory);
}

#[test]
fn invalid_start_and_goal_are_statuses() {
    let s = pillar_scene();
    let ranges = robot(&s.m).ranges().to_vec();
    let cost = Cost::new(CostParams::default(), ranges, None);
    let mut k = kinematics(&s.m);
    // goal: the hand reaching into the pillar
    let mut v = validity(&s, s.pose);
    let into = vec![0.0, 1.0, 1.2, 0.2, 0.0, 0.0];
    assert!(!v.valid(&into));
    // the reason in numbers: which link is in the pillar, and how deep
    let o = v
        .overlap(&into)
        .expect("an invalid configuration has an overlap");
    eprintln!("{o}");
    assert_eq!(o.with, "the object");
    assert!(o.depth_m > 0.01, "{o}");
    assert!(o.to_string().contains("penetrates the object by"), "{o}");
    assert_eq!(v.overlap(&s.start), None, "the start is free");
    let p = plan(&s.start, &into, &cost, &mut v, &mut k, &prm_params());
    assert_eq!(p.status, PrmStatus::InvalidGoal);
    assert!(p.trajectory.is_empty());
    let p = plan(&into, &s.goal, &cost, &mut v, &mut k, &prm_params());
    assert_eq!(p.status, PrmStatus::InvalidStart);
    let p = plan(&[0.0; 3], &s.goal, &cost, &mut v, &mut k, &prm_params());
    assert_eq!(p.status, PrmStatus::InvalidStart, "wrong dimension");
    let mut out = s.goal.clone();
    out[0] = 10.0;
    let p = plan(&s.start, &out, &cost, &mut v, &mut k, &prm_params());
    assert_eq!(p.status, PrmStatus::InvalidGoal, "outside the joint ranges");
}

#[test]
fn information_gain_and_plain_paths_differ() {
    let s = pillar_scene();
    let ranges = robot(&s.m).ranges().to_vec();
    let obs = ObservationModel::new(s.cloud.clone(), ObservationParams::default()).unwrap();
    let hyps = Hypotheses::from_poses(vec![
        s.pose,
        Isometry3::translation(0.54, 0.03, 0.15),
        Isometry3::translation(0.46, -0.03, 0.15),
        Isometry3::translation(0.5, 0.05, 0.15),
        Isometry3::translation(0.52, -0.05, 0.17),
    ]);
    let run = |kind| {
        let cost = Cost::new(
            CostParams {
                kind,
                ..CostParams::default()
            },
            ranges.clone(),
            Some((hyps.clone(), obs.clone())),
        );
        let mut v = validity(&s, s.pose);
        plan(
            &s.start,
            &s.goal,
            &cost,
            &mut v,
            &mut kinematics(&s.m),
            &prm_params(),
        )
    };
    let plain = run(CostKind::Plain);
    let ig = run(CostKind::InformationGain);
    println!("plain: {:?}\nIG:    {:?}", plain.stats, ig.stats);
    assert_eq!(plain.status, PrmStatus::Exact);
    assert_eq!(ig.status, PrmStatus::Exact);
    assert_ne!(
        plain.trajectory, ig.trajectory,
        "hypotheses differ, so should the paths"
    );
    let mut check = validity(&s, s.pose);
    for q in densify(&ig.trajectory, &ranges, 0.0005) {
        assert!(check.valid(&q), "IG path collides at {q:?}");
    }
    // features are available along the path (kinematics works end to end)
    let mut k = kinematics(&s.m);
    assert!(k.features(&ig.trajectory[0]).is_some());
}

#[test]
fn literal_thesis_neighbour_threshold_disconnects_roadmap() {
    // cost.rs documents that a 0.01 m neighbour ball holds no neighbours at
    // ~1,000 samples; this is the measurement behind that note.
    let s = pillar_scene();
    let ranges = robot(&s.m).ranges().to_vec();
    let cost = Cost::new(
        CostParams {
            neighbour_distance: 0.01,
            ..CostParams::default()
        },
        ranges,
        None,
    );
    let mut v = validity(&s, s.pose);
    let p = plan(
        &s.start,
        &s.goal,
        &cost,
        &mut v,
        &mut kinematics(&s.m),
        &prm_params(),
    );
    println!("threshold 0.01: {:?} {:?}", p.status, p.stats);
    assert_ne!(p.status, PrmStatus::Exact);
    assert!(matches!(
        p.status,
        PrmStatus::NoPath | PrmStatus::Approximate
    ));
}
