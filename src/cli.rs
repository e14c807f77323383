//! Command-line interface (clap derive only; the work is done in `app`).

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

use crate::grasp::planning::first_contact::ApproachChoice;
use crate::push::task_set::TaskSet;
use crate::push::ReplanMode;

/// Planning Simultaneous Perception and Manipulation — benchmarks on MuJoCo 2.2.
#[derive(Debug, Parser)]
#[command(name = "spamplan", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Load an MJCF scene, print its sizes, simulate one second and report steps/s.
    Scene(SceneArgs),
    /// Run the benchmark suites and write CSV + PNG charts (the main job).
    Bench(BenchArgs),
    /// Plan and execute one push trial (thesis Ch. 5) and draw its solution.
    Push(PushArgs),
    /// Redraw every chart in a results directory from its CSVs alone.
    Plot(PlotArgs),
    /// Combine the outputs of `bench --shard i/n` runs into one results set.
    Merge(MergeArgs),
    /// Perceive an object, plan one reach-to-grasp trajectory (thesis Ch. 6-7) and draw it.
    Plan(PlanArgs),
    /// Run one grasp trial (thesis Ch. 6-7): perceive, then each strategy plans, executes, updates the belief on contact, re-plans and lifts.
    Grasp(GraspArgs),
    /// Perceive one object in the grasp world (thesis §6.3.2, §7.3.1, §7.4.2): random views → belief → estimate.
    Perceive(PerceiveArgs),
    /// Tools for your own objects (an MJCF file and its NAME.grasp.toml).
    #[command(subcommand)]
    Object(ObjectCommand),
}

/// `spamplan object …`.
#[derive(Debug, Subcommand)]
pub enum ObjectCommand {
    /// Validate an object and its grasp file and measure them in the grasp world: home-pose collisions and reachability over the placement region, link clearances and contacts at the target grasp, size against the hand.
    Check(ObjectCheckArgs),
    /// Search a target grasp in MuJoCo and write NAME.grasp.toml beside NAME.xml (or --out): candidates from the model cloud's top surface, the hand closed on each, the best lift-tested from the home pose (src/grasp/synthesis).
    Grasp(ObjectGraspArgs),
}

#[derive(Debug, clap::Args)]
pub struct ObjectGraspArgs {
    /// Object: a name in mjcf/objects or a path to NAME.xml.
    pub object: String,
    /// Seed of the lift tests' placements and perturbations.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Wall-clock budget (s): past it the search stops starting new stages.
    #[arg(long, default_value_t = 300.0)]
    pub budget: f64,
    /// Where to write the grasp file (default: NAME.grasp.toml beside NAME.xml).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing grasp file.
    #[arg(long)]
    pub force: bool,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct ObjectCheckArgs {
    /// Object: a name in mjcf/objects or a path to NAME.xml with NAME.grasp.toml beside it.
    pub object: String,
    /// Directory for check_OBJECT.png (the hand at the target grasp).
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// Results directory (as written by `bench`).
    pub dir: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where the merged results go.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct PlanArgs {
    /// Object name under mjcf/objects (jug, coke_bottle, stapler, spray_bottle) or a path to NAME.xml.
    #[arg(long, default_value = "jug")]
    pub object: String,
    /// Random query views merged into the query cloud (thesis: 1, 3, 5 or 7);
    /// 0 = the true pose (perfect perception), as in `grasp`.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(0..=7), allow_hyphen_values = true)]
    pub views: u32,
    /// Seed of the placement, perception and planner.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Use the information-gain cost (IR3ne, eq. 6.6) instead of the plain one (eq. 6.5).
    #[arg(long)]
    pub ig: bool,
    /// Directory for plan_OBJECT_SEED.png.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
}

#[derive(Debug, clap::Args)]
pub struct GraspArgs {
    /// Object name under mjcf/objects (jug, coke_bottle, stapler, spray_bottle) or a path to NAME.xml.
    #[arg(long, default_value = "jug")]
    pub object: String,
    /// Random query views merged into the query cloud (1-7); 0 = the true pose is known (one correct particle).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(0..=7), allow_hyphen_values = true)]
    pub views: u32,
    /// Camera-to-robot calibration error: median translational pose error in cm (0-20; 0 = exact).
    #[arg(long, default_value_t = 0.0, value_parser = pose_error_cm, allow_hyphen_values = true)]
    pub pose_error: f64,
    /// Calibration draws composed with each fitted particle (1-16): the belief holds this many times 500 particles (no effect at --pose-error 0).
    #[arg(long, default_value_t = 1, value_parser = belief_draws, allow_hyphen_values = true)]
    pub belief_draws: usize,
    /// Pose estimator behind every estimate and hypothesis set.
    #[arg(long, value_enum, default_value_t = EstimatorName::Cluster)]
    pub estimator: EstimatorName,
    /// elementary, mycroft, ir3ne, a comma-separated list, or all.
    #[arg(long, default_value = "all")]
    pub strategy: String,
    /// Seed of the placement, perception, belief updates and planner.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Iterations (plan + execution) before a trial counts as a failure.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..), allow_hyphen_values = true)]
    pub max_iterations: u32,
    /// Where re-planning starts after a contact: current (Ch. 7, MYCROFT/IR3ne) or safe (Ch. 6, ReGrasp: withdraw to the start first).
    #[arg(long, default_value = "current")]
    pub replan_from: String,
    #[command(flatten)]
    pub terminal: TerminalArgs,
    #[command(flatten)]
    pub sensing: SensingArgs,
    /// Glue the object to the table (the Chapter 6 assumption that touching does not move it).
    #[arg(long)]
    pub glued: bool,
    /// Directory for the per-iteration pictures grasp_OBJECT_SEED_STRATEGY_itN.png.
    #[arg(long, default_value = "results/grasp_trial")]
    pub out: PathBuf,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
}

/// A pose estimator (`perceive`, `grasp`, `bench --suite grasp`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EstimatorName {
    /// Mean-shift on the particles (§6.3.2).
    Meanshift,
    /// Mean-shift + hierarchical clustering (§7.3.1).
    Cluster,
}

#[derive(Debug, clap::Args)]
pub struct PerceiveArgs {
    /// Object: a name in mjcf/objects (jug, coke_bottle, stapler, spray_bottle) or a path to NAME.xml with NAME.grasp.toml beside it.
    #[arg(long)]
    pub object: String,
    /// Random views merged into the query (of the 7-view layout).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=7), allow_hyphen_values = true)]
    pub views: u32,
    /// Camera-to-robot calibration error: median translational pose error in cm (0-20; 0 = exact).
    #[arg(long, default_value_t = 0.0, value_parser = pose_error_cm, allow_hyphen_values = true)]
    pub pose_error: f64,
    /// Calibration draws composed with each fitted particle (1-16): the belief holds this many times --particles particles (no effect at --pose-error 0).
    #[arg(long, default_value_t = 1, value_parser = belief_draws, allow_hyphen_values = true)]
    pub belief_draws: usize,
    /// Seed of the trial (placement, views, depth noise, belief).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Pose estimator.
    #[arg(long, value_enum, default_value_t = EstimatorName::Cluster)]
    pub estimator: EstimatorName,
    /// Particles in the belief.
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u32).range(1..=1_000_000), allow_hyphen_values = true)]
    pub particles: u32,
    /// Also write model/query/aligned/top-particle PLY files into this directory.
    #[arg(long)]
    pub ply: Option<PathBuf>,
    /// Directory for perceive.png.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
}

/// Which robot pushes the polyflap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RobotName {
    /// The five-axis Katana-like arm with a single finger (mjcf/push/katana_polyflap.xml).
    Katana,
    /// The Cartesian slide-joint fingertip (mjcf/push/finger_polyflap.xml).
    Finger,
}

#[derive(Debug, clap::Args)]
pub struct PushArgs {
    /// N: random pushes tried per local-planner iteration (thesis: 4, 8, 12).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=256), allow_hyphen_values = true)]
    pub n: u32,
    /// Seed of the trial (task, planner and execution).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Start pose "x,y,yaw_deg[,a|b|v]" (m, m, degrees; resting on flange a, b or the V); random from the seed if absent.
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Goal pose, same format as --start; random from the seed if absent.
    #[arg(long, allow_hyphen_values = true)]
    pub goal: Option<String>,
    /// The naive RRT baseline (one push per extension, ζ2 = 1).
    #[arg(long)]
    pub naive: bool,
    /// The thesis's Fig. 5.3 task: goal 28 cm and 90° from the start, a tip-over on the way.
    #[arg(long, conflicts_with_all = ["start", "goal"])]
    pub thesis_example: bool,
    /// A task of the hard set by name (bench --tasks hard): yaw90_in_place, yaw180_in_place, flip_a_to_b_in_place, flip_b_to_a_in_place, a_to_v, v_to_b_turned, flip_across, outer_arc, outer_to_inner, edge_yaw90.
    #[arg(long, conflicts_with_all = ["start", "goal", "thesis_example"])]
    pub task: Option<String>,
    /// Relative change of the executing world's object friction and mass (0.1 = +10 %).
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true, value_parser = perturbation)]
    pub perturb: f64,
    /// Robot.
    #[arg(long, value_enum, default_value_t = RobotName::Katana)]
    pub robot: RobotName,
    /// ζ1: node limit of the RRT (thesis: 2000).
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u32).range(2..), allow_hyphen_values = true)]
    pub max_nodes: u32,
    /// Cap on RRT iterations per plan.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..), allow_hyphen_values = true)]
    pub max_iterations: u32,
    /// Cap on the RRT nodes of all plans of the trial together (status node_limit when hit).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..), allow_hyphen_values = true)]
    pub max_total_nodes: Option<u32>,
    /// Wall-time budget of the whole trial in seconds, planning and executing
    /// (status time_limit when hit; results then depend on the machine's speed).
    #[arg(long, value_parser = seconds_budget, allow_hyphen_values = true)]
    pub time_limit: Option<f64>,
    /// How a re-plan starts: cold (a new RRT, the thesis's re-planning) or warm (a new RRT that may join the last plan's path).
    #[arg(long, default_value = "cold", value_parser = replan_mode)]
    pub replan: ReplanMode,
    /// Worker threads for the candidate pushes (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024), allow_hyphen_values = true)]
    pub threads: Option<u32>,
    /// Directory for push_trial_nodes.csv and push_trial.png.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
}

fn replan_mode(s: &str) -> Result<ReplanMode, String> {
    s.parse()
}

fn task_set_name(s: &str) -> Result<TaskSet, String> {
    s.parse()
}

/// The grasp loop's terminal condition (§7.3.6), as `grasp` and `bench` take it.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct TerminalArgs {
    /// The terminal check of §7.3.6 at this tolerance (mm): a closing whose fingers disagree with the estimate is an observation and the robot re-plans (off when omitted).
    #[arg(long, value_parser = grasp_check_mm, allow_hyphen_values = true)]
    pub grasp_check: Option<f64>,
    /// Lift whenever the thumb and a finger hold, without the terminal finger test of §7.3.6 (by default a closing that misses a finger the target grasp holds the object with is an observation and the robot re-plans).
    #[arg(long)]
    pub no_holding_check: bool,
    /// A contact on the approach with the wrist already within the grasp tolerance (2 cm, 10°) of the planned grasp does not stop the motion: the hand closes there and the terminal tests judge it (by default every contact before the closing stops the approach and the robot re-plans, thesis Alg. 5; §6.3.4 names this case as the limitation).
    #[arg(long)]
    pub close_near_grasp: bool,
    /// After an approach stopped on a contact the belief had predicted alike over its poses (the update kept at least 90 % of the particles' effective sample size, so the estimate hardly moved), the next approach lets contacts pass: the hand goes on, closes, and the terminal tests judge it (off by default: every contact re-plans, thesis Alg. 5).
    #[arg(long)]
    pub pass_explained_contacts: bool,
    /// A closing that passes the finger test also updates the belief, and the robot lifts only if the updated estimate stays within the grasp tolerance (2 cm, 10°) of the one the grasp was planned for; otherwise it re-plans (off by default).
    #[arg(long)]
    pub confirm_grasp: bool,
}

/// The contact model of the belief update and of the information-gain
/// cost, as `grasp` and `bench` take it.
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct SensingArgs {
    /// The contact model of the belief update and of the information-gain cost: links (each finger's links, fitted to the simulated torque detector: η = 0.75, λ = 500 /m, d_max = 1 cm; examples/contact_model_fit.rs) or fingertip (§6.4.1: each fingertip pad's distance and facing, λ = 200 /m, d_max = 3 cm).
    #[arg(long, value_enum, default_value_t = ContactModelName::Links)]
    pub contact_model: ContactModelName,
    /// The information-gain cost's contact model alone, when it should differ from --contact-model's (an ablation).
    #[arg(long, value_enum)]
    pub ig_model: Option<ContactModelName>,
    /// How IR3ne chooses its approach: cost (the A* cost of eq. 6.6, the thesis's planner) or first-contact (the approaches, or the direct guarded move when re-planning, whose predicted first contact differs most between the planning hypotheses; Hsiao, Kaelbling & Lozano-Pérez 2010).
    #[arg(long, default_value = "cost", value_parser = ApproachChoice::parse)]
    pub approach_choice: ApproachChoice,
    /// MYCROFT and IR3ne may first close the hand away from the target grasp, where the belief's poses disagree most about which links the closing would touch and more than at the grasp itself (the target grasp shifted 3, 6 or 9 cm along the object's x or y), update the belief and back off: up to 2 probing closings per run, CSV end `probe` (off by default).
    #[arg(long)]
    pub probe: bool,
    /// Resample-move sweeps after each contact update, 0-20 (belief::moves): every particle takes Metropolis–Hastings steps against the perception prior times every reading so far; 0 is the sequential filter with its jitter kernel.
    #[arg(long, default_value_t = crate::grasp::strategy::DEFAULT_MOVES, value_parser = move_sweeps, allow_hyphen_values = true)]
    pub moves: usize,
}

/// `--moves K`: resample-move sweeps per update, 0-20.
fn move_sweeps(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(k) if k <= 20 => Ok(k),
        _ => Err(format!("'{s}' must be a whole number of sweeps in 0-20")),
    }
}

/// `--contact-model`, `--ig-model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ContactModelName {
    Fingertip,
    Links,
}

/// `--grasp-check MM`: a tolerance in (0, 100] millimetres.
fn grasp_check_mm(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v > 0.0 && v <= 100.0 {
        Ok(v)
    } else {
        Err(format!("'{s}' must lie in (0, 100] mm"))
    }
}

fn perturbation(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v > -1.0 && v < 10.0 {
        Ok(v)
    } else {
        Err(format!("'{s}' must lie in (-1, 10)"))
    }
}

#[derive(Debug, clap::Args)]
pub struct SceneArgs {
    /// The MJCF file to load.
    pub file: PathBuf,
    /// Simulated seconds to step.
    #[arg(long, default_value_t = 1.0, value_parser = positive_f64, allow_hyphen_values = true)]
    pub seconds: f64,
}

/// Which benchmark suite(s) to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SuiteName {
    /// Simulated steps per second of every world scene under mjcf/, on 1 and on all threads.
    Physics,
    /// The push planner sweep over N ∈ {4, 8, 12} and the naive RRT (thesis §5.4.3, Figs. 5.1–5.2).
    Push,
    /// The grasp sweep: objects × {1, 3, 5, 7} views × trials × ELEMENTARY, MYCROFT, IR3ne (thesis §7.4.2, Figs. 7.9–7.12).
    Grasp,
    /// Every suite (physics, push, grasp).
    All,
}

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Suite to run.
    #[arg(long, value_enum, default_value_t = SuiteName::All)]
    pub suite: SuiteName,
    /// Output directory for CSV and PNG files.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Worker threads for the parallel runs (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024), allow_hyphen_values = true)]
    pub threads: Option<u32>,
    /// Seed of every random source in the run.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true)]
    pub seed: u64,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
    /// A short run (fewer steps/trials) for CI and smoke tests.
    #[arg(long, conflicts_with = "full")]
    pub quick: bool,
    /// The thesis-sized run: 10 push trials per configuration; 30 grasp trials per object and view condition (120 per object).
    #[arg(long)]
    pub full: bool,
    /// Trials per push configuration and per grasp object × view condition (defaults: push 2, grasp 2; --quick 1, 1; --full 10, 30).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..), allow_hyphen_values = true)]
    pub trials: Option<u32>,
    /// Grasp suite: comma-separated objects, names under mjcf/objects or paths to NAME.xml (default jug,coke_bottle,stapler,spray_bottle).
    #[arg(long, value_parser = object_list)]
    pub objects: Option<ObjectList>,
    /// Grasp suite: comma-separated view conditions, random query views per trial, each 1-7 (default 1,3,5,7).
    #[arg(long, value_parser = view_list, allow_hyphen_values = true)]
    pub views: Option<ViewList>,
    /// Grasp suite: comma-separated calibration conditions, median camera-to-robot pose error in cm, each 0-20 (default 0,6).
    #[arg(long, value_parser = pose_error_list, allow_hyphen_values = true)]
    pub pose_error: Option<PoseErrorList>,
    /// Grasp suite: calibration draws composed with each fitted particle (1-16): the belief holds this many times 500 particles (default 1; no effect at pose error 0).
    #[arg(long, value_parser = belief_draws, allow_hyphen_values = true)]
    pub belief_draws: Option<usize>,
    /// Grasp suite: comma-separated pose estimators, meanshift (§6.3.2) and/or cluster (§7.3.1), each run on the same scenarios (default cluster).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub estimator: Option<Vec<EstimatorName>>,
    /// Push suite: comma-separated configurations out of N=4,N=8,N=12,nRRT (default all four); seeds do not depend on the selection.
    #[arg(long, value_parser = config_list)]
    pub configs: Option<ConfigList>,
    /// Robot for the push suite.
    #[arg(long, value_enum, default_value_t = RobotName::Katana)]
    pub robot: RobotName,
    /// Push suite: relative change of the executing world's object friction and mass.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true, value_parser = perturbation)]
    pub perturb: f64,
    /// Push suite: how a re-plan starts, cold (a new RRT) or warm (a new RRT that may join the last plan's path).
    #[arg(long, default_value = "cold", value_parser = replan_mode)]
    pub replan: ReplanMode,
    /// Push suite: the tasks, random (start/goal pairs from the seed) or hard (the fixed set of ten: in-place turns, tip-overs, the reach's edge; --trials k takes the first k).
    #[arg(long, default_value = "random", value_parser = task_set_name)]
    pub tasks: TaskSet,
    /// Push suite: cap on the RRT nodes of all plans of a trial together (status node_limit when hit).
    #[arg(long, value_parser = clap::value_parser!(u32).range(2..), allow_hyphen_values = true)]
    pub max_total_nodes: Option<u32>,
    /// Push suite: what runs side by side, candidates (one trial at a time, its N pushes on every thread) or trials (one trial per thread, their candidate pushes sharing every thread); the rows are the same, timing aside.
    #[arg(long, value_enum, default_value_t = ParallelName::Candidates)]
    pub parallel: ParallelName,
    /// Grasp suite: the terminal condition.
    #[command(flatten)]
    pub terminal: TerminalArgs,
    /// Grasp suite: the contact model of the belief update.
    #[command(flatten)]
    pub sensing: SensingArgs,
    /// Continue a sweep from the CSVs already in --out (no trial is repeated or duplicated).
    #[arg(long)]
    pub resume: bool,
    /// Run only the trials of shard i of n (0 <= i < n); combine shards with `spamplan merge`.
    #[arg(long, value_parser = shard_arg)]
    pub shard: Option<ShardArg>,
    /// Also write the trials as an OMPL benchmark log (ompl_benchmark_statistics.py, Planner Arena).
    #[arg(long)]
    pub ompl_log: Option<PathBuf>,
    /// Stop with an error after this many grasp trials are written (tests `--resume`).
    #[arg(long, hide = true, value_parser = clap::value_parser!(u32).range(1..), allow_hyphen_values = true)]
    pub stop_after_trials: Option<u32>,
}

/// `--parallel`: what a push sweep runs side by side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ParallelName {
    Trials,
    Candidates,
}

/// `--objects a,b,…`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectList(pub Vec<String>);

/// `--configs N=8,nRRT`: push configuration labels.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigList(pub Vec<String>);

/// `--shard i/n`: shard `index` of `count` (0 <= index < count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShardArg {
    pub index: usize,
    pub count: usize,
}

fn shard_arg(s: &str) -> Result<ShardArg, String> {
    let (i, n) = s
        .split_once('/')
        .ok_or_else(|| format!("shard '{s}' must be i/n, e.g. 0/4"))?;
    let index: usize = i
        .trim()
        .parse()
        .map_err(|_| format!("shard index '{i}' is not a number"))?;
    let count: usize = n
        .trim()
        .parse()
        .map_err(|_| format!("shard count '{n}' is not a number"))?;
    if count == 0 || index >= count {
        return Err(format!("shard '{s}' needs 0 <= i < n"));
    }
    Ok(ShardArg { index, count })
}

/// `--configs N=8,nRRT`: push configuration labels as given (checked against
/// the thesis's configurations when the run starts).
fn config_list(s: &str) -> Result<ConfigList, String> {
    Ok(ConfigList(
        s.split(',').map(|p| p.trim().to_string()).collect(),
    ))
}

/// `--pose-error 0,2,4,6` (cm).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseErrorList(pub Vec<f64>);

/// Largest accepted pose error (cm): beyond it the object leaves the views.
pub const MAX_POSE_ERROR_CM: f64 = 20.0;

/// A positive number of seconds up to a day.
fn seconds_budget(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 86_400.0 => Ok(v),
        _ => Err(format!("'{s}' must be a number of seconds in (0, 86400]")),
    }
}

fn pose_error_cm(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("pose error '{s}' is not a number (cm)"))?;
    if v.is_finite() && (0.0..=MAX_POSE_ERROR_CM).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "pose error {s} cm must lie in 0-{MAX_POSE_ERROR_CM} cm"
        ))
    }
}

fn belief_draws(s: &str) -> Result<usize, String> {
    use crate::perception::calibration::MAX_DRAWS;
    match s.trim().parse::<usize>() {
        Ok(k) if (1..=MAX_DRAWS).contains(&k) => Ok(k),
        _ => Err(format!(
            "belief draws '{s}' must be a whole number of draws per fitted particle in 1-{MAX_DRAWS}"
        )),
    }
}

fn pose_error_list(s: &str) -> Result<PoseErrorList, String> {
    let mut v: Vec<f64> = Vec::new();
    for part in s.split(',') {
        let x = pose_error_cm(part)?;
        if !v.contains(&x) {
            v.push(x);
        }
    }
    Ok(PoseErrorList(v))
}

/// `--views 1,3,…`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ViewList(pub Vec<usize>);

fn object_list(s: &str) -> Result<ObjectList, String> {
    let mut v: Vec<String> = Vec::new();
    for part in s.split(',').map(str::trim) {
        if part.is_empty() {
            return Err(format!("'{s}' has an empty object name"));
        }
        if !v.iter().any(|o| o == part) {
            v.push(part.to_string());
        }
    }
    Ok(ObjectList(v))
}

fn view_list(s: &str) -> Result<ViewList, String> {
    let mut v: Vec<usize> = Vec::new();
    for part in s.split(',').map(str::trim) {
        let n: usize = part
            .parse()
            .map_err(|_| format!("view count '{part}' is not a number"))?;
        if !(1..=7).contains(&n) {
            return Err(format!("view count {n} must lie in 1-7"));
        }
        if !v.contains(&n) {
            v.push(n);
        }
    }
    Ok(ViewList(v))
}

fn positive_f64(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' must be a positive number"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_need_an_index_below_the_count() {
        assert_eq!(shard_arg("1/3"), Ok(ShardArg { index: 1, count: 3 }));
        assert!(shard_arg("3/3").is_err());
        assert!(shard_arg("1/0").is_err());
        assert!(shard_arg("x").is_err());
    }
}
