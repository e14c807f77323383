//! Pushing for physical effects (thesis Ch. 5): a global RRT over object poses
//! whose edges are found by a local planner that tries N random straight pushes
//! in MuJoCo and keeps the best.
//!
//! * [`world`] — the scene, its workspace and faces, the slide-joint [`Finger`];
//! * [`katana`] — the five-axis Katana arm as a [`Pusher`];
//! * [`actions`] — SAMPLE_RANDOM_ACTIONS (§5.3.2);
//! * [`simulate`] — SIMULATE_ACTION (Alg. 4);
//! * [`local`] — SELECT_ACTION and a local iteration's batch (Alg. 2–3);
//! * [`batches`] — where the candidate batches run (a shared pool for trials side by side);
//! * [`pipeline`] — LOCAL_PUSH_PLANNER (Alg. 2), the next batch started on a guess while the last candidates finish;
//! * [`rrt`] — BUILD_RRT (Alg. 1);
//! * [`execute`], [`tracking`] — execution with re-planning in a perturbed world;
//! * [`task`] — start/goal tasks: the Fig. 5.3 example and random ones (§5.4);
//! * [`task_set`] — a fixed set of harder tasks (in-place turns, tip-overs, the reach's edge);
//! * [`workspace`] — where object poses may lie, and `L` of eq. (5.4);
//! * [`params`] — every tunable, with its default and source.

pub mod actions;
pub mod batches;
pub mod execute;
pub mod graft;
pub mod katana;
pub mod local;
pub mod params;
pub mod perturbation;
pub mod pipeline;
pub mod pusher;
pub mod rrt;
pub mod simulate;
pub mod states;
pub mod task;
pub mod task_set;
pub mod tracking;
pub mod trial;
pub mod workspace;
pub mod world;

pub use actions::{sample_random_actions, Push};
pub use execute::{
    plan_and_execute, ExecParams, ExecReport, ExecStatus, ExecTrial, Perturbation, ReplanMode,
};
pub use katana::Katana;
pub use local::{select_action, LocalPlan, PushStep};
pub use params::{PushParams, RrtParams, SettleParams};
pub use pipeline::local_push_planner;
pub use pusher::Pusher;
pub use rrt::{
    build_rrt, build_rrt_observed, Graft, NodeRecord, Plan, PlanError, RrtProblem, RrtStatus,
};
pub use simulate::{simulate_action, SimOutcome, SimStatus};
pub use task::PushTask;
pub use workspace::{Aabb, Sector, Workspace};
pub use world::{Face, Finger, PushWorld, SurfacePoint};
