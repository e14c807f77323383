//! The planner's interfaces, in OMPL's terms: the state validity checker, the
//! workspace features a configuration has (what the cost reads), and the
//! status of a plan. The PRM ([`super::prm`]) and the cost ([`super::cost`])
//! are written against these; [`super::collision`] implements them on MuJoCo.

use nalgebra::Isometry3;

use crate::geometry::Spheres;

use crate::planner_status::PlannerStatus;

/// Workspace features of one configuration: what the cost reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Features {
    /// World pose of the wrist (the hand's reference frame).
    pub wrist: Isometry3<f64>,
    /// World poses of the fingertips; z axis = pad normal (§6.4.1).
    pub fingertips: Vec<Isometry3<f64>>,
    /// Each finger's links as spheres, for the finger-link contact model;
    /// empty when the kinematics do not sample them.
    pub fingers: Vec<Spheres>,
}

/// Answers one question: is configuration `q` collision-free?
pub trait ValidityChecker {
    fn valid(&mut self, q: &[f64]) -> bool;
    /// Number of `valid` calls so far.
    fn checks(&self) -> usize;
}

/// Workspace features (wrist pose, fingertip poses) of a configuration;
/// `None` if kinematics failed (the configuration is then unusable).
pub trait RobotFeatures {
    fn features(&mut self, q: &[f64]) -> Option<Features>;
}

/// Outcome of a plan, OMPL style.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrmStatus {
    /// A collision-free path from start to goal.
    Exact,
    /// No path to the goal; the trajectory ends at the reachable node with
    /// the smallest goal distance.
    Approximate,
    /// Nothing reachable from the start is closer to the goal.
    NoPath,
    /// Goal of the wrong size, outside the joint ranges or in collision.
    InvalidGoal,
    /// Start of the wrong size, outside the joint ranges or in collision.
    InvalidStart,
}

impl PlannerStatus for PrmStatus {
    fn exact(&self) -> bool {
        *self == PrmStatus::Exact
    }
    fn ompl_name(&self) -> &'static str {
        match self {
            PrmStatus::Exact => "Exact solution",
            PrmStatus::Approximate => "Approximate solution",
            PrmStatus::NoPath => "Unknown status",
            PrmStatus::InvalidGoal => "Invalid goal state",
            PrmStatus::InvalidStart => "Invalid start state",
        }
    }
}
