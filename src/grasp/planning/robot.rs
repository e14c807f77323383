//! [`GraspRobot`]: the 21-DoF KUKA + DLR-hand robot of a [`GraspWorld`] as the
//! planner sees it (§6.4.3: "21 DoF").
//!
//! Planning configuration (rad), in this order — [`PLANNING_JOINTS`]:
//!
//! | index  | joints                                              |
//! |--------|-----------------------------------------------------|
//! | 0..6   | arm a1..a6 ([`ARM_JOINTS`])                         |
//! | 6..21  | hand, finger-major abd/prox/mid ([`HAND_JOINTS`])   |
//!
//! The five distal joints are not planning coordinates: robot.xml couples each
//! to its middle joint by an equality constraint, which only acts in the
//! dynamics, so every planning `Data` copies `<finger>_mid` into
//! `<finger>_dist` before `mj_kinematics` (see [`MujocoRobot::couple`]).
//!
//! Validity (§7.3.5): MuJoCo table collision (robot geoms against the table;
//! robot.xml's contype 2 / conaffinity 1 filter disables robot–robot pairs, so
//! there is no self-collision check) **plus** the point-cloud check
//! (Alg. 6–8) of the object cloud posed at the planning pose (the estimate
//! p¹). The real object's geoms are ignored by the MuJoCo check and parked
//! [`PARKED_OBJECT`] away, so the planner only ever sees the object through
//! its cloud. Features for the cost: the wrist (`hand_base` site) and the five
//! fingertip pad sites (z = pad normal), the observation model's `x(j)`.

use std::sync::Arc;

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Translation3};

use crate::geometry::CloudTree;
use crate::grasp::planning::collision::{
    link_shapes_from_model, CloudCollision, CollisionParams, FingerCapsules, MujocoKinematics,
    MujocoRobot, MujocoValidity,
};
use crate::mujoco::{Contact, Data, ObjKind};
use crate::world::grasp_world::{GraspWorld, FINGER_SPHERE_SPACING};
use crate::world::joints::{ARM_JOINTS, HAND_JOINTS, NUM_ARM, NUM_HAND};

/// Planning coordinates: arm + actuated hand joints.
pub const NUM_PLANNING: usize = NUM_ARM + NUM_HAND;

/// Names of the planning joints in configuration order.
pub const PLANNING_JOINTS: [&str; NUM_PLANNING] = [
    ARM_JOINTS[0],
    ARM_JOINTS[1],
    ARM_JOINTS[2],
    ARM_JOINTS[3],
    ARM_JOINTS[4],
    ARM_JOINTS[5],
    HAND_JOINTS[0],
    HAND_JOINTS[1],
    HAND_JOINTS[2],
    HAND_JOINTS[3],
    HAND_JOINTS[4],
    HAND_JOINTS[5],
    HAND_JOINTS[6],
    HAND_JOINTS[7],
    HAND_JOINTS[8],
    HAND_JOINTS[9],
    HAND_JOINTS[10],
    HAND_JOINTS[11],
    HAND_JOINTS[12],
    HAND_JOINTS[13],
    HAND_JOINTS[14],
];

/// Where planning states keep the real object (world, m): far above the
/// table, out of reach, so it produces no contacts at all.
pub const PARKED_OBJECT: [f64; 3] = [0.0, 0.0, 50.0];

/// A planning configuration from arm and hand values.
pub fn config(arm: &[f64; NUM_ARM], hand: &[f64; NUM_HAND]) -> Vec<f64> {
    arm.iter().chain(hand.iter()).copied().collect()
}

/// The grasp world's robot as a planning system.
#[derive(Debug, Clone)]
pub struct GraspRobot {
    pub world: GraspWorld,
    /// MuJoCo joint ids in [`PLANNING_JOINTS`] order.
    pub joints: [usize; NUM_PLANNING],
    /// `(distal joint id, index of its middle joint in the configuration)`.
    pub coupled: [(usize, usize); 5],
    root_body: usize,
}

impl GraspRobot {
    /// The robot of `world` (errors in an object-only world).
    pub fn new(world: &GraspWorld) -> Result<GraspRobot> {
        let rb = world.robot()?;
        let mut joints = [0usize; NUM_PLANNING];
        joints[..NUM_ARM].copy_from_slice(&rb.arm_joints);
        joints[NUM_ARM..].copy_from_slice(&rb.hand_joints);
        let coupled = std::array::from_fn(|f| (rb.distal_joints[f], NUM_ARM + 3 * f + 2));
        let root_body = world.model.id(ObjKind::Body, "kr5_base")?;
        Ok(GraspRobot {
            world: world.clone(),
            joints,
            coupled,
            root_body,
        })
    }

    /// A scratch robot for planning: coupled distal joints, object parked and
    /// its geoms ignored.
    pub fn mujoco_robot(&self) -> Result<MujocoRobot> {
        let mut r = MujocoRobot::new(self.world.model.clone(), &self.joints, self.root_body)?;
        for &(j, l) in &self.coupled {
            r.couple(j, l)?;
        }
        r.ignore_geoms(&self.world.object_geoms);
        let park = Isometry3::from_parts(
            Translation3::from(nalgebra::Vector3::from(PARKED_OBJECT)),
            nalgebra::UnitQuaternion::identity(),
        );
        r.data_mut()
            .set_free_joint_pose(self.world.object_joint, &park)?;
        Ok(r)
    }

    /// Joint ranges (rad) in configuration order.
    pub fn ranges(&self) -> Result<Vec<(f64, f64)>> {
        Ok(self.mujoco_robot()?.ranges().to_vec())
    }

    /// Validity = MuJoCo table check + the cloud (object frame) at `pose`.
    pub fn validity(
        &self,
        cloud: Arc<CloudTree>,
        pose: &Isometry3<f64>,
        params: &CollisionParams,
    ) -> Result<MujocoValidity> {
        let r = self.mujoco_robot()?;
        let links = link_shapes_from_model(&self.world.model, r.geoms(), params)
            .context("robot links as convex polyhedra")?;
        let cc = CloudCollision::new(cloud, links, params);
        Ok(MujocoValidity::new(r, Some((cc, *pose)))?)
    }

    /// Forward kinematics for the cost: wrist = `hand_base` site, tips = the
    /// five pad sites in [`crate::world::joints::FINGERS`] order, and with
    /// `finger_links` each finger's links as the spheres of
    /// [`GraspWorld::finger_spheres`] (for the finger-link contact model).
    pub fn kinematics(&self, finger_links: bool) -> Result<MujocoKinematics> {
        let rb = self.world.robot()?;
        let finger_links = if finger_links {
            Some(FingerCapsules {
                fingers: self.world.finger_capsules()?,
                spacing: FINGER_SPHERE_SPACING,
            })
        } else {
            None
        };
        Ok(MujocoKinematics {
            robot: self.mujoco_robot()?,
            wrist_site: self.world.model.id(ObjKind::Site, "hand_base")?,
            tip_sites: rb.tip_sites.to_vec(),
            finger_links,
        })
    }

    /// Writes configuration `q` into a world state (arm, hand and the coupled
    /// distal joints; qpos only) — for checks against the real object.
    pub fn write_qpos(&self, data: &mut Data, q: &[f64]) -> Result<()> {
        anyhow::ensure!(
            q.len() == NUM_PLANNING,
            "configuration of length {}",
            q.len()
        );
        let adr = self.world.model.jnt_qposadr();
        for (&j, &v) in self.joints.iter().zip(q) {
            data.qpos_mut()[adr[j] as usize] = v;
        }
        for &(j, l) in &self.coupled {
            data.qpos_mut()[adr[j] as usize] = q[l];
        }
        Ok(())
    }

    /// Penetrating contacts (dist < 0) of the robot with the REAL object
    /// geoms or the table at `q`, with the object where `data` holds it
    /// (`mj_kinematics` + `mj_collision`).
    pub fn real_contacts(&self, data: &mut Data, q: &[f64]) -> Result<Vec<Contact>> {
        self.write_qpos(data, q)?;
        data.collision()?;
        let rb = self.world.robot()?;
        let robot = |g: usize| rb.robot_geoms.contains(&g);
        let other = |g: usize| self.world.object_geoms.contains(&g) || g == self.world.table_geom;
        Ok(data
            .contacts()
            .into_iter()
            .filter(|c| {
                c.dist < 0.0
                    && ((robot(c.geom1) && other(c.geom2)) || (robot(c.geom2) && other(c.geom1)))
            })
            .collect())
    }
}
