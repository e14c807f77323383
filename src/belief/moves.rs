//! The resample-move step (Gilks & Berzuini 2001): after an update has
//! reweighted and resampled the particles, each copy takes Metropolis–
//! Hastings steps whose target is the whole posterior,
//!
//! ```text
//! π_k(x) ∝ π₀(x) · Π_{j ≤ k} Pr(y_j | x)
//! ```
//!
//! the perception prior [`PosePrior`] times every update's readings
//! ([`ObservationHistory`]). Why: a contact measures one distance, so a
//! sequential filter keeps what the camera said only as particle counts,
//! and after a few resamplings the copies of a few survivors carry it; a
//! jitter kernel then spreads them where no evidence is. The moves instead
//! re-weigh every proposal against the camera and every contact, so the
//! particles stay distributed as the posterior (each step leaves π_k
//! invariant) and diverse (duplicates separate).
//!
//! Moves keep the table constraint: the objects rest on the table
//! ([`crate::belief::table`]), so a pose is a horizontal position and a
//! heading. Each sweep gives every particle a horizontal-translation step
//! `N(0, s_t² I₂)` of its centre, then a heading step `N(0, s_r²)` about the
//! vertical through its centre; both proposals are symmetric, so a step is
//! accepted with probability min(1, π_k(x')/π_k(x)). Between sweeps each
//! step size is scaled by 1.5 when more than half its proposals were
//! accepted and by 0.6 when fewer than a fifth were (an adaptation from the
//! population's acceptance, the same kernel for every particle of a sweep).
//! The position step starts at half the belief's horizontal spread, the
//! heading step at half the prior's σ_r.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

use crate::belief::history::ObservationHistory;
use crate::belief::observation::ObservationModel;
use crate::belief::prior::PosePrior;
use crate::belief::update::UpdateParams;
use crate::belief::Belief;

/// Smallest position step (m) and heading step (rad).
const MIN_STEP_M: f64 = 0.001;
const MIN_STEP_RAD: f64 = 0.002;

/// What [`rejuvenate`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MoveReport {
    pub proposed: usize,
    pub accepted: usize,
}

impl MoveReport {
    /// Accepted share of the proposals (0 when none were made).
    pub fn acceptance(&self) -> f64 {
        if self.proposed == 0 {
            0.0
        } else {
            self.accepted as f64 / self.proposed as f64
        }
    }
}

/// `params.moves` sweeps of the module's Metropolis–Hastings steps on every
/// particle of `belief` (weights kept), target prior × history; draws from
/// `rng` in particle order.
pub fn rejuvenate(
    belief: &mut Belief,
    prior: &PosePrior,
    history: &ObservationHistory,
    model: &ObservationModel,
    params: &UpdateParams,
    rng: &mut impl Rng,
) -> MoveReport {
    let mut report = MoveReport::default();
    if params.moves == 0 || belief.is_empty() {
        return report;
    }
    let target = |pose: &Isometry3<f64>| {
        prior.log_density(pose) + history.log_likelihood(model, pose, params)
    };
    // the log target of a proposal, or None once it certainly loses to
    // `lt` at the draw `ln_u` ([`accept`])
    let proposal_target = |pose: &Isometry3<f64>, lt: f64, ln_u: f64| {
        let p0 = prior.log_density(pose);
        let loses = |bound: f64| {
            let d = (p0 + bound) - lt;
            d < 0.0 && ln_u >= d
        };
        history
            .log_likelihood_unless(model, pose, params, loses)
            .map(|h| p0 + h)
    };
    let centre = &prior.centre();
    let (_, sigma_r) = prior.sigmas();
    let mut step_t = (0.5 * horizontal_spread(belief, centre)).max(MIN_STEP_M);
    let mut step_r = (0.5 * sigma_r).max(MIN_STEP_RAD);
    let mut current: Vec<f64> = belief.particles.iter().map(|p| target(&p.pose)).collect();
    for _ in 0..params.moves {
        let (mut acc_t, mut acc_r) = (0usize, 0usize);
        for (p, lt) in belief.particles.iter_mut().zip(current.iter_mut()) {
            let d = Vector3::new(
                rng.sample::<f64, _>(StandardNormal) * step_t,
                rng.sample::<f64, _>(StandardNormal) * step_t,
                0.0,
            );
            let moved = Translation3::from(d) * p.pose;
            if accept(&moved, &mut p.pose, lt, &proposal_target, rng) {
                acc_t += 1;
            }
            let c = p.pose * centre;
            let yaw: f64 = rng.sample::<f64, _>(StandardNormal) * step_r;
            let turn = Translation3::from(c.coords)
                * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
                * Translation3::from(-c.coords);
            let turned = turn * p.pose;
            if accept(&turned, &mut p.pose, lt, &proposal_target, rng) {
                acc_r += 1;
            }
        }
        let n = belief.len();
        report.proposed += 2 * n;
        report.accepted += acc_t + acc_r;
        step_t = adapt(step_t, acc_t as f64 / n as f64).max(MIN_STEP_M);
        step_r = adapt(step_r, acc_r as f64 / n as f64).max(MIN_STEP_RAD);
    }
    report
}

/// One Metropolis–Hastings decision for a symmetric proposal: `pose` and
/// its log target `lt` become the proposal's if accepted. `target` gets the
/// current `lt` and the draw's `ln u` and may give up (None) once the
/// proposal's log target is bounded below what acceptance needs
/// (`l − lt ≥ 0` or `ln u < l − lt`); the decision is the one the full
/// target would give.
fn accept(
    proposal: &Isometry3<f64>,
    pose: &mut Isometry3<f64>,
    lt: &mut f64,
    target: &impl Fn(&Isometry3<f64>, f64, f64) -> Option<f64>,
    rng: &mut impl Rng,
) -> bool {
    let ln_u = rng.gen::<f64>().ln();
    let Some(l) = target(proposal, *lt, ln_u) else {
        return false;
    };
    if l.is_finite() && (l - *lt >= 0.0 || ln_u < l - *lt) {
        *pose = *proposal;
        *lt = l;
        true
    } else {
        false
    }
}

/// The step size after a sweep with acceptance `rate` (module docs).
fn adapt(step: f64, rate: f64) -> f64 {
    if rate > 0.5 {
        step * 1.5
    } else if rate < 0.2 {
        step * 0.6
    } else {
        step
    }
}

/// Weighted RMS horizontal distance (m) of the particles' centres from their mean.
fn horizontal_spread(belief: &Belief, centre: &Point3<f64>) -> f64 {
    belief
        .moments(|p| {
            let c = p.pose * centre;
            Vector3::new(c.x, c.y, 0.0)
        })
        .map_or(0.0, |(_, cov)| cov.trace().sqrt())
}
