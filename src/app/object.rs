//! `spamplan object check`: an object and its grasp file, validated and
//! measured in the grasp world ([`crate::grasp::check`]), as a report; exits
//! non-zero with the list of problems when a sweep could not succeed.

use anyhow::{bail, Result};

use crate::cli::{ObjectCheckArgs, ObjectCommand};
use crate::grasp::check::{check_object, ObjectCheck, HEADINGS_DEG};
use crate::grasp::planning::problem::PlannerParams;
use crate::perception::model::ObjectModel;
use crate::world::joints::FINGERS;

/// Links listed by clearance, nearest first.
const NEAREST_LINKS: usize = 6;

pub fn run(c: ObjectCommand) -> Result<()> {
    match c {
        ObjectCommand::Check(a) => check(a),
    }
}

fn check(a: ObjectCheckArgs) -> Result<()> {
    // loading validates the MJCF (numbers, composition) and the grasp file
    let m = ObjectModel::new(&a.object, &a.mjcf, 1)?;
    println!(
        "object       {} ({}, grasp file {}): files valid",
        m.spec.name,
        m.spec.xml.display(),
        m.spec.grasp_file.display()
    );
    let c = check_object(&m, &PlannerParams::default())?;
    report(&c);
    let problems = c.problems();
    if problems.is_empty() {
        println!("verdict      no problem found");
        return Ok(());
    }
    for p in &problems {
        println!("problem      {p}");
    }
    bail!(
        "object {}: {} problem(s), listed above",
        c.name,
        problems.len()
    )
}

fn mm(x: f64) -> String {
    format!("{:.1} mm", x * 1e3)
}

fn report(c: &ObjectCheck) {
    let [ex, ey, ez] = c.extent;
    println!(
        "size         {:.0} × {:.0} × {:.0} mm (model cloud, object x y z); pre-grasp hand opening, thumb to index/middle/ring/little tip: {:.0} / {:.0} / {:.0} / {:.0} mm",
        ex * 1e3,
        ey * 1e3,
        ez * 1e3,
        c.opening[0] * 1e3,
        c.opening[1] * 1e3,
        c.opening[2] * 1e3,
        c.opening[3] * 1e3
    );
    let n = c.placements.len();
    let reach = c.placements.iter().filter(|p| p.reachable).count();
    let home = c
        .placements
        .iter()
        .filter(|p| p.home_contact.is_none())
        .count();
    println!(
        "placements   {n} (3 × 3 points of the placement region × headings {HEADINGS_DEG:?}°): grasp reachable in {reach}/{n}, home pose free in {home}/{n}"
    );
    for p in c
        .placements
        .iter()
        .filter(|p| !p.reachable || p.home_contact.is_some())
    {
        println!(
            "             x {:+.2} y {:+.2} m, heading {:3.0}°: {}{}",
            p.x,
            p.y,
            p.heading_deg,
            if p.reachable {
                "reachable"
            } else {
                "UNREACHABLE"
            },
            p.home_contact.map_or(String::new(), |d| format!(
                ", home pose penetrates {}",
                mm(d)
            ))
        );
    }
    let near = |v: &[crate::grasp::check::Clearance]| -> String {
        v.iter()
            .take(NEAREST_LINKS)
            .map(|l| format!("{} {}", l.link, mm(l.clearance)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !c.approach_clearances.is_empty() {
        println!(
            "approach     open hand at the approach start, nearest links (the planner needs ≥ {}): {}",
            mm(c.safety_radius),
            near(&c.approach_clearances)
        );
    }
    if c.clearances.is_empty() {
        println!("target grasp unreachable at the central placement: no clearances");
        return;
    }
    println!(
        "open hand    at the target wrist pose, nearest links (the guarded approach needs ≥ {}): {}",
        mm(c.terminal_radius),
        near(&c.clearances)
    );
    let closed: Vec<String> = c
        .closed_contacts
        .iter()
        .map(|l| format!("{} {}", l.link, mm(l.clearance)))
        .collect();
    println!(
        "closed hand  at the grasp's joint targets (the servos stop at the surface), links touching the object (depth at the targets): {}",
        if closed.is_empty() {
            "none".into()
        } else {
            closed.join(", ")
        }
    );
    let gaps: Vec<String> = FINGERS
        .iter()
        .zip(c.fingertip_gaps)
        .map(|(f, g)| format!("{f} {}", mm(g)))
        .collect();
    println!(
        "fingertips   distance from the model surface at the grasp: {}",
        gaps.join(", ")
    );
}
