//! Criterion benchmarks of the perception pipeline on the jug test scene
//! (tests/data/perception/jug.xml): one view's ray casting, the model-table
//! build, and a 500-particle belief from a 3-view query.

use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use spamplan::mujoco::{Data, Model, ObjKind};
use spamplan::perception::*;

struct Setup {
    data: Data,
    geoms: Vec<usize>,
    params: PerceptionParams,
    model: Cloud,
    truth: Isometry3<f64>,
}

fn setup() -> Setup {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/perception/jug.xml");
    let model = Arc::new(Model::from_file(path).expect("jug test scene loads"));
    let body = model.id(ObjKind::Body, "object").unwrap();
    let joint = model.id(ObjKind::Joint, "object_free").unwrap();
    let mut data = Data::new(model).unwrap();
    let geoms = body_geoms(&data, body);
    let params = PerceptionParams::default();
    let canonical = data.free_joint_pose(joint).unwrap();
    let cam = DepthCamera::new(params.camera.clone());
    let cloud = model_cloud(
        &data,
        &cam,
        &params.layout,
        &geoms,
        &canonical,
        &params.cloud,
        &mut ChaCha8Rng::seed_from_u64(1),
    );
    let truth = Isometry3::from_parts(
        Translation3::from(canonical.translation.vector + Vector3::new(0.08, -0.05, 0.0)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.2),
    );
    data.set_free_joint_pose(joint, &truth).unwrap();
    data.forward().unwrap();
    Setup {
        data,
        geoms,
        params,
        model: cloud,
        truth,
    }
}

fn perception(c: &mut Criterion) {
    let s = setup();
    let cam = DepthCamera::new(s.params.camera.clone());
    let target = Point3::from(s.truth.translation.vector);
    let pose = s.params.layout.camera_poses(&target)[0];
    let mut g = c.benchmark_group("perception");
    g.sample_size(10);
    g.bench_function("view_120x90_rays", |b| {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        b.iter(|| cam.capture(&s.data, &pose, &s.geoms, &mut rng))
    });
    g.bench_function("model_table_200k_pairs", |b| {
        b.iter(|| ModelTable::build(s.model.clone(), &s.params.fitting, 3))
    });
    let table = ModelTable::build(s.model.clone(), &s.params.fitting, 3);
    let scene = QueryScene {
        data: &s.data,
        camera: &cam,
        layout: &s.params.layout,
        object_geoms: &s.geoms,
        object_position: &target,
    };
    let (query, _) = query_cloud(
        &scene,
        3,
        &s.params.cloud,
        &mut ChaCha8Rng::seed_from_u64(4),
    );
    g.bench_function("belief_500_particles_3_views", |b| {
        b.iter(|| table.belief(&query, 5))
    });
    g.bench_function("estimate_clustering_500", |b| {
        let belief = table.belief(&query, 5);
        b.iter(|| estimate(&belief, Estimator::MeanShiftClustering, &s.params.estimate))
    });
    g.finish();
}

criterion_group!(benches, perception);
criterion_main!(benches);
