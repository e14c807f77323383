//! Planning-success sweep over seeds for the slide finger (thesis §5.4.3 style):
//! `cargo run --release --example push_seeds [goal_bias] [nrrt]`.
//! Start (−0.1, 0, 0) m, goal 15 cm along +x and 45° yaw; 300 RRT iterations max.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use spamplan::mujoco::Model;
use spamplan::push::{build_rrt, Finger, PushParams, PushWorld, RrtParams};
use std::sync::Arc;

fn yawed(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nrrt = args.iter().any(|a| a == "nrrt");
    let bias: f64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(0.3);
    let model = Arc::new(Model::from_file("mjcf/push/finger_polyflap.xml").unwrap());
    let finger = Finger::new(&model).unwrap();
    let world = PushWorld::new(model, finger.workspace()).unwrap();
    let params = if nrrt {
        PushParams::nrrt()
    } else {
        PushParams::default()
    };
    let rrt = RrtParams {
        goal_bias: bias,
        max_iterations: Some(300),
        ..RrtParams::default()
    };
    let start = yawed(-0.1, 0.0, 0.0, 0.0);
    let goal = yawed(0.05, 0.0, 0.0, 45.0);
    for seed in 1..=6u64 {
        let p = build_rrt(&world, &finger, &start, &goal, &params, &rrt, seed).unwrap();
        println!("seed {seed}: {:?} nodes {} iters {} pushes {} err {:.3} m {:.1} deg, {:.1} s, {} steps ({:.0} steps/s), cand {}",
            p.status, p.nodes.len(), p.iterations, p.pushes(), p.goal_error.pose.trans, p.goal_error.pose.rot_deg, p.elapsed, p.sim_steps, p.sim_steps as f64 / p.elapsed, p.candidates);
    }
}
