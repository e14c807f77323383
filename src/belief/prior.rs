//! The perception prior as a density: what the camera said about the object
//! pose, so that contact updates can be weighed against it long after the
//! particles that carried it were resampled away ([`crate::belief::moves`]).
//!
//! Perception fits particles to the query cloud (millimetre spread) and the
//! calibration's distribution spreads each one by its own draw of `E⁻¹`
//! ([`crate::perception::calibration`]): translation `N(0, σ_t² I₃)` of the
//! object's centre, rotation vector `N(0, σ_r² I₃)` about it. Once the table
//! has removed the vertical and the tilt ([`crate::belief::table`]), the
//! belief the robot holds is the mixture
//!
//! ```text
//! π₀(x) = Σ_i w_i · N(c_xy(x) − c_xy(f_i); σ_t² I₂) · N(θ(x, f_i); σ_r²)
//! ```
//!
//! over the fitted particles `f_i` at rest (weights `w_i`), with `c_xy` the
//! object centre's horizontal position and `θ` the rotation angle between
//! the two poses (a heading difference, both being upright). Fitted
//! particles closer than a quarter σ in position and heading are merged into
//! one component (their weights summed, the heaviest's pose kept), so the
//! density costs a few components per evaluation instead of hundreds; the
//! merge moves a component by at most σ/4, against the σ it is convolved with.
//!
//! σ has a floor ([`FIT_SIGMA_M`], [`FIT_SIGMA_RAD`]): the fitted particles'
//! own uncertainty, so that an exact calibration (0 cm) still has a density.

use nalgebra::{Isometry3, Point3};

use crate::belief::Belief;

/// Floor of σ_t (m): the visual fit's position uncertainty, about the 5 mm
/// voxel of the query cloud.
pub const FIT_SIGMA_M: f64 = 0.005;

/// Floor of σ_r (rad): the visual fit's heading uncertainty (2°).
pub const FIT_SIGMA_RAD: f64 = 0.035;

/// Components kept at most (the heaviest; the rest's weight is dropped).
pub const MAX_COMPONENTS: usize = 64;

/// One mixture component: a fitted pose at rest and its weight.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    pose: Isometry3<f64>,
    centre_xy: [f64; 2],
    ln_weight: f64,
}

/// The mixture density π₀ of the module docs.
#[derive(Debug, Clone, PartialEq)]
pub struct PosePrior {
    components: Vec<Component>,
    /// The object's centre (object frame): the point the calibration error
    /// rotates about.
    centre: Point3<f64>,
    sigma_t: f64,
    sigma_r: f64,
}

impl PosePrior {
    /// From the fitted particles at rest `fitted`, the object `centre`
    /// (object frame) and the calibration's σ_t (m) and σ_r (rad); each σ
    /// is combined with its floor in quadrature. None for an empty belief.
    pub fn new(
        fitted: &Belief,
        centre: &Point3<f64>,
        sigma_t: f64,
        sigma_r: f64,
    ) -> Option<PosePrior> {
        let sigma_t = sigma_t.hypot(FIT_SIGMA_M);
        let sigma_r = sigma_r.hypot(FIT_SIGMA_RAD);
        let mut order: Vec<usize> = (0..fitted.len()).collect();
        order.sort_by(|&a, &b| {
            fitted.particles[b]
                .weight
                .total_cmp(&fitted.particles[a].weight)
        });
        let mut merged: Vec<(Isometry3<f64>, f64)> = Vec::new();
        for i in order {
            let p = &fitted.particles[i];
            let c = p.pose * centre;
            let near = merged.iter_mut().find(|(q, _)| {
                let d = ((*q * centre) - c).xy().norm();
                d <= 0.25 * sigma_t && q.rotation.angle_to(&p.pose.rotation) <= 0.25 * sigma_r
            });
            match near {
                Some((_, w)) => *w += p.weight,
                None => merged.push((p.pose, p.weight)),
            }
        }
        merged.sort_by(|a, b| b.1.total_cmp(&a.1));
        merged.truncate(MAX_COMPONENTS);
        let total: f64 = merged.iter().map(|(_, w)| w).sum();
        if merged.is_empty() || total <= 0.0 || !total.is_finite() {
            return None;
        }
        let components = merged
            .into_iter()
            .filter(|(_, w)| *w > 0.0)
            .map(|(pose, w)| {
                let c = pose * centre;
                Component {
                    pose,
                    centre_xy: [c.x, c.y],
                    ln_weight: (w / total).ln(),
                }
            })
            .collect();
        Some(PosePrior {
            components,
            centre: *centre,
            sigma_t,
            sigma_r,
        })
    }

    /// How many mixture components the density has.
    pub fn components(&self) -> usize {
        self.components.len()
    }

    /// The object's centre (object frame) the density is taken about.
    pub fn centre(&self) -> Point3<f64> {
        self.centre
    }

    /// σ_t (m) and σ_r (rad) of every component, floors included.
    pub fn sigmas(&self) -> (f64, f64) {
        (self.sigma_t, self.sigma_r)
    }

    /// ln π₀(pose) up to a constant (the Gaussians' normalisers, the same
    /// for every pose, are left out).
    pub fn log_density(&self, pose: &Isometry3<f64>) -> f64 {
        let c = pose * self.centre;
        let (it, ir) = (
            0.5 / (self.sigma_t * self.sigma_t),
            0.5 / (self.sigma_r * self.sigma_r),
        );
        let terms = self.components.iter().map(|k| {
            let (dx, dy) = (c.x - k.centre_xy[0], c.y - k.centre_xy[1]);
            let a = pose.rotation.angle_to(&k.pose.rotation);
            k.ln_weight - (dx * dx + dy * dy) * it - a * a * ir
        });
        log_sum_exp(terms)
    }
}

/// ln Σ exp(xᵢ), stable; −∞ for no terms.
pub(crate) fn log_sum_exp(terms: impl Iterator<Item = f64> + Clone) -> f64 {
    let max = terms.clone().fold(f64::NEG_INFINITY, f64::max);
    if !max.is_finite() {
        return max;
    }
    max + terms.map(|t| (t - max).exp()).sum::<f64>().ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::belief::Particle;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn at(x: f64, y: f64, yaw_deg: f64, w: f64) -> Particle {
        Particle {
            pose: Isometry3::from_parts(
                Translation3::new(x, y, 0.1),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians()),
            ),
            weight: w,
        }
    }

    #[test]
    fn nearby_fits_merge_and_the_density_peaks_at_them() {
        let fitted = Belief::new(vec![
            at(0.5, 0.0, 0.0, 3.0),
            at(0.501, 0.0, 0.5, 1.0),
            at(0.5, 0.0, 150.0, 1.0),
        ]);
        let prior = PosePrior::new(&fitted, &Point3::origin(), 0.04, 0.14).unwrap();
        assert_eq!(prior.components(), 2, "two headings, two components");
        let peak = prior.log_density(&at(0.5, 0.0, 0.0, 1.0).pose);
        let off = prior.log_density(&at(0.54, 0.0, 0.0, 1.0).pose);
        // one σ_t away in x: ln density lower by ½ (σ_t combined with its floor)
        let s = 0.04f64.hypot(FIT_SIGMA_M);
        assert!(
            ((peak - off) - 0.5 * (0.04 / s).powi(2)).abs() < 1e-3,
            "{peak} {off}"
        );
        // the heavier heading is the more probable
        let other = prior.log_density(&at(0.5, 0.0, 150.0, 1.0).pose);
        assert!(peak > other + 1.0, "{peak} {other}");
        // height and the vertical are not the prior's business
        let mut high = at(0.5, 0.0, 0.0, 1.0).pose;
        high.translation.z += 0.3;
        assert!((prior.log_density(&high) - peak).abs() < 1e-12);
    }

    #[test]
    fn an_empty_belief_has_no_prior() {
        assert!(PosePrior::new(&Belief::default(), &Point3::origin(), 0.04, 0.1).is_none());
    }
}
