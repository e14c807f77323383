use spamplan::mujoco::Data;
use spamplan::push::trial::*;
fn main() {
    let setup = Setup::load(Robot::Finger, std::path::Path::new("mjcf")).unwrap();
    let t = Task::random(&setup, 3).unwrap();
    let w = &setup.world;
    let mut d = Data::new(w.model.clone()).unwrap();
    d.set_free_joint_pose(w.object_joint, &t.start).unwrap();
    setup.pusher.place(&mut d, &setup.pusher.home());
    d.forward().unwrap();
    for i in 0..40 {
        d.step().unwrap();
        let c = d.contacts();
        println!(
            "{i} v {:?} ncon {} dmin {:?} geoms {:?}",
            w.object_speed(&d).unwrap(),
            c.len(),
            c.iter().map(|c| c.dist).fold(1.0, f64::min),
            c.iter().map(|c| (c.geom1, c.geom2)).collect::<Vec<_>>()
        );
    }
}
