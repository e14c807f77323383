//! The per-task table of a push sweep over a named task set (`--tasks
//! hard`): each task's outcome, re-plans and planning time per configuration.

use super::*;
use crate::bench::push::PushTaskRow;

pub(crate) fn push_task_section(s: &mut String, push: &[PushRunRow], tasks: &[PushTaskRow]) {
    let mut configs: Vec<&str> = Vec::new();
    for r in push {
        if !configs.contains(&r.config.as_str()) {
            configs.push(&r.config);
        }
    }
    let _ = writeln!(s, "### Per task\n");
    let mut head = "| task | start → goal | separation |".to_string();
    let mut rule = "|---|---|---|".to_string();
    for c in &configs {
        head += &format!(" {c}: outcome, re-plans, planning time |");
        rule += "---|";
    }
    let _ = writeln!(s, "{head}\n{rule}");
    // whole degrees, and no "-0°"
    let deg = |y: f64| y.round() + 0.0;
    for t in tasks {
        let mut line = format!(
            "| {} | {} {:.0}° → {} {:.0}° | {:.1} cm, {:.0}° |",
            t.task,
            t.start_class,
            deg(t.start_yaw_deg),
            t.goal_class,
            deg(t.goal_yaw_deg),
            t.trans_m * 100.0,
            t.rot_deg
        );
        for c in &configs {
            match push.iter().find(|r| r.config == *c && r.trial == t.trial) {
                Some(r) => {
                    line += &format!(" {}, {}, {:.0} s |", r.status, r.replans, r.planning_time_s)
                }
                None => line += " – |",
            }
        }
        let _ = writeln!(s, "{line}");
    }
    for c in &configs {
        let rs: Vec<&PushRunRow> = push
            .iter()
            .filter(|r| r.config == *c && tasks.iter().any(|t| t.trial == r.trial))
            .collect();
        let ok = rs.iter().filter(|r| r.success).count();
        let _ = writeln!(
            s,
            "\n{c}: {} of the tasks reached {}.",
            pct(ok, rs.len()),
            wilson_text(ok, rs.len())
        );
    }
    let _ = writeln!(s);
}
