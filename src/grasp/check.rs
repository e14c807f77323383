//! The object checker behind `spamplan object check`: what a new object and
//! its grasp file need before a sweep, measured in the composed grasp world.
//!
//! * **Placements.** The bench drops objects anywhere in the placement region
//!   with any heading (§7.4.2). The check drops the object at the region's
//!   centre, corners and edge midpoints, each at four headings, and asks, at
//!   each: does the robot's home pose touch the object (the planner's start
//!   must be free), and does the arm reach the target grasp (the IK of the
//!   grasp's wrist pose, as the planner's goal)?
//! * **The target grasp** at the central placement, heading 0, by the
//!   planner's link bounds (Alg. 6–8) against the object's model cloud:
//!   every link's clearance with the hand in its pre-grasp shape at the
//!   approach start (the grasp file's wrist offset; the planner needs ≥ ρ =
//!   5 mm there) and at the target wrist pose (x_open; the guarded approach
//!   needs ≥ ρ_term = −2 mm, the fingers 2–4 mm off the surface by design);
//!   then the links MuJoCo finds in contact with the object once the fingers
//!   are set to the grasp's joints, and each fingertip's distance from the
//!   model surface there.
//! * **Size against the hand.** The model cloud's extent (object frame) next
//!   to the pre-grasp hand's opening, thumb tip to each finger tip.

use anyhow::{Context as _, Result};
use nalgebra::{Isometry3, Point3};

use crate::grasp::planning::collision::{link_shapes_from_model, CollisionParams, LinkShape};
use crate::grasp::planning::ik::IkOptions;
use crate::grasp::planning::planner::arm_ik;
use crate::grasp::planning::problem::PlannerParams;
use crate::mujoco::{Data, ObjKind};
use crate::perception::model::ObjectModel;
use crate::world::joints::{ARM_READY, FINGERS};
use crate::world::object::GraspSpec;
use crate::world::GraspWorld;

/// Headings of every checked placement (degrees).
pub const HEADINGS_DEG: [f64; 4] = [0.0, 90.0, 180.0, 270.0];

/// One checked placement.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// Object origin on the table (m, world) and heading (degrees).
    pub x: f64,
    pub y: f64,
    pub heading_deg: f64,
    /// The deepest robot–object contact with the robot at home (m, > 0 =
    /// penetration); None when the home pose touches nothing.
    pub home_contact: Option<f64>,
    /// The arm reaches the target grasp's wrist pose.
    pub reachable: bool,
}

/// A robot link's distance from the object.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// The link's geom name (or `geom N`).
    pub link: String,
    /// Smallest signed distance of a model-cloud point from the link's bound
    /// (m; negative = inside the bound).
    pub clearance: f64,
}

/// Everything the check measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectCheck {
    pub name: String,
    /// The model cloud's extent along the object's x, y, z (m).
    pub extent: [f64; 3],
    /// Pre-grasp hand: distance from the thumb tip to the index, middle, ring
    /// and little finger tips (m).
    pub opening: [f64; 4],
    pub placements: Vec<Placement>,
    /// At the approach start with the pre-grasp hand (central placement),
    /// nearest first; empty when unreachable there.
    pub approach_clearances: Vec<Clearance>,
    /// The planner's safety radius ρ (m): the approach start needs at least it.
    pub safety_radius: f64,
    /// At the target wrist pose with the pre-grasp hand (x_open), nearest
    /// first; empty when the grasp is unreachable there.
    pub clearances: Vec<Clearance>,
    /// ρ_term (m): the open hand at the target needs at least it.
    pub terminal_radius: f64,
    /// Links in contact with the object with the fingers at the grasp's
    /// joints, and each one's deepest penetration (m, > 0 = inside).
    pub closed_contacts: Vec<Clearance>,
    /// Fingertip sites' distance from the model surface at the grasp (m),
    /// order of [`FINGERS`].
    pub fingertip_gaps: [f64; 5],
    /// The hand at the target grasp, for a picture; None when unreachable.
    pub scene: Option<HandScene>,
}

/// The central placement's object and the hand at the target grasp, in
/// world coordinates (m): what `object check`'s picture draws.
#[derive(Debug, Clone, PartialEq)]
pub struct HandScene {
    /// The model cloud at the central placement.
    pub object: Vec<Point3<f64>>,
    /// Every robot link's bound corners with the pre-grasp hand at the
    /// target wrist pose (x_open), and the link's clearance (m).
    pub open: Vec<(Clearance, Vec<Point3<f64>>)>,
    /// The same links with the fingers at the grasp's joints.
    pub closed: Vec<Vec<Point3<f64>>>,
}

impl ObjectCheck {
    /// What must be fixed before a sweep can succeed, one sentence each.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let n = self.placements.len();
        let home: Vec<&Placement> = self
            .placements
            .iter()
            .filter(|p| p.home_contact.is_some())
            .collect();
        if !home.is_empty() {
            out.push(format!(
                "the robot's home pose touches the object in {}/{n} placements (deepest {:.1} mm): the planner's start is in collision there; the object is too tall or too wide for the table region",
                home.len(),
                home.iter().filter_map(|p| p.home_contact).fold(0.0, f64::max) * 1e3
            ));
        }
        let unreachable = self.placements.iter().filter(|p| !p.reachable).count();
        if unreachable > 0 {
            out.push(format!(
                "the arm cannot reach the target grasp in {unreachable}/{n} placements: move the wrist closer to the object or turn it so the hand approaches from above or the side facing the robot"
            ));
        }
        if let Some(c) = self.approach_clearances.first() {
            if c.clearance < self.safety_radius {
                out.push(format!(
                    "at the approach start (the grasp file's wrist offset) {} is {:.1} mm from the object (the planner needs ≥ {:.1} mm): lengthen the pre-grasp offset or open the pre-grasp hand",
                    c.link,
                    c.clearance * 1e3,
                    self.safety_radius * 1e3
                ));
            }
        }
        if let Some(c) = self.clearances.first() {
            if c.clearance < self.terminal_radius {
                out.push(format!(
                    "at the target grasp with the hand open, {} is {:.1} mm inside the object (the guarded approach allows {:.1} mm): move the wrist away from the object or open the pre-grasp hand",
                    c.link,
                    -c.clearance * 1e3,
                    -self.terminal_radius * 1e3
                ));
            }
        }
        if !self.clearances.is_empty() && self.closed_contacts.is_empty() {
            out.push(
                "with the fingers at the grasp's joints no link touches the object: the grasp closes on air; close the fingers further or move the wrist nearer".into(),
            );
        }
        out
    }
}

/// Checks `m`'s object and grasp file in its robot world with the planner's
/// `params` (module doc).
pub fn check_object(m: &ObjectModel, params: &PlannerParams) -> Result<ObjectCheck> {
    check_grasp(m, &m.spec.grasp, params)
}

/// [`check_object`] for the target grasp `grasp` in place of the grasp file's.
pub fn check_grasp(
    m: &ObjectModel,
    grasp: &GraspSpec,
    params: &PlannerParams,
) -> Result<ObjectCheck> {
    let world = &m.world;
    let ik = &params.ik;
    let mut placements = Vec::new();
    let r = world.region;
    let xs = [r.x.0, 0.5 * (r.x.0 + r.x.1), r.x.1];
    let ys = [r.y.0, 0.5 * (r.y.0 + r.y.1), r.y.1];
    let mut data = world.new_data()?;
    for &x in &xs {
        for &y in &ys {
            for &h in &HEADINGS_DEG {
                world.reset(&mut data)?;
                let pose = world.place_at(&mut data, x, y, h.to_radians())?;
                data.forward()?;
                let home_contact = deepest(world.robot_object_contacts(&data)?);
                let wrist = pose * grasp.wrist_pose();
                placements.push(Placement {
                    x,
                    y,
                    heading_deg: h,
                    home_contact,
                    reachable: arm_ik(world, &wrist, &ARM_READY, ik).is_some(),
                });
            }
        }
    }
    world.reset(&mut data)?;
    let pose = world.place_at(&mut data, xs[1], ys[1], 0.0)?;
    let links = robot_links(world)?;
    let approach = grasp.pregrasp_wrist_pose();
    let approach_clearances = match arm_ik(world, &(pose * approach), &ARM_READY, ik) {
        Some(arm) => {
            world.set_arm(&mut data, &arm)?;
            world.set_hand(&mut data, &grasp.pregrasp.joints.to_array())?;
            data.forward()?;
            link_clearances(world, &links, &data, &m.model.points, &pose)?
        }
        None => Vec::new(),
    };
    let at_grasp = at_target(m, grasp, &links, &mut data, &pose, ik)?;
    let (clearances, closed_contacts, fingertip_gaps, scene) = match at_grasp {
        Some((c, closed, gaps, scene)) => (c, closed, gaps, Some(scene)),
        None => (Vec::new(), Vec::new(), [f64::NAN; 5], None),
    };
    Ok(ObjectCheck {
        name: m.spec.name.clone(),
        extent: extent(&m.model.points),
        opening: opening(world, &mut data, grasp)?,
        placements,
        approach_clearances,
        safety_radius: params.collision.safety_radius,
        clearances,
        terminal_radius: params.terminal_safety_radius,
        closed_contacts,
        fingertip_gaps,
        scene,
    })
}

/// The deepest penetration among `contacts` (m, > 0), None if none penetrates.
fn deepest(contacts: Vec<crate::mujoco::Contact>) -> Option<f64> {
    contacts
        .iter()
        .filter(|c| c.dist < 0.0)
        .map(|c| -c.dist)
        .fold(None, |a: Option<f64>, d| Some(a.map_or(d, |a| a.max(d))))
}

type AtTarget = (Vec<Clearance>, Vec<Clearance>, [f64; 5], HandScene);

/// Clearances with the hand open, contacts and fingertip gaps with the hand
/// at the grasp, the object at `pose`; None when the grasp is unreachable.
fn at_target(
    m: &ObjectModel,
    grasp: &GraspSpec,
    links: &[LinkShape],
    data: &mut Data,
    pose: &Isometry3<f64>,
    ik: &IkOptions,
) -> Result<Option<AtTarget>> {
    let world = &m.world;
    let Some(arm) = arm_ik(world, &(pose * grasp.wrist_pose()), &ARM_READY, ik) else {
        return Ok(None);
    };
    world.set_arm(data, &arm)?;
    world.set_hand(data, &grasp.pregrasp.joints.to_array())?;
    data.forward()?;
    let clearances = link_clearances(world, links, data, &m.model.points, pose)?;
    let open = links
        .iter()
        .map(|l| {
            let name = geom_name(world, l.geom);
            let c = clearances.iter().find(|c| c.link == name).cloned();
            Ok((
                c.unwrap_or(Clearance {
                    link: name,
                    clearance: f64::INFINITY,
                }),
                link_corners(l, data)?,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    world.set_hand(data, &grasp.grasp.joints.to_array())?;
    data.forward()?;
    let closed_links = links
        .iter()
        .map(|l| link_corners(l, data))
        .collect::<Result<Vec<_>>>()?;
    let mut closed: Vec<Clearance> = Vec::new();
    for c in world.robot_object_contacts(data)? {
        let g = if world.object_geoms.contains(&c.geom1) {
            c.geom2
        } else {
            c.geom1
        };
        let link = geom_name(world, g);
        let depth = -c.dist;
        match closed.iter_mut().find(|x| x.link == link) {
            Some(x) => x.clearance = x.clearance.max(depth),
            None => closed.push(Clearance {
                link,
                clearance: depth,
            }),
        }
    }
    let tips = world.fingertip_poses(data)?;
    let inv = pose.inverse();
    let gaps = tips.map(|t| {
        m.cloud
            .nearest(&(inv * Point3::from(t.translation.vector)))
            .1
    });
    let scene = HandScene {
        object: m.model.points.iter().map(|p| pose * p).collect(),
        open,
        closed: closed_links,
    };
    Ok(Some((clearances, closed, gaps, scene)))
}

/// The corners of `link`'s bound posed by `data` (world).
fn link_corners(link: &LinkShape, data: &Data) -> Result<Vec<Point3<f64>>> {
    let pose = data.geom_pose(link.geom)?;
    Ok(link.shape.vertices().iter().map(|v| pose * v).collect())
}

/// The planner's convex bound of every robot link of `world` (built once
/// per world: [`link_clearances`] poses them).
pub fn robot_links(world: &GraspWorld) -> Result<Vec<LinkShape>> {
    link_shapes_from_model(
        &world.model,
        &world.robot()?.robot_geoms,
        &CollisionParams::default(),
    )
    .context("a robot geom has no convex bound")
}

/// Every link's clearance (bounds `links`, posed by `data`) from the cloud
/// `points` (object frame) of the object at `pose`, nearest first.
pub fn link_clearances(
    world: &GraspWorld,
    links: &[LinkShape],
    data: &Data,
    points: &[Point3<f64>],
    pose: &Isometry3<f64>,
) -> Result<Vec<Clearance>> {
    let mut out = Vec::with_capacity(links.len());
    for s in links {
        let link_from_object = data.geom_pose(s.geom)?.inverse() * pose;
        let clearance = points
            .iter()
            .map(|p| s.shape.signed_distance(&(link_from_object * p)))
            .fold(f64::INFINITY, f64::min);
        out.push(Clearance {
            link: geom_name(world, s.geom),
            clearance,
        });
    }
    out.sort_by(|a, b| a.clearance.total_cmp(&b.clearance));
    Ok(out)
}

fn geom_name(world: &GraspWorld, g: usize) -> String {
    world
        .model
        .name(ObjKind::Geom, g)
        .map_or_else(|| format!("geom {g}"), String::from)
}

/// Extent of `points` along each axis (m).
fn extent(points: &[Point3<f64>]) -> [f64; 3] {
    std::array::from_fn(|k| {
        let (lo, hi) = points
            .iter()
            .map(|p| p[k])
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
        (hi - lo).max(0.0)
    })
}

/// Thumb tip to each other finger tip with the hand in its pre-grasp shape (m).
fn opening(world: &GraspWorld, data: &mut Data, grasp: &GraspSpec) -> Result<[f64; 4]> {
    world.set_hand(data, &grasp.pregrasp.joints.to_array())?;
    data.forward()?;
    let tips = world.fingertip_poses(data)?;
    debug_assert_eq!(FINGERS[0], "thumb");
    let t = tips[0].translation.vector;
    Ok(std::array::from_fn(|i| {
        (tips[i + 1].translation.vector - t).norm()
    }))
}
