//! The inputs and outputs of one reach-to-grasp plan (§6.4.3, §7.3.4): the
//! planner's tunables, the query ([`ReachProblem`], in the spirit of OMPL's
//! `ProblemDefinition`) and what the planner returns.

use std::sync::Arc;

use crate::belief::hypotheses::Hypotheses;
use crate::belief::observation::ObservationParams;
use crate::geometry::CloudTree;
use crate::grasp::planning::collision::{CollisionParams, Overlap};
use crate::grasp::planning::cost::{CostKind, CostParams};
use crate::grasp::planning::first_contact::{ApproachChoice, FirstContactParams};
use crate::grasp::planning::ik::{IkMiss, IkOptions};
use crate::grasp::planning::prm::PrmParams;
use crate::grasp::planning::space::PrmStatus;
use crate::world::grasp_world::GraspWorld;
use crate::world::joints::NUM_ARM;
use crate::world::object::ObjectSpec;

/// Every tunable of one reach-to-grasp plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerParams {
    /// The cost's weights; `kind` is overridden by the `kind` argument.
    pub cost: CostParams,
    /// PRM sizes (defaults: n_arm = 6, 600 + 400 samples, the thesis's ~1,000,
    /// the 600 grown by up to 3 more batches while unsolved); `seed` is
    /// overridden by the `seed` argument.
    pub prm: PrmParams,
    pub collision: CollisionParams,
    pub observation: ObservationParams,
    pub ik: IkOptions,
    /// Steps of the search for x_touch along pre-grasp → grasp hand joints.
    pub touch_steps: usize,
    /// ρ_term (m) of the guarded approach x_pre → x_touch (see module doc).
    /// Default −2 mm: a point may enter a link's circumscribed prism by 2 mm,
    /// less than the prism's own overshoot of a fingertip capsule (flat caps:
    /// up to (√2 − 1)·9 mm ≈ 3.7 mm) and about the depth noise (σ = 2 mm).
    pub terminal_safety_radius: f64,
    /// Alternative approaches offered to the PRM besides the grasp file's:
    /// the pre-grasp offset (object frame) tilted by `approach_tilt` about
    /// `approach_azimuths` axes evenly spread around it, wrist orientation
    /// kept. 0 = the grasp file's approach only (the planner before issue 5's
    /// IG fix). See the module doc.
    pub approach_azimuths: usize,
    /// Tilt (rad) of the alternative pre-grasp offsets: ring r = 1..=R of
    /// `approach_rings` is tilted by r·`approach_tilt`.
    pub approach_tilt: f64,
    /// Rings of tilted approaches (R above); 0 = the grasp file's only.
    pub approach_rings: usize,
    /// Re-planning after a contact (§7.3.3: "re-plan from the same
    /// configuration, while maintaining contact"): if the straight guarded
    /// move start → x_open is free at ρ_term, the plan is that move (then the
    /// closing) instead of a new approach through the roadmap.
    pub direct_from_start: bool,
    /// How the information-gain cost's plan chooses its approach (the
    /// plain cost ignores it): by the A* cost (the default) or by the
    /// entropy of the predicted first contact ([`crate::grasp::planning::first_contact`]).
    pub approach_choice: ApproachChoice,
    pub first_contact: FirstContactParams,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            cost: CostParams::default(),
            prm: PrmParams {
                n_arm: NUM_ARM,
                goal_bias: 0.2,
                start_bias: 0.05,
                // with a fixed 600 arm samples ~1 in 10 true-pose queries
                // was left disconnected (4 of 40: 4 objects × seeds 0..10,
                // planner seed = seed, examples/grasp_truth_lift); growing
                // the roadmap by one more batch solved each of them
                expansions: 3,
                ..PrmParams::default()
            },
            collision: CollisionParams::default(),
            observation: ObservationParams::default(),
            ik: IkOptions::default(),
            touch_steps: 20,
            terminal_safety_radius: -0.002,
            approach_azimuths: 6,
            approach_tilt: 30f64.to_radians(),
            approach_rings: 1,
            direct_from_start: false,
            approach_choice: ApproachChoice::Cost,
            first_contact: FirstContactParams::default(),
        }
    }
}

impl PlannerParams {
    /// The collision check of the guarded moves and the closing: `collision`
    /// at ρ_term ([`PlannerParams::terminal_safety_radius`]).
    pub fn terminal_collision(&self) -> CollisionParams {
        CollisionParams {
            safety_radius: self.terminal_safety_radius,
            ..self.collision
        }
    }
}

/// What one plan cost and produced.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanResultStats {
    /// Configurations sampled by the PRM (both levels).
    pub samples: usize,
    /// Candidate roadmap edges.
    pub edges: usize,
    /// Validity checks (MuJoCo table + cloud), including goal preparation.
    pub collision_checks: usize,
    /// Wall-clock time of the whole call (s), IK included.
    pub time: f64,
    /// Σ‖Δq‖ over the trajectory (rad).
    pub path_length: f64,
    /// Σ(1 − J) over the densified trajectory (0 with one hypothesis).
    pub information: f64,
    /// Σ(1 − J) over the part the planner chooses, x_root → x_open (the PRM
    /// path and the chosen approach); the rest (closing the hand at the goal)
    /// is the same for every plan of the query.
    pub information_planned: f64,
    /// Which approach the plan uses: 0 = the grasp file's, 1.. = the tilted
    /// alternatives (see [`PlannerParams::approach_azimuths`]).
    pub approach: Option<usize>,
    /// Approaches offered to the PRM (IK found, valid, free approach line).
    pub approaches: usize,
}

/// The outcome of `planner::plan_reach_to_grasp`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanResult {
    /// Exact, Approximate, NoPath, InvalidGoal (IK failed or the grasp wrist
    /// pose collides), InvalidStart.
    pub status: PrmStatus,
    /// Waypoints (21 values each, [`crate::grasp::planning::robot::PLANNING_JOINTS`] order);
    /// straight joint-space segments between them. Empty unless Exact or
    /// Approximate.
    pub trajectory: Vec<Vec<f64>>,
    /// Index of x_open in `trajectory`: the hand-closing part (arm still,
    /// finger contact allowed) follows it.
    pub closing_index: Option<usize>,
    /// x̂_goal (if IK succeeded).
    pub goal: Option<Vec<f64>>,
    /// Why an `InvalidGoal` / `InvalidStart` status was given (None otherwise).
    pub why: Option<PlanFailure>,
    pub stats: PlanResultStats,
}

/// What made a query invalid, in words and numbers a user can act on.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanFailure {
    /// The belief is empty.
    NoHypothesis,
    /// The world's robot could not be set up for collision checking.
    RobotSetup,
    /// The start configuration collides (with the link that overlaps most).
    StartInCollision(Option<Overlap>),
    /// IK found no arm configuration for the grasp's wrist pose (with the
    /// closest approach).
    GoalUnreachable(Option<IkMiss>),
    /// With the hand open at the grasp's wrist pose a link is inside the
    /// object beyond ρ_term, or hits the table (with the deepest link).
    GoalInCollision(Option<Overlap>),
    /// Every approach start collides or touches the object first.
    NoFreeApproach,
}

impl std::fmt::Display for PlanFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let detail = |d: Option<String>| d.map_or_else(String::new, |d| format!(": {d}"));
        match self {
            PlanFailure::NoHypothesis => write!(f, "no hypothesis to plan for (empty belief)"),
            PlanFailure::RobotSetup => write!(f, "the world's robot could not be set up for collision checking (its arm or hand joints, or its link shapes)"),
            PlanFailure::StartInCollision(o) => write!(
                f,
                "the robot's start configuration collides with the object at the estimate or with the table{}",
                detail(o.as_ref().map(|o| o.to_string()))
            ),
            PlanFailure::GoalUnreachable(m) => write!(
                f,
                "the arm cannot reach the grasp's wrist pose at the estimated object pose{}; `spamplan object check` shows where the grasp is reachable",
                detail(m.as_ref().map(|m| m.to_string()))
            ),
            PlanFailure::GoalInCollision(o) => write!(
                f,
                "the open hand at the grasp's wrist pose collides{}; `spamplan object check` lists the links and their clearances",
                detail(o.as_ref().map(|o| o.to_string()))
            ),
            PlanFailure::NoFreeApproach => write!(f, "no approach line into the grasp is free: every approach start collides or touches the object first"),
        }
    }
}

impl std::error::Error for PlanFailure {}

impl PlanFailure {
    /// The reason as one short clause with its numbers (CSV status,
    /// progress lines).
    pub fn short(&self) -> String {
        let with = |head: &str, d: Option<String>| match d {
            Some(d) => format!("{head}: {d}"),
            None => head.to_string(),
        };
        match self {
            PlanFailure::NoHypothesis => "empty belief".into(),
            PlanFailure::RobotSetup => "robot not set up for collision checking".into(),
            PlanFailure::StartInCollision(o) => {
                with("start collides", o.as_ref().map(|o| o.to_string()))
            }
            PlanFailure::GoalUnreachable(m) => match m {
                Some(m) => format!("grasp wrist pose {m}"),
                None => "grasp wrist pose out of reach".into(),
            },
            PlanFailure::GoalInCollision(o) => with(
                "open hand at the grasp collides",
                o.as_ref().map(|o| o.to_string()),
            ),
            PlanFailure::NoFreeApproach => "no free approach line into the grasp".into(),
        }
    }
}

/// One reach-to-grasp query, in the spirit of OMPL's `ProblemDefinition`:
/// the scene, what the planner believes about the object, where the robot
/// starts and which cost the plan optimises.
#[derive(Clone, Copy)]
pub struct ReachProblem<'a> {
    /// The robot and the table.
    pub world: &'a GraspWorld,
    /// The object and its target grasp.
    pub object: &'a ObjectSpec,
    /// The object model cloud in the object frame, with normals (for J).
    pub cloud: &'a Arc<CloudTree>,
    /// The planning hypotheses, `hyps.poses[0]` = p¹ (collision, goal).
    pub hyps: &'a Hypotheses,
    /// Plain (eq. 6.5) or information-gain (eq. 6.6) cost.
    pub kind: CostKind,
    /// The start configuration (21 planning joints).
    pub start: &'a [f64],
}
