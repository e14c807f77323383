//! Every tunable of the push planner, with its default and where it comes from.
//! Thesis values (§5.4.3) are marked "thesis"; the rest are ours, chosen for
//! MuJoCo 2.2 and the polyflap scene, and say why.

use std::time::Duration;

/// When the object counts as at rest (a stable pose, Alg. 4's "settle").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleParams {
    /// Linear speed below which the object is still (m/s). 0.05 m/s is the
    /// square root of Golem's PhysX `sleep_lin_vel_squared = 0.0025`.
    pub lin_speed: f64,
    /// Angular speed below which the object is still (rad/s). Golem:
    /// `sleep_ang_vel_squared = 0.0025` → 0.05 rad/s.
    pub ang_speed: f64,
    /// The object must stay still this long (s) to be settled: long enough that
    /// a slow start of a tip-over is not taken for rest.
    pub hold: f64,
    /// Give up settling after this long (s); the push is then discarded.
    pub max_time: f64,
}

impl Default for SettleParams {
    fn default() -> Self {
        SettleParams {
            lin_speed: 0.05,
            ang_speed: 0.05,
            hold: 0.2,
            max_time: 3.0,
        }
    }
}

/// Parameters of SAMPLE_RANDOM_ACTIONS, SIMULATE_ACTION and LOCAL_PUSH_PLANNER
/// (Alg. 2–4, §5.3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushParams {
    /// N: random pushes tried per local iteration. Thesis: 4, 8 or 12; 8 was best.
    pub n: usize,
    /// ε: the local planner stops once ρ(x_best, x_rand) < ε. Thesis: 0.01.
    pub epsilon: f64,
    /// ζ2: maximum pushes per RRT extension. Thesis: 3 (nRRT baseline: 1).
    pub zeta2: usize,
    /// ζ3: maximum failed local iterations (no useful push) per extension. Thesis: 3.
    pub zeta3: usize,
    /// d (m): the push line is extended this far beyond each surface point.
    /// The thesis gives no value; 5 cm = half the polyflap's 10 cm flange, so
    /// the tip starts clear of the object and pushes through it noticeably.
    pub extension: f64,
    /// Attempts per candidate before SAMPLE_RANDOM_ACTIONS gives that slot up.
    pub sample_attempts: usize,
    /// Δt (s) of Alg. 4: ρ to x_rand is checked every Δt during a push.
    /// 0.04 s = 20 MuJoCo steps of 2 ms, close to Golem's 30 fps simulation frame.
    pub dt: f64,
    /// Fingertip speed along the push line (m/s). Slow (Katana-like) pushes; our
    /// scene is stable up to 0.5 m/s (shared/MUJOCO-2.2.md).
    pub push_speed: f64,
    /// Waypoint spacing (m) of the joint-space push trajectory (`line_trajectory`).
    pub waypoint_step: f64,
    /// After the best point of a push the finger backs off along the push line by
    /// this much (m) at push speed, then returns home and the object settles.
    pub withdraw: f64,
    /// A push whose settled pose is within this ρ of the start pose "leaves the
    /// object where it was" and is discarded (§5.3.2). 1e-3 ≈ 1.4 mm or 0.36°.
    pub min_effect: f64,
    /// A rise of ρ smaller than this between two Δt checks is numerical noise,
    /// not "the first rise" of Alg. 4.
    pub rise_tolerance: f64,
    /// Settle thresholds (stable pose).
    pub settle: SettleParams,
    /// Minimum clearance (m) of the tip's lowest point above the table along
    /// the push line: pushes that would drive the tip into the table are not candidates.
    pub table_clearance: f64,
}

impl Default for PushParams {
    fn default() -> Self {
        PushParams {
            n: 8,
            epsilon: 0.01,
            zeta2: 3,
            zeta3: 3,
            extension: 0.05,
            sample_attempts: 200,
            dt: 0.04,
            push_speed: 0.1,
            waypoint_step: 0.005,
            withdraw: 0.03,
            min_effect: 1e-3,
            rise_tolerance: 1e-5,
            settle: SettleParams::default(),
            table_clearance: 0.0005,
        }
    }
}

impl PushParams {
    /// The thesis's "naive RRT" baseline (nRRT): one push per extension (ζ2 = 1), N = 8.
    pub fn nrrt() -> PushParams {
        PushParams {
            zeta2: 1,
            n: 8,
            ..PushParams::default()
        }
    }
}

/// Parameters of BUILD_RRT (Alg. 1, §5.3.1).
#[derive(Debug, Clone, PartialEq)]
pub struct RrtParams {
    /// ζ1: maximum number of tree nodes (including the root). Thesis: 2000.
    pub zeta1: usize,
    /// Optional cap on RRT iterations (x_rand draws), for budgets and tests.
    pub max_iterations: Option<usize>,
    /// Optional wall-time budget. Results then depend on machine speed.
    pub max_time: Option<Duration>,
    /// Probability that x_rand is the goal itself (goal bias). The thesis does
    /// not say; 0.1 is a common RRT choice (OMPL uses 0.05).
    pub goal_bias: f64,
    /// SATISFIED tolerances: thesis 6 cm and 9°.
    pub satisfied: crate::geometry::Satisfied,
    /// Tries to draw an x_rand inside the pusher's envelope before giving up an iteration.
    pub sample_tries: usize,
}

impl Default for RrtParams {
    fn default() -> Self {
        RrtParams {
            zeta1: 2000,
            max_iterations: None,
            max_time: None,
            goal_bias: 0.1,
            satisfied: crate::geometry::Satisfied::default(),
            sample_tries: 100,
        }
    }
}
