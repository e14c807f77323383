//! Probing closings: an information-gathering action a re-planning strategy
//! may take before it reaches for the target grasp (an option, off by
//! default; [`ProbeParams`]).
//!
//! Some pose errors do not show in any closing at the target grasp: the
//! stapler's fingers close across its top arm, so every closing measures
//! the arm's width and height, and none where along its 17 cm length it
//! sits (`results/posterior_spread.md`: the belief stays 2.5 cm wide along
//! it). A closing that straddles an end of the object does measure it:
//! the fingers beyond the end close on nothing, the others on the object.
//!
//! The candidates are the target grasp with its wrist shifted in the object
//! frame by ±s along x and along y, s in [`ProbeParams::shifts_m`] (same
//! orientation, hand joints and approach). Each is scored by what its
//! closing would sense under the belief: the set of links that touch the
//! model cloud at the closed hand, posed at p¹ for the arm (IK) and at each
//! of [`ProbeParams::particles`] poses drawn from the belief for the object.
//! The score is the entropy of those predicted sets: the expected
//! information of a noise-free closing about which drawn pose is the true
//! one (the criterion of [`crate::grasp::planning::first_contact`], after
//! Hsiao, Kaelbling & Lozano-Pérez, RSS 2010, applied to whole closings
//! away from the grasp). The probe with the largest entropy is taken when
//! it reaches [`ProbeParams::min_entropy`]; the strategy plans to it like a
//! grasp, closes, updates the belief with the readings and backs off.

use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};

use crate::geometry::CloudTree;
use crate::grasp::planning::first_contact::{entropy, PredictedContact};
use crate::grasp::planning::planner::goal_config;
use crate::grasp::planning::problem::PlannerParams;
use crate::grasp::planning::robot::{config, GraspRobot};
use crate::grasp::planning::space::ValidityChecker;
use crate::world::grasp_world::GraspWorld;
use crate::world::joints::NUM_ARM;
use crate::world::object::ObjectSpec;

/// The probing option's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeParams {
    /// Probing closings per run at most, each taken when it tells more
    /// than the target grasp's closing would (never on the last iteration,
    /// which lifts).
    pub probes: usize,
    /// Wrist shifts (m) of the candidates along the object's x and y axes,
    /// both signs: 3, 6 and 9 cm, about a third, two thirds and all of the
    /// half-length of the objects here (6–9 cm).
    pub shifts_m: [f64; 3],
    /// Poses drawn from the belief to predict each candidate's closing (24:
    /// entropy up to ln 24 = 3.2 nats).
    pub particles: usize,
    /// The least entropy (nats) worth a closing: 0.5, about a quarter of
    /// the drawn poses predicting another link set than the rest.
    pub min_entropy: f64,
}

impl Default for ProbeParams {
    fn default() -> Self {
        ProbeParams {
            probes: 2,
            shifts_m: [0.03, 0.06, 0.09],
            particles: 24,
            min_entropy: 0.5,
        }
    }
}

/// A chosen probing closing.
#[derive(Debug, Clone)]
pub struct Probe {
    /// The object with the probe as its grasp (plan and execute it as the
    /// target grasp).
    pub object: ObjectSpec,
    /// The wrist shift from the target grasp (object frame, m).
    pub shift: Vector3<f64>,
    /// The entropy of its predicted closings (nats).
    pub entropy: f64,
}

/// The candidates: `object` with its grasp's wrist shifted by each of the
/// module doc's offsets, in the order +x, −x, +y, −y for each shift.
pub fn candidates(object: &ObjectSpec, params: &ProbeParams) -> Vec<(Vector3<f64>, ObjectSpec)> {
    let mut out = Vec::new();
    for &s in &params.shifts_m {
        for d in [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()] {
            let shift = d * s;
            let mut o = object.clone();
            for (p, v) in o.grasp.grasp.wrist_pos.iter_mut().zip(shift.iter()) {
                *p += v;
            }
            out.push((shift, o));
        }
    }
    out
}

/// The most informative probe for the object at estimate `p1`, its closing
/// predicted under each of `poses` (module doc); None when the target
/// grasp's own closing is at least as informative (it is the first
/// candidate, and ties keep the earlier one), when no candidate is
/// reachable with its open hand free at p¹ (ρ_term), or when the best does
/// not reach [`ProbeParams::min_entropy`].
pub fn choose(
    world: &GraspWorld,
    object: &ObjectSpec,
    cloud: &Arc<CloudTree>,
    p1: &Isometry3<f64>,
    poses: &[Isometry3<f64>],
    planner: &PlannerParams,
    params: &ProbeParams,
) -> Option<Probe> {
    let robot = GraspRobot::new(world).ok()?;
    let mut checker = robot
        .validity(cloud.clone(), p1, &planner.terminal_collision())
        .ok()?;
    let hand_open = object.grasp.pregrasp.joints.to_array();
    let mut best: Option<Probe> = None;
    let grasp = (Vector3::zeros(), object.clone());
    for (shift, probe) in std::iter::once(grasp).chain(candidates(object, params)) {
        let Some(goal) = goal_config(world, &probe, p1, &planner.ik) else {
            continue;
        };
        let arm: [f64; NUM_ARM] = std::array::from_fn(|i| goal[i]);
        if !checker.valid(&config(&arm, &hand_open)) {
            continue; // the open hand would already overlap the estimate
        }
        let predicted: Option<Vec<PredictedContact>> = poses
            .iter()
            .map(|h| checker.cloud_links(&goal, h).map(PredictedContact::Closed))
            .collect();
        let Some(predicted) = predicted else {
            continue;
        };
        let h = entropy(&predicted);
        let better = match &best {
            Some(b) => h > b.entropy,
            None => true,
        };
        if better {
            best = Some(Probe {
                object: probe,
                shift,
                entropy: h,
            });
        }
    }
    // the target grasp's own closing is the first candidate: a probe only
    // where it tells more
    best.filter(|b| b.shift != Vector3::zeros() && b.entropy >= params.min_entropy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn candidates_shift_the_wrist_both_ways_along_x_and_y() {
        let o = ObjectSpec::resolve("stapler", Path::new("mjcf/objects")).unwrap();
        let c = candidates(&o, &ProbeParams::default());
        assert_eq!(c.len(), 12);
        let w0 = o.grasp.grasp.wrist_pos;
        for (shift, p) in &c {
            let w = p.grasp.grasp.wrist_pos;
            for i in 0..3 {
                assert!((w[i] - w0[i] - shift[i]).abs() < 1e-12);
            }
            assert_eq!(p.grasp.grasp.wrist_quat, o.grasp.grasp.wrist_quat);
            assert_eq!(p.grasp.pregrasp, o.grasp.pregrasp);
        }
        assert_eq!(c[1].0, Vector3::new(-0.03, 0.0, 0.0));
        assert_eq!(c[11].0, Vector3::new(0.0, -0.09, 0.0));
    }
}
