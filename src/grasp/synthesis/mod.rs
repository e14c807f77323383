//! Grasp synthesis behind `spamplan object grasp`: a target grasp for an
//! object that has none, searched in MuJoCo.
//!
//! 1. **Candidates** ([`candidates`]): the hand points down onto one of the
//!    points a hand from above meets first (the highest point of each 1 cm
//!    column of the model cloud, in the upper half of the object's height;
//!    farthest-point spread), at several palm headings and several depths
//!    of that point into the hand's grasp centre (the midpoint between the
//!    open thumb's pad and the open fingers' pads).
//! 2. **Cheap filters**, with the object at rest in the middle of the
//!    placement region: the arm reaches the wrist pose (the planner's IK);
//!    the open hand there clears the object by the planner's ρ_term plus
//!    [`SynthesisParams::scan_margin_sigmas`] of the scan's noise; the
//!    approach start, 10 cm back along the approach, clears it by ρ (the
//!    rules of `spamplan object check`).
//! 3. **Closing** ([`closing`]): the servos close every finger towards a
//!    fist on the fixed object; first-contact angles plus an overshoot become
//!    the joint targets. A candidate needs the thumb and two fingers on the
//!    object; they are ranked by fingers on the object, then by the
//!    Ferrari–Canny ε of the closed hand.
//! 4. **Lift tests**: the best [`SynthesisParams::shortlist`] run the
//!    ELEMENTARY strategy with the true pose (plan from the home pose,
//!    execute, close, lift: what `spamplan grasp --views 0` runs) at
//!    [`SynthesisParams::first_placements`] random placements; the best
//!    [`SynthesisParams::finalists`] at [`SynthesisParams::placements`] in
//!    all, and under [`SynthesisParams::perturbations`] perturbed beliefs
//!    (±5 mm along a random horizontal direction, ±5° about the vertical:
//!    robustness to a small pose error).
//!    If none of the shortlist lifts, a second round of steps 1–4 tries
//!    deeper grasp centres ([`SynthesisParams::deeper`]: a tall, heavy
//!    object is held lower), and the finalists come from both rounds.
//! 5. **The winner** has the most lifts, then the most robust lifts, then the
//!    highest mean ε; its reachability over the placement region is
//!    measured as `object check` does.
//!
//! Candidates are evaluated in parallel (rayon) and collected in their
//! order, and every placement and perturbation comes from the seed's
//! [`crate::seed::stream::GRASP_SYNTHESIS`] stream, so a seed gives the same
//! grasp at any thread count; only [`SynthesisParams::budget`] (wall
//! seconds) can cut the search short, and the result says when it did.

pub mod candidates;
pub mod closing;
pub mod grasp_file;

use std::time::Instant;

use anyhow::{bail, Result};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::belief::hypotheses::Hypotheses;
use crate::belief::{Belief, Particle};
use crate::grasp::check::{check_grasp, link_clearances, robot_links};
use crate::grasp::episode::run_strategy;
use crate::grasp::planning::collision::LinkShape;
use crate::grasp::planning::planner::arm_ik;
use crate::grasp::planning::problem::PlannerParams;
use crate::grasp::scenario::Scenario;
use crate::grasp::strategy::{Strategy, StrategyParams};
use crate::perception::model::ObjectModel;
use crate::seed::{derive_seed, stream};
use crate::world::joints::{ARM_READY, NUM_ARM, NUM_HAND};
use crate::world::object::{Grasp, GraspSpec, HandJoints, PreGrasp};
use candidates::{Candidate, CandidateParams};
use closing::{close_on, Closed, ClosingParams};

/// Tunables of the search (units in the field docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisParams {
    pub candidates: CandidateParams,
    /// Grasp-centre depths (m) of the second round, tried only when no
    /// shortlisted grasp of the first lifts.
    pub deeper: Vec<f64>,
    pub closing: ClosingParams,
    /// Pre-grasp: the wrist this far back along the approach (m), hand open.
    pub pregrasp_distance: f64,
    /// At most this many filtered candidates are closed (evenly spread over
    /// the filtered list).
    pub max_closing: usize,
    /// Closed candidates that get the first lift tests.
    pub shortlist: usize,
    pub first_placements: usize,
    /// Candidates that get the full test.
    pub finalists: usize,
    /// Lift-test placements of a finalist in all (the first ones included).
    pub placements: usize,
    /// Perturbed-belief lift tests of a finalist.
    pub perturbations: usize,
    /// The perturbation's size: translation (m) and turn about the vertical (rad).
    pub perturb_pos: f64,
    pub perturb_yaw: f64,
    /// Wall-clock budget (s); the search stops starting new stages past it.
    pub budget: f64,
    /// Clearance the open hand must keep at the target beyond the planner's
    /// ρ_term, in units of the model scan's depth-noise σ. The bench and
    /// `grasp` scan the model with their own seed, and another scan's
    /// nearest points to the hand can lie a few σ closer: the cereal box's
    /// grasp synthesized without a margin cleared its own scan and was
    /// refused (InvalidGoal) against the bench's in every trial. Default 3
    /// (5.7 mm at the sensor's σ_z of 1.9 mm at 1 m): the least of n Gaussian deviates passes −3σ
    /// only for n beyond several hundred points.
    pub scan_margin_sigmas: f64,
}

impl Default for SynthesisParams {
    fn default() -> Self {
        SynthesisParams {
            candidates: CandidateParams::default(),
            deeper: vec![0.06, 0.08],
            closing: ClosingParams::default(),
            pregrasp_distance: 0.1,
            max_closing: 48,
            shortlist: 6,
            first_placements: 3,
            finalists: 2,
            placements: 10,
            perturbations: 4,
            perturb_pos: 0.005,
            perturb_yaw: 5f64.to_radians(),
            budget: 300.0,
            scan_margin_sigmas: 3.0,
        }
    }
}

/// How one grasp did in the lift tests.
#[derive(Debug, Clone, PartialEq)]
pub struct Scores {
    /// Lifted at the true pose / tested placements.
    pub lifts: usize,
    pub placements: usize,
    /// Lifted with a perturbed belief / perturbations tested.
    pub robust: usize,
    pub perturbations: usize,
    /// Mean ε of the lifted true-pose grasps (0 when none lifted).
    pub epsilon: f64,
    /// Placements of `object check` where the arm reaches the grasp / checked.
    pub reachable: usize,
    pub checked: usize,
}

impl Scores {
    /// Orders grasps: lifts, then robust lifts, then ε.
    fn key(&self) -> (usize, usize, i64) {
        (self.lifts, self.robust, (self.epsilon * 1e9) as i64)
    }
}

/// What the search found.
#[derive(Debug, Clone)]
pub struct Synthesis {
    pub grasp: GraspSpec,
    pub scores: Scores,
    /// Candidates generated, passing the filters, closed with thumb + 2 fingers on the object.
    pub generated: usize,
    pub filtered: usize,
    pub closed: usize,
    /// Candidates lift-tested.
    pub lift_tested: usize,
    pub seconds: f64,
    /// The budget stopped the search before its last stage.
    pub budget_hit: bool,
}

/// The hand's grasp centre in the hand_base frame (module docs, step 1).
pub fn grasp_centre(m: &ObjectModel) -> Result<Vector3<f64>> {
    let w = &m.world;
    let mut d = w.new_data()?;
    w.set_arm(&mut d, &ARM_READY)?;
    w.set_hand(&mut d, &[0.0; NUM_HAND])?;
    d.forward()?;
    let tips = w.fingertip_poses(&d)?;
    let fingers: Vector3<f64> = tips[1..]
        .iter()
        .map(|t| t.translation.vector)
        .sum::<Vector3<f64>>()
        / 4.0;
    let mid = Point3::from(0.5 * (tips[0].translation.vector + fingers));
    Ok(w.hand_base_pose(&d)?.inverse_transform_point(&mid).coords)
}

/// The object-frame vertical of `m` resting on the table.
fn up_of(m: &ObjectModel) -> Vector3<f64> {
    m.rest.orientation.inverse() * Vector3::z()
}

/// The grasp file for wrist `wrist` and joints `joints` (pre-grasp: back
/// along the approach, hand open).
pub fn grasp_spec(
    m: &ObjectModel,
    wrist: &Isometry3<f64>,
    joints: HandJoints,
    params: &SynthesisParams,
) -> GraspSpec {
    let q = wrist.rotation.into_inner();
    let off = up_of(m) * params.pregrasp_distance;
    GraspSpec {
        model_views: m.spec.grasp.model_views,
        grasp: Grasp {
            wrist_pos: wrist.translation.vector.into(),
            wrist_quat: [q.w, q.i, q.j, q.k],
            joints,
        },
        pregrasp: PreGrasp {
            wrist_offset: off.into(),
            joints: HandJoints::from_array(&[0.0; NUM_HAND]),
        },
        holding: None,
    }
}

/// Step 2 for one candidate: the arm configuration at its wrist pose, or
/// None when a filter rejects it (`links`: the robot's link bounds).
fn passes_filters(
    m: &ObjectModel,
    links: &[LinkShape],
    pose: &Isometry3<f64>,
    c: &Candidate,
    planner: &PlannerParams,
    params: &SynthesisParams,
) -> Option<[f64; NUM_ARM]> {
    let w = &m.world;
    let mut d = w.new_data().ok()?;
    let clear = |wrist: &Isometry3<f64>, need: f64, d: &mut crate::mujoco::Data| {
        let arm = arm_ik(w, &(pose * wrist), &ARM_READY, &planner.ik)?;
        w.set_arm(d, &arm).ok()?;
        w.set_hand(d, &[0.0; NUM_HAND]).ok()?;
        d.forward().ok()?;
        let c = link_clearances(w, links, d, &m.model.points, pose).ok()?;
        (c.first()?.clearance >= need).then_some(arm)
    };
    let scan_sigma = (m.params.camera.sensor).sigma_z(m.params.layout.distance, 0.0);
    let margin = params.scan_margin_sigmas * scan_sigma;
    let arm = clear(&c.wrist, planner.terminal_safety_radius + margin, &mut d)?;
    let back = Translation3::from(up_of(m) * params.pregrasp_distance) * c.wrist;
    clear(&back, planner.collision.safety_radius, &mut d)?;
    Some(arm)
}

/// One lift test's outcome: lifted, and the ε of the reached grasp.
pub type Lift = (bool, f64);

/// The lift tests of `grasp` (module docs, step 4): ELEMENTARY at the true
/// pose of each placement `(seed, false)`, or with the belief perturbed
/// `(seed, true)`; in the order given.
fn lift_tests(
    m: &ObjectModel,
    grasp: &GraspSpec,
    tests: &[(u64, bool)],
    params: &SynthesisParams,
) -> Vec<Lift> {
    tests
        .par_iter()
        .map(|&(seed, perturbed)| {
            let Ok(mut s) = Scenario::perceive(m, None, seed) else {
                return (false, 0.0);
            };
            s.object.grasp = grasp.clone();
            if perturbed {
                let mut rng =
                    ChaCha8Rng::seed_from_u64(derive_seed(seed, &[stream::GRASP_SYNTHESIS, 1]));
                let dir = rng.gen::<f64>() * std::f64::consts::TAU;
                let sign = if rng.gen::<bool>() { 1.0 } else { -1.0 };
                let d = Vector3::new(dir.cos(), dir.sin(), 0.0) * params.perturb_pos;
                let pose = Translation3::from(d)
                    * s.truth
                    * UnitQuaternion::from_axis_angle(
                        &nalgebra::Unit::new_normalize(up_of(m)),
                        sign * params.perturb_yaw,
                    );
                s.belief = Belief::new(vec![Particle { pose, weight: 1.0 }]);
                s.hypotheses = Hypotheses::from_poses(vec![pose]);
            }
            let o = run_strategy(&s, Strategy::ELEMENTARY, &StrategyParams::default(), seed);
            (o.success, o.quality.unwrap_or(0.0))
        })
        .collect()
}

/// Scores from true-pose and perturbed lift tests (reach not measured).
fn scores_of(true_pose: &[Lift], perturbed: &[Lift]) -> Scores {
    let lifted: Vec<f64> = true_pose.iter().filter(|t| t.0).map(|t| t.1).collect();
    Scores {
        lifts: lifted.len(),
        placements: true_pose.len(),
        robust: perturbed.iter().filter(|t| t.0).count(),
        perturbations: perturbed.len(),
        epsilon: if lifted.is_empty() {
            0.0
        } else {
            lifted.iter().sum::<f64>() / lifted.len() as f64
        },
        reachable: 0,
        checked: 0,
    }
}

/// The placement seeds of the lift tests.
pub fn placement_seeds(seed: u64, n: usize) -> Vec<u64> {
    (0..n as u64)
        .map(|k| derive_seed(seed, &[stream::GRASP_SYNTHESIS, 0, k]))
        .collect()
}

/// The full test of one grasp (placements, perturbations, reach): the
/// finalists' and the hand-tuned grasp's. `known` are the outcomes of the
/// first placements already tested (the finalists' first tests), not run again.
pub fn full_scores(
    m: &ObjectModel,
    grasp: &GraspSpec,
    seed: u64,
    params: &SynthesisParams,
    known: &[Lift],
) -> Scores {
    let seeds = placement_seeds(seed, params.placements);
    let known = &known[..known.len().min(seeds.len())];
    let tests: Vec<(u64, bool)> = seeds[known.len()..]
        .iter()
        .map(|&s| (s, false))
        .chain(seeds.iter().take(params.perturbations).map(|&s| (s, true)))
        .collect();
    let r = lift_tests(m, grasp, &tests, params);
    let (rest, perturbed) = r.split_at(seeds.len() - known.len());
    let true_pose: Vec<Lift> = known.iter().chain(rest).copied().collect();
    let mut s = scores_of(&true_pose, perturbed);
    if let Ok(c) = check_grasp(m, grasp, &PlannerParams::default()) {
        s.reachable = c.placements.iter().filter(|p| p.reachable).count();
        s.checked = c.placements.len();
    }
    s
}

/// What every round shares: the object at rest in the middle of the
/// placement region, the robot's link bounds and the hand's grasp centre.
struct Setting<'a> {
    m: &'a ObjectModel,
    pose: Isometry3<f64>,
    links: Vec<LinkShape>,
    centre: Vector3<f64>,
}

/// One round of steps 1–4 over candidates laid out by `cands`: the counts,
/// the shortlisted grasps, their first lift tests, and their scores, best first.
struct Round {
    generated: usize,
    filtered: usize,
    closed: usize,
    specs: Vec<GraspSpec>,
    first: Vec<Vec<Lift>>,
    ranked: Vec<(usize, Scores)>,
}

fn round(at: &Setting, cands: &CandidateParams, params: &SynthesisParams, seed: u64) -> Round {
    let (m, pose) = (at.m, &at.pose);
    let planner = PlannerParams::default();
    let all = candidates::candidates(&m.cloud, &up_of(m), &at.centre, cands);
    let w = &m.world;
    let arms: Vec<Option<[f64; NUM_ARM]>> = all
        .par_iter()
        .map(|c| passes_filters(m, &at.links, pose, c, &planner, params))
        .collect();
    let passed: Vec<(Candidate, [f64; NUM_ARM])> = all
        .iter()
        .zip(arms)
        .filter_map(|(c, a)| a.map(|a| (*c, a)))
        .collect();
    let filtered = passed.len();
    let step = (filtered as f64 / params.max_closing.max(1) as f64).max(1.0);
    let picked: Vec<&(Candidate, [f64; NUM_ARM])> = (0..params.max_closing.min(filtered))
        .map(|k| &passed[(k as f64 * step) as usize])
        .collect();
    let closed: Vec<Option<Closed>> = picked
        .par_iter()
        .map(|(_, arm)| close_on(w, pose, arm, &params.closing).ok())
        .collect();
    let mut good: Vec<(Candidate, Closed)> = picked
        .iter()
        .zip(closed)
        .filter_map(|((c, _), k)| k.map(|k| (*c, k)))
        .filter(|(_, k)| k.touched[0] && k.touched[1..].iter().filter(|&&t| t).count() >= 2)
        .collect();
    let n_closed = good.len();
    // stable: fingers on the object, then ε of the closed hand
    good.sort_by(|a, b| {
        let n = |k: &Closed| k.touched.iter().filter(|&&t| t).count();
        n(&b.1)
            .cmp(&n(&a.1))
            .then(b.1.epsilon.total_cmp(&a.1.epsilon))
    });
    good.truncate(params.shortlist);
    let specs: Vec<GraspSpec> = good
        .iter()
        .map(|(c, k)| grasp_spec(m, &c.wrist, k.joints, params))
        .collect();
    let tests: Vec<(u64, bool)> = placement_seeds(seed, params.first_placements)
        .into_iter()
        .map(|s| (s, false))
        .collect();
    let first: Vec<Vec<Lift>> = specs
        .iter()
        .map(|g| lift_tests(m, g, &tests, params))
        .collect();
    let mut ranked: Vec<(usize, Scores)> = first
        .iter()
        .enumerate()
        .map(|(i, r)| (i, scores_of(r, &[])))
        .collect();
    ranked.sort_by(|a, b| b.1.key().cmp(&a.1.key()).then(a.0.cmp(&b.0)));
    Round {
        generated: all.len(),
        filtered,
        closed: n_closed,
        specs,
        first,
        ranked,
    }
}

/// Searches a target grasp for `m` (module docs). `m`'s own grasp file is
/// not used. When no shortlisted grasp lifts in the first tests, a second
/// round tries the deeper grasp-centre depths
/// [`SynthesisParams::deeper`] (a tall, heavy object held low), and the
/// finalists come from both rounds.
pub fn synthesize(m: &ObjectModel, params: &SynthesisParams, seed: u64) -> Result<Synthesis> {
    let t0 = Instant::now();
    let over = || t0.elapsed().as_secs_f64() > params.budget;
    let w = &m.world;
    let mut d = w.new_data()?;
    let r = w.region;
    let at = Setting {
        m,
        pose: w.place_at(&mut d, 0.5 * (r.x.0 + r.x.1), 0.5 * (r.y.0 + r.y.1), 0.0)?,
        links: robot_links(w)?,
        centre: grasp_centre(m)?,
    };
    let mut pool = round(&at, &params.candidates, params, seed);
    let lifts = |p: &Round| p.ranked.first().map_or(0, |r| r.1.lifts);
    if lifts(&pool) == 0 && !params.deeper.is_empty() && !over() {
        let deeper = CandidateParams {
            depths: params.deeper.clone(),
            ..params.candidates.clone()
        };
        let more = round(&at, &deeper, params, seed);
        let offset = pool.specs.len();
        pool.generated += more.generated;
        pool.filtered += more.filtered;
        pool.closed += more.closed;
        pool.specs.extend(more.specs);
        pool.first.extend(more.first);
        pool.ranked
            .extend(more.ranked.into_iter().map(|(i, s)| (i + offset, s)));
        pool.ranked
            .sort_by(|a, b| b.1.key().cmp(&a.1.key()).then(a.0.cmp(&b.0)));
    }
    if pool.specs.is_empty() {
        bail!(
            "object {}: no candidate grasp closed with the thumb and two fingers on the object ({} generated, {} passed the reach and clearance filters); the object may be larger than the hand's opening or out of reach",
            m.spec.name,
            pool.generated,
            pool.filtered
        );
    }
    let budget_hit = over();
    let finalists = if budget_hit { 1 } else { params.finalists };
    let mut best: Option<(usize, Scores)> = None;
    for &(i, _) in pool.ranked.iter().take(finalists) {
        let s = full_scores(m, &pool.specs[i], seed, params, &pool.first[i]);
        if !matches!(&best, Some(b) if s.key() <= b.1.key()) {
            best = Some((i, s));
        }
    }
    let (i, scores) = best.expect("at least one finalist");
    Ok(Synthesis {
        grasp: pool.specs[i].clone(),
        scores,
        generated: pool.generated,
        filtered: pool.filtered,
        closed: pool.closed,
        lift_tested: pool.specs.len(),
        seconds: t0.elapsed().as_secs_f64(),
        budget_hit,
    })
}
