//! SIMULATE_ACTION (Alg. 4, §5.3.2): run one push in MuJoCo, watching ρ to
//! x_rand every Δt; stop at the first rise and keep the best configuration;
//! withdraw the finger and let the object settle into a stable pose.
//!
//! ```text
//! x' ← x
//! repeat  x ← x';  x' ← f(x, u, Δt)  until ρ(x_rand, x') rises
//! ```
//!
//! The push: the pusher is placed at the start of the line (the approach was
//! checked collision-free by SAMPLE_RANDOM_ACTIONS) and its position
//! actuators are driven through the joint-space waypoints, interpolated in
//! time so the tip moves at `push_speed`. After the best Δt checkpoint the
//! state there is restored, the tip backs off `withdraw` metres along the line
//! at push speed, the pusher is parked at home and the object settles.
//!
//! Withdrawal, and why it is the same for the finger and the Katana arm: the
//! backing-off is simulated (commanded joints through IK waypoints, so an
//! object leaning on the finger follows it as it would on the real arm), and
//! it retraces the path the tip came along, which was free of the object.
//! The return home is then a kinematic placement (`Pusher::place`), not a
//! simulated motion: on the robot it is a collision-free retreat planned by
//! the PRM of §5.3.2 from a tip already outside the contact region, and the
//! object settles with the pusher out of the way (home is ≥ 0.25 m above the
//! table for both pushers; nothing touches it there). The next push's
//! approach is checked from home ([`Pusher::approach_is_free`]).

use std::time::Duration;

use nalgebra::{Isometry3, Vector3};

use crate::geometry::PoseMetric;
use crate::mujoco::{Data, MjError, State};

use crate::push::actions::Push;
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::world::PushWorld;

/// Why a simulated push is or is not a usable candidate.
#[derive(Debug, Clone, PartialEq)]
pub enum SimStatus {
    /// The object moved and settled: a candidate.
    Moved,
    /// The settled pose is (within `min_effect`) where the object started (§5.3.2).
    NoEffect,
    /// The object did not come to rest within `settle.max_time`.
    Unsettled,
    /// The object left the table.
    Fell,
    /// The settled pose lies outside the workspace (§5.4.1: never push the
    /// object out of the arm's reach), so it cannot become a node.
    OutsideEnvelope,
    /// MuJoCo raised an error or warning during the push: the rollout is untrustworthy.
    Engine(MjError),
}

/// The result of SIMULATE_ACTION.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOutcome {
    pub status: SimStatus,
    /// The settled object pose x' (the start pose unless the status is `Moved`).
    pub pose: Isometry3<f64>,
    /// ρ(x_rand, x').
    pub rho: f64,
    /// Full MuJoCo state after settling (with the pusher at home); the next push starts here.
    pub state: State,
    /// MuJoCo steps simulated (push + withdraw + settle): every `mj_step`
    /// made on the Data during this push, counted by the Data itself.
    pub steps: usize,
    /// Wall time spent inside those `mj_step` calls.
    pub step_time: Duration,
    /// Tip centre at every Δt checkpoint of the push and the withdrawal (world frame).
    pub finger_path: Vec<Vector3<f64>>,
    /// Δt checkpoints of the push up to the best configuration (0 = none):
    /// replaying the push for this many Δt reproduces the planned action.
    pub checkpoints: usize,
}

/// When the push ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopRule {
    /// Alg. 4: at the first rise of ρ to x_rand (planning).
    FirstRise,
    /// After exactly this many Δt checkpoints (executing a planned push as planned).
    After(usize),
}

impl SimOutcome {
    pub fn is_candidate(&self) -> bool {
        self.status == SimStatus::Moved
    }
}

/// Joint target at arc fraction `s ∈ [0, 1]` along piecewise-linear waypoints.
fn interpolate(waypoints: &[Vec<f64>], s: f64) -> Vec<f64> {
    let n = waypoints.len();
    if n == 1 {
        return waypoints[0].clone();
    }
    let x = s.clamp(0.0, 1.0) * (n - 1) as f64;
    let i = (x.floor() as usize).min(n - 2);
    let f = x - i as f64;
    waypoints[i]
        .iter()
        .zip(&waypoints[i + 1])
        .map(|(a, b)| a + (b - a) * f)
        .collect()
}

/// Drives the pusher along `waypoints` (a line of `length` metres) at `speed`,
/// calling `check` every `k` steps; `check` returns false to stop. Returns steps.
fn drive(
    pusher: &dyn Pusher,
    data: &mut Data,
    waypoints: &[Vec<f64>],
    length: f64,
    params: &PushParams,
    mut check: impl FnMut(&mut Data) -> Result<bool, MjError>,
) -> Result<usize, MjError> {
    let dt = data.model().timestep();
    let k = ((params.dt / dt).round() as usize).max(1);
    let duration = length / params.push_speed;
    let total = (duration / dt).ceil() as usize;
    let mut steps = 0;
    while steps < total {
        for _ in 0..k {
            steps += 1;
            let s = (steps as f64 * dt / duration).min(1.0);
            pusher.command(data, &interpolate(waypoints, s));
            data.step()?;
        }
        if !check(data)? {
            break;
        }
    }
    Ok(steps)
}

/// SIMULATE_ACTION(x, u, x_rand, Δt) from `start` (a settled state with the object at x).
pub fn simulate_action(
    world: &PushWorld,
    pusher: &dyn Pusher,
    data: &mut Data,
    start: &State,
    push: &Push,
    x_rand: &Isometry3<f64>,
    params: &PushParams,
) -> SimOutcome {
    let aimed = AimedPush {
        push,
        x_rand,
        stop: StopRule::FirstRise,
    };
    simulate_push(world, pusher, data, start, &aimed, params)
}

/// A push u as [`simulate_push`] runs it: the x_rand it aims at (ρ is
/// measured to it) and when it ends.
#[derive(Debug, Clone, Copy)]
pub struct AimedPush<'a> {
    pub push: &'a Push,
    pub x_rand: &'a Isometry3<f64>,
    pub stop: StopRule,
}

/// The push of [`simulate_action`] with an explicit stopping rule; with
/// [`StopRule::After`] it executes a planned push exactly as far as planned.
pub fn simulate_push(
    world: &PushWorld,
    pusher: &dyn Pusher,
    data: &mut Data,
    start: &State,
    aimed: &AimedPush,
    params: &PushParams,
) -> SimOutcome {
    let AimedPush { push, x_rand, stop } = *aimed;
    let sim = PushSim {
        world,
        pusher,
        push,
        x_rand,
        stop,
        params,
        metric: world.metric(),
    };
    let (steps0, time0) = (data.steps_taken(), data.step_time());
    let mut trace = Trace::default();
    let x0 = {
        let _ = data.restore(start);
        world
            .object_pose(data)
            .unwrap_or_else(|_| Isometry3::identity())
    };
    let run = sim.run(data, start, &mut trace);

    // Every mj_step of this push (also those of a push that failed midway).
    let steps = (data.steps_taken() - steps0) as usize;
    let step_time = data.step_time() - time0;
    let Trace {
        finger_path,
        best_checkpoint,
    } = trace;
    let fail = |status: SimStatus, finger_path| SimOutcome {
        status,
        pose: x0,
        rho: sim.metric.rho(x_rand, &x0),
        state: start.clone(),
        steps,
        step_time,
        finger_path,
        checkpoints: best_checkpoint,
    };
    match run {
        Err(e) => fail(SimStatus::Engine(e), finger_path),
        Ok((pose, settled)) => {
            let status = sim.status(&x0, &pose, settled);
            if status != SimStatus::Moved {
                return fail(status, finger_path);
            }
            SimOutcome {
                status,
                pose,
                rho: sim.metric.rho(x_rand, &pose),
                state: data.save(),
                steps,
                step_time,
                finger_path,
                checkpoints: best_checkpoint,
            }
        }
    }
}

/// One push to simulate: in which world, by which pusher, towards what and
/// when to stop.
struct PushSim<'a> {
    world: &'a PushWorld,
    pusher: &'a dyn Pusher,
    push: &'a Push,
    x_rand: &'a Isometry3<f64>,
    stop: StopRule,
    params: &'a PushParams,
    metric: PoseMetric,
}

/// What a push leaves behind, also when it fails midway.
#[derive(Default)]
struct Trace {
    /// Tip centre at the start and every Δt checkpoint.
    finger_path: Vec<Vector3<f64>>,
    /// Δt checkpoints up to the best configuration.
    best_checkpoint: usize,
}

/// The configuration a push is cut back to and how far along the line it is.
struct Best {
    state: State,
    progress: f64,
}

impl PushSim<'_> {
    /// Push, withdraw, park and settle from `start`: the settled object pose
    /// and whether it came to rest.
    fn run(
        &self,
        data: &mut Data,
        start: &State,
        trace: &mut Trace,
    ) -> Result<(Isometry3<f64>, bool), MjError> {
        let (world, pusher) = (self.world, self.pusher);
        data.restore(start)?;
        // Place the finger at the start of the line (end of the approach).
        pusher.place(data, self.push.q_start());
        data.forward()?;
        trace.finger_path.push(pusher.tip_position(data));

        let best = self.push_to_best(data, trace)?;
        self.withdraw(data, &best, trace)?;
        // Park the pusher and let the object settle into a stable pose.
        pusher.place(data, &pusher.home());
        data.forward()?;
        let (settled, _) = world.settle(data, &self.params.settle)?;
        Ok((world.object_pose(data)?, settled))
    }

    /// Alg. 4: push in steps of Δt while ρ(x_rand, x') keeps falling (or for
    /// the checkpoints of [`StopRule::After`]); the best configuration seen.
    fn push_to_best(&self, data: &mut Data, trace: &mut Trace) -> Result<Best, MjError> {
        let (world, pusher, push, params) = (self.world, self.pusher, self.push, self.params);
        let (metric, x_rand, stop) = (&self.metric, self.x_rand, self.stop);
        let mut rho_prev = metric.rho(x_rand, &world.object_pose(data)?);
        let mut best = data.save();
        let mut best_progress = 0.0;
        let mut progress = 0.0;
        let step_len = params.push_speed * data.model().timestep();
        let mut checkpoint = 0;
        drive(pusher, data, &push.waypoints, push.length(), params, |d| {
            checkpoint += 1;
            progress += step_len * (params.dt / d.model().timestep()).round().max(1.0);
            d.kinematics()?;
            trace.finger_path.push(pusher.tip_position(d));
            if let StopRule::After(n) = stop {
                if checkpoint >= n {
                    d.save_into(&mut best);
                    best_progress = progress.min(push.length());
                    trace.best_checkpoint = checkpoint;
                    return Ok(false);
                }
                return Ok(true);
            }
            let rho = metric.rho(x_rand, &world.object_pose(d)?);
            if rho > rho_prev + params.rise_tolerance {
                return Ok(false); // first rise: stop, keep the best
            }
            if rho <= rho_prev {
                d.save_into(&mut best);
                best_progress = progress.min(push.length());
                trace.best_checkpoint = checkpoint;
                rho_prev = rho;
            }
            Ok(true)
        })?;
        Ok(Best {
            state: best,
            progress: best_progress,
        })
    }

    /// Back to the best configuration, then withdraw the finger along the line.
    fn withdraw(&self, data: &mut Data, best: &Best, trace: &mut Trace) -> Result<(), MjError> {
        let (pusher, params) = (self.pusher, self.params);
        data.restore(&best.state)?;
        data.kinematics()?;
        let tip = pusher.tip_position(data);
        let back = tip - self.push.direction() * params.withdraw;
        let q_now = pusher.joints(data);
        if best.progress > 0.0 {
            // Without contact yet (best = the start) there is nothing to withdraw from.
            // The IK runs on `data` itself (it only moves the pusher's joints and
            // recomputes kinematics); `best` and one `kinematics` afterwards give
            // back exactly the state the withdrawal starts from (mj_kinematics
            // renormalises the object's quaternion in qpos, last bits included).
            let wp = pusher.line_trajectory(data, &tip, &back, params.waypoint_step, &q_now);
            data.restore(&best.state)?;
            data.kinematics()?;
            if let Some(wp) = wp {
                drive(pusher, data, &wp, params.withdraw, params, |d| {
                    d.kinematics()?;
                    trace.finger_path.push(pusher.tip_position(d));
                    Ok(true)
                })?;
            }
        }
        Ok(())
    }

    /// Whether the settled `pose` reached from `x0` is a candidate.
    fn status(&self, x0: &Isometry3<f64>, pose: &Isometry3<f64>, settled: bool) -> SimStatus {
        let world = self.world;
        if pose.translation.vector.z < world.table_top - 0.05 {
            SimStatus::Fell
        } else if !settled {
            SimStatus::Unsettled
        } else if !world.in_workspace(&pose.translation.vector) {
            SimStatus::OutsideEnvelope
        } else if self.metric.rho(x0, pose) < self.params.min_effect {
            SimStatus::NoEffect
        } else {
            SimStatus::Moved
        }
    }
}
