//! Warm re-planning (`--replan warm`): what a re-plan keeps of the previous
//! plan, and which of its steps a new tree may join.

use nalgebra::Isometry3;

use crate::geometry::Satisfied;
use crate::push::rrt::PathStep;

/// A warm re-plan's second set of targets: the path of a previous plan that
/// reached the goal in the planner's model.
///
/// Every step of that path is an object pose at rest with the pusher parked,
/// and from it the rest of the path's pushes lead to the goal: the physics is
/// deterministic for a given state, so that suffix stays exactly as valid as
/// it was when it was planned, whatever happened in the executing world. What
/// does not carry over is the prefix: the executing world left it. So the new
/// tree, rooted at the observed state, grows towards the goal *or* towards the
/// old path's steps, and the plan ends at the first node that lands within
/// `tolerance` of a step *and* from which the tracker ([`track`](crate::push::tracking::track), run in the
/// planner's model) finds a push predicted to land within `tolerance` of the
/// step after it. `tolerance` is execution's own re-plan threshold
/// ([`ExecParams::deviation`](crate::push::execute::ExecParams::deviation)):
/// that close to a node the object counts as on track when executing, and the
/// check at the junction is the one execution makes before its next push. The
/// plan is then the new path to that node followed by the old path after the
/// step. The old tree's other nodes are not kept: they lead nowhere near the
/// goal (the path is the only branch that does), and the local planner would
/// have to re-validate each from a state the new tree has not reached.
///
/// Only the steps from the one execution was pushing towards when it gave up
/// (`first`) onwards can be joined: joining an earlier one would replay the
/// pushes that just missed.
#[derive(Debug, Clone)]
pub struct Graft {
    /// The previous plan's path, start to goal.
    pub path: Vec<PathStep>,
    /// The first joinable step.
    pub first: usize,
    pub tolerance: Satisfied,
}

impl Graft {
    /// The steps that can be joined: from `first` to all but the last (which
    /// already satisfies the goal, so reaching near it is reaching the goal's
    /// neighbourhood, not the goal).
    pub(crate) fn joinable(&self) -> &[PathStep] {
        let end = self.path.len().saturating_sub(1);
        &self.path[self.first.min(end)..end]
    }

    /// The latest joinable step within `tolerance` of `x` (the one nearest
    /// the goal along the path), as an index into `path`.
    pub(crate) fn join(&self, x: &Isometry3<f64>) -> Option<usize> {
        let end = self.path.len().saturating_sub(1);
        self.joinable()
            .iter()
            .rposition(|s| self.tolerance.test(x, &s.pose))
            .map(|i| i + self.first.min(end))
    }
}

/// `--replan warm|cold`: what a re-plan keeps of the previous plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReplanMode {
    /// A new RRT from the observed state towards the goal only.
    #[default]
    Cold,
    /// A new RRT from the observed state towards the goal or any step of the
    /// last plan that reached the goal; the plan joins that path where the
    /// tree first comes within [`ExecParams::deviation`](crate::push::execute::ExecParams::deviation) of one of its steps.
    Warm,
}

impl ReplanMode {
    pub fn name(&self) -> &'static str {
        match self {
            ReplanMode::Cold => "cold",
            ReplanMode::Warm => "warm",
        }
    }
}

impl std::str::FromStr for ReplanMode {
    type Err = String;
    fn from_str(s: &str) -> Result<ReplanMode, String> {
        match s.trim() {
            "cold" => Ok(ReplanMode::Cold),
            "warm" => Ok(ReplanMode::Warm),
            _ => Err(format!("re-plan mode '{s}' must be warm or cold")),
        }
    }
}
