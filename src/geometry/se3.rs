//! SE(3) helpers shared by fitting and estimation: weighted
//! means and Gaussian-kernel mean-shift over poses.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use super::pose::rot_angle_dot;

/// Weighted mean pose: arithmetic mean of positions; rotations averaged as
/// quaternions after flipping each into the hemisphere of `reference`, then
/// renormalised (accurate for the concentrated sets it is used on).
pub fn weighted_mean(
    poses: impl IntoIterator<Item = (Isometry3<f64>, f64)>,
    reference: &UnitQuaternion<f64>,
) -> Option<Isometry3<f64>> {
    let (mut t, mut q, mut sw) = (Vector3::zeros(), nalgebra::Vector4::zeros(), 0.0);
    for (p, w) in poses {
        t += p.translation.vector * w;
        let c = p.rotation.coords;
        q += if c.dot(&reference.coords) < 0.0 {
            -c
        } else {
            c
        } * w;
        sw += w;
    }
    if sw <= 0.0 || q.norm() < 1e-12 {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::from(t / sw),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::from(q)),
    ))
}

/// Gaussian product kernel on SE(3): `exp(−‖Δt‖²/2h_t² − θ²/2h_r²)`.
#[derive(Debug, Clone, Copy)]
pub struct PoseKernel {
    /// Position bandwidth (m).
    pub h_pos: f64,
    /// Rotation bandwidth (rad).
    pub h_rot: f64,
}

impl PoseKernel {
    pub fn eval(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        let dt2 = (a.translation.vector - b.translation.vector).norm_squared();
        let th = rot_angle_dot(&a.rotation, &b.rotation);
        (-dt2 / (2.0 * self.h_pos * self.h_pos) - th * th / (2.0 * self.h_rot * self.h_rot)).exp()
    }

    /// Mean-shift from `start` over weighted samples: repeatedly replace the
    /// estimate by the kernel-weighted mean until it moves < 0.1 mm and < 0.1°
    /// or `iters` is reached. Returns the mode and its kernel density
    /// `Σ w_k K(mode, p_k)`.
    pub fn mean_shift(
        &self,
        samples: &[Isometry3<f64>],
        weights: &[f64],
        start: Isometry3<f64>,
        iters: usize,
    ) -> (Isometry3<f64>, f64) {
        let mut x = start;
        for _ in 0..iters {
            let k = samples
                .iter()
                .zip(weights)
                .map(|(p, &w)| (*p, w * self.eval(&x, p)));
            let Some(next) = weighted_mean(k, &x.rotation) else {
                break;
            };
            let moved = (next.translation.vector - x.translation.vector).norm();
            let turned = rot_angle_dot(&next.rotation, &x.rotation);
            x = next;
            if moved < 1e-4 && turned < 0.1f64.to_radians() {
                break;
            }
        }
        let density = samples
            .iter()
            .zip(weights)
            .map(|(p, &w)| w * self.eval(&x, p))
            .sum();
        (x, density)
    }
}
