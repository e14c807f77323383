//! The contact observation model of §6.4.1: the likelihood that fingertip
//! `j` reads a contact if the object were at hypothesis `pⁱ`,
//!
//! ```text
//! Pr(y(j)=1 | x(j), pⁱ) = η·exp(−λ·d_ji)   if d_ji ≤ d_max and ⟨n_xj, n̂_pⁱ⟩ < 0
//!                       = 0                 otherwise
//! ```
//!
//! with `d_ji` the Euclidean distance (m) from the fingertip to the nearest
//! point of the cloud posed at `pⁱ`, `n̂_pⁱ` that point's outward normal and
//! `n_xj` the pad normal (the fingertip site's z axis). `h(x, pⁱ)` stacks the
//! fingertips. The nearest point comes from the one object-frame KD-tree of
//! [`CloudTree`], queried with the fingertip mapped by `(pⁱ)⁻¹` — no cloud is
//! ever re-posed or re-indexed per hypothesis.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::geometry::CloudTree;

/// Tunables of the observation model (Golem's `FTModelDesc` as a start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservationParams {
    /// Normaliser η ∈ (0, 1]: the likelihood at zero distance.
    pub eta: f64,
    /// Decay rate λ (1/m), > 0. Golem uses 1/m, which varies the likelihood by
    /// only 10 % over d_max.
    pub lambda: f64,
    /// Sensing range d_max (m); Golem's `distMax` = 0.10.
    pub d_max: f64,
}

/// The fingertip model's parameters, in the information-gain cost (§6.4.2)
/// and in the update (§6.4.4): λ = 200 /m, d_max = 3 cm, a 5 mm decay,
/// about the fingertip's radius. A fingertip reads contact where it
/// touches the surface, not 2 cm away. The strategies use the finger-link
/// model with [`FITTED_FINGER_OBSERVATION`] for both by default.
///
/// Why this one for both steps of the fingertip model: with a smooth model for the cost
/// ([`SMOOTH_OBSERVATION`]) and this one for the update, IR3ne succeeded in
/// 7 of 40 paired 6 cm scenarios, with this one for both in 11 (McNemar
/// p = 0.125), and with the smooth one for both in 4, where only 107 of 242
/// updates brought the estimate closer (`examples/sensor_ablation.rs`,
/// `results/sensor_ablation.md`). Nothing showed that the two steps need
/// different models, and the update needs the sharp one.
pub const CONTACT_OBSERVATION: ObservationParams = ObservationParams {
    eta: 1.0,
    lambda: 200.0,
    d_max: 0.03,
};

/// A smooth sensing model (λ = 10 /m, d_max = 10 cm: h falls to e⁻¹ at
/// d_max), the alternative of the ablation behind [`CONTACT_OBSERVATION`].
/// It says a fingertip 2 cm from the surface reads contact with probability
/// 0.82, so in the update a no-contact reading there costs the true pose a
/// factor 0.18.
pub const SMOOTH_OBSERVATION: ObservationParams = ObservationParams {
    eta: 1.0,
    lambda: 10.0,
    d_max: 0.10,
};

/// The finger-link model's parameters fitted to the simulated hand's torque
/// detector: η = 0.75, λ = 500 /m, d_max = 1 cm, the maximum-likelihood
/// grid point over the readings at 1720 finger observations of MYCROFT runs
/// at 6 cm (scenarios the bench does not use; `examples/contact_model_fit.rs`).
/// A finger in contact with the true object reads contact in 3 of 4
/// observations: the motion stops at the first detection, before the other
/// touching fingers' filters respond.
pub const FITTED_FINGER_OBSERVATION: ObservationParams = ObservationParams {
    eta: 0.75,
    lambda: 500.0,
    d_max: 0.01,
};

/// Slack (m) of [`ObservationModel::finger_likelihood`]'s bound on a
/// sphere's gap: far above the rounding of a distance of a metre or less.
const BOUND_MARGIN: f64 = 1e-9;

impl ObservationParams {
    /// `Pr(y = 1)` at distance `d` (m) from the surface, the facing
    /// condition aside: `η·exp(−λ·max(d, 0))` if `d ≤ d_max`, else 0 (a
    /// negative finger gap is a link inside the model cloud).
    #[inline]
    pub fn hit_probability(&self, d: f64) -> f64 {
        if d <= self.d_max {
            self.eta * (-self.lambda * d.max(0.0)).exp()
        } else {
            0.0
        }
    }
}

impl Default for ObservationParams {
    /// [`CONTACT_OBSERVATION`].
    fn default() -> Self {
        CONTACT_OBSERVATION
    }
}

/// Which part of each finger a contact reading is judged from: in the
/// belief update, the readings at an observation (the path's readings are
/// always the fingertips'); in the information-gain cost, the readings the
/// hypotheses predict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactModel {
    /// §6.4.1: the fingertip pad's distance and facing
    /// ([`ObservationModel::contact_likelihood`]).
    #[default]
    Fingertip,
    /// The whole finger's gap, any link, either side
    /// ([`ObservationModel::finger_likelihood`]).
    FingerLinks,
}

impl ContactModel {
    /// The model's parameters: [`CONTACT_OBSERVATION`] for the fingertip
    /// pads, [`FITTED_FINGER_OBSERVATION`] for the finger links.
    pub fn parameters(self) -> ObservationParams {
        match self {
            ContactModel::Fingertip => CONTACT_OBSERVATION,
            ContactModel::FingerLinks => FITTED_FINGER_OBSERVATION,
        }
    }
}

/// Why an observation model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ObservationError {
    #[error("the observation model needs one normal per cloud point (cloud has {points} points, {normals} normals)")]
    MissingNormals { points: usize, normals: usize },
}

/// §6.4.1 contact likelihoods for an object cloud with normals.
#[derive(Debug, Clone)]
pub struct ObservationModel {
    cloud: Arc<CloudTree>,
    pub params: ObservationParams,
    /// A sphere (object-frame centre, radius m) holding every cloud point:
    /// a finger farther than d_max from it reads no contact, without a
    /// nearest-point query.
    bound: (Point3<f64>, f64),
}

impl ObservationModel {
    /// `cloud` must carry normals (object frame, unit, outward).
    pub fn new(cloud: Arc<CloudTree>, params: ObservationParams) -> Result<Self, ObservationError> {
        if cloud.normals().len() != cloud.points().len() {
            return Err(ObservationError::MissingNormals {
                points: cloud.points().len(),
                normals: cloud.normals().len(),
            });
        }
        let pts = cloud.points();
        let centre = if pts.is_empty() {
            Point3::origin()
        } else {
            Point3::from(pts.iter().map(|p| p.coords).sum::<Vector3<f64>>() / pts.len() as f64)
        };
        let radius = pts.iter().map(|p| (p - centre).norm()).fold(0.0, f64::max);
        Ok(ObservationModel {
            cloud,
            params,
            bound: (centre, radius),
        })
    }

    pub fn cloud(&self) -> &Arc<CloudTree> {
        &self.cloud
    }

    /// The likelihood from distance `d` (m) and the pad/surface normals
    /// (world frame); the case split of §6.4.1.
    #[inline]
    fn likelihood(&self, d: f64, pad: &Vector3<f64>, surface: &Vector3<f64>) -> f64 {
        if pad.dot(surface) < 0.0 {
            self.params.hit_probability(d)
        } else {
            0.0
        }
    }

    /// `Pr(y(j)=1 | x(j), p)` for a fingertip with world pose `tip` (its z
    /// axis is the pad normal) and the object at pose `pose`.
    pub fn contact_likelihood(&self, tip: &Isometry3<f64>, pose: &Isometry3<f64>) -> f64 {
        // fingertip in the object frame of this hypothesis: one tree for all
        let q = pose.inverse_transform_point(&tip.translation.vector.into());
        // beyond d_max of the bounding box is beyond d_max of every point
        if self.cloud.box_distance(&q) - BOUND_MARGIN > self.params.d_max {
            return 0.0;
        }
        let (i, d) = self.cloud.nearest(&q);
        if d > self.params.d_max {
            return 0.0;
        }
        let surface = pose.rotation * self.cloud.normals()[i];
        let pad = tip.rotation * Vector3::z();
        self.likelihood(d, &pad, &surface)
    }

    /// [`ObservationModel::contact_likelihood`] and how deep (m) the
    /// fingertip would be inside the object at `pose`: its depth below the
    /// nearest model point along that point's outward normal, 0 outside (the
    /// free-space test of the update's no-contact readings,
    /// [`crate::belief::update`]); one nearest-point query for both.
    pub fn likelihood_and_depth(&self, tip: &Isometry3<f64>, pose: &Isometry3<f64>) -> (f64, f64) {
        let q = pose.inverse_transform_point(&tip.translation.vector.into());
        let (i, d) = self.cloud.nearest(&q);
        let normal = self.cloud.normals()[i];
        let depth = (self.cloud.points()[i] - q).dot(&normal).max(0.0);
        let pad = tip.rotation * Vector3::z();
        (self.likelihood(d, &pad, &(pose.rotation * normal)), depth)
    }

    /// The finger-link contact model of the update: the likelihood that a
    /// finger whose links are covered by `spheres` (world centre, radius m)
    /// touches the object at `pose`, from the finger's gap to the cloud,
    /// `g = min_k (d_k − r_k)`: `η·exp(−λ·max(g, 0))` if `g ≤ d_max`, else 0.
    /// No facing condition: the hand senses contact by joint torque, on any
    /// link and either side of it (see [`crate::belief::update`]).
    pub fn finger_likelihood(&self, spheres: &[(Point3<f64>, f64)], pose: &Isometry3<f64>) -> f64 {
        // every sphere's gap is at least its distance to the bounding sphere
        let (centre, radius) = (pose * self.bound.0, self.bound.1);
        if spheres
            .iter()
            .all(|(c, r)| (c - centre).norm() - radius - r > self.params.d_max)
        {
            return 0.0;
        }
        self.params
            .hit_probability(self.finger_gap_within(spheres, pose, self.params.d_max))
    }

    /// The finger's gap [`ObservationModel::finger_gap`] when it is at most
    /// `limit` (m); otherwise some value above `limit`. A sphere is queried
    /// only if it could still lower the gap below both `limit` and the
    /// least gap found: the distance to the cloud is 1-Lipschitz, so a
    /// sphere's gap is at least the previous sphere's (found or bounded)
    /// less the distance between their centres and the growth of the radius,
    /// and at least its centre's distance to the cloud's bounding box less
    /// its radius. [`BOUND_MARGIN`] keeps the bound below the computed
    /// distances.
    fn finger_gap_within(
        &self,
        spheres: &[(Point3<f64>, f64)],
        pose: &Isometry3<f64>,
        limit: f64,
    ) -> f64 {
        let mut best = f64::INFINITY;
        let mut bound = f64::NEG_INFINITY;
        let mut prev: Option<&(Point3<f64>, f64)> = None;
        for sphere in spheres {
            let (c, r) = sphere;
            if let Some((pc, pr)) = prev {
                bound -= (c - pc).norm() + (r - pr);
            }
            prev = Some(sphere);
            if bound - BOUND_MARGIN >= best.min(limit) {
                continue;
            }
            let q = pose.inverse_transform_point(c);
            bound = bound.max(self.cloud.box_distance(&q) - r);
            if bound - BOUND_MARGIN >= best.min(limit) {
                continue;
            }
            let (_, d) = self.cloud.nearest(&q);
            let gap = d - r;
            if gap < best {
                best = gap;
            }
            bound = gap;
        }
        best
    }

    /// The finger's gap (m) to the cloud at `pose` and which sphere and
    /// cloud point (index) realise it; `(∞, 0, 0)` for no spheres.
    pub fn finger_gap(
        &self,
        spheres: &[(Point3<f64>, f64)],
        pose: &Isometry3<f64>,
    ) -> (f64, usize, usize) {
        let mut best = (f64::INFINITY, 0, 0);
        for (k, (c, r)) in spheres.iter().enumerate() {
            let (i, d) = self.cloud.nearest(&pose.inverse_transform_point(c));
            if d - r < best.0 {
                best = (d - r, k, i);
            }
        }
        best
    }

    /// The finger's signed gap (m) to the object at `pose`: the least
    /// `d − r` over its spheres, with `d` negated where the sphere's centre
    /// lies behind the nearest model point's outward normal (inside the
    /// object); ∞ for no spheres. Meaningful for a closed model cloud: in a
    /// hollow object's mouth, seen only from outside, the nearest point is
    /// the outer wall's and a free finger reads as inside
    /// ([`crate::grasp::strategy::GRASP_CHECK_M`]'s doc).
    pub fn finger_signed_gap(&self, spheres: &[(Point3<f64>, f64)], pose: &Isometry3<f64>) -> f64 {
        spheres
            .iter()
            .map(|(c, r)| {
                let q = pose.inverse_transform_point(c);
                let (i, d) = self.cloud.nearest(&q);
                let outside = (q - self.cloud.points()[i]).dot(&self.cloud.normals()[i]) >= 0.0;
                if outside {
                    d - r
                } else {
                    -d - r
                }
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// `h(x, p)`: the likelihoods of every fingertip, stacked.
    pub fn h(&self, tips: &[Isometry3<f64>], pose: &Isometry3<f64>) -> Vec<f64> {
        tips.iter()
            .map(|t| self.contact_likelihood(t, pose))
            .collect()
    }

    /// Reference `h` that poses every point and scans them all (tests).
    pub fn h_brute_force(&self, tips: &[Isometry3<f64>], pose: &Isometry3<f64>) -> Vec<f64> {
        tips.iter()
            .map(|t| {
                let c = t.translation.vector;
                let (mut best, mut bi) = (f64::INFINITY, 0);
                for (i, p) in self.cloud.points().iter().enumerate() {
                    let d = ((pose * p).coords - c).norm();
                    if d < best {
                        best = d;
                        bi = i;
                    }
                }
                let surface = pose.rotation * self.cloud.normals()[bi];
                self.likelihood(best, &(t.rotation * Vector3::z()), &surface)
            })
            .collect()
    }
}

/// Eq. 6.7: `J = 1/(k−1)·Σ_{i≥2} exp(−‖h(x',pⁱ) − h(x',p¹)‖₂)` ∈ (0, 1] from
/// the stacked readings `hs[i] = h(x', pⁱ)` (`hs[0]` is `p¹`). With a single
/// hypothesis there is nothing to tell apart and J = 1.
pub fn information_factor(hs: &[Vec<f64>]) -> f64 {
    if hs.len() < 2 {
        return 1.0;
    }
    let h1 = &hs[0];
    let sum: f64 = hs[1..]
        .iter()
        .map(|hi| {
            let phi = hi
                .iter()
                .zip(h1)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            (-phi).exp()
        })
        .sum();
    sum / (hs.len() - 1) as f64
}

/// What a contact touched: only [`Touched::Object`] contacts update the belief
/// (§6.4.4: a contact with the environment skips the update).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touched {
    Object,
    /// The table or anything else that is not the object.
    Environment,
}
