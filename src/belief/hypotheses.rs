//! The k hypotheses used for planning (§6.3.1): `p¹ = argmax b` (the belief's
//! estimate) and `p²…pᵏ ~ b` drawn from the weighted particles, plus their
//! spread in a 6-D tangent space for the Mahalanobis distance `d_A` (eq. 6.6).
//!
//! Tangent coordinates of a pose `p` about `p¹`: `ξ(p) = [t_p − t_1 ; ω]` with
//! `ω` the rotation vector of `R_1ᵀ·R_p` (axis·angle, rad), i.e. position in
//! metres then rotation in radians. `A` is the diagonal covariance of the ξ of
//! the k hypotheses (the thesis: "the diagonal covariance matrix of the
//! sampled states"), with a floor so identical hypotheses stay invertible.

use nalgebra::{Isometry3, Vector3, Vector6};
use rand::Rng;
use rand_distr::{Distribution, WeightedIndex};

/// Default number of planning hypotheses (thesis: k = 5).
pub const DEFAULT_K: usize = 5;
/// Variance floor for the position coordinates (m²): (1 mm)².
pub const MIN_POSITION_VARIANCE: f64 = 1e-6;
/// Variance floor for the rotation coordinates (rad²): (0.01 rad)².
pub const MIN_ROTATION_VARIANCE: f64 = 1e-4;

/// Why hypotheses could not be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HypothesisError {
    #[error("k must be at least 1")]
    ZeroK,
    #[error(
        "the belief has no particles with positive finite weight; run the pose estimator first"
    )]
    EmptyBelief,
}

/// Tangent coordinates ξ of `p` about `base` (see module doc).
pub fn tangent(base: &Isometry3<f64>, p: &Isometry3<f64>) -> Vector6<f64> {
    let dt = p.translation.vector - base.translation.vector;
    let w: Vector3<f64> = (base.rotation.inverse() * p.rotation).scaled_axis();
    Vector6::new(dt.x, dt.y, dt.z, w.x, w.y, w.z)
}

/// The k planning hypotheses and their diagonal covariance.
#[derive(Debug, Clone, PartialEq)]
pub struct Hypotheses {
    /// `poses[0]` = p¹ (the estimate), then the sampled p²…pᵏ.
    pub poses: Vec<Isometry3<f64>>,
    /// Diagonal of A: variances of ξ (m² ×3, rad² ×3), floored.
    pub variance: Vector6<f64>,
}

impl Hypotheses {
    /// Hypotheses given directly (e.g. in tests); `poses[0]` is p¹.
    pub fn from_poses(poses: Vec<Isometry3<f64>>) -> Self {
        let variance = diagonal_variance(&poses);
        Hypotheses { poses, variance }
    }

    /// §6.3.1: p¹ = `estimate`, p²…pᵏ drawn with replacement from the weighted
    /// particles `belief` (pose, weight ≥ 0) using `rng`.
    pub fn sample<R: Rng>(
        belief: &[(Isometry3<f64>, f64)],
        estimate: &Isometry3<f64>,
        k: usize,
        rng: &mut R,
    ) -> Result<Self, HypothesisError> {
        if k == 0 {
            return Err(HypothesisError::ZeroK);
        }
        let w: Vec<f64> = belief
            .iter()
            .map(|(_, w)| if w.is_finite() && *w > 0.0 { *w } else { 0.0 })
            .collect();
        let dist = WeightedIndex::new(&w).map_err(|_| HypothesisError::EmptyBelief)?;
        let mut poses = Vec::with_capacity(k);
        poses.push(*estimate);
        for _ in 1..k {
            poses.push(belief[dist.sample(rng)].0);
        }
        Ok(Self::from_poses(poses))
    }

    pub fn k(&self) -> usize {
        self.poses.len()
    }

    /// The estimate p¹.
    pub fn estimate(&self) -> &Isometry3<f64> {
        &self.poses[0]
    }

    /// Mahalanobis norm `sqrt(ξᵀ A⁻¹ ξ)` of a tangent vector, with A
    /// normalised to unit mean variance per block (position, rotation):
    /// A's *shape* says which directions are uncertain while the result keeps
    /// the units of ξ, so β weighs d_A like the plain distance d.
    pub fn mahalanobis_norm(&self, xi: &Vector6<f64>) -> f64 {
        self.mahalanobis_norm_by(xi, MahalanobisScale::Mean)
    }

    /// [`Self::mahalanobis_norm`] with A normalised per block by `scale`:
    /// the mean variance (the default), or the least, so that no direction
    /// weighs more than in the plain distance and `d_A ≤ |ξ|`.
    pub fn mahalanobis_norm_by(&self, xi: &Vector6<f64>, scale: MahalanobisScale) -> f64 {
        let block = |r: std::ops::Range<usize>| {
            let v = &self.variance.as_slice()[r];
            match scale {
                MahalanobisScale::Mean => v.iter().sum::<f64>() / 3.0,
                MahalanobisScale::Least => v.iter().copied().fold(f64::INFINITY, f64::min),
            }
        };
        let (pm, rm) = (block(0..3), block(3..6));
        (0..6)
            .map(|j| {
                let a = self.variance[j] / if j < 3 { pm } else { rm };
                xi[j] * xi[j] / a
            })
            .sum::<f64>()
            .sqrt()
    }
}

/// How [`Hypotheses::mahalanobis_norm_by`] normalises the covariance's blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MahalanobisScale {
    /// Unit mean variance per block: directions less uncertain than the
    /// mean weigh more than in the plain distance: for an object at rest,
    /// whose height variance is at the 1 mm floor, with hypotheses spread
    /// σ = 2–3 cm horizontally, height weighs √(2σ²/3) / 1 mm = 16–24×.
    #[default]
    Mean,
    /// Unit least variance per block: every direction weighs at most as in
    /// the plain distance, the more uncertain ones less.
    Least,
}

fn diagonal_variance(poses: &[Isometry3<f64>]) -> Vector6<f64> {
    let floor = Vector6::new(
        MIN_POSITION_VARIANCE,
        MIN_POSITION_VARIANCE,
        MIN_POSITION_VARIANCE,
        MIN_ROTATION_VARIANCE,
        MIN_ROTATION_VARIANCE,
        MIN_ROTATION_VARIANCE,
    );
    let Some(base) = poses.first() else {
        return floor;
    };
    let xs: Vec<Vector6<f64>> = poses.iter().map(|p| tangent(base, p)).collect();
    let n = xs.len() as f64;
    let mean = xs.iter().fold(Vector6::zeros(), |a, x| a + x) / n;
    let var = xs.iter().fold(Vector6::zeros(), |a, x| {
        a + (x - mean).component_mul(&(x - mean))
    }) / n;
    var.sup(&floor)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    /// Hypotheses spread 3 cm along x and y, none in z (an object at rest):
    /// the mean-normalised d_A weighs a height offset far more than the
    /// plain distance, the least-normalised one never more.
    #[test]
    fn least_scaled_mahalanobis_never_exceeds_the_plain_norm() {
        let at = |x: f64, y: f64| {
            Isometry3::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::identity())
        };
        let h = Hypotheses::from_poses(vec![
            at(0.0, 0.0),
            at(0.03, 0.0),
            at(-0.03, 0.0),
            at(0.0, 0.03),
            at(0.0, -0.03),
        ]);
        let up = Vector6::new(0.0, 0.0, 0.01, 0.0, 0.0, 0.0);
        let mean = h.mahalanobis_norm_by(&up, MahalanobisScale::Mean);
        let least = h.mahalanobis_norm_by(&up, MahalanobisScale::Least);
        assert!(mean > 0.1, "1 cm up weighs {mean} m with the mean scale");
        assert!((least - 0.01).abs() < 1e-12, "{least}");
        let across = Vector6::new(0.02, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!(h.mahalanobis_norm_by(&across, MahalanobisScale::Least) < 0.02 * 0.1);
        assert_eq!(h.mahalanobis_norm(&up), mean);
    }
}
