//! Every contact reading the belief has been updated with, kept so that a
//! pose can be scored against all of them at once: the target of the
//! resample-move step ([`crate::belief::moves`]) is the prior times the
//! product of every update's likelihood, not only the last one's.
//!
//! A reading is one fingertip pose and its contact flag: the observation's
//! fingertips, and the subsampled quiet path before it (all y = 0), exactly
//! the readings [`crate::belief::update::weigh`] multiplies in. Its factor is
//! [`crate::belief::update::log_likelihood`]'s. A fingertip farther than the
//! model's radius plus d_max from the posed object's centre is beyond d_max
//! of every surface point, so h = 0 there and its factor is the clamp's
//! (ε for a contact, 1 − ε for none) without a nearest-point query; most
//! path readings are that far from most hypotheses.

use std::slice;

use crate::geometry::Spheres;
use nalgebra::{Isometry3, Point3};

use crate::belief::observation::ObservationModel;
use crate::belief::update::{
    finger_log_likelihood, log_likelihood, subsample_path, ContactObservation, UpdateParams,
};

/// The readings of every update so far (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObservationHistory {
    readings: Vec<(Isometry3<f64>, bool)>,
    /// Finger-link readings (spheres, contact flag) of observations that have the fingers' shapes.
    fingers: Vec<(Spheres, bool)>,
    /// The object's centre (object frame) and the model cloud's largest
    /// distance from it (m).
    centre: Point3<f64>,
    radius: f64,
    /// Observations added.
    observations: usize,
}

impl ObservationHistory {
    /// An empty history for the model of `model`, bounded about `centre` (object frame).
    pub fn new(model: &ObservationModel, centre: &Point3<f64>) -> ObservationHistory {
        let radius = model
            .cloud()
            .points()
            .iter()
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max);
        ObservationHistory {
            readings: Vec::new(),
            fingers: Vec::new(),
            centre: *centre,
            radius,
            observations: 0,
        }
    }

    /// Adds `obs`'s fingertip readings and its path subsampled as the update does.
    pub fn push(&mut self, obs: &ContactObservation, params: &UpdateParams) {
        if obs.has_fingers() {
            self.fingers
                .extend(obs.fingers.iter().cloned().zip(obs.contact.iter().copied()));
        } else {
            self.readings
                .extend(obs.tips.iter().copied().zip(obs.contact.iter().copied()));
        }
        let path = subsample_path(&obs.path, params.path_spacing);
        self.readings.extend(path.into_iter().map(|t| (t, false)));
        self.observations += 1;
    }

    /// Observations added so far.
    pub fn observations(&self) -> usize {
        self.observations
    }

    /// Readings held (fingers, fingertips and path).
    pub fn readings(&self) -> usize {
        self.fingers.len() + self.readings.len()
    }

    /// ln Π Pr(y | x, pose) over every reading (module docs).
    pub fn log_likelihood(
        &self,
        model: &ObservationModel,
        pose: &Isometry3<f64>,
        params: &UpdateParams,
    ) -> f64 {
        self.log_likelihood_unless(model, pose, params, |_| false)
            .unwrap_or(f64::NEG_INFINITY)
    }

    /// [`ObservationHistory::log_likelihood`], or None as soon as `give_up`
    /// holds for a bound it cannot exceed. Every reading's factor is a
    /// clamped probability below 1, so each partial sum, in the order the
    /// full sum takes (finger readings, then the fingertip and path
    /// readings, added to the fingers' total), bounds the total from above;
    /// floating-point addition of a non-positive term never raises a sum,
    /// so the bound holds as computed. A total that is returned is the
    /// same number [`ObservationHistory::log_likelihood`] computes.
    pub fn log_likelihood_unless(
        &self,
        model: &ObservationModel,
        pose: &Isometry3<f64>,
        params: &UpdateParams,
        give_up: impl Fn(f64) -> bool,
    ) -> Option<f64> {
        let c = (pose * self.centre).coords;
        let reach = self.radius + model.params.d_max;
        let far_ok = !params.free_space_depth.is_finite();
        let (ln_eps, ln_one) = (params.epsilon.ln(), (1.0 - params.epsilon).ln());
        let far = |p: &Point3<f64>, r: f64| {
            let reach = reach + r;
            (p.coords - c).norm_squared() > reach * reach
        };
        let clamp_only = |y: bool| if y { ln_eps } else { ln_one };
        let mut fingers = -0.0;
        for (f, y) in &self.fingers {
            fingers += if f.iter().all(|(p, r)| far(p, *r)) {
                clamp_only(*y)
            } else {
                finger_log_likelihood(model, slice::from_ref(f), slice::from_ref(y), pose, params)
            };
            if give_up(fingers) {
                return None;
            }
        }
        let mut readings = -0.0;
        for (tip, y) in &self.readings {
            readings += if far_ok && (tip.translation.vector - c).norm_squared() > reach * reach {
                clamp_only(*y)
            } else {
                log_likelihood(
                    model,
                    slice::from_ref(tip),
                    slice::from_ref(y),
                    pose,
                    params,
                )
            };
            if give_up(fingers + readings) {
                return None;
            }
        }
        Some(fingers + readings)
    }
}
