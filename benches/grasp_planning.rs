//! Criterion benchmarks of grasp planning on the test arm
//! (tests/data/prm/arm.xml): point-cloud collision checks per second through
//! the 2-level structure (Alg. 6–8) against brute force, and one plain PRM
//! plan around the pillar cloud; one 21-DoF reach-to-grasp plan of the jug
//! (plain and IG).

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::geometry::sampling::box_surface;
use spamplan::geometry::CloudTree;
use spamplan::grasp::planning::collision::{
    link_shapes_from_model, CloudCollision, CollisionParams, MujocoKinematics, MujocoRobot,
    MujocoValidity,
};
use spamplan::grasp::planning::cost::{Cost, CostKind, CostParams};
use spamplan::grasp::planning::planner::PlannerParams;
use spamplan::grasp::planning::prm::{plan, PrmParams};
use spamplan::grasp::planning::space::PrmStatus;
use spamplan::grasp::scenario::Scenario;
use spamplan::mujoco::{Model, ObjKind};

const ARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/prm/arm.xml");
const JOINTS: [&str; 6] = ["j0", "j1", "j2", "j3", "jf1", "jf2"];
const CASES: usize = 256;

fn robot(m: &Arc<Model>) -> MujocoRobot {
    let joints: Vec<usize> = JOINTS
        .iter()
        .map(|n| m.id(ObjKind::Joint, n).unwrap())
        .collect();
    MujocoRobot::new(m.clone(), &joints, m.id(ObjKind::Body, "base").unwrap()).unwrap()
}

fn cloud_collision(c: &mut Criterion) {
    let m = Arc::new(Model::from_file(ARM).unwrap());
    let mut r = robot(&m);
    let params = CollisionParams::default();
    // a 10 x 8 x 16 cm box sampled every 5 mm: 4,000-odd points
    let (pts, _) = box_surface(Vector3::new(0.05, 0.04, 0.08), 0.005);
    let cloud = Arc::new(CloudTree::new(&pts, &[]).unwrap());
    let links = link_shapes_from_model(&m, r.geoms(), &params).unwrap();
    let cc = CloudCollision::new(cloud, links, &params);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let ranges = r.ranges().to_vec();
    let cases: Vec<(Vec<Isometry3<f64>>, Isometry3<f64>)> = (0..CASES)
        .map(|_| {
            let q: Vec<f64> = ranges
                .iter()
                .map(|&(lo, hi)| rng.gen_range(lo..hi))
                .collect();
            r.set_config(&q).unwrap();
            let poses = r.geom_poses();
            let anchor = poses[rng.gen_range(0..poses.len())].translation.vector;
            let off = Vector3::from_fn(|_, _| rng.gen_range(-0.15..0.15));
            let rot = UnitQuaternion::from_euler_angles(
                rng.gen_range(-3.0..3.0),
                rng.gen_range(-1.5..1.5),
                rng.gen_range(-3.0..3.0),
            );
            (
                poses,
                Isometry3::from_parts(Translation3::from(anchor + off), rot),
            )
        })
        .collect();
    let hits = cases.iter().filter(|(l, o)| cc.collides(l, o)).count();
    eprintln!(
        "cloud_collision: {} points, {} links, {hits}/{CASES} cases collide",
        pts.len(),
        cc.links().len()
    );
    let mut g = c.benchmark_group("cloud_collision");
    g.throughput(Throughput::Elements(CASES as u64));
    g.bench_function("kdtree_2level", |b| {
        b.iter(|| cases.iter().filter(|(l, o)| cc.collides(l, o)).count())
    });
    g.bench_function("brute_force", |b| {
        b.iter(|| {
            cases
                .iter()
                .filter(|(l, o)| cc.collides_brute_force(l, o))
                .count()
        })
    });
    g.finish();
}

fn prm_plan(c: &mut Criterion) {
    let m = Arc::new(Model::from_file(ARM).unwrap());
    let params = CollisionParams::default();
    let (pts, nrm) = box_surface(Vector3::new(0.05, 0.05, 0.15), 0.01);
    let cloud = Arc::new(CloudTree::new(&pts, &nrm).unwrap());
    let pose = Isometry3::translation(0.5, 0.0, 0.15);
    let start = [-0.8, 1.0, 1.2, 0.2, 0.0, 0.0];
    let goal = [0.8, 1.0, 1.2, 0.2, 0.4, -0.4];
    let ranges = robot(&m).ranges().to_vec();
    let cost = Cost::new(CostParams::default(), ranges, None);
    let prm = PrmParams {
        n_arm: 4,
        seed: 5,
        ..PrmParams::default()
    };
    let mut g = c.benchmark_group("prm");
    g.sample_size(10);
    g.bench_function("pillar_plain_1000_samples", |b| {
        b.iter(|| {
            let links = link_shapes_from_model(&m, robot(&m).geoms(), &params).unwrap();
            let cc = CloudCollision::new(cloud.clone(), links, &params);
            let mut v = MujocoValidity::new(robot(&m), Some((cc, pose))).unwrap();
            let mut k = MujocoKinematics {
                robot: robot(&m),
                wrist_site: m.id(ObjKind::Site, "wrist").unwrap(),
                tip_sites: vec![
                    m.id(ObjKind::Site, "tip_l").unwrap(),
                    m.id(ObjKind::Site, "tip_r").unwrap(),
                ],
                finger_links: None,
            };
            let p = plan(&start, &goal, &cost, &mut v, &mut k, &prm);
            assert_eq!(p.status, PrmStatus::Exact);
            p.stats.collision_checks
        })
    });
    g.finish();
}

/// One reach-to-grasp plan of the real 21-DoF robot for the jug seen from
/// one view (k = 5 hypotheses from the belief), plain and IG cost: the
/// acceptance targets are ≤ 1 s median and an IG/plain ratio ≤ 1.3.
fn grasp21_plan(c: &mut Criterion) {
    let mjcf = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"));
    let s = Scenario::new("jug", mjcf, 1, 0).unwrap();
    let params = PlannerParams::default();
    let mut g = c.benchmark_group("grasp21");
    g.sample_size(10);
    for (name, kind) in [
        ("jug_1view_plain", CostKind::Plain),
        ("jug_1view_ig", CostKind::InformationGain),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let r = s.plan(kind, &params, 0);
                assert_eq!(r.status, PrmStatus::Exact);
                r.stats.collision_checks
            })
        });
    }
    g.finish();
}

criterion_group!(benches, cloud_collision, prm_plan, grasp21_plan);
criterion_main!(benches);
