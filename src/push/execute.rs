//! Executing a push plan in a "real" world whose physics differ from the
//! planner's model, with re-planning (thesis §5.3, §1.4.1: "if the observed
//! object pose at a node deviates from the planned one, re-plan").
//!
//! In simulation both worlds are MuJoCo; the real one is the same scene with
//! the polyflap's friction and mass scaled by a [`Perturbation`], so the
//! planner's predictions are only approximately right. A push is executed
//! open loop, as a robot replays a planned motion: a fingertip line for a
//! fixed number of Δt steps, then the finger withdraws, the object settles
//! and its pose is observed. Which push is executed towards the next node is
//! decided by the tracker ([`track`]): from the observed state it compares,
//! in the planner's model, the plan's own push, that push carried along with
//! the object, and N fresh candidates, and takes the one predicted to land
//! nearest the node. When the worlds agree that is always the plan's own push.
//!
//! Every (re-)plan is rooted at the executing world's observed MuJoCo state
//! (the object at rest where it lies, the pusher parked), so with no
//! perturbation the execution reproduces the plan exactly: pushes are
//! sensitive enough that re-settling the observed pose in the planner's model
//! gave 6 mm / 2° deviations after a few pushes even with identical physics.
//! If the observed pose still misses a node by more than
//! [`ExecParams::deviation`] after [`ExecParams::corrections`] re-selected
//! pushes, if the model predicts no push that lands within that deviation of
//! the node, or if the goal is not reached at the path's end (after the same
//! corrections towards the goal itself), the planner is run again from the
//! observed state. The object is lost only when a push leaves it outside the
//! pusher's reach ([`PushWorld::reach`]), which is wider than the workspace
//! the planner keeps its nodes in, so an executed push that lands a little
//! off a node near the workspace's edge is re-planned from.

use std::time::Instant;

use nalgebra::Isometry3;

use crate::geometry::{GoalError, Satisfied};
use crate::mujoco::{Data, MjError, State};

use crate::planner_status::PlannerStatus;
use crate::push::params::{PushParams, RrtParams};
use crate::push::pusher::Pusher;
use crate::push::rrt::{
    build_rrt_from_state, settle_at, Graft, NodeRecord, PathStep, Plan, PlanError, RrtProblem,
    Settled,
};
use crate::push::simulate::{simulate_push, AimedPush, SimStatus, StopRule};
use crate::push::tracking::{track, PlannedPush};
use crate::push::world::PushWorld;

pub use crate::push::perturbation::{perturbed_world, Perturbation};
pub use crate::push::rrt::ReplanMode;
use crate::seed::{derive_seed, stream};

/// Tunables of execution with re-planning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecParams {
    /// Re-plan when the observed pose misses the planned node by more than this.
    /// Default 3 cm / 9°: half the goal's translational tolerance and its full
    /// rotational one, so a deviation this large would likely cost the goal.
    pub deviation: Satisfied,
    /// Give up after this many re-plans. Default 10: before tracking, with a
    /// 10 % perturbation, the N = 8 trials that reached the goal needed 6–7
    /// (bench seed 1, trials 0–4, `examples/push_exec_study.rs`), so 5 gave up
    /// on every one of them; with tracking they need 2–6 (`results/push_full`).
    pub max_replans: usize,
    /// Pushes re-selected towards a node the world missed (or, after the path,
    /// towards the goal) before a whole new RRT is built ([`track`]). Default
    /// 2: one correction and one more try cost 2 × (N + 2) simulated pushes, a
    /// few RRT iterations' worth, against hundreds for a re-plan.
    pub corrections: usize,
    /// A cap on the RRT nodes of all plans of the trial together (`None`: each
    /// plan is capped by ζ1 and `max_iterations` alone). Each re-plan may add
    /// at most what is left; the trial ends `node_limit` when nothing is.
    pub max_total_nodes: Option<usize>,
    /// A wall-time budget for the whole trial, planning and executing
    /// (`None`: unbounded). Each plan gets what is left as its `max_time`;
    /// the trial ends `time_limit` when nothing is. Results then depend on the
    /// machine's speed.
    pub time_limit: Option<std::time::Duration>,
    /// How a re-plan starts: from an empty tree (`Cold`, the thesis's
    /// re-planning) or joining the last plan that reached the goal (`Warm`,
    /// [`Graft`]).
    pub replan: ReplanMode,
}

impl ExecParams {
    /// What the trial's caps leave for its next plan after `plans`, started
    /// at `clock`, or the status that ends the trial when nothing is left.
    fn left(&self, plans: &[Plan], clock: Instant) -> Result<Budget, ExecStatus> {
        let built: usize = plans.iter().map(|p| p.nodes.len()).sum();
        let nodes = self.max_total_nodes.map(|cap| cap.saturating_sub(built));
        if nodes.is_some_and(|l| l < 2) {
            return Err(ExecStatus::NodeLimit);
        }
        let time = self.time_limit.map(|t| t.saturating_sub(clock.elapsed()));
        if time.is_some_and(|t| t.is_zero()) {
            return Err(ExecStatus::TimeLimit);
        }
        Ok(Budget { nodes, time })
    }
}

impl Default for ExecParams {
    fn default() -> Self {
        ExecParams {
            deviation: Satisfied {
                trans: 0.03,
                rot_deg: 9.0,
            },
            max_replans: 10,
            corrections: 2,
            max_total_nodes: None,
            time_limit: None,
            replan: ReplanMode::Cold,
        }
    }
}

/// Why execution stopped following a plan and planned again.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplanReason {
    /// The plan had no push to execute.
    NothingToExecute,
    /// After the plan's push and every correction the object is still this
    /// far from the node it was pushed towards (m, degrees).
    MissedNode { trans: f64, rot_deg: f64 },
    /// The planner's model finds no push that brings the object nearer to the node.
    NoPushNearer,
    /// The best push the model finds would, by its own prediction, miss the node.
    PredictedMiss,
}

impl std::fmt::Display for ReplanReason {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            ReplanReason::NothingToExecute => f.write_str("the plan had no push to execute"),
            ReplanReason::MissedNode { trans, rot_deg } => write!(
                f,
                "the object ended {:.1} cm / {rot_deg:.1}° from the node after every correction",
                trans * 100.0
            ),
            ReplanReason::NoPushNearer => f.write_str("the model found no push nearer to the node"),
            ReplanReason::PredictedMiss => {
                f.write_str("the model predicted the best push would miss the node")
            }
        }
    }
}

/// How a trial ended.
#[derive(Debug, Clone, PartialEq)]
pub enum ExecStatus {
    /// The observed object pose satisfies the goal.
    Reached,
    /// The goal was not reached within `max_replans` re-plans.
    ReplanLimit,
    /// The object left the pusher's reach or the table in the real world.
    LostObject,
    /// MuJoCo failed in the real world.
    Engine(MjError),
    /// [`ExecParams::max_total_nodes`] RRT nodes were built over all plans.
    NodeLimit,
    /// [`ExecParams::time_limit`] passed.
    TimeLimit,
}

impl ExecStatus {
    pub fn name(&self) -> &'static str {
        match self {
            ExecStatus::Reached => "reached",
            ExecStatus::ReplanLimit => "replan_limit",
            ExecStatus::LostObject => "lost_object",
            ExecStatus::Engine(_) => "engine_error",
            ExecStatus::NodeLimit => "node_limit",
            ExecStatus::TimeLimit => "time_limit",
        }
    }
}

/// One executed push: where the plan said the object would go and where it went.
#[derive(Debug, Clone)]
pub struct ExecutedPush {
    /// Index of the plan (0 = the first, 1.. = re-plans) this push came from.
    pub plan: usize,
    /// The node the push aimed at (the goal itself for a push after the last node).
    pub planned: Isometry3<f64>,
    /// Where the planner's model said the executed push would leave the object.
    pub predicted: Isometry3<f64>,
    pub observed: Isometry3<f64>,
    /// True when the tracker chose another push (the plan's own carried along
    /// with the object, or a fresh one) over the plan's own (tracking.rs).
    pub reselected: bool,
    pub push: crate::push::actions::Push,
    pub finger_path: Vec<nalgebra::Vector3<f64>>,
}

/// Everything a trial produced.
#[derive(Debug, Clone)]
pub struct ExecReport {
    pub status: ExecStatus,
    /// The plans, in order (the first, then one per re-plan).
    pub plans: Vec<Plan>,
    pub executed: Vec<ExecutedPush>,
    pub start: Isometry3<f64>,
    pub final_pose: Isometry3<f64>,
    pub final_error: GoalError,
    pub replans: usize,
    /// Why each re-plan happened, in order.
    pub replan_reasons: Vec<ReplanReason>,
    /// Executed pushes the tracker re-selected instead of the plan's own.
    pub reselected: usize,
    /// Planning wall time over all plans (s).
    pub planning_time: f64,
    /// MuJoCo steps of planning (all plans; the steps `planning_time` paid for).
    pub planning_steps: usize,
    /// Wall time inside those steps' `mj_step` calls, summed over workers (s).
    pub planning_step_time: f64,
    /// MuJoCo steps of executing the plans in the real world, its settling at
    /// the start included (not timed).
    pub execution_steps: usize,
}

impl ExecReport {
    pub fn reached(&self) -> bool {
        self.status == ExecStatus::Reached
    }
}

/// Plans from `trial.start` to `trial.goal` in `trial.world`, executes in
/// `trial.real`, and re-plans from the observed pose when the world disagrees
/// with the prediction. `on_node(plan_index, record)` sees every new RRT node.
pub fn plan_and_execute(
    trial: &ExecTrial,
    on_node: &mut dyn FnMut(usize, &NodeRecord),
) -> Result<ExecReport, PlanError> {
    let ExecTrial {
        world,
        real,
        pusher,
        start,
        goal,
        push_params,
        rrt_params,
        exec,
        ..
    } = *trial;
    let metric = world.metric();
    let clock = Instant::now();
    let settled = settle_at(real, pusher, start, push_params)?;
    let start_pose = settled.pose;
    let mut run = Execution::new(settled, Data::new(real.model.clone())?);
    let mut plans: Vec<Plan> = Vec::new();

    let status = 'trial: loop {
        if rrt_params.satisfied.test(&run.observed, goal) {
            break ExecStatus::Reached;
        }
        if plans.len() > exec.max_replans {
            break ExecStatus::ReplanLimit;
        }
        let left = match exec.left(&plans, clock) {
            Ok(left) => left,
            Err(status) => break status,
        };
        let k = plans.len();
        let graft = match exec.replan {
            ReplanMode::Cold => None,
            ReplanMode::Warm => plans.last().filter(|p| p.is_solved()).map(|p| Graft {
                path: p.path.clone(),
                first: run.aimed,
                tolerance: exec.deviation,
            }),
        };
        let plan = run.replan(trial, k, left, graft.as_ref(), on_node)?;
        let solved = plan.status.exact();
        let has_pushes = plan.path.len() > 1;
        plans.push(plan);
        if !has_pushes && !solved {
            // nothing to execute: try again with the next seed
            run.replan_reasons.push(ReplanReason::NothingToExecute);
            continue;
        }
        for (i, (target, planned)) in targets(&plans[k].path, goal).into_iter().enumerate() {
            run.aimed = i + 1; // the path step `target` is (the path's length for the goal)
            match run.reach(trial, k, &target, planned)? {
                Next::Target => {}
                Next::Replan(why) => {
                    run.replan_reasons.push(why);
                    continue 'trial;
                }
                Next::End(status) => break 'trial status,
            }
        }
    };
    Ok(ExecReport {
        status,
        replans: plans.len().saturating_sub(1),
        // a trial ended by a cap may have left its last plan without re-planning
        replan_reasons: run
            .replan_reasons
            .drain(..)
            .take(plans.len().saturating_sub(1))
            .collect(),
        reselected: run.reselected,
        plans,
        executed: run.executed,
        start: start_pose,
        final_pose: run.observed,
        final_error: metric.error(&run.observed, goal),
        planning_time: run.planning_time,
        planning_steps: run.planning_steps,
        planning_step_time: run.planning_step_time,
        execution_steps: run.execution_steps,
    })
}

/// What one [`plan_and_execute`] trial plans in, executes in, starts from and
/// aims at, with its tunables.
#[derive(Clone, Copy)]
pub struct ExecTrial<'a> {
    /// The world the planner's model simulates.
    pub world: &'a PushWorld,
    /// The world the pushes are executed in.
    pub real: &'a PushWorld,
    pub pusher: &'a dyn Pusher,
    /// The object's pose to settle at before the first plan.
    pub start: &'a Isometry3<f64>,
    pub goal: &'a Isometry3<f64>,
    pub push_params: &'a PushParams,
    pub rrt_params: &'a RrtParams,
    pub exec: &'a ExecParams,
    /// Seeds the plans (plan k uses a seed derived from it).
    pub seed: u64,
}

/// What is left of a trial's budget for its next plan (`None`: no cap).
#[derive(Clone, Copy)]
struct Budget {
    nodes: Option<usize>,
    time: Option<std::time::Duration>,
}

/// What comes after executing towards a target.
enum Next {
    /// On track: the next target.
    Target,
    /// The world disagrees with the plan: re-plan from the observed state.
    Replan(ReplanReason),
    /// The trial is over.
    End(ExecStatus),
}

/// The executing world's state and the trial's tallies.
struct Execution {
    state: State,
    observed: Isometry3<f64>,
    data: Data,
    executed: Vec<ExecutedPush>,
    planning_steps: usize,
    execution_steps: usize,
    planning_time: f64,
    planning_step_time: f64,
    reselected: usize,
    replan_reasons: Vec<ReplanReason>,
    /// The step of the current plan's path being pushed towards.
    aimed: usize,
}

impl Execution {
    fn new(settled: Settled, data: Data) -> Execution {
        Execution {
            state: settled.state,
            observed: settled.pose,
            data,
            executed: Vec::new(),
            // The real world's settling at the start is part of executing.
            planning_steps: 0,
            execution_steps: settled.steps,
            planning_time: 0.0,
            planning_step_time: 0.0,
            reselected: 0,
            replan_reasons: Vec::new(),
            aimed: 0,
        }
    }

    /// Plan `k` from the observed state (a fresh, seed-derived RRT per
    /// re-plan, joining `graft` if given), within what is left of the
    /// trial's budget.
    fn replan(
        &mut self,
        trial: &ExecTrial,
        k: usize,
        left: Budget,
        graft: Option<&Graft>,
        on_node: &mut dyn FnMut(usize, &NodeRecord),
    ) -> Result<Plan, PlanError> {
        let base = trial.rrt_params;
        let capped;
        let params = if left.nodes.is_some_and(|n| n < base.zeta1)
            || left
                .time
                .is_some_and(|t| base.max_time.map_or(true, |m| t < m))
        {
            capped = RrtParams {
                zeta1: left.nodes.map_or(base.zeta1, |n| n.min(base.zeta1)),
                max_time: left.time.map_or(base.max_time, |t| {
                    Some(base.max_time.map_or(t, |m| m.min(t)))
                }),
                ..base.clone()
            };
            &capped
        } else {
            base
        };
        let problem = RrtProblem {
            world: trial.world,
            pusher: trial.pusher,
            goal: trial.goal,
            push_params: trial.push_params,
            params,
            seed: derive_seed(trial.seed, &[stream::EXEC_TRACK, k as u64]),
            graft,
        };
        // The root is the world's observed state itself (the object at rest
        // where it lies, the pusher parked), not the pose settled afresh.
        let plan = build_rrt_from_state(&problem, &self.state, &mut |r| on_node(k, r))?;
        self.planning_time += plan.elapsed;
        self.planning_steps += plan.sim_steps;
        self.planning_step_time += plan.step_time;
        Ok(plan)
    }

    /// Pushes of plan `k` towards `target`: the planned one first, then up to
    /// [`ExecParams::corrections`] re-selected ones while the world misses it.
    fn reach(
        &mut self,
        trial: &ExecTrial,
        k: usize,
        target: &Isometry3<f64>,
        planned: Option<PlannedPush>,
    ) -> Result<Next, PlanError> {
        let mut attempt = 0;
        loop {
            if let Some(next) = self.push_towards(trial, k, target, planned, attempt)? {
                return Ok(next);
            }
            if trial.rrt_params.satisfied.test(&self.observed, trial.goal) {
                return Ok(Next::End(ExecStatus::Reached));
            }
            if trial.exec.deviation.test(&self.observed, target) {
                return Ok(Next::Target); // on track: the next node
            }
            attempt += 1;
            if attempt > trial.exec.corrections {
                // the world still disagrees: re-plan from here
                let e = crate::geometry::PoseError::between(&self.observed, target);
                return Ok(Next::Replan(ReplanReason::MissedNode {
                    trans: e.trans,
                    rot_deg: e.rot_deg,
                }));
            }
        }
    }

    /// One push chosen by the tracker (offered the plan's own push `planned`
    /// on the first attempt only) and executed in the real world; `Some` when
    /// it ends the tracking of `target` before the pose is judged.
    fn push_towards(
        &mut self,
        trial: &ExecTrial,
        k: usize,
        target: &Isometry3<f64>,
        planned: Option<PlannedPush>,
        attempt: usize,
    ) -> Result<Option<Next>, PlanError> {
        let j = self.executed.len() as u64;
        let t0 = Instant::now();
        let choice = track(
            trial.world,
            trial.pusher,
            &self.state,
            target,
            if attempt == 0 { planned } else { None },
            trial.push_params,
            derive_seed(
                trial.seed,
                &[stream::EXEC_CORRECT, k as u64, j, attempt as u64],
            ),
        )?;
        self.planning_time += t0.elapsed().as_secs_f64();
        let Some(choice) = choice else {
            return Ok(Some(Next::Replan(ReplanReason::NoPushNearer)));
        };
        // A node the model itself says will be missed is re-planned
        // from here rather than pushed towards (towards the goal, any
        // predicted gain is worth a push).
        if planned.is_some() && !trial.exec.deviation.test(&choice.predicted, target) {
            return Ok(Some(Next::Replan(ReplanReason::PredictedMiss)));
        }
        self.planning_steps += choice.sim_steps;
        self.planning_step_time += choice.step_time.as_secs_f64();
        self.reselected += (!choice.planned) as usize;
        let aimed = AimedPush {
            push: &choice.push,
            x_rand: &choice.predicted,
            stop: StopRule::After(choice.checkpoints),
        };
        let out = simulate_push(
            trial.real,
            trial.pusher,
            &mut self.data,
            &self.state,
            &aimed,
            trial.push_params,
        );
        self.execution_steps += out.steps;
        match &out.status {
            SimStatus::Engine(e) => return Ok(Some(Next::End(ExecStatus::Engine(e.clone())))),
            SimStatus::Fell | SimStatus::OutsideEnvelope => {
                self.observed = out.pose;
                return Ok(Some(Next::End(ExecStatus::LostObject)));
            }
            // A push that did nothing or did not settle leaves the state as it was.
            SimStatus::NoEffect | SimStatus::Unsettled | SimStatus::Moved => {}
        }
        self.state = out.state.clone();
        self.observed = out.pose;
        self.executed.push(ExecutedPush {
            plan: k,
            planned: *target,
            predicted: choice.predicted,
            observed: self.observed,
            reselected: !choice.planned,
            push: choice.push,
            finger_path: out.finger_path,
        });
        Ok(None)
    }
}

/// The nodes to execute towards, each with the plan's own push and the node
/// it was planned from (consecutive path steps), then the goal itself
/// (tracking.rs).
fn targets<'p>(
    path: &'p [PathStep],
    goal: &Isometry3<f64>,
) -> Vec<(Isometry3<f64>, Option<PlannedPush<'p>>)> {
    let mut targets: Vec<(Isometry3<f64>, Option<PlannedPush>)> = path
        .windows(2)
        .map(|w| {
            let push = w[1]
                .push
                .as_ref()
                .expect("every path step after the start has a push");
            let planned = PlannedPush {
                push,
                checkpoints: w[1].checkpoints,
                parent: w[1].planned_from.unwrap_or(w[0].pose),
            };
            (w[1].pose, Some(planned))
        })
        .collect();
    // Also after a path that ended short of the goal (an iteration-capped
    // plan's best node is often a few millimetres outside the tolerance).
    targets.push((*goal, None));
    targets
}
