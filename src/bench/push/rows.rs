//! The push suite's CSV rows: `push_runs.csv` (one per trial) and
//! `push_nodes.csv` (one per RRT node), built from a trial's report.

use super::*;

/// One row of `push_runs.csv`: one trial. Timing columns: `planning_time_s`,
/// `steps_per_s`, `mj_step_share`, `stepping_steps_per_s` (and `threads`, the
/// condition they were measured under).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PushRunRow {
    pub config: String,
    pub trial: usize,
    pub seed: u64,
    pub robot: String,
    /// The executed object pose satisfies the goal (6 cm, 9°) in the perturbed world.
    pub success: bool,
    /// The first plan reached the goal in the planner's own model (the thesis's
    /// §5.4.3 success: planning in simulation, no execution error).
    pub planned_success: bool,
    /// reached | replan_limit | lost_object | engine_error | plan_error: …
    pub status: String,
    /// Status of the first plan: Solved, NodeLimit, IterationLimit, TimeLimit.
    pub first_plan: String,
    /// RRT nodes over all plans (roots included).
    pub nodes: usize,
    /// RRT iterations over all plans.
    pub iterations: usize,
    /// Pushes on the first plan's path.
    pub planned_pushes: usize,
    /// Pushes executed in the real world.
    pub pushes: usize,
    pub replans: usize,
    /// `--replan`: cold (every re-plan a new RRT) or warm (re-plans may join
    /// the last plan's path).
    #[serde(default = "cold")]
    pub replan: String,
    /// Re-plans that joined the previous plan's path (warm only).
    #[serde(default)]
    pub joined: usize,
    /// Executed pushes the tracker chose in place of the plan's own (the plan's
    /// push carried along with the object, or a fresh one; `push::tracking`).
    #[serde(default)]
    pub reselected: usize,
    pub final_trans_err_m: f64,
    pub final_rot_err_deg: f64,
    pub final_rho: f64,
    pub start_trans_err_m: f64,
    pub start_rot_err_deg: f64,
    pub planning_time_s: f64,
    /// Every `mj_step` of planning (all plans), counted by the MuJoCo `Data`s.
    pub sim_steps: usize,
    /// `sim_steps / planning_time_s`: the planner's simulated steps per second
    /// of wall time (compare with `mujoco-testspeed`, see `push_meta.json`).
    pub steps_per_s: f64,
    pub perturb: f64,
    /// `mj_step` calls of executing the plans in the perturbed world (not in
    /// `sim_steps`: execution is not part of `planning_time_s`).
    #[serde(default)]
    pub exec_sim_steps: usize,
    /// Worker threads of the planner.
    #[serde(default)]
    pub threads: usize,
    /// Share of the workers' planning time spent inside `mj_step`:
    /// Σ step time / (threads × planning_time_s).
    #[serde(default)]
    pub mj_step_share: f64,
    /// Steps per second the `mj_step` calls alone ran at, summed over threads
    /// (threads × sim_steps / Σ step time): the planner's ceiling if nothing
    /// but stepping took time; compare with `mujoco-testspeed`.
    #[serde(default)]
    pub stepping_steps_per_s: f64,
}
fn cold() -> String {
    ReplanMode::Cold.name().into()
}

/// One row of `push_nodes.csv`: one new RRT node (plus each plan's root).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PushNodeRow {
    pub config: String,
    pub trial: usize,
    pub seed: u64,
    /// 0 = the first plan, k = the k-th re-plan.
    pub plan: usize,
    pub node: usize,
    pub iteration: usize,
    /// Nodes on the path root → this node (root = 1): the x axis of Figs. 5.1–5.2.
    pub depth: usize,
    /// Whether the node lies on the plan's solution path.
    pub on_path: bool,
    pub trans_err_m: f64,
    pub rot_err_deg: f64,
    pub rho: f64,
    pub elapsed_s: f64,
    pub sim_steps: usize,
}
/// Turns a trial's report (planned on `threads` workers) into its CSV rows.
pub fn rows(
    spec: &TrialSpec,
    setup: &Setup,
    report: &ExecReport,
    threads: usize,
) -> (PushRunRow, Vec<PushNodeRow>) {
    let metric = setup.world.metric();
    let mut nodes = Vec::new();
    for (k, plan) in report.plans.iter().enumerate() {
        let on_path: std::collections::HashSet<usize> =
            path_to(&plan.nodes, plan.best_node).into_iter().collect();
        let root_err = metric.error(&plan.nodes[0].pose, &spec.task.goal);
        nodes.push(PushNodeRow {
            config: spec.config.label.clone(),
            trial: spec.trial,
            seed: spec.seed,
            plan: k,
            node: 0,
            iteration: 0,
            depth: 1,
            on_path: true,
            trans_err_m: root_err.pose.trans,
            rot_err_deg: root_err.pose.rot_deg,
            rho: root_err.rho,
            elapsed_s: 0.0,
            sim_steps: 0,
        });
        for r in &plan.records {
            nodes.push(PushNodeRow {
                config: spec.config.label.clone(),
                trial: spec.trial,
                seed: spec.seed,
                plan: k,
                node: r.node,
                iteration: r.iteration,
                depth: r.depth,
                on_path: on_path.contains(&r.node),
                trans_err_m: r.error.pose.trans,
                rot_err_deg: r.error.pose.rot_deg,
                rho: r.error.rho,
                elapsed_s: r.elapsed,
                sim_steps: r.sim_steps,
            });
        }
    }
    let start_err = metric.error(&spec.task.start, &spec.task.goal);
    let first = report.plans.first();
    let run = PushRunRow {
        config: spec.config.label.clone(),
        trial: spec.trial,
        seed: spec.seed,
        robot: setup.robot.name().into(),
        success: report.reached(),
        planned_success: first.is_some_and(|p| p.is_solved()),
        status: report.status.name().into(),
        first_plan: first.map_or("none".into(), |p| format!("{:?}", p.status)),
        nodes: report.plans.iter().map(|p| p.nodes.len()).sum(),
        iterations: report.plans.iter().map(|p| p.iterations).sum(),
        planned_pushes: first.map_or(0, |p| p.pushes()),
        pushes: report.executed.len(),
        replans: report.replans,
        replan: spec.exec.replan.name().into(),
        joined: report.plans.iter().filter(|p| p.grafted.is_some()).count(),
        reselected: report.reselected,
        final_trans_err_m: report.final_error.pose.trans,
        final_rot_err_deg: report.final_error.pose.rot_deg,
        final_rho: report.final_error.rho,
        start_trans_err_m: start_err.pose.trans,
        start_rot_err_deg: start_err.pose.rot_deg,
        planning_time_s: report.planning_time,
        sim_steps: report.planning_steps,
        steps_per_s: report.planning_steps as f64 / report.planning_time.max(1e-9),
        perturb: spec.perturbation.friction,
        exec_sim_steps: report.execution_steps,
        threads,
        mj_step_share: report.planning_step_time
            / (threads.max(1) as f64 * report.planning_time.max(1e-9)),
        stepping_steps_per_s: (threads.max(1) * report.planning_steps) as f64
            / report.planning_step_time.max(1e-9),
    };
    (run, nodes)
}
/// Canonical order of result rows: configuration as in [`Config::thesis`], then trial.
pub(crate) fn config_rank(label: &str) -> usize {
    Config::thesis()
        .iter()
        .position(|c| c.label == label)
        .unwrap_or(usize::MAX)
}
pub(crate) fn error_row(spec: &TrialSpec, setup: &Setup, msg: &str, threads: usize) -> PushRunRow {
    let e = setup
        .world
        .metric()
        .error(&spec.task.start, &spec.task.goal);
    PushRunRow {
        config: spec.config.label.clone(),
        trial: spec.trial,
        seed: spec.seed,
        robot: setup.robot.name().into(),
        success: false,
        planned_success: false,
        status: format!("plan_error: {}", msg.replace(['\n', ','], " ")),
        first_plan: "none".into(),
        nodes: 0,
        iterations: 0,
        planned_pushes: 0,
        pushes: 0,
        replans: 0,
        replan: spec.exec.replan.name().into(),
        joined: 0,
        reselected: 0,
        final_trans_err_m: e.pose.trans,
        final_rot_err_deg: e.pose.rot_deg,
        final_rho: e.rho,
        start_trans_err_m: e.pose.trans,
        start_rot_err_deg: e.pose.rot_deg,
        planning_time_s: 0.0,
        sim_steps: 0,
        steps_per_s: 0.0,
        perturb: spec.perturbation.friction,
        exec_sim_steps: 0,
        threads,
        mj_step_share: 0.0,
        stepping_steps_per_s: 0.0,
    }
}

/// One row of `push_tasks.csv`: the task of one trial index, as resting
/// poses (x, y in m; yaw in degrees about the vertical; resting class a, b or
/// v) and their separation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PushTaskRow {
    pub trial: usize,
    pub task: String,
    pub start_x: f64,
    pub start_y: f64,
    pub start_yaw_deg: f64,
    pub start_class: char,
    pub goal_x: f64,
    pub goal_y: f64,
    pub goal_yaw_deg: f64,
    pub goal_class: char,
    pub trans_m: f64,
    pub rot_deg: f64,
}

impl PushTaskRow {
    pub fn new(trial: usize, task: String, t: &Task) -> PushTaskRow {
        let (start_class, start_yaw_deg) = task_set::class_and_yaw(&t.start);
        let (goal_class, goal_yaw_deg) = task_set::class_and_yaw(&t.goal);
        let (trans_m, rot_deg) = t.separation();
        PushTaskRow {
            trial,
            task,
            start_x: t.start.translation.x,
            start_y: t.start.translation.y,
            start_yaw_deg,
            start_class,
            goal_x: t.goal.translation.x,
            goal_y: t.goal.translation.y,
            goal_yaw_deg,
            goal_class,
            trans_m,
            rot_deg,
        }
    }
}
