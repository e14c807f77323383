//! Per-ray model of a Kinect v1-class structured-light depth sensor (Kinect v1,
//! Asus Xtion, PrimeSense), applied to the exact hit of a simulated ray.
//!
//! The caller ([`crate::perception::camera`]) casts a ray, takes the hit's true
//! depth `z` (its z coordinate in the optical camera frame, what a Kinect
//! reports, not the distance along the ray) and the incidence angle θ between
//! the ray and the surface normal, draws the pixel's [`PixelNoise`] and calls
//! [`SensorModel::measure`]. The return goes at `origin + dir · (depth /
//! dir.z)` plus the lateral offset along the camera's x and y axes. Terms:
//!
//! - **Working range** 0.8–3.5 m (Kinect v1 / Xtion default mode; the Kinect's
//!   near mode starts at 0.4 m), checked on the true depth.
//! - **Axial noise** (Nguyen, Izadi & Lovell 2012, 3DIMPVT):
//!   `σ_z(z, θ) = a + b (z − z0)² + (c / √z) · θ² / (π/2 − θ)²`, a = 0.0012 m,
//!   b = 0.0019 m⁻¹, z0 = 0.4 m, c = 0.0001 (z, σ in metres). The paper fits
//!   the first two terms for 10° ≤ θ ≤ 60° and adds the angle term for
//!   θ > 60°; here it applies at every θ, so σ_z is continuous and rises
//!   smoothly towards grazing (below 60° it adds at most 0.4 mm/√z; 0.025 mm at
//!   1 m and 30°). Below 10° the fit is extrapolated.
//! - **Lateral noise** (same paper): `σ_L = 0.8 px + 0.035 px · θ / (π/2 − θ)`,
//!   `σ_L · z / f_px` in metres, independent along x and y. The pixels are the
//!   native 640×480 IR camera's (f ≈ 585 px in the paper; [`SensorModel::focal_px`]
//!   580 px), not the simulated image's, which is coarser.
//! - **Disparity quantisation** (Khoshelham & Elberink 2012, Sensors 12):
//!   `z = f b / d` with the disparity `d` in steps of 1/8 px, so the depth
//!   levels are `f b / (k · step)`, k integer, spaced `Δz = z² · step / (f b)`:
//!   2.9 mm at 1 m, 2.6 cm at 3 m, 7.2 cm at 5 m (f = 580 px, b = 0.075 m; the
//!   paper reports ~7 cm at 5 m). The noisy depth is rounded to the nearest level.
//! - **Noise and quantisation together**: Nguyen's σ_z was measured on real,
//!   already quantised output, so the Gaussian drawn before rounding has
//!   `σ_g² = max(σ_z² − Δz²/12, 0)` (Sheppard's correction) and the output's
//!   spread is σ_z, not `√(σ_z² + Δz²/12)` (14 % more at 2 m). That holds over
//!   a surface; at one fixed true depth the spread depends on where it falls
//!   between levels (±4 % at 2 m, where σ_z ≈ 0.53 Δz), as on a real sensor.
//! - **Grazing cut-off**: no return for θ > θ_max = 80°, a choice: Nguyen et
//!   al. report returns dropping out as θ → 90° but give no threshold; at 80°
//!   σ_z is 4.4× its head-on value at 1 m and it grows without bound beyond.
//! - **Flying pixels** ([`SensorModel::flying_pixel`], off by default): at a
//!   depth edge a pixel may return a depth between the two surfaces; its
//!   probability and edge threshold are choices, not literature values.
//!
//! **Determinism.** [`PixelNoise::draw`] draws three standard normals (axial,
//! lateral x, lateral y), then, when flying pixels are on, two uniforms in
//! [0, 1) (selection, position). The camera draws it for every pixel, hit or
//! not, so the stream does not depend on which rays return.
//!
//! **Invalid input.** A NaN or infinite depth or angle, or a depth ≤ 0, gives
//! `None`, never a panic. θ is folded into [0°, 90°]: θ and 180° − θ are the
//! same geometry with the normal flipped.

use nalgebra::Vector2;
use rand::Rng;
use rand_distr::{Standard, StandardNormal};
use std::f64::consts::{FRAC_PI_2, PI};

/// The random draws of one pixel (module doc, "Determinism").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelNoise {
    /// Standard normals: axial, lateral x, lateral y.
    pub normal: [f64; 3],
    /// Uniforms in [0, 1): flying-pixel selection and position (0 when off).
    pub uniform: [f64; 2],
}

impl PixelNoise {
    /// One pixel's draws under `model`: three normals, then two uniforms if
    /// flying pixels are on.
    pub fn draw(model: &SensorModel, rng: &mut impl Rng) -> PixelNoise {
        let normal = [
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        ];
        let uniform = if model.flying_pixels {
            [rng.sample(Standard), rng.sample(Standard)]
        } else {
            [0.0; 2]
        };
        PixelNoise { normal, uniform }
    }
}

/// One return of the sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Measured depth (m): z coordinate in the camera's optical frame.
    pub depth: f64,
    /// Lateral offset of the return (m) along the camera's x and y axes.
    pub lateral: Vector2<f64>,
}

/// Kinect v1-class sensor parameters. `Default` is the literature model.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorModel {
    /// Nearest depth with a return (m). Default 0.8 m (Kinect v1 default mode).
    pub min_range: f64,
    /// Farthest depth with a return (m). Default 3.5 m (Kinect v1 default mode).
    pub max_range: f64,
    /// Axial noise constant `a` (m). Default 0.0012 m (Nguyen et al. 2012).
    pub axial_a: f64,
    /// Axial noise coefficient `b` (m⁻¹). Default 0.0019 m⁻¹ (Nguyen et al. 2012).
    pub axial_b: f64,
    /// Depth of least axial noise `z0` (m). Default 0.4 m (Nguyen et al. 2012).
    pub axial_z0: f64,
    /// Axial angle coefficient `c` (m^1.5, times 1/√z). Default 0.0001 (Nguyen et al. 2012).
    pub axial_c: f64,
    /// Lateral σ at normal incidence (native px). Default 0.8 px (Nguyen et al. 2012).
    pub lateral_px: f64,
    /// Lateral angle coefficient (px, × θ/(π/2 − θ)). Default 0.035 px (Nguyen et al.).
    pub lateral_px_angle: f64,
    /// Projector–IR camera baseline (m). Default 0.075 m (Khoshelham & Elberink 2012).
    pub baseline: f64,
    /// IR camera focal length (native px). Default 580 px (Khoshelham &
    /// Elberink 2012). Disparity and lateral noise are both in its pixels.
    pub focal_px: f64,
    /// Disparity quantisation step (px). Default 1/8 px (the Kinect's subpixel
    /// disparity); 0 disables quantisation.
    pub disparity_step_px: f64,
    /// Largest incidence angle with a return (degrees). Default 80° (a choice;
    /// Nguyen et al. report dropouts as θ → 90°).
    pub max_incidence_deg: f64,
    /// Whether [`SensorModel::flying_pixel`] produces flying pixels. Default off.
    pub flying_pixels: bool,
    /// Probability that an edge pixel flies. Default 0.5 (a choice).
    pub flying_probability: f64,
    /// Depth jump to a neighbour that makes an edge (m). Default 0.05 m (a choice).
    pub flying_edge: f64,
}

impl Default for SensorModel {
    fn default() -> Self {
        SensorModel {
            min_range: 0.8,
            max_range: 3.5,
            axial_a: 0.0012,
            axial_b: 0.0019,
            axial_z0: 0.4,
            axial_c: 0.0001,
            lateral_px: 0.8,
            lateral_px_angle: 0.035,
            baseline: 0.075,
            focal_px: 580.0,
            disparity_step_px: 0.125,
            max_incidence_deg: 80.0,
            flying_pixels: false,
            flying_probability: 0.5,
            flying_edge: 0.05,
        }
    }
}

/// Incidence folded into [0, π/2]; None if not finite.
fn fold_incidence(theta: f64) -> Option<f64> {
    if !theta.is_finite() {
        return None;
    }
    let t = theta.abs().rem_euclid(PI);
    Some(if t > FRAC_PI_2 { PI - t } else { t })
}

/// θ/(π/2 − θ): Nguyen et al.'s grazing factor (∞ at 90°).
fn grazing(theta: f64) -> f64 {
    theta / (FRAC_PI_2 - theta)
}

impl SensorModel {
    /// No noise, no quantisation, no cut-offs: every ray at depth > 0 returns
    /// its true depth exactly, with zero lateral offset.
    pub fn ideal() -> SensorModel {
        SensorModel {
            min_range: 0.0,
            max_range: f64::INFINITY,
            axial_a: 0.0,
            axial_b: 0.0,
            axial_c: 0.0,
            lateral_px: 0.0,
            lateral_px_angle: 0.0,
            disparity_step_px: 0.0,
            max_incidence_deg: 90.0,
            flying_pixels: false,
            ..SensorModel::default()
        }
    }

    /// Axial standard deviation σ_z (m) of the measured depth at depth `z` (m)
    /// and incidence `incidence` (rad), angle term included (module doc).
    /// NaN for NaN input; meaningless (NaN or ∞) for z ≤ 0 with the angle term
    /// on; ∞ at 90°.
    pub fn sigma_z(&self, z: f64, incidence: f64) -> f64 {
        let Some(theta) = fold_incidence(incidence) else {
            return f64::NAN;
        };
        let dz = z - self.axial_z0;
        let angle = if self.axial_c == 0.0 {
            0.0
        } else {
            self.axial_c / z.sqrt() * grazing(theta).powi(2)
        };
        self.axial_a + self.axial_b * dz * dz + angle
    }

    /// Spacing of the representable depths near `z` (m):
    /// `z² · step / (f b)`, 0 when quantisation is off.
    pub fn depth_step(&self, z: f64) -> f64 {
        if self.disparity_step_px <= 0.0 {
            return 0.0;
        }
        z * z * self.disparity_step_px / (self.focal_px * self.baseline)
    }

    /// σ of the Gaussian drawn before rounding: σ_z with the rounding variance
    /// Δz²/12 taken out, so the rounded output has σ_z (module doc).
    fn sigma_gauss(&self, z: f64, theta: f64) -> f64 {
        let s = self.sigma_z(z, theta);
        let q = self.depth_step(z);
        (s * s - q * q / 12.0).max(0.0).sqrt()
    }

    /// `z` rounded to the nearest disparity level; None if z ≤ 0 or beyond
    /// the farthest level (disparity below half a step).
    fn quantise(&self, z: f64) -> Option<f64> {
        if !(z > 0.0 && z.is_finite()) {
            return None;
        }
        if self.disparity_step_px <= 0.0 {
            return Some(z);
        }
        let fb = self.focal_px * self.baseline;
        let k = (fb / z / self.disparity_step_px).round();
        (k >= 1.0).then(|| fb / (k * self.disparity_step_px))
    }

    /// Lateral σ (native sensor px) at incidence θ (rad).
    fn sigma_lateral_px(&self, theta: f64) -> f64 {
        if self.lateral_px_angle == 0.0 {
            return self.lateral_px;
        }
        self.lateral_px + self.lateral_px_angle * grazing(theta)
    }

    /// One return for a ray whose hit is at depth `true_depth` (m, optical z)
    /// with incidence `incidence` (rad, between ray and surface normal), or
    /// None when out of range, beyond θ_max, or for invalid input. The noise
    /// is the pixel's own draw `noise` (module doc).
    pub fn measure(&self, true_depth: f64, incidence: f64, noise: &PixelNoise) -> Option<Measured> {
        let [n_axial, n_x, n_y] = noise.normal;
        let theta = fold_incidence(incidence)?;
        let z = true_depth;
        let seen = z > 0.0 && z.is_finite() && z >= self.min_range && z <= self.max_range;
        if !seen || theta > self.max_incidence_deg.to_radians() {
            return None;
        }
        let depth = self.quantise(z + self.sigma_gauss(z, theta) * n_axial)?;
        let sl = self.sigma_lateral_px(theta) * z / self.focal_px;
        let lateral = Vector2::new(sl * n_x, sl * n_y);
        (lateral.x.is_finite() && lateral.y.is_finite()).then_some(Measured { depth, lateral })
    }

    /// Flying pixel at a depth edge: if enabled, and `depth` and
    /// `neighbour_depth` (m) differ by more than `flying_edge`, then with
    /// probability `flying_probability` (the pixel's first uniform) returns a
    /// depth between the two (at its second uniform; a true-depth-like value,
    /// pass it through [`SensorModel::measure`] for noise). None means "keep
    /// the pixel's own depth", also for NaN input.
    pub fn flying_pixel(
        &self,
        depth: f64,
        neighbour_depth: f64,
        noise: &PixelNoise,
    ) -> Option<f64> {
        if !self.flying_pixels {
            return None;
        }
        let [u_select, u_mix] = noise.uniform;
        let edge = depth.is_finite()
            && neighbour_depth.is_finite()
            && (depth - neighbour_depth).abs() > self.flying_edge;
        (edge && u_select < self.flying_probability)
            .then_some(depth + u_mix * (neighbour_depth - depth))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, RngCore, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const F: f64 = 580.0;

    fn rng(seed: u64) -> ChaCha8Rng {
        ChaCha8Rng::seed_from_u64(seed)
    }

    /// `m.measure` with a fresh draw from `r`.
    fn measure(m: &SensorModel, z: f64, theta: f64, r: &mut ChaCha8Rng) -> Option<Measured> {
        m.measure(z, theta, &PixelNoise::draw(m, r))
    }

    /// The default model with `edit` applied.
    fn with(edit: impl FnOnce(&mut SensorModel)) -> SensorModel {
        let mut m = SensorModel::default();
        edit(&mut m);
        m
    }

    fn rad(deg: f64) -> f64 {
        deg.to_radians()
    }

    #[test]
    fn sigma_z_matches_hand_computed_values() {
        let m = SensorModel::default();
        // 0.0012 + 0.0019·0.6² = 0.001884; 0.0012 + 0.0019·2.6² = 0.014044.
        assert!((m.sigma_z(1.0, 0.0) - 0.001884).abs() < 1e-12);
        assert!((m.sigma_z(3.0, 0.0) - 0.014044).abs() < 1e-12);
        // At 60°, θ²/(π/2 − θ)² = 4: + 0.0004/√z.
        assert!((m.sigma_z(1.0, rad(60.0)) - 0.002284).abs() < 1e-12);
        let s3 = 0.014044 + 0.0004 / 3f64.sqrt();
        assert!((m.sigma_z(3.0, rad(60.0)) - s3).abs() < 1e-12);
        // Folding: the normal's sign does not matter.
        assert!((m.sigma_z(2.0, rad(150.0)) - m.sigma_z(2.0, rad(30.0))).abs() < 1e-15);
    }

    #[test]
    fn sigma_grows_with_range_and_towards_grazing() {
        let m = SensorModel::default();
        for i in 0..27 {
            let z = 0.8 + 0.1 * i as f64;
            assert!(m.sigma_z(z + 0.1, rad(30.0)) > m.sigma_z(z, rad(30.0)));
        }
        for d in 0..80 {
            let (a, b) = (rad(d as f64), rad(d as f64 + 1.0));
            assert!(m.sigma_z(1.5, b) > m.sigma_z(1.5, a));
            assert!(m.sigma_lateral_px(b) > m.sigma_lateral_px(a));
        }
    }

    #[test]
    fn no_return_out_of_range_beyond_grazing_or_invalid() {
        let (m, mut r) = (SensorModel::default(), rng(1));
        let (nan, inf) = (f64::NAN, f64::INFINITY);
        for z in [0.79, 3.51, nan, inf, -1.0] {
            assert!(measure(&m, z, 0.5, &mut r).is_none(), "depth {z}");
        }
        for t in [rad(80.5), nan, inf] {
            assert!(measure(&m, 2.0, t, &mut r).is_none(), "angle {t}");
        }
        assert!(measure(&m, 2.0, rad(79.5), &mut r).is_some());
        let ideal = SensorModel::ideal();
        assert!(measure(&ideal, -1.0, 0.0, &mut r).is_none());
        assert!(measure(&ideal, 0.0, 0.0, &mut r).is_none());
        assert!(m.sigma_z(nan, 0.0).is_nan() && m.sigma_z(1.0, nan).is_nan());
    }

    #[test]
    fn quantised_depths_sit_on_disparity_levels() {
        let (m, mut r) = (SensorModel::default(), rng(2));
        let fb = m.focal_px * m.baseline;
        for i in 0..2000 {
            let z = 0.8 + 2.7 * i as f64 / 2000.0;
            let d = measure(&m, z, 0.5, &mut r).unwrap().depth;
            let k = fb / d / m.disparity_step_px;
            assert!((k - k.round()).abs() < 1e-9, "z {z}: {k} steps");
        }
        // Level spacing: ~7 cm at 5 m, as Khoshelham & Elberink report.
        let step5 = m.depth_step(5.0);
        assert!((step5 - 25.0 * 0.125 / 43.5).abs() < 1e-12 && (0.06..0.08).contains(&step5));
        // 2 m is a level (disparity 21.75 px = 174 steps) and stays put.
        assert!((m.quantise(2.0).unwrap() - 2.0).abs() < 1e-12);
    }

    /// (std, mean) of measured − true depth and lateral σ per axis over
    /// 20,000 returns at true depths `z(i)` and 30°.
    fn spread(m: &SensorModel, z: impl Fn(usize) -> f64) -> (f64, f64, f64) {
        let (n, mut r) = (20_000, rng(3));
        let s: Vec<(f64, Measured)> = (0..n)
            .map(|i| (z(i), measure(m, z(i), rad(30.0), &mut r).unwrap()))
            .collect();
        let e: Vec<f64> = s.iter().map(|(z, x)| x.depth - z).collect();
        let mean = e.iter().sum::<f64>() / n as f64;
        let var = e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let lat = s.iter().map(|(_, x)| x.lateral.norm_squared()).sum::<f64>();
        (var.sqrt(), mean, (lat / (2 * n) as f64).sqrt())
    }

    #[test]
    fn empirical_std_matches_sigma_z() {
        // Gaussian part alone (quantisation off), fixed true depth 2 m.
        let m = with(|m| m.disparity_step_px = 0.0);
        let (sd, bias, lat) = spread(&m, |_| 2.0);
        let sz = m.sigma_z(2.0, rad(30.0));
        let sl = m.sigma_lateral_px(rad(30.0)) * 2.0 / F;
        assert!((sd / sz - 1.0).abs() < 0.05, "std {sd} vs σ_z {sz}");
        assert!(bias.abs() < 0.05 * sz, "bias {bias}");
        assert!((lat / sl - 1.0).abs() < 0.05, "lateral {lat} vs {sl}");
        // Full model on a patch spanning one disparity level around 2 m (as
        // Nguyen et al. measured on planes): the rounded output has σ_z.
        let m = SensorModel::default();
        let step = m.depth_step(2.0);
        let (sd, bias, _) = spread(&m, |i| 2.0 + step * (i as f64 / 20_000.0 - 0.5));
        assert!((sd / sz - 1.0).abs() < 0.05, "std {sd} vs σ_z {sz}");
        assert!(bias.abs() < 0.05 * sz, "bias {bias}");
    }

    #[test]
    fn same_seed_same_output() {
        let m = with(|m| m.flying_pixels = true);
        let run = |seed| {
            let mut r = rng(seed);
            let mut out = Vec::new();
            for i in 0..500 {
                let z = 0.5 + 0.007 * i as f64;
                let noise = PixelNoise::draw(&m, &mut r);
                out.push((
                    m.measure(z, 0.3, &noise),
                    m.flying_pixel(z, z + 0.2, &noise),
                ));
            }
            out
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
        // Flying pixels on: the same normals, then two uniforms; off: none.
        let (mut a, mut b) = (rng(9), rng(9));
        let on = PixelNoise::draw(&m, &mut a);
        let off = PixelNoise::draw(&SensorModel::default(), &mut b);
        assert_eq!((on.normal, off.uniform), (off.normal, [0.0; 2]));
        let u: [f64; 2] = [b.sample(Standard), b.sample(Standard)];
        assert_eq!((on.uniform, a.next_u64()), (u, b.next_u64()));
    }

    #[test]
    fn ideal_returns_true_depth_exactly() {
        let (m, mut r) = (SensorModel::ideal(), rng(4));
        for (z, deg) in [(0.05, 0.0), (0.6, 45.0), (2.345678, 89.0), (50.0, 90.0)] {
            let x = measure(&m, z, rad(deg), &mut r).unwrap();
            assert_eq!((x.depth, x.lateral), (z, Vector2::zeros()));
        }
    }

    #[test]
    fn flying_pixels_only_at_edges_and_between_surfaces() {
        let mut r = rng(5);
        let off = SensorModel::default();
        assert!(off
            .flying_pixel(1.0, 2.0, &PixelNoise::draw(&off, &mut r))
            .is_none());
        let on = with(|m| (m.flying_pixels, m.flying_probability) = (true, 1.0));
        for _ in 0..100 {
            let n = PixelNoise::draw(&on, &mut r);
            assert!((1.0..=1.5).contains(&on.flying_pixel(1.0, 1.5, &n).unwrap()));
            assert!(on.flying_pixel(1.0, 1.04, &n).is_none());
            assert!(on.flying_pixel(f64::NAN, 1.5, &n).is_none());
        }
    }
}
