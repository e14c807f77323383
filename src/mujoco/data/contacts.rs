//! The active contacts of a [`Data`].

use nalgebra::Vector3;

use super::{ffi, Data};

/// One active contact, read after `forward`/`step`.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    pub geom1: usize,
    pub geom2: usize,
    pub body1: usize,
    pub body2: usize,
    /// Contact point, world frame (m).
    pub pos: Vector3<f64>,
    /// Contact normal, world frame, pointing from geom1 to geom2.
    pub normal: Vector3<f64>,
    /// Signed distance (m); negative = penetration.
    pub dist: f64,
    /// Force (normal, tangent1, tangent2) and torque in the contact frame (N, N·m).
    pub force: [f64; 6],
}

impl Data {
    /// The geom pairs of the active contacts, without forces or allocation
    /// (what a collision query needs; valid after `collision`/`forward`/`step`).
    pub fn contact_geoms(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.ncon()).map(move |i| {
            // SAFETY: i < ncon ≤ nconmax, the length of d->contact.
            let c = unsafe { &*self.raw().contact.add(i) };
            (c.geom1 as usize, c.geom2 as usize)
        })
    }

    /// Active contacts with their forces (valid after `forward`/`step`).
    pub fn contacts(&self) -> Vec<Contact> {
        let n = self.ncon();
        let gb = self.model.geom_bodyid();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            // SAFETY: i < ncon ≤ nconmax, the length of d->contact.
            let c = unsafe { &*self.raw().contact.add(i) };
            let mut f = [0.0f64; 6];
            // SAFETY: i is a valid contact index and `f` has the 6 slots MuJoCo writes.
            unsafe {
                ffi::mj_contactForce(
                    self.model.as_ptr(),
                    self.ptr.as_ptr(),
                    i as i32,
                    f.as_mut_ptr(),
                )
            };
            let (g1, g2) = (c.geom1 as usize, c.geom2 as usize);
            out.push(Contact {
                geom1: g1,
                geom2: g2,
                body1: gb[g1] as usize,
                body2: gb[g2] as usize,
                pos: Vector3::new(c.pos[0], c.pos[1], c.pos[2]),
                normal: Vector3::new(c.frame[0], c.frame[1], c.frame[2]),
                dist: c.dist,
                force: f,
            });
        }
        out
    }
}
