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

    /// The `n` heaviest particles, heaviest first. Where the cut falls among
    /// particles of equal weight, the places left go to tied particles spread
    /// evenly over their index order, not to the first ones: after
    /// resampling every weight is equal and copies of a parent sit side by
    /// side in parent order, so the first `n` would be copies of a few
    /// parents, while an even spread takes each parent in proportion to its
    /// copies (a systematic sample of the belief).
    pub fn top(&self, n: usize) -> Vec<Particle> {
        let w = |i: usize| self.particles[i].weight;
        let mut order: Vec<usize> = (0..self.particles.len()).collect();
        order.sort_by(|&a, &b| w(b).total_cmp(&w(a)));
        if n < order.len() && n > 0 {
            let cut = w(order[n - 1]);
            let heavier = order.iter().take_while(|&&i| w(i) > cut).count();
            let tied: Vec<usize> = order[heavier..]
                .iter()
                .copied()
                .take_while(|&i| w(i) == cut)
                .collect();
            let places = n - heavier;
            order.truncate(heavier);
            order.extend((0..places).map(|j| tied[j * tied.len() / places]));
        }
        order.truncate(n);
        order.into_iter().map(|i| self.particles[i]).collect()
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

#[cfg(test)]
mod tests {
    use super::*;

    fn belief(weights: &[f64]) -> Belief {
        Belief::new(
            weights
                .iter()
                .enumerate()
                .map(|(i, &w)| Particle {
                    pose: Isometry3::translation(i as f64, 0.0, 0.0),
                    weight: w,
                })
                .collect(),
        )
    }

    fn indices(top: &[Particle]) -> Vec<usize> {
        top.iter().map(|p| p.pose.translation.x as usize).collect()
    }

    #[test]
    fn top_takes_the_heaviest_first() {
        let b = belief(&[0.1, 0.4, 0.2, 0.3]);
        assert_eq!(indices(&b.top(3)), vec![1, 3, 2]);
        assert_eq!(indices(&b.top(9)), vec![1, 3, 2, 0]);
        assert!(b.top(0).is_empty());
    }

    #[test]
    fn top_spreads_its_places_over_tied_particles() {
        // a resampled belief: every weight equal, so the starts span it
        let b = belief(&[0.1; 10]);
        assert_eq!(indices(&b.top(5)), vec![0, 2, 4, 6, 8]);
        // the heavier particle first, then the tie at the cut spread out
        let b = belief(&[0.05, 0.05, 0.05, 0.05, 0.5, 0.05, 0.05, 0.05, 0.05]);
        assert_eq!(indices(&b.top(3)), vec![4, 0, 5]);
    }
}
