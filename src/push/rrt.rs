//! BUILD_RRT (Alg. 1, §5.3.1): an RRT over object poses whose extensions are
//! push sequences found by the local planner.
//!
//! ```text
//! T.init(x_init)
//! repeat
//!     x_rand ← RANDOM_STATE()
//!     x_near ← NEAREST_NEIGHBOUR(x_rand, T)
//!     π ← LOCAL_PUSH_PLANNER(x_near, x_rand, Δt)
//!     x_new ← NEW_STATE(x_near, π)
//!     T.add_vertex(x_new); T.add_edge(x_near, x_new, π)
//! until SATISFIED(x_new, G) or ζ1 nodes
//! ```
//!
//! Choices the thesis leaves open:
//! * RANDOM_STATE: with probability `goal_bias` the goal; otherwise a position
//!   uniform over the workspace region's x–y (rejected until inside the
//!   workspace, e.g. the Katana's sector) and an orientation drawn uniformly from the polyflap's
//!   three stable resting classes — flange_a flat, flange_b flat, and the
//!   inverted V resting on both flange edges — times a uniform yaw in [−π, π);
//!   the height puts the lowest corner on the table.
//! * NEAREST_NEIGHBOUR: brute force under ρ (eq. 5.4), ties to the oldest node.
//! * An empty π (ζ3 failures) adds nothing; the loop draws a new x_rand (§5.3.2).
//! * SATISFIED is tested on every pose of π, not only the last: if an
//!   intermediate push already reaches the goal, π is cut there.
//! * Each node keeps the full MuJoCo state after settling, so the next push
//!   starts from exactly the physics the planner saw.

use std::time::{Duration, Instant};

use nalgebra::Isometry3;
use rand::Rng;

use crate::geometry::{GoalError, PoseMetric};
use crate::mujoco::{MjError, State};

use crate::planner_status::PlannerStatus;
use crate::push::actions::Push;
use crate::push::local::{PushStep, Speculation};
use crate::push::params::{PushParams, RrtParams};
use crate::push::pipeline::local_push_planner;
use crate::push::pusher::Pusher;
use crate::push::tracking::{track, PlannedPush};
use crate::push::world::PushWorld;

pub use crate::push::graft::{Graft, ReplanMode};
pub use crate::push::states::{
    random_state, resting_orientations, settled_state, validate_pose, validate_start,
};
pub(crate) use crate::push::states::{settle_at, Settled};
use crate::seed::{derive_rng, derive_seed, stream};

/// How planning ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RrtStatus {
    /// A node satisfies the goal tolerances.
    Solved,
    /// ζ1 nodes reached; the path leads to the node nearest the goal (approximate).
    NodeLimit,
    /// `max_iterations` reached; approximate path.
    IterationLimit,
    /// `max_time` reached; approximate path.
    TimeLimit,
}

impl PlannerStatus for RrtStatus {
    fn exact(&self) -> bool {
        *self == RrtStatus::Solved
    }
    fn ompl_name(&self) -> &'static str {
        match self {
            RrtStatus::Solved => "Exact solution",
            RrtStatus::NodeLimit | RrtStatus::IterationLimit => "Approximate solution",
            RrtStatus::TimeLimit => "Timeout",
        }
    }
}

/// Planning could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error("invalid goal pose: {0}")]
    InvalidGoal(String),
    #[error("invalid start pose: {0}")]
    InvalidStart(String),
    /// The engine's message is part of this one (not a `source`), so a
    /// one-line report of either form names it exactly once.
    #[error("MuJoCo failed while planning: {0}")]
    Engine(MjError),
}

impl From<MjError> for PlanError {
    fn from(e: MjError) -> PlanError {
        PlanError::Engine(e)
    }
}

/// A vertex of T with the edge that reached it.
#[derive(Debug, Clone)]
pub struct TreeNode {
    pub pose: Isometry3<f64>,
    pub state: State,
    pub parent: Option<usize>,
    /// π on the edge parent → this node (empty for the root).
    pub edge: Vec<PushStep>,
}

/// What the thesis records at every new node (§5.4.3, Figs. 5.1–5.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeRecord {
    /// Index of the node in the tree.
    pub node: usize,
    /// RRT iteration that produced it (0-based).
    pub iteration: usize,
    /// Number of nodes on the path root → this node (root = 1).
    pub depth: usize,
    /// Errors to the goal: translational (m), rotational (θ/π and degrees), combined ρ.
    pub error: GoalError,
    /// Wall time since planning started (s).
    pub elapsed: f64,
    /// MuJoCo steps simulated so far (cumulative).
    pub sim_steps: usize,
}

/// One step of the solution: the pose reached and the push that reached it
/// (`None` for the start pose).
#[derive(Debug, Clone)]
pub struct PathStep {
    pub pose: Isometry3<f64>,
    pub push: Option<Push>,
    /// Δt checkpoints the push ran for in the planner (0 for the start).
    pub checkpoints: usize,
    /// The pose the push was planned from when that is not the previous
    /// step's: the first step after a warm re-plan joined an old path
    /// ([`Graft`]) was planned from the old step, a tolerance away.
    pub planned_from: Option<Isometry3<f64>>,
}

/// The outcome of BUILD_RRT.
#[derive(Debug, Clone)]
pub struct Plan {
    pub status: RrtStatus,
    /// The start pose, then the pose after each push, to the node nearest the goal.
    pub path: Vec<PathStep>,
    /// The tree.
    pub nodes: Vec<TreeNode>,
    /// One record per node added after the root.
    pub records: Vec<NodeRecord>,
    /// Index of the node the path leads to.
    pub best_node: usize,
    /// Its error to the goal.
    pub goal_error: GoalError,
    pub iterations: usize,
    /// Candidate pushes simulated.
    pub candidates: usize,
    /// Every `mj_step` made while planning (the root's settling, then each
    /// candidate's push, withdrawal and settling), counted by the `Data`s.
    pub sim_steps: usize,
    /// Wall time inside those `mj_step` calls, summed over workers (s). With
    /// `elapsed` and the thread count: the share of planning spent stepping.
    pub step_time: f64,
    /// `sim_steps` as two workers would share them: the root's settling
    /// whole, each candidate batch by [`two_worker_steps`](crate::push::local::two_worker_steps).
    /// `sim_steps / two_worker_steps` bounds the 2-thread speed-up that the
    /// batches' ends allow, independent of the machine.
    pub two_worker_steps: usize,
    /// What the local planner's pipelined batches guessed (timing only).
    pub speculation: Speculation,
    /// Wall time (s).
    pub elapsed: f64,
    /// Where a warm re-plan joined the previous plan's path: the index of the
    /// path step it reached ([`Graft`]); `None` for a plan grown on its own.
    pub grafted: Option<usize>,
}

impl Plan {
    pub fn is_solved(&self) -> bool {
        self.status.exact()
    }

    /// Number of pushes on the path.
    pub fn pushes(&self) -> usize {
        self.path.len().saturating_sub(1)
    }
}

/// What one BUILD_RRT call plans in and towards: the model world, the
/// pusher, the goal G, the push and RRT parameters and the seed, and for a
/// warm re-plan the previous path to join.
#[derive(Clone, Copy)]
pub struct RrtProblem<'a> {
    pub world: &'a PushWorld,
    pub pusher: &'a dyn Pusher,
    pub goal: &'a Isometry3<f64>,
    pub push_params: &'a PushParams,
    pub params: &'a RrtParams,
    pub seed: u64,
    pub graft: Option<&'a Graft>,
}

/// BUILD_RRT(x_init, Δt, G) (Alg. 1) from `start` towards `goal`.
/// The result depends only on the arguments and `seed` (unless `max_time` cuts it).
pub fn build_rrt(
    world: &PushWorld,
    pusher: &dyn Pusher,
    start: &Isometry3<f64>,
    goal: &Isometry3<f64>,
    push_params: &PushParams,
    params: &RrtParams,
    seed: u64,
) -> Result<Plan, PlanError> {
    let problem = RrtProblem {
        world,
        pusher,
        goal,
        push_params,
        params,
        seed,
        graft: None,
    };
    build_rrt_observed(&problem, start, &mut |_| {})
}

/// [`build_rrt`] that reports every new node to `on_node` as it is added
/// (for progress displays); the plan is the same.
pub fn build_rrt_observed(
    problem: &RrtProblem,
    start: &Isometry3<f64>,
    on_node: &mut dyn FnMut(&NodeRecord),
) -> Result<Plan, PlanError> {
    let world = problem.world;
    validate_pose(world, problem.goal).map_err(PlanError::InvalidGoal)?;
    validate_start(world, start).map_err(PlanError::InvalidStart)?;
    let clock = Instant::now();
    let root = settle_at(world, problem.pusher, start, problem.push_params)?;
    grow_rrt(problem, root, clock, on_node)
}

/// [`build_rrt_observed`] rooted at a full MuJoCo state of `world`'s model
/// (the object at rest, the pusher parked) instead of a pose to settle: the
/// executing world's observed state, so that with no perturbation the first
/// push of a re-plan starts from exactly the physics the world is in.
pub fn build_rrt_from_state(
    problem: &RrtProblem,
    start: &State,
    on_node: &mut dyn FnMut(&NodeRecord),
) -> Result<Plan, PlanError> {
    let world = problem.world;
    let pose = world.object_pose_in(start);
    validate_pose(world, problem.goal).map_err(PlanError::InvalidGoal)?;
    validate_start(world, &pose).map_err(PlanError::InvalidStart)?;
    let root = Settled {
        state: start.clone(),
        pose,
        steps: 0,
        step_time: Duration::ZERO,
    };
    grow_rrt(problem, root, Instant::now(), on_node)
}

/// The tree T and the counters of Alg. 1's loop.
struct Growth {
    nodes: Vec<TreeNode>,
    records: Vec<NodeRecord>,
    iterations: usize,
    candidates: usize,
    /// Every mj_step of this plan, the root's settling included.
    sim_steps: usize,
    step_time: Duration,
    two_worker_steps: usize,
    speculation: Speculation,
    clock: Instant,
}

impl Growth {
    /// T.init(x_init)
    fn init(root: Settled, clock: Instant) -> Growth {
        Growth {
            nodes: vec![TreeNode {
                pose: root.pose,
                state: root.state,
                parent: None,
                edge: Vec::new(),
            }],
            records: Vec::new(),
            iterations: 0,
            candidates: 0,
            sim_steps: root.steps,
            step_time: root.step_time,
            two_worker_steps: root.steps,
            speculation: Speculation::default(),
            clock,
        }
    }

    /// The limit that ends the loop before another iteration, if any.
    fn limit_reached(&self, params: &RrtParams) -> Option<RrtStatus> {
        if self.nodes.len() >= params.zeta1 {
            return Some(RrtStatus::NodeLimit);
        }
        if params.max_iterations.is_some_and(|m| self.iterations >= m) {
            return Some(RrtStatus::IterationLimit);
        }
        if params.max_time.is_some_and(|t| self.clock.elapsed() >= t) {
            return Some(RrtStatus::TimeLimit);
        }
        None
    }

    /// π ← LOCAL_PUSH_PLANNER(x_near, x_rand, Δt) in iteration `k`, its cost
    /// added to the counters.
    fn local_plan(
        &mut self,
        problem: &RrtProblem,
        near: usize,
        x_rand: &Isometry3<f64>,
        k: usize,
    ) -> Result<Vec<PushStep>, PlanError> {
        let local = local_push_planner(
            problem.world,
            problem.pusher,
            &self.nodes[near].state,
            x_rand,
            problem.push_params,
            derive_seed(problem.seed, &[stream::RRT_ITERATION, k as u64]),
        )?;
        self.candidates += local.candidates;
        self.sim_steps += local.sim_steps;
        self.step_time += local.step_time;
        self.two_worker_steps += local.two_worker_steps;
        self.speculation += local.speculation;
        Ok(local.steps)
    }

    /// x_new ← NEW_STATE(x_near, π); T.add_vertex(x_new); T.add_edge(x_near,
    /// x_new, π), recorded and reported to `on_node`.
    fn add_node(
        &mut self,
        near: usize,
        pi: Vec<PushStep>,
        k: usize,
        error_to_goal: impl Fn(&Isometry3<f64>) -> GoalError,
        on_node: &mut dyn FnMut(&NodeRecord),
    ) {
        let last = pi.last().expect("π is not empty");
        let node = TreeNode {
            pose: last.pose,
            state: last.state.clone(),
            parent: Some(near),
            edge: pi,
        };
        let depth = path_to(&self.nodes, near).len() + 1;
        self.records.push(NodeRecord {
            node: self.nodes.len(),
            iteration: k,
            depth,
            error: error_to_goal(&node.pose),
            elapsed: self.clock.elapsed().as_secs_f64(),
            sim_steps: self.sim_steps,
        });
        on_node(self.records.last().expect("just pushed"));
        self.nodes.push(node);
    }

    /// The first pose of π (of iteration `k`) that satisfies the goal or
    /// joins the graft, with the graft step it joins (`None` for the goal).
    fn first_arrival(
        &mut self,
        pi: &[PushStep],
        problem: &RrtProblem,
        k: usize,
    ) -> Result<Option<(usize, Option<usize>)>, PlanError> {
        for (s, p) in pi.iter().enumerate() {
            if problem.params.satisfied.test(&p.pose, problem.goal) {
                return Ok(Some((s, None)));
            }
            let Some((graft, j)) = problem.graft.and_then(|g| Some((g, g.join(&p.pose)?))) else {
                continue;
            };
            let seed = derive_seed(problem.seed, &[stream::RRT_JUNCTION, k as u64, s as u64]);
            if self.junction_holds(problem, graft, &p.state, j, seed)? {
                return Ok(Some((s, Some(j))));
            }
        }
        Ok(None)
    }

    /// Whether the tracker, run in the planner's model from `state` (within
    /// the tolerance of graft step `j`), finds a push predicted to land
    /// within the tolerance of step `j + 1`: the junction is followed as
    /// execution would follow it ([`track`]), so a join the tracker would
    /// give up on at once is not made. Its cost is added to the counters.
    fn junction_holds(
        &mut self,
        problem: &RrtProblem,
        graft: &Graft,
        state: &State,
        j: usize,
        seed: u64,
    ) -> Result<bool, PlanError> {
        let (from, next) = (&graft.path[j], &graft.path[j + 1]);
        let planned = next.push.as_ref().map(|push| PlannedPush {
            push,
            checkpoints: next.checkpoints,
            parent: next.planned_from.unwrap_or(from.pose),
        });
        let choice = track(
            problem.world,
            problem.pusher,
            state,
            &next.pose,
            planned,
            problem.push_params,
            seed,
        )?;
        let Some(choice) = choice else {
            return Ok(false);
        };
        self.candidates += choice.candidates;
        self.sim_steps += choice.sim_steps;
        self.step_time += choice.step_time;
        self.two_worker_steps += choice.two_worker_steps;
        Ok(graft.tolerance.test(&choice.predicted, &next.pose))
    }

    /// The plan along the path to `best_node`, continued along the graft's
    /// path after step `joined` when the tree joined it there.
    fn into_plan(
        self,
        status: RrtStatus,
        best_node: usize,
        goal_error: GoalError,
        joined: Option<(&Graft, usize)>,
    ) -> Plan {
        let mut path = solution_path(&self.nodes, best_node);
        if let Some((graft, j)) = joined {
            let mut rest = graft.path[j + 1..].to_vec();
            if let Some(first) = rest.first_mut() {
                first.planned_from = Some(graft.path[j].pose);
            }
            path.extend(rest);
        }
        Plan {
            grafted: joined.map(|(_, j)| j),
            status,
            path,
            goal_error,
            best_node,
            nodes: self.nodes,
            records: self.records,
            iterations: self.iterations,
            candidates: self.candidates,
            sim_steps: self.sim_steps,
            step_time: self.step_time.as_secs_f64(),
            two_worker_steps: self.two_worker_steps,
            speculation: self.speculation,
            elapsed: self.clock.elapsed().as_secs_f64(),
        }
    }
}

/// x_rand ← RANDOM_STATE() with goal bias (`None` when no workspace pose was
/// drawn within the tries). A warm re-plan's biased draws pick the goal or
/// one of the graft's joinable steps, uniformly.
fn random_target<R: Rng>(problem: &RrtProblem, rng: &mut R) -> Option<Isometry3<f64>> {
    let params = problem.params;
    if rng.gen_bool(params.goal_bias.clamp(0.0, 1.0)) {
        let steps = problem.graft.map_or(&[][..], |g| g.joinable());
        if steps.is_empty() {
            return Some(*problem.goal);
        }
        let i = rng.gen_range(0..=steps.len());
        Some(steps.get(i).map_or(*problem.goal, |s| s.pose))
    } else {
        random_state(problem.world, params.sample_tries, rng)
    }
}

/// The node nearest `x` under ρ, ties to the oldest.
fn nearest(nodes: &[TreeNode], metric: &PoseMetric, x: &Isometry3<f64>) -> usize {
    nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (i, metric.rho(&n.pose, x)))
        .fold((0, f64::INFINITY), |b, c| if c.1 < b.1 { c } else { b })
        .0
}

/// Alg. 1's loop from a settled root.
fn grow_rrt(
    problem: &RrtProblem,
    root: Settled,
    clock: Instant,
    on_node: &mut dyn FnMut(&NodeRecord),
) -> Result<Plan, PlanError> {
    let (goal, params) = (problem.goal, problem.params);
    let metric = problem.world.metric();
    let mut rng = derive_rng(problem.seed, &[stream::RRT_SAMPLER]);

    let mut tree = Growth::init(root, clock);
    let mut status = None;
    let mut joined = None;
    if params.satisfied.test(&tree.nodes[0].pose, goal) {
        status = Some(RrtStatus::Solved);
    } else if let Some((graft, j)) = problem
        .graft
        .and_then(|g| Some((g, g.join(&tree.nodes[0].pose)?)))
    {
        let seed = derive_seed(problem.seed, &[stream::RRT_JUNCTION]);
        let state = tree.nodes[0].state.clone();
        if tree.junction_holds(problem, graft, &state, j, seed)? {
            (status, joined) = (Some(RrtStatus::Solved), Some(j));
        }
    }

    while status.is_none() {
        if let Some(limit) = tree.limit_reached(params) {
            status = Some(limit);
            break;
        }
        let k = tree.iterations;
        tree.iterations += 1;

        let Some(x_rand) = random_target(problem, &mut rng) else {
            continue;
        };
        let near = nearest(&tree.nodes, &metric, &x_rand);
        let mut pi = tree.local_plan(problem, near, &x_rand, k)?;
        if pi.is_empty() {
            continue;
        }
        // SATISFIED on every pose of π; cut π at the first that reaches G
        // (or, warm, that joins the previous path).
        if let Some((s, j)) = tree.first_arrival(&pi, problem, k)? {
            pi.truncate(s + 1);
            (status, joined) = (Some(RrtStatus::Solved), j);
        }
        tree.add_node(near, pi, k, |x| metric.error(x, goal), on_node);
    }

    // The path to the node nearest the goal (the satisfying one if solved).
    let status = status.expect("loop ends with a status");
    let best_node = if status == RrtStatus::Solved {
        tree.nodes.len() - 1
    } else {
        nearest(&tree.nodes, &metric, goal)
    };
    let joined = problem.graft.zip(joined);
    let goal_error = match joined {
        // the joined path ends where the old plan reached the goal
        Some((g, _)) => metric.error(&g.path.last().expect("a path").pose, goal),
        None => metric.error(&tree.nodes[best_node].pose, goal),
    };
    Ok(tree.into_plan(status, best_node, goal_error, joined))
}

/// The start pose, then the pose after each push on the edges root → `node`.
fn solution_path(nodes: &[TreeNode], node: usize) -> Vec<PathStep> {
    let mut path = vec![PathStep {
        pose: nodes[0].pose,
        push: None,
        checkpoints: 0,
        planned_from: None,
    }];
    for i in path_to(nodes, node).into_iter().skip(1) {
        for step in &nodes[i].edge {
            path.push(PathStep {
                pose: step.pose,
                push: Some(step.push.clone()),
                checkpoints: step.checkpoints,
                planned_from: None,
            });
        }
    }
    path
}

/// Node indices root → `node`.
pub fn path_to(nodes: &[TreeNode], node: usize) -> Vec<usize> {
    let mut out = vec![node];
    let mut i = node;
    while let Some(p) = nodes[i].parent {
        out.push(p);
        i = p;
    }
    out.reverse();
    out
}
