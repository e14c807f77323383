//! Part 2 of the thesis: grasping under object-pose uncertainty (Ch. 6–7).
//!
//! This module holds the simulated world: the KUKA KR 5 sixx R850 arm with the
//! DLR/HIT Hand II (`mjcf/grasp/robot.xml`, 6 + 15 actuated joints = the thesis's
//! 21 DoF, Sec. 1.3.2), the table, and one object from `mjcf/objects/`
//! (jug, coke bottle, stapler, spray bottle, Sec. 7.4.2) composed into a single
//! MuJoCo model at run time.
//!
//! * [`object`]: [`ObjectSpec`] (the MJCF fragment + its target grasp file).
//! * [`world`]: [`GraspWorld`] (composition, ids, random stable placement,
//!   joint/torque/fingertip helpers).
//! * [`ik`]: damped least-squares inverse kinematics of the arm for a wrist pose
//!   (the thesis's `x̂_goal`, Sec. 6.4.1).
//! * [`robot`]: [`robot::GraspRobot`], the 21 planning joints, FK, validity.
//! * [`planner`]: [`planner::plan_reach_to_grasp`], x̂_goal by IK + the PRM.
//! * [`plan_command`]: `spamplan plan` (belief, plan, PNG).
//! * [`verify`]: dense check of a trajectory against the real object in MuJoCo.
//! * [`execute`]: tracking a trajectory with the position servos (speed
//!   limits, [`execute::Monitor`] per control step, glued or free object).
//! * [`lift`]: squeeze, lift 10 cm, hold 2 s — the success test (§7.3.6).
//! * [`quality`]: Ferrari–Canny ε of the hand–object contacts (§6.3.5).

//!
//! Planning: point-cloud
//! collision (Alg. 6–8), the contact observation model (§6.4.1), planning
//! hypotheses (§6.3.1), the A* cost (eqs. 6.4–6.7) and the hierarchical PRM
//! (§6.4.3).
//!
//! Tunables, each a `Default` struct documented field by field:
//!
//! | struct                                   | defaults                                                       |
//! |------------------------------------------|----------------------------------------------------------------|
//! | [`collision::CollisionParams`]           | ρ = 5 mm, 8-sided prisms for round geoms                       |
//! | [`observation::ObservationParams`]       | η = 1, λ = 10 /m, d_max = 0.10 m                               |
//! | [`hypotheses`] constants                 | k = 5, variance floors (1 mm)², (0.01 rad)²                    |
//! | [`cost::CostParams`]                     | α = 1, β = 1, γ = 0.05, w_r = 0.1 m/rad, margin 10 %, neighbour d ≤ 0.5 |
//! | [`prm::PrmParams`]                       | 600 arm + 400 full samples, k = 15, edge step 0.25 % of range, σ 5 %, 200 shortcuts |
//! | [`planner::PlannerParams`]               | ρ_term = −2 mm; goal/start bias 20 %/5 %; arm roadmap grown ≤ 3× while unsolved; 7 approaches (grasp file's + 6 tilted 30°) |
//!
//! Wiring in the real system: a [`collision::MujocoRobot`] over the grasp
//! world's arm+hand joints; [`collision::MujocoValidity`] = MuJoCo
//! table/self collision + [`collision::CloudCollision`] at the estimate p¹;
//! [`collision::MujocoKinematics`] gives wrist/fingertip sites to
//! [`cost::Cost`], built with [`hypotheses::Hypotheses::sample`] and an
//! [`observation::ObservationModel`] sharing the same [`collision::CloudTree`];
//! then [`prm::plan`].

pub mod belief_picture;
pub mod collision;
pub mod contact;
pub mod contact_record;
pub mod cost;
pub mod episode;
pub mod execute;
pub mod grasp_command;
pub mod hypotheses;
pub mod ik;
pub mod lift;
pub mod object;
pub mod observation;
pub mod plan_command;
pub mod planner;
pub mod prm;
pub mod quality;
pub mod robot;
pub mod scenario;
pub mod shapes;
pub mod strategy;
pub mod trial;
pub mod update;
pub mod verify;
pub mod world;

use std::path::PathBuf;

use anyhow::Result;

pub use object::{Grasp, GraspSpec, HandJoints, ObjectSpec, PreGrasp};
pub use world::{GraspWorld, PlacementRegion, RobotIds};

/// Arm joints, base to flange (KR 5 sixx axes A1..A6).
pub const ARM_JOINTS: [&str; NUM_ARM] = ["a1", "a2", "a3", "a4", "a5", "a6"];
/// Fingers in the fixed order used by every per-finger array.
pub const FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];
/// Actuated joints of each finger, in order (abduction, proximal and middle flexion).
pub const FINGER_JOINTS: [&str; 3] = ["abd", "prox", "mid"];
/// The 15 actuated hand joints: `FINGERS × FINGER_JOINTS`, finger-major.
pub const HAND_JOINTS: [&str; NUM_HAND] = [
    "thumb_abd",
    "thumb_prox",
    "thumb_mid",
    "index_abd",
    "index_prox",
    "index_mid",
    "middle_abd",
    "middle_prox",
    "middle_mid",
    "ring_abd",
    "ring_prox",
    "ring_mid",
    "little_abd",
    "little_prox",
    "little_mid",
];
pub const NUM_ARM: usize = 6;
pub const NUM_HAND: usize = 15;

/// Arm home = the zero configuration (arm stretched over the table, palm down);
/// a freshly loaded world holds it with ctrl = 0 (see robot.xml).
pub const ARM_HOME: [f64; NUM_ARM] = [0.0; NUM_ARM];
/// Arm "ready" configuration (documented in robot.xml): hand pointing down,
/// fingertips ~0.35 m above the table. A good IK seed for top grasps.
pub const ARM_READY: [f64; NUM_ARM] = [0.0, -1.4, 1.7, 0.0, 1.2, 0.0];

/// `mjcf/grasp/robot.xml` of the crate (absolute).
pub fn default_robot_scene() -> Result<PathBuf> {
    Ok(crate::scenes::mjcf_dir("mjcf".as_ref())?.join("grasp/robot.xml"))
}

/// `mjcf/grasp/table.xml` of the crate (absolute): the table alone.
pub fn default_table_scene() -> Result<PathBuf> {
    Ok(crate::scenes::mjcf_dir("mjcf".as_ref())?.join("grasp/table.xml"))
}

/// `mjcf/objects/` of the crate.
pub fn default_objects_dir() -> Result<PathBuf> {
    Ok(crate::scenes::mjcf_dir("mjcf".as_ref())?.join("objects"))
}
