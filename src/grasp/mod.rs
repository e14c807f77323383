//! Grasp planning for informational effects (Chapters 6–7): point-cloud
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
//!
//! Wiring in the real system: a [`collision::MujocoRobot`] over the grasp
//! world's arm+hand joints; [`collision::MujocoValidity`] = MuJoCo
//! table/self collision + [`collision::CloudCollision`] at the estimate p¹;
//! [`collision::MujocoKinematics`] gives wrist/fingertip sites to
//! [`cost::Cost`], built with [`hypotheses::Hypotheses::sample`] and an
//! [`observation::ObservationModel`] sharing the same [`collision::CloudTree`];
//! then [`prm::plan`].

pub mod collision;
pub mod cost;
pub mod hypotheses;
pub mod observation;
pub mod prm;
pub mod shapes;
