//! Camera-to-robot calibration error: the systematic error that puts the
//! thesis's estimates centimetres off the truth (Table 6.1: 5.3–6.4 cm).
//!
//! A calibration is never exact, and its error is the same for every view
//! taken with it (SENSORS.md): one rigid transform `E` per trial, between
//! the world the camera really sees and the world the robot believes it sees,
//! `believed = E · true`. Every query point and normal the robot receives is
//! mapped through `E`, so the fitted belief is off by about `E` and no
//! number of views averages it away.
//!
//! The model, with the pose-error magnitude `m` (cm) as its one parameter:
//! - translation `t ~ N(0, σ² I₃)` with `σ = m / 1.5382` cm, so the median of
//!   `|t|` (a Maxwell variable, median 1.5382 σ) is `m`;
//! - rotation: a rotation vector `r ~ N(0, σ_r² I₃)` about the object's centre,
//!   `σ_r = ROT_DEG_PER_CM · σ`, so the median rotation angle is
//!   `ROT_DEG_PER_CM · m` (2°/cm: 12° at 6 cm, quaternion distance 0.0055,
//!   the low end of Table 6.1's 0.006–0.055). Parametrising the rotation
//!   about the object's centre keeps `m` the object's displacement; any rigid
//!   error of the scene can be written this way.
//!
//! The robot knows the distribution, not the draw: [`Calibration::spread`]
//! composes each particle with its own sample of `E⁻¹`, so the belief covers
//! the truth as in the thesis's trials. `m = 0` is an exact calibration
//! (`E` = identity, the belief left as fitted).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

use crate::belief::{Belief, Particle};

/// Median of the Maxwell distribution in units of σ (√(2·Q⁻¹(3/2, 1/2))).
pub const MAXWELL_MEDIAN: f64 = 1.538_172;

/// The rule tying rotation to translation: median rotation (degrees) per
/// centimetre of median translation.
pub const ROT_DEG_PER_CM: f64 = 2.0;

/// The calibration-error distribution of one condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Median translational magnitude `m` (cm).
    pub pose_error_cm: f64,
    /// Draws of `E⁻¹` composed with each fitted particle in
    /// [`Calibration::spread`]: the belief holds this many times the fitted
    /// particles ([`DEFAULT_DRAWS`]; no effect at an exact calibration).
    pub draws: usize,
}

/// One calibration draw per fitted particle: the belief holds the 500 fitted
/// particles ([`crate::perception::params::FittingParams::particles`]).
pub const DEFAULT_DRAWS: usize = 1;

/// Most draws per fitted particle `--belief-draws` accepts.
pub const MAX_DRAWS: usize = 16;

impl Default for Calibration {
    fn default() -> Self {
        Calibration::exact()
    }
}

impl Calibration {
    /// The distribution of median magnitude `pose_error_cm`, one draw per
    /// fitted particle.
    pub fn new(pose_error_cm: f64) -> Calibration {
        Calibration {
            pose_error_cm,
            draws: DEFAULT_DRAWS,
        }
    }

    /// An exact calibration.
    pub fn exact() -> Calibration {
        Calibration::new(0.0)
    }

    /// σ of each translation component (m).
    pub fn sigma_m(&self) -> f64 {
        self.pose_error_cm / MAXWELL_MEDIAN / 100.0
    }

    /// σ of each rotation-vector component (rad).
    pub fn sigma_rad(&self) -> f64 {
        (ROT_DEG_PER_CM * self.pose_error_cm / MAXWELL_MEDIAN).to_radians()
    }

    /// One draw of `E` about `centre` (world): six standard normals from
    /// `rng`, translation first.
    pub fn sample(&self, centre: &Point3<f64>, rng: &mut impl Rng) -> Isometry3<f64> {
        let z: [f64; 6] = std::array::from_fn(|_| rng.sample(StandardNormal));
        if self.pose_error_cm == 0.0 {
            return Isometry3::identity();
        }
        let t = Vector3::new(z[0], z[1], z[2]) * self.sigma_m();
        let r = UnitQuaternion::from_scaled_axis(Vector3::new(z[3], z[4], z[5]) * self.sigma_rad());
        let c = Translation3::from(centre.coords);
        Translation3::from(t) * c * Isometry3::from_parts(Translation3::identity(), r) * c.inverse()
    }

    /// The belief the robot holds given the calibration's distribution: each
    /// particle `p` composed with [`Calibration::draws`] draws `E_i⁻¹` of its
    /// own about the particle's `centre` (object frame), each keeping `p`'s
    /// weight. Unchanged for an exact calibration.
    pub fn spread(&self, belief: &Belief, centre: &Point3<f64>, rng: &mut impl Rng) -> Belief {
        if self.pose_error_cm == 0.0 {
            return belief.clone();
        }
        let draws = self.draws.max(1);
        let mut particles = Vec::with_capacity(belief.len() * draws);
        for p in &belief.particles {
            for _ in 0..draws {
                particles.push(Particle {
                    pose: self.sample(&(p.pose * centre), rng).inverse() * p.pose,
                    weight: p.weight,
                });
            }
        }
        Belief::new(particles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn the_median_displacement_of_the_centre_is_the_nominal_magnitude() {
        let cal = Calibration::new(6.0);
        let centre = Point3::new(0.5, 0.1, 0.8);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut d: Vec<f64> = (0..4001)
            .map(|_| (cal.sample(&centre, &mut rng) * centre - centre).norm())
            .collect();
        d.sort_by(f64::total_cmp);
        let median = d[2000];
        assert!((median - 0.06).abs() < 0.003, "median {median} m");
        let mut a: Vec<f64> = (0..4001)
            .map(|_| cal.sample(&centre, &mut rng).rotation.angle().to_degrees())
            .collect();
        a.sort_by(f64::total_cmp);
        assert!((a[2000] - 12.0).abs() < 0.6, "median angle {}°", a[2000]);
    }

    #[test]
    fn an_exact_calibration_changes_nothing() {
        let cal = Calibration::exact();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert_eq!(
            cal.sample(&Point3::new(1.0, 2.0, 3.0), &mut rng),
            Isometry3::identity()
        );
        let b = Belief::new(vec![Particle {
            pose: Isometry3::translation(0.1, 0.2, 0.3),
            weight: 1.0,
        }]);
        assert_eq!(
            cal.spread(&b, &Point3::origin(), &mut rng).particles,
            b.particles
        );
    }

    #[test]
    fn each_fitted_particle_gets_its_own_draws() {
        let fitted = Belief::new(
            (0..3)
                .map(|i| Particle {
                    pose: Isometry3::translation(0.1 * i as f64, 0.0, 0.0),
                    weight: 1.0 + i as f64,
                })
                .collect(),
        );
        let one = Calibration::new(6.0);
        let four = Calibration { draws: 4, ..one };
        let spread = |cal: &Calibration| {
            cal.spread(
                &fitted,
                &Point3::origin(),
                &mut ChaCha8Rng::seed_from_u64(3),
            )
        };
        let (b1, b4) = (spread(&one), spread(&four));
        assert_eq!((b1.len(), b4.len()), (3, 12));
        // the first draw of the first particle is the same; its others differ
        assert_eq!(b1.particles[0].pose, b4.particles[0].pose);
        assert_ne!(b4.particles[0].pose, b4.particles[1].pose);
        // every draw keeps its particle's (normalised) weight, in order
        for (k, p) in b4.particles.iter().enumerate() {
            let w = b1.particles[k / 4].weight / 4.0;
            assert!(
                (p.weight - w).abs() < 1e-12,
                "draw {k}: {} vs {w}",
                p.weight
            );
            let off = p.pose.translation.vector - fitted.particles[k / 4].pose.translation.vector;
            assert!(
                off.norm() < 0.3,
                "draw {k} is {} m from its particle",
                off.norm()
            );
        }
    }
}
