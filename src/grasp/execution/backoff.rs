//! The withdrawal after an unexpected observation (§7.3.3): the executed part
//! of a trajectory, and the path back along it until the hand is clear of the
//! object cloud at the updated estimate.

use std::sync::Arc;

use nalgebra::Isometry3;

use crate::geometry::CloudTree;
use crate::grasp::planning::collision::CollisionParams;
use crate::grasp::planning::prm::densify;
use crate::grasp::planning::robot::GraspRobot;
use crate::grasp::planning::space::ValidityChecker;

/// Joint-space resolution (fraction of each range) of the back-off search.
const BACKOFF_RESOLUTION: f64 = 0.005;

/// The executed part of `traj` up to `progress` (waypoint index + fraction),
/// ending at the measured configuration `q_end`; with `mark` (a progress
/// ≤ `progress`), the configuration there is on the path too, and its index
/// is returned.
pub fn executed_prefix(
    traj: &[Vec<f64>],
    progress: f64,
    q_end: &[f64],
    mark: Option<f64>,
) -> (Vec<Vec<f64>>, Option<usize>) {
    let last = traj.len() - 1;
    let at = |p: f64| -> (usize, Option<Vec<f64>>) {
        let i = (p.max(0.0).floor() as usize).min(last);
        let f = p - i as f64;
        let between = (f > 0.0 && i < last).then(|| {
            traj[i]
                .iter()
                .zip(&traj[i + 1])
                .map(|(a, b)| a + f * (b - a))
                .collect()
        });
        (i, between)
    };
    let (i, end) = at(progress);
    let mut mark = mark.map(|m| at(m.min(progress)));
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(i + 4);
    let mut index = None;
    for (k, q) in traj[..=i].iter().enumerate() {
        out.push(q.clone());
        if let Some((_, between)) = mark.take_if(|(j, _)| *j == k) {
            // at waypoint k, or between k and k + 1 (the stop's own
            // segment when k = i, so before the stop's point)
            out.extend(between);
            index = Some(out.len() - 1);
        }
    }
    out.extend(end);
    if q_end.len() == traj[0].len() {
        out.push(q_end.to_vec());
    }
    (out, index)
}

/// The path back from the stop: along the executed path, reversed, to the
/// first configuration (two resolution steps further, for clearance) in
/// which the robot is free of `cloud` placed at `est`, or all the way if
/// none is free or `to_start`. With `back_to`, the path first goes back to
/// `executed[back_to]` and searches from there:
/// - where the closing began, so the hand is open again and the next plan
///   starts with the fingers as they approach (the contact detector
///   watches approaches with open fingers, not fingers reopening);
/// - where the robot was just before an approach contact, which it passed
///   without touching, so the next plan does not start on the object when
///   the updated estimate is still off.
pub fn backoff_path(
    cloud: &Arc<CloudTree>,
    robot: &GraspRobot,
    executed: &[Vec<f64>],
    ranges: &[(f64, f64)],
    est: &Isometry3<f64>,
    to_start: bool,
    back_to: Option<usize>,
) -> Vec<Vec<f64>> {
    let reversed = |path: &[Vec<f64>]| {
        let mut r: Vec<Vec<f64>> = path.iter().rev().cloned().collect();
        r.dedup();
        r
    };
    let rev = reversed(executed);
    if rev.len() < 2 || to_start {
        return rev;
    }
    // `head`: the part always gone back along (to `back_to`; else just the
    // stop); `rest`: the part searched for a free configuration, from
    // `first` on
    let (mut head, rest, first) = match back_to {
        Some(c) if c + 1 < executed.len() => {
            (reversed(&executed[c..]), reversed(&executed[..=c]), 0)
        }
        // skip the stop itself
        _ => (vec![rev[0].clone()], rev.clone(), 1),
    };
    let params = CollisionParams::default();
    let Ok(mut valid) = robot.validity(cloud.clone(), est, &params) else {
        return rev;
    };
    let dense = densify(&rest, ranges, BACKOFF_RESOLUTION);
    for (k, q) in dense.iter().enumerate().skip(first) {
        if valid.valid(q) {
            // go a little further (two more resolution steps) for clearance
            let end = (k + 2).min(dense.len() - 1);
            head.push(dense[end].clone());
            head.dedup();
            return head;
        }
    }
    rev
}
