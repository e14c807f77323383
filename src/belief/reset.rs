//! Prior resetting: the sequential filter checked, after every update,
//! against the perception prior weighted by every reading so far, and
//! replaced by it when the prior explains the readings better (sensor
//! resetting, Lenser & Veloso 2000; the augmented particle filter of Thrun,
//! Burgard & Fox, *Probabilistic Robotics* 2005, §8.3.5).
//!
//! Why it was tried: a closing that feels nothing rules out the particles
//! inside the hand, and a sequential filter whose particles all sit there
//! keeps the least-wrong of them; the regularisation kernel spreads them,
//! the next plan closes on the new estimate, and the estimate can walk away
//! from the truth (in `results/grasp_6cm_40` a coke bottle's estimate went
//! from 4 to 25 cm off over nine empty closings, a stapler's from 9 to
//! 21 cm). The prior's particles still cover the truth (≥ 95 % of the 6 cm
//! trials), so the posterior over them, each weighted by the product of
//! every update's likelihood, is the Bayesian posterior by importance
//! sampling from the prior.
//!
//! Measured (`examples/sensor_ablation.rs`, study `reset`,
//! `results/reset_ablation.md`: 80 paired scenarios at 6 cm, 1 view, with
//! the finger test): no detectable difference. MYCROFT 39 of 80 with the
//! check against 40 without (discordant 6 vs 7, McNemar p = 1.0), IR3ne 40
//! against 36 (8 vs 4, p = 0.39); the belief was reset after 97 of
//! MYCROFT's 276 updates. The
//! coke bottle above cannot be helped by it, because the object itself
//! moved: the first empty closing knocked it over (tilt 90°, 4.7 cm off
//! where it was seen when the next plan began) and the later ones pushed
//! it 11 cm in all (`object_moved_m`, `object_tilt_deg` of MYCROFT's trial
//! 12 rows in `results/grasp_6cm_40/grasp_iterations.csv`). A static
//! belief, reset or not, cannot follow an object the hand pushes; the
//! bench now records it (`object_moved_m`, `object_tilt_deg`). So the
//! check is off by default ([`UpdateParams::prior_reset`]).
//!
//! The test is the marginal likelihood of the readings, estimated twice:
//!
//! ```text
//! Ẑ_prior = Σ_i w⁰_i · Π_k Pr(y_k | p_i)        (prior samples p_i, weights w⁰ normalised)
//! Ẑ_filter = Π_k Σ_z w^{k−1}_z · Pr(y_k | b^z)   (each update's evidence, UpdateReport::ln_evidence)
//! ```
//!
//! Both estimate p(y_1:k). While the filter's particles follow the posterior
//! they sit where the likelihood is high and Ẑ_filter is the larger (and the
//! less noisy); when they have left the posterior's mass, the prior's
//! samples explain the readings better and Ẑ_prior > Ẑ_filter. Then the
//! belief is reset to the prior's samples reweighted by their likelihood,
//! kept within the update's gate around the estimate
//! ([`crate::belief::update::gate`]: the same bound on how far one update
//! may move the belief), and resampled with the regularised kernel. The
//! filter's evidence restarts from the prior's: the reset belief is that
//! estimate's posterior.
//!
//! Each prior sample's likelihood is accumulated update by update (the same
//! readings [`crate::belief::update::weigh`] multiplies in), so a check costs
//! one observation's readings per prior sample, as an update does.

use nalgebra::Isometry3;
use rand::Rng;

use crate::belief::kernel::{regularised_kernel, resample};
use crate::belief::observation::ObservationModel;
use crate::belief::prior::log_sum_exp;
use crate::belief::update::{
    gate, reading_log_likelihood, subsample_path, ContactObservation, UpdateParams,
};
use crate::belief::{Belief, Particle};

/// The prior's samples and their accumulated log-likelihoods, and the
/// filter's accumulated log evidence (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct PriorReset {
    prior: Belief,
    ln_likelihood: Vec<f64>,
    ln_filter_evidence: f64,
    resets: usize,
}

impl PriorReset {
    /// From the perception belief (the prior's samples, weighted).
    pub fn new(prior: &Belief) -> PriorReset {
        let prior = Belief::new(prior.particles.clone());
        PriorReset {
            ln_likelihood: vec![0.0; prior.len()],
            prior,
            ln_filter_evidence: 0.0,
            resets: 0,
        }
    }

    /// Resets so far.
    pub fn resets(&self) -> usize {
        self.resets
    }

    /// ln Ẑ_prior of the module docs.
    pub fn ln_prior_evidence(&self) -> f64 {
        log_sum_exp(self.ln_weights().into_iter())
    }

    /// ln(w⁰_i · Π_k Pr(y_k | p_i)) per prior sample: the unnormalised
    /// posterior weights in log space.
    fn ln_weights(&self) -> Vec<f64> {
        self.prior
            .particles
            .iter()
            .zip(&self.ln_likelihood)
            .map(|(p, l)| p.weight.max(f64::MIN_POSITIVE).ln() + l)
            .collect()
    }

    /// ln Ẑ_filter of the module docs.
    pub fn ln_filter_evidence(&self) -> f64 {
        self.ln_filter_evidence
    }

    /// Adds an update the filter made: `obs`'s readings to every prior
    /// sample, and the update's `ln_evidence` to the filter's.
    pub fn observe(
        &mut self,
        model: &ObservationModel,
        obs: &ContactObservation,
        ln_evidence: f64,
        params: &UpdateParams,
    ) {
        let path = subsample_path(&obs.path, params.path_spacing);
        for (p, l) in self.prior.particles.iter().zip(&mut self.ln_likelihood) {
            *l += reading_log_likelihood(model, obs, &path, &p.pose, params);
        }
        self.ln_filter_evidence += ln_evidence;
    }

    /// After [`Self::observe`]: if the prior explains the readings better
    /// than the filter (Ẑ_prior > Ẑ_filter), replaces `belief` by the prior's
    /// posterior within `gate_radius` of `estimate`, resampled (the prior's
    /// count) with the regularised kernel; true if it did. Nothing
    /// changes when no prior sample lies within the gate.
    pub fn check(
        &mut self,
        belief: &mut Belief,
        estimate: &Isometry3<f64>,
        gate_radius: f64,
        params: &UpdateParams,
        rng: &mut impl Rng,
    ) -> bool {
        let ln_w = self.ln_weights();
        let ln_prior = log_sum_exp(ln_w.iter().copied());
        if ln_prior.partial_cmp(&self.ln_filter_evidence) != Some(std::cmp::Ordering::Greater)
            || belief.is_empty()
        {
            return false;
        }
        let mut posterior = Belief::new(
            self.prior
                .particles
                .iter()
                .zip(&ln_w)
                .map(|(p, l)| Particle {
                    pose: p.pose,
                    weight: (l - ln_prior).exp(),
                })
                .collect(),
        );
        let inside = posterior
            .particles
            .iter()
            .filter(|p| {
                (p.pose.translation.vector - estimate.translation.vector).norm() <= gate_radius
                    && p.weight > 0.0
            })
            .count();
        if inside == 0 {
            return false;
        }
        gate(&mut posterior, estimate, gate_radius);
        // systematic resampling of the posterior, the prior's count, then the kernel
        let kernel = regularised_kernel(&posterior, &params.kernel());
        let mut reset = posterior;
        resample(&mut reset, &kernel, rng);
        *belief = reset;
        self.ln_filter_evidence = ln_prior;
        self.resets += 1;
        true
    }
}
