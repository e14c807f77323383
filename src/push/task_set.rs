//! A fixed set of push tasks harder than the thesis example (Fig. 5.3): in-place
//! rotations, tip-overs between every pair of resting classes, and goals at
//! the edge of the arm's reach. `bench --suite push --tasks hard` runs them;
//! `spamplan push --task NAME` runs one.
//!
//! Each task is stated in the workspace's own coordinates, so it means the
//! same for the Katana's annular sector and the slide finger's box: a radial
//! fraction `u` (0 = the inner edge, 1 = the outer edge of the object
//! workspace, which the reach envelope surrounds by the object's inset), an
//! azimuthal fraction `v` (−1 … 1 of the half opening angle; for a box, of
//! the half width), a yaw offset (degrees) from facing radially outwards, and a
//! resting class (a: flange_a flat, b: flange_b flat, v: the inverted V; see
//! [`resting_orientations`]). Each pose is settled in MuJoCo with the pusher
//! at home and must rest within 1 cm / 3° of where it is put.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::rrt::{settled_state, PlanError};
use crate::push::states::{resting_class, resting_orientations, RESTING_CLASSES};
use crate::push::task::{resting, rests_at, PushTask};
use crate::push::world::PushWorld;

/// Where a pose of a [`TaskDef`] lies (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Radial fraction of the object workspace, 0 (inner) … 1 (outer).
    pub u: f64,
    /// Azimuthal fraction, −1 … 1.
    pub v: f64,
    /// Yaw offset from facing radially outwards (degrees).
    pub yaw_deg: f64,
    /// Resting class: 'a', 'b' or 'v'.
    pub class: char,
}

/// A named task of the set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskDef {
    pub name: &'static str,
    /// What makes it hard, one phrase.
    pub kind: &'static str,
    pub start: Placement,
    pub goal: Placement,
}

const fn at(u: f64, v: f64, yaw_deg: f64, class: char) -> Placement {
    Placement {
        u,
        v,
        yaw_deg,
        class,
    }
}

/// The ten tasks of `--tasks hard`, in the order they run.
pub const HARD: [TaskDef; 10] = [
    TaskDef {
        name: "yaw90_in_place",
        kind: "in-place rotation",
        start: at(0.5, 0.0, 0.0, 'a'),
        goal: at(0.5, 0.0, 90.0, 'a'),
    },
    TaskDef {
        name: "yaw180_in_place",
        kind: "in-place rotation",
        start: at(0.5, 0.3, 0.0, 'a'),
        goal: at(0.5, 0.3, 180.0, 'a'),
    },
    TaskDef {
        name: "flip_a_to_b_in_place",
        kind: "tip-over",
        start: at(0.5, -0.3, 0.0, 'a'),
        goal: at(0.5, -0.3, 0.0, 'b'),
    },
    TaskDef {
        name: "flip_b_to_a_in_place",
        kind: "tip-over",
        start: at(0.5, 0.0, 0.0, 'b'),
        goal: at(0.5, 0.0, 0.0, 'a'),
    },
    TaskDef {
        name: "a_to_v",
        kind: "tip onto the V",
        start: at(0.5, 0.5, 0.0, 'a'),
        goal: at(0.5, 0.5, 0.0, 'v'),
    },
    TaskDef {
        name: "v_to_b_turned",
        kind: "tip off the V and rotate",
        start: at(0.5, -0.5, 0.0, 'v'),
        goal: at(0.5, -0.5, 90.0, 'b'),
    },
    TaskDef {
        name: "flip_across",
        kind: "tip-over and a long traverse",
        start: at(0.3, -0.7, 0.0, 'a'),
        goal: at(0.7, 0.7, 90.0, 'b'),
    },
    TaskDef {
        name: "outer_arc",
        kind: "along the reach boundary",
        start: at(0.95, -0.6, 0.0, 'a'),
        goal: at(0.95, 0.6, 0.0, 'a'),
    },
    TaskDef {
        name: "outer_to_inner",
        kind: "from the reach boundary inwards",
        start: at(0.95, 0.0, 0.0, 'b'),
        goal: at(0.05, 0.0, 0.0, 'b'),
    },
    TaskDef {
        name: "edge_yaw90",
        kind: "rotation at the reach boundary",
        start: at(0.95, -0.3, 0.0, 'a'),
        goal: at(0.95, -0.3, 90.0, 'a'),
    },
];

/// The task of the set called `name`, if any.
pub fn hard_task(name: &str) -> Option<&'static TaskDef> {
    HARD.iter().find(|t| t.name == name)
}

/// The names of the set, comma-separated (for messages).
pub fn hard_names() -> String {
    HARD.iter().map(|t| t.name).collect::<Vec<_>>().join(", ")
}

impl TaskDef {
    /// Both poses in `world`, settled in MuJoCo with `pusher` at home.
    /// Errors (naming the task) if a pose is outside the workspace or does
    /// not rest where it is put.
    pub fn task(&self, world: &PushWorld, pusher: &dyn Pusher) -> Result<PushTask, PlanError> {
        let start = settled(world, pusher, &self.start)
            .map_err(|m| PlanError::InvalidStart(format!("task {}: {m}", self.name)))?;
        let goal = settled(world, pusher, &self.goal)
            .map_err(|m| PlanError::InvalidGoal(format!("task {}: {m}", self.name)))?;
        Ok(PushTask { start, goal })
    }
}

/// The pose of `p` in `world` before settling.
pub fn pose_of(world: &PushWorld, p: &Placement) -> Result<Isometry3<f64>, String> {
    let class = resting_class(p.class)
        .ok_or_else(|| format!("resting class '{}' must be a, b or v", p.class))?;
    let (xy, outwards) = match world.workspace.sector {
        Some(s) => {
            let r = s.r_min + p.u * (s.r_max - s.r_min);
            let az = p.v * s.half_angle;
            (s.at(r, az, 0.0), az)
        }
        None => {
            let b = world.workspace.region;
            let c = (b.min + b.max) / 2.0;
            let x = b.min.x + p.u * (b.max.x - b.min.x);
            let y = c.y + p.v * (b.max.y - c.y);
            (Vector3::new(x, y, 0.0), 0.0)
        }
    };
    let yaw =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), outwards + p.yaw_deg.to_radians());
    Ok(resting(world, xy, yaw * class))
}

fn settled(
    world: &PushWorld,
    pusher: &dyn Pusher,
    p: &Placement,
) -> Result<Isometry3<f64>, String> {
    let x = pose_of(world, p)?;
    if !world.in_workspace(&x.translation.vector) {
        return Err(format!(
            "{:?} is outside the workspace: {}",
            x.translation.vector,
            world.workspace.outside(&x.translation.vector)
        ));
    }
    let (_, settled) =
        settled_state(world, pusher, &x, &PushParams::default()).map_err(|e| e.to_string())?;
    if !rests_at(&x, &settled) {
        return Err(format!(
            "{x:?} is not a resting pose (settles at {settled:?})"
        ));
    }
    Ok(settled)
}

/// The resting class ('a', 'b' or 'v') and yaw (degrees, world frame) of a
/// resting pose: the class whose orientation, turned about the vertical,
/// comes nearest to `x`'s.
pub fn class_and_yaw(x: &Isometry3<f64>) -> (char, f64) {
    let mut best = ('a', 0.0, f64::NEG_INFINITY);
    for (c, q) in RESTING_CLASSES.into_iter().zip(resting_orientations()) {
        let turn = x.rotation * q.inverse();
        let up = (turn * Vector3::z()).z;
        if up > best.2 {
            let ex = turn * Vector3::x();
            best = (c, ex.y.atan2(ex.x).to_degrees(), up);
        }
    }
    (best.0, best.1)
}

/// Which tasks a push sweep runs (`bench --tasks`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TaskSet {
    /// Random start/goal pairs from the seed (§5.4.3, [`PushTask::random`]).
    #[default]
    Random,
    /// The ten tasks of [`HARD`], in order.
    Hard,
}

impl TaskSet {
    pub fn name(self) -> &'static str {
        match self {
            TaskSet::Random => "random",
            TaskSet::Hard => "hard",
        }
    }
}

impl std::str::FromStr for TaskSet {
    type Err = String;
    fn from_str(s: &str) -> Result<TaskSet, String> {
        match s {
            "random" => Ok(TaskSet::Random),
            "hard" => Ok(TaskSet::Hard),
            _ => Err(format!("task set '{s}' must be random or hard")),
        }
    }
}
