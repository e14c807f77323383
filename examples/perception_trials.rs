//! Perception trials on the jug test scene (tests/data/perception/jug.xml), in
//! the spirit of §7.4.2: a 7-view model, then per trial a random yaw and
//! position offset and a query of k ∈ {1, 3, 5, 7} random views; prints one
//! CSV row per trial (coverage, errors of both estimators, spread, timing).
//!
//! `cargo run --release --example perception_trials [trials] [ply_dir]`
//! (default 5 trials per k; with `ply_dir`, the last trial of each k is
//! written there as PLY via `write_fit`).

use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::mujoco::{Data, Model, ObjKind};
use spamplan::perception::*;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let trials: usize = args.get(1).map_or(Ok(5), |s| s.parse())?;
    let ply_dir = args.get(2);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/perception/jug.xml");
    let model = Arc::new(Model::from_file(path)?);
    let body = model.id(ObjKind::Body, "object")?;
    let joint = model.id(ObjKind::Joint, "object_free")?;
    let mut data = Data::new(model)?;
    let geoms = body_geoms(&data, body);
    let params = PerceptionParams::default();
    let cam = DepthCamera::new(params.camera.clone());
    let canonical = data.free_joint_pose(joint)?;
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    let t = Instant::now();
    let cloud = model_cloud(
        &data,
        &cam,
        &params.layout,
        &geoms,
        &canonical,
        &params.cloud,
        &mut rng,
    );
    let table = ModelTable::build(cloud, &params.fitting, 1);
    eprintln!(
        "model: {} points, {} pairs in {} bins, {:.0} ms",
        table.model.len(),
        table.pairs,
        table.bins(),
        t.elapsed().as_secs_f64() * 1e3
    );
    println!("seed,k,views,coverage,ms_lin_mm,ms_rot_deg,ms_qdist,cl_lin_mm,cl_rot_deg,cl_qdist,spread_mm,spread_deg,belief_ms");
    for k in [1usize, 3, 5, 7] {
        for trial in 0..trials {
            let seed = (k * 1000 + trial) as u64;
            let mut r = ChaCha8Rng::seed_from_u64(seed);
            let truth = Isometry3::from_parts(
                Translation3::from(
                    canonical.translation.vector
                        + Vector3::new(r.gen_range(-0.1..0.1), r.gen_range(-0.1..0.1), 0.0),
                ),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), r.gen_range(-PI..PI)),
            );
            data.set_free_joint_pose(joint, &truth)?;
            data.forward()?;
            let scene = QueryScene {
                data: &data,
                camera: &cam,
                layout: &params.layout,
                object_geoms: &geoms,
                object_position: &Point3::from(truth.translation.vector),
            };
            let (query, views) = query_cloud(&scene, k, &params.cloud, &mut r);
            let cov = coverage(&table.model, &query, &truth, params.cloud.coverage_radius);
            let t = Instant::now();
            let belief = table.belief(&query, seed);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let e1 = estimate(&belief, Estimator::MeanShift, &params.estimate).unwrap();
            let e2 = estimate(&belief, Estimator::MeanShiftClustering, &params.estimate).unwrap();
            let (a, b) = (
                PoseError::between(&e1.pose, &truth),
                PoseError::between(&e2.pose, &truth),
            );
            let sp = belief.spread(&e2.pose);
            let v: Vec<String> = views.iter().map(|v| v.to_string()).collect();
            println!(
                "{seed},{k},{},{:.3},{:.1},{:.2},{:.5},{:.1},{:.2},{:.5},{:.1},{:.1},{ms:.0}",
                v.join(" "),
                cov,
                a.trans * 1e3,
                a.rot_deg,
                a.quaternion,
                b.trans * 1e3,
                b.rot_deg,
                b.quaternion,
                sp.position_std * 1e3,
                sp.mean_angle_deg
            );
            if let (Some(dir), true) = (ply_dir, trial + 1 == trials) {
                write_fit(
                    format!("{dir}/k{k}"),
                    &table.model,
                    &query,
                    &truth,
                    &belief,
                    10,
                )?;
            }
        }
    }
    Ok(())
}
