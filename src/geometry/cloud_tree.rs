//! A KD-tree (kiddo) over an object's point cloud in its own frame, with the
//! cloud's normals and bounding box: the shared spatial index of the
//! point-cloud collision check (thesis Alg. 6–8) and the contact observation
//! model (§6.4.1).

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Point3, Vector3};

/// Slack added to the query radius so points exactly on the inflated
/// boundary are not lost to rounding (m).
pub const QUERY_SLACK: f64 = 1e-9;

/// An object point cloud in its own frame, with optional normals, its
/// bounding box (level 1) and a KD-tree (level 2). Built once, shared (`Arc`)
/// by the collision check and the observation model.
pub struct CloudTree {
    points: Vec<Point3<f64>>,
    normals: Vec<Vector3<f64>>,
    /// Tree over `TREE_FRAME`-rotated points, see [`CloudTree::new`].
    tree: ImmutableKdTree<f64, 3>,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

impl std::fmt::Debug for CloudTree {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CloudTree")
            .field("points", &self.points.len())
            .field("lo", &self.lo)
            .field("hi", &self.hi)
            .finish()
    }
}

impl CloudTree {
    /// Builds the 2-level structure from object-frame points (m). `normals`
    /// may be empty (collision only) or one unit outward normal per point.
    /// Returns `None` for an empty cloud, a length mismatch or non-finite
    /// coordinates.
    ///
    /// kiddo 4.2's immutable tree panics while building when many points
    /// share one coordinate value (a planar or grid cloud, or duplicates), so
    /// exact duplicate points are dropped (the first one and its normal are
    /// kept) and the tree indexes the points in a fixed generic rotation of
    /// the object frame, where axis-aligned structure has no repeated
    /// coordinates. Distances are rotation invariant, so queries just rotate
    /// the query point the same way.
    pub fn new(points: &[Point3<f64>], normals: &[Vector3<f64>]) -> Option<Self> {
        if points.is_empty()
            || (!normals.is_empty() && normals.len() != points.len())
            || points
                .iter()
                .any(|p| !p.coords.iter().all(|v| v.is_finite()))
        {
            return None;
        }
        let mut seen = std::collections::HashSet::new();
        let keep: Vec<usize> = (0..points.len())
            .filter(|&i| seen.insert(points[i].coords.map(f64::to_bits).data.0))
            .collect();
        let points: Vec<Point3<f64>> = keep.iter().map(|&i| points[i]).collect();
        let normals: Vec<Vector3<f64>> = if normals.is_empty() {
            Vec::new()
        } else {
            keep.iter().map(|&i| normals[i]).collect()
        };
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in &points {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        let raw: Vec<[f64; 3]> = points.iter().map(tree_coords).collect();
        Some(CloudTree {
            points,
            normals,
            tree: ImmutableKdTree::new_from_slice(&raw),
            lo,
            hi,
        })
    }

    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    pub fn normals(&self) -> &[Vector3<f64>] {
        &self.normals
    }

    /// Bounding box (min, max corner) in the object frame (m).
    pub fn aabb(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.lo, self.hi)
    }

    /// Distance (m) from `q` (object frame) to the bounding box, 0 inside:
    /// a lower bound on the distance to every point of the cloud.
    pub fn box_distance(&self, q: &Point3<f64>) -> f64 {
        let below = self.lo - q.coords;
        let above = q.coords - self.hi;
        below.sup(&above).sup(&Vector3::zeros()).norm()
    }

    /// Indices of the points within `radius` (m) of `q` (object frame).
    /// kiddo's `SquaredEuclidean` takes the *squared* radius.
    pub fn within(&self, q: &Point3<f64>, radius: f64) -> Vec<usize> {
        self.tree
            .within_unsorted::<SquaredEuclidean>(&tree_coords(q), radius * radius)
            .into_iter()
            .map(|n| n.item as usize)
            .collect()
    }

    /// The nearest point to `q` (object frame): (index, distance in m).
    pub fn nearest(&self, q: &Point3<f64>) -> (usize, f64) {
        let n = self.tree.nearest_one::<SquaredEuclidean>(&tree_coords(q));
        (n.item as usize, n.distance.sqrt())
    }
}

/// Object-frame point → KD-tree coordinates (a fixed generic rotation, see
/// [`CloudTree::new`]).
fn tree_coords(p: &Point3<f64>) -> [f64; 3] {
    let r = generic_frame();
    let q = r * p;
    [q.x, q.y, q.z]
}

/// The fixed generic rotation in which kiddo's trees index point sets with
/// repeated coordinates (axis-aligned faces, quantised depths): no axis of
/// it lines up with a face of the world or object frame.
pub fn generic_frame() -> &'static nalgebra::UnitQuaternion<f64> {
    static FRAME: std::sync::OnceLock<nalgebra::UnitQuaternion<f64>> = std::sync::OnceLock::new();
    FRAME.get_or_init(|| nalgebra::UnitQuaternion::from_euler_angles(0.3137, 0.6923, 1.1093))
}
