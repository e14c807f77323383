//! The grasping strategies of §7.4 (and their Chapter 6 variants), their
//! tunables and what one run of a strategy records.
//!
//! | strategy       | cost (§6.4.2)            | on an unexpected contact          |
//! |----------------|--------------------------|-----------------------------------|
//! | ELEMENTARY     | plain c₂ (eq. 6.5)       | none: one open-loop attempt       |
//! | MYCROFT        | plain c₂                 | stop, update the belief, re-plan  |
//! | IR3ne          | information gain c̄₂ (6.6) | stop, update the belief, re-plan  |
//!
//! Re-planning starts from where the robot stopped, staying close to the
//! contact (Chapter 7, [`ReplanFrom::Current`]) or after withdrawing to the
//! start configuration (Chapter 6's ReGrasp / ReGrasp+IG,
//! [`ReplanFrom::Safe`]). The loop itself is [`crate::grasp::episode::run_strategy`].

use std::fmt;
use std::str::FromStr;

use nalgebra::Isometry3;

use crate::belief::observation::{ContactModel, ObservationParams, Touched};
use crate::belief::update::UpdateParams;
use crate::grasp::execution::contact::DetectorParams;
use crate::grasp::execution::execute::ExecParams;
use crate::grasp::execution::lift::{LiftParams, LiftResult};
use crate::grasp::execution::quality::QualityParams;
use crate::grasp::planning::cost::CostKind;
use crate::grasp::planning::planner::{PlanFailure, PlannerParams};
use crate::grasp::planning::probe::ProbeParams;
use crate::grasp::planning::space::PrmStatus;
use crate::perception::PoseError;
use crate::planner_status::PlannerStatus;

/// A grasping strategy of §7.4: a named combination of the A* cost it plans
/// with and its re-planning rule. Where re-planning starts is a run-wide
/// setting, [`StrategyParams::replan_from`]. A new strategy is a new value,
/// e.g. `Strategy::new("ig_openloop", "IG open loop", CostKind::InformationGain, false)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Strategy {
    name: &'static str,
    label: &'static str,
    cost: CostKind,
    replans: bool,
}

impl Strategy {
    /// One open-loop attempt with the plain cost (§7.4).
    pub const ELEMENTARY: Strategy =
        Strategy::new("elementary", "ELEMENTARY", CostKind::Plain, false);
    /// Plain cost; stops at an unexpected contact, updates the belief, re-plans.
    pub const MYCROFT: Strategy = Strategy::new("mycroft", "MYCROFT", CostKind::Plain, true);
    /// Information-gain cost; stops, updates the belief and re-plans.
    pub const IR3NE: Strategy = Strategy::new("ir3ne", "IR3ne", CostKind::InformationGain, true);
    /// The thesis's three, in its order.
    pub const ALL: [Strategy; 3] = [Strategy::ELEMENTARY, Strategy::MYCROFT, Strategy::IR3NE];

    /// A strategy named `name` (command line, CSVs) and `label` (charts).
    pub const fn new(
        name: &'static str,
        label: &'static str,
        cost: CostKind,
        replans: bool,
    ) -> Strategy {
        Strategy {
            name,
            label,
            cost,
            replans,
        }
    }

    /// The name used on the command line and in the CSVs.
    pub fn name(self) -> &'static str {
        self.name
    }

    /// The thesis's spelling (charts, reports).
    pub fn label(self) -> &'static str {
        self.label
    }

    /// The A* cost it plans with.
    pub fn cost(self) -> CostKind {
        self.cost
    }

    /// Does it stop and re-plan on unexpected contacts?
    pub fn replans(self) -> bool {
        self.replans
    }

    /// Position in [`Strategy::ALL`] (reports list strategies in that order);
    /// other strategies come after them.
    fn rank(self) -> usize {
        Strategy::ALL
            .iter()
            .position(|s| *s == self)
            .unwrap_or(Strategy::ALL.len())
    }

    /// Parses a comma-separated list or `all`.
    pub fn parse_list(s: &str) -> Result<Vec<Strategy>, String> {
        if s.trim() == "all" {
            return Ok(Strategy::ALL.to_vec());
        }
        let mut out: Vec<Strategy> = Vec::new();
        for part in s.split(',') {
            let st: Strategy = part.parse()?;
            if !out.contains(&st) {
                out.push(st);
            }
        }
        Ok(out)
    }
}

impl PartialOrd for Strategy {
    fn partial_cmp(&self, other: &Strategy) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Strategy {
    fn cmp(&self, other: &Strategy) -> std::cmp::Ordering {
        (self.rank(), self.name).cmp(&(other.rank(), other.name))
    }
}

impl fmt::Display for Strategy {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Strategy {
    type Err = String;
    fn from_str(s: &str) -> Result<Strategy, String> {
        let name = s.trim().to_ascii_lowercase();
        Strategy::ALL
            .into_iter()
            .find(|st| st.name == name)
            .ok_or_else(|| {
                format!("unknown strategy '{name}' (expected elementary, mycroft, ir3ne or all)")
            })
    }
}

/// Where re-planning starts after an unexpected contact (§6.3.3 vs §7.3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplanFrom {
    /// Chapter 7: back off along the executed path only until the hand is
    /// clear of the updated estimate, and plan from there.
    Current,
    /// Chapter 6: withdraw along the executed path to the start configuration.
    Safe,
}

impl ReplanFrom {
    pub fn name(self) -> &'static str {
        match self {
            ReplanFrom::Current => "current",
            ReplanFrom::Safe => "safe",
        }
    }
}

impl FromStr for ReplanFrom {
    type Err = String;
    fn from_str(s: &str) -> Result<ReplanFrom, String> {
        match s {
            "current" => Ok(ReplanFrom::Current),
            "safe" => Ok(ReplanFrom::Safe),
            o => Err(format!(
                "unknown re-plan start '{o}' (expected current or safe)"
            )),
        }
    }
}

/// Every tunable of one strategy run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrategyParams {
    /// Iterations (plan + execution) before the trial ends as a failure.
    pub max_iterations: usize,
    pub replan_from: ReplanFrom,
    pub planner: PlannerParams,
    pub exec: ExecParams,
    pub detector: DetectorParams,
    /// The belief update; by default with the finger-link contact model
    /// ([`StrategyParams::with_contact_model`]).
    pub update: UpdateParams,
    /// The observation model's parameters in the belief update: by default
    /// [`crate::belief::observation::FITTED_FINGER_OBSERVATION`], fitted to the simulated detector for
    /// the finger-link model. The information-gain cost's model and
    /// parameters are `planner.cost.contact_model` and `planner.observation`,
    /// by default the same ([`StrategyParams::with_information_model`]).
    pub observation: ObservationParams,
    pub lift: LiftParams,
    pub quality: QualityParams,
    /// A finger senses contact at the end of the closing when one of its
    /// flexion servos holds at least this torque (N m): the target grasp sets
    /// the fingers just past first contact, so a blocked finger holds
    /// kp × overshoot while a free one holds only its own weight (< 0.01 N m).
    pub grasp_contact_torque: f64,
    /// A detected finger this close to the table top (m) touched the table.
    pub table_margin: f64,
    /// The terminal condition's tolerance (m; ∞ = off, the default;
    /// [`GRASP_CHECK_M`] is the measured one): a closed grasp is accepted only if every sensed finger is
    /// within this gap of the estimated object and no unsensed finger is
    /// deeper than this inside it (thesis §7.3.6: the grasp is achieved
    /// *and* no unexpected contact occurred). Otherwise the closing is an
    /// observation, [`IterationEnd::GraspMismatch`]. The last iteration
    /// always lifts.
    pub grasp_check_m: f64,
    /// The terminal condition's finger test (on by default; thesis §7.3.6,
    /// the target grasp achieved): a closed grasp is accepted only if every
    /// finger the target grasp holds the object with
    /// ([`crate::grasp::holding`], the scenario's `object.grasp.holding`)
    /// senses it; otherwise the closing is an observation,
    /// [`IterationEnd::GraspMismatch`]. No test where the holding fingers
    /// were not measured. The last iteration always lifts.
    pub check_holding: bool,
    /// A contact on the approach with the wrist already this close to the
    /// planned grasp's wrist pose, (m, degrees), does not stop the motion:
    /// the hand goes on to the grasp and closes, and the terminal tests
    /// judge the closing (None = off, the default: every detection before
    /// the closing waypoint stops, thesis Alg. 5). The thesis names the
    /// case as its re-planning's limitation (§6.3.4: a contact "at the very
    /// last step of the trajectory", where "it is still possible to achieve
    /// the target grasp", still triggers re-planning). `--close-near-grasp`
    /// sets it to the grasp tolerance ([`crate::grasp::scoring::GRASP_TOLERANCE_M`],
    /// [`crate::grasp::scoring::GRASP_TOLERANCE_DEG`]). Measured at the 6 cm
    /// condition on the bench's first 20 scenarios per object
    /// (`results/grasp_6cm_20_close_near_grasp`, paired with
    /// `results/grasp_6cm_40_fingertip`, both with the fingertip contact
    /// model): no detectable difference, so it stays off.
    pub close_near_grasp: Option<(f64, f64)>,
    /// A contact the belief had explained does not stop the next approach
    /// (a fraction of the particles; None = off, the default, thesis Alg.
    /// 5). When an approach stopped on a detection whose update kept the
    /// effective sample size at or above this fraction of the particles,
    /// the belief's poses had predicted that contact alike: the update
    /// learned almost nothing, the estimate hardly moved, and a re-plan
    /// from it meets the same contact again (the 6 cm runs show such
    /// loops until the iterations run out, e.g. the thumb touching the jug
    /// at an ESS of 440–499 of 500, iteration after iteration, in
    /// `results/grasp_full`'s jug trial 7, 3 views, 6 cm). The next approach
    /// then lets detections pass, as [`StrategyParams::close_near_grasp`]
    /// does at the grasp: the hand goes on and closes, and the terminal
    /// tests judge the closing. `--pass-explained-contacts` sets
    /// [`EXPLAINED_CONTACT_ESS`]. Measured on the bench's 160 scenarios at
    /// 6 cm, 1 view (`results/grasp_6cm_40_explained` paired with
    /// `results/grasp_6cm_40_moves`): MYCROFT 94 against 93, IR3ne 99
    /// against 97 (McNemar p = 1.0 and 0.5), so off.
    pub pass_explained_contact: Option<f64>,
    /// The terminal condition judged under the updated belief, (m,
    /// degrees; None = off, the default): a closing that passes the finger
    /// test is also an observation; the belief is updated with its
    /// readings, and the grasp is accepted only if the new estimate lies
    /// within this distance of the estimate the grasp was planned for.
    /// Otherwise the robot believes its hand is not at the target grasp
    /// ([`IterationEnd::EstimateMoved`]) and re-plans (thesis §7.3.6: the
    /// target grasp achieved, by what the robot knows). The last iteration
    /// always lifts. `--confirm-grasp` sets it to the grasp tolerance
    /// ([`crate::grasp::scoring::GRASP_TOLERANCE_M`],
    /// [`crate::grasp::scoring::GRASP_TOLERANCE_DEG`]). Measured on 80
    /// paired 6 cm scenarios (`examples/sensor_ablation.rs`, study
    /// `confirm`, `results/confirm_ablation.md`, with the finger test):
    /// MYCROFT 35 against 40 (McNemar p = 0.36), IR3ne 31 against 36
    /// (p = 0.38), both with more iterations (sign test p < 0.001): no
    /// detectable difference, so off.
    pub confirm_grasp: Option<(f64, f64)>,
    /// Probing closings (None = off, the default;
    /// [`crate::grasp::planning::probe`]): before a plan, a re-planning
    /// strategy may close the hand away from the target grasp, where the
    /// belief's poses disagree most about what it would sense and more than
    /// at the grasp; it updates the belief with the readings
    /// ([`IterationEnd::Probe`]) and backs off. `--probe` sets the defaults.
    /// Measured (`examples/sensor_ablation.rs`, study `probe`,
    /// `results/probe_ablation.md`): MYCROFT 41/80 against 40/80 (McNemar
    /// p = 1.0), IR3ne 41/80 against 36/80 (p = 0.36): no detectable
    /// difference, so off.
    pub probe: Option<ProbeParams>,
    /// PRM seeds tried per iteration before it counts as a planning failure.
    pub plan_attempts: usize,
    /// Keep the belief before/after each update (for pictures).
    pub keep_beliefs: bool,
}

/// The terminal condition's measured tolerance (m), 4 mm (`bench
/// --grasp-check 4`; the default is off): less than the depth a finger
/// closed to its target (first contact + 0.04–0.2 rad) would reach inside
/// the object had it met nothing, and more than the pad's compliance.
/// Measured at the 6 cm condition (`examples/sensor_ablation.rs`, study
/// `terminal`, `results/terminal_ablation.md`, 40 paired scenarios over the
/// four objects): MYCROFT 23/40 with it against 12/40 lifting whenever
/// thumb + a finger hold (McNemar p = 0.003), 21/40 with 1 cm; on the
/// coke bottle and the spray bottle 19/20 against 7/20, on the jug and the
/// stapler 4/20 against 5/20. It is off by default because it rejects the
/// jug's closings at or near the true pose (`spamplan grasp --object jug
/// --views 0 --strategy mycroft --seed 3 --grasp-check 4` rejects a
/// closing at an estimate 5.9 mm off; at
/// 0 cm, 1 view, 4/10 against 7/10 at both 4 mm and 1 cm): fingers in the
/// jug's mouth read as 17–36 mm inside the estimated object, because the
/// nearest model-cloud point's normal, on a cloud seen from outside, is
/// the outer wall's. Measuring the fingers against the object's MJCF
/// geometry instead (tried, not kept) did not cure it: the rim closing
/// itself pushes the jug, so its sensed fingers end up millimetres from the
/// surface at the estimate. The default terminal test is the finger test,
/// [`StrategyParams::check_holding`], which needs no tolerance.
pub const GRASP_CHECK_M: f64 = 0.004;

/// [`StrategyParams::pass_explained_contact`]'s fraction: 0.9, a contact
/// that rules out at most about a tenth of the belief's weight (set before
/// any run, not fitted).
pub const EXPLAINED_CONTACT_ESS: f64 = 0.9;

/// The strategies' belief update: resample-move with this many
/// Metropolis–Hastings sweeps per update ([`crate::belief::moves`]), against
/// the perception prior times every reading so far; `--moves 0` is the
/// sequential filter with its jitter kernel ([`crate::belief::update`]).
///
/// Why: the sequential filter keeps what the camera said only as particle
/// counts, and its kernel then spreads the few survivors where no reading
/// constrains them (the jug's heading, the stapler's position along its
/// length). On the bench's 160 scenarios at 6 cm, 1 view
/// (`results/grasp_6cm_40` against `results/grasp_6cm_40_moves`, `cargo
/// run --release --example grasp_runs_paired -- results/grasp_6cm_40
/// results/grasp_6cm_40_moves`), MYCROFT succeeded in 93 against 79
/// (discordant 25 vs 11, exact McNemar p = 0.029) with fewer iterations
/// (4.35 against 4.89, sign test p = 0.008), IR3ne in 97 against 81
/// (26 vs 10, p = 0.011); first measured on the bench's first 20 scenarios
/// per object (`results/resample_move_ablation.md`).
pub const DEFAULT_MOVES: usize = 5;

impl Default for StrategyParams {
    fn default() -> Self {
        StrategyParams {
            max_iterations: 10,
            replan_from: ReplanFrom::Current,
            planner: PlannerParams::default(),
            exec: ExecParams::default(),
            detector: DetectorParams::default(),
            update: UpdateParams {
                moves: DEFAULT_MOVES,
                ..UpdateParams::default()
            },
            observation: ObservationParams::default(),
            lift: LiftParams::default(),
            quality: QualityParams::default(),
            grasp_contact_torque: 0.02,
            table_margin: 0.015,
            grasp_check_m: f64::INFINITY,
            check_holding: true,
            close_near_grasp: None,
            pass_explained_contact: None,
            confirm_grasp: None,
            probe: None,
            plan_attempts: 2,
            keep_beliefs: false,
        }
        .with_contact_model(ContactModel::FingerLinks)
        .with_information_model(ContactModel::FingerLinks)
    }
}

impl StrategyParams {
    /// These parameters with the belief update's contact model `model` and
    /// its parameters: §6.4.1's fingertip pads with [`crate::belief::observation::CONTACT_OBSERVATION`],
    /// or each finger's links with [`crate::belief::observation::FITTED_FINGER_OBSERVATION`] (the
    /// default).
    ///
    /// Why the links by default: the hand's torque detector fires on
    /// contact anywhere on a finger, and at the observation a quarter of
    /// the fingers touching the object have not fired yet. At the true pose
    /// the fingertip model judged the readings of 1720 finger observations
    /// with log-likelihood −1447, the fitted link model with −521
    /// (`examples/contact_model_fit.rs`); under the fingertip model a
    /// touching finger that has not fired costs the true pose the clamp
    /// ε = 10⁻³. On the bench's 160 scenarios at 6 cm (the IG cost on the
    /// fingertips in both runs) MYCROFT succeeded in 82 against 67
    /// (discordant 23 vs 8, McNemar p = 0.011) and IR3ne in 71 against 66
    /// (p = 0.47), both with fewer iterations (sign test p = 0.048 and
    /// 0.033; `results/grasp_6cm_40_ig_fingertip` against
    /// `results/grasp_6cm_40_fingertip`).
    pub fn with_contact_model(mut self, model: ContactModel) -> Self {
        self.update.contact_model = model;
        self.observation = model.parameters();
        self
    }

    /// These parameters with the information-gain cost's contact model
    /// `model` (eq. 6.7's `h`) and its parameters, paired as in
    /// [`Self::with_contact_model`]. By default the update's model: one
    /// sensor model for the prediction and the update. On 80 paired 6 cm
    /// scenarios with the default update, IR3ne with the IG cost on the
    /// fingertips or on the finger links succeeded in 26 each (discordant
    /// 2 vs 2; `examples/sensor_ablation.rs`, study `ig-links`): no
    /// detectable difference, so nothing argues for two models.
    pub fn with_information_model(mut self, model: ContactModel) -> Self {
        self.planner.cost.contact_model = model;
        self.planner.observation = model.parameters();
        self
    }
}

/// How one iteration's execution ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IterationEnd {
    /// The detector stopped the approach: an unexpected contact.
    Contact,
    /// The trajectory completed and thumb + another finger sense the object.
    GraspReached,
    /// The trajectory completed but too few fingers sense the object: an
    /// unexpected (absent) observation.
    TooFewContacts,
    /// The trajectory completed and thumb + another finger sense the
    /// object, but not with every finger the target grasp holds it with
    /// ([`StrategyParams::check_holding`]), or the fingers disagree with the
    /// estimate ([`StrategyParams::grasp_check_m`]): an observation, not a
    /// grasp.
    GraspMismatch,
    /// The closing passed the finger test, but the belief updated with its
    /// readings puts the estimate farther than
    /// [`StrategyParams::confirm_grasp`] from the one the grasp was planned
    /// for: an observation, not the target grasp.
    EstimateMoved,
    /// A probing closing ([`StrategyParams::probe`]) completed: an
    /// observation away from the target grasp.
    Probe,
    /// Open loop (ELEMENTARY): executed to the end whatever happened.
    OpenLoop,
    /// No plan in `plan_attempts` PRM seeds.
    NoPlan,
    /// MuJoCo error or warning during the execution.
    Unstable,
}

impl IterationEnd {
    pub fn name(self) -> &'static str {
        match self {
            IterationEnd::Contact => "contact",
            IterationEnd::GraspReached => "grasp_reached",
            IterationEnd::TooFewContacts => "too_few_contacts",
            IterationEnd::GraspMismatch => "grasp_mismatch",
            IterationEnd::EstimateMoved => "estimate_moved",
            IterationEnd::Probe => "probe",
            IterationEnd::OpenLoop => "open_loop",
            IterationEnd::NoPlan => "no_plan",
            IterationEnd::Unstable => "unstable",
        }
    }
}

/// Particle poses and the fingertips around one belief update (pictures).
#[derive(Debug, Clone, PartialEq)]
pub struct BeliefSnapshot {
    pub before: Vec<Isometry3<f64>>,
    pub after: Vec<Isometry3<f64>>,
    pub estimate_before: Isometry3<f64>,
    pub estimate_after: Isometry3<f64>,
    pub truth: Isometry3<f64>,
    /// Fingertip pads at the observation and which ones read contact.
    pub tips: Vec<Isometry3<f64>>,
    pub contact: Vec<bool>,
    /// Each finger's links as spheres (world centre, radius m) at the
    /// observation, same order as `contact`.
    pub fingers: Vec<crate::geometry::Spheres>,
}

/// One plan + execution (+ belief update) of a strategy.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// 1-based.
    pub index: usize,
    pub end: IterationEnd,
    pub plan_status: PrmStatus,
    /// Why the last planning attempt was invalid, if it was.
    pub plan_why: Option<PlanFailure>,
    pub plan_time: f64,
    pub plan_samples: usize,
    pub path_length: f64,
    /// Σ(1 − J) of the planned part (0 for the plain cost's bookkeeping).
    pub information: f64,
    /// Fingers the detector (or the end-of-grasp torques) reported.
    pub fingers: [bool; 5],
    /// What the contact touched (None: no contact sensed).
    pub touched: Option<Touched>,
    /// MuJoCo's ground truth: a robot–object contact before the hand closed.
    pub truth_contact: bool,
    /// Estimate error against the (current) ground truth before and after
    /// the update (equal when nothing was updated).
    pub error_before: PoseError,
    pub error_after: PoseError,
    /// How far the robot had moved the object from where it was perceived
    /// when this iteration began: its origin's displacement (m) and the
    /// tilt of its up axis (degrees; 0 for a turn about the vertical, about
    /// 90 when knocked over). The belief models a static object.
    pub object_moved: f64,
    pub object_tilt_deg: f64,
    pub updated: bool,
    pub recovered: bool,
    /// After the update the belief was reset to the perception prior
    /// weighted by every reading ([`crate::belief::reset`]).
    pub reset: bool,
    /// The start was invalid for the updated estimate: the robot went back
    /// to x_root along the way it came before this iteration's plan.
    pub retreated: bool,
    /// Effective sample size before resampling.
    pub ess: f64,
    pub exec_steps: usize,
    /// Where the execution ended along the trajectory (waypoint index +
    /// fraction) and where the hand starts closing (x_open's index).
    pub progress: f64,
    pub closing_at: f64,
    /// Wall time of the iteration (plan + execution + update, s).
    pub time: f64,
    pub snapshot: Option<BeliefSnapshot>,
}

impl Iteration {
    /// Why this iteration's plan failed, as one clause with its numbers;
    /// None when it planned.
    pub fn plan_reason(&self) -> Option<String> {
        if self.plan_status.exact() {
            return None;
        }
        Some(match &self.plan_why {
            Some(why) => why.short(),
            None => format!(
                "no roadmap path to the grasp in {} samples",
                self.plan_samples
            ),
        })
    }

    /// The plan's status with its reason, e.g. `InvalidGoal: grasp wrist
    /// pose out of reach by 0.310 m and 12.0°` (CSVs).
    pub fn plan_status_text(&self) -> String {
        match self.plan_reason() {
            Some(r) => format!("{:?}: {r}", self.plan_status),
            None => format!("{:?}", self.plan_status),
        }
    }

    /// Iteration `index` after planning, before anything is executed.
    pub fn planned(
        index: usize,
        plan_status: PrmStatus,
        plan_time: f64,
        plan_samples: usize,
        error_before: PoseError,
    ) -> Iteration {
        Iteration {
            index,
            end: IterationEnd::NoPlan,
            plan_status,
            plan_why: None,
            plan_time,
            plan_samples,
            path_length: 0.0,
            information: 0.0,
            fingers: [false; 5],
            touched: None,
            truth_contact: false,
            error_before,
            error_after: error_before,
            object_moved: 0.0,
            object_tilt_deg: 0.0,
            updated: false,
            recovered: false,
            reset: false,
            retreated: false,
            ess: 0.0,
            exec_steps: 0,
            progress: 0.0,
            closing_at: 0.0,
            time: 0.0,
            snapshot: None,
        }
    }
}

/// How a strategy run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunStatus {
    /// Lifted and held.
    Success,
    /// The grasp was reached (or executed open loop) but the lift failed.
    LiftFailed,
    /// `max_iterations` used up without reaching the grasp.
    IterationLimit,
    /// No plan found.
    NoPlan,
    /// MuJoCo became unstable.
    Unstable,
}

impl RunStatus {
    pub fn name(self) -> &'static str {
        match self {
            RunStatus::Success => "success",
            RunStatus::LiftFailed => "lift_failed",
            RunStatus::IterationLimit => "iteration_limit",
            RunStatus::NoPlan => "no_plan",
            RunStatus::Unstable => "unstable",
        }
    }
}

/// Everything one strategy run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct StrategyOutcome {
    pub strategy: Strategy,
    pub replan_from: ReplanFrom,
    pub status: RunStatus,
    /// The object was lifted and held (the executor's verdict); the thesis's
    /// success also needs [`StrategyOutcome::converged`]
    /// ([`StrategyOutcome::thesis_success`]).
    pub success: bool,
    /// Lifted with a single iteration.
    pub first_attempt: bool,
    pub iterations: Vec<Iteration>,
    /// Estimate error against the ground truth at the start and at the end
    /// (the end's truth is where the object is then: contacts may push it).
    pub initial_error: PoseError,
    pub final_error: PoseError,
    /// Grasp-configuration error (§7.3.6): the wrist of the target grasp at
    /// the final estimate vs at the ground truth (m, degrees), modulo the
    /// symmetry of a solid of revolution.
    pub grasp_error_linear: f64,
    pub grasp_error_deg: f64,
    /// Ferrari–Canny ε of the reached grasp before the lift (None: not reached).
    pub quality: Option<f64>,
    pub lift: Option<LiftResult>,
    pub plan_time: f64,
    pub total_time: f64,
}

impl StrategyOutcome {
    /// The run's status name, a `no_plan` followed by its last plan's
    /// reason (`no_plan: InvalidStart: start collides: …`).
    pub fn status_text(&self) -> String {
        let reason = (self.status == RunStatus::NoPlan)
            .then(|| self.iterations.last())
            .flatten()
            .filter(|it| !it.plan_status.exact());
        match reason {
            Some(it) => format!("{}: {}", self.status.name(), it.plan_status_text()),
            None => self.status.name().to_string(),
        }
    }

    /// The hand reached the target grasp on the true object (§7.3.6):
    /// [`crate::grasp::scoring::converged`] on the grasp error.
    pub fn converged(&self) -> bool {
        crate::grasp::scoring::converged(self.grasp_error_linear, self.grasp_error_deg)
    }

    /// The thesis's success: converged to the target grasp and lifted.
    pub fn thesis_success(&self) -> bool {
        self.success && self.converged()
    }

    pub fn n_iterations(&self) -> usize {
        self.iterations.len()
    }

    /// Mean planning time per iteration (s).
    pub fn plan_time_per_iteration(&self) -> f64 {
        self.plan_time / self.iterations.len().max(1) as f64
    }
}
