//! Virtual depth camera by ray casting (`mj_ray`), §6.2 / §7.4.2.
//!
//! Camera frame (optical convention): +z along the viewing direction, +x to the
//! image right, +y down. A pose is camera → world.
//!
//! Segmentation is by geom id: a ray whose *first* hit is an object geom gives a
//! point; a ray that first hits anything else (table, robot, occluder) gives
//! none, so occlusion is respected.
//!
//! Rays are cast serially: [`Data`] is `Send` but not `Sync`, so `&Data` cannot
//! be shared across rayon threads without a thread-safety claim about MuJoCo's
//! internals. A 120×90 view costs ~1–3 ms here, small next to model fitting; run
//! views on separate `Data` clones if parallelism is ever needed. Noise comes
//! from the caller's seeded RNG in pixel order, so a view is reproducible.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};

use anyhow::{bail, Result};

use crate::mujoco::Data;
use crate::perception::params::{CameraParams, PerceptionParams, ViewLayout};
use crate::world::GraspWorld;

/// One depth image turned into points: the object's visible surface.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// Camera → world pose the view was taken from.
    pub camera_pose: Isometry3<f64>,
    /// Object surface points, world frame (m), in pixel (row-major) order.
    pub points: Vec<Point3<f64>>,
}

/// A pinhole depth camera.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DepthCamera {
    pub params: CameraParams,
}

/// Camera → world pose at `eye` looking at `target`, with image "up" as close
/// to `up` as possible. Falls back to world x as `up` when the view is vertical.
pub fn look_at(eye: &Point3<f64>, target: &Point3<f64>, up: &Vector3<f64>) -> Isometry3<f64> {
    let z = (target - eye).normalize();
    let mut x = z.cross(up);
    if x.norm() < 1e-9 {
        x = z.cross(&Vector3::x());
    }
    let x = x.normalize();
    let y = z.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Isometry3::from_parts(
        Translation3::from(eye.coords),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

impl ViewLayout {
    /// Camera poses around `target` (world frame), in the documented order:
    /// the ring (azimuth 0°, 360°/n, …) then the top view.
    pub fn camera_poses(&self, target: &Point3<f64>) -> Vec<Isometry3<f64>> {
        let el = self.elevation_deg.to_radians();
        let mut poses: Vec<_> = (0..self.n_around)
            .map(|i| {
                let az = i as f64 * std::f64::consts::TAU / self.n_around as f64;
                let dir = Vector3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
                look_at(&(target + dir * self.distance), target, &Vector3::z())
            })
            .collect();
        if self.top {
            // Straight down; image up = world +x so the top view has a fixed roll.
            let eye = target + Vector3::z() * self.distance;
            poses.push(look_at(&eye, target, &Vector3::x()));
        }
        poses
    }

    /// Number of views in the layout.
    pub fn len(&self) -> usize {
        self.n_around + usize::from(self.top)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl DepthCamera {
    pub fn new(params: CameraParams) -> DepthCamera {
        DepthCamera { params }
    }

    /// Focal length in pixels from the vertical field of view.
    pub fn focal_px(&self) -> f64 {
        0.5 * self.params.height as f64 / (0.5 * self.params.fovy_deg.to_radians()).tan()
    }

    /// Unit ray direction of pixel (u, v) in the camera frame (through the pixel centre).
    pub fn pixel_dir(&self, u: usize, v: usize) -> Vector3<f64> {
        let f = self.focal_px();
        let x = (u as f64 + 0.5 - 0.5 * self.params.width as f64) / f;
        let y = (v as f64 + 0.5 - 0.5 * self.params.height as f64) / f;
        Vector3::new(x, y, 1.0).normalize()
    }

    /// Casts one ray per pixel from `camera_pose` and keeps the object's points.
    /// `object_geoms`: ids of the object's geoms (sorted or not). `data` must be
    /// current (`forward` after moving anything). Depth noise ~ N(0, σ²) is added
    /// along the optical axis, i.e. the point slides along its ray.
    pub fn capture(
        &self,
        data: &Data,
        camera_pose: &Isometry3<f64>,
        object_geoms: &[usize],
        rng: &mut impl Rng,
    ) -> View {
        let p = &self.params;
        let noise = Normal::new(0.0, p.noise_sigma.max(0.0)).expect("σ ≥ 0 is finite");
        let origin = camera_pose.translation.vector;
        let mut points = Vec::new();
        for v in 0..p.height {
            for u in 0..p.width {
                let dc = self.pixel_dir(u, v);
                let dw = camera_pose.rotation * dc;
                // Draw noise for every pixel so the noise of pixel (u,v) does not
                // depend on which other pixels hit the object.
                let n = if p.noise_sigma > 0.0 {
                    noise.sample(rng)
                } else {
                    0.0
                };
                let Some((dist, geom)) = data.ray(&origin, &dw, p.geom_groups.as_ref(), true, None)
                else {
                    continue;
                };
                if !object_geoms.contains(&geom) {
                    continue;
                }
                let depth = dist * dc.z + n;
                if depth <= 0.0 || depth > p.max_range {
                    continue;
                }
                points.push(Point3::from(origin + dw * (depth / dc.z)));
            }
        }
        View {
            camera_pose: *camera_pose,
            points,
        }
    }

    /// Captures every view of `layout` around `target`.
    pub fn capture_layout(
        &self,
        data: &Data,
        layout: &ViewLayout,
        target: &Point3<f64>,
        object_geoms: &[usize],
        rng: &mut impl Rng,
    ) -> Vec<View> {
        layout
            .camera_poses(target)
            .iter()
            .map(|pose| self.capture(data, pose, object_geoms, rng))
            .collect()
    }
}

/// Ids of the geoms attached to `body` and to all bodies below it (e.g. the
/// `object` body of an MJCF object file), ascending.
pub fn subtree_geoms(data: &Data, body: usize) -> Vec<usize> {
    let m = data.model();
    let parent = m.body_parentid();
    let in_subtree = |mut b: usize| loop {
        if b == body {
            return true;
        }
        if b == 0 {
            return false;
        }
        b = parent[b] as usize;
    };
    m.geom_bodyid()
        .iter()
        .enumerate()
        .filter(|(_, &b)| in_subtree(b as usize))
        .map(|(g, _)| g)
        .collect()
}

/// Ids of the geoms attached to `body` itself (e.g. the `object` body).
pub fn body_geoms(data: &Data, body: usize) -> Vec<usize> {
    data.model()
        .geom_bodyid()
        .iter()
        .enumerate()
        .filter(|(_, &b)| b as usize == body)
        .map(|(g, _)| g)
        .collect()
}

/// Geom groups the camera sees in `world`: all but the robot's (so a parked or
/// home-posed arm never occludes), unless `params.camera.geom_groups` is set.
pub fn camera_for(world: &GraspWorld, params: &PerceptionParams) -> Result<DepthCamera> {
    let mut cam = params.camera.clone();
    if cam.geom_groups.is_none() {
        let group = world.model.geom_group();
        let mut seen = [1u8; 6];
        if let Some(rb) = &world.robot {
            for &g in &rb.robot_geoms {
                seen[group[g].clamp(0, 5) as usize] = 0;
            }
        }
        if let Some(&g) = world
            .object_geoms
            .iter()
            .find(|&&g| seen[group[g].clamp(0, 5) as usize] == 0)
        {
            bail!(
                "object geom {g} shares geom group {} with the robot; the camera could not tell them apart",
                group[g]
            );
        }
        cam.geom_groups = Some(seen);
    }
    Ok(DepthCamera::new(cam))
}

/// Object-frame centre of the bounding box of `world`'s object geoms (m).
pub fn geoms_centre(world: &GraspWorld) -> Point3<f64> {
    let m = &world.model;
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(-f64::INFINITY),
    );
    for &g in &world.object_geoms {
        let p = Vector3::from_column_slice(&m.geom_pos()[3 * g..3 * g + 3]);
        let r = Vector3::repeat(m.geom_rbound()[g]);
        lo = lo.inf(&(p - r));
        hi = hi.sup(&(p + r));
    }
    Point3::from((lo + hi) / 2.0)
}
