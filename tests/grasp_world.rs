//! The grasping world against real MuJoCo 2.2.2 (issue 4 items 1–2): the
//! KR 5 + DLR/HIT Hand II model, the four objects, composition, stable random
//! placement, object/grasp-file resolution and closing the hand on an object.

use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use spamplan::grasp::planning::ik;
use spamplan::mujoco::{Data, Model, ObjKind};
use spamplan::world::joints::{FINGERS, NUM_HAND};
use spamplan::world::{GraspWorld, ObjectSpec};

const OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}
fn robot_xml() -> PathBuf {
    root().join("mjcf/grasp/robot.xml")
}
fn objects() -> PathBuf {
    root().join("mjcf/objects")
}
fn world(name: &str) -> GraspWorld {
    let obj = ObjectSpec::resolve(name, &objects()).unwrap();
    GraspWorld::compose(&robot_xml(), &obj, &Isometry3::identity()).unwrap()
}

#[test]
fn robot_has_21_actuators_15_torque_sensors_5_tips() {
    let m = Model::from_file(robot_xml()).unwrap();
    assert_eq!(m.nu(), 21);
    assert_eq!(m.nsensor(), 15);
    // 6 arm + 20 hand joints, five 1:1 couplings.
    assert_eq!(m.njnt(), 26);
    assert_eq!(m.neq(), 5);
    for f in FINGERS {
        m.id(ObjKind::Site, &format!("{f}_tip")).unwrap();
        for j in ["abd", "prox", "mid"] {
            m.id(ObjKind::Sensor, &format!("{f}_{j}_torque")).unwrap();
        }
    }
    // Robot geoms in group 1, table in group 0.
    let table = m.id(ObjKind::Geom, "table").unwrap();
    assert_eq!(m.geom_group()[table], 0);
    let palm = m.id(ObjKind::Geom, "palm").unwrap();
    assert_eq!(m.geom_group()[palm], 1);
}

#[test]
fn table_scene_matches_robot_table() {
    let a = Model::from_file(robot_xml()).unwrap();
    let b = Model::from_file(spamplan::world::scenes::default_table_scene().unwrap()).unwrap();
    let (ga, gb) = (
        a.id(ObjKind::Geom, "table").unwrap(),
        b.id(ObjKind::Geom, "table").unwrap(),
    );
    assert_eq!(
        a.geom_size()[3 * ga..3 * ga + 3],
        b.geom_size()[3 * gb..3 * gb + 3]
    );
    assert_eq!(
        a.geom_pos()[3 * ga..3 * ga + 3],
        b.geom_pos()[3 * gb..3 * gb + 3]
    );
    assert_eq!(
        a.geom_friction()[3 * ga..3 * ga + 3],
        b.geom_friction()[3 * gb..3 * gb + 3]
    );
    assert_eq!(a.timestep(), b.timestep());
}

#[test]
fn distal_joint_follows_middle_and_arm_holds_home() {
    let w = world("coke_bottle");
    let mut d = w.new_data().unwrap();
    let tip0 = w.fingertip_poses(&d).unwrap()[1].translation.vector;
    let mut q = [0.0; NUM_HAND];
    for f in 0..5 {
        q[3 * f + 1] = 0.3;
        q[3 * f + 2] = 0.8;
    }
    // Drive the hand only through ctrl: the distal joints must follow the middle ones.
    w.set_hand_ctrl(&mut d, &q).unwrap();
    d.step_n(500).unwrap();
    d.forward().unwrap();
    let mid = w.hand_q(&d).unwrap();
    let dist = w.distal_q(&d).unwrap();
    for f in 0..5 {
        assert!(
            (mid[3 * f + 2] - 0.8).abs() < 0.05,
            "{} mid {}",
            FINGERS[f],
            mid[3 * f + 2]
        );
        assert!(
            (dist[f] - mid[3 * f + 2]).abs() < 0.01,
            "{} dist {} mid {}",
            FINGERS[f],
            dist[f],
            mid[3 * f + 2]
        );
    }
    // Home is qpos0/ctrl 0: the hand base must not drift over that second.
    let rb = w.robot().unwrap();
    let base = d.body_pose(rb.hand_base_body).unwrap().translation.vector;
    let mut d2 = w.new_data().unwrap();
    let base0 = d2.body_pose(rb.hand_base_body).unwrap().translation.vector;
    d2.step_n(500).unwrap();
    d2.forward().unwrap();
    let base1 = d2.body_pose(rb.hand_base_body).unwrap().translation.vector;
    eprintln!(
        "home drift over 1 s: hand base {:.2} mm; with the hand closed {:.2} mm; index tip moved {:.1} mm by closing",
        (base1 - base0).norm() * 1e3,
        (base - base0).norm() * 1e3,
        (w.fingertip_poses(&d).unwrap()[1].translation.vector - tip0).norm() * 1e3
    );
    assert!((base1 - base0).norm() < 5e-3);
    assert!((base - base0).norm() < 5e-3);
}

#[test]
fn every_object_composes_and_settles_on_the_table() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for name in OBJECTS {
        let w = world(name);
        assert!(w.robot.is_some());
        assert!(!w.object_geoms.is_empty());
        for &g in &w.object_geoms {
            assert_eq!(
                w.model.geom_group()[g],
                2,
                "{name}: object geoms in group 2"
            );
        }
        let mut d = w.new_data().unwrap();
        let t0 = d.time();
        let pose = w.place_random(&mut d, &mut rng).unwrap();
        let (lin, ang) = d.free_joint_speed(w.object_joint).unwrap();
        let (h, tilt) = w.object_height_tilt(&d).unwrap();
        eprintln!(
            "{name}: settled at x {:.3} y {:.3} z {:.4} tilt {:.4} rad after {:.2} s (v {lin:.1e} m/s, w {ang:.1e} rad/s)",
            pose.translation.x,
            pose.translation.y,
            h,
            tilt,
            d.time() - t0
        );
        let r = w.region;
        assert!(pose.translation.x >= r.x.0 - 0.02 && pose.translation.x <= r.x.1 + 0.02);
        assert!(pose.translation.y >= r.y.0 - 0.02 && pose.translation.y <= r.y.1 + 0.02);
        assert!(h > -0.002 && h < r.drop_height, "{name}: height {h}");
        assert!(tilt < 0.05, "{name}: tilt {tilt}");
        assert!(lin < r.rest_lin && ang < r.rest_ang);
    }
}

#[test]
fn object_only_world_has_no_robot() {
    let obj = ObjectSpec::resolve("jug", &objects()).unwrap();
    let w = GraspWorld::object_only(&obj).unwrap();
    assert!(w.robot.is_none());
    assert_eq!(w.model.nu(), 0);
    let mut d = w.new_data().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    w.place_random(&mut d, &mut rng).unwrap();
    assert!(w.set_arm(&mut d, &[0.0; 6]).is_err());
}

#[test]
fn object_copied_outside_mjcf_resolves_by_path() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["stapler.xml", "stapler.grasp.toml"] {
        std::fs::copy(
            objects().join(f),
            dir.path().join(f.replace("stapler", "my_stapler")),
        )
        .unwrap();
    }
    let p = dir.path().join("my_stapler.xml");
    let obj = ObjectSpec::resolve(p.to_str().unwrap(), &objects()).unwrap();
    assert_eq!(obj.name, "my_stapler");
    assert_eq!(obj.grasp.model_views, 7);
    let pose = Isometry3::from_parts(
        Translation3::new(0.05, 0.0, 0.0),
        UnitQuaternion::identity(),
    );
    let w = GraspWorld::compose(&robot_xml(), &obj, &pose).unwrap();
    let d = w.new_data().unwrap();
    assert!((w.object_pose(&d).unwrap().translation.x - 0.05).abs() < 1e-12);
}

#[test]
fn unknown_name_lists_available_objects() {
    let e = ObjectSpec::resolve("teapot", &objects())
        .unwrap_err()
        .to_string();
    for n in OBJECTS {
        assert!(e.contains(n), "{e}");
    }
    assert!(e.contains("teapot"));
}

#[test]
fn grasp_file_missing_field_names_file_and_field() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(objects().join("jug.xml"), dir.path().join("jug.xml")).unwrap();
    let text = std::fs::read_to_string(objects().join("jug.grasp.toml")).unwrap();
    // Drop the first `index_mid` (the grasp's) line.
    let broken = text.replacen("index_mid =", "# index_mid =", 1);
    std::fs::write(dir.path().join("jug.grasp.toml"), broken).unwrap();
    let e =
        ObjectSpec::resolve(dir.path().join("jug.xml").to_str().unwrap(), &objects()).unwrap_err();
    let msg = format!("{e:#}");
    assert!(msg.contains("jug.grasp.toml"), "{msg}");
    assert!(msg.contains("index_mid"), "{msg}");
    // No grasp file at all: the message names the missing file.
    std::fs::remove_file(dir.path().join("jug.grasp.toml")).unwrap();
    let msg = format!(
        "{:#}",
        ObjectSpec::resolve(dir.path().join("jug.xml").to_str().unwrap(), &objects()).unwrap_err()
    );
    assert!(msg.contains("jug.grasp.toml"), "{msg}");
}

/// Places `name` at a fixed pose, moves the arm (IK) to the pre-grasp and then the
/// grasp wrist pose with the hand open, closes the hand to the target grasp and
/// returns which fingertips touch the object (MuJoCo's contact list).
fn close_on(name: &str) -> ([bool; 5], Data, GraspWorld) {
    let w = world(name);
    let mut d = w.new_data().unwrap();
    let obj_pose = w.place_at(&mut d, 0.0, 0.0, 0.0).unwrap();
    let g = &w.object.grasp;
    let opt = ik::IkOptions::default();
    let pre = ik::solve_multi(
        &w,
        &d,
        &(obj_pose * g.pregrasp_wrist_pose()),
        &spamplan::world::joints::ARM_READY,
        &opt,
    )
    .unwrap();
    let at = ik::solve(&w, &d, &(obj_pose * g.wrist_pose()), &pre, &opt).unwrap();
    w.set_hand(&mut d, &g.pregrasp.joints.to_array()).unwrap();
    // Approach: interpolate the arm from pre-grasp to grasp over 0.4 s.
    let n = 200;
    w.set_arm(&mut d, &pre).unwrap();
    d.forward().unwrap();
    for k in 1..=n {
        let s = k as f64 / n as f64;
        let q: [f64; 6] = std::array::from_fn(|i| pre[i] + s * (at[i] - pre[i]));
        w.set_arm_ctrl(&mut d, &q).unwrap();
        d.step().unwrap();
        if std::env::var("GRASP_DEBUG").is_ok() && k % 20 == 0 {
            d.forward().unwrap();
            let c: Vec<String> = w
                .robot_object_contacts(&d)
                .unwrap()
                .iter()
                .map(|c| {
                    let n = |g| w.model.name(ObjKind::Geom, g).unwrap_or_default();
                    format!("{}-{}", n(c.geom1), n(c.geom2))
                })
                .collect();
            let op = w.object_pose(&d).unwrap();
            eprintln!(
                "  approach {k}: obj {:.3?} contacts {c:?}",
                op.translation.vector.as_slice()
            );
        }
    }
    d.step_n(100).unwrap();
    let before = w.robot_object_contacts(&d).unwrap().len();
    // Close: ramp the hand targets from pre-grasp to grasp over 0.2 s, then hold 0.4 s.
    let (open, shut) = (g.pregrasp.joints.to_array(), g.grasp.joints.to_array());
    for k in 1..=100 {
        let s = k as f64 / 100.0;
        let q: [f64; NUM_HAND] = std::array::from_fn(|i| open[i] + s * (shut[i] - open[i]));
        w.set_hand_ctrl(&mut d, &q).unwrap();
        d.step().unwrap();
    }
    d.step_n(200).unwrap();
    d.forward().unwrap();
    let touching = w.fingertips_touching(&d).unwrap();
    let moved =
        (w.object_pose(&d).unwrap().translation.vector - obj_pose.translation.vector).norm();
    eprintln!(
        "{name}: contacts before closing {before}, after {}; tips touching {:?}; object moved {:.1} mm; torques {:?}",
        w.robot_object_contacts(&d).unwrap().len(),
        touching,
        moved * 1e3,
        w.hand_torques(&d).unwrap().map(|t| (t * 100.0).round() / 100.0)
    );
    (touching, d, w)
}

#[test]
fn closing_the_hand_on_each_object_touches_it_with_the_fingertips() {
    for name in OBJECTS {
        let (touching, d, w) = close_on(name);
        if name == "jug" {
            // Rim grasp: the thumb tip is inside the jug (inside its convex hull), below the rim.
            let t = w.object_pose(&d).unwrap().inverse() * w.fingertip_poses(&d).unwrap()[0];
            let r = t.translation.vector.xy().norm();
            assert!(
                r < 0.06 && t.translation.z < 0.17,
                "thumb tip at r {r}, z {}",
                t.translation.z
            );
        }
        assert!(touching[0], "{name}: thumb must touch");
        assert!(
            touching[1..].iter().filter(|&&t| t).count() >= 1,
            "{name}: {touching:?}"
        );
    }
}

#[test]
fn torque_sensors_read_the_hand_actuator_forces() {
    let w = world("jug");
    let mut d = w.new_data().unwrap();
    let mut q = [0.0; NUM_HAND];
    q[4] = 0.5;
    w.set_hand_ctrl(&mut d, &q).unwrap();
    d.step().unwrap();
    d.forward().unwrap();
    let t = w.hand_torques(&d).unwrap();
    let rb = w.robot().unwrap();
    let f = d.actuator_force()[rb.hand_actuators[4]];
    assert!(t[4] > 0.0 && (t[4] - f).abs() < 1e-9);
    let _ = Arc::clone(&w.model);
}

/// The discrete symmetries the grasp suite takes errors modulo: none for the
/// shipped objects with a handle, hinge or nozzle, so their errors are the
/// plain ones; the coke bottle is a solid of revolution (its spin is handled
/// by the axis) and its z turns are symmetries too.
#[test]
fn discrete_symmetries_of_the_shipped_objects() {
    use spamplan::grasp::scenario::ObjectModel;
    let mjcf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    for (object, any) in [
        ("jug", false),
        ("stapler", false),
        ("spray_bottle", false),
        ("coke_bottle", true),
    ] {
        let m = ObjectModel::new(object, &mjcf, 1).unwrap();
        assert_eq!(!m.turns.is_empty(), any, "{object}: {:?}", m.turns);
        if any {
            // every turn keeps the bottle upright: a spin about its axis
            for s in &m.turns {
                assert!(
                    (s.rotation * nalgebra::Vector3::z()).z > 1.0 - 1e-9,
                    "{object}: {s:?}"
                );
            }
        }
    }
}
