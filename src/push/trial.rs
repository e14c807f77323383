//! One push trial as the benchmark and the CLI run it: a robot + scene, a
//! planner configuration (N, ζ2), a start/goal task, a perturbed "real"
//! world, planning and execution with re-planning (§5.4.3).

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context as _, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::mujoco::Model;

use crate::push::execute::{
    perturbed_world, plan_and_execute, ExecParams, ExecReport, ExecTrial, Perturbation,
};
use crate::push::params::{PushParams, RrtParams};
use crate::push::pusher::Pusher;
use crate::push::rrt::{NodeRecord, PlanError};
use crate::push::states::resting_class;
use crate::push::task::PushTask;
use crate::push::task_set;
use crate::push::world::PushWorld;

/// Which robot pushes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Robot {
    /// The five-axis Katana-like arm of `mjcf/push/katana_polyflap.xml` (the thesis's robot).
    Katana,
    /// The Cartesian slide-joint fingertip of `mjcf/push/finger_polyflap.xml`.
    Finger,
}

impl Robot {
    pub fn name(self) -> &'static str {
        match self {
            Robot::Katana => "katana",
            Robot::Finger => "finger",
        }
    }

    /// The scene file under the `mjcf/` directory.
    pub fn scene(self) -> &'static str {
        match self {
            Robot::Katana => "push/katana_polyflap.xml",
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
            Robot::Katana => {
                let (w, k) = PushWorld::katana(model)?;
                (w, Box::new(k))
            }
            Robot::Finger => {
                let (w, f) = PushWorld::finger(model)?;
                (w, Box::new(f))
            }
        };
        Ok(Setup {
            robot,
            world,
            pusher,
        })
    }

    /// A random task from `seed` ([`PushTask::random`]).
    pub fn random_task(&self, seed: u64) -> Result<Task> {
        Ok(PushTask::random(&self.world, self.pusher.as_ref(), seed)?)
    }

    /// The first `k` tasks of the hard set ([`task_set::HARD`]).
    pub fn hard_tasks(&self, k: usize) -> Result<Vec<Task>> {
        task_set::HARD
            .iter()
            .take(k)
            .map(|t| Ok(t.task(&self.world, self.pusher.as_ref())?))
            .collect()
    }

    /// The thesis's Fig. 5.3 task ([`PushTask::thesis_example`]).
    pub fn thesis_task(&self) -> Result<Task> {
        Ok(PushTask::thesis_example(&self.world, self.pusher.as_ref())?)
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

/// Start and goal object poses (see [`PushTask`]).
pub type Task = PushTask;

/// Parses a pose `x,y,yaw_deg[,rest]` (m, m, degrees; rest ∈ a|b|v: flange_a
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
    let class = parts.get(3).copied().unwrap_or("a");
    let mut letters = class.chars();
    let (Some(c), None) = (letters.next(), letters.next()) else {
        bail!("pose '{text}': resting class '{class}' must be a, b or v");
    };
    let Some(r) = resting_class(c) else {
        bail!("pose '{text}': resting class '{class}' must be a, b or v");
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
    let trial = ExecTrial {
        world: &setup.world,
        real: &real,
        pusher: setup.pusher.as_ref(),
        start: &spec.task.start,
        goal: &spec.task.goal,
        push_params: &spec.config.push,
        rrt_params: &spec.rrt,
        exec: &spec.exec,
        seed: spec.seed,
    };
    plan_and_execute(&trial, on_node)
}
