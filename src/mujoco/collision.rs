//! A fix for MuJoCo 2.2.2's plane–cylinder collider on a cylinder standing
//! flat on a plane (installed once per process by `handlers::install`).
//!
//! The bug. `mjc_PlaneCylinder` finds the rim point deepest into the plane
//! from the component of the plane normal perpendicular to the cylinder
//! axis (`prjaxis·axis − normal`). For a cylinder standing exactly flat
//! that component is zero and MuJoCo takes its "disk parallel to plane"
//! branch (three rim points 120° apart), but only while its squared length
//! is below mjMINVAL² = 1e-30. A resting cylinder's orientation carries
//! ~1e-16 of rounding noise; once the noise grows past ~1e-15 the general
//! branch normalises that noise into a *random* direction, and the rim
//! "point" it then tests is off the cap's plane by up to ±radius. Measured
//! here (coke bottle, 33 mm radius, resting on the table plane): with
//! quaternion x-components 1e-15 … 1e-12 the collider returns no contact at
//! all (the bottle sank 15 mm through the table in 50 ms and was then
//! thrown 0.4 m by the recovering contacts, `examples/grasp_truth_lift`
//! seed 8); a tilt of 1e-10 gives the right three contacts again. With a
//! noise direction pointing the other way it would report a false
//! penetration of up to the radius.
//!
//! The fix. [`plane_cylinder`] replaces the table entry
//! `mjCOLLISIONFUNC[PLANE][CYLINDER]`. If the cylinder axis is within
//! [`FLAT_TILT`] (1e-9 rad, far above the noise and far below anything
//! physical: the rim drops 3e-11 m) of the plane normal it returns what
//! MuJoCo's own flat branch means — the three rim points of the cap facing
//! the plane, 120° apart starting at the cylinder's x axis, at the cap's
//! distance, plus the far cap's rim point if that cap penetrates too —
//! and otherwise calls MuJoCo's function unchanged. Contacts carry only
//! distance, position (midway between the surfaces) and normal, as every
//! MuJoCo collider's do; `mj_collideGeoms` fills in the rest.

use std::os::raw::c_int;
use std::sync::OnceLock;

use super::ffi;

/// Below this tilt (rad, as sin) of the cylinder axis from the plane normal
/// the cylinder counts as standing flat.
pub const FLAT_TILT: f64 = 1e-9;

/// MuJoCo's own plane–cylinder function, called for every tilted cylinder.
static ORIGINAL: OnceLock<ffi::mjfCollision> = OnceLock::new();

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// One contact of the flat cylinder: geometry only (see the module doc).
pub(crate) struct FlatContact {
    pub dist: f64,
    pub pos: [f64; 3],
}

/// The contacts of a cylinder (centre `c`, radius `r`, half-length `h`, x
/// axis `x_axis`) standing flat on a plane (point `p`, unit normal `n`),
/// `margin` as MuJoCo's: up to four, none if the facing cap is farther
/// than `margin` from the plane.
pub(crate) fn flat_contacts(
    p: &[f64; 3],
    n: &[f64; 3],
    c: &[f64; 3],
    x_axis: &[f64; 3],
    r: f64,
    h: f64,
    margin: f64,
) -> Vec<FlatContact> {
    let d0 = dot(&[c[0] - p[0], c[1] - p[1], c[2] - p[2]], n);
    let near = d0 - h;
    if near > margin {
        return Vec::new();
    }
    // u: the x axis made exactly perpendicular to n; v = n × u
    let xn = dot(x_axis, n);
    let mut u = [
        x_axis[0] - xn * n[0],
        x_axis[1] - xn * n[1],
        x_axis[2] - xn * n[2],
    ];
    let len = dot(&u, &u).sqrt();
    u = [u[0] / len, u[1] / len, u[2] / len];
    let v = cross(n, &u);
    let at = |side: f64, angle: f64, dist: f64| {
        let (s, co) = angle.sin_cos();
        let mut q = [0.0; 3];
        for i in 0..3 {
            q[i] = c[i] + side * h * n[i] + r * (co * u[i] + s * v[i]) - 0.5 * dist * n[i];
        }
        FlatContact { dist, pos: q }
    };
    let third = std::f64::consts::TAU / 3.0;
    let mut out = vec![at(-1.0, 0.0, near)];
    let far = d0 + h;
    if far <= margin {
        out.push(at(1.0, 0.0, far));
    }
    out.push(at(-1.0, third, near));
    out.push(at(-1.0, 2.0 * third, near));
    out
}

/// The replacement `mjCOLLISIONFUNC[PLANE][CYLINDER]` (g1 the plane, g2 the cylinder).
unsafe extern "C-unwind" fn plane_cylinder(
    m: *const ffi::mjModel,
    d: *const ffi::mjData,
    con: *mut ffi::mjContact,
    g1: c_int,
    g2: c_int,
    margin: f64,
) -> c_int {
    let (i1, i2) = (g1 as usize, g2 as usize);
    // SAFETY: MuJoCo calls this with a valid model/data pair, geom ids < ngeom,
    // geom_xpos/geom_xmat of 3/9 values per geom, geom_size of 3 per geom.
    let (pos1, mat1, pos2, mat2, size2) = unsafe {
        let d = &*d;
        let m = &*m;
        (
            std::slice::from_raw_parts(d.geom_xpos.add(3 * i1), 3),
            std::slice::from_raw_parts(d.geom_xmat.add(9 * i1), 9),
            std::slice::from_raw_parts(d.geom_xpos.add(3 * i2), 3),
            std::slice::from_raw_parts(d.geom_xmat.add(9 * i2), 9),
            std::slice::from_raw_parts(m.geom_size.add(3 * i2), 3),
        )
    };
    let n = [mat1[2], mat1[5], mat1[8]];
    let axis = [mat2[2], mat2[5], mat2[8]];
    let t = cross(&axis, &n);
    if dot(&t, &t) >= FLAT_TILT * FLAT_TILT {
        return match ORIGINAL.get().copied().flatten() {
            // SAFETY: MuJoCo's own function, called with the arguments it was given.
            Some(f) => unsafe { f(m, d, con, g1, g2, margin) },
            None => 0,
        };
    }
    let contacts = flat_contacts(
        &[pos1[0], pos1[1], pos1[2]],
        &n,
        &[pos2[0], pos2[1], pos2[2]],
        &[mat2[0], mat2[3], mat2[6]],
        size2[0],
        size2[1],
        margin,
    );
    for (k, fc) in contacts.iter().enumerate() {
        // SAFETY: MuJoCo's `con` has room for mjMAXCONPAIR (50) contacts; we write ≤ 4.
        let c = unsafe { &mut *con.add(k) };
        c.dist = fc.dist;
        c.pos = fc.pos;
        c.frame[..3].copy_from_slice(&n);
        c.frame[3..6].fill(0.0);
    }
    contacts.len() as c_int
}

/// Puts [`plane_cylinder`] into MuJoCo's collision table. Call once, before
/// any collision (from `handlers::install`'s `Once`).
pub(crate) fn install() {
    let (p, c) = (
        ffi::mjtGeom_::mjGEOM_PLANE as usize,
        ffi::mjtGeom_::mjGEOM_CYLINDER as usize,
    );
    // SAFETY: the table is a plain global array of function pointers, written
    // here exactly once inside `handlers::install`'s `Once`, before this crate
    // makes any MuJoCo call that could read it.
    unsafe {
        let table = &mut *std::ptr::addr_of_mut!(ffi::mjCOLLISIONFUNC);
        let _ = ORIGINAL.set(table[p][c]);
        table[p][c] = Some(plane_cylinder);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_cylinder_rests_on_three_rim_points() {
        let c = flat_contacts(
            &[0.0; 3],
            &[0.0, 0.0, 1.0],
            &[0.1, 0.2, 0.069],
            &[1.0, 0.0, 0.0],
            0.033,
            0.07,
            0.0,
        );
        assert_eq!(c.len(), 3);
        for k in &c {
            assert!((k.dist + 0.001).abs() < 1e-12, "{}", k.dist);
            assert!((k.pos[2] + 0.0005).abs() < 1e-12);
            let r = (k.pos[0] - 0.1).hypot(k.pos[1] - 0.2);
            assert!((r - 0.033).abs() < 1e-12);
        }
        assert!((c[0].pos[0] - 0.133).abs() < 1e-12);
        // above the plane by more than the margin: nothing
        let none = flat_contacts(
            &[0.0; 3],
            &[0.0, 0.0, 1.0],
            &[0.0, 0.0, 0.08],
            &[1.0, 0.0, 0.0],
            0.033,
            0.07,
            0.0,
        );
        assert!(none.is_empty());
    }
}
