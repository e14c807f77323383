//! The part of `summary.md` on the object under the robot's hand: how often
//! a re-planning strategy had moved the object (more than the grasp
//! tolerance) or knocked it over before its last plan, and its success in
//! each case. The belief models a static object (thesis §6.3: contacts are
//! observations, not pushes), so an object the hand has pushed is a truth
//! the belief cannot follow.

use super::*;

/// An object whose up axis tilted more than this (degrees) was knocked over.
pub const KNOCKED_OVER_DEG: f64 = 45.0;

/// Where a run's object was when its last iteration began.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Placement {
    InPlace,
    Moved,
    KnockedOver,
}

/// The placement from a run's last iteration (None for rows written
/// before the displacement columns).
fn placement(last: &GraspIterationRow) -> Option<Placement> {
    let (moved, tilt) = (last.object_moved_m?, last.object_tilt_deg?);
    Some(if tilt > KNOCKED_OVER_DEG {
        Placement::KnockedOver
    } else if moved > GRASP_TOLERANCE_M {
        Placement::Moved
    } else {
        Placement::InPlace
    })
}

pub(crate) fn displacement_section(
    s: &mut String,
    runs: &[GraspRunRow],
    iters: &[GraspIterationRow],
) {
    // each run's last iteration, by trial and strategy
    let mut last: BTreeMap<_, &GraspIterationRow> = BTreeMap::new();
    for r in iters {
        let e = last.entry((r.key(), r.strategy.as_str())).or_insert(r);
        if r.iteration > e.iteration {
            *e = r;
        }
    }
    let mut lines = Vec::new();
    for st in [Strategy::MYCROFT, Strategy::IR3NE] {
        // (runs, successes) per placement
        let mut count: BTreeMap<u8, (usize, usize)> = BTreeMap::new();
        for r in runs.iter().filter(|r| r.strategy == st.name()) {
            let Some(p) = last
                .get(&(r.key(), r.strategy.as_str()))
                .and_then(|it| placement(it))
            else {
                continue;
            };
            let c = count.entry(p as u8).or_default();
            c.0 += 1;
            c.1 += r.success as usize;
        }
        if count.is_empty() {
            continue;
        }
        let text = |p: Placement| {
            let (n, ok) = count.get(&(p as u8)).copied().unwrap_or_default();
            format!("{n} (success {})", pct(ok, n))
        };
        lines.push(format!(
            "- {}: in place {}; moved more than {} cm {}; knocked over {}",
            st.label(),
            text(Placement::InPlace),
            GRASP_TOLERANCE_M * 100.0,
            text(Placement::Moved),
            text(Placement::KnockedOver),
        ));
    }
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(s, "### The object under the robot's hand\n");
    let _ = writeln!(
        s,
        "Where each run's object was when its last plan began, against where it was perceived (`object_moved_m`, `object_tilt_deg` in `{ITERATIONS_CSV}`): in place, moved by the robot's contacts and closings more than the grasp tolerance, or knocked over (up axis tilted more than {KNOCKED_OVER_DEG}°). The belief models a static object, so it cannot follow a pushed one.\n"
    );
    for l in lines {
        let _ = writeln!(s, "{l}");
    }
    let _ = writeln!(s);
}
