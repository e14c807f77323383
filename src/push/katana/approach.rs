//! The approach check: a kinematic sweep of the arm from home to a push's
//! start, sampled in joint space and tested with MuJoCo's collision detection.

use nalgebra::Vector3;

use super::{Katana, HOME, Q};
use crate::mujoco::{Data, MjError, MjResult, Model};
use crate::push::Pusher;

/// Approach check: largest joint change between collision samples (rad);
/// 0.02 rad moves the tip at most ≈ 1.2 cm at full reach.
const APPROACH_STEP: f64 = 0.02;
/// Approach check: the pre-pose lifts the tip to at least this height (m),
/// clear of an upright polyflap flange (0.10 m) plus the tip radius.
const PRE_HEIGHT: f64 = 0.16;
/// Approach check: spacing of the IK waypoints of the final descent (m).
const DESCENT_STEP: f64 = 0.01;

impl Katana {
    /// Pairs of an arm geom and any other geom that pass MuJoCo's own contact
    /// filters (contype/conaffinity, not welded to the same body), with the
    /// pair's margin (the larger geom margin, as MuJoCo uses).
    pub(super) fn sweep_pairs(
        model: &Model,
        arm_geom: &[bool],
    ) -> Option<Vec<(usize, usize, f64)>> {
        if model.npair() > 0 || model.contact_override() {
            return None;
        }
        let (body, weld) = (model.geom_bodyid(), model.body_weldid());
        let (ct, ca, margin) = (
            model.geom_contype(),
            model.geom_conaffinity(),
            model.geom_margin(),
        );
        let mut pairs = Vec::new();
        for g in (0..model.ngeom()).filter(|&g| arm_geom[g]) {
            for h in (0..model.ngeom()).filter(|&h| h != g) {
                let compatible = ct[g] & ca[h] != 0 || ct[h] & ca[g] != 0;
                let welded = weld[body[g] as usize] == weld[body[h] as usize];
                // An arm–arm pair appears once.
                if compatible && !welded && !(arm_geom[h] && h < g) {
                    pairs.push((g, h, margin[g].max(margin[h])));
                }
            }
        }
        Some(pairs)
    }

    /// False only if no pair of [`Katana::sweep_pairs`] can be in contact at
    /// the poses in `data`: each arm geom's bounding sphere is farther than
    /// the margin from the other geom's bounding sphere, or above a plane by
    /// more than the margin. Then `mj_collision` can make no contact with an
    /// arm geom (it skips such pairs by the same sphere test, and a plane
    /// contact needs a point of the geom within the margin of the plane).
    pub(super) fn may_touch(&self, data: &Data) -> bool {
        let Some(pairs) = &self.sweep_pairs else {
            return true;
        };
        let model = data.model();
        let (rbound, xpos, xmat) = (model.geom_rbound(), data.geom_xpos(), data.geom_xmat());
        let centre = |g: usize| Vector3::new(xpos[3 * g], xpos[3 * g + 1], xpos[3 * g + 2]);
        // A relative slack far above rounding, far below any contact distance.
        const SLACK: f64 = 1e-9;
        pairs.iter().any(|&(g, h, margin)| {
            let (cg, ch) = (centre(g), centre(h));
            if model.geom_is_plane(h) {
                let normal = Vector3::new(xmat[9 * h + 2], xmat[9 * h + 5], xmat[9 * h + 8]);
                (cg - ch).dot(&normal) <= rbound[g] + margin + SLACK
            } else if rbound[g] > 0.0 && rbound[h] > 0.0 {
                (cg - ch).norm() <= rbound[g] + rbound[h] + margin + SLACK
            } else {
                true
            }
        })
    }

    /// Joint-space waypoints of an approach to `goal`: home, a pre-pose with
    /// the tip raised above where `goal` puts it, then a straight vertical
    /// descent solved by IK every [`DESCENT_STEP`] (so the tip does not swing
    /// below its target as a long joint-space interpolation would), ending at
    /// `goal` itself. Falls back to home → goal where IK fails.
    pub(super) fn approach_path(&self, scratch: &mut Data, goal: &Q) -> MjResult<Vec<Q>> {
        let home = self.to_q(&HOME);
        self.set_arm(scratch, goal);
        scratch.kinematics()?;
        let target = self.tip(scratch);
        let mut above = target;
        above.z = (target.z + 0.08).max(PRE_HEIGHT);
        let Some(pre) = self.solve_ik(scratch, &above, goal.as_slice()) else {
            return Ok(vec![home, *goal]);
        };
        let descent = self.line_trajectory(scratch, &above, &target, DESCENT_STEP, &pre);
        let mut path = vec![home];
        match descent {
            // The last waypoint re-solves `target`; `goal` replaces it.
            Some(d) => path.extend(d[..d.len() - 1].iter().map(|v| Q::from_row_slice(v))),
            None => path.push(Q::from_row_slice(&pre)),
        }
        path.push(*goal);
        Ok(path)
    }

    /// Sweeps `a → b` in joint space; false at the first sample where an arm
    /// geom touches anything (the fingertip is allowed only at `b` if `tip_at_end`).
    pub(super) fn sweep_free(
        &self,
        scratch: &mut Data,
        a: &Q,
        b: &Q,
        tip_at_end: bool,
    ) -> MjResult<bool> {
        let n = ((b - a).amax() / APPROACH_STEP).ceil().max(1.0) as usize;
        for i in 0..=n {
            let q = a + (b - a) * (i as f64 / n as f64);
            self.set_arm(scratch, &q);
            // Poses, then the contact list only where an arm geom may touch
            // something (most samples are in free space): no solver forces.
            scratch.positions()?;
            if !self.may_touch(scratch) {
                continue;
            }
            match scratch.collide() {
                Ok(()) => {}
                // A full contact buffer means the arm is deep in something.
                Err(MjError::Warning { .. }) => return Ok(false),
                Err(e) => return Err(e),
            }
            let last = i == n && tip_at_end;
            let hit = scratch.contact_geoms().any(|(g1, g2)| {
                [g1, g2]
                    .iter()
                    .any(|&g| self.is_arm_geom(g) && !(last && g == self.tip_geom))
            });
            if hit {
                return Ok(false);
            }
        }
        Ok(true)
    }
}
