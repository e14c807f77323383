//! The robot that pushes (thesis §5.3.2): a single rigid finger with a
//! spherical tip whose joints are position-controlled in MuJoCo.
//!
//! The push planner only talks to this trait, so the same planner drives the
//! Cartesian test finger (`mjcf/push/finger_polyflap.xml`) and the five-axis
//! Katana arm (`mjcf/push/katana_polyflap.xml`).

use nalgebra::Vector3;

use crate::mujoco::{Data, MjResult};

/// A position-controlled finger with a spherical tip.
///
/// Joint configurations are `Vec<f64>` in the robot's own joint order
/// (length [`Pusher::dof`]); they map one-to-one onto position actuators.
pub trait Pusher: Send + Sync {
    /// Number of joints driven by the pusher.
    fn dof(&self) -> usize;

    /// Radius of the spherical fingertip (m).
    fn tip_radius(&self) -> f64;

    /// Fingertip centre in the world frame (valid after `forward`/`kinematics`).
    fn tip_position(&self, data: &Data) -> Vector3<f64>;

    /// The robot's current joint configuration, read from `qpos`.
    fn joints(&self, data: &Data) -> Vec<f64>;

    /// Inverse kinematics (position only, the tip is a sphere): a configuration
    /// putting the tip centre at `target` within 1 mm, starting from `guess`,
    /// within joint limits; `None` if unreachable. `scratch` is a Data of the
    /// same model used for kinematics only; its state is overwritten.
    fn solve_ik(
        &self,
        scratch: &mut Data,
        target: &Vector3<f64>,
        guess: &[f64],
    ) -> Option<Vec<f64>>;

    /// Writes joint targets into `ctrl` (position actuators).
    fn command(&self, data: &mut Data, q: &[f64]);

    /// Teleports the robot to `q` at rest (qpos, zero qvel, ctrl = q). Call `forward` after.
    fn place(&self, data: &mut Data, q: &[f64]);

    /// The parked configuration, clear of the workspace above the table.
    fn home(&self) -> Vec<f64>;

    /// Whether a tip position lies in the robot's effective envelope (the
    /// region where pushes in every horizontal direction stay reachable).
    fn in_envelope(&self, p: &Vector3<f64>) -> bool;

    /// Whether the robot can move from `home` to `q` without touching anything
    /// (checked in MuJoCo on `scratch`, kinematically, along the joint-space path).
    fn approach_is_free(&self, scratch: &mut Data, q: &[f64]) -> MjResult<bool>;

    /// Joint-space waypoints that move the tip along the straight segment
    /// `from → to` with at most `step` metres between waypoints, each solved
    /// by IK from the previous; `None` if any point is unreachable.
    fn line_trajectory(
        &self,
        scratch: &mut Data,
        from: &Vector3<f64>,
        to: &Vector3<f64>,
        step: f64,
        guess: &[f64],
    ) -> Option<Vec<Vec<f64>>> {
        let n = ((to - from).norm() / step).ceil().max(1.0) as usize;
        let mut q = guess.to_vec();
        let mut out = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let p = from + (to - from) * (i as f64 / n as f64);
            q = self.solve_ik(scratch, &p, &q)?;
            out.push(q.clone());
        }
        Some(out)
    }
}
