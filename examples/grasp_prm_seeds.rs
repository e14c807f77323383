//! Plain (MYCROFT) vs information-gain (IR3ne) cost on the test arm's pillar
//! scene over several seeds: status, path length, Σ(1−J), collision checks,
//! time. `cargo run --release --example grasp_prm_seeds`
//! (prints one CSV row per seed and cost).

use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};
use spamplan::belief::hypotheses::Hypotheses;
use spamplan::belief::observation::{ObservationModel, ObservationParams};
use spamplan::geometry::sampling::box_surface;
use spamplan::geometry::CloudTree;
use spamplan::grasp::planning::collision::{
    link_shapes_from_model, CloudCollision, CollisionParams, MujocoKinematics, MujocoRobot,
    MujocoValidity,
};
use spamplan::grasp::planning::cost::{Cost, CostKind, CostParams};
use spamplan::grasp::planning::prm::{plan, PrmParams};
use spamplan::mujoco::{Model, ObjKind};

const ARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/prm/arm.xml");

fn main() -> anyhow::Result<()> {
    let m = Arc::new(Model::from_file(ARM)?);
    let joints: Vec<usize> = ["j0", "j1", "j2", "j3", "jf1", "jf2"]
        .iter()
        .map(|n| m.id(ObjKind::Joint, n))
        .collect::<Result<_, _>>()?;
    let base = m.id(ObjKind::Body, "base")?;
    let robot = || MujocoRobot::new(m.clone(), &joints, base);
    // pillar: 10 x 10 x 30 cm box surface every 1 cm, normals outward
    let h: Vector3<f64> = Vector3::new(0.05, 0.05, 0.15);
    let (pts, nrm) = box_surface(h, 0.01);
    let cloud = Arc::new(CloudTree::new(&pts, &nrm).expect("non-empty cloud"));
    let pose = Isometry3::translation(0.5, 0.0, 0.15);
    let hyps = Hypotheses::from_poses(vec![
        pose,
        Isometry3::translation(0.54, 0.03, 0.15),
        Isometry3::translation(0.46, -0.03, 0.15),
        Isometry3::translation(0.5, 0.05, 0.15),
        Isometry3::translation(0.52, -0.05, 0.17),
    ]);
    let obs = ObservationModel::new(cloud.clone(), ObservationParams::default())?;
    let start = [-0.8, 1.0, 1.2, 0.2, 0.0, 0.0];
    let goal = [0.8, 1.0, 1.2, 0.2, 0.4, -0.4];
    let ranges = robot()?.ranges().to_vec();
    let cp = CollisionParams::default();
    println!("seed,cost,status,path_length,information,collision_checks,nodes,edges,time_s");
    for seed in 0..8 {
        for kind in [CostKind::Plain, CostKind::InformationGain] {
            let cost = Cost::new(
                CostParams {
                    kind,
                    ..CostParams::default()
                },
                ranges.clone(),
                Some((hyps.clone(), obs.clone())),
            );
            let links = link_shapes_from_model(&m, robot()?.geoms(), &cp)?;
            let cc = CloudCollision::new(cloud.clone(), links, &cp);
            let mut v = MujocoValidity::new(robot()?, Some((cc, pose)))?;
            let mut k = MujocoKinematics {
                robot: robot()?,
                wrist_site: m.id(ObjKind::Site, "wrist")?,
                tip_sites: vec![m.id(ObjKind::Site, "tip_l")?, m.id(ObjKind::Site, "tip_r")?],
                finger_links: None,
            };
            let prm = PrmParams {
                n_arm: 4,
                seed,
                ..PrmParams::default()
            };
            let p = plan(&start, &goal, &cost, &mut v, &mut k, &prm);
            let s = &p.stats;
            println!(
                "{seed},{kind:?},{:?},{:.3},{:.3},{},{},{},{:.3}",
                p.status,
                s.path_length,
                s.information,
                s.collision_checks,
                s.nodes,
                s.edges,
                s.time
            );
        }
    }
    Ok(())
}
