//! Where object poses may lie (thesis §5.4.1: "the object is never pushed out
//! of the effective reach of the arm"): the region RANDOM_STATE samples
//! `x_rand` from, goals must lie in, and RRT nodes must stay in. Its diameter
//! is `L` of eq. (5.4).
//!
//! Positions are those of the object frame (the polyflap's fold line centre,
//! on the table when a flange lies flat), in the world frame, metres.

use nalgebra::{Vector2, Vector3};

use crate::geometry::PoseMetric;

/// An axis-aligned box in the world frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl Aabb {
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min[i] && p[i] <= self.max[i])
    }

    /// Length of the diagonal: the maximum pairwise distance of points inside (m).
    pub fn diameter(&self) -> f64 {
        (self.max - self.min).norm()
    }
}

/// A horizontal annular sector around a vertical axis: points whose
/// horizontal distance `r` from `centre` is in `[r_min, r_max]` (m) and whose
/// azimuth, measured from +x about +z, is within `±half_angle` (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sector {
    /// x–y of the axis (m), world frame.
    pub centre: Vector2<f64>,
    pub r_min: f64,
    pub r_max: f64,
    /// Half opening angle (rad), at most π.
    pub half_angle: f64,
}

impl Sector {
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        let d = p.xy() - self.centre;
        let r = d.norm();
        (self.r_min..=self.r_max).contains(&r) && d.y.atan2(d.x).abs() <= self.half_angle
    }

    /// A point at distance `r` (m) and azimuth `az` (rad) from the axis, at height `z`.
    pub fn at(&self, r: f64, az: f64, z: f64) -> Vector3<f64> {
        Vector3::new(
            self.centre.x + r * az.cos(),
            self.centre.y + r * az.sin(),
            z,
        )
    }

    /// Bounding box in x–y (m), exact: the arc end points, the axis-crossing
    /// points of the outer arc that lie in the sector, and the inner corners.
    pub fn bounds(&self) -> (Vector2<f64>, Vector2<f64>) {
        let mut pts = self.boundary(8);
        for k in -4..=4 {
            let az = k as f64 * std::f64::consts::FRAC_PI_2;
            if az.abs() <= self.half_angle {
                pts.push(self.at(self.r_max, az, 0.0).xy());
            }
        }
        let mut lo = Vector2::repeat(f64::INFINITY);
        let mut hi = Vector2::repeat(f64::NEG_INFINITY);
        for p in pts {
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
        (lo, hi)
    }

    /// Maximum pairwise horizontal distance of points in the sector (m).
    /// The sector is not convex, but the farthest pair lies on its boundary
    /// (the arcs and the two radial edges), which is sampled at 1 mrad and
    /// the result rounded up by the sampling error.
    pub fn diameter(&self) -> f64 {
        let n = ((2.0 * self.half_angle) / 1e-3).ceil().max(2.0) as usize;
        let pts = self.boundary(n);
        // Coarse pass over pairs of the 1/50-subsampled boundary, refined around the best.
        let step = (pts.len() / 400).max(1);
        let mut best = 0.0f64;
        for i in (0..pts.len()).step_by(step) {
            for j in (i..pts.len()).step_by(step) {
                best = best.max((pts[i] - pts[j]).norm());
            }
        }
        // Chord error of the sampled arc: r(1 − cos(δ/2)) per end, δ = 2α/n·step.
        let delta = 2.0 * self.half_angle / n as f64 * step as f64;
        best + 2.0 * self.r_max * (1.0 - (delta / 2.0).cos())
    }

    /// Points on the boundary: `n + 1` on each arc and 8 along each radial edge.
    fn boundary(&self, n: usize) -> Vec<Vector2<f64>> {
        let mut pts = Vec::with_capacity(2 * n + 20);
        for i in 0..=n {
            let az = -self.half_angle + 2.0 * self.half_angle * i as f64 / n as f64;
            pts.push(self.at(self.r_max, az, 0.0).xy());
            pts.push(self.at(self.r_min, az, 0.0).xy());
        }
        for k in 0..=8 {
            let r = self.r_min + (self.r_max - self.r_min) * k as f64 / 8.0;
            pts.push(self.at(r, self.half_angle, 0.0).xy());
            pts.push(self.at(r, -self.half_angle, 0.0).xy());
        }
        pts
    }
}

/// Where object poses may lie: the object frame must be inside `region` and,
/// if set, inside `sector` (the arm's reach). `L` of eq. (5.4) is the maximum
/// pairwise distance of that set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Allowed positions of the object frame; with a sector, its bounding box
    /// (x–y) times the allowed heights (z).
    pub region: Aabb,
    /// An optional horizontal reach constraint (the Katana's annular sector).
    pub sector: Option<Sector>,
}

impl Workspace {
    /// A box workspace (the slide finger's).
    pub fn boxed(region: Aabb) -> Workspace {
        Workspace {
            region,
            sector: None,
        }
    }

    /// The sector × [z_min, z_max] (m); `region` becomes its bounding box.
    pub fn sector(sector: Sector, z_min: f64, z_max: f64) -> Workspace {
        let (lo, hi) = sector.bounds();
        Workspace {
            region: Aabb {
                min: Vector3::new(lo.x, lo.y, z_min),
                max: Vector3::new(hi.x, hi.y, z_max),
            },
            sector: Some(sector),
        }
    }

    /// Whether the object frame at `p` is inside the workspace.
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        self.region.contains(p) && self.sector.map_or(true, |s| s.contains(p))
    }

    /// How `p` lies outside the workspace, bound by bound ("" inside), e.g.
    /// "4.2 cm beyond the outer radius 0.450 m; 1.3 cm below z = 0.000 m".
    pub fn outside(&self, p: &Vector3<f64>) -> String {
        let mut out = Vec::new();
        if let Some(s) = self.sector {
            let d = p.xy() - s.centre;
            let r = d.norm();
            if r > s.r_max {
                out.push(format!(
                    "{:.1} cm beyond the outer radius {:.3} m",
                    (r - s.r_max) * 100.0,
                    s.r_max
                ));
            }
            if r < s.r_min {
                out.push(format!(
                    "{:.1} cm inside the inner radius {:.3} m",
                    (s.r_min - r) * 100.0,
                    s.r_min
                ));
            }
            let az = d.y.atan2(d.x).abs();
            if az > s.half_angle {
                out.push(format!(
                    "{:.1}° past the sector's edge at ±{:.1}°",
                    (az - s.half_angle).to_degrees(),
                    s.half_angle.to_degrees()
                ));
            }
        }
        let (lo, hi) = (self.region.min, self.region.max);
        for (i, axis) in ["x", "y", "z"].iter().enumerate() {
            if p[i] < lo[i] {
                out.push(format!(
                    "{:.1} cm below {axis} = {:.3} m",
                    (lo[i] - p[i]) * 100.0,
                    lo[i]
                ));
            }
            if p[i] > hi[i] {
                out.push(format!(
                    "{:.1} cm above {axis} = {:.3} m",
                    (p[i] - hi[i]) * 100.0,
                    hi[i]
                ));
            }
        }
        out.join("; ")
    }

    /// `L` (m): maximum pairwise translational distance of the workspace.
    pub fn l(&self) -> f64 {
        match self.sector {
            None => self.region.diameter(),
            Some(s) => {
                let dz = self.region.max.z - self.region.min.z;
                s.diameter().hypot(dz)
            }
        }
    }

    pub fn metric(&self) -> PoseMetric {
        PoseMetric::new(self.l())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sector() -> Sector {
        Sector {
            centre: Vector2::new(-0.32, 0.0),
            r_min: 0.2,
            r_max: 0.45,
            half_angle: 0.8,
        }
    }

    #[test]
    fn sector_diameter_is_the_outer_chord_when_narrow() {
        let s = sector();
        let chord = 2.0 * s.r_max * s.half_angle.sin();
        assert!((s.diameter() - chord).abs() < 1e-5, "{}", s.diameter());
        assert!(s.diameter() >= chord);
    }

    #[test]
    fn sector_workspace_contains_and_bounds() {
        let s = sector();
        let w = Workspace::sector(s, -0.01, 0.15);
        assert!(w.contains(&s.at(0.3, 0.0, 0.0)));
        assert!(w.contains(&s.at(0.45, 0.79, 0.1)));
        assert!(!w.contains(&s.at(0.3, 0.85, 0.0)));
        assert!(!w.contains(&s.at(0.19, 0.0, 0.0)));
        assert!(!w.contains(&s.at(0.3, 0.0, 0.2)));
        // The box bounds every point of the sector.
        for i in 0..=20 {
            for j in 0..=20 {
                let p = s.at(
                    0.2 + 0.25 * i as f64 / 20.0,
                    -0.8 + 1.6 * j as f64 / 20.0,
                    0.0,
                );
                assert!(w.region.contains(&p), "{p}");
            }
        }
        assert!((w.l() - s.diameter().hypot(0.16)).abs() < 1e-12);
    }
}
