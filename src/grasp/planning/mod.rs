//! Reach-to-grasp planning under the belief (thesis §6.4): the 21 planning
//! joints, IK for the goal, and the hierarchical PRM with its A* cost.
//!
//! * [`space`]: the planner's interfaces ([`space::ValidityChecker`],
//!   [`space::RobotFeatures`], [`space::Features`]) and [`space::PrmStatus`].
//! * [`robot`]: [`robot::GraspRobot`], the 21 planning joints, FK, validity.
//! * [`ik`]: damped least-squares IK of the arm for a wrist pose (x̂_goal, §6.4.1).
//! * [`planner`]: [`planner::plan_reach_to_grasp`], x̂_goal by IK + the PRM.
//! * [`first_contact`]: an option of the IG planner, the approach chosen by
//!   the entropy of its predicted first contact over the hypotheses.
//! * [`probe`]: an option of the re-planning strategies, a probing closing
//!   away from the target grasp chosen by the entropy of what it would sense.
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
//! | [`crate::belief::observation::ObservationParams`]       | η = 1, λ = 200 /m, d_max = 3 cm (the fingertip model's)        |
//! | [`crate::belief::hypotheses`] constants                 | k = 5, variance floors (1 mm)², (0.01 rad)²                    |
//! | [`cost::CostParams`]                     | α = 1, β = 1, γ = 0.05, w_r = 0.1 m/rad, margin 10 %, neighbour d ≤ 0.5, fingertip contact model |
//! | [`prm::PrmParams`]                       | 600 arm + 400 full samples, k = 15, edge step 0.25 % of range, σ 5 %, 200 shortcuts |
//! | [`planner::PlannerParams`]               | ρ_term = −2 mm; goal/start bias 20 %/5 %; arm roadmap grown ≤ 3× while unsolved; 7 approaches (grasp file's + 6 tilted 30°) |
//!
//! Wiring in the real system: a [`collision::MujocoRobot`] over the grasp
//! world's arm+hand joints; [`collision::MujocoValidity`] = MuJoCo
//! table/self collision + [`collision::CloudCollision`] at the estimate p¹;
//! [`collision::MujocoKinematics`] gives wrist/fingertip sites (and, for
//! the finger-link contact model, each finger's link spheres) to
//! [`cost::Cost`], built with [`crate::belief::hypotheses::Hypotheses::sample`] and an
//! [`crate::belief::observation::ObservationModel`] sharing the same [`crate::geometry::CloudTree`];
//! then [`prm::plan`].

pub mod collision;
pub mod cost;
pub mod first_contact;
pub mod ik;
pub mod planner;
pub mod prm;
pub mod probe;
pub mod problem;
pub mod robot;
pub mod shapes;
pub mod space;
