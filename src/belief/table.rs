//! The table as a constraint on the belief: the objects of this benchmark
//! rest on the table, so a hypothesis whose object would sink into it or
//! float above it is not a pose the object can have.
//!
//! [`TableRest`] holds the object's rest orientation and the height of the
//! model cloud's lowest point when it rests on the table (found once per
//! object by dropping it in MuJoCo). [`TableRest::project`] maps every
//! particle to the nearest pose at rest:
//! 1. its rotation to the rest orientation turned about the vertical by the
//!    particle's own twist about the vertical (swing–twist decomposition of
//!    `q · R_rest⁻¹`): a tilted object is not at rest, so the tilt goes and
//!    the heading stays;
//! 2. its height until the posed cloud's lowest point is at the rest height:
//!    an object neither sinks into the table nor floats above it.
//!
//! The horizontal position and the heading are left to the evidence.
//! Projection rather than rejection keeps the particle count; the vertical
//! and tilt parts of a calibration error, which the table makes observable,
//! are removed from every hypothesis alike. The objects here are dropped
//! upright and rest on their base: one rest orientation. An object with
//! several stable faces would need one rest orientation per face (the
//! nearest one per particle), which this module does not model.

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};

use crate::belief::{Belief, Particle};

/// The rest height of an object's model cloud on the table (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TableRest {
    /// Height (m, world) of the model cloud's lowest point at rest.
    pub lowest: f64,
    /// The object's orientation at rest (object → world).
    pub orientation: UnitQuaternion<f64>,
    /// Model cloud points (object frame).
    points: Vec<Point3<f64>>,
}

impl TableRest {
    /// From the model cloud `points` (object frame) and the object's pose
    /// `rest` when resting on the table.
    pub fn new(points: &[Point3<f64>], rest: &Isometry3<f64>) -> Option<TableRest> {
        let t = TableRest {
            lowest: 0.0,
            orientation: rest.rotation,
            points: points.to_vec(),
        };
        let lowest = t.lowest_at(rest);
        lowest.is_finite().then_some(TableRest { lowest, ..t })
    }

    /// The lowest posed point's height (m) of the object at `pose`.
    pub fn lowest_at(&self, pose: &Isometry3<f64>) -> f64 {
        self.points
            .iter()
            .map(|p| (pose * p).z)
            .fold(f64::INFINITY, f64::min)
    }

    /// The rest orientation turned about the vertical by `q`'s twist about
    /// it (module docs, step 1).
    pub fn upright(&self, q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        let d = q * self.orientation.inverse();
        let (w, z) = (d.w, d.k);
        let twist = if w * w + z * z > 1e-18 {
            UnitQuaternion::from_quaternion(Quaternion::new(w, 0.0, 0.0, z))
        } else {
            // a half turn about a horizontal axis: every heading is as near
            UnitQuaternion::identity()
        };
        twist * self.orientation
    }

    /// `pose` at rest on the table (module docs): upright, then moved
    /// vertically to the rest height.
    pub fn rest(&self, pose: &Isometry3<f64>) -> Isometry3<f64> {
        let upright = Isometry3::from_parts(pose.translation, self.upright(&pose.rotation));
        let dz = self.lowest - self.lowest_at(&upright);
        Translation3::new(0.0, 0.0, dz) * upright
    }

    /// Every particle of `belief` at rest on the table, weights kept.
    pub fn project(&self, belief: &Belief) -> Belief {
        Belief {
            particles: belief
                .particles
                .iter()
                .map(|p| Particle {
                    pose: self.rest(&p.pose),
                    weight: p.weight,
                })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sampling::box_surface;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn a_sunk_or_floating_box_is_put_back_on_the_table() {
        let (pts, _) = box_surface(Vector3::new(0.03, 0.04, 0.05), 0.01);
        let rest = Isometry3::translation(0.4, 0.1, 0.05);
        let t = TableRest::new(&pts, &rest).unwrap();
        assert!(t.lowest.abs() < 1e-9, "box bottom at z = {}", t.lowest);
        for z in [-0.03, 0.0, 0.08] {
            let p = Isometry3::from_parts(
                Translation3::new(0.5, 0.0, z),
                UnitQuaternion::from_euler_angles(0.2, 0.0, 1.0),
            );
            let q = t.rest(&p);
            assert!((t.lowest_at(&q) - t.lowest).abs() < 1e-9);
            // the tilt is gone, the heading kept
            let (roll, pitch, yaw) = q.rotation.euler_angles();
            assert!(
                roll.abs() < 1e-9 && pitch.abs() < 1e-9,
                "tilt {roll} {pitch}"
            );
            assert!((yaw - 1.0).abs() < 0.05, "heading {yaw}");
            assert_eq!(q.translation.x, p.translation.x);
        }
        // upright at any height comes back to the rest height
        let up = t.rest(&Isometry3::translation(0.2, 0.3, 0.2));
        assert!((up.translation.z - 0.05).abs() < 1e-9);
    }
}
