//! Discrete symmetries of an object's geometry (simulation only: they read
//! the MJCF geoms): the proper rotations that map the object onto itself,
//! e.g. a box's 180° turns about its three axes. An estimate that differs
//! from the truth by such a turn is the same physical pose, so pose errors
//! are taken modulo them ([`pose_error_modulo`]), as they are modulo the spin
//! of a solid of revolution ([`super::truth::symmetry_axis`]).

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::geometry::PoseError;
use crate::mujoco::{quat_from_mj, Model};
use crate::perception::truth::{
    symmetric_pose_error, GEOM_BOX, GEOM_CAPSULE, GEOM_CYLINDER, GEOM_ELLIPSOID, GEOM_SPHERE,
};

/// Position (m) and size (m) agreement for two geoms to be the same, and
/// the tolerance on rotation-matrix entries: 20 µm, so that a ring of geoms
/// whose positions an MJCF file states to 5 decimals (e.g. the bowl's walls
/// at 30° steps, each rounded by up to 5 µm) still maps onto itself.
const TOL: f64 = 2e-5;

/// Largest n of the n-fold turns about the object's vertical axis that are
/// tried besides the multiples of 90° (a ring of 12 walls 30° apart).
const MAX_FOLD: usize = 12;

/// One geom in the object's body frame.
struct Geom {
    kind: i32,
    size: Vector3<f64>,
    pos: Vector3<f64>,
    rot: Matrix3<f64>,
}

fn geoms_of(model: &Model, geoms: &[usize]) -> Vec<Geom> {
    geoms
        .iter()
        .map(|&g| Geom {
            kind: model.geom_type()[g],
            size: Vector3::from_column_slice(&model.geom_size()[3 * g..3 * g + 3]),
            pos: Vector3::from_column_slice(&model.geom_pos()[3 * g..3 * g + 3]),
            rot: quat_from_mj(&model.geom_quat()[4 * g..4 * g + 4])
                .to_rotation_matrix()
                .into_inner(),
        })
        .collect()
}

/// The 24 proper rotations that map the coordinate axes onto themselves
/// (signed permutation matrices of determinant +1), identity first.
fn axis_rotations() -> Vec<Matrix3<f64>> {
    let perms = [
        [0, 1, 2],
        [0, 2, 1],
        [1, 0, 2],
        [1, 2, 0],
        [2, 0, 1],
        [2, 1, 0],
    ];
    let mut out = Vec::new();
    for p in perms {
        for signs in 0..8 {
            let mut m = Matrix3::zeros();
            for (row, &col) in p.iter().enumerate() {
                m[(row, col)] = if signs & (1 << row) == 0 { 1.0 } else { -1.0 };
            }
            if m.determinant() > 0.0 {
                out.push(m);
            }
        }
    }
    out
}

/// Whether geom `b` is geom `a` after the rotation `r` about `centre`: same
/// type and size at the same place, oriented alike up to the primitive's own
/// symmetry (any for a sphere; the axis up to sign for a cylinder or capsule;
/// an axis permutation that keeps the half-sizes for a box or ellipsoid).
fn maps_onto(a: &Geom, b: &Geom, r: &Matrix3<f64>, centre: &Vector3<f64>) -> bool {
    if a.kind != b.kind || (a.size - b.size).amax() > TOL {
        return false;
    }
    let pos = centre + r * (a.pos - centre);
    if (pos - b.pos).amax() > TOL {
        return false;
    }
    // a's frame after the rotation, seen from b's frame
    let rel = b.rot.transpose() * r * a.rot;
    match a.kind {
        GEOM_SPHERE => true,
        GEOM_CYLINDER | GEOM_CAPSULE => rel[(2, 2)].abs() > 1.0 - TOL,
        GEOM_BOX | GEOM_ELLIPSOID => {
            let signed_permutation = rel
                .iter()
                .all(|v| v.abs() < TOL || (v.abs() - 1.0).abs() < TOL);
            signed_permutation && (rel.abs() * a.size - a.size).amax() < TOL
        }
        _ => (rel - Matrix3::identity()).amax() < TOL,
    }
}

/// The candidate turns: the 24 axis rotations, then the turns by 360°·k/n
/// about the object-frame z axis for n up to [`MAX_FOLD`] that are not among
/// them (each once).
fn candidate_rotations() -> Vec<Matrix3<f64>> {
    let mut out = axis_rotations();
    for n in 3..=MAX_FOLD {
        for k in 1..n {
            let angle = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let r = Rotation3::from_axis_angle(&Vector3::z_axis(), angle).into_inner();
            if out.iter().all(|m| (m - r).amax() > 1e-9) {
                out.push(r);
            }
        }
    }
    out
}

/// The object's discrete symmetries other than the identity, as object-frame
/// isometries S with geometry(S·x) = geometry(x): rotations by multiples of
/// 90° about the object-frame axes, and by 360°/n (n ≤ `MAX_FOLD`) about
/// its vertical axis, through the centre of the geoms' positions, that map
/// every geom onto a geom of the same shape. Empty when
/// `geoms` is empty or the geometry has none (the shipped jug, stapler and
/// spray bottle, whose handle, hinge or nozzle breaks every turn).
pub fn discrete_symmetries(model: &Model, geoms: &[usize]) -> Vec<Isometry3<f64>> {
    let gs = geoms_of(model, geoms);
    if gs.is_empty() {
        return Vec::new();
    }
    let centre = gs.iter().map(|g| g.pos).sum::<Vector3<f64>>() / gs.len() as f64;
    candidate_rotations()
        .into_iter()
        .skip(1)
        .filter(|r| {
            gs.iter()
                .all(|a| gs.iter().any(|b| maps_onto(a, b, r, &centre)))
        })
        .map(|r| {
            let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
            let t = centre - rot * centre;
            Isometry3::from_parts(Translation3::from(t), rot)
        })
        .collect()
}

/// The pose error of `estimate` against `truth` modulo the object's
/// symmetries: the smallest over the identity and every `turns` S of the
/// error of `estimate · S` (itself modulo the revolution `axis` when given),
/// smallest by `trans / 1 cm + rot_deg / 1°`.
pub fn pose_error_modulo(
    estimate: &Isometry3<f64>,
    truth: &Isometry3<f64>,
    axis: Option<&Unit<Vector3<f64>>>,
    turns: &[Isometry3<f64>],
) -> PoseError {
    let score = |e: &PoseError| e.trans * 100.0 + e.rot_deg;
    let mut best = symmetric_pose_error(estimate, truth, axis);
    for s in turns {
        let e = symmetric_pose_error(&(estimate * s), truth, axis);
        if score(&e) < score(&best) {
            best = e;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn object(geoms: &str) -> (Model, Vec<usize>) {
        let xml = format!(
            "<mujoco><compiler angle=\"radian\"/><worldbody><body name=\"obj\"><freejoint/>{geoms}</body></worldbody></mujoco>"
        );
        let m = Model::from_xml_str(&xml, "symmetry_test").unwrap();
        let n = m.geom_type().len();
        (m, (0..n).collect())
    }

    #[test]
    fn a_box_has_the_three_half_turns_and_a_box_turned_by_one_scores_zero() {
        // 6 × 10 × 18 cm, base on the table: the object frame's origin at its base
        let (m, g) = object(r#"<geom type="box" size="0.03 0.05 0.09" pos="0 0 0.09"/>"#);
        let turns = discrete_symmetries(&m, &g);
        assert_eq!(turns.len(), 3, "{turns:?}");
        let truth = Isometry3::translation(0.5, 0.1, 0.0)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4);
        let yaw180 =
            truth * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
        let raw = PoseError::between(&yaw180, &truth);
        assert!((raw.rot_deg - 180.0).abs() < 1e-9);
        let e = pose_error_modulo(&yaw180, &truth, None, &turns);
        assert!(e.trans < 1e-12 && e.rot_deg < 1e-6, "{e:?}");
        // a quarter turn is not a symmetry of a 6 × 10 cm footprint
        let yaw90 = truth
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
        assert!(pose_error_modulo(&yaw90, &truth, None, &turns).rot_deg > 89.0);
        // upside down about the box's centre is the same box
        let flip = turns
            .iter()
            .find(|s| (s.rotation * Vector3::z()).z < -0.5)
            .expect("a half turn about x or y");
        assert!((flip * Point3::new(0.0, 0.0, 0.18) - Point3::origin()).norm() < 1e-12);
    }

    #[test]
    fn a_square_box_has_quarter_turns_and_an_off_centre_handle_breaks_them_all() {
        let (m, g) = object(r#"<geom type="box" size="0.04 0.04 0.09" pos="0 0 0.09"/>"#);
        assert_eq!(
            discrete_symmetries(&m, &g).len(),
            7,
            "4 × 2 − 1: the square prism's group"
        );
        let (m, g) = object(
            r#"<geom type="box" size="0.04 0.04 0.09" pos="0 0 0.09"/>
               <geom type="capsule" size="0.01 0.03" pos="0.06 0 0.12"/>"#,
        );
        let turns = discrete_symmetries(&m, &g);
        assert!(turns.is_empty(), "{turns:?}");
    }

    #[test]
    fn the_bowls_ring_of_twelve_walls_has_its_eleven_turns_about_the_vertical() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf/objects/bowl.xml");
        // the object files state angles in radians, as the worlds that
        // include them declare
        let xml = std::fs::read_to_string(path).unwrap().replacen(
            "<mujoco>",
            r#"<mujoco><compiler angle="radian"/>"#,
            1,
        );
        let m = Model::from_xml_str(&xml, "bowl").unwrap();
        let g: Vec<usize> = (0..m.geom_type().len()).collect();
        let turns = discrete_symmetries(&m, &g);
        assert_eq!(turns.len(), 11, "{turns:?}");
        for s in &turns {
            let axis = s.rotation.axis().expect("a turn");
            assert!(axis.z.abs() > 1.0 - 1e-9, "about the vertical: {axis:?}");
            let deg = s.rotation.angle().to_degrees();
            assert!((deg / 30.0 - (deg / 30.0).round()).abs() < 1e-6, "{deg}°");
        }
        // A hexagonal ring of 6 boxes: 5 turns about z, and the half turns
        // about x and y (the other horizontal half turns are not tried); one
        // box less breaks every one of them.
        let wall = |k: usize| {
            let a = k as f64 * std::f64::consts::PI / 3.0;
            format!(
                r#"<geom type="box" size="0.003 0.02 0.03" pos="{:.5} {:.5} 0" euler="0 0 {:.5}"/>"#,
                0.05 * a.cos(),
                0.05 * a.sin(),
                a
            )
        };
        let ring: String = (0..6).map(wall).collect();
        let (m, g) = object(&ring);
        assert_eq!(discrete_symmetries(&m, &g).len(), 7);
        let (m, g) = object(&(0..5).map(wall).collect::<String>());
        let turns = discrete_symmetries(&m, &g);
        assert!(turns.is_empty(), "{turns:?}");
    }
}
