//! Writes a synthesized grasp as a `NAME.grasp.toml` (the format of
//! [`crate::world::object::GraspSpec`]), its scores in the header comments.

use std::fmt::Write as _;

use crate::grasp::synthesis::{Scores, Synthesis};
use crate::world::joints::HAND_JOINTS;
use crate::world::object::{GraspSpec, HandJoints};

fn joints_table(out: &mut String, table: &str, j: &HandJoints) {
    let _ = writeln!(out, "[{table}]");
    for (name, v) in HAND_JOINTS.iter().zip(j.to_array()) {
        let _ = writeln!(out, "{name} = {:.4}", v + 0.0);
    }
    out.push('\n');
}

/// One line of scores: lifts, robustness, ε, reach.
pub fn scores_line(s: &Scores) -> String {
    format!(
        "lifted {}/{} true-pose placements, {}/{} with the belief 5 mm / 5° off, mean ε {:.4}, reachable at {}/{} checked placements",
        s.lifts, s.placements, s.robust, s.perturbations, s.epsilon, s.reachable, s.checked
    )
}

/// The file text for `syn` of object `name`, found with `command`.
pub fn grasp_file_text(name: &str, syn: &Synthesis, command: &str) -> String {
    let g: &GraspSpec = &syn.grasp;
    let mut out = String::new();
    let _ = writeln!(out, "# Target grasp for {name}, synthesized by `{command}`");
    let _ = writeln!(
        out,
        "# (src/grasp/synthesis): {} candidates, {} passed reach and clearance, {} closed with thumb + 2 fingers, {} lift-tested; {:.0} s{}.",
        syn.generated,
        syn.filtered,
        syn.closed,
        syn.lift_tested,
        syn.seconds,
        if syn.budget_hit { ", cut short by the budget" } else { "" }
    );
    let _ = writeln!(out, "# Scores: {}.", scores_line(&syn.scores));
    out.push_str(
        "#\n# wrist = the hand_base frame of mjcf/grasp/robot.xml (z = approach along the\n# fingers, x = palm normal, y = towards the thumb) in the object frame:\n# position in metres, orientation as a unit quaternion w x y z.\n# joints = the 15 actuated hand joints in radians.\n# pregrasp = the wrist moved by wrist_offset (object frame, m), hand open.\n\n",
    );
    let _ = writeln!(out, "model_views = {}\n", g.model_views);
    // + 0.0 turns −0 into 0
    let p = g.grasp.wrist_pos.map(|v| v + 0.0);
    let q = g.grasp.wrist_quat.map(|v| v + 0.0);
    let _ = writeln!(out, "[grasp]");
    let _ = writeln!(out, "wrist_pos = [{:.5}, {:.5}, {:.5}]", p[0], p[1], p[2]);
    let _ = writeln!(
        out,
        "wrist_quat = [{:.6}, {:.6}, {:.6}, {:.6}]\n",
        q[0], q[1], q[2], q[3]
    );
    joints_table(&mut out, "grasp.joints", &g.grasp.joints);
    let o = g.pregrasp.wrist_offset.map(|v| v + 0.0);
    let _ = writeln!(out, "[pregrasp]");
    let _ = writeln!(
        out,
        "wrist_offset = [{:.4}, {:.4}, {:.4}]\n",
        o[0], o[1], o[2]
    );
    joints_table(&mut out, "pregrasp.joints", &g.pregrasp.joints);
    out
}
