//! [`GraspWorld`]: robot scene (or the bare table) + one object, as ONE MuJoCo model.
//!
//! Composition (MuJoCo 2.2.2 facts checked with `mujoco-compile`): a generated
//! wrapper `<mujoco><include file="robot.xml"/><include file="NAME.xml"/></mujoco>`
//! in a temp dir is loaded from disk. 2.2.2 accepts two `<worldbody>` and two
//! `<default>` sections after assembly, but it prefixes every include path with
//! the main file's directory, even an absolute one, so the wrapper names each
//! file by a relative path that climbs from the temp dir to `/` and back down.
//! Paths inside included files are also resolved against the wrapper's
//! directory, so scenes and objects must not themselves include files or meshes
//! by relative path. The object's pose is applied at run time: its free joint's qpos is the
//! world pose of a top-level body, so [`GraspWorld::new_data`] writes `pose` there
//! (`mj_resetData` would put the object back at the world origin, standing on the table).

use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::capsule_spheres;
use crate::mujoco::{Contact, Data, JointType, Model, ObjKind};
use crate::world::joints::{ARM_JOINTS, FINGERS, HAND_JOINTS, NUM_ARM, NUM_HAND};
use crate::world::object::ObjectSpec;

/// Ids of the robot's parts (all in the fixed orders of [`ARM_JOINTS`], [`HAND_JOINTS`], [`FINGERS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotIds {
    pub arm_joints: [usize; NUM_ARM],
    pub hand_joints: [usize; NUM_HAND],
    /// `<finger>_dist`, coupled 1:1 to `<finger>_mid` (not actuated).
    pub distal_joints: [usize; 5],
    pub arm_actuators: [usize; NUM_ARM],
    pub hand_actuators: [usize; NUM_HAND],
    /// `<finger>_<joint>_torque` actuatorfrc sensors, order of `hand_actuators`.
    pub torque_sensors: [usize; NUM_HAND],
    /// `<finger>_tip` sites: z axis = pad normal, out of the pad.
    pub tip_sites: [usize; 5],
    pub hand_base_body: usize,
    /// Every geom of the arm and hand (geom group 1).
    pub robot_geoms: Vec<usize>,
    /// Geoms of each finger's distal link, order of [`FINGERS`].
    pub tip_geoms: [usize; 5],
    /// Each finger's link capsules (proximal, middle, distal), order of [`FINGERS`].
    pub finger_geoms: [[usize; 3]; 5],
}

/// Spheres covering one finger's links.
pub type FingerSpheres = crate::geometry::Spheres;

/// Each finger's link `capsules` (geom id, radius, half-length, m; as
/// [`GraspWorld::finger_capsules`] gives them) as spheres along the
/// capsules' axes at most `spacing` apart, posed by `data`: the one sampler
/// of the shape the finger-link contact model measures gaps from, for the
/// world and for the planner's kinematics alike.
pub fn finger_link_spheres(
    data: &Data,
    capsules: &[[(usize, f64, f64); 3]; 5],
    spacing: f64,
) -> crate::mujoco::MjResult<[FingerSpheres; 5]> {
    let mut out: [FingerSpheres; 5] = Default::default();
    for (o, finger) in out.iter_mut().zip(capsules) {
        for &(g, r, half) in finger {
            capsule_spheres(&data.geom_pose(g)?, r, half, spacing, o);
        }
    }
    Ok(out)
}

/// Largest spacing (m) of [`GraspWorld::finger_spheres`] along a link's axis:
/// half the links' ~1 cm radius, so the spheres' union is within 1.3 mm of
/// the capsule's surface.
pub const FINGER_SPHERE_SPACING: f64 = 0.005;

/// Where objects are placed: object-frame origin in this table rectangle (m, world
/// frame) with a uniform random yaw. Centre 0.6 m in front of the arm's A1 axis,
/// i.e. 0.5–0.7 m out: the KR 5's dexterous band for a hand pointing down.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacementRegion {
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Height of the object frame above the table when dropped (m).
    pub drop_height: f64,
    /// At rest = linear speed below this (m/s) ...
    pub rest_lin: f64,
    /// ... and angular speed below this (rad/s) ...
    pub rest_ang: f64,
    /// ... for this long (s).
    pub rest_time: f64,
    /// Give up after this much simulated time (s).
    pub max_time: f64,
}

impl Default for PlacementRegion {
    fn default() -> Self {
        PlacementRegion {
            x: (-0.1, 0.1),
            y: (-0.15, 0.15),
            // Object frames sit at the object's base, so 1 cm clears the table for any yaw.
            drop_height: 0.01,
            rest_lin: 2e-3,
            rest_ang: 2e-2,
            rest_time: 0.1,
            max_time: 3.0,
        }
    }
}

/// One compiled world with the ids the planner needs.
#[derive(Debug, Clone)]
pub struct GraspWorld {
    pub model: Arc<Model>,
    pub object: ObjectSpec,
    /// Pose given to `compose` (world frame), applied by [`GraspWorld::new_data`].
    pub initial_pose: Isometry3<f64>,
    pub object_body: usize,
    pub object_joint: usize,
    /// Geoms of the object body (for segmentation and contact checks).
    pub object_geoms: Vec<usize>,
    pub table_geom: usize,
    /// None in an object-only world.
    pub robot: Option<RobotIds>,
    pub region: PlacementRegion,
}

/// `target` (absolute) as a path relative to directory `from` (absolute), via `/`.
fn via_root(from: &Path, target: &Path) -> PathBuf {
    let mut rel = PathBuf::new();
    for c in from.components() {
        if matches!(c, Component::Normal(_)) {
            rel.push("..");
        }
    }
    for c in target.components() {
        if let Component::Normal(n) = c {
            rel.push(n);
        }
    }
    rel
}

fn xml_attr(p: &Path) -> Result<String> {
    let s = p.to_str().context("path is not UTF-8")?;
    Ok(s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;"))
}

fn ids<const N: usize>(m: &Model, kind: ObjKind, names: [String; N]) -> Result<[usize; N]> {
    let mut out = [0usize; N];
    for (o, n) in out.iter_mut().zip(names.iter()) {
        *o = m.id(kind, n)?;
    }
    Ok(out)
}

impl RobotIds {
    fn find(m: &Model) -> Result<RobotIds> {
        let arm = ARM_JOINTS.map(String::from);
        let hand = HAND_JOINTS.map(String::from);
        let hand_base_body = m.id(ObjKind::Body, "hand_base")?;
        let arm_first = m.id(ObjKind::Body, "kr5_base")?;
        // Robot geoms = geoms of kr5_base and every body below it.
        let parents = m.body_parentid();
        let below = |mut b: usize| loop {
            if b == arm_first {
                return true;
            }
            if b == 0 {
                return false;
            }
            b = parents[b] as usize;
        };
        let robot_geoms = (0..m.ngeom())
            .filter(|&g| below(m.geom_bodyid()[g] as usize))
            .collect();
        Ok(RobotIds {
            arm_joints: ids(m, ObjKind::Joint, arm.clone())?,
            hand_joints: ids(m, ObjKind::Joint, hand.clone())?,
            distal_joints: ids(m, ObjKind::Joint, FINGERS.map(|f| format!("{f}_dist")))?,
            arm_actuators: ids(m, ObjKind::Actuator, arm)?,
            hand_actuators: ids(m, ObjKind::Actuator, hand.clone())?,
            torque_sensors: ids(m, ObjKind::Sensor, hand.map(|h| format!("{h}_torque")))?,
            tip_sites: ids(m, ObjKind::Site, FINGERS.map(|f| format!("{f}_tip")))?,
            hand_base_body,
            robot_geoms,
            tip_geoms: ids(m, ObjKind::Geom, FINGERS.map(|f| format!("{f}_dist_geom")))?,
            finger_geoms: {
                let link =
                    |l: &str| ids(m, ObjKind::Geom, FINGERS.map(|f| format!("{f}_{l}_geom")));
                let (prox, mid, dist) = (link("prox")?, link("mid")?, link("dist")?);
                std::array::from_fn(|f| [prox[f], mid[f], dist[f]])
            },
        })
    }
}

impl GraspWorld {
    /// Robot scene (a complete world; `mjcf/grasp/robot.xml`, or `table.xml` for no
    /// robot) + `object` placed at `pose` (world frame, object frame origin).
    pub fn compose(scene: &Path, object: &ObjectSpec, pose: &Isometry3<f64>) -> Result<GraspWorld> {
        let scene_abs = scene
            .canonicalize()
            .with_context(|| format!("scene {} not found", scene.display()))?;
        let dir = tempfile::tempdir().context("creating a temp dir for the composed MJCF")?;
        let dir_abs = dir.path().canonicalize()?;
        let wrapper = dir_abs.join(format!("grasp_{}.xml", object.name));
        let xml = format!(
            "<mujoco model=\"grasp_{}\">\n  <include file=\"{}\"/>\n  <include file=\"{}\"/>\n</mujoco>\n",
            object.name,
            xml_attr(&via_root(&dir_abs, &scene_abs))?,
            xml_attr(&via_root(&dir_abs, &object.xml))?
        );
        std::fs::write(&wrapper, xml).context("writing the composed MJCF")?;
        let model = Model::from_file(&wrapper).with_context(|| {
            format!(
                "composing {} with object {}",
                scene_abs.display(),
                object.xml.display()
            )
        })?;
        GraspWorld::from_model(Arc::new(model), object.clone(), *pose)
    }

    /// The shipped table + `object` at the world origin, no robot (for model clouds, Sec. 7.4.2).
    pub fn object_only(object: &ObjectSpec) -> Result<GraspWorld> {
        GraspWorld::compose(
            &crate::world::scenes::default_table_scene()?,
            object,
            &Isometry3::identity(),
        )
    }

    fn from_model(
        model: Arc<Model>,
        object: ObjectSpec,
        pose: Isometry3<f64>,
    ) -> Result<GraspWorld> {
        let m = &*model;
        let object_body = m
            .id(ObjKind::Body, "object")
            .with_context(|| format!("{}: needs a body named 'object'", object.xml.display()))?;
        let object_joint = m.id(ObjKind::Joint, "object_free").with_context(|| {
            format!(
                "{}: needs <freejoint name=\"object_free\"/>",
                object.xml.display()
            )
        })?;
        if m.joint_type(object_joint) != Some(JointType::Free)
            || m.jnt_bodyid()[object_joint] as usize != object_body
            || m.body_parentid()[object_body] != 0
        {
            bail!(
                "{}: object_free must be the free joint of the top-level body 'object'",
                object.xml.display()
            );
        }
        let object_geoms: Vec<usize> = (0..m.ngeom())
            .filter(|&g| m.geom_bodyid()[g] as usize == object_body)
            .collect();
        if object_geoms.is_empty() {
            bail!("{}: body 'object' has no geoms", object.xml.display());
        }
        let table_geom = m.id(ObjKind::Geom, "table")?;
        let robot = if m.id(ObjKind::Joint, "a1").is_ok() {
            Some(RobotIds::find(m)?)
        } else {
            None
        };
        Ok(GraspWorld {
            model,
            object,
            initial_pose: pose,
            object_body,
            object_joint,
            object_geoms,
            table_geom,
            robot,
            region: PlacementRegion::default(),
        })
    }

    /// The robot's ids, or an error in an object-only world.
    pub fn robot(&self) -> Result<&RobotIds> {
        self.robot
            .as_ref()
            .context("this world has no robot (object-only)")
    }

    /// A fresh state: robot at home (qpos0, ctrl 0), object at `initial_pose`, at rest.
    pub fn new_data(&self) -> Result<Data> {
        let mut d = Data::new(self.model.clone())?;
        self.reset(&mut d)?;
        Ok(d)
    }

    /// Resets `data` to the state of [`GraspWorld::new_data`].
    pub fn reset(&self, data: &mut Data) -> Result<()> {
        data.reset()?;
        data.set_free_joint_pose(self.object_joint, &self.initial_pose)?;
        data.forward()?;
        Ok(())
    }

    /// Object pose (world frame) held in its free joint.
    pub fn object_pose(&self, data: &Data) -> Result<Isometry3<f64>> {
        Ok(data.free_joint_pose(self.object_joint)?)
    }

    /// Drops the object at a random position and yaw inside `self.region` and
    /// simulates until it is at rest; returns the settled pose (the ground truth).
    pub fn place_random(&self, data: &mut Data, rng: &mut ChaCha8Rng) -> Result<Isometry3<f64>> {
        let r = self.region;
        let x = rng.gen_range(r.x.0..=r.x.1);
        let y = rng.gen_range(r.y.0..=r.y.1);
        let yaw = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
        self.place_at(data, x, y, yaw)
    }

    /// Drops the object upright at (x, y) with `yaw` (rad) from `region.drop_height`
    /// and simulates until at rest (see [`PlacementRegion`]); returns the settled pose.
    pub fn place_at(&self, data: &mut Data, x: f64, y: f64, yaw: f64) -> Result<Isometry3<f64>> {
        let r = self.region;
        let pose = Isometry3::from_parts(
            Translation3::new(x, y, r.drop_height),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
        );
        data.set_free_joint_pose(self.object_joint, &pose)?;
        data.forward()?;
        let dt = self.model.timestep();
        let need = (r.rest_time / dt).ceil() as usize;
        let max = (r.max_time / dt).ceil() as usize;
        let mut still = 0usize;
        for _ in 0..max {
            data.step()?;
            let (lin, ang) = data.free_joint_speed(self.object_joint)?;
            still = if lin < r.rest_lin && ang < r.rest_ang {
                still + 1
            } else {
                0
            };
            if still >= need {
                data.forward()?;
                return self.object_pose(data);
            }
        }
        let touching_robot = self
            .robot_object_contacts(data)
            .is_ok_and(|c| c.iter().any(|c| c.dist < 0.0));
        let why = if touching_robot {
            ": it rests against the robot in its home pose, so the object is too tall or too wide for the table region"
        } else {
            ""
        };
        bail!(
            "object {} did not come to rest within {} s (dropped at x {x:.3} y {y:.3} yaw {yaw:.3}){why}",
            self.object.name,
            r.max_time
        )
    }

    /// Sets the arm joints (qpos) and their servo targets (ctrl) to `q` (rad). Call `forward` after.
    pub fn set_arm(&self, data: &mut Data, q: &[f64; NUM_ARM]) -> Result<()> {
        let rb = self.robot()?;
        for ((&j, &a), &v) in rb.arm_joints.iter().zip(&rb.arm_actuators).zip(q) {
            data.qpos_mut()[self.model.jnt_qposadr()[j] as usize] = v;
            data.ctrl_mut()[a] = v;
        }
        Ok(())
    }

    /// Sets the 15 hand joints (qpos, plus the coupled distal joints) and their ctrl.
    pub fn set_hand(&self, data: &mut Data, q: &[f64; NUM_HAND]) -> Result<()> {
        let rb = self.robot()?;
        let adr = self.model.jnt_qposadr();
        for (&j, &v) in rb.hand_joints.iter().zip(q) {
            data.qpos_mut()[adr[j] as usize] = v;
        }
        for f in 0..5 {
            // The equality constraint holds dist = mid; start on the constraint manifold.
            data.qpos_mut()[adr[rb.distal_joints[f]] as usize] = q[3 * f + 2];
        }
        self.set_hand_ctrl(data, q)
    }

    /// Sets only the hand servo targets (rad): the hand moves there under simulation.
    pub fn set_hand_ctrl(&self, data: &mut Data, q: &[f64; NUM_HAND]) -> Result<()> {
        let rb = self.robot()?;
        for (&a, &v) in rb.hand_actuators.iter().zip(q) {
            data.ctrl_mut()[a] = v;
        }
        Ok(())
    }

    /// Sets only the arm servo targets (rad).
    pub fn set_arm_ctrl(&self, data: &mut Data, q: &[f64; NUM_ARM]) -> Result<()> {
        let rb = self.robot()?;
        for (&a, &v) in rb.arm_actuators.iter().zip(q) {
            data.ctrl_mut()[a] = v;
        }
        Ok(())
    }

    fn joint_values<const N: usize>(&self, data: &Data, joints: &[usize; N]) -> [f64; N] {
        let adr = self.model.jnt_qposadr();
        joints.map(|j| data.qpos()[adr[j] as usize])
    }

    /// Current arm joint angles (rad).
    pub fn arm_q(&self, data: &Data) -> Result<[f64; NUM_ARM]> {
        Ok(self.joint_values(data, &self.robot()?.arm_joints))
    }

    /// Current actuated hand joint angles (rad).
    pub fn hand_q(&self, data: &Data) -> Result<[f64; NUM_HAND]> {
        Ok(self.joint_values(data, &self.robot()?.hand_joints))
    }

    /// Current distal joint angles (rad), order of [`FINGERS`].
    pub fn distal_q(&self, data: &Data) -> Result<[f64; 5]> {
        Ok(self.joint_values(data, &self.robot()?.distal_joints))
    }

    /// The 15 hand-joint torque sensors (N m), order of [`HAND_JOINTS`].
    pub fn hand_torques(&self, data: &Data) -> Result<[f64; NUM_HAND]> {
        let rb = self.robot()?;
        let mut out = [0.0; NUM_HAND];
        for (o, &s) in out.iter_mut().zip(rb.torque_sensors.iter()) {
            *o = data.sensor(s)?[0];
        }
        Ok(out)
    }

    /// World poses of the 5 fingertip pad sites (z = pad normal), valid after `forward`.
    pub fn fingertip_poses(&self, data: &Data) -> Result<[Isometry3<f64>; 5]> {
        let rb = self.robot()?;
        let mut out = [Isometry3::identity(); 5];
        for (o, &s) in out.iter_mut().zip(rb.tip_sites.iter()) {
            *o = data.site_pose(s)?;
        }
        Ok(out)
    }

    /// Each finger's link capsules as `(geom id, radius, half-length)` (m),
    /// proximal to distal, order of [`FINGERS`].
    pub fn finger_capsules(&self) -> Result<[[(usize, f64, f64); 3]; 5]> {
        let rb = self.robot()?;
        let size = self.model.geom_size();
        Ok(rb
            .finger_geoms
            .map(|geoms| geoms.map(|g| (g, size[3 * g], size[3 * g + 1]))))
    }

    /// Each finger's links as spheres along the capsules' axes, at most
    /// [`FINGER_SPHERE_SPACING`] apart, ends included (world centre, radius
    /// m), order of [`FINGERS`]: the shape the finger-link contact model
    /// measures gaps from.
    /// Valid after `forward`.
    pub fn finger_spheres(&self, data: &Data) -> Result<[FingerSpheres; 5]> {
        Ok(finger_link_spheres(
            data,
            &self.finger_capsules()?,
            FINGER_SPHERE_SPACING,
        )?)
    }

    /// World pose of the hand_base (wrist) frame, valid after `forward`.
    pub fn hand_base_pose(&self, data: &Data) -> Result<Isometry3<f64>> {
        Ok(data.body_pose(self.robot()?.hand_base_body)?)
    }

    /// Contacts that involve the object and the robot.
    pub fn robot_object_contacts(&self, data: &Data) -> Result<Vec<Contact>> {
        let rb = self.robot()?;
        let ob = |g: usize| self.object_geoms.contains(&g);
        let ro = |g: usize| rb.robot_geoms.contains(&g);
        Ok(data
            .contacts()
            .into_iter()
            .filter(|c| (ob(c.geom1) && ro(c.geom2)) || (ob(c.geom2) && ro(c.geom1)))
            .collect())
    }

    /// Which fingers' distal links touch the object now (order of [`FINGERS`]).
    pub fn fingertips_touching(&self, data: &Data) -> Result<[bool; 5]> {
        let rb = self.robot()?;
        let mut out = [false; 5];
        for c in self.robot_object_contacts(data)? {
            for (f, &g) in rb.tip_geoms.iter().enumerate() {
                if c.geom1 == g || c.geom2 == g {
                    out[f] = true;
                }
            }
        }
        Ok(out)
    }

    /// Height of the object frame above the table (m) and its tilt from upright (rad).
    pub fn object_height_tilt(&self, data: &Data) -> Result<(f64, f64)> {
        let p = self.object_pose(data)?;
        let up = p.rotation * Vector3::z();
        Ok((p.translation.z, up.z.clamp(-1.0, 1.0).acos()))
    }
}
