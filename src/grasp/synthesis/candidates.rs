//! Candidate target grasps from the model cloud's surface (the first step of
//! [`super::synthesize`]): the hand comes down from above onto one of the
//! points it meets first ([`top_points`]), turned to one of several headings
//! about the vertical, and sinks the point to one of several depths into its
//! grasp centre.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::geometry::CloudTree;

/// How candidates are laid out (units in the field docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateParams {
    /// Surface points kept, spread over the top surface by farthest-point sampling.
    pub points: usize,
    /// Width (m) of the columns of [`top_points`].
    pub cell: f64,
    /// [`top_points`] keeps the upper this share of the object's height.
    pub upper: f64,
    /// Headings of the palm about the vertical, evenly spaced over a turn.
    pub headings: usize,
    /// Depths (m) of the hand's grasp centre below the surface point.
    pub depths: Vec<f64>,
}

impl Default for CandidateParams {
    fn default() -> Self {
        CandidateParams {
            points: 40,
            cell: 0.01,
            upper: 0.5,
            headings: 12,
            depths: vec![0.01, 0.025, 0.04],
        }
    }
}

/// One candidate: the wrist (hand_base) pose in the object frame and where it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub wrist: Isometry3<f64>,
    /// The surface point (object frame), the palm heading (rad) and the depth (m).
    pub point: Point3<f64>,
    pub heading: f64,
    pub depth: f64,
}

/// Up to `n` points of `points` (indices) spread by farthest-point sampling,
/// starting from the highest; deterministic.
pub fn spread(points: &[Point3<f64>], n: usize) -> Vec<usize> {
    let Some(first) = (0..points.len()).max_by(|&a, &b| points[a].z.total_cmp(&points[b].z)) else {
        return Vec::new();
    };
    let mut chosen = vec![first];
    let mut dist: Vec<f64> = points.iter().map(|p| (p - points[first]).norm()).collect();
    while chosen.len() < n.min(points.len()) {
        let (next, d) = dist
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        if d <= 0.0 {
            break;
        }
        chosen.push(next);
        for (k, p) in points.iter().enumerate() {
            dist[k] = dist[k].min((p - points[next]).norm());
        }
    }
    chosen
}

/// The points a hand coming down from above meets first: in every
/// [`CandidateParams::cell`]-wide column of the cloud (about `up`), the
/// highest point, kept when it is in the upper [`CandidateParams::upper`]
/// share of the object's height. Rims, lids, caps and the tops of boxes
/// are such points; a bowl's inside bottom is not.
pub fn top_points(
    cloud: &CloudTree,
    up: &Vector3<f64>,
    params: &CandidateParams,
) -> Vec<Point3<f64>> {
    use std::collections::BTreeMap;
    let up = up.normalize();
    let (a, b) = {
        let a = if up.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let a = (a - up * a.dot(&up)).normalize();
        (a, up.cross(&a))
    };
    let h = |p: &Point3<f64>| p.coords.dot(&up);
    let (lo, hi) = cloud
        .points()
        .iter()
        .map(h)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, u), v| {
            (l.min(v), u.max(v))
        });
    let floor = hi - params.upper * (hi - lo);
    let mut columns: BTreeMap<(i64, i64), Point3<f64>> = BTreeMap::new();
    for p in cloud.points() {
        let key = (
            (p.coords.dot(&a) / params.cell).floor() as i64,
            (p.coords.dot(&b) / params.cell).floor() as i64,
        );
        let e = columns.entry(key).or_insert(*p);
        if h(p) > h(e) {
            *e = *p;
        }
    }
    columns.into_values().filter(|p| h(p) >= floor).collect()
}

/// The candidates of the model cloud `cloud` (object frame) for a hand whose
/// grasp centre sits at `centre` in the hand_base frame, with `up` the
/// object-frame vertical when the object rests on the table: over
/// [`top_points`] spread by farthest-point sampling. The wrist's z (the
/// approach) points down, its x (the palm normal) along the heading.
pub fn candidates(
    cloud: &CloudTree,
    up: &Vector3<f64>,
    centre: &Vector3<f64>,
    params: &CandidateParams,
) -> Vec<Candidate> {
    let top = top_points(cloud, up, params);
    // hand pointing down: the rotation taking the vertical to the approach
    let down = UnitQuaternion::rotation_between(&Vector3::z(), &-up).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    let axis = nalgebra::Unit::new_normalize(*up);
    let mut out = Vec::new();
    for i in spread(&top, params.points) {
        for h in 0..params.headings {
            let heading = h as f64 * std::f64::consts::TAU / params.headings as f64;
            let rot = UnitQuaternion::from_axis_angle(&axis, heading) * down;
            for &depth in &params.depths {
                let target = top[i] - up * depth;
                let wrist = target.coords - rot * centre;
                out.push(Candidate {
                    wrist: Isometry3::from_parts(Translation3::from(wrist), rot),
                    point: top[i],
                    heading,
                    depth,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sampling::box_surface;

    #[test]
    fn candidates_point_the_hand_down_onto_the_top_face() {
        let (pts, nrm) = box_surface(Vector3::new(0.03, 0.05, 0.04), 0.01);
        let tree = CloudTree::new(&pts, &nrm).unwrap();
        let centre = Vector3::new(0.03, 0.0, 0.15);
        let p = CandidateParams::default();
        let c = candidates(&tree, &Vector3::z(), &centre, &p);
        assert!(!c.is_empty());
        assert_eq!(c.len() % (p.headings * p.depths.len()), 0);
        for k in &c {
            // top face only, approach straight down
            assert!((k.point.z - 0.04).abs() < 1e-9, "{:?}", k.point);
            assert!((k.wrist.rotation * Vector3::z() + Vector3::z()).norm() < 1e-9);
            // the grasp centre lands `depth` below the surface point
            let g = k.wrist * Point3::from(centre);
            assert!((g - (k.point - Vector3::z() * k.depth)).norm() < 1e-9);
        }
    }
}
