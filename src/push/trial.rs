//! One push trial as the benchmark and the CLI run it: a robot + scene, a
//! planner configuration (N, ζ2), a start/goal task, a perturbed "real"
//! world, planning and execution with re-planning (§5.4.3).

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context as _, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::geometry::{rot_angle, trans_distance};
use crate::mujoco::Model;

use super::execute::{perturbed_world, plan_and_execute, ExecParams, ExecReport, Perturbation};
use super::params::{PushParams, RrtParams};
use super::pusher::Pusher;
use super::rng::derive_rng;
use super::rrt::{random_state, resting_orientations, NodeRecord, PlanError};
use super::world::{Finger, PushWorld};

/// Which robot pushes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robot {
    /// The Cartesian slide-joint fingertip of `mjcf/push/finger_polyflap.xml`.
    Finger,
}

impl Robot {
    pub fn name(self) -> &'static str {
        match self {
            Robot::Finger => "finger",
        }
    }

    /// The scene file under the `mjcf/` directory.
    pub fn scene(self) -> &'static str {
        match self {
            Robot::Finger => "push/finger_polyflap.xml",
        }
    }
}

/// A loaded push world and its robot.
pub struct Setup {
    pub robot: Robot,
    pub world: PushWorld,
    pub pusher: Box<dyn Pusher>,
}

impl Setup {
    pub fn load(robot: Robot, mjcf: &Path) -> Result<Setup> {
        let model = Arc::new(Model::from_file(mjcf.join(robot.scene()))?);
        let (world, pusher): (PushWorld, Box<dyn Pusher>) = match robot {
            Robot::Finger => {
                let f = Finger::new(&model)?;
                (PushWorld::new(model, f.workspace())?, Box::new(f))
            }
        };
        Ok(Setup {
            robot,
            world,
            pusher,
        })
    }
}

/// A planner configuration of the experiment (§5.4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// "N=4", "N=8", "N=12" or "nRRT".
    pub label: String,
    pub push: PushParams,
}

impl Config {
    /// RRT with N random pushes per local iteration (ζ2 = 3).
    pub fn rrt(n: usize) -> Config {
        Config {
            label: format!("N={n}"),
            push: PushParams {
                n,
                ..PushParams::default()
            },
        }
    }

    /// The naive RRT baseline: ζ2 = 1, N = 8.
    pub fn nrrt() -> Config {
        Config {
            label: "nRRT".into(),
            push: PushParams::nrrt(),
        }
    }

    /// The thesis's four configurations.
    pub fn thesis() -> Vec<Config> {
        vec![
            Config::rrt(4),
            Config::rrt(8),
            Config::rrt(12),
            Config::nrrt(),
        ]
    }
}

/// Start and goal object poses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    pub start: Isometry3<f64>,
    pub goal: Isometry3<f64>,
}

/// Minimum separation of a random task: the goal is at least this far
/// (m) or this many degrees from the start, so no trial is trivially solved.
pub const RANDOM_TASK_MIN_TRANS: f64 = 0.10;
pub const RANDOM_TASK_MIN_ROT_DEG: f64 = 45.0;

impl Task {
    /// A random task from `seed`: start and goal drawn by RANDOM_STATE (a
    /// resting class × uniform yaw, position uniform in the envelope), redrawn
    /// until they are ≥ 10 cm or ≥ 45° apart.
    pub fn random(setup: &Setup, seed: u64) -> Result<Task> {
        let mut rng = derive_rng(seed, &[77]);
        for _ in 0..1000 {
            let s = random_state(&setup.world, setup.pusher.as_ref(), 1000, &mut rng);
            let g = random_state(&setup.world, setup.pusher.as_ref(), 1000, &mut rng);
            if let (Some(start), Some(goal)) = (s, g) {
                if trans_distance(&start, &goal) >= RANDOM_TASK_MIN_TRANS
                    || rot_angle(&start.rotation, &goal.rotation).to_degrees()
                        >= RANDOM_TASK_MIN_ROT_DEG
                {
                    return Ok(Task { start, goal });
                }
            }
        }
        bail!("could not draw a random task inside the envelope")
    }
}

/// Parses a pose "x,y,yaw_deg[,rest]" (m, m, degrees; rest ∈ a|b|v: flange_a
/// flat, flange_b flat, inverted V) into a resting pose on the table.
pub fn parse_pose(text: &str, world: &PushWorld) -> Result<Isometry3<f64>> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if !(3..=4).contains(&parts.len()) {
        bail!("pose '{text}' must be x,y,yaw_deg[,a|b|v]");
    }
    let num = |s: &str, what: &str| -> Result<f64> {
        let v: f64 = s
            .parse()
            .with_context(|| format!("pose '{text}': {what} '{s}' is not a number"))?;
        if !v.is_finite() {
            bail!("pose '{text}': {what} must be finite");
        }
        Ok(v)
    };
    let (x, y, yaw) = (
        num(parts[0], "x")?,
        num(parts[1], "y")?,
        num(parts[2], "yaw")?,
    );
    let rest = resting_orientations();
    let r = match parts.get(3).copied().unwrap_or("a") {
        "a" => rest[0],
        "b" => rest[1],
        "v" => rest[2],
        other => bail!("pose '{text}': resting class '{other}' must be a, b or v"),
    };
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()) * r;
    Ok(Isometry3::from_parts(
        Translation3::new(x, y, world.rest_height(&q)),
        q,
    ))
}

/// One trial's inputs.
#[derive(Debug, Clone)]
pub struct TrialSpec {
    pub config: Config,
    pub trial: usize,
    pub seed: u64,
    pub task: Task,
    pub perturbation: Perturbation,
    pub rrt: RrtParams,
    pub exec: ExecParams,
}

/// Plans and executes one trial. `on_node(plan, record)` sees every new node.
pub fn run_trial(
    setup: &Setup,
    spec: &TrialSpec,
    on_node: &mut dyn FnMut(usize, &NodeRecord),
) -> Result<ExecReport, PlanError> {
    let real = perturbed_world(&setup.world, &spec.perturbation)?;
    plan_and_execute(
        &setup.world,
        &real,
        setup.pusher.as_ref(),
        &spec.task.start,
        &spec.task.goal,
        &spec.config.push,
        &spec.rrt,
        &spec.exec,
        spec.seed,
        on_node,
    )
}
