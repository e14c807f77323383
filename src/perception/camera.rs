//! Virtual depth camera by ray casting (`mj_ray`), §6.2 / §7.4.2.
//!
//! Camera frame (optical convention): +z along the viewing direction, +x to the
//! image right, +y down. A pose is camera → world.
//!
//! Segmentation is by geom id: a ray whose *first* hit is an object geom gives a
//! point; a ray that first hits anything else (table, robot, occluder) gives
//! none, so occlusion is respected.
//!
//! Each object hit goes through the depth sensor's model
//! ([`crate::perception::sensor`]: working range, range- and angle-dependent
//! axial and lateral noise, disparity quantisation, no return beyond a grazing
//! angle, optional flying pixels). `mj_ray` in MuJoCo 2.2.2 returns no surface
//! normal, so the incidence angle comes from two more rays a quarter of a
//! pixel to the side and below (or, where those leave the geom, to the other
//! side): the plane through the three hits is the surface's tangent plane to
//! within a quarter pixel. A pixel where neither side stays on the geom is a
//! structure thinner than half a pixel, which structured-light sensors miss;
//! it gives no return.
//!
//! Rays are cast serially: [`Data`] is `Send` but not `Sync`, so `&Data` cannot
//! be shared across rayon threads without a thread-safety claim about MuJoCo's
//! internals. A 120×90 view costs ~1–3 ms here, small next to model fitting; run
//! views on separate `Data` clones if parallelism is ever needed. Noise comes
//! from the caller's seeded RNG in pixel order, one [`PixelNoise`] per pixel
//! whether its ray returns or not, so a view is reproducible.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;

use anyhow::{bail, Result};

use crate::mujoco::Data;
use crate::perception::params::{CameraParams, PerceptionParams, ViewLayout};
use crate::perception::sensor::PixelNoise;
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
        self.image_dir(u as f64 + 0.5, v as f64 + 0.5)
    }

    /// Unit ray direction through image point (x, y) (pixels from the top-left
    /// corner) in the camera frame.
    fn image_dir(&self, x: f64, y: f64) -> Vector3<f64> {
        let f = self.focal_px();
        let x = (x - 0.5 * self.params.width as f64) / f;
        let y = (y - 0.5 * self.params.height as f64) / f;
        Vector3::new(x, y, 1.0).normalize()
    }

    /// Casts one ray per pixel from `camera_pose` and keeps the object's
    /// returns through the sensor model (module doc). `object_geoms`: ids of
    /// the object's geoms (sorted or not). `data` must be current (`forward`
    /// after moving anything).
    pub fn capture(
        &self,
        data: &Data,
        camera_pose: &Isometry3<f64>,
        object_geoms: &[usize],
        rng: &mut impl Rng,
    ) -> View {
        let (w, h) = (self.params.width, self.params.height);
        let sensor = &self.params.sensor;
        let origin = camera_pose.translation.vector;
        // Pass 1: every pixel's first hit (true optical depth, geom) and noise.
        let mut hits: Vec<Option<(f64, usize)>> = Vec::with_capacity(w * h);
        let mut noise = Vec::with_capacity(w * h);
        for v in 0..h {
            for u in 0..w {
                let dc = self.pixel_dir(u, v);
                let dw = camera_pose.rotation * dc;
                noise.push(PixelNoise::draw(sensor, rng));
                let hit = data.ray(&origin, &dw, self.params.geom_groups.as_ref(), true, None);
                hits.push(hit.map(|(dist, geom)| (dist * dc.z, geom)));
            }
        }
        let is_object = |i: usize| hits[i].is_some_and(|(_, g)| object_geoms.contains(&g));
        let depth_of = |i: usize| hits[i].map_or(f64::INFINITY, |(z, _)| z);
        // Pass 2: the sensor's returns.
        let mut points = Vec::new();
        for v in 0..h {
            for u in 0..w {
                let i = v * w + u;
                let dc = self.pixel_dir(u, v);
                let flown = sensor
                    .flying_pixels
                    .then(|| self.flying_depth(u, v, &is_object, &depth_of, &noise[i]));
                let (true_depth, incidence) = match flown.flatten() {
                    Some(z) => (z, 0.0),
                    None if is_object(i) => {
                        let (z, geom) = hits[i].expect("object pixels have a hit");
                        let at = origin + camera_pose.rotation * dc * (z / dc.z);
                        let Some(theta) = self.incidence(data, camera_pose, u, v, geom, at) else {
                            continue;
                        };
                        (z, theta)
                    }
                    None => continue,
                };
                let Some(m) = sensor.measure(true_depth, incidence, &noise[i]) else {
                    continue;
                };
                let local = dc * (m.depth / dc.z) + Vector3::new(m.lateral.x, m.lateral.y, 0.0);
                points.push(camera_pose * Point3::from(local));
            }
        }
        View {
            camera_pose: *camera_pose,
            points,
        }
    }

    /// A flying pixel's true-depth-like value at pixel (u, v), if it flies: at
    /// the object's silhouette, a pixel on either side of the edge may return
    /// a depth between its own and its 4-neighbour's across the edge (the one
    /// with the largest jump). Segmentation keeps it as an object point, as a
    /// real cloud's could not tell it from the object; its noise is taken at
    /// normal incidence (a mixed return has no one surface).
    fn flying_depth(
        &self,
        u: usize,
        v: usize,
        is_object: &impl Fn(usize) -> bool,
        depth_of: &impl Fn(usize) -> f64,
        noise: &PixelNoise,
    ) -> Option<f64> {
        let (w, h) = (self.params.width, self.params.height);
        let i = v * w + u;
        let mut across: Option<usize> = None;
        let neighbours = [
            (u > 0).then(|| i - 1),
            (u + 1 < w).then(|| i + 1),
            (v > 0).then(|| i - w),
            (v + 1 < h).then(|| i + w),
        ];
        for j in neighbours.into_iter().flatten() {
            let jump = |k: usize| (depth_of(i) - depth_of(k)).abs();
            let edge = is_object(i) != is_object(j) && depth_of(j).is_finite();
            if edge && across.map_or(true, |k| jump(j) > jump(k)) {
                across = Some(j);
            }
        }
        let j = across?;
        self.params
            .sensor
            .flying_pixel(depth_of(i), depth_of(j), noise)
    }

    /// Incidence angle (rad) of pixel (u, v)'s ray on `geom`, from its hit `p` and
    /// two hits a quarter pixel to the side and below (or the other side where
    /// one leaves the geom); None if neither side stays on it (module doc).
    fn incidence(
        &self,
        data: &Data,
        pose: &Isometry3<f64>,
        u: usize,
        v: usize,
        geom: usize,
        p: Vector3<f64>,
    ) -> Option<f64> {
        const OFFSET_PX: f64 = 0.25;
        let origin = pose.translation.vector;
        let groups = self.params.geom_groups.as_ref();
        let hit = |x: f64, y: f64| {
            let d = pose.rotation * self.image_dir(x, y);
            match data.ray(&origin, &d, groups, true, None) {
                Some((dist, g)) if g == geom => Some(origin + d * dist),
                _ => None,
            }
        };
        let (x, y) = (u as f64 + 0.5, v as f64 + 0.5);
        let side = |dx: f64, dy: f64| {
            let (a, b) = (hit(x + dx, y + dy), hit(x - dx, y - dy));
            a.map(|a| a - p).or_else(|| b.map(|b| p - b))
        };
        let along_x = side(OFFSET_PX, 0.0)?;
        let along_y = side(0.0, OFFSET_PX)?;
        let normal = along_x.cross(&along_y).try_normalize(1e-18)?;
        let ray = pose.rotation * self.image_dir(x, y);
        Some(normal.dot(&ray).abs().clamp(0.0, 1.0).acos())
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
