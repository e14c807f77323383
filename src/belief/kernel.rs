//! The regularised particle filter's resampling (the belief update's last
//! step, [`crate::belief::update`]): systematic resampling and the kernel
//! that moves each copy, with its bandwidth.
//!
//! **Resampling.** Systematic resampling (one uniform offset, N evenly spaced
//! pointers) after every update, then the regularised filter's kernel
//! ([`regularised_kernel`]: Liu–West shrinkage towards the mean, then a
//! Gaussian of covariance h²· the weighted posterior's, at least σ_p = 2 mm
//! and σ_r = 0.01 rad ≈ 0.6° per axis) so the copies of one particle stay
//! distinct and keep the posterior's shape and spread.
//! [`crate::belief::update::UpdateParams::kernel_mode_deg`] builds each copy's kernel from its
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
//! 41 % against 17 % (jug) and 64 % against 29 % (stapler). On success
//! (`examples/sensor_ablation.rs`, study `bandwidth`, 80 paired scenarios,
//! `results/bandwidth_ablation.md`) there is no detectable difference:
//! MYCROFT 38/80 against 40/80 (McNemar p = 0.80), IR3ne 34/80 against
//! 36/80 (p = 0.80). The stapler gains (1 → 7, 1 → 6 of 20); the spray
//! bottle loses (14 → 9, 12 → 9), and so, a little, do the coke bottle and
//! the jug; on the stapler's unseen trials 20–39
//! (`results/bandwidth_ablation_stapler_20_39.md`) its gain is 5 → 6 and
//! 5 → 7 of 20 (p = 1.0, 0.69). With the discount on the rotation block only
//! ([`KernelParams::bandwidth_rot`], study `rot-bandwidth`,
//! `results/rot_bandwidth_ablation.md`) the spray bottle keeps its
//! successes (14 → 14, 12 → 11), the stapler still gains (1 → 5, 1 → 3)
//! and the coke bottle loses (20 → 18, 20 → 16): MYCROFT 40/80 against
//! 40/80 (p = 1.0), IR3ne 32/80 against 36/80 (p = 0.34). No detectable
//! difference either way, so the default stays Silverman's rule on both
//! blocks.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

use crate::belief::{Belief, Particle};

/// The kernel's tunables (units in the field docs); the belief update's are
/// [`crate::belief::update::UpdateParams::kernel`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KernelParams {
    /// The kernel's floor σ on position (m, per axis).
    pub jitter_pos: f64,
    /// The kernel's floor σ on rotation (rad, per axis of the rotation vector).
    pub jitter_rot: f64,
    /// The bandwidth h on position.
    pub bandwidth: Bandwidth,
    /// The bandwidth h on rotation.
    pub bandwidth_rot: Bandwidth,
}

impl Default for KernelParams {
    /// σ_p = 2 mm, σ_r = 0.01 rad ≈ 0.6°, Silverman's h on both blocks.
    fn default() -> Self {
        KernelParams {
            jitter_pos: 0.002,
            jitter_rot: 0.01,
            bandwidth: Bandwidth::Silverman,
            bandwidth_rot: Bandwidth::Silverman,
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
    /// Liu & West's (2001) discount factor δ: a = (3δ − 1) / (2δ),
    /// h² = 1 − a². They advise δ between 0.95 and 0.99; [`LIU_WEST_DELTA`]
    /// gives h ≈ 0.14.
    Discount(f64),
}

/// The discount δ = 0.98 measured here, inside Liu & West's advised range.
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

/// The kernel of a regularised particle filter (Musso, Oudjane & Le Gland
/// 2001, the post-regularised filter) with Liu & West's (2001) shrinkage:
/// after resampling each copy is moved towards the belief's mean by
/// a = √(1 − h²) and then by a Gaussian of covariance h²·Σ, with Σ the
/// *weighted posterior's* covariance (position in the world frame, rotation
/// vectors about the heaviest particle in the object frame; the two blocks
/// separately) and h from [`KernelParams::bandwidth`] and [`KernelParams::bandwidth_rot`] (by default
/// Silverman's h = (4 / (N (d + 2)))^(1/(d+4)), d = 6), plus the fixed
/// floor [`KernelParams::jitter_pos`] / [`KernelParams::jitter_rot`] on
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
pub fn regularised_kernel(belief: &Belief, params: &KernelParams) -> Kernel {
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
pub fn mode_kernel(belief: &Belief, parent: usize, mode_deg: f64, params: &KernelParams) -> Kernel {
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
    params: &KernelParams,
) -> Kernel {
    let floor = Kernel::isotropic(params.jitter_pos, params.jitter_rot);
    let h = params.bandwidth.h(n);
    let h_rot = params.bandwidth_rot.h(n);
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
        let (b, params) = (two_headings(), KernelParams::default());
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
        let wide = regularised_kernel(&b, &KernelParams::default());
        let narrow = regularised_kernel(
            &b,
            &KernelParams {
                bandwidth_rot: Bandwidth::Discount(LIU_WEST_DELTA),
                ..KernelParams::default()
            },
        );
        // σ² = h² λ + floor² on the widest axis
        let floor = KernelParams::default().jitter_rot.to_degrees();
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
        let params = KernelParams::default();
        let best = b.best().unwrap().pose;
        let idx = b.particles.iter().position(|p| p.pose == best).unwrap();
        let all = mode_kernel(&b, idx, f64::INFINITY, &params);
        assert_eq!(all, regularised_kernel(&b, &params));
    }
}
