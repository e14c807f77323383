//! [`execute`]: the arm and hand track a planned trajectory (21 planning
//! joints, [`crate::grasp::planning::robot::PLANNING_JOINTS`]) with their position actuators
//! in MuJoCo, the execution step of §6.3.3–6.3.4 / §7.3.3.
//!
//! Time parameterisation: every straight joint-space segment `q_i → q_{i+1}`
//! is followed with a trapezoidal speed profile ([`segment_profile`]): the
//! commanded speed ramps up from rest over [`ExecParams::ramp_time`], runs
//! at the speed limits, and ramps down to rest at the waypoint, so it never
//! jumps, neither when a motion starts nor at a corner. The fastest-moving
//! joint runs at its limit between the ramps (`v_j` =
//! [`ExecParams::arm_speed`] for arm joints, [`ExecParams::hand_speed`] for
//! hand joints) and all joints arrive together: a segment takes
//! `T_i = max_j |Δq_j| / v_j + ramp_time` seconds (a triangle, peaking
//! below the limit, when it is too short to reach it). The servo targets
//! (`ctrl`) are set once per **control step = one MuJoCo step** (2 ms).
//! All arm servos have the same damping/kp ratio (0.02 s, robot.xml), so
//! the arm lags its target by a pure time delay and stays on the planned
//! joint path. After the last waypoint the targets are held for
//! [`ExecParams::settle_time`].
//!
//! Why ramps: the torque detector (Alg. 5, `contact.rs`) reads a finger
//! servo's torque *change*, and a step of the commanded velocity changes
//! every servo's lag at once, which it reads as a contact (at the start of
//! a motion or at its first corner, with MuJoCo reporting no contact). Why
//! short ramps: the detector also reads a contact made at low speed as a
//! slow torque ramp, and misses it; the hand then keeps pressing. With a
//! smoothstep over each whole segment (slow for its first and last
//! quarter), the jug was moved more than 2 cm before the last plan in 11 of
//! 40 MYCROFT runs at 6 cm, against 2 with constant speed (README, "Motions
//! start and stop at rest").
//!
//! A [`Monitor`] sees every control step (the `Data`, the 15 hand torque
//! sensors, where along the trajectory the targets are) and may stop the
//! motion — the contact detector of Alg. 5 plugs in here. On a stop the
//! servo targets are frozen at the measured joint angles (the arm brakes) and
//! the simulation runs [`ExecParams::stop_time`] more so the robot is at rest.
//!
//! Object: free by default (it may be pushed). `glued` implements the
//! Chapter 6 assumption that touching does not move the object (the real
//! mug was glued to the desk, §6.3, Fig. 6.2): after every MuJoCo step the
//! object's free joint is reset to its pose at the start of execution and
//! its velocity zeroed. Contacts still act within each step (the fingers
//! feel the object and the torque sensors respond), but the object never
//! accumulates motion. (A weld equality would be soft and would need a
//! different composed model; freezing is exact and per-`Data`.)
//!
//! MuJoCo errors or warnings end the execution with
//! [`ExecStatus::SimulationError`]; nothing here panics.

use anyhow::Result;
use nalgebra::Isometry3;

use crate::grasp::planning::robot::{GraspRobot, NUM_PLANNING};
use crate::mujoco::Data;
use crate::world::grasp_world::GraspWorld;
use crate::world::joints::{NUM_ARM, NUM_HAND};

/// Tunables of [`execute`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExecParams {
    /// Arm joint speed limit (rad/s). 0.5 rad/s is slow for the KR 5 sixx
    /// (rated 2.9–7.5 rad/s per axis) — a cautious reach-to-grasp speed
    /// at which the 0.02 s servo lag is ~10 mrad.
    pub arm_speed: f64,
    /// Hand joint speed limit (rad/s); the DLR/HIT II closes at ~1–2 rad/s.
    pub hand_speed: f64,
    /// Each segment's speed ramps from rest to the limits and back to rest
    /// over this long (s). 0.1 s = 50 control steps against the detector's
    /// 4-tap filter, so reaching full speed spreads the servos' torque
    /// change over 50 readings (the planned approaches of
    /// `planned_approaches_without_the_object_read_no_contact` respond
    /// 3.5–5.3e-4 N m against the 3e-3 threshold; with 0, constant speed
    /// per segment, 1.4–2.9e-3),
    /// while the fastest joint covers only 25 mrad in a ramp at 0.5 rad/s.
    pub ramp_time: f64,
    /// Hold the final targets this long after the last waypoint (s).
    pub settle_time: f64,
    /// After a [`Monitor`] stop, simulate this long with frozen targets (s).
    pub stop_time: f64,
    /// Freeze the object at its start pose (see the module doc).
    pub glued: bool,
}

impl Default for ExecParams {
    fn default() -> Self {
        ExecParams {
            arm_speed: 0.5,
            hand_speed: 1.0,
            ramp_time: 0.1,
            settle_time: 0.5,
            stop_time: 0.05,
            glued: false,
        }
    }
}

/// What a [`Monitor`] sees after each control step.
pub struct StepInfo<'a> {
    /// The state right after the step (its contact list and sensors are
    /// those MuJoCo computed for this step).
    pub data: &'a Data,
    /// The 15 hand actuator torque sensors (N m), [`crate::world::joints::HAND_JOINTS`] order.
    pub torques: [f64; NUM_HAND],
    /// Control steps taken so far (1 on the first call).
    pub step: usize,
    /// Simulated time since the execution started (s).
    pub time: f64,
    /// Where the commanded targets are: waypoint index + fraction of the
    /// next segment (e.g. 3.25), `trajectory.len() − 1` while settling.
    pub progress: f64,
}

/// A monitor's answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Continue,
    Stop,
}

/// Called every control step; may stop the motion.
pub trait Monitor {
    fn observe(&mut self, step: &StepInfo) -> Verdict;
}

impl<F: FnMut(&StepInfo) -> Verdict> Monitor for F {
    fn observe(&mut self, step: &StepInfo) -> Verdict {
        self(step)
    }
}

/// A monitor that never stops (open-loop execution, ELEMENTARY).
pub struct NoMonitor;

impl Monitor for NoMonitor {
    fn observe(&mut self, _: &StepInfo) -> Verdict {
        Verdict::Continue
    }
}

/// How an execution ended.
#[derive(Debug, Clone, PartialEq)]
pub enum ExecStatus {
    /// Every waypoint commanded and the settle time held.
    Completed,
    /// The monitor stopped the motion.
    Stopped,
    /// The trajectory was empty or not 21 values per waypoint.
    InvalidTrajectory(String),
    /// MuJoCo reported an error or warning (the Data is poisoned).
    SimulationError(String),
}

/// What a robot geom touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touched {
    Object,
    Table,
}

/// One (robot geom, object/table geom) pair MuJoCo reported in contact
/// during execution: the ground truth for testing the detector.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSeen {
    pub robot_geom: usize,
    pub other_geom: usize,
    pub touched: Touched,
    /// First control step (1-based) and time (s) with this pair in contact.
    pub first_step: usize,
    pub first_time: f64,
    /// Trajectory progress at the first contact (as [`StepInfo::progress`]).
    pub first_progress: f64,
    /// Control steps with this pair in contact.
    pub steps: usize,
    /// Deepest penetration seen (m, ≥ 0).
    pub max_depth: f64,
}

/// The outcome of [`execute`].
#[derive(Debug, Clone, PartialEq)]
pub struct Execution {
    pub status: ExecStatus,
    /// Trajectory progress when the motion ended (waypoint index + fraction;
    /// `trajectory.len() − 1` when completed).
    pub progress: f64,
    /// Control step at which the monitor stopped (None unless Stopped).
    pub stop_step: Option<usize>,
    /// Control steps taken (stop/settle steps included).
    pub steps: usize,
    /// Simulated time taken (s).
    pub time: f64,
    /// Measured planning joints at the end (rad, 21 values).
    pub final_q: Vec<f64>,
    /// Ground-truth robot contacts seen, in order of first appearance.
    pub contacts: Vec<ContactSeen>,
}

impl Execution {
    /// Any robot–object contact seen.
    pub fn touched_object(&self) -> bool {
        self.contacts.iter().any(|c| c.touched == Touched::Object)
    }

    /// Any robot–table contact seen.
    pub fn touched_table(&self) -> bool {
        self.contacts.iter().any(|c| c.touched == Touched::Table)
    }

    /// First control step with a robot–object contact.
    pub fn first_object_contact(&self) -> Option<&ContactSeen> {
        self.contacts
            .iter()
            .filter(|c| c.touched == Touched::Object)
            .min_by_key(|c| c.first_step)
    }
}

/// A fresh state of `world`: object at `world.initial_pose` (the ground
/// truth in a [`crate::grasp::scenario::Scenario`]), robot at `q0` (qpos and
/// servo targets, distal joints coupled), at rest, after `forward`.
pub fn start_data(world: &GraspWorld, q0: &[f64]) -> Result<Data> {
    let robot = GraspRobot::new(world)?;
    let mut d = world.new_data()?;
    robot.write_qpos(&mut d, q0)?;
    set_targets(world, &mut d, q0)?;
    d.forward()?;
    Ok(d)
}

/// Sets the 21 servo targets (arm + hand ctrl) to `q` (rad).
pub fn set_targets(world: &GraspWorld, data: &mut Data, q: &[f64]) -> Result<()> {
    anyhow::ensure!(q.len() == NUM_PLANNING, "{} targets given", q.len());
    let arm: [f64; NUM_ARM] = std::array::from_fn(|i| q[i]);
    let hand: [f64; NUM_HAND] = std::array::from_fn(|i| q[NUM_ARM + i]);
    world.set_arm_ctrl(data, &arm)?;
    world.set_hand_ctrl(data, &hand)
}

/// The measured planning joints (rad, 21 values).
pub fn measured_q(world: &GraspWorld, data: &Data) -> Result<Vec<f64>> {
    let arm = world.arm_q(data)?;
    let hand = world.hand_q(data)?;
    Ok(arm.iter().chain(hand.iter()).copied().collect())
}

/// Keeps the object fixed at `pose` (the `glued` mode).
pub(crate) struct Glue {
    joint: usize,
    dof: usize,
    pose: Isometry3<f64>,
}

impl Glue {
    pub(crate) fn new(world: &GraspWorld, data: &Data) -> Result<Glue> {
        Ok(Glue {
            joint: world.object_joint,
            dof: world.model.jnt_dofadr()[world.object_joint] as usize,
            pose: world.object_pose(data)?,
        })
    }

    pub(crate) fn hold(&self, data: &mut Data) -> Result<()> {
        data.set_free_joint_pose(self.joint, &self.pose)?;
        data.qvel_mut()[self.dof..self.dof + 6].fill(0.0);
        Ok(())
    }
}

/// Accumulates [`ContactSeen`] records step by step.
pub(crate) struct ContactLog {
    pub(crate) seen: Vec<ContactSeen>,
}

impl ContactLog {
    pub(crate) fn new() -> ContactLog {
        ContactLog { seen: Vec::new() }
    }

    pub(crate) fn record(
        &mut self,
        world: &GraspWorld,
        data: &Data,
        step: usize,
        time: f64,
        progress: f64,
    ) -> Result<()> {
        let rb = world.robot()?;
        let robot = |g: usize| rb.robot_geoms.contains(&g);
        let mut this_step: Vec<(usize, usize)> = Vec::new();
        for c in data.contacts() {
            let (r, o) = if robot(c.geom1) {
                (c.geom1, c.geom2)
            } else if robot(c.geom2) {
                (c.geom2, c.geom1)
            } else {
                continue;
            };
            let touched = if world.object_geoms.contains(&o) {
                Touched::Object
            } else if o == world.table_geom {
                Touched::Table
            } else {
                continue;
            };
            let depth = (-c.dist).max(0.0);
            match self
                .seen
                .iter_mut()
                .find(|s| s.robot_geom == r && s.other_geom == o)
            {
                Some(s) => {
                    s.max_depth = s.max_depth.max(depth);
                    if !this_step.contains(&(r, o)) {
                        s.steps += 1;
                    }
                }
                None => self.seen.push(ContactSeen {
                    robot_geom: r,
                    other_geom: o,
                    touched,
                    first_step: step,
                    first_time: time,
                    first_progress: progress,
                    steps: 1,
                    max_depth: depth,
                }),
            }
            this_step.push((r, o));
        }
        Ok(())
    }
}

/// Executes `trajectory` (waypoints of 21 planning joints, straight
/// segments between them) from the state in `data` (see [`start_data`]);
/// calls `monitor` every control step. `data` is left in the final state
/// (for [`crate::grasp::execution::lift`]). Never panics.
pub fn execute(
    world: &GraspWorld,
    data: &mut Data,
    trajectory: &[Vec<f64>],
    params: &ExecParams,
    monitor: &mut dyn Monitor,
) -> Execution {
    let mut out = Execution {
        status: ExecStatus::Completed,
        progress: 0.0,
        stop_step: None,
        steps: 0,
        time: 0.0,
        final_q: Vec::new(),
        contacts: Vec::new(),
    };
    if trajectory.is_empty() || trajectory.iter().any(|q| q.len() != NUM_PLANNING) {
        out.status = ExecStatus::InvalidTrajectory(format!(
            "{} waypoints, each must hold {NUM_PLANNING} joints",
            trajectory.len()
        ));
        return out;
    }
    if let Err(e) = run(world, data, trajectory, params, monitor, &mut out) {
        out.status = ExecStatus::SimulationError(format!("{e:#}"));
    }
    out.final_q = measured_q(world, data).unwrap_or_default();
    out
}

/// Per-joint speed limits (rad/s) in planning order.
fn speed_limits(p: &ExecParams) -> [f64; NUM_PLANNING] {
    std::array::from_fn(|j| {
        if j < NUM_ARM {
            p.arm_speed
        } else {
            p.hand_speed
        }
    })
}

/// The fraction of a segment commanded at the fraction `u` ∈ [0, 1] of its
/// time, for ramps taking the share `ramp` ∈ (0, ½] of it at each end: a
/// trapezoidal speed profile (constant acceleration from rest, cruise,
/// constant deceleration to rest; a triangle at `ramp` = ½).
pub fn segment_profile(u: f64, ramp: f64) -> f64 {
    let (u, r) = (u.clamp(0.0, 1.0), ramp.clamp(1e-9, 0.5));
    let cruise = 1.0 / (1.0 - r); // the speed between the ramps, in segments per segment time
    if u < r {
        cruise * u * u / (2.0 * r)
    } else if u > 1.0 - r {
        1.0 - cruise * (1.0 - u).powi(2) / (2.0 * r)
    } else {
        cruise * (u - r / 2.0)
    }
}

/// The share of an `n`-step segment's time that each of its ramps takes:
/// [`ExecParams::ramp_time`], at most half of it.
pub fn ramp_share(n: usize, params: &ExecParams, dt: f64) -> f64 {
    (params.ramp_time / (n as f64 * dt)).min(0.5)
}

/// Control steps for segment a → b with [`segment_profile`] at the speed
/// limits (≥ 1): the fastest joint's time at its limit plus one ramp, or a
/// triangle of two ramps that stays under the limit if that is shorter.
pub fn segment_steps(a: &[f64], b: &[f64], params: &ExecParams, dt: f64) -> usize {
    let v = speed_limits(params);
    let at_limit = a
        .iter()
        .zip(b)
        .zip(v.iter())
        .map(|((x, y), v)| (y - x).abs() / v.max(1e-9))
        .fold(0.0, f64::max);
    let ramp = params.ramp_time.max(0.0);
    let t = if at_limit >= ramp {
        at_limit + ramp
    } else {
        2.0 * (at_limit * ramp).sqrt()
    };
    ((t / dt).ceil() as usize).max(1)
}

fn run(
    world: &GraspWorld,
    data: &mut Data,
    traj: &[Vec<f64>],
    params: &ExecParams,
    monitor: &mut dyn Monitor,
    out: &mut Execution,
) -> Result<()> {
    let dt = world.model.timestep();
    let t0 = data.time();
    let glue = if params.glued {
        Some(Glue::new(world, data)?)
    } else {
        None
    };
    let mut stepper = Stepper {
        world,
        glue,
        log: ContactLog::new(),
        monitor,
        step: 0,
        t0,
    };
    // the motion; whatever ends it (a MuJoCo error too), the counts below are kept
    let motion = motion(&mut stepper, data, traj, params, dt, out);
    out.steps = stepper.step;
    out.time = data.time() - t0;
    out.contacts = stepper.log.seen;
    motion
}

/// One control step at a time: targets → mj_step → glue → log → monitor.
struct Stepper<'a> {
    world: &'a GraspWorld,
    glue: Option<Glue>,
    log: ContactLog,
    monitor: &'a mut dyn Monitor,
    /// Control steps taken so far.
    step: usize,
    /// Simulated time at the start of the execution (s).
    t0: f64,
}

impl Stepper<'_> {
    /// One control step towards the targets `q`; the monitor is asked only
    /// if `ask` (else the verdict is `Continue`).
    fn tick(&mut self, data: &mut Data, q: &[f64], progress: f64, ask: bool) -> Result<Verdict> {
        set_targets(self.world, data, q)?;
        data.step()?;
        if let Some(g) = &self.glue {
            g.hold(data)?;
        }
        self.step += 1;
        let time = data.time() - self.t0;
        self.log
            .record(self.world, data, self.step, time, progress)?;
        if !ask {
            return Ok(Verdict::Continue);
        }
        let info = StepInfo {
            data,
            torques: self.world.hand_torques(data)?,
            step: self.step,
            time,
            progress,
        };
        Ok(self.monitor.observe(&info))
    }
}

/// The motion: the trajectory, then settling at its end unless stopped; a
/// stop brakes.
fn motion(
    st: &mut Stepper,
    data: &mut Data,
    traj: &[Vec<f64>],
    params: &ExecParams,
    dt: f64,
    out: &mut Execution,
) -> Result<()> {
    let mut verdict = follow(st, data, traj, params, dt, out)?;
    if verdict == Verdict::Continue {
        verdict = settle(st, data, traj, params.settle_time, dt, out)?;
    }
    if verdict == Verdict::Stop {
        out.status = ExecStatus::Stopped;
        out.stop_step = Some(st.step);
        // brake: hold the measured angles (servos stop the arm where it is)
        let hold = measured_q(st.world, data)?;
        for _ in 0..(params.stop_time / dt).round() as usize {
            st.tick(data, &hold, out.progress, false)?;
        }
    }
    Ok(())
}

/// Follows the straight segments of `traj` at the speed limits, one target
/// per control step, until the monitor stops it; the last verdict.
fn follow(
    st: &mut Stepper,
    data: &mut Data,
    traj: &[Vec<f64>],
    params: &ExecParams,
    dt: f64,
    out: &mut Execution,
) -> Result<Verdict> {
    let mut verdict = Verdict::Continue;
    'segments: for (i, w) in traj.windows(2).enumerate() {
        let n = segment_steps(&w[0], &w[1], params, dt);
        let ramp = ramp_share(n, params, dt);
        for k in 1..=n {
            let s = segment_profile(k as f64 / n as f64, ramp);
            let q: Vec<f64> = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| a + s * (b - a))
                .collect();
            out.progress = i as f64 + s;
            verdict = st.tick(data, &q, out.progress, true)?;
            if verdict == Verdict::Stop {
                break 'segments;
            }
        }
    }
    Ok(verdict)
}

/// Holds the end of `traj` for `settle_time` unless the monitor stops it;
/// the verdict.
fn settle(
    st: &mut Stepper,
    data: &mut Data,
    traj: &[Vec<f64>],
    settle_time: f64,
    dt: f64,
    out: &mut Execution,
) -> Result<Verdict> {
    let last = (traj.len() - 1) as f64;
    out.progress = last;
    let goal = traj[traj.len() - 1].clone();
    for _ in 0..(settle_time / dt).round() as usize {
        if st.tick(data, &goal, last, true)? == Verdict::Stop {
            return Ok(Verdict::Stop);
        }
    }
    Ok(Verdict::Continue)
}
