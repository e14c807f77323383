//! World poses of bodies, sites and geoms, and free joints' poses and speeds.

use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion};

use super::{Data, JointType, MjError, MjResult};
use crate::mujoco::ObjKind;

fn iso_from_mat(p: &[f64], m: &[f64]) -> Isometry3<f64> {
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_row_slice(m));
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// MuJoCo (w, x, y, z) → nalgebra unit quaternion.
pub fn quat_from_mj(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// nalgebra unit quaternion → MuJoCo (w, x, y, z).
pub fn quat_to_mj(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

impl Data {
    pub fn body_pose(&self, body: usize) -> MjResult<Isometry3<f64>> {
        self.check_id("body", body, self.model.nbody())?;
        let p = &self.xpos()[body * 3..body * 3 + 3];
        let q = &self.xquat()[body * 4..body * 4 + 4];
        Ok(Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            quat_from_mj(q),
        ))
    }

    /// World pose of a site (valid after `forward`/`kinematics`).
    pub fn site_pose(&self, site: usize) -> MjResult<Isometry3<f64>> {
        self.check_id("site", site, self.model.nsite())?;
        Ok(iso_from_mat(
            &self.site_xpos()[site * 3..site * 3 + 3],
            &self.site_xmat()[site * 9..site * 9 + 9],
        ))
    }

    /// World pose of a geom (valid after `forward`/`kinematics`).
    pub fn geom_pose(&self, geom: usize) -> MjResult<Isometry3<f64>> {
        self.check_id("geom", geom, self.model.ngeom())?;
        Ok(iso_from_mat(
            &self.geom_xpos()[geom * 3..geom * 3 + 3],
            &self.geom_xmat()[geom * 9..geom * 9 + 9],
        ))
    }

    fn free_adr(&self, joint: usize) -> MjResult<(usize, usize)> {
        self.check_id("joint", joint, self.model.njnt())?;
        if self.model.joint_type(joint) != Some(JointType::Free) {
            return Err(MjError::InvalidArgument(format!(
                "joint {} is not a free joint",
                self.model
                    .name(ObjKind::Joint, joint)
                    .unwrap_or_else(|| joint.to_string())
            )));
        }
        Ok((
            self.model.jnt_qposadr()[joint] as usize,
            self.model.jnt_dofadr()[joint] as usize,
        ))
    }

    /// Pose held in a free joint's qpos (world frame for a top-level body).
    pub fn free_joint_pose(&self, joint: usize) -> MjResult<Isometry3<f64>> {
        let (a, _) = self.free_adr(joint)?;
        let q = &self.qpos()[a..a + 7];
        Ok(Isometry3::from_parts(
            Translation3::new(q[0], q[1], q[2]),
            quat_from_mj(&q[3..7]),
        ))
    }

    /// Sets a free joint's pose and zeroes its velocity. Call `forward` afterwards.
    pub fn set_free_joint_pose(&mut self, joint: usize, pose: &Isometry3<f64>) -> MjResult<()> {
        let (a, v) = self.free_adr(joint)?;
        let t = pose.translation.vector;
        let q = quat_to_mj(&pose.rotation);
        let qpos = self.qpos_mut();
        qpos[a..a + 3].copy_from_slice(t.as_slice());
        qpos[a + 3..a + 7].copy_from_slice(&q);
        self.qvel_mut()[v..v + 6].fill(0.0);
        Ok(())
    }

    /// Linear and angular speed of a free joint (m/s, rad/s).
    pub fn free_joint_speed(&self, joint: usize) -> MjResult<(f64, f64)> {
        let (_, v) = self.free_adr(joint)?;
        let qv = &self.qvel()[v..v + 6];
        let lin = (qv[0] * qv[0] + qv[1] * qv[1] + qv[2] * qv[2]).sqrt();
        let ang = (qv[3] * qv[3] + qv[4] * qv[4] + qv[5] * qv[5]).sqrt();
        Ok((lin, ang))
    }
}
