//! Belief update from contact observations (thesis §6.3.3 eq. 6.3, §6.4.4).
//!
//! Each particle `b^z` (an object pose) is reweighted by the likelihood of the
//! fingertip readings,
//!
//! ```text
//! w_z ← w_z · Π_j Pr(y(j) | x(j), b^z),
//! Pr(y=1 | x, p) = clamp(h_j(x, p), ε, 1−ε),   Pr(y=0 | x, p) = clamp(1 − h_j(x, p), ε, 1−ε)
//! ```
//!
//! with `h_j` the §6.4.1 contact likelihood of [`ObservationModel`]. The clamp
//! keeps one reading from zeroing a particle (h = 0 beyond d_max, h = η = 1 on
//! the surface): a single false reading costs a factor ε, not the particle.
//! Products are taken in log space (hundreds of path readings underflow).
//!
//! **No contact along the path.** The fingertip poses of the executed motion
//! up to the observation read y = 0 (the detector stayed quiet). Consecutive
//! control steps are ~1 mm apart and strongly correlated, so each fingertip
//! contributes one reading every [`UpdateParams::path_spacing`] (1 cm) of its
//! own travel; the poses of the observation itself are the final readings.
//!
//! **Free space (off by default).** §6.4.1's model depends on the distance
//! to the nearest surface point only, so a fingertip that passed 2 cm
//! *inside* a hypothesised object without feeling anything costs that
//! hypothesis as little as one that passed 2 cm outside it. The optional
//! free-space test ([`UpdateParams::free_space_depth`]) makes a no-contact
//! reading's probability ε where a hypothesis puts the fingertip deeper than
//! that below its surface (along the nearest model point's outward normal):
//! the swept fingertips carve free space out of the belief. Measured at the
//! 6 cm condition with 1 cm (`examples/sensor_ablation.rs`, study
//! `free-space`, `results/free_space_ablation.md`: 40 paired scenarios) it
//! did not help: MYCROFT 7/40 with it against 10/40 without (McNemar
//! p = 0.375), 66/117 updates brought the estimate closer against 90/130.
//! The partial model cloud's normals make "inside" unreliable near its
//! holes and thin parts, so the default is §6.4.1's model alone.
//!
//! **Environment contacts.** A contact with the table or anything that is not
//! the object skips the update (§6.4.4); the caller says what was touched
//! ([`Touched`]): from MuJoCo's contact list in tests
//! (`HandGeoms::truth` in `tests/common/contact_record.rs`), from the detected finger's
//! height over the table in the real loop ([`crate::grasp::execution::contact::classify_detection`]).
//!
//! **Which observation parameters.** For the fingertip model
//! [`crate::belief::observation::CONTACT_OBSERVATION`] (λ = 200 /m,
//! d_max = 3 cm); for the finger links the fit to the detector,
//! [`crate::belief::observation::FITTED_FINGER_OBSERVATION`]. The
//! information-gain cost uses the same model with the same parameters by
//! default ([`crate::grasp::strategy::StrategyParams::with_information_model`]). Measured with
//! `examples/contact_update.rs` (20 seeded trials per object, belief σ 2 cm
//! / 0.15 rad around a pose 3 cm off, stop on the first detection, one
//! update): mean linear error 30 → 11–20 mm with it (coke bottle 12, jug 18,
//! spray bottle 19, stapler 20 mm), but 30 → 54 mm with the smooth model
//! (λ = 10 /m, d_max = 0.10 m).
//!
//! **Resampling** ([`crate::belief::kernel`]). Systematic resampling after
//! every update, then the regularised filter's kernel: Liu–West shrinkage
//! towards the mean and a Gaussian of h² times the weighted posterior's
//! covariance ([`UpdateParams::kernel`]). Seeded RNG.
//!
//! **Recovery (thesis Fig. 7.14: the truth outside the belief).** If no
//! particle explains every contacting fingertip — each `Pr(y=1)` below the
//! likelihood at [`UpdateParams::consistent_distance`] (2 cm) — reweighting
//! would only pick the least-wrong particles. Instead the particles are
//! resampled by their current weights and each is *shifted* (translation
//! only) by the mean, over contacting fingertips, of `tip − nearest cloud
//! point`, so its surface passes through the fingertips, jittered, and then
//! weighted by the same observation (the facing condition and the path still
//! discriminate between the shifted hypotheses) and resampled. A contact
//! that would shift the best particle by more than
//! [`UpdateParams::max_recovery_shift`] (10 cm, about the objects' size) is
//! not this object (a false detection, or something else in the way) and is
//! skipped, as environment contacts are.
//!
//! **Finger links ([`ContactModel::FingerLinks`]; the strategies' default,
//! with the parameters fitted to the detector,
//! [`crate::belief::observation::FITTED_FINGER_OBSERVATION`]).** The hand's
//! torque detector fires on any link of a finger, proximal links included,
//! not only on the pad. This model reads each finger as spheres along its
//! links ([`crate::belief::observation::ObservationModel::finger_likelihood`]):
//! contact likelihood from the gap between the nearest sphere and the
//! posed model cloud, no facing condition.
//!
//! **Prior check (opt-in, [`UpdateParams::prior_reset`]).** After each
//! update the filter's evidence is compared with the perception prior's
//! weighted by every reading, and the belief reset to the latter when it
//! explains the readings better ([`crate::belief::reset`]; measured: no
//! detectable difference, `results/reset_ablation.md`).
//!
//! **Resample-move ([`UpdateParams::moves`] > 0; the strategies' default,
//! [`crate::grasp::strategy::DEFAULT_MOVES`]).** Systematic resampling
//! without the kernel, then Metropolis–Hastings moves of every copy against
//! the prior and *every* reading so far ([`crate::belief::moves`],
//! [`crate::belief::history`]): the belief targets the posterior of the
//! whole contact history, not the last update's reweighting of a jittered
//! cloud. `UpdateParams::default()` is the sequential filter (0 moves).
//!
//! Measured at the 6 cm condition with the fitted finger-link model and the
//! finger test, on the bench's 160 one-view scenarios
//! (`results/grasp_6cm_40` against `results/grasp_6cm_40_moves`): MYCROFT
//! 93 against 79 successes (exact McNemar p = 0.029), IR3ne 97 against 81
//! (p = 0.011). With the fingertip model's parameters of an earlier
//! default (η = 1, λ = 200 /m, d_max = 3 cm), MYCROFT on 20 jug and stapler
//! scenarios had shown no detectable difference (`results/moves_ablation.md`).

use crate::geometry::Spheres;
use nalgebra::{Isometry3, Translation3, Vector3};
use rand::Rng;

use crate::belief::kernel::{
    mode_kernel, regularised_kernel, resample, resample_with, Bandwidth, Kernel, KernelParams,
};
use crate::belief::observation::{ContactModel, ObservationModel, Touched};
use crate::belief::{Belief, Particle};

/// The free-space depth (m) of the ablation in `results/free_space_ablation.md`
/// (module docs): more than the pad's compliance and the detector's latency.
pub const FREE_SPACE_DEPTH: f64 = 0.01;

/// Tunables of the update (units in the field docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateParams {
    /// ε: every reading's probability is clamped to [ε, 1 − ε].
    pub epsilon: f64,
    /// Path readings: at most one per this much fingertip travel (m).
    pub path_spacing: f64,
    /// Resampling jitter σ on position (m).
    pub jitter_pos: f64,
    /// Resampling jitter σ on rotation (rad, per axis of the rotation vector).
    pub jitter_rot: f64,
    /// A particle explains a contacting fingertip if its `Pr(y=1)` is at least
    /// the likelihood at this distance (m); none for some tip ⇒ recovery.
    pub consistent_distance: f64,
    /// A contact the belief cannot explain is re-seeded around (recovery)
    /// only if that moves the best particle by at most this much (m); a
    /// contact farther from every hypothesis is implausible for this object
    /// (a detector false positive, or another object) and skips the update.
    pub max_recovery_shift: f64,
    /// Free space (m): a fingertip that read no contact where a hypothesis
    /// puts it deeper than this inside the object makes that reading's
    /// probability ε under the hypothesis (module docs); `f64::INFINITY`,
    /// the default, turns the test off (§6.4.1's distance model alone).
    /// [`FREE_SPACE_DEPTH`] is the measured alternative.
    pub free_space_depth: f64,
    /// The resampling kernel's mode (degrees): each copy's kernel is built
    /// from the particles whose rotation lies within this angle of its
    /// parent's ([`mode_kernel`]), so a belief with several headings is not
    /// smeared across them. `f64::INFINITY` is one kernel from the whole
    /// belief ([`regularised_kernel`]).
    pub kernel_mode_deg: f64,
    /// The kernel's bandwidth h on position ([`Bandwidth`]).
    pub kernel_bandwidth: Bandwidth,
    /// The kernel's bandwidth h on rotation.
    pub kernel_bandwidth_rot: Bandwidth,
    /// Resample-move sweeps after each update ([`crate::belief::moves`]):
    /// 0 is the sequential filter with its regularisation kernel; more
    /// resamples without the kernel and moves every copy this many times
    /// against the prior and every reading so far (where the caller has a
    /// prior; without one the kernel stays).
    pub moves: usize,
    /// Which model the readings at an observation use (module docs).
    pub contact_model: ContactModel,
    /// After every update, check the filter against the perception prior
    /// weighted by every reading, and reset it to that posterior when the
    /// prior explains the readings better ([`crate::belief::reset`]).
    pub prior_reset: bool,
}

impl UpdateParams {
    /// The resampling kernel's tunables among these.
    pub fn kernel(&self) -> KernelParams {
        KernelParams {
            jitter_pos: self.jitter_pos,
            jitter_rot: self.jitter_rot,
            bandwidth: self.kernel_bandwidth,
            bandwidth_rot: self.kernel_bandwidth_rot,
        }
    }
}

impl Default for UpdateParams {
    fn default() -> Self {
        let kernel = KernelParams::default();
        UpdateParams {
            epsilon: 1e-3,
            path_spacing: 0.01,
            jitter_pos: kernel.jitter_pos,
            jitter_rot: kernel.jitter_rot,
            consistent_distance: 0.02,
            max_recovery_shift: 0.10,
            free_space_depth: f64::INFINITY,
            kernel_mode_deg: f64::INFINITY,
            kernel_bandwidth: kernel.bandwidth,
            kernel_bandwidth_rot: kernel.bandwidth_rot,
            moves: 0,
            contact_model: ContactModel::Fingertip,
            prior_reset: false,
        }
    }
}

/// One unexpected observation (§6.3.3): the fingertip readings when the
/// motion stopped, and the contact-free path that led there.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactObservation {
    /// Fingertip pad poses (world, z = pad normal) at the observation, order of `FINGERS`.
    pub tips: Vec<Isometry3<f64>>,
    /// y_j: fingertip j touches (same order).
    pub contact: Vec<bool>,
    /// What the contact touched; [`Touched::Environment`] skips the update.
    pub touched: Touched,
    /// Fingertip poses along the executed path before the observation, oldest
    /// first, each the same length as `tips`; all read y = 0.
    pub path: Vec<Vec<Isometry3<f64>>>,
    /// Each finger's links as spheres (world centre, radius m), same order
    /// as `contact`: the readings at the observation then use the
    /// finger-link model ([`ObservationModel::finger_likelihood`]; module
    /// docs). Empty: the fingertip model of §6.4.1 at `tips`.
    pub fingers: Vec<Spheres>,
}

impl ContactObservation {
    /// Whether the readings at the observation use the finger-link model.
    pub fn has_fingers(&self) -> bool {
        !self.fingers.is_empty() && self.fingers.len() == self.contact.len()
    }

    /// `Pr(y_j = 1 | pose)` of reading `j` at the observation.
    pub fn reading_likelihood(
        &self,
        model: &ObservationModel,
        j: usize,
        pose: &Isometry3<f64>,
    ) -> f64 {
        if self.has_fingers() {
            model.finger_likelihood(&self.fingers[j], pose)
        } else {
            model.contact_likelihood(&self.tips[j], pose)
        }
    }
}

/// ln Pr(y | pose) of the readings at the observation (not its path): the
/// finger-link model where the observation has the fingers' shapes, else
/// [`log_likelihood`] at the fingertips.
pub fn observation_log_likelihood(
    model: &ObservationModel,
    obs: &ContactObservation,
    pose: &Isometry3<f64>,
    params: &UpdateParams,
) -> f64 {
    if !obs.has_fingers() {
        return log_likelihood(model, &obs.tips, &obs.contact, pose, params);
    }
    finger_log_likelihood(model, &obs.fingers, &obs.contact, pose, params)
}

/// ln Π_j Pr(y_j | pose) of finger readings by the finger-link model, each clamped to [ε, 1 − ε].
pub fn finger_log_likelihood(
    model: &ObservationModel,
    fingers: &[Spheres],
    contact: &[bool],
    pose: &Isometry3<f64>,
    params: &UpdateParams,
) -> f64 {
    let eps = params.epsilon;
    fingers
        .iter()
        .zip(contact)
        .map(|(f, &y)| {
            let h = model.finger_likelihood(f, pose);
            let p = if y { h } else { 1.0 - h };
            p.clamp(eps, 1.0 - eps).ln()
        })
        .sum()
}

/// What [`update`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateReport {
    /// Environment contact: the belief is unchanged.
    pub skipped: bool,
    /// No particle explained the contact: the belief was re-seeded (see module docs).
    pub recovered: bool,
    /// The contact was too far from every hypothesis to be this object
    /// ([`UpdateParams::max_recovery_shift`]); skipped.
    pub implausible: bool,
    /// Effective sample size 1/Σw² after weighting, before resampling.
    pub ess: f64,
    /// Path readings used per particle (after subsampling).
    pub path_readings: usize,
    /// ln of the observation's evidence under the belief it updated
    /// ([`weigh_with_evidence`]); 0 when skipped.
    pub ln_evidence: f64,
}

/// `1 / Σ w²` of the normalised weights (N for uniform, 1 for one particle).
pub fn effective_sample_size(belief: &Belief) -> f64 {
    let s: f64 = belief.particles.iter().map(|p| p.weight).sum();
    if s <= 0.0 {
        return 0.0;
    }
    1.0 / belief
        .particles
        .iter()
        .map(|p| (p.weight / s).powi(2))
        .sum::<f64>()
}

/// ln Pr(y | x, pose) for one set of readings: §6.4.1's model, and for a
/// no-contact reading the free-space test ([`UpdateParams::free_space_depth`]).
pub fn log_likelihood(
    model: &ObservationModel,
    tips: &[Isometry3<f64>],
    contact: &[bool],
    pose: &Isometry3<f64>,
    params: &UpdateParams,
) -> f64 {
    let epsilon = params.epsilon;
    tips.iter()
        .zip(contact)
        .map(|(t, &y)| {
            let p = if !params.free_space_depth.is_finite() {
                let h = model.contact_likelihood(t, pose);
                if y {
                    h
                } else {
                    1.0 - h
                }
            } else {
                let (h, depth) = model.likelihood_and_depth(t, pose);
                match (y, depth > params.free_space_depth) {
                    (true, _) => h,
                    (false, true) => 0.0,
                    (false, false) => 1.0 - h,
                }
            };
            p.clamp(epsilon, 1.0 - epsilon).ln()
        })
        .sum()
}

/// The path's fingertip poses kept by the travel subsampling, per fingertip.
pub fn subsample_path(path: &[Vec<Isometry3<f64>>], spacing: f64) -> Vec<Isometry3<f64>> {
    let mut out = Vec::new();
    let Some(first) = path.first() else {
        return out;
    };
    let mut last: Vec<Vector3<f64>> = first.iter().map(|t| t.translation.vector).collect();
    out.extend(first.iter().copied());
    for step in &path[1..] {
        for (j, t) in step.iter().enumerate() {
            if (t.translation.vector - last[j]).norm() >= spacing {
                last[j] = t.translation.vector;
                out.push(*t);
            }
        }
    }
    out
}

/// Multiplies every weight by the observation likelihood and normalises.
/// Returns the subsampled path length.
pub fn weigh(
    belief: &mut Belief,
    model: &ObservationModel,
    obs: &ContactObservation,
    params: &UpdateParams,
) -> usize {
    weigh_with_evidence(belief, model, obs, params).0
}

/// [`weigh`], and ln Σ_z w_z·Pr(y | b^z) with the weights normalised before:
/// the observation's evidence under the belief, the filter's factor of the
/// marginal likelihood of every reading so far.
pub fn weigh_with_evidence(
    belief: &mut Belief,
    model: &ObservationModel,
    obs: &ContactObservation,
    params: &UpdateParams,
) -> (usize, f64) {
    let path = subsample_path(&obs.path, params.path_spacing);
    let no = vec![false; path.len()];
    let total: f64 = belief.particles.iter().map(|p| p.weight).sum();
    let logs: Vec<f64> = belief
        .particles
        .iter()
        .map(|p| {
            // summed in this order, as before the evidence was returned: the
            // weights stay bit for bit
            p.weight.max(f64::MIN_POSITIVE).ln()
                + observation_log_likelihood(model, obs, &p.pose, params)
                + log_likelihood(model, &path, &no, &p.pose, params)
        })
        .collect();
    let max = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut sum = 0.0;
    for (p, l) in belief.particles.iter_mut().zip(&logs) {
        p.weight = (l - max).exp();
        sum += p.weight;
    }
    *belief = Belief::new(std::mem::take(&mut belief.particles));
    (
        path.len(),
        max + sum.ln() - total.max(f64::MIN_POSITIVE).ln(),
    )
}

/// ln Pr(y | pose) of an observation's readings and of its subsampled quiet
/// `path` ([`subsample_path`]): the factor [`weigh`] multiplies in.
pub fn reading_log_likelihood(
    model: &ObservationModel,
    obs: &ContactObservation,
    path: &[Isometry3<f64>],
    pose: &Isometry3<f64>,
    params: &UpdateParams,
) -> f64 {
    let no = vec![false; path.len()];
    observation_log_likelihood(model, obs, pose, params)
        + log_likelihood(model, path, &no, pose, params)
}

/// `pose' = Translation(δt) · pose · exp(δr)`, δt ~ N(0, σ_p²), δr ~ N(0, σ_r²) per axis.
pub fn jitter(pose: &Isometry3<f64>, params: &UpdateParams, rng: &mut impl Rng) -> Isometry3<f64> {
    Kernel::isotropic(params.jitter_pos, params.jitter_rot).apply(pose, rng)
}

/// True if some particle explains every contacting fingertip (module docs).
pub fn explains_contact(
    belief: &Belief,
    model: &ObservationModel,
    obs: &ContactObservation,
    params: &UpdateParams,
) -> bool {
    let op = &model.params;
    let floor = op.eta * (-op.lambda * params.consistent_distance).exp();
    belief.particles.iter().any(|p| {
        (0..obs.contact.len())
            .filter(|&j| obs.contact[j])
            .all(|j| obs.reading_likelihood(model, j, &p.pose) >= floor)
    })
}

/// Shifts `pose` so that its nearest cloud points meet the contacting tips (mean shift over tips).
pub fn shift_to_contact(
    model: &ObservationModel,
    obs: &ContactObservation,
    pose: &Isometry3<f64>,
) -> Isometry3<f64> {
    let cloud = model.cloud();
    let (mut sum, mut n) = (Vector3::zeros(), 0);
    if obs.has_fingers() {
        // the finger's nearest sphere onto the nearest surface point
        for (f, _) in obs.fingers.iter().zip(&obs.contact).filter(|(_, &y)| y) {
            let (gap, k, i) = model.finger_gap(f, pose);
            if !gap.is_finite() {
                continue;
            }
            let (c, r) = f[k];
            let surface = pose * cloud.points()[i];
            let out = (c - surface)
                .try_normalize(1e-12)
                .unwrap_or_else(Vector3::z);
            sum += (c - out * r) - surface;
            n += 1;
        }
        return if n == 0 {
            *pose
        } else {
            Translation3::from(sum / n as f64) * pose
        };
    }
    for (t, _) in obs.tips.iter().zip(&obs.contact).filter(|(_, &y)| y) {
        let q = pose.inverse_transform_point(&t.translation.vector.into());
        let (i, _) = cloud.nearest(&q);
        sum += t.translation.vector - (pose * cloud.points()[i]).coords;
        n += 1;
    }
    if n == 0 {
        return *pose;
    }
    Translation3::from(sum / n as f64) * pose
}

/// Gating before an update: particles whose position is more than `radius`
/// from `center` (the current estimate) get weight 0, and the rest are
/// renormalised; returns how many were dropped. The surflet-pair belief
/// keeps a tail of poor fits tens of centimetres away; negative evidence
/// ("the closed hand felt nothing") can only lower the particles near the
/// hand, so without the gate that tail would win a no-contact update
/// (measured: a coke bottle estimate 0.7 mm off jumped 49 cm). `radius` =
/// [`UpdateParams::max_recovery_shift`]: the same bound as for a contact.
/// If no particle is inside, the belief is left unchanged.
pub fn gate(belief: &mut Belief, center: &Isometry3<f64>, radius: f64) -> usize {
    let inside =
        |p: &Particle| (p.pose.translation.vector - center.translation.vector).norm() <= radius;
    let n_in = belief.particles.iter().filter(|p| inside(p)).count();
    if n_in == 0 || n_in == belief.len() {
        return 0;
    }
    let kept: Vec<Particle> = belief
        .particles
        .iter()
        .map(|p| Particle {
            weight: if inside(p) { p.weight } else { 0.0 },
            ..*p
        })
        .collect();
    let dropped = belief.len() - n_in;
    *belief = Belief::new(kept);
    dropped
}

/// Re-seeds the belief around poses consistent with the contact (module docs).
pub fn recover(
    belief: &mut Belief,
    model: &ObservationModel,
    obs: &ContactObservation,
    params: &UpdateParams,
    rng: &mut impl Rng,
) {
    // draw hypotheses by the current weights (no jitter yet), then move each onto the contact
    resample(belief, &Kernel::isotropic(0.0, 0.0), rng);
    for p in &mut belief.particles {
        p.pose = jitter(&shift_to_contact(model, obs, &p.pose), params, rng);
    }
}

/// The full §6.4.4 step: skip environment contacts, recover if the belief
/// cannot explain the contact, weigh by `Π_j Pr(y_j | x_j, b^z)` (contact and
/// path readings), normalise and resample with jitter.
pub fn update(
    belief: &mut Belief,
    model: &ObservationModel,
    obs: &ContactObservation,
    params: &UpdateParams,
    rng: &mut impl Rng,
) -> UpdateReport {
    let mut report = UpdateReport {
        skipped: false,
        recovered: false,
        implausible: false,
        ess: effective_sample_size(belief),
        path_readings: 0,
        ln_evidence: 0.0,
    };
    if obs.touched == Touched::Environment || belief.is_empty() {
        report.skipped = true;
        return report;
    }
    if obs.contact.iter().any(|&y| y) && !explains_contact(belief, model, obs, params) {
        if let Some(best) = belief.best() {
            let shifted = shift_to_contact(model, obs, &best.pose);
            let shift = (shifted.translation.vector - best.pose.translation.vector).norm();
            if shift > params.max_recovery_shift {
                report.skipped = true;
                report.implausible = true;
                return report;
            }
        }
        recover(belief, model, obs, params, rng);
        report.recovered = true;
    }
    (report.path_readings, report.ln_evidence) = weigh_with_evidence(belief, model, obs, params);
    report.ess = effective_sample_size(belief);
    if params.moves > 0 {
        // the moves diversify the copies (crate::belief::moves)
        resample(belief, &Kernel::isotropic(0.0, 0.0), rng);
    } else if params.kernel_mode_deg.is_finite() {
        let mode = params.kernel_mode_deg;
        let kernel = params.kernel();
        resample_with(belief, |b, i| mode_kernel(b, i, mode, &kernel), rng);
    } else {
        let kernel = regularised_kernel(belief, &params.kernel());
        resample(belief, &kernel, rng);
    }
    report
}
