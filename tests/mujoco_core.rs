//! The safe MuJoCo layer against real MuJoCo 2.2.2: loading, errors that do not
//! kill the process, warnings, bitwise-repeatable state, threads, and physics
//! that moves (issue 2).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use spamplan::mujoco::{Data, MjError, Model, ObjKind};

fn scene() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/push/finger_polyflap.xml")
}

fn model() -> Arc<Model> {
    Arc::new(Model::from_file(scene()).expect("finger_polyflap.xml loads"))
}

#[test]
fn good_scene_loads_with_expected_sizes() {
    let m = model();
    // free joint (7) + three slides
    assert_eq!(m.nq(), 10);
    assert_eq!(m.nv(), 9);
    assert_eq!(m.nu(), 3);
    assert_eq!(m.nsensor(), 3);
    assert!((m.timestep() - 0.002).abs() < 1e-12);
    let g = m.id(ObjKind::Geom, "flange_b").unwrap();
    assert_eq!(m.name(ObjKind::Geom, g).as_deref(), Some("flange_b"));
}

#[test]
fn missing_file_names_the_file() {
    let err = Model::from_file("/nonexistent/dir/scene.xml").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("/nonexistent/dir/scene.xml"), "{text}");
    assert!(matches!(err, MjError::Load { .. }));
}

#[test]
fn malformed_xml_carries_mujocos_reason_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken.xml");
    std::fs::write(
        &path,
        "<mujoco><worldbody><geom type='sphere' size='.1'/></worldbody",
    )
    .unwrap();
    let text = Model::from_file(&path).unwrap_err().to_string();
    assert!(text.contains("broken.xml"), "{text}");
    assert!(
        text.contains("XML"),
        "MuJoCo's parser reason expected: {text}"
    );

    let path2 = dir.path().join("schema.xml");
    std::fs::write(
        &path2,
        "<mujoco><worldbody><geom type='sphere' bogus='1'/></worldbody></mujoco>",
    )
    .unwrap();
    let text = Model::from_file(&path2).unwrap_err().to_string();
    assert!(
        text.contains("schema.xml") && text.contains("bogus"),
        "{text}"
    );
}

#[test]
fn model_from_string_and_unknown_names() {
    let m = Model::from_xml_str(
        "<mujoco><worldbody><body name='b'><freejoint/><geom name='g' size='.1'/></body></worldbody></mujoco>",
        "inline.xml",
    )
    .unwrap();
    assert_eq!(m.id(ObjKind::Body, "b").unwrap(), 1);
    let err = m.id(ObjKind::Site, "nope").unwrap_err();
    assert_eq!(
        err,
        MjError::NameNotFound {
            kind: "site",
            name: "nope".into(),
            model: "inline.xml".into()
        }
    );
    assert!(err.to_string().contains("site") && err.to_string().contains("nope"));
    let bad = Model::from_xml_str("<mujoco><worldbody>", "bad.xml")
        .unwrap_err()
        .to_string();
    assert!(bad.contains("bad.xml"), "{bad}");
}

/// A stack far too small for the constraint solver: `mju_error` fires inside mj_step.
const TINY_STACK: &str = r#"<mujoco><size nstack="1000"/>
  <worldbody><geom type="plane" size="1 1 .1"/>
    <body pos="0 0 .2"><freejoint/><geom type="box" size=".05 .05 .05"/></body>
    <body pos="-.3 0 .2"><freejoint/><geom type="box" size=".05 .05 .05"/></body>
    <body pos=".3 0 .2"><freejoint/><geom type="box" size=".05 .05 .05"/></body>
  </worldbody></mujoco>"#;

#[test]
fn engine_error_is_an_err_and_the_process_lives_on() {
    let m = Arc::new(Model::from_xml_str(TINY_STACK, "tiny_stack.xml").unwrap());
    let mut d = Data::new(m.clone()).expect("no contacts yet, so forward fits the stack");
    // The boxes land after ~0.17 s; the contact solver then overflows the stack.
    let err = d.step_n(300).unwrap_err();
    assert!(
        matches!(
            err,
            MjError::Engine {
                call: "mj_step",
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().to_lowercase().contains("stack"), "{err}");
    assert!(d.is_poisoned());
    assert_eq!(d.step().unwrap_err(), MjError::Poisoned);
    // A reset makes it usable again (until the next overflow).
    d.reset().unwrap();
    d.step_n(10).unwrap();
    // The process and the library still work afterwards.
    let mut good = Data::new(model()).unwrap();
    good.step_n(100).unwrap();
    spamplan::mujoco::raise_test_error("deliberate").unwrap_err();
    good.step_n(100).unwrap();
}

#[test]
fn errors_on_two_threads_at_once_are_both_caught() {
    let m = Arc::new(Model::from_xml_str(TINY_STACK, "tiny_stack.xml").unwrap());
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let m = m.clone();
            std::thread::spawn(move || {
                let r = Data::new(m).and_then(|mut d| d.step_n(300));
                matches!(r, Err(MjError::Engine { .. }))
            })
        })
        .collect();
    for h in handles {
        assert!(h.join().unwrap());
    }
}

#[test]
fn contact_buffer_full_is_a_warning_with_name_and_time() {
    let xml = r#"<mujoco><size nconmax="1"/>
      <worldbody><geom type="plane" size="1 1 .1"/>
        <body pos="0 0 .1"><freejoint/><geom type="box" size=".05 .05 .05"/></body>
      </worldbody></mujoco>"#;
    let m = Arc::new(Model::from_xml_str(xml, "small_buffer.xml").unwrap());
    let mut d = Data::new(m).expect("no contact at the start");
    let err = d.step_n(200).unwrap_err();
    match &err {
        MjError::Warning { warning, time, .. } => {
            assert!(warning.contains("contact buffer full"), "{err}");
            assert!(*time >= 0.0);
        }
        other => panic!("expected a warning, got {other:?}"),
    }
    assert!(err.to_string().contains("sim time"), "{err}");
    assert!(d.is_poisoned());
    d.reset().unwrap();
    assert!(!d.is_poisoned());
}

/// Random-ish controls so the rollout exercises contacts and actuators.
fn drive(d: &mut Data, steps: usize, phase: f64) {
    for i in 0..steps {
        let t = i as f64 * 0.002 + phase;
        d.set_ctrl(&[0.1 + 0.15 * (3.0 * t).sin(), 0.05 * (5.0 * t).cos(), 0.005])
            .unwrap();
        d.step().unwrap();
    }
}

#[test]
fn save_restore_is_bitwise_repeatable() {
    let mut d = Data::new(model()).unwrap();
    drive(&mut d, 300, 0.0);
    let saved = d.save();
    drive(&mut d, 500, 1.0);
    let first: Vec<u64> = d.qpos().iter().map(|x| x.to_bits()).collect();
    d.restore(&saved).unwrap();
    drive(&mut d, 500, 1.0);
    let second: Vec<u64> = d.qpos().iter().map(|x| x.to_bits()).collect();
    assert_eq!(first, second);
    // and the rollout really moved something
    assert_ne!(saved.qpos, d.qpos().to_vec());
}

#[test]
fn steps_are_counted_and_timed_per_data() {
    let mut d = Data::new(model()).unwrap();
    assert_eq!(d.steps_taken(), 0);
    let saved = d.save();
    drive(&mut d, 30, 0.0);
    d.forward().unwrap();
    d.kinematics().unwrap();
    d.restore(&saved).unwrap();
    d.step_n(12).unwrap();
    // Only mj_step calls count; restore does not reset the counter.
    assert_eq!(d.steps_taken(), 42);
    assert!(d.step_time() > std::time::Duration::ZERO);
    // A NaN control makes the step warn and poison the Data: that step ran and
    // counts, the refused one after it does not.
    d.ctrl_mut()[0] = f64::NAN;
    assert!(d.step().is_err());
    assert!(d.step().is_err());
    assert_eq!(d.steps_taken(), 43);
}

#[test]
fn rollouts_are_identical_on_one_and_two_threads() {
    let m = model();
    let run = |threads: usize| -> Vec<Vec<u64>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            use rayon::prelude::*;
            (0..8)
                .into_par_iter()
                .map(|k| {
                    let mut d = Data::new(m.clone()).unwrap();
                    drive(&mut d, 400, k as f64 * 0.37);
                    d.qpos().iter().map(|x| x.to_bits()).collect()
                })
                .collect()
        })
    };
    assert_eq!(run(1), run(2));
}

struct Push {
    d: Data,
    flap: usize,
    finger_body: Vector3<f64>,
}

impl Push {
    fn new() -> Push {
        let m = model();
        let flap = m.id(ObjKind::Joint, "polyflap_free").unwrap();
        let body = m.id(ObjKind::Body, "finger").unwrap();
        let d = Data::new(m).unwrap();
        let finger_body = Vector3::from_column_slice(&d.xpos()[body * 3..body * 3 + 3]);
        Push {
            d,
            flap,
            finger_body,
        }
    }
    /// Put the fingertip at world point `p` at rest.
    fn place(&mut self, p: Vector3<f64>) {
        let off = p - self.finger_body;
        self.d.qpos_mut()[7..10].copy_from_slice(off.as_slice());
        self.d.qvel_mut()[6..9].fill(0.0);
        self.d.set_ctrl(off.as_slice()).unwrap();
        self.d.forward().unwrap();
    }
    /// Move the fingertip in a straight line to `p` at `speed` m/s, then hold 0.5 s.
    fn push_to(&mut self, p: Vector3<f64>, speed: f64) {
        let start = Vector3::from_column_slice(self.d.ctrl()) + self.finger_body;
        let n = ((p - start).norm() / speed / 0.002).ceil() as usize;
        for i in 1..=n + 250 {
            let s = (i as f64 / n as f64).min(1.0);
            let target = start + (p - start) * s - self.finger_body;
            self.d.set_ctrl(target.as_slice()).unwrap();
            self.d.step().unwrap();
        }
        self.d.forward().unwrap();
    }
}

#[test]
fn a_low_push_slides_the_polyflap_by_centimetres() {
    let mut p = Push::new();
    p.d.step_n(100).unwrap(); // settle on the table
    p.d.forward().unwrap();
    let before = p.d.free_joint_pose(p.flap).unwrap();
    p.place(Vector3::new(-0.05, 0.0, 0.02));
    p.push_to(Vector3::new(0.05, 0.0, 0.02), 0.1);
    let after = p.d.free_joint_pose(p.flap).unwrap();
    let moved = (after.translation.vector - before.translation.vector).norm();
    let tilt = before.rotation.angle_to(&after.rotation).to_degrees();
    assert!(moved > 0.04 && moved < 0.12, "moved {moved} m");
    assert!(tilt < 20.0, "a low push should slide, not tip: {tilt}°");
}

#[test]
fn a_high_push_tips_the_polyflap_over() {
    let mut p = Push::new();
    p.d.step_n(100).unwrap();
    p.d.forward().unwrap();
    let before = p.d.free_joint_pose(p.flap).unwrap();
    // From inside the L, high on the upright flange, pushing towards -x.
    p.place(Vector3::new(0.05, 0.0, 0.09));
    // downwards as it rotates, so the tip keeps contact past the ~42° balance point
    p.push_to(Vector3::new(-0.12, 0.0, 0.03), 0.1);
    // withdraw up and let it settle
    p.push_to(Vector3::new(-0.12, 0.0, 0.25), 0.2);
    let after = p.d.free_joint_pose(p.flap).unwrap();
    let tilt = before.rotation.angle_to(&after.rotation).to_degrees();
    assert!(tilt > 45.0, "orientation changed by only {tilt}°");
}

#[test]
fn contacts_sensors_rays_and_jacobians() {
    let m = model();
    let mut d = Data::new(m.clone()).unwrap();
    d.step_n(50).unwrap();
    d.forward().unwrap();
    let table = m.id(ObjKind::Geom, "table").unwrap();
    let flap = m.id(ObjKind::Body, "polyflap").unwrap();
    let contacts = d.contacts();
    assert!(contacts
        .iter()
        .any(|c| (c.geom1 == table || c.geom2 == table) && (c.body1 == flap || c.body2 == flap)));
    // resting 0.2 kg: normal forces add up to its weight
    let fz: f64 = contacts
        .iter()
        .filter(|c| c.body1 == flap || c.body2 == flap)
        .map(|c| c.force[0])
        .sum();
    assert!((fz - 0.2 * 9.81).abs() < 0.2, "normal force {fz}");
    let pos = d
        .sensor(m.id(ObjKind::Sensor, "polyflap_pos").unwrap())
        .unwrap();
    let pose = d.body_pose(flap).unwrap();
    assert!((pos[0] - pose.translation.x).abs() < 1e-9);
    // a ray straight down onto flange_a
    let hit = d.ray(
        &Vector3::new(0.05, 0.0, 0.5),
        &Vector3::new(0.0, 0.0, -1.0),
        None,
        true,
        None,
    );
    let (dist, geom) = hit.expect("ray hits");
    assert_eq!(m.name(ObjKind::Geom, geom).as_deref(), Some("flange_a"));
    assert!((dist - 0.495).abs() < 1e-3, "{dist}");
    // the fingertip site moves 1:1 with finger_x
    let (jp, _) = d
        .jac_site(m.id(ObjKind::Site, "fingertip").unwrap())
        .unwrap();
    assert_eq!(jp.ncols(), m.nv());
    assert!((jp[(0, 6)] - 1.0).abs() < 1e-12 && jp[(1, 6)].abs() < 1e-12);
}

/// MuJoCo 2.2.2's plane–cylinder collider loses a cylinder standing flat on
/// a plane once its orientation noise passes ~1e-15 (see
/// `src/mujoco/collision.rs`); with the fix every tilt from exactly 0 to
/// 1e-8 gives the three rim contacts, and a real tilt still rocks the
/// cylinder onto its lower rim point.
#[test]
fn a_cylinder_standing_flat_keeps_its_three_table_contacts() {
    let xml = r#"<mujoco><worldbody><geom type="plane" size="1 1 .1"/>
      <body name="can" pos="0 0 0.0699"><freejoint/>
        <geom type="cylinder" size="0.033 0.07" mass="0.5"/></body>
    </worldbody></mujoco>"#;
    let model = Arc::new(Model::from_xml_str(xml, "can.xml").unwrap());
    let mut d = Data::new(model).unwrap();
    // a yaw whose rotation matrix rounds to z·z > 1 (the coke bottle's at
    // rest, examples/grasp_truth_lift seed 8): without the fix the tilts
    // 1e-15 … 1e-12 below give no contact at all
    let (cy, sy) = (0.6294959682649601, -0.777003748985911);
    for qx in [0.0, 1e-16, 1e-15, 3e-15, 1e-14, 1e-13, 1e-12, 1e-10, 1e-8] {
        d.qpos_mut()[3..7].copy_from_slice(&[cy, qx, 0.0, sy]);
        d.forward().unwrap();
        let c = d.contacts();
        assert_eq!(c.len(), 3, "quaternion x {qx:e}: {c:?}");
        for k in &c {
            assert!((k.dist + 1e-4).abs() < 1e-6, "quaternion x {qx:e}: {k:?}");
        }
    }
    // tilted 0.1 rad: MuJoCo's own branch, the deepest point on the low side
    let (s, c) = 0.05f64.sin_cos();
    d.qpos_mut()[3..7].copy_from_slice(&[c, s, 0.0, 0.0]);
    d.forward().unwrap();
    let c = d.contacts();
    assert!(!c.is_empty());
    assert!(c[0].dist < -0.003, "{:?}", c[0]);
    // and it stays standing for a second of simulated rest
    d.qpos_mut()[3..7].copy_from_slice(&[cy, 0.0, 0.0, sy]);
    d.qpos_mut()[2] = 0.0699;
    d.qvel_mut().fill(0.0);
    for _ in 0..500 {
        d.step().unwrap();
        d.forward().unwrap();
        assert_eq!(d.ncon(), 3, "at t = {}", d.time());
    }
    assert!((d.qpos()[2] - 0.07).abs() < 1e-3, "z {}", d.qpos()[2]);
}
