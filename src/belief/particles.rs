//! The belief over the object pose: weighted particles (§6.3.2, §7.3.1).

use nalgebra::{Isometry3, Matrix3, Vector3};

use crate::geometry::rot_angle_dot;
use crate::geometry::se3::weighted_mean;

/// One pose hypothesis: object → world, with its importance weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    pub pose: Isometry3<f64>,
    /// Importance weight; the weights of a [`Belief`] sum to 1.
    pub weight: f64,
}

/// A particle set with normalised weights.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Belief {
    pub particles: Vec<Particle>,
}

/// How spread a belief is around a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Weighted RMS distance of particle positions from their weighted mean (m).
    pub position_std: f64,
    /// Weighted mean rotation angle of the particles from the reference (degrees).
    pub mean_angle_deg: f64,
}

impl Belief {
    /// Normalises the weights to sum 1 (uniform if they are all 0 or not finite).
    pub fn new(mut particles: Vec<Particle>) -> Belief {
        let s: f64 = particles.iter().map(|p| p.weight).sum();
        let n = particles.len() as f64;
        for p in &mut particles {
            p.weight = if s > 0.0 && s.is_finite() {
                p.weight / s
            } else {
                1.0 / n
            };
        }
        Belief { particles }
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }

    pub fn poses(&self) -> Vec<Isometry3<f64>> {
        self.particles.iter().map(|p| p.pose).collect()
    }

    pub fn weights(&self) -> Vec<f64> {
        self.particles.iter().map(|p| p.weight).collect()
    }

    /// The heaviest particle.
    pub fn best(&self) -> Option<&Particle> {
        self.particles
            .iter()
            .max_by(|a, b| a.weight.total_cmp(&b.weight))
    }

    /// The `n` heaviest particles, heaviest first.
    pub fn top(&self, n: usize) -> Vec<Particle> {
        let mut v = self.particles.clone();
        v.sort_by(|a, b| b.weight.total_cmp(&a.weight));
        v.truncate(n);
        v
    }

    /// Weighted mean and covariance of `f(particle)` (e.g. the position);
    /// None when the weights do not sum to a positive finite number.
    pub fn moments(
        &self,
        f: impl Fn(&Particle) -> Vector3<f64>,
    ) -> Option<(Vector3<f64>, Matrix3<f64>)> {
        let w: f64 = self.particles.iter().map(|p| p.weight).sum();
        if w <= 0.0 || !w.is_finite() {
            return None;
        }
        let mean: Vector3<f64> = self
            .particles
            .iter()
            .map(|p| f(p) * p.weight)
            .sum::<Vector3<f64>>()
            / w;
        let cov = self
            .particles
            .iter()
            .map(|p| {
                let e = f(p) - mean;
                e * e.transpose() * p.weight
            })
            .sum::<Matrix3<f64>>()
            / w;
        Some((mean, cov))
    }

    /// Spread around `reference` (e.g. the estimate): weighted position std about
    /// the weighted mean position, and weighted mean angle to `reference`.
    pub fn spread(&self, reference: &Isometry3<f64>) -> Spread {
        let mean = weighted_mean(
            self.particles.iter().map(|p| (p.pose, p.weight)),
            &reference.rotation,
        )
        .map_or(Vector3::zeros(), |m| m.translation.vector);
        let (mut var, mut ang, mut sw) = (0.0, 0.0, 0.0);
        for p in &self.particles {
            var += p.weight * (p.pose.translation.vector - mean).norm_squared();
            ang += p.weight * rot_angle_dot(&p.pose.rotation, &reference.rotation);
            sw += p.weight;
        }
        if sw <= 0.0 {
            return Spread {
                position_std: 0.0,
                mean_angle_deg: 0.0,
            };
        }
        Spread {
            position_std: (var / sw).sqrt(),
            mean_angle_deg: (ang / sw).to_degrees(),
        }
    }
}
