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
//! **Resampling.** Systematic resampling (one uniform offset, N evenly spaced
//! pointers) after every update, then the regularised filter's kernel
//! ([`regularised_kernel`]: Liu–West shrinkage towards the mean, then a
//! Gaussian of covariance h²· the weighted posterior's, at least σ_p = 2 mm
//! and σ_r = 0.01 rad ≈ 0.6° per axis) so the copies of one particle stay
//! distinct and keep the posterior's shape and spread.
//! [`UpdateParams::kernel_mode_deg`] builds each copy's kernel from its
//! parent's mode only ([`mode_kernel`]), for beliefs with several headings.
//! Seeded RNG.
//!
//! **Bandwidth ([`Bandwidth`]).** h defaults to Silverman's rule, ≈ 0.50
//! for 500 particles: each update moves every copy 13 % of the way to the
//! mean and jitters it by half the posterior's spread, so a belief split
//! over headings tens of degrees apart loses mass at each of them. Liu &
//! West's discount δ = 0.98 gives h ≈ 0.14. Measured at the 6 cm condition
//! (`examples/posterior_spread.rs`, MYCROFT, 10 trials per object;
//! `results/posterior_spread.md` against
//! `results/posterior_spread_liu_west.md`) it keeps the heading: the
//! belief's mass within 10° of the true heading after the last update is
//! 43 % against 18 % (jug) and 65 % against 22 % (stapler). On success
//! (`examples/sensor_ablation.rs`, study `bandwidth`, 80 paired scenarios,
//! `results/bandwidth_ablation.md`) there is no detectable difference:
//! MYCROFT 38/80 against 40/80 (McNemar p = 0.80), IR3ne 34/80 against
//! 36/80 (p = 0.80). The stapler gains (1 → 7, 1 → 6 of 20); the spray
//! bottle loses (14 → 9, 12 → 9), and so, a little, do the coke bottle and
//! the jug; on the stapler's unseen trials 20–39
//! (`results/bandwidth_ablation_stapler_20_39.md`) its gain is 5 → 6 and
//! 5 → 7 of 20 (p = 1.0, 0.69). With the discount on the rotation block only
//! ([`UpdateParams::kernel_bandwidth_rot`], study `rot-bandwidth`,
//! `results/rot_bandwidth_ablation.md`) the spray bottle keeps its
//! successes (14 → 14, 12 → 11), the stapler still gains (1 → 5, 1 → 3)
//! and the coke bottle loses (20 → 18, 20 → 16): MYCROFT 40/80 against
//! 40/80 (p = 1.0), IR3ne 32/80 against 36/80 (p = 0.34). No detectable
//! difference either way, so the default stays Silverman's rule on both
//! blocks.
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
//! **Resample-move (opt-in, [`UpdateParams::moves`] > 0).** Systematic
//! resampling without the kernel, then Metropolis–Hastings moves of every
//! copy against the prior and *every* reading so far
//! ([`crate::belief::moves`], [`crate::belief::history`]): the belief
//! targets the posterior of the whole contact history, not the last
//! update's reweighting of a jittered cloud.
//!
//! Measured at the 6 cm condition (`examples/sensor_ablation.rs`, study
//! `moves`: MYCROFT, jug and stapler, 10 trials each, 20 paired scenarios):
//! fingertip + sequential 5/20, finger links 1/20 (McNemar p = 0.125),
//! resample-move 4/20 (p = 1.0), both 2/20 (p = 0.375)
//! (`results/moves_ablation.md`), so the sequential filter stays. That link
//! model had the fingertip model's η = 1, λ = 200 /m, d_max = 3 cm; with the
//! parameters fitted to the detector it is the strategies' default
//! ([`crate::grasp::strategy::StrategyParams::with_contact_model`]).

use crate::geometry::Spheres;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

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

impl Default for UpdateParams {
    fn default() -> Self {
        UpdateParams {
            epsilon: 1e-3,
            path_spacing: 0.01,
            jitter_pos: 0.002,
            jitter_rot: 0.01,
            consistent_distance: 0.02,
            max_recovery_shift: 0.10,
            free_space_depth: f64::INFINITY,
            kernel_mode_deg: f64::INFINITY,
            kernel_bandwidth: Bandwidth::Silverman,
            kernel_bandwidth_rot: Bandwidth::Silverman,
            moves: 0,
            contact_model: ContactModel::Fingertip,
            prior_reset: false,
        }
    }
}

/// The regularisation kernel's bandwidth h: each copy moves towards the
/// mean by a = √(1 − h²) and is jittered by h times the posterior's spread
/// ([`regularised_kernel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bandwidth {
    /// Silverman's rule for a d = 6 Gaussian, h = (4 / (N (d + 2)))^(1/(d+4)):
    /// h ≈ 0.50 for 500 particles (the kernel density estimate's optimum
    /// for one Gaussian).
    Silverman,
    /// Liu & West's (2001, §10.3.3) discount factor δ: a = (3δ − 1) / (2δ),
    /// h² = 1 − a². They advise δ between 0.95 and 0.99; [`LIU_WEST_DELTA`]
    /// gives h ≈ 0.14.
    Discount(f64),
}

/// Liu & West's discount δ = 0.98 (their examples' value).
pub const LIU_WEST_DELTA: f64 = 0.98;

impl Bandwidth {
    /// h for a belief of `n` particles.
    pub fn h(self, n: usize) -> f64 {
        match self {
            Bandwidth::Silverman => {
                let (n, d) = (n.max(1) as f64, 6.0);
                (4.0 / (n * (d + 2.0))).powf(1.0 / (d + 4.0))
            }
            Bandwidth::Discount(delta) => {
                let a = (3.0 * delta - 1.0) / (2.0 * delta);
                (1.0 - a * a).max(0.0).sqrt()
            }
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

/// A resampling kernel: each copy of particle `x` becomes
/// `Translation(m_p + L_p z₁) · (rotation exp(m_r) about the reference) ·
/// exp(L_r z₂)`, with z₁, z₂ ~ N(0, I₃), `L_p` a factor of the position
/// covariance (world frame, m), `L_r` of the rotation-vector covariance
/// (object frame, rad), and `m` the particle shrunk towards the belief's
/// mean by `shrink` (Liu & West 2001: `m = a·x + (1 − a)·x̄`, a = √(1 − h²),
/// so that adding the kernel keeps the belief's mean and covariance instead
/// of inflating the covariance by 1 + h² at every update). `shrink = 1`
/// (no centre) is a plain jitter around each copy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kernel {
    pub pos: Matrix3<f64>,
    pub rot: Matrix3<f64>,
    /// a ∈ (0, 1] and the centre it shrinks towards: the weighted mean
    /// position (world) and the reference rotation with the mean rotation
    /// vector about it (object frame).
    pub shrink: Option<Shrink>,
}

/// The Liu–West shrinkage of a [`Kernel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shrink {
    /// a on position.
    pub a: f64,
    /// a on rotation.
    pub a_rot: f64,
    pub mean_pos: Vector3<f64>,
    pub reference: UnitQuaternion<f64>,
    pub mean_rot: Vector3<f64>,
}

impl Kernel {
    /// σ_p (m) and σ_r (rad) on every axis, no shrinkage.
    pub fn isotropic(sigma_pos: f64, sigma_rot: f64) -> Kernel {
        Kernel {
            pos: Matrix3::identity() * sigma_pos.max(0.0),
            rot: Matrix3::identity() * sigma_rot.max(0.0),
            shrink: None,
        }
    }

    /// One draw of the kernel around `pose` (three normals for the position, then three for the rotation).
    pub fn apply(&self, pose: &Isometry3<f64>, rng: &mut impl Rng) -> Isometry3<f64> {
        let z1 = Vector3::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal));
        let z2 = Vector3::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal));
        let centre = match &self.shrink {
            None => *pose,
            Some(s) => {
                let t = pose.translation.vector * s.a + s.mean_pos * (1.0 - s.a);
                let r = (s.reference.inverse() * pose.rotation).scaled_axis();
                let r = r * s.a_rot + s.mean_rot * (1.0 - s.a_rot);
                Isometry3::from_parts(
                    Translation3::from(t),
                    s.reference * UnitQuaternion::from_scaled_axis(r),
                )
            }
        };
        Translation3::from(self.pos * z1) * centre * UnitQuaternion::from_scaled_axis(self.rot * z2)
    }
}

/// Systematic resampling to the same count, uniform weights, then one draw
/// of `kernel` per copy.
pub fn resample(belief: &mut Belief, kernel: &Kernel, rng: &mut impl Rng) {
    resample_with(belief, |_, _| *kernel, rng);
}

/// Systematic resampling to the same count, uniform weights, then one draw
/// per copy of `kernel_of(belief, parent index)`, computed once per parent
/// (in ascending parent order, so the draws do not depend on caching).
pub fn resample_with(
    belief: &mut Belief,
    mut kernel_of: impl FnMut(&Belief, usize) -> Kernel,
    rng: &mut impl Rng,
) {
    let n = belief.len();
    if n == 0 {
        return;
    }
    let b = Belief::new(std::mem::take(&mut belief.particles));
    let step = 1.0 / n as f64;
    let mut u = rng.gen::<f64>() * step;
    let (mut i, mut cum) = (0usize, b.particles[0].weight);
    let mut out = Vec::with_capacity(n);
    let mut kernel: Option<(usize, Kernel)> = None;
    for _ in 0..n {
        while u > cum && i + 1 < n {
            i += 1;
            cum += b.particles[i].weight;
        }
        // parents come in ascending order: one kernel per run of copies
        let k = match kernel {
            Some((j, k)) if j == i => k,
            _ => kernel_of(&b, i),
        };
        kernel = Some((i, k));
        out.push(Particle {
            pose: k.apply(&b.particles[i].pose, rng),
            weight: step,
        });
        u += step;
    }
    belief.particles = out;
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

/// The kernel of a regularised particle filter (Musso, Oudjane & Le Gland
/// 2001, the post-regularised filter) with Liu & West's (2001) shrinkage:
/// after resampling each copy is moved towards the belief's mean by
/// a = √(1 − h²) and then by a Gaussian of covariance h²·Σ, with Σ the
/// *weighted posterior's* covariance (position in the world frame, rotation
/// vectors about the heaviest particle in the object frame; the two blocks
/// separately) and h from [`UpdateParams::kernel_bandwidth`] (by default
/// Silverman's h = (4 / (N (d + 2)))^(1/(d+4)), d = 6), plus the fixed
/// floor [`UpdateParams::jitter_pos`] / [`UpdateParams::jitter_rot`] on
/// every axis.
///
/// Why the posterior, and why the full covariance: a contact measures the
/// distance to one face, so it leaves the belief tight along that face's
/// normal and as wide as before along the face. A kernel from the posterior
/// keeps that shape: the copies stay spread where the contact said nothing
/// (the next contact can still pull them there) and tight where it was
/// decisive. Why the shrinkage: without it every update inflates the
/// covariance by 1 + h² (h ≈ 0.5 for 500 particles: +25 %), so a run of
/// uninformative contacts lets the belief diffuse away from the truth.
pub fn regularised_kernel(belief: &Belief, params: &UpdateParams) -> Kernel {
    match belief.best().map(|b| b.pose) {
        Some(best) => kernel_about(belief, &best, belief.len(), params),
        None => Kernel::isotropic(params.jitter_pos, params.jitter_rot),
    }
}

/// The regularised kernel of [`regularised_kernel`] for the copies of
/// particle `parent`, built from its *mode*: the particles whose rotation is
/// within `mode_deg` of the parent's, weighted (position moments in the world
/// frame, rotation vectors about the parent in the object frame), with the
/// same h, shrinkage and floor.
///
/// Why it was tried: a one-view belief of the jug, handle hidden, spreads
/// its weight over headings up to 180° apart. One Gaussian over all of them
/// had a rotation σ of 15–47° on the first six 6 cm jug scenarios
/// (`examples/kernel_spread.rs`), so every update turns each copy by tens of
/// degrees, and its shrinkage pulls the headings towards their mean. The
/// jug's median rotation error before MYCROFT's plans grows from 7° at the
/// first to 20–27° by the fourth to eighth (`results/grasp_6cm_40_fingertip`,
/// the fingertip contact model).
/// Measured (`results/kernel_ablation.md`, 30 jug scenarios at 6 cm): it
/// does not stop that drift (median final rotation error 22.7° per mode
/// against 11.9° with one kernel; success 3/30 against 4/30, McNemar
/// p = 1.0), so the drift is not the kernel's doing, and the default stays
/// one kernel. With the fitted finger-link model and the finger test on all
/// four objects (`results/mode_kernel_ablation.md`, 80 scenarios) it lifts
/// the stapler (5/20 against 1/20 for MYCROFT and IR3ne) and costs the coke
/// and spray bottles, whose per-mode kernels rest on fewer particles:
/// MYCROFT 36/80 against 40/80, McNemar p = 0.45.
pub fn mode_kernel(belief: &Belief, parent: usize, mode_deg: f64, params: &UpdateParams) -> Kernel {
    let floor = Kernel::isotropic(params.jitter_pos, params.jitter_rot);
    let Some(centre) = belief.particles.get(parent).map(|p| p.pose) else {
        return floor;
    };
    let limit = mode_deg.to_radians();
    let mode = Belief {
        particles: belief
            .particles
            .iter()
            .filter(|p| p.pose.rotation.angle_to(&centre.rotation) <= limit)
            .copied()
            .collect(),
    };
    kernel_about(&mode, &centre, belief.len(), params)
}

/// The regularised kernel from the weighted moments of `particles`, rotation
/// vectors about `reference`, h from the belief's size `n`.
fn kernel_about(
    particles: &Belief,
    reference: &Isometry3<f64>,
    n: usize,
    params: &UpdateParams,
) -> Kernel {
    let floor = Kernel::isotropic(params.jitter_pos, params.jitter_rot);
    let h = params.kernel_bandwidth.h(n);
    let h_rot = params.kernel_bandwidth_rot.h(n);
    let rv = |p: &Particle| (reference.rotation.inverse() * p.pose.rotation).scaled_axis();
    let factor = |c: Matrix3<f64>, h: f64, sigma_floor: f64| {
        let m = c * (h * h) + Matrix3::identity() * (sigma_floor * sigma_floor);
        m.cholesky()
            .map_or(Matrix3::identity() * sigma_floor, |l| l.l())
    };
    let (Some((mean_pos, cov_pos)), Some((mean_rot, cov_rot))) = (
        particles.moments(|p| p.pose.translation.vector),
        particles.moments(rv),
    ) else {
        return floor;
    };
    Kernel {
        pos: factor(cov_pos, h, params.jitter_pos),
        rot: factor(cov_rot, h_rot, params.jitter_rot),
        shrink: Some(Shrink {
            a: (1.0 - h * h).max(0.0).sqrt(),
            a_rot: (1.0 - h_rot * h_rot).max(0.0).sqrt(),
            mean_pos,
            reference: reference.rotation,
            mean_rot,
        }),
    }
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
        resample_with(belief, |b, i| mode_kernel(b, i, mode, params), rng);
    } else {
        let kernel = regularised_kernel(belief, params);
        resample(belief, &kernel, rng);
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// 200 particles at two headings 150° apart about z, each ±2°, 1 cm apart.
    fn two_headings() -> Belief {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let particles = (0..200)
            .map(|i| {
                let base = if i % 2 == 0 { 0.0 } else { 150f64.to_radians() };
                let yaw = base + 2f64.to_radians() * rng.sample::<f64, _>(StandardNormal);
                let x = 0.01 * rng.sample::<f64, _>(StandardNormal);
                Particle {
                    pose: Isometry3::from_parts(
                        Translation3::new(x, 0.0, 0.0),
                        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
                    ),
                    weight: 1.0,
                }
            })
            .collect();
        Belief::new(particles)
    }

    fn rot_sigma_deg(k: &Kernel) -> f64 {
        (k.rot * k.rot.transpose())
            .symmetric_eigenvalues()
            .max()
            .sqrt()
            .to_degrees()
    }

    /// Degrees from the nearer of the two headings.
    fn off_mode_deg(p: &Particle) -> f64 {
        [0.0f64, 150.0]
            .iter()
            .map(|&y| {
                let m = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y.to_radians());
                p.pose.rotation.angle_to(&m).to_degrees()
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_kernel_per_mode_keeps_two_headings_apart() {
        let (b, params) = (two_headings(), UpdateParams::default());
        let global = regularised_kernel(&b, &params);
        assert!(
            rot_sigma_deg(&global) > 30.0,
            "one kernel: {}°",
            rot_sigma_deg(&global)
        );
        for i in [0, 1] {
            let k = mode_kernel(&b, i, 30.0, &params);
            assert!(
                rot_sigma_deg(&k) < 3.0,
                "mode kernel: {}°",
                rot_sigma_deg(&k)
            );
        }
        let smeared = |mut b: Belief, per_mode: bool| {
            let mut rng = ChaCha8Rng::seed_from_u64(2);
            if per_mode {
                resample_with(&mut b, |b, i| mode_kernel(b, i, 30.0, &params), &mut rng);
            } else {
                resample(&mut b, &global, &mut rng);
            }
            b.particles
                .iter()
                .filter(|p| off_mode_deg(p) > 10.0)
                .count()
        };
        assert_eq!(
            smeared(b.clone(), true),
            0,
            "per mode: copies left their heading"
        );
        assert!(
            smeared(b, false) > 50,
            "one kernel should smear the headings"
        );
    }

    #[test]
    fn the_discount_narrows_the_kernel_by_its_bandwidth() {
        let silverman = Bandwidth::Silverman.h(500);
        let discount = Bandwidth::Discount(LIU_WEST_DELTA).h(500);
        assert!(
            (silverman - 0.501).abs() < 1e-3,
            "Silverman h = {silverman}"
        );
        assert!((discount - 0.1425).abs() < 1e-3, "δ = 0.98: h = {discount}");
        let b = two_headings();
        let wide = regularised_kernel(&b, &UpdateParams::default());
        let narrow = regularised_kernel(
            &b,
            &UpdateParams {
                kernel_bandwidth_rot: Bandwidth::Discount(LIU_WEST_DELTA),
                ..UpdateParams::default()
            },
        );
        // σ² = h² λ + floor² on the widest axis
        let floor = UpdateParams::default().jitter_rot.to_degrees();
        let spread = |k: &Kernel| (rot_sigma_deg(k).powi(2) - floor * floor).sqrt();
        let ratio = spread(&narrow) / spread(&wide);
        let h_ratio = discount / Bandwidth::Silverman.h(b.len());
        assert!(
            (ratio - h_ratio).abs() < 0.01,
            "rotation σ ratio {ratio}, h ratio {h_ratio}"
        );
        let (Some(w), Some(n)) = (wide.shrink, narrow.shrink) else {
            panic!("both kernels shrink");
        };
        assert!(
            n.a_rot > w.a_rot,
            "a smaller h shrinks less: a = {} vs {}",
            n.a_rot,
            w.a_rot
        );
        assert_eq!(n.a, w.a, "position keeps its bandwidth");
        assert_eq!(narrow.pos, wide.pos, "position keeps its bandwidth");
    }

    #[test]
    fn an_infinite_mode_is_the_one_kernel() {
        let b = two_headings();
        let params = UpdateParams::default();
        let best = b.best().unwrap().pose;
        let idx = b.particles.iter().position(|p| p.pose == best).unwrap();
        let all = mode_kernel(&b, idx, f64::INFINITY, &params);
        assert_eq!(all, regularised_kernel(&b, &params));
    }
}
