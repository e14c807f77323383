//! The pose metric ρ of thesis §5.3.1, eqs. (5.2)–(5.4), on `Isometry3<f64>`.
//!
//! # Normalisation (used everywhere in the crate)
//!
//! Eq. (5.2) is `‖q−q'‖_rot = (2/π)·min(acos(q·q'), acos(−q·q'))`. For unit
//! quaternions `acos(|q·q'|) = θ/2`, where `θ ∈ [0, π]` is the angle of the
//! relative rotation `R⁻¹R'` (the geodesic distance on SO(3)). Hence
//!
//! `‖q−q'‖_rot = θ/π ∈ [0, 1]`:  0 ≙ same orientation, 1 ≙ 180°, **9° ≙ 0.05**.
//!
//! (The thesis's footnote to §5.4.3 says "9° ≙ 0.01", which matches no
//! reading of its own eq. 5.2; we keep the equation and report degrees next
//! to every normalised value, see [`PoseError`].)
//!
//! The translational term is the Euclidean distance (5.3) in metres, and
//! `ρ = ½·rot + (1/(2L))·trans` (5.4), with `L` (m) the maximum pairwise
//! translational distance of the workspace, so both terms lie in [0, 1] for
//! poses inside the workspace. `ρ` is clamped to [0, 1].

use std::f64::consts::PI;

use nalgebra::{Isometry3, UnitQuaternion};

/// Rotation angle θ ∈ [0, π] (rad) between two orientations: the angle of
/// `a⁻¹·b`. Computed as `2·atan2(‖v‖, |w|)` of the relative quaternion, which
/// equals `2·acos(|a·b|)` but stays accurate near 0 (acos loses half the digits there).
pub fn rot_angle(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let r = a.inverse() * b;
    let half = r.imag().norm().atan2(r.w.abs());
    (2.0 * half).clamp(0.0, PI)
}

/// The angle of [`rot_angle`] from the quaternions' dot product,
/// `2·acos(min(|a·b|, 1))`: one dot product instead of a quaternion product,
/// at the price of precision below ~1e-4 rad (acos is flat near 1). The
/// belief's statistics and the estimator's kernels use it; their particles,
/// and so every grasp trial of a seed, depend on it bit for bit.
pub fn rot_angle_dot(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    2.0 * a.coords.dot(&b.coords).abs().min(1.0).acos()
}

/// The thesis's quaternion distance (Fig. 7.8 caption): `1 − |⟨q, q'⟩|`, 0 for
/// equal rotations and 1 for rotations 180° apart (sign-invariant, q ≡ −q).
pub fn quaternion_distance(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    1.0 - a.coords.dot(&b.coords).abs().min(1.0)
}

/// Eq. (5.2): `(2/π)·min(acos(q·q'), acos(−q·q'))` = θ/π ∈ [0, 1].
pub fn rot_distance(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    (rot_angle(a, b) / PI).clamp(0.0, 1.0)
}

/// Eq. (5.3): Euclidean distance of the translations (m).
pub fn trans_distance(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    (a.translation.vector - b.translation.vector).norm()
}

/// The combined metric ρ of eq. (5.4) for one workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseMetric {
    /// `L` (m): maximum pairwise translational distance of the workspace, > 0.
    pub l: f64,
}

impl PoseMetric {
    /// A metric for a workspace whose diameter is `l` metres.
    pub fn new(l: f64) -> PoseMetric {
        assert!(
            l.is_finite() && l > 0.0,
            "workspace diameter L must be > 0, got {l}"
        );
        PoseMetric { l }
    }

    /// ρ(a, b) = ½‖Q(a)−Q(b)‖_rot + (1/2L)‖p−p'‖₂ ∈ [0, 1] (eq. 5.4).
    pub fn rho(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        let rot = rot_distance(&a.rotation, &b.rotation);
        let trans = trans_distance(a, b) / self.l;
        (0.5 * rot + 0.5 * trans).clamp(0.0, 1.0)
    }

    /// The pose error between `a` and `b` together with ρ(a, b).
    pub fn error(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> GoalError {
        GoalError {
            pose: PoseError::between(a, b),
            rho: self.rho(a, b),
        }
    }
}

/// How far a pose is from a reference: the errors the thesis reports for pose
/// estimates (Table 6.1, Fig. 7.8) and at every new RRT node (§5.4.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseError {
    /// Translational error (m), eq. (5.3).
    pub trans: f64,
    /// Angle of the relative rotation, θ ∈ [0°, 180°] ([`rot_angle`]).
    pub rot_deg: f64,
    /// The thesis's quaternion distance `1 − |⟨q, q'⟩|` ∈ [0, 1] (Fig. 7.8 caption).
    pub quaternion: f64,
}

impl PoseError {
    /// The error of `a` with respect to `b`.
    pub fn between(a: &Isometry3<f64>, b: &Isometry3<f64>) -> PoseError {
        let theta = rot_angle(&a.rotation, &b.rotation);
        PoseError {
            trans: trans_distance(a, b),
            rot_deg: theta.to_degrees(),
            quaternion: quaternion_distance(&a.rotation, &b.rotation),
        }
    }

    /// The rotational error normalised as eq. (5.2): θ/π ∈ [0, 1].
    pub fn rot(&self) -> f64 {
        (self.rot_deg / 180.0).clamp(0.0, 1.0)
    }
}

/// A pose error and the combined cost ρ of eq. (5.4) for one workspace: what
/// the push planner records for every node and for the final pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalError {
    pub pose: PoseError,
    /// Combined cost ρ, eq. (5.4).
    pub rho: f64,
}

/// SATISFIED(x, G) of Alg. 1: within `trans` metres and `rot_deg` degrees of the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Satisfied {
    /// Translational tolerance (m); thesis §5.4.3: 6 cm.
    pub trans: f64,
    /// Rotational tolerance (degrees of the relative rotation); thesis §5.4.3: 9°.
    pub rot_deg: f64,
}

impl Default for Satisfied {
    fn default() -> Self {
        Satisfied {
            trans: 0.06,
            rot_deg: 9.0,
        }
    }
}

impl Satisfied {
    /// Whether `x` lies within both tolerances of `goal`.
    pub fn test(&self, x: &Isometry3<f64>, goal: &Isometry3<f64>) -> bool {
        trans_distance(x, goal) <= self.trans
            && rot_angle(&x.rotation, &goal.rotation).to_degrees() <= self.rot_deg
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Quaternion, Translation3, Vector3};
    use proptest::prelude::*;

    fn pose(t: [f64; 3], q: [f64; 4]) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(t[0], t[1], t[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    }

    fn arb_pose() -> impl Strategy<Value = Isometry3<f64>> {
        (
            prop::array::uniform3(-0.5f64..0.5),
            prop::array::uniform4(-1.0f64..1.0),
        )
            .prop_filter("quaternion too short", |(_, q)| {
                q.iter().map(|v| v * v).sum::<f64>() > 1e-3
            })
            .prop_map(|(t, q)| pose(t, q))
    }

    const L: f64 = 0.8 * 1.7320508075688772; // diameter of a 0.8 m cube

    #[test]
    fn nine_degrees_is_one_twentieth() {
        let a = UnitQuaternion::identity();
        let b = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 9f64.to_radians());
        assert!((rot_distance(&a, &b) - 0.05).abs() < 1e-12);
        let c = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), PI);
        assert!((rot_distance(&a, &c) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn satisfied_matches_thesis_tolerances() {
        let s = Satisfied::default();
        let g = Isometry3::identity();
        let near = Isometry3::from_parts(
            Translation3::new(0.05, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 8f64.to_radians()),
        );
        let far_rot = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 10f64.to_radians()),
        );
        let far_trans = Isometry3::translation(0.0, 0.07, 0.0);
        assert!(s.test(&near, &g));
        assert!(!s.test(&far_rot, &g));
        assert!(!s.test(&far_trans, &g));
    }

    proptest! {
        #[test]
        fn rho_of_identical_poses_is_zero(a in arb_pose()) {
            let m = PoseMetric::new(L);
            prop_assert!(m.rho(&a, &a) < 1e-9, "ρ(a,a) = {}", m.rho(&a, &a));
        }

        #[test]
        fn rho_is_symmetric_and_bounded(a in arb_pose(), b in arb_pose()) {
            let m = PoseMetric::new(L);
            let (ab, ba) = (m.rho(&a, &b), m.rho(&b, &a));
            prop_assert!((ab - ba).abs() < 1e-12, "ρ(a,b) = {ab}, ρ(b,a) = {ba}");
            prop_assert!((0.0..=1.0).contains(&ab));
            let r = rot_distance(&a.rotation, &b.rotation);
            prop_assert!((0.0..=1.0).contains(&r));
        }

        #[test]
        fn q_and_minus_q_are_the_same_rotation(a in arb_pose(), b in arb_pose()) {
            let m = PoseMetric::new(L);
            let q = b.rotation.into_inner();
            let neg = Isometry3::from_parts(b.translation, UnitQuaternion::new_unchecked(-q));
            prop_assert!((m.rho(&a, &b) - m.rho(&a, &neg)).abs() < 1e-12);
            prop_assert!(rot_distance(&b.rotation, &neg.rotation) < 1e-9);
        }

        #[test]
        fn rot_distance_matches_eq_5_2(a in arb_pose(), b in arb_pose()) {
            // The literal formula, evaluated where acos is well conditioned.
            let d = a.rotation.coords.dot(&b.rotation.coords).clamp(-1.0, 1.0);
            prop_assume!(d.abs() < 0.999);
            let literal = 2.0 / PI * d.acos().min((-d).acos());
            prop_assert!((rot_distance(&a.rotation, &b.rotation) - literal).abs() < 1e-9);
        }

        #[test]
        fn triangle_inequality_holds(a in arb_pose(), b in arb_pose(), c in arb_pose()) {
            // Both terms are metrics (geodesic angle on SO(3), Euclidean norm), so ρ is one
            // wherever the clamp to 1 is inactive.
            let m = PoseMetric::new(L);
            let (ab, bc, ac) = (m.rho(&a, &b), m.rho(&b, &c), m.rho(&a, &c));
            prop_assert!(ac <= ab + bc + 1e-9, "ρ(a,c) = {ac} > ρ(a,b) + ρ(b,c) = {}", ab + bc);
        }

        #[test]
        fn rho_grows_with_pure_translation(a in arb_pose(), s in 0.0f64..0.4, t in 0.0f64..0.4) {
            let m = PoseMetric::new(L);
            let (lo, hi) = (s.min(t), s.max(t));
            let shift = |d: f64| Isometry3::from_parts(
                Translation3::from(a.translation.vector + Vector3::new(d, 0.0, 0.0)), a.rotation);
            prop_assert!(m.rho(&a, &shift(lo)) <= m.rho(&a, &shift(hi)) + 1e-12);
            prop_assert!((m.rho(&a, &shift(hi)) - hi / (2.0 * L)).abs() < 1e-9);
        }
    }
}
