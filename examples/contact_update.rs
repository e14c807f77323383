//! The execution loop of §6.3.3 / §7.3.3 with the torque detector in it:
//! approach the *believed* pose, stop on the first detection (Alg. 5),
//! classify what was touched, update the particle belief (§6.4.4) and compare
//! the estimate with the ground truth before and after.
//!
//! `cargo run --release --example contact_update -- [OBJECT] [TRIALS] [SEED]`
//!
//! Per trial: the object dropped at a random pose (the truth); the belief =
//! 200 particles, σ 2 cm in x/y and 0.15 rad in yaw around a believed pose
//! 3 cm and 0.1 rad off the truth (so the truth is inside the belief but not
//! at its mean); the model cloud (object frame, with normals) is 7 depth
//! views of the object alone (`perception::model_cloud`). The detector sees
//! only torques; MuJoCo contacts are printed for comparison. The update's
//! observation model is `observation::CONTACT_OBSERVATION`; env LAMBDA / DMAX
//! override it (LAMBDA=10 DMAX=0.1 = the planning model), NOPATH=1 drops the
//! no-contact path readings, SPACING / CONSIST set `UpdateParams`.

#[path = "../tests/common/contact_record.rs"]
mod contact_record;

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;
use contact_record::{plan, HandGeoms, TrajParams};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use spamplan::belief::observation::CONTACT_OBSERVATION;
use spamplan::belief::observation::{ObservationModel, ObservationParams};
use spamplan::belief::update::{update, ContactObservation, UpdateParams};
use spamplan::belief::{Belief, Particle};
use spamplan::geometry::CloudTree;
use spamplan::grasp::execution::contact::{classify_detection, ContactDetector, DetectorParams};
use spamplan::perception::{
    estimate, model_cloud, DepthCamera, Estimator, PerceptionParams, PoseError,
};
use spamplan::world::{GraspWorld, ObjectSpec};

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("coke_bottle", |s| s.as_str());
    let trials: usize = a.get(2).map_or(Ok(10), |s| s.parse())?;
    let seed: u64 = a.get(3).map_or(Ok(1), |s| s.parse())?;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let obj = ObjectSpec::resolve(name, &root.join("mjcf/objects"))?;
    let w = GraspWorld::compose(
        &root.join("mjcf/grasp/robot.xml"),
        &obj,
        &Isometry3::identity(),
    )?;

    // model cloud in the object frame
    let pp = PerceptionParams::default();
    let solo = GraspWorld::object_only(&obj)?;
    let sd = solo.new_data()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cam = DepthCamera::new(pp.camera.clone());
    let canonical = solo.object_pose(&sd)?;
    let cloud = model_cloud(
        &sd,
        &cam,
        &pp.layout,
        &solo.object_geoms,
        &canonical,
        &pp.cloud,
        &mut rng,
    );
    let tree =
        Arc::new(CloudTree::new(&cloud.points, &cloud.normals).expect("non-empty model cloud"));
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let op = ObservationParams {
        lambda: env("LAMBDA", CONTACT_OBSERVATION.lambda),
        d_max: env("DMAX", CONTACT_OBSERVATION.d_max),
        ..CONTACT_OBSERVATION
    };
    let om = ObservationModel::new(tree, op)?;
    let up = UpdateParams {
        path_spacing: env("SPACING", 0.01),
        consistent_distance: env("CONSIST", 0.02),
        ..Default::default()
    };
    let no_path = std::env::var("NOPATH").is_ok();
    println!("{name}: model cloud {} points", cloud.points.len());

    let hg = HandGeoms::new(&w)?;
    let (npos, nyaw) = (Normal::new(0.0, 0.02)?, Normal::new(0.0, 0.15)?);
    let (mut before, mut after, mut updated) = (0.0, 0.0, 0);
    for trial in 0..trials {
        let mut d = w.new_data()?;
        let truth = w.place_at(
            &mut d,
            rng.gen_range(-0.05..0.05),
            rng.gen_range(-0.08..0.08),
            rng.gen_range(-0.5..0.5),
        )?;
        let dir = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        let off = Translation3::new(0.03 * dir.cos(), 0.03 * dir.sin(), 0.0);
        let believed = off * truth * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1);
        let particles: Vec<Particle> = (0..200)
            .map(|_| Particle {
                pose: Translation3::new(npos.sample(&mut rng), npos.sample(&mut rng), 0.0)
                    * believed
                    * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), nyaw.sample(&mut rng)),
                weight: 1.0,
            })
            .collect();
        let mut belief = Belief::new(particles);
        let est0 = estimate(&belief, Estimator::MeanShiftClustering, &pp.estimate)
            .unwrap()
            .pose;
        let Ok(traj) = plan(&w, &d, &est0, &TrajParams::default()) else {
            println!("trial {trial}: IK failed");
            continue;
        };
        // execute with the detector in the loop
        w.set_arm(&mut d, &traj.arm[0])?;
        w.set_hand(&mut d, &traj.hand[0])?;
        d.forward()?;
        d.step_n(traj.settle_steps)?;
        let mut det = ContactDetector::new(DetectorParams::default());
        let mut path = Vec::new();
        let mut hit = None;
        let mut gt_first = None;
        for (k, (qa, qh)) in traj.arm.iter().zip(&traj.hand).enumerate() {
            w.set_arm_ctrl(&mut d, qa)?;
            w.set_hand_ctrl(&mut d, qh)?;
            d.step()?;
            let gt = hg.truth(&w, &d);
            if gt.any() && gt_first.is_none() {
                gt_first = Some((k, gt));
            }
            let tips = w.fingertip_poses(&d)?.to_vec();
            if let Some(x) = det.push(&w.hand_torques(&d)?) {
                hit = Some((x, tips));
                break;
            }
            path.push(tips);
        }
        let e0 = PoseError::between(&est0, &truth);
        let Some((x, tips)) = hit else {
            println!("trial {trial}: no detection (first ground-truth contact {gt_first:?}), error {:.1} mm", e0.trans * 1e3);
            continue;
        };
        // stop: hold the current configuration
        let (qa, qh) = (w.arm_q(&d)?, w.hand_q(&d)?);
        w.set_arm_ctrl(&mut d, &qa)?;
        w.set_hand_ctrl(&mut d, &qh)?;
        let tip_z: [f64; 5] = std::array::from_fn(|f| tips[f].translation.z);
        let (on_object, touched) = classify_detection(&x, &tip_z, 0.0, 0.015);
        let obs = ContactObservation {
            fingers: Vec::new(),
            tips,
            contact: on_object.to_vec(),
            touched,
            path: if no_path { Vec::new() } else { path },
        };
        let r = update(&mut belief, &om, &obs, &up, &mut rng);
        let est1 = estimate(&belief, Estimator::MeanShiftClustering, &pp.estimate)
            .unwrap()
            .pose;
        let e1 = PoseError::between(&est1, &truth);
        println!(
            "trial {trial}: detection at {} ({:?}), ground truth from {:?}; {:?}; error {:.1} → {:.1} mm, {:.1} → {:.1} deg; ESS {:.1}, recovered {}",
            x.step,
            x.joint_names(),
            gt_first.map(|g| (g.0, g.1.fingers, g.1.palm)),
            touched,
            e0.trans * 1e3,
            e1.trans * 1e3,
            e0.rot_deg,
            e1.rot_deg,
            r.ess,
            r.recovered
        );
        if !r.skipped {
            before += e0.trans;
            after += e1.trans;
            updated += 1;
        }
    }
    if updated > 0 {
        println!(
            "{updated} updates: mean linear error {:.1} → {:.1} mm",
            before / updated as f64 * 1e3,
            after / updated as f64 * 1e3
        );
    }
    Ok(())
}
