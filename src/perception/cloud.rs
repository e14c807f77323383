//! Oriented point clouds: normals, voxel downsampling, transforms, coverage
//! (§6.2, §7.4.2).

use std::collections::BTreeMap;

use kiddo::immutable::float::kdtree::ImmutableKdTree;
use kiddo::SquaredEuclidean;
use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Vector3};
use rand::seq::index::sample;
use rand::Rng;

use crate::geometry::cloud_tree::generic_frame;
use crate::mujoco::Data;
use crate::perception::camera::{DepthCamera, View};
use crate::perception::params::{CloudParams, ViewLayout};

/// Points with unit surface normals (same length; `normals` may be empty for a
/// bare point set). Frame is the caller's (world or object).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Cloud {
    pub points: Vec<Point3<f64>>,
    pub normals: Vec<Vector3<f64>>,
}

/// Immutable KD-tree over a fixed point set; items are point indices.
///
/// kiddo 4.2's immutable tree can panic while building ("mid > len") when
/// many points share one value on an axis. The sensor model's disparity
/// quantisation makes that real: a view from straight above returns a flat
/// face at one depth level, so hundreds of points share their world z
/// exactly. [`PointIndex::new`] builds the tree over the points as they are
/// and, only if that build panics, over the points in [`generic_frame`] (as
/// [`crate::geometry::CloudTree`] always does), where no coordinate repeats; distances are rotation invariant,
/// so queries rotate the query point the same way. A set that builds as it
/// is is indexed exactly as before, and the same set always takes the same
/// path.
pub struct PointIndex {
    tree: ImmutableKdTree<f64, u32, 3, 32>,
    /// The tree indexes the points in [`generic_frame`].
    rotated: bool,
}

fn arr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

thread_local! {
    static BUILDING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// True while this thread builds a [`PointIndex`] tree whose panic is caught
/// and answered by the rotated build: a panic hook may stay silent then.
pub fn building_index() -> bool {
    BUILDING.with(|b| b.get())
}

impl PointIndex {
    pub fn new(points: &[Point3<f64>]) -> PointIndex {
        let pts: Vec<[f64; 3]> = points.iter().map(arr).collect();
        BUILDING.with(|b| b.set(true));
        let raw = std::panic::catch_unwind(|| ImmutableKdTree::new_from_slice(&pts));
        BUILDING.with(|b| b.set(false));
        if let Ok(tree) = raw {
            return PointIndex {
                tree,
                rotated: false,
            };
        }
        let r = generic_frame();
        let rotated: Vec<[f64; 3]> = points.iter().map(|p| arr(&(r * p))).collect();
        PointIndex {
            tree: ImmutableKdTree::new_from_slice(&rotated),
            rotated: true,
        }
    }

    /// Query coordinates in the tree's frame.
    fn key(&self, q: &Point3<f64>) -> [f64; 3] {
        if self.rotated {
            arr(&(generic_frame() * q))
        } else {
            arr(q)
        }
    }

    /// The `k` nearest points as (index, squared distance m²), nearest first.
    pub fn nearest_k(&self, q: &Point3<f64>, k: usize) -> Vec<(usize, f64)> {
        self.tree
            .nearest_n::<SquaredEuclidean>(&self.key(q), k)
            .into_iter()
            .map(|n| (n.item as usize, n.distance))
            .collect()
    }

    /// Nearest point as (index, squared distance m²). The tree must not be empty.
    pub fn nearest(&self, q: &Point3<f64>) -> (usize, f64) {
        let n = self.tree.nearest_one::<SquaredEuclidean>(&self.key(q));
        (n.item as usize, n.distance)
    }

    /// Points within `radius` (m, not squared — squared here for kiddo), sorted by distance.
    pub fn within(&self, q: &Point3<f64>, radius: f64) -> Vec<(usize, f64)> {
        self.tree
            .within::<SquaredEuclidean>(&self.key(q), radius * radius)
            .into_iter()
            .map(|n| (n.item as usize, n.distance))
            .collect()
    }

    pub fn len(&self) -> usize {
        self.tree.size()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// PCA normal of each point over its `k` nearest neighbours within `radius`
/// (smallest-eigenvalue eigenvector of the neighbourhood covariance), flipped to
/// face `viewpoint`. Points with fewer than 3 usable neighbours get the unit
/// vector towards the viewpoint.
pub fn pca_normals(
    points: &[Point3<f64>],
    k: usize,
    radius: f64,
    viewpoint: &Point3<f64>,
) -> Vec<Vector3<f64>> {
    if points.is_empty() {
        return Vec::new();
    }
    let index = PointIndex::new(points);
    points
        .iter()
        .map(|p| {
            let to_view = (viewpoint - p).normalize();
            let nb: Vec<Point3<f64>> = index
                .nearest_k(p, k)
                .into_iter()
                .filter(|&(_, d2)| d2 <= radius * radius)
                .map(|(i, _)| points[i])
                .collect();
            if nb.len() < 3 {
                return to_view;
            }
            let mean = nb.iter().fold(Vector3::zeros(), |a, q| a + q.coords) / nb.len() as f64;
            let cov = nb.iter().fold(Matrix3::zeros(), |a, q| {
                let d = q.coords - mean;
                a + d * d.transpose()
            });
            let eig = SymmetricEigen::new(cov);
            let i = eig.eigenvalues.imin();
            let n: Vector3<f64> = eig.eigenvectors.column(i).normalize();
            if n.dot(&to_view) < 0.0 {
                -n
            } else {
                n
            }
        })
        .collect()
}

/// Voxel indices (x, y, z) and normal bin.
type VoxelKey = (i64, i64, i64, u8);
/// Sum of points, sum of normals, count.
type VoxelSum = (Vector3<f64>, Vector3<f64>, usize);

/// Which of the six ±axis directions a normal points closest to (0..6).
fn normal_bin(n: &Vector3<f64>) -> u8 {
    let a = n.iamax();
    a as u8 * 2 + u8::from(n[a] < 0.0)
}

impl Cloud {
    pub fn new(points: Vec<Point3<f64>>, normals: Vec<Vector3<f64>>) -> Cloud {
        assert!(
            normals.is_empty() || normals.len() == points.len(),
            "cloud has {} points but {} normals",
            points.len(),
            normals.len()
        );
        Cloud { points, normals }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// A view's points with PCA normals oriented towards its camera.
    pub fn from_view(view: &View, params: &CloudParams) -> Cloud {
        let eye = Point3::from(view.camera_pose.translation.vector);
        let normals = pca_normals(&view.points, params.normal_k, params.normal_radius, &eye);
        Cloud::new(view.points.clone(), normals)
    }

    /// Voxel-grid downsampling (edge `voxel`, m): one point per occupied voxel
    /// and normal direction, the mean of its points and (renormalised) normals.
    /// Keying on the normal's dominant ±axis as well keeps the two sides of a
    /// thin wall apart instead of averaging their normals to nothing. Output is
    /// in voxel order (deterministic).
    pub fn voxel_downsample(&self, voxel: f64) -> Cloud {
        let has_n = !self.normals.is_empty();
        let mut cells: BTreeMap<VoxelKey, VoxelSum> = BTreeMap::new();
        for (i, p) in self.points.iter().enumerate() {
            let n = if has_n {
                self.normals[i]
            } else {
                Vector3::zeros()
            };
            let key = (
                (p.x / voxel).floor() as i64,
                (p.y / voxel).floor() as i64,
                (p.z / voxel).floor() as i64,
                if has_n { normal_bin(&n) } else { 0 },
            );
            let e = cells
                .entry(key)
                .or_insert((Vector3::zeros(), Vector3::zeros(), 0));
            e.0 += p.coords;
            e.1 += n;
            e.2 += 1;
        }
        let mut out = Cloud::default();
        for (sp, sn, c) in cells.into_values() {
            out.points.push(Point3::from(sp / c as f64));
            if has_n {
                out.normals
                    .push(sn.try_normalize(1e-12).unwrap_or(Vector3::z()));
            }
        }
        out
    }

    /// The cloud with points and normals mapped by `iso`.
    pub fn transformed(&self, iso: &Isometry3<f64>) -> Cloud {
        Cloud {
            points: self.points.iter().map(|p| iso * p).collect(),
            normals: self.normals.iter().map(|n| iso.rotation * n).collect(),
        }
    }

    /// Concatenation of clouds (all with normals or all without).
    pub fn merge<'a>(clouds: impl IntoIterator<Item = &'a Cloud>) -> Cloud {
        let mut out = Cloud::default();
        for c in clouds {
            out.points.extend_from_slice(&c.points);
            out.normals.extend_from_slice(&c.normals);
        }
        assert!(
            out.normals.is_empty() || out.normals.len() == out.points.len(),
            "merged clouds with and without normals"
        );
        out
    }

    /// Centroid (m); origin for an empty cloud.
    pub fn centroid(&self) -> Point3<f64> {
        if self.is_empty() {
            return Point3::origin();
        }
        Point3::from(
            self.points
                .iter()
                .fold(Vector3::zeros(), |a, p| a + p.coords)
                / self.len() as f64,
        )
    }

    /// A random subset of `n` points (all if fewer), in index order.
    pub fn subsample(&self, n: usize, rng: &mut impl Rng) -> Cloud {
        if n >= self.len() {
            return self.clone();
        }
        let mut idx = sample(rng, self.len(), n).into_vec();
        idx.sort_unstable();
        Cloud {
            points: idx.iter().map(|&i| self.points[i]).collect(),
            normals: if self.normals.is_empty() {
                Vec::new()
            } else {
                idx.iter().map(|&i| self.normals[i]).collect()
            },
        }
    }
}

/// Merges oriented views (each with normals towards its own camera) and voxel
/// downsamples the union.
pub fn merge_views(views: &[View], params: &CloudParams) -> Cloud {
    let clouds: Vec<Cloud> = views.iter().map(|v| Cloud::from_view(v, params)).collect();
    Cloud::merge(&clouds).voxel_downsample(params.voxel)
}

/// The object model (§7.4.2): the union of the `layout` views of the object at
/// `object_pose` (its canonical pose in `data`), expressed in the object frame
/// and downsampled. `data` must be current.
pub fn model_cloud(
    data: &Data,
    camera: &DepthCamera,
    layout: &ViewLayout,
    object_geoms: &[usize],
    object_pose: &Isometry3<f64>,
    params: &CloudParams,
    rng: &mut impl Rng,
) -> Cloud {
    let target = Point3::from(object_pose.translation.vector);
    let views = camera.capture_layout(data, layout, &target, object_geoms, rng);
    let world = Cloud::merge(
        &views
            .iter()
            .map(|v| Cloud::from_view(v, params))
            .collect::<Vec<_>>(),
    );
    world
        .transformed(&object_pose.inverse())
        .voxel_downsample(params.voxel)
}

/// What a query looks at: the scene state, the camera, its view layout, the
/// object's geoms and the point the views aim at.
#[derive(Clone, Copy)]
pub struct QueryScene<'a> {
    /// The scene with the object at its true pose.
    pub data: &'a Data,
    pub camera: &'a DepthCamera,
    pub layout: &'a ViewLayout,
    /// The geoms the camera sees (the object's).
    pub object_geoms: &'a [usize],
    /// The point the views aim at (world).
    pub object_position: &'a Point3<f64>,
}

/// A query (§7.4.2): `k` distinct views drawn at random from `scene.layout`
/// around the object at its true pose, merged and downsampled, world frame.
/// Returns the cloud and the chosen view indices (sorted).
pub fn query_cloud(
    scene: &QueryScene,
    k: usize,
    params: &CloudParams,
    rng: &mut impl Rng,
) -> (Cloud, Vec<usize>) {
    let (chosen, views, _) = query_views(scene, k, rng);
    (merge_views(&views, params), chosen)
}

/// The views of [`query_cloud`] before merging: the chosen view indices
/// (sorted), the views, and each view's ray-casting wall time (ms).
pub fn query_views(
    scene: &QueryScene,
    k: usize,
    rng: &mut impl Rng,
) -> (Vec<usize>, Vec<View>, Vec<f64>) {
    let poses = scene.layout.camera_poses(scene.object_position);
    let mut chosen = sample(rng, poses.len(), k.min(poses.len())).into_vec();
    chosen.sort_unstable();
    let mut ms = Vec::with_capacity(chosen.len());
    let views: Vec<View> = chosen
        .iter()
        .map(|&i| {
            let t = std::time::Instant::now();
            let v = scene
                .camera
                .capture(scene.data, &poses[i], scene.object_geoms, rng);
            ms.push(t.elapsed().as_secs_f64() * 1e3);
            v
        })
        .collect();
    (chosen, views, ms)
}

/// Model coverage (§7.4.2), in [0, 1]: the share of model points (object frame)
/// with a query point within `radius` (m) once the query (world frame) is
/// mapped into the object frame by the ground-truth pose `truth` (object → world).
pub fn coverage(model: &Cloud, query: &Cloud, truth: &Isometry3<f64>, radius: f64) -> f64 {
    if model.is_empty() || query.is_empty() {
        return 0.0;
    }
    let inv = truth.inverse();
    let q: Vec<Point3<f64>> = query.points.iter().map(|p| inv * p).collect();
    let index = PointIndex::new(&q);
    let covered = model
        .points
        .iter()
        .filter(|p| index.nearest(p).1 <= radius * radius)
        .count();
    covered as f64 / model.len() as f64
}

#[cfg(test)]
mod index_tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// `n_plane` points sharing z = 0.5 exactly, among `n_other` random ones.
    fn plane_and_noise(n_plane: usize, n_other: usize, seed: u64) -> Vec<Point3<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut pts: Vec<Point3<f64>> = (0..n_plane)
            .map(|_| Point3::new(rng.gen::<f64>(), rng.gen::<f64>(), 0.5))
            .collect();
        pts.extend((0..n_other).map(|_| Point3::new(rng.gen(), rng.gen(), rng.gen())));
        pts
    }

    #[test]
    fn a_plane_at_one_depth_level_is_indexed_and_queried_exactly() {
        for n_plane in [20, 40, 600] {
            let pts = plane_and_noise(n_plane, 300, n_plane as u64);
            let index = PointIndex::new(&pts);
            assert_eq!(index.len(), pts.len());
            // kiddo 4.2 cannot build 600 equal z among 300 others as they are
            assert_eq!(index.rotated, n_plane == 600, "{n_plane} on the plane");
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            for _ in 0..100 {
                let q = Point3::new(rng.gen(), rng.gen(), 0.4 + 0.2 * rng.gen::<f64>());
                let brute = (0..pts.len())
                    .map(|i| (pts[i] - q).norm_squared())
                    .fold(f64::INFINITY, f64::min);
                let (i, d) = index.nearest(&q);
                assert!(
                    (d - brute).abs() < 1e-12
                        && ((pts[i] - q).norm_squared() - brute).abs() < 1e-12
                );
                let r = 0.1;
                let n = pts.iter().filter(|p| (*p - q).norm() <= r).count();
                assert_eq!(index.within(&q, r).len(), n);
            }
        }
    }
}
