//! Ground-truth analyses of a perception trial (simulation only: they read the
//! object's MJCF geoms, which the estimator never sees).
//!
//! * [`symmetry_axis`] — is the object a solid of revolution about its z axis?
//! * [`symmetric_pose_error`] — pose error that ignores the spin about that axis.
//! * [`points_on_part`] — how many query points lie on given geoms (e.g. the
//!   jug's handle: "handle hidden", §7.5.1).
//! * [`yaw_modes`] — the belief's modes in yaw about the object's up axis.

use nalgebra::{Isometry3, Point3, Unit, UnitQuaternion, Vector3};

use crate::belief::particles::Belief;
use crate::geometry::rot_angle_dot;
use crate::geometry::PoseError;
use crate::mujoco::{quat_from_mj, Model};
use crate::perception::cloud::Cloud;

// MuJoCo 2.2.2 `mjtGeom` values.
pub(crate) const GEOM_SPHERE: i32 = 2;
pub(crate) const GEOM_CAPSULE: i32 = 3;
pub(crate) const GEOM_ELLIPSOID: i32 = 4;
pub(crate) const GEOM_CYLINDER: i32 = 5;
pub(crate) const GEOM_BOX: i32 = 6;

/// Off-axis offset (m) and axis misalignment (1 − cos) still counted as "on the axis".
const AXIS_TOL_POS: f64 = 1e-5;
const AXIS_TOL_DIR: f64 = 1e-9;

/// Pose of geom `g` in its body's frame.
fn geom_in_body(model: &Model, g: usize) -> Isometry3<f64> {
    let p = &model.geom_pos()[3 * g..3 * g + 3];
    let q = quat_from_mj(&model.geom_quat()[4 * g..4 * g + 4]);
    Isometry3::from_parts(Vector3::new(p[0], p[1], p[2]).into(), q)
}

/// Signed distance (m) from `p` (body frame of geom `g`) to the geom's surface,
/// negative inside. Exact for spheres, capsules, cylinders and boxes; other
/// types use the bounding sphere (`geom_rbound`), which overestimates nearness.
pub fn geom_distance(model: &Model, g: usize, p: &Point3<f64>) -> f64 {
    let q = geom_in_body(model, g).inverse() * p;
    let s = &model.geom_size()[3 * g..3 * g + 3];
    match model.geom_type()[g] {
        GEOM_SPHERE => q.coords.norm() - s[0],
        GEOM_CAPSULE => {
            let z = q.z.clamp(-s[1], s[1]);
            (q.coords - Vector3::new(0.0, 0.0, z)).norm() - s[0]
        }
        GEOM_CYLINDER => {
            let dr = q.x.hypot(q.y) - s[0];
            let dz = q.z.abs() - s[1];
            dr.max(0.0).hypot(dz.max(0.0)) + dr.max(dz).min(0.0)
        }
        GEOM_BOX => {
            let d = Vector3::new(q.x.abs() - s[0], q.y.abs() - s[1], q.z.abs() - s[2]);
            d.map(|v| v.max(0.0)).norm() + d.max().min(0.0)
        }
        _ => q.coords.norm() - model.geom_rbound()[g],
    }
}

/// The object-frame z axis if every geom in `geoms` is a solid of revolution
/// centred on it (spheres; cylinders, capsules and xy-round ellipsoids whose
/// axis is z) — e.g. the coke bottle. Such an object's yaw is unobservable, so
/// its rotational error is measured modulo spins about this axis.
pub fn symmetry_axis(model: &Model, geoms: &[usize]) -> Option<Unit<Vector3<f64>>> {
    let on_axis = |g: usize| {
        let pose = geom_in_body(model, g);
        let t = pose.translation.vector;
        let centred = t.x.hypot(t.y) < AXIS_TOL_POS;
        let aligned = (pose.rotation * Vector3::z()).z.abs() > 1.0 - AXIS_TOL_DIR;
        let s = &model.geom_size()[3 * g..3 * g + 3];
        centred
            && match model.geom_type()[g] {
                GEOM_SPHERE => true,
                GEOM_CYLINDER | GEOM_CAPSULE => aligned,
                GEOM_ELLIPSOID => aligned && (s[0] - s[1]).abs() < AXIS_TOL_POS,
                _ => false,
            }
    };
    (!geoms.is_empty() && geoms.iter().all(|&g| on_axis(g))).then(Vector3::z_axis)
}

/// Pose error of `estimate` w.r.t. `truth` (object → world). With a symmetry
/// `axis` (object frame) the rotational part is the smallest rotation over all
/// spins about the axis, which equals the angle between the axis as the two
/// poses place it: min_φ ∠(R_t⁻¹ R_e R_axis(φ)) = ∠(a, R_t⁻¹ R_e a). The
/// quaternion distance is then 1 − cos(θ/2) of that angle (the thesis's
/// measure, Fig. 7.8). Without an axis this is [`crate::geometry::PoseError::between`].
pub fn symmetric_pose_error(
    estimate: &Isometry3<f64>,
    truth: &Isometry3<f64>,
    axis: Option<&Unit<Vector3<f64>>>,
) -> PoseError {
    let mut e = PoseError::between(estimate, truth);
    if let Some(a) = axis {
        let ae = estimate.rotation * a.into_inner();
        let at = truth.rotation * a.into_inner();
        let theta = ae.dot(&at).clamp(-1.0, 1.0).acos();
        e.rot_deg = theta.to_degrees();
        e.quaternion = 1.0 - (0.5 * theta).cos();
    }
    e
}

/// Weighted mean angle (degrees) of the particles from `reference`, modulo
/// spins about `axis` when given (cf. [`Belief::spread`]'s `mean_angle_deg`).
pub fn symmetric_mean_angle(
    belief: &Belief,
    reference: &Isometry3<f64>,
    axis: Option<&Unit<Vector3<f64>>>,
) -> f64 {
    let sw: f64 = belief.particles.iter().map(|p| p.weight).sum();
    if sw <= 0.0 {
        return 0.0;
    }
    let a: f64 = belief
        .particles
        .iter()
        .map(|p| {
            let ang = match axis {
                Some(a) => {
                    let (x, y) = (p.pose.rotation * a.into_inner(), reference.rotation * **a);
                    x.dot(&y).clamp(-1.0, 1.0).acos()
                }
                None => rot_angle_dot(&p.pose.rotation, &reference.rotation),
            };
            p.weight * ang
        })
        .sum();
    (a / sw).to_degrees()
}

/// Query points (world frame) that lie on the geoms `part`: within `radius`
/// (m) of one of their surfaces and nearer (in |signed distance|) to it than
/// to any geom of `others`, all posed at the ground truth `truth` (body →
/// world). The nearest-geom test matters where parts touch: the jug's handle
/// capsules end inside its wall, so points on the wall next to a handle root
/// are within `radius` of the handle but nearer to the wall.
pub fn points_on_part(
    model: &Model,
    part: &[usize],
    others: &[usize],
    query: &Cloud,
    truth: &Isometry3<f64>,
    radius: f64,
) -> usize {
    let inv = truth.inverse();
    let nearest = |b: &Point3<f64>, gs: &[usize]| {
        gs.iter()
            .map(|&g| geom_distance(model, g, b).abs())
            .fold(f64::INFINITY, f64::min)
    };
    query
        .points
        .iter()
        .filter(|p| {
            let b = inv * *p;
            let d = nearest(&b, part);
            d <= radius && d < nearest(&b, others)
        })
        .count()
}

/// Weighted share of the particles whose yaw relative to `truth` (see
/// [`relative_yaw_deg`]) is more than `tol_deg` off: belief mass on wrong yaws.
pub fn yaw_mass_off(belief: &Belief, truth: &Isometry3<f64>, tol_deg: f64) -> f64 {
    let sw: f64 = belief.particles.iter().map(|p| p.weight).sum();
    let off: f64 = belief
        .particles
        .iter()
        .filter(|p| relative_yaw_deg(&p.pose.rotation, &truth.rotation).abs() > tol_deg)
        .map(|p| p.weight)
        .sum();
    if sw > 0.0 {
        off / sw
    } else {
        0.0
    }
}

/// Yaw (degrees, (−180, 180]) of `pose` relative to `truth` about the truth's
/// up axis (object z): the heading of the relative rotation's x axis.
pub fn relative_yaw_deg(pose: &UnitQuaternion<f64>, truth: &UnitQuaternion<f64>) -> f64 {
    let x = (truth.inverse() * pose) * Vector3::x();
    x.y.atan2(x.x).to_degrees()
}

/// Width of a yaw histogram bin (degrees).
pub const YAW_BIN_DEG: f64 = 10.0;

/// Modes of the belief in yaw relative to `truth`, as (yaw degrees, share of
/// the total weight within ±1 bin), heaviest first; a mode's yaw is the
/// weighted mean of its window's bin centres (±5°). Histogram of 10° bins,
/// circular; a mode is a bin that is a local maximum of the 3-bin window sums
/// and whose window holds at least `min_share` of the weight; of modes closer
/// than 4 bins (40°) only the heavier is kept. `weighted` = use the importance
/// weights (the belief proper) or count particles (the raw spread of the
/// model-fitting solutions, which the sharp weights can hide).
pub fn yaw_modes(
    belief: &Belief,
    truth: &Isometry3<f64>,
    weighted: bool,
    min_share: f64,
) -> Vec<(f64, f64)> {
    let n = (360.0 / YAW_BIN_DEG).round() as usize;
    let mut h = vec![0.0; n];
    for p in &belief.particles {
        let y = relative_yaw_deg(&p.pose.rotation, &truth.rotation) + 180.0;
        let b = ((y / YAW_BIN_DEG) as usize).min(n - 1);
        h[b] += if weighted { p.weight } else { 1.0 };
    }
    let total: f64 = h.iter().sum();
    if total <= 0.0 {
        return Vec::new();
    }
    let win: Vec<f64> = (0..n)
        .map(|i| (h[(i + n - 1) % n] + h[i] + h[(i + 1) % n]) / total)
        .collect();
    let mut modes: Vec<(usize, f64)> = (0..n)
        .filter(|&i| {
            win[i] >= min_share && win[i] >= win[(i + n - 1) % n] && win[i] > win[(i + 1) % n]
        })
        .map(|i| (i, win[i]))
        .collect();
    modes.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut kept: Vec<(usize, f64)> = Vec::new();
    for (i, w) in modes {
        let close = kept.iter().any(|&(j, _)| {
            let d = i.abs_diff(j);
            d.min(n - d) < 4
        });
        if !close {
            kept.push((i, w));
        }
    }
    // Locate each mode at the weight-averaged centre of its 3-bin window, so a
    // plateau's tie-break (its last bin) does not shift the reported yaw.
    let centre = |b: usize| (b as f64 + 0.5) * YAW_BIN_DEG - 180.0;
    kept.into_iter()
        .map(|(i, w)| {
            let (mut s, mut sw) = (0.0, 0.0);
            for off in [-1.0, 0.0, 1.0] {
                let b = (i as i64 + off as i64).rem_euclid(n as i64) as usize;
                s += h[b] * (centre(i) + off * YAW_BIN_DEG);
                sw += h[b];
            }
            let y = s / sw.max(f64::MIN_POSITIVE);
            // Back into (−180, 180].
            (y - 360.0 * ((y + 180.0) / 360.0).ceil() + 360.0, w)
        })
        .collect()
}
