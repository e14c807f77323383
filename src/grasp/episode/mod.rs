//! [`run_strategy`]: the sequential re-planning loop of §6.3 / §7.3 in the
//! MuJoCo world, for one [`Strategy`] from one perceived [`Scenario`].
//!
//! ```text
//! belief ← the scenario's particles;  x ← x_root;  object at the ground truth
//! for i = 1 ..= max_iterations:
//!     p¹, p²..pᵏ ← estimate + hypotheses of the belief          (§6.3.1, §7.3.1)
//!     τ ← PRM from x to the target grasp at p¹ (plain or IG cost)  (§6.4.3)
//!     execute τ; the torque detector (Alg. 5) watches the approach
//!     ELEMENTARY: never stops → close, lift, done
//!     contact on the approach (x before x_open):
//!         stop; classify table / object by the finger's height;
//!         gate the belief to 10 cm around p¹ (see update::gate);
//!         update the belief with the contact and the quiet path (§6.4.4);
//!         back off along the executed path: past where the robot was
//!         0.1 s before the detection, then until clear of the new p¹ (or
//!         to x_root with --replan-from safe); x ← there; next iteration
//!     trajectory completed: fingers whose servos hold torque sense the object
//!         thumb + another finger → target grasp reached (§7.3.6): lift → done
//!         else an unexpected *absence* of contact: update, back off, next
//! ```
//!
//! The ground truth is only used to score (errors, lift), never to decide:
//! the detector reads the hand's torque sensors and the end-of-grasp check
//! reads the servo torques. Random draws (hypotheses, resampling) come from
//! the run's seed; the PRM seed of iteration i is the same for every
//! strategy, so ELEMENTARY and MYCROFT make the same first plan (the thesis
//! extrapolates ELEMENTARY from MYCROFT's first attempt, §7.4.1; here it is
//! run).
//!
//! The loop and the planning step are here; what the robot senses when an
//! execution ends and the belief update it feeds are in `sensing.rs`, the
//! moves between plans (back off, retreat, lift) in `motion.rs`.

mod motion;
mod sensing;

use std::collections::BTreeSet;
use std::sync::Mutex;
use std::time::Instant;

use nalgebra::Isometry3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::belief::history::ObservationHistory;
use crate::belief::hypotheses::Hypotheses;
use crate::belief::observation::{ObservationModel, Touched};
use crate::belief::reset::PriorReset;
use crate::belief::Belief;
use crate::grasp::execution::contact::{ContactDetector, Detection};
use crate::grasp::execution::execute::{
    execute, start_data, ExecStatus, Execution, NoMonitor, StepInfo, Verdict,
};
use crate::grasp::planning::planner::{
    plan_reach_to_grasp_from, start_config, PlanResult, PlannerParams, ReachProblem,
};
use crate::grasp::planning::probe::{self, Probe};
use crate::grasp::planning::robot::GraspRobot;
use crate::grasp::planning::space::PrmStatus;
use crate::grasp::scenario::Scenario;
use crate::grasp::scoring::grasp_error;
use crate::grasp::strategy::{
    Iteration, IterationEnd, ReplanFrom, RunStatus, Strategy, StrategyOutcome, StrategyParams,
};
use crate::mujoco::Data;
use crate::perception::PoseError;
use crate::planner_status::PlannerStatus;
use crate::seed::{derive_seed, stream};

/// Runs `strategy` on `s` (see the module doc). Never panics: MuJoCo and
/// planning failures end the run with a status.
pub fn run_strategy(
    s: &Scenario,
    strategy: Strategy,
    params: &StrategyParams,
    seed: u64,
) -> StrategyOutcome {
    run_strategy_observed(s, strategy, params, seed, &mut |_| {})
}

/// [`run_strategy`], calling `observer` after every iteration (progress).
pub fn run_strategy_observed(
    s: &Scenario,
    strategy: Strategy,
    params: &StrategyParams,
    seed: u64,
    observer: &mut dyn FnMut(&Iteration),
) -> StrategyOutcome {
    let t0 = Instant::now();
    warn_unmeasured_holding(s, params);
    let mut ep = match Episode::start(s, strategy, params, seed) {
        Ok(ep) => ep,
        Err(out) => return *out,
    };
    let limit = if strategy.replans() {
        params.max_iterations.max(1)
    } else {
        1
    };
    for index in 1..=limit {
        if let Next::Stop = ep.iterate(index, observer) {
            break;
        }
    }
    ep.finish(t0)
}

/// Warns once per object name when the finger test is on
/// ([`StrategyParams::check_holding`]) but the object's holding fingers were
/// never measured ([`crate::grasp::holding::prepare`], which the bench and
/// `spamplan grasp` call): without them every closing passes the test, and
/// the run would silently measure another terminal condition than the
/// bench's.
fn warn_unmeasured_holding(s: &Scenario, params: &StrategyParams) {
    static WARNED: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());
    if !params.check_holding || s.object.grasp.holding.is_some() {
        return;
    }
    let first = WARNED
        .lock()
        .map(|mut w| w.insert(s.object.name.clone()))
        .unwrap_or(false);
    if first {
        eprintln!(
            "warning: {}: the finger test is on but the object's holding fingers were not measured (grasp::holding::prepare), so its closings pass whenever they hold",
            s.object.name
        );
    }
}

/// The object's displacement from `perceived` to `now`: its origin's
/// distance (m) and the angle between its up axes (degrees).
fn displacement(perceived: &Isometry3<f64>, now: &Isometry3<f64>) -> (f64, f64) {
    let up = |p: &Isometry3<f64>| p.rotation * nalgebra::Vector3::z();
    (
        (now.translation.vector - perceived.translation.vector).norm(),
        up(perceived).angle(&up(now)).to_degrees(),
    )
}

/// Whether the loop goes on after an iteration.
enum Next {
    Continue,
    Stop,
}

/// What executing a plan left behind: the servo run, the detector's stop (if
/// any), the fingertip path while nothing was detected, and where along the
/// trajectory the robot was [`CLEAR_BEFORE_DETECTION`] before the detection.
struct Executed {
    exec: Execution,
    detection: Option<Detection>,
    path: Vec<Vec<Isometry3<f64>>>,
    clear_progress: Option<f64>,
}

/// How long before a detection the robot is taken to have been clear of
/// the object (s): the torque detector's latency from the first contact was
/// at most 42 ms on its held-out calibration set (`contact.rs`), so 0.1 s
/// before it the hand had not yet touched, whatever the belief says. A back-off
/// after an approach contact returns at least to there.
pub const CLEAR_BEFORE_DETECTION: f64 = 0.1;

/// One strategy run between iterations: the belief, the robot's state in the
/// world, and the outcome so far.
struct Episode<'a> {
    s: &'a Scenario,
    strategy: Strategy,
    params: &'a StrategyParams,
    seed: u64,
    rng: ChaCha8Rng,
    belief: Belief,
    /// Every reading the belief was updated with (the resample-move
    /// target's likelihood; empty without a prior or moves).
    history: Option<ObservationHistory>,
    /// The prior check of [`crate::belief::reset`] (with
    /// [`crate::belief::update::UpdateParams::prior_reset`] and a perceived belief).
    reset: Option<PriorReset>,
    robot: GraspRobot,
    data: Data,
    om: ObservationModel,
    ranges: Vec<(f64, f64)>,
    x_root: Vec<f64>,
    /// Where the next plan starts.
    x: Vec<f64>,
    /// The configurations the robot passed through from x_root to `x`.
    trail: Vec<Vec<f64>>,
    /// What the final error is scored on: the last estimate and the object's
    /// pose when it was made (contacts and the closing hand move it later).
    score: (Isometry3<f64>, Isometry3<f64>),
    out: StrategyOutcome,
    /// Probing closings chosen so far ([`StrategyParams::probe`]).
    probes_taken: usize,
}

impl<'a> Episode<'a> {
    /// The robot at x_root with its servos settled, the belief = the
    /// scenario's particles; Err(outcome) when the world cannot start.
    fn start(
        s: &'a Scenario,
        strategy: Strategy,
        params: &'a StrategyParams,
        seed: u64,
    ) -> Result<Self, Box<StrategyOutcome>> {
        let rng = ChaCha8Rng::seed_from_u64(derive_seed(seed, &[stream::GRASP_EPISODE]));
        let belief = s.belief.clone();
        let initial_estimate = estimate_of(s, &belief, &mut rng.clone());
        let mut out = StrategyOutcome {
            strategy,
            replan_from: params.replan_from,
            status: RunStatus::IterationLimit,
            success: false,
            first_attempt: false,
            iterations: Vec::new(),
            initial_error: s.error(&initial_estimate, &s.truth),
            final_error: s.error(&initial_estimate, &s.truth),
            grasp_error_linear: f64::NAN,
            grasp_error_deg: f64::NAN,
            quality: None,
            lift: None,
            plan_time: 0.0,
            total_time: 0.0,
        };
        let x_root = start_config(&s.object);
        let (Ok(robot), Ok(mut data), Ok(om)) = (
            GraspRobot::new(&s.world),
            start_data(&s.world, &x_root),
            ObservationModel::new(s.cloud.clone(), params.observation),
        ) else {
            out.status = RunStatus::Unstable;
            return Err(Box::new(out));
        };
        let Ok(ranges) = robot.ranges() else {
            out.status = RunStatus::Unstable;
            return Err(Box::new(out));
        };
        // the servos settle at x_root before anything moves (a fresh state sags
        // under gravity for ~0.1 s: a torque transient the detector would report)
        let settle = (params.exec.settle_time / s.world.model.timestep()).round() as usize;
        if data.step_n(settle).is_err() {
            out.status = RunStatus::Unstable;
            return Err(Box::new(out));
        }
        Ok(Episode {
            s,
            strategy,
            params,
            seed,
            rng,
            belief,
            history: s
                .prior
                .as_ref()
                .filter(|_| params.update.moves > 0)
                .map(|p| ObservationHistory::new(&om, &p.centre())),
            reset: (params.update.prior_reset && s.prior.is_some())
                .then(|| PriorReset::new(&s.belief)),
            robot,
            data,
            om,
            ranges,
            x: x_root.clone(),
            trail: Vec::new(),
            x_root,
            score: (initial_estimate, s.truth),
            out,
            probes_taken: 0,
        })
    }

    /// Iteration `index`: plan, execute, sense; then lift, or update the
    /// belief and back off for the next plan.
    fn iterate(&mut self, index: usize, observer: &mut dyn FnMut(&Iteration)) -> Next {
        let ti = Instant::now();
        let Ok(hyps) = self.s.hypotheses(&self.belief, &mut self.rng) else {
            self.out.status = RunStatus::NoPlan;
            return Next::Stop;
        };
        let est = hyps.poses[0];
        let truth_now = self.s.world.object_pose(&self.data).unwrap_or(self.s.truth);
        let error_before = self.s.error(&est, &truth_now);
        self.score = (est, truth_now);
        let mut probe = self.choose_probe(index, &hyps);
        let (mut plan, mut it) = self.plan(index, &hyps, error_before, probe.as_ref());
        if plan.is_none() && probe.is_some() {
            // the probe cannot be reached from here: reach for the grasp
            probe = None;
            let spent = (it.plan_time, it.plan_samples);
            (plan, it) = self.plan(index, &hyps, error_before, None);
            it.plan_time += spent.0;
            it.plan_samples += spent.1;
        }
        (it.object_moved, it.object_tilt_deg) = displacement(&self.s.truth, &truth_now);
        if plan.is_none() && it.plan_status == PrmStatus::InvalidStart && self.x != self.x_root {
            // the updated estimate overlaps where the robot withdrew to: go
            // all the way back the way it came, and plan from x_root
            if !self.retreat(&mut it) {
                it.end = IterationEnd::Unstable;
                return self.stop(it, ti, observer, RunStatus::Unstable);
            }
            let spent = (it.plan_time, it.plan_samples, it.exec_steps);
            (plan, it) = self.plan(index, &hyps, error_before, probe.as_ref());
            (it.object_moved, it.object_tilt_deg) = displacement(&self.s.truth, &truth_now);
            it.plan_time += spent.0;
            it.plan_samples += spent.1;
            it.exec_steps += spent.2;
        }
        let Some(plan) = plan else {
            return self.stop(it, ti, observer, RunStatus::NoPlan);
        };
        let Executed {
            exec,
            detection,
            path,
            clear_progress,
        } = self.execute(&plan, &mut it);
        if let ExecStatus::SimulationError(_) | ExecStatus::InvalidTrajectory(_) = exec.status {
            it.end = IterationEnd::Unstable;
            return self.stop(it, ti, observer, RunStatus::Unstable);
        }
        let _ = self.data.forward();
        let Some(obs) = self.sense(&exec, detection, path, probe.is_some(), &mut it) else {
            // the target grasp (or the open-loop end): score it and lift
            self.record(it, ti, observer);
            self.lift();
            return Next::Stop;
        };
        let est_after = self.update(&obs, &est, &mut it);
        if let (IterationEnd::GraspReached, Some((m, deg))) = (it.end, self.params.confirm_grasp) {
            // the closing passed the finger test: the target grasp if the
            // updated estimate is still the one it was planned for
            let moved = (est_after.translation.vector - est.translation.vector).norm() > m
                || est_after.rotation.angle_to(&est.rotation).to_degrees() > deg;
            if !moved {
                self.record(it, ti, observer);
                self.lift();
                return Next::Stop;
            }
            it.end = IterationEnd::EstimateMoved;
        }
        if !self.back_off(&plan, &exec, clear_progress, &est_after, &mut it) {
            it.end = IterationEnd::Unstable;
            return self.stop(it, ti, observer, RunStatus::Unstable);
        }
        self.record(it, ti, observer);
        Next::Continue
    }

    /// The probing closing of iteration `index` ([`StrategyParams::probe`]):
    /// considered at every iteration of a re-planning strategy but the last,
    /// up to [`probe::ProbeParams::probes`] chosen; predicted under poses
    /// drawn from the belief with the [`stream::GRASP_PROBE`] stream.
    fn choose_probe(&mut self, index: usize, hyps: &Hypotheses) -> Option<Probe> {
        let pp = self.params.probe?;
        if !self.strategy.replans()
            || self.probes_taken >= pp.probes
            || index >= self.params.max_iterations.max(1)
        {
            return None;
        }
        let s = self.s;
        let p1 = *hyps.poses.first()?;
        let particles: Vec<(Isometry3<f64>, f64)> = self
            .belief
            .particles
            .iter()
            .map(|q| (q.pose, q.weight))
            .collect();
        let mut rng =
            ChaCha8Rng::seed_from_u64(derive_seed(self.seed, &[stream::GRASP_PROBE, index as u64]));
        let drawn = Hypotheses::sample(&particles, &p1, pp.particles + 1, &mut rng).ok()?;
        let chosen = probe::choose(
            &s.world,
            &s.object,
            &s.cloud,
            &p1,
            &drawn.poses[1..],
            &self.params.planner,
            &pp,
        );
        self.probes_taken += usize::from(chosen.is_some());
        chosen
    }

    /// Plans from `x` to the target grasp at p¹ (or to `probe`'s closing),
    /// up to `plan_attempts` PRM seeds (the same seeds for every strategy);
    /// the iteration's record so far.
    fn plan(
        &mut self,
        index: usize,
        hyps: &Hypotheses,
        error_before: PoseError,
        probe: Option<&Probe>,
    ) -> (Option<PlanResult>, Iteration) {
        let (s, params) = (self.s, self.params);
        let mut plan: Option<PlanResult> = None;
        let (mut plan_time, mut samples) = (0.0, 0);
        let mut last_status = PrmStatus::NoPath;
        let mut last_why = None;
        // after a contact, first try to go on from where the robot is (§7.3.3)
        let planner = PlannerParams {
            direct_from_start: index > 1 && params.replan_from == ReplanFrom::Current,
            ..params.planner
        };
        for attempt in 0..params.plan_attempts.max(1) {
            let problem = ReachProblem {
                world: &s.world,
                object: probe.map_or(&s.object, |p| &p.object),
                cloud: &s.cloud,
                hyps,
                kind: self.strategy.cost(),
                start: &self.x,
            };
            let seed = derive_seed(self.seed, &[index as u64, attempt as u64]);
            let r = plan_reach_to_grasp_from(&problem, &planner, seed);
            plan_time += r.stats.time;
            samples += r.stats.samples;
            last_status = r.status;
            last_why = r.why.clone();
            if r.status.exact() {
                plan = Some(r);
                break;
            }
        }
        self.out.plan_time += plan_time;
        let mut it = Iteration::planned(index, last_status, plan_time, samples, error_before);
        it.plan_why = last_why;
        if let Some(p) = &plan {
            it.path_length = p.stats.path_length;
            it.information = p.stats.information_planned;
            it.closing_at = p.closing_index.unwrap_or(p.trajectory.len() - 1) as f64;
        }
        (plan, it)
    }

    /// Executes the plan; a re-planning strategy's torque detector watches
    /// the approach (up to the closing waypoint) and stops at a detection.
    fn execute(&mut self, plan: &PlanResult, it: &mut Iteration) -> Executed {
        let (s, params) = (self.s, self.params);
        let closing = it.closing_at;
        let mut detector = ContactDetector::new(params.detector);
        let mut path: Vec<Vec<Isometry3<f64>>> = Vec::new();
        let mut detection: Option<Detection> = None;
        // the targets' progress over the last CLEAR_BEFORE_DETECTION seconds
        let lookback = (CLEAR_BEFORE_DETECTION / s.world.model.timestep()).round() as usize;
        let mut recent: std::collections::VecDeque<f64> = std::collections::VecDeque::new();
        let mut clear_progress = None;
        let exec = if self.strategy.replans() {
            let world = &s.world;
            let grasp_wrist = self.score.0 * s.object.grasp.wrist_pose();
            let pass_contacts = self.last_contact_explained();
            let near_grasp = |data: &Data| {
                pass_contacts
                    || params.close_near_grasp.is_some_and(|(m, deg)| {
                        world.hand_base_pose(data).is_ok_and(|w| {
                            (w.translation.vector - grasp_wrist.translation.vector).norm() <= m
                                && w.rotation.angle_to(&grasp_wrist.rotation).to_degrees() <= deg
                        })
                    })
            };
            let mut monitor = |st: &StepInfo| -> Verdict {
                if recent.len() > lookback {
                    recent.pop_front();
                }
                recent.push_back(st.progress);
                let d = detector.push(&st.torques);
                if st.progress > closing {
                    return Verdict::Continue; // closing: contact is expected
                }
                if let Some(d) = d {
                    if near_grasp(st.data) {
                        // at the grasp already, or a contact the belief had
                        // explained: go on and close
                        return Verdict::Continue;
                    }
                    detection = Some(d);
                    // the oldest kept, or the motion's start if it is younger
                    clear_progress = Some(if recent.len() > lookback {
                        recent[0]
                    } else {
                        0.0
                    });
                    return Verdict::Stop;
                }
                if let Ok(tips) = world.fingertip_poses(st.data) {
                    path.push(tips.to_vec());
                }
                Verdict::Continue
            };
            execute(
                world,
                &mut self.data,
                &plan.trajectory,
                &params.exec,
                &mut monitor,
            )
        } else {
            execute(
                &s.world,
                &mut self.data,
                &plan.trajectory,
                &params.exec,
                &mut NoMonitor,
            )
        };
        it.exec_steps = exec.steps;
        it.progress = exec.progress;
        it.truth_contact = exec
            .first_object_contact()
            .is_some_and(|c| c.first_progress <= closing);
        Executed {
            exec,
            detection,
            path,
            clear_progress,
        }
    }

    /// Did the last iteration stop on an object contact the belief had
    /// explained ([`StrategyParams::pass_explained_contact`])? Its poses had
    /// predicted it alike, so the update kept its effective sample size and
    /// a re-plan from the estimate it barely moved meets it again.
    fn last_contact_explained(&self) -> bool {
        let Some(f) = self.params.pass_explained_contact else {
            return false;
        };
        self.out.iterations.last().is_some_and(|it| {
            it.end == IterationEnd::Contact
                && it.touched == Some(Touched::Object)
                && it.updated
                && it.ess >= f * self.belief.len() as f64
        })
    }

    /// Ends iteration `it` (started at `ti`): its time, the observer, the record.
    fn record(&mut self, mut it: Iteration, ti: Instant, observer: &mut dyn FnMut(&Iteration)) {
        it.time = ti.elapsed().as_secs_f64();
        observer(&it);
        self.out.iterations.push(it);
    }

    /// Ends the run after iteration `it` with `status`.
    fn stop(
        &mut self,
        it: Iteration,
        ti: Instant,
        observer: &mut dyn FnMut(&Iteration),
        status: RunStatus,
    ) -> Next {
        self.record(it, ti, observer);
        self.out.status = status;
        Next::Stop
    }

    /// The outcome: first-attempt success and the errors of the last estimate.
    fn finish(mut self, t0: Instant) -> StrategyOutcome {
        let s = self.s;
        let out = &mut self.out;
        out.first_attempt = out.success && out.iterations.len() == 1;
        out.final_error = s.error(&self.score.0, &self.score.1);
        let (gl, ga) = grasp_error(s, &self.score.0, &self.score.1);
        out.grasp_error_linear = gl;
        out.grasp_error_deg = ga;
        out.total_time = t0.elapsed().as_secs_f64();
        self.out
    }
}

/// The weighted estimate of a belief (the scenario's estimator).
fn estimate_of(s: &Scenario, belief: &Belief, rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    s.hypotheses(belief, rng)
        .map(|h| h.poses[0])
        .unwrap_or_else(|_| Isometry3::identity())
}
