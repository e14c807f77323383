//! The arm's inverse kinematics: damped least squares on the fingertip
//! centre from several starts, with the redundant degree of freedom spent in
//! the Jacobian's null space on pointing the finger down.

use nalgebra::{Matrix3, Vector3};

use super::{Jac, Katana, Q};
use crate::mujoco::{Data, MjResult};

/// IK: success if the tip centre is within this of the target (m); half the
/// 1 mm the [`Pusher`](crate::push::Pusher) contract promises, so forward checks always pass.
const IK_TOL: f64 = 5e-4;
/// IK: iterations per start.
const IK_ITERS: usize = 80;
/// IK: damping of the least-squares step (m); small because the envelope keeps
/// targets away from the stretched-arm singularity.
const IK_LAMBDA: f64 = 0.01;
/// IK: gain and cap (rad) of the null-space step that turns the finger down.
const DOWN_GAIN: f64 = 0.5;
const DOWN_STEP: f64 = 0.1;
/// IK: largest joint step per iteration (rad), so DLS stays in its linear regime.
const MAX_STEP: f64 = 0.25;
/// Elbow, wrist and flange frames must stay this high above the table (m):
/// the radius of their capsules plus a margin.
const LINK_CLEARANCE: f64 = 0.035;

impl Katana {
    /// Arm columns of the site Jacobians (translation, rotation), after
    /// kinematics. `buf` (6·nv, reused across IK iterations) receives MuJoCo's
    /// full 3×nv Jacobians.
    pub(super) fn jacobians(&self, data: &Data, buf: &mut [f64]) -> MjResult<(Jac, Jac)> {
        let nv = data.model().nv();
        buf.fill(0.0);
        let (jp, jr) = buf.split_at_mut(3 * nv);
        data.jac_site_into(self.site, jp, jr)?;
        let mut p = Jac::zeros();
        let mut r = Jac::zeros();
        for (c, &d) in self.dof_adr.iter().enumerate() {
            for row in 0..3 {
                p[(row, c)] = jp[row * nv + d];
                r[(row, c)] = jr[row * nv + d];
            }
        }
        Ok((p, r))
    }

    /// True if elbow, wrist and flange are clear above the table top.
    pub(super) fn links_clear(&self, data: &Data) -> bool {
        let xpos = data.xpos();
        self.high_bodies
            .iter()
            .all(|&b| xpos[3 * b + 2] >= LINK_CLEARANCE)
    }

    /// One damped-least-squares descent from `start`. Returns the solution and
    /// the z component of its finger axis, or None if it did not converge or
    /// put a link at the table.
    pub(super) fn descend(
        &self,
        scratch: &mut Data,
        target: &Vector3<f64>,
        start: &Q,
    ) -> Option<(Q, f64)> {
        let mut q = self.clamp(start);
        let mut jac_buf = vec![0.0; 6 * scratch.model().nv()];
        for _ in 0..IK_ITERS {
            self.set_arm(scratch, &q);
            scratch.kinematics().ok()?;
            let e = target - self.tip(scratch);
            let (jp, jr) = self.jacobians(scratch, &mut jac_buf).ok()?;
            let axis = self.finger_axis(scratch);
            // Primary task, DLS: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
            let jjt = jp * jp.transpose() + Matrix3::identity() * (IK_LAMBDA * IK_LAMBDA);
            let dq1 = jp.transpose() * jjt.try_inverse()? * e;
            // Secondary task: descend on the finger axis' z component. Rotating joint i
            // turns the axis by ω_i × a, so ∂a_z/∂q_i = (ω_i × a)_z.
            let grad = Q::from_fn(|i, _| jr.column(i).cross(&axis).z);
            let mut dq2 = -DOWN_GAIN * null_project(&jp, &grad);
            if dq2.norm() > DOWN_STEP {
                dq2 *= DOWN_STEP / dq2.norm();
            }
            if e.norm() < 1e-5 && dq2.norm() < 1e-2 {
                break;
            }
            let mut dq = dq1 + dq2;
            if dq.norm() > MAX_STEP {
                dq *= MAX_STEP / dq.norm();
            }
            q = self.clamp(&(q + dq));
        }
        self.set_arm(scratch, &q);
        scratch.kinematics().ok()?;
        let ok = (target - self.tip(scratch)).norm() < IK_TOL && self.links_clear(scratch);
        ok.then(|| (q, self.finger_axis(scratch).z))
    }

    /// Starts tried after the guess: the guess turned to face the target, then
    /// fixed elbow-up postures facing it (wrist roll kept from the guess).
    pub(super) fn seeds(&self, target: &Vector3<f64>, guess: &Q) -> Vec<Q> {
        let d = target - self.base;
        let yaw = d.y.atan2(d.x);
        let mut turned = *guess;
        turned[0] = yaw;
        let mut out = vec![turned];
        for [s, e, w] in [
            [0.3, 1.6, 1.2],
            [0.8, 1.2, 1.0],
            [1.2, 0.7, 1.0],
            [-0.2, 2.0, 1.3],
            [0.5, 0.6, 0.5],
        ] {
            out.push(Q::from_row_slice(&[yaw, s, e, w, guess[4]]));
        }
        out
    }
}

/// `(I − J⁺J) g`: the part of `g` that leaves the tip where it is. Uses the
/// exact pseudo-inverse (SVD) so the secondary task does not leak into the
/// position error, as a damped projector would.
fn null_project(j: &Jac, g: &Q) -> Q {
    let svd = j.transpose().svd(true, false);
    let Some(u) = svd.u else { return *g };
    let mut out = *g;
    for (k, s) in svd.singular_values.iter().enumerate() {
        if *s > 1e-6 {
            let v = u.column(k);
            out -= v * v.dot(g);
        }
    }
    out
}
