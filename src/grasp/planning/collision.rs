//! Point-cloud collision detection (§7.3.5, Alg. 6–8) plus MuJoCo's own
//! table/self-collision check for the robot.
//!
//! The object is a 2-level structure built once in the **object frame**:
//! level 1 its axis-aligned bounding box, level 2 one kiddo immutable
//! KD-tree over its points. A pose hypothesis `p` only changes which point
//! the tree is queried from (the link position mapped by `p⁻¹`), so the same
//! tree serves every hypothesis and nothing is rebuilt per pose.
//!
//! Deviation from Alg. 6/7, documented: Alg. 7 keeps the *smallest*
//! penetration over the points, which would let one far point hide a
//! penetrating one; we keep the *largest* (the deepest point), which is what
//! Alg. 6's test `d > −ρ` needs. Alg. 6's KNN_SEARCH with a fixed count is
//! replaced by a radius search that is provably complete: a point can only
//! satisfy `penetration > −ρ` inside the ρ-inflated link polyhedron, whose
//! circumscribed ball (radius [`LinkShape::query_radius`]) is what we ask the
//! tree for. That makes the tree result equal to brute force, point for point.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use crate::geometry::cloud_tree::QUERY_SLACK;
use crate::geometry::CloudTree;
use crate::grasp::planning::shapes::{ConvexPolyhedron, ShapeError, DEFAULT_PRISM_SIDES};
use crate::mujoco::{Data, MjResult, Model, ObjKind};

/// Default safety radius ρ around each cloud point (m). Golem's rim grasps
/// need the thumb a few millimetres from the surface; 5 mm keeps planned
/// paths off the measured surface by more than typical depth noise.
pub const DEFAULT_SAFETY_RADIUS: f64 = 0.005;

/// Tunables of the point-cloud check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionParams {
    /// Safety radius ρ (m), ≥ 0: a configuration is rejected if some point's
    /// penetration exceeds −ρ (Alg. 6).
    pub safety_radius: f64,
    /// Sides of the prism approximating round geoms (≥ 3), see `shapes`.
    pub prism_sides: usize,
}

impl Default for CollisionParams {
    fn default() -> Self {
        CollisionParams {
            safety_radius: DEFAULT_SAFETY_RADIUS,
            prism_sides: DEFAULT_PRISM_SIDES,
        }
    }
}

/// One robot link bound `b_i`: a convex polyhedron in the frame of a MuJoCo
/// geom, with its ρ-inflated corners precomputed.
#[derive(Debug, Clone)]
pub struct LinkShape {
    /// MuJoCo geom id this bound was built from (pose source).
    pub geom: usize,
    pub shape: ConvexPolyhedron,
    inflated: Vec<Point3<f64>>,
    query_radius: f64,
}

impl LinkShape {
    /// A bound from a polyhedron, for safety radius `rho` (m).
    pub fn new(geom: usize, shape: ConvexPolyhedron, rho: f64) -> Self {
        let inflated = shape.inflated_vertices(rho);
        let query_radius =
            inflated.iter().map(|v| v.coords.norm()).fold(0.0, f64::max) + QUERY_SLACK;
        LinkShape {
            geom,
            shape,
            inflated,
            query_radius,
        }
    }

    /// Radius (m) of the ball around the geom origin that contains every
    /// point with penetration > −ρ.
    pub fn query_radius(&self) -> f64 {
        self.query_radius
    }
}

/// Bounds for the given geoms of `model` (types and sizes from the model).
pub fn link_shapes_from_model(
    model: &Model,
    geoms: &[usize],
    params: &CollisionParams,
) -> Result<Vec<LinkShape>, ShapeError> {
    geoms
        .iter()
        .map(|&g| {
            let t = *model.geom_type().get(g).ok_or(ShapeError::NoSuchGeom(g))?;
            let s = &model.geom_size()[3 * g..3 * g + 3];
            let poly =
                ConvexPolyhedron::from_mujoco_geom(g, t, [s[0], s[1], s[2]], params.prism_sides)?;
            Ok(LinkShape::new(g, poly, params.safety_radius))
        })
        .collect()
}

/// Penetrating points of one link, as counted by both the fast and the
/// brute-force check (for tests and diagnostics).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkContact {
    /// Points with penetration > −ρ.
    pub points: usize,
    /// Largest penetration among all points examined (m); −∞ if none examined.
    pub max_penetration: f64,
}

/// Point-cloud collision for a robot made of [`LinkShape`]s (Alg. 6–8).
#[derive(Debug, Clone)]
pub struct CloudCollision {
    cloud: Arc<CloudTree>,
    links: Vec<LinkShape>,
    rho: f64,
}

impl CloudCollision {
    pub fn new(cloud: Arc<CloudTree>, links: Vec<LinkShape>, params: &CollisionParams) -> Self {
        CloudCollision {
            cloud,
            links,
            rho: params.safety_radius,
        }
    }

    pub fn links(&self) -> &[LinkShape] {
        &self.links
    }

    pub fn cloud(&self) -> &Arc<CloudTree> {
        &self.cloud
    }

    /// Level 1: does the ρ-inflated link, posed by `obj_from_link`, overlap
    /// the cloud's bounding box (object frame)?
    fn overlaps_box(&self, link: &LinkShape, obj_from_link: &Isometry3<f64>) -> bool {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for v in &link.inflated {
            let w = obj_from_link * v;
            lo = lo.inf(&w.coords);
            hi = hi.sup(&w.coords);
        }
        let (clo, chi) = self.cloud.aabb();
        (0..3).all(|k| lo[k] <= chi[k] + QUERY_SLACK && hi[k] >= clo[k] - QUERY_SLACK)
    }

    /// Alg. 6 CHECK_COLLISION: true if any link (world poses `link_poses`, one
    /// per link, same order) has a cloud point (object at `object_pose`) with
    /// penetration > −ρ. Stops at the first such point.
    pub fn collides(&self, link_poses: &[Isometry3<f64>], object_pose: &Isometry3<f64>) -> bool {
        self.first_colliding_link(link_poses, object_pose).is_some()
    }

    /// [`Self::collides`], naming the link: the index (in [`Self::links`]'
    /// order) of the first link with a cloud point within ρ.
    pub fn first_colliding_link(
        &self,
        link_poses: &[Isometry3<f64>],
        object_pose: &Isometry3<f64>,
    ) -> Option<usize> {
        let obj_inv = object_pose.inverse();
        for (k, (link, pose)) in self.links.iter().zip(link_poses).enumerate() {
            let obj_from_link = obj_inv * pose;
            // level 1: bounding boxes
            if !self.overlaps_box(link, &obj_from_link) {
                continue;
            }
            // level 2: the link origin in the object frame queries the one tree
            let centre = Point3::from(obj_from_link.translation.vector);
            let link_from_obj = obj_from_link.inverse();
            for i in self.cloud.within(&centre, link.query_radius) {
                // Alg. 7/8: penetration of the point in the link frame
                let p = link_from_obj * self.cloud.points()[i];
                if link.shape.penetration(&p) > -self.rho {
                    return Some(k);
                }
            }
        }
        None
    }

    /// Per-link counts of penetrating points, through the 2-level structure.
    pub fn link_contacts(
        &self,
        link_poses: &[Isometry3<f64>],
        object_pose: &Isometry3<f64>,
    ) -> Vec<LinkContact> {
        let obj_inv = object_pose.inverse();
        self.links
            .iter()
            .zip(link_poses)
            .map(|(link, pose)| {
                let obj_from_link = obj_inv * pose;
                if !self.overlaps_box(link, &obj_from_link) {
                    return self.tally(link, &obj_from_link, std::iter::empty());
                }
                let centre = Point3::from(obj_from_link.translation.vector);
                let near = self.cloud.within(&centre, link.query_radius);
                let pts = self.cloud.points();
                self.tally(link, &obj_from_link, near.iter().map(|&i| &pts[i]))
            })
            .collect()
    }

    /// The contact of `link` (at `obj_from_link`, object frame) with `points`
    /// (object frame): how many lie within ρ of it, and the deepest penetration.
    fn tally<'p>(
        &self,
        link: &LinkShape,
        obj_from_link: &Isometry3<f64>,
        points: impl Iterator<Item = &'p Point3<f64>>,
    ) -> LinkContact {
        let link_from_obj = obj_from_link.inverse();
        let mut c = LinkContact {
            points: 0,
            max_penetration: f64::NEG_INFINITY,
        };
        for p in points {
            let d = link.shape.penetration(&(link_from_obj * p));
            c.max_penetration = c.max_penetration.max(d);
            if d > -self.rho {
                c.points += 1;
            }
        }
        c
    }

    /// Reference check: every point × every face of every link, no box, no tree.
    pub fn link_contacts_brute_force(
        &self,
        link_poses: &[Isometry3<f64>],
        object_pose: &Isometry3<f64>,
    ) -> Vec<LinkContact> {
        let obj_inv = object_pose.inverse();
        self.links
            .iter()
            .zip(link_poses)
            .map(|(link, pose)| self.tally(link, &(obj_inv * pose), self.cloud.points().iter()))
            .collect()
    }

    /// Brute-force version of [`Self::collides`].
    pub fn collides_brute_force(
        &self,
        link_poses: &[Isometry3<f64>],
        object_pose: &Isometry3<f64>,
    ) -> bool {
        self.link_contacts_brute_force(link_poses, object_pose)
            .iter()
            .any(|c| c.points > 0)
    }
}

/// A robot inside a MuJoCo model: the planning joints (hinge or slide, in
/// configuration order), the geoms that form its links, and a scratch `Data`.
#[derive(Clone)]
pub struct MujocoRobot {
    data: Data,
    qpos_adr: Vec<usize>,
    ranges: Vec<(f64, f64)>,
    geoms: Vec<usize>,
    is_robot_geom: Vec<bool>,
    ignored: Vec<bool>,
    /// (qpos address of a follower joint, configuration index of its leader):
    /// joints coupled 1:1 by an equality constraint, which acts only in the
    /// dynamics, so planning copies the leader's value (e.g. distal = middle).
    coupled: Vec<(usize, usize)>,
}

impl MujocoRobot {
    /// `joints`: joint ids, one per configuration coordinate; the robot's
    /// geoms are all geoms of bodies in the subtree of `root_body`.
    pub fn new(model: Arc<Model>, joints: &[usize], root_body: usize) -> MjResult<Self> {
        let nb = model.nbody();
        if root_body >= nb || joints.iter().any(|&j| j >= model.njnt()) {
            return Err(crate::mujoco::MjError::InvalidArgument(format!(
                "root body {root_body} or a joint in {joints:?} is out of range"
            )));
        }
        let parent = model.body_parentid();
        let in_subtree = |mut b: usize| loop {
            if b == root_body {
                return true;
            }
            if b == 0 {
                return false;
            }
            b = parent[b] as usize;
        };
        let gb = model.geom_bodyid();
        let geoms: Vec<usize> = (0..model.ngeom())
            .filter(|&g| in_subtree(gb[g] as usize))
            .collect();
        let mut is_robot_geom = vec![false; model.ngeom()];
        for &g in &geoms {
            is_robot_geom[g] = true;
        }
        let qpos_adr = joints
            .iter()
            .map(|&j| model.jnt_qposadr()[j] as usize)
            .collect();
        let r = model.jnt_range();
        let lim = model.jnt_limited();
        let ranges = joints
            .iter()
            .map(|&j| {
                if lim[j] != 0 {
                    (r[2 * j], r[2 * j + 1])
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect();
        let ignored = vec![false; model.ngeom()];
        Ok(MujocoRobot {
            data: Data::new(model)?,
            qpos_adr,
            ranges,
            geoms,
            is_robot_geom,
            ignored,
            coupled: Vec::new(),
        })
    }

    /// Joint `follower` (not a planning joint) takes the value of planning
    /// coordinate `leader` whenever a configuration is written.
    pub fn couple(&mut self, follower: usize, leader: usize) -> MjResult<()> {
        let m = self.data.model().clone();
        if follower >= m.njnt() || leader >= self.qpos_adr.len() {
            return Err(crate::mujoco::MjError::InvalidArgument(format!(
                "coupling joint {follower} to coordinate {leader}: out of range"
            )));
        }
        self.coupled
            .push((m.jnt_qposadr()[follower] as usize, leader));
        Ok(())
    }

    /// The scratch state, e.g. to park non-planning bodies somewhere harmless
    /// (configurations only ever overwrite the planning and coupled joints).
    pub fn data_mut(&mut self) -> &mut Data {
        &mut self.data
    }

    /// Geoms (e.g. the ground-truth object in simulation) whose contacts with
    /// the robot the MuJoCo check must ignore.
    pub fn ignore_geoms(&mut self, geoms: &[usize]) {
        for &g in geoms {
            if let Some(x) = self.ignored.get_mut(g) {
                *x = true;
            }
        }
    }

    /// Joint ranges (lo, hi) of the planning joints; ±π for unlimited joints.
    pub fn ranges(&self) -> &[(f64, f64)] {
        &self.ranges
    }

    /// The robot's geoms (link bounds are built from these).
    pub fn geoms(&self) -> &[usize] {
        &self.geoms
    }

    pub fn data(&self) -> &Data {
        &self.data
    }

    fn write(&mut self, q: &[f64]) -> MjResult<()> {
        if q.len() != self.qpos_adr.len() || q.iter().any(|v| !v.is_finite()) {
            return Err(crate::mujoco::MjError::InvalidArgument(format!(
                "configuration of length {} (need {}, finite)",
                q.len(),
                self.qpos_adr.len()
            )));
        }
        let qpos = self.data.qpos_mut();
        for (&a, &v) in self.qpos_adr.iter().zip(q) {
            qpos[a] = v;
        }
        for &(a, l) in &self.coupled {
            qpos[a] = q[l];
        }
        Ok(())
    }

    /// Sets the configuration and runs kinematics (poses only).
    pub fn set_config(&mut self, q: &[f64]) -> MjResult<()> {
        self.write(q)?;
        self.data.kinematics()
    }

    /// World poses of the robot geoms, after `set_config`/`mujoco_collides`.
    pub fn geom_poses(&self) -> Vec<Isometry3<f64>> {
        self.geoms
            .iter()
            .map(|&g| {
                self.data
                    .geom_pose(g)
                    .unwrap_or_else(|_| Isometry3::identity())
            })
            .collect()
    }

    /// World pose of a site, after `set_config`.
    pub fn site_pose(&self, site: usize) -> MjResult<Isometry3<f64>> {
        self.data.site_pose(site)
    }

    /// MuJoCo's table and self-collision check at `q`: `mj_kinematics` +
    /// `mj_collision` (no constraint solve), then any
    /// penetrating contact (dist < 0) that involves a robot geom and no
    /// ignored geom. MuJoCo itself has already dropped parent–child and
    /// `<exclude>` pairs. Errors count as collisions.
    pub fn mujoco_collides(&mut self, q: &[f64]) -> bool {
        if self.write(q).is_err() || self.data.collision().is_err() {
            let _ = self.data.reset();
            return true;
        }
        self.data.contacts().iter().any(|c| {
            c.dist < 0.0
                && (self.is_robot_geom[c.geom1] || self.is_robot_geom[c.geom2])
                && !self.ignored[c.geom1]
                && !self.ignored[c.geom2]
        })
    }
}

impl MujocoRobot {
    /// The deepest penetrating contact [`Self::mujoco_collides`] counts at
    /// `q`: (robot geom, other geom, depth m); None if there is none.
    pub fn deepest_contact(&mut self, q: &[f64]) -> Option<(usize, usize, f64)> {
        if self.write(q).is_err() || self.data.collision().is_err() {
            let _ = self.data.reset();
            return None;
        }
        self.data
            .contacts()
            .iter()
            .filter(|c| {
                c.dist < 0.0
                    && (self.is_robot_geom[c.geom1] || self.is_robot_geom[c.geom2])
                    && !self.ignored[c.geom1]
                    && !self.ignored[c.geom2]
            })
            .map(|c| {
                let (r, o) = if self.is_robot_geom[c.geom1] {
                    (c.geom1, c.geom2)
                } else {
                    (c.geom2, c.geom1)
                };
                (r, o, -c.dist)
            })
            .max_by(|a, b| a.2.total_cmp(&b.2))
    }
}

/// Why a configuration is invalid, in numbers: the robot link that overlaps
/// most, what it overlaps and by how much.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlap {
    /// The robot geom's name.
    pub link: String,
    /// The other geom's name, or "the object" (its point cloud at the estimate).
    pub with: String,
    /// Penetration depth (m); for the object, negative when the link is
    /// outside it but inside the safety margin.
    pub depth_m: f64,
    /// The safety margin ρ of the check (m; object only).
    pub margin_m: f64,
}

impl std::fmt::Display for Overlap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.depth_m > 0.0 {
            write!(
                f,
                "{} penetrates {} by {:.1} mm",
                self.link,
                self.with,
                self.depth_m * 1e3
            )
        } else {
            write!(
                f,
                "{} is {:.1} mm from {}, inside the {:.1} mm safety margin",
                self.link,
                -self.depth_m * 1e3,
                self.with,
                self.margin_m * 1e3
            )
        }
    }
}

/// The validity checker of the real system: MuJoCo table/self collision plus
/// the point-cloud check against the object at its mean pose (§7.3.5: only
/// the mean pose is used for collision).
pub struct MujocoValidity {
    pub robot: MujocoRobot,
    /// Cloud check and the object pose it is done at (the mean/estimate).
    pub cloud: Option<(CloudCollision, Isometry3<f64>)>,
    checks: usize,
    /// Geom index of each `CloudCollision` link inside `robot.geoms()`.
    link_slots: Vec<usize>,
}

impl MujocoValidity {
    /// `cloud`'s links must be built from geoms of `robot` (any subset);
    /// a link on another geom is refused with [`ShapeError::NoSuchGeom`].
    pub fn new(
        robot: MujocoRobot,
        cloud: Option<(CloudCollision, Isometry3<f64>)>,
    ) -> Result<Self, ShapeError> {
        let mut link_slots = Vec::new();
        if let Some((c, _)) = &cloud {
            for l in c.links() {
                let slot = robot.geoms().iter().position(|&g| g == l.geom);
                link_slots.push(slot.ok_or(ShapeError::NoSuchGeom(l.geom))?);
            }
        }
        Ok(MujocoValidity {
            robot,
            cloud,
            checks: 0,
            link_slots,
        })
    }
}

impl MujocoValidity {
    /// The cloud check's link poses (world) at the robot's current
    /// configuration, in the check's link order.
    fn link_poses(&self) -> Vec<Isometry3<f64>> {
        let all = self.robot.geom_poses();
        self.link_slots.iter().map(|&s| all[s]).collect()
    }

    /// The cloud check at `q` against the object at each of `object_poses`
    /// instead of the check's own pose: per pose, the first link (index in
    /// [`CloudCollision::links`]) with a cloud point within ρ, if any. MuJoCo
    /// contacts are not looked at. None without a cloud check or when the
    /// kinematics fail.
    pub fn first_cloud_link(
        &mut self,
        q: &[f64],
        object_poses: &[Isometry3<f64>],
    ) -> Option<Vec<Option<usize>>> {
        self.robot.set_config(q).ok()?;
        let poses = self.link_poses();
        let (cc, _) = self.cloud.as_ref()?;
        Some(
            object_poses
                .iter()
                .map(|o| cc.first_colliding_link(&poses, o))
                .collect(),
        )
    }

    /// Every link with a cloud point within ρ at `q`, the object at `object_pose`
    /// (indices in [`CloudCollision::links`], ascending); None as
    /// [`Self::first_cloud_link`].
    pub fn cloud_links(&mut self, q: &[f64], object_pose: &Isometry3<f64>) -> Option<Vec<usize>> {
        self.robot.set_config(q).ok()?;
        let poses = self.link_poses();
        let (cc, _) = self.cloud.as_ref()?;
        let contacts = cc.link_contacts(&poses, object_pose);
        Some(
            (0..contacts.len())
                .filter(|&k| contacts[k].points > 0)
                .collect(),
        )
    }

    /// What makes `q` invalid: the deepest MuJoCo contact (table, self) or,
    /// without one, the link deepest in the object's cloud; None if `q` is
    /// valid (or its kinematics fail).
    pub fn overlap(&mut self, q: &[f64]) -> Option<Overlap> {
        let name = |robot: &MujocoRobot, g: usize| {
            robot
                .data()
                .model()
                .name(ObjKind::Geom, g)
                .map_or_else(|| format!("geom {g}"), String::from)
        };
        if let Some((r, o, depth)) = self.robot.deepest_contact(q) {
            return Some(Overlap {
                link: name(&self.robot, r),
                with: name(&self.robot, o),
                depth_m: depth,
                margin_m: 0.0,
            });
        }
        self.robot.set_config(q).ok()?;
        let poses = self.link_poses();
        let (cc, pose) = self.cloud.as_ref()?;
        let (k, c) = cc
            .link_contacts_brute_force(&poses, pose)
            .into_iter()
            .enumerate()
            .filter(|(_, c)| c.points > 0)
            .max_by(|a, b| a.1.max_penetration.total_cmp(&b.1.max_penetration))?;
        Some(Overlap {
            link: name(&self.robot, cc.links()[k].geom),
            with: "the object".to_string(),
            depth_m: c.max_penetration,
            margin_m: cc.rho,
        })
    }
}

impl crate::grasp::planning::space::ValidityChecker for MujocoValidity {
    fn valid(&mut self, q: &[f64]) -> bool {
        self.checks += 1;
        if self.robot.mujoco_collides(q) {
            return false;
        }
        if let Some((cc, pose)) = &self.cloud {
            if cc.collides(&self.link_poses(), pose) {
                return false;
            }
        }
        true
    }

    fn checks(&self) -> usize {
        self.checks
    }
}

/// Wrist and fingertip sites of a [`MujocoRobot`] as the cost's features,
/// and optionally each finger's link capsules as spheres.
#[derive(Clone)]
pub struct MujocoKinematics {
    pub robot: MujocoRobot,
    /// Site of the wrist (hand reference frame).
    pub wrist_site: usize,
    /// Fingertip sites; each site's z axis is the pad normal.
    pub tip_sites: Vec<usize>,
    /// The fingers' link capsules, sampled into
    /// [`crate::grasp::planning::space::Features::fingers`] (None = no
    /// finger spheres).
    pub finger_links: Option<FingerCapsules>,
}

/// Each finger's link capsules as `(geom id, radius, half-length)` (m), and
/// the largest spacing (m) of the spheres sampled along their axes
/// ([`crate::geometry::capsule_spheres`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FingerCapsules {
    pub fingers: [[(usize, f64, f64); 3]; 5],
    pub spacing: f64,
}

impl crate::grasp::planning::space::RobotFeatures for MujocoKinematics {
    fn features(&mut self, q: &[f64]) -> Option<crate::grasp::planning::space::Features> {
        self.robot.set_config(q).ok()?;
        let wrist = self.robot.site_pose(self.wrist_site).ok()?;
        let fingertips = self
            .tip_sites
            .iter()
            .map(|&s| self.robot.site_pose(s).ok())
            .collect::<Option<Vec<_>>>()?;
        let fingers = match &self.finger_links {
            Some(links) => crate::world::grasp_world::finger_link_spheres(
                self.robot.data(),
                &links.fingers,
                links.spacing,
            )
            .ok()?
            .into(),
            None => Vec::new(),
        };
        Some(crate::grasp::planning::space::Features {
            wrist,
            fingertips,
            fingers,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every tree query against brute force, on random data and on the flat
    /// grid with duplicates that kiddo's immutable tree cannot take directly.
    #[test]
    fn tree_queries_match_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let random: Vec<Point3<f64>> = (0..2000)
            .map(|_| Point3::from(Vector3::from_fn(|_, _| rng.gen_range(-0.2..0.2))))
            .collect();
        let mut grid = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                grid.push(Point3::new(i as f64 * 0.01, j as f64 * 0.01, 0.0));
            }
        }
        grid.extend(grid.clone()); // exact duplicates
        for cloud in [random, grid] {
            let t = CloudTree::new(&cloud, &[]).unwrap();
            for _ in 0..200 {
                let q = Point3::from(Vector3::from_fn(|_, _| rng.gen_range(-0.25..0.45)));
                let r = rng.gen_range(0.0..0.1);
                let mut got = t.within(&q, r);
                got.sort_unstable();
                let want: Vec<usize> = (0..t.points().len())
                    .filter(|&i| (t.points()[i] - q).norm() <= r)
                    .collect();
                // boundary points may differ by rounding only
                for i in got.iter().filter(|i| !want.contains(i)) {
                    assert!(((t.points()[*i] - q).norm() - r).abs() < 1e-12);
                }
                for i in want.iter().filter(|i| !got.contains(i)) {
                    assert!(((t.points()[*i] - q).norm() - r).abs() < 1e-12);
                }
                let (i, d) = t.nearest(&q);
                let best = t
                    .points()
                    .iter()
                    .map(|p| (p - q).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    (d - best).abs() < 1e-12 && ((t.points()[i] - q).norm() - best).abs() < 1e-12
                );
            }
        }
        assert!(CloudTree::new(&[], &[]).is_none());
        assert!(CloudTree::new(&[Point3::origin()], &[Vector3::z(), Vector3::x()]).is_none());
    }
}
