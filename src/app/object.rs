//! `spamplan object check`: an object and its grasp file, validated and
//! measured in the grasp world ([`crate::grasp::check`]), as a report; exits
//! non-zero with the list of problems when a sweep could not succeed.
//! `spamplan object grasp`: a target grasp searched in MuJoCo
//! ([`crate::grasp::synthesis`]), written as the object's grasp file.

use anyhow::{bail, Result};

use crate::cli::{ObjectCheckArgs, ObjectCommand, ObjectGraspArgs};
use crate::grasp::check::{check_object, ObjectCheck, HEADINGS_DEG};
use crate::grasp::holding;
use crate::grasp::planning::problem::PlannerParams;
use crate::grasp::synthesis::grasp_file::{grasp_file_text, scores_line};
use crate::grasp::synthesis::{full_scores, synthesize, SynthesisParams};
use crate::perception::model::ObjectModel;
use crate::perception::params::PerceptionParams;
use crate::plot::hand_check::draw_hand_check;
use crate::world::joints::FINGERS;
use crate::world::joints::NUM_HAND;
use crate::world::object::{Grasp, GraspSpec, HandJoints, ObjectSpec, PreGrasp};

/// Links listed by clearance, nearest first.
const NEAREST_LINKS: usize = 6;

pub fn run(c: ObjectCommand) -> Result<()> {
    match c {
        ObjectCommand::Check(a) => check(a),
        ObjectCommand::Grasp(a) => grasp(a),
    }
}

/// A stand-in grasp for an object without a grasp file (the search never
/// reads it; an object model needs some grasp to be built): the open hand
/// above the origin, 7 model views.
fn stand_in() -> GraspSpec {
    let open = HandJoints::from_array(&[0.0; NUM_HAND]);
    GraspSpec {
        model_views: 7,
        grasp: Grasp {
            wrist_pos: [0.0, 0.0, 0.3],
            wrist_quat: [0.0, 1.0, 0.0, 0.0],
            joints: open,
        },
        pregrasp: PreGrasp {
            wrist_offset: [0.0, 0.0, 0.1],
            joints: open,
        },
        holding: None,
    }
}

fn grasp(a: ObjectGraspArgs) -> Result<()> {
    if !(a.budget.is_finite() && a.budget > 0.0) {
        bail!(
            "--budget must be a positive number of seconds, got {}",
            a.budget
        );
    }
    let mjcf = crate::world::scenes::mjcf_dir(&a.mjcf)?;
    let xml = ObjectSpec::xml_path(&a.object, &mjcf.join("objects"))?;
    let bare = ObjectSpec::with_grasp(&xml, stand_in())?;
    let out = a.out.clone().unwrap_or_else(|| bare.grasp_file.clone());
    if out.exists() && !a.force {
        bail!(
            "{} exists: --force overwrites it, --out writes elsewhere",
            out.display()
        );
    }
    // the object's own grasp file, if any: its model views, and its grasp
    // scored beside the synthesized one
    let (spec, existing) = if bare.grasp_file.exists() {
        let spec = ObjectSpec::from_xml(&xml)?;
        let g = spec.grasp.clone();
        (spec, Some(g))
    } else {
        (bare, None)
    };
    let name = spec.name.clone();
    let m = ObjectModel::build(spec, &mjcf, PerceptionParams::default(), 1)?;
    let params = SynthesisParams {
        budget: a.budget,
        ..SynthesisParams::default()
    };
    let syn = synthesize(&m, &params, a.seed)?;
    let command = format!("spamplan object grasp {} --seed {}", a.object, a.seed);
    let text = grasp_file_text(&name, &syn, &command);
    GraspSpec::parse(&text, &out)?;
    std::fs::write(&out, &text)
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", out.display()))?;
    println!(
        "search       {} candidates, {} passed reach and clearance, {} closed with thumb + 2 fingers, {} lift-tested, {:.0} s{}",
        syn.generated,
        syn.filtered,
        syn.closed,
        syn.lift_tested,
        syn.seconds,
        if syn.budget_hit { " (cut short by --budget)" } else { "" }
    );
    println!("synthesized  {}", scores_line(&syn.scores));
    if let Some(g) = existing {
        let s = full_scores(&m, &g, a.seed, &params, &[]);
        println!("grasp file   {} (the same tests)", scores_line(&s));
    }
    println!("wrote        {}", out.display());
    Ok(())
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
    picture(&c, &a.out);
    let mut problems = c.problems();
    // the terminal finger test's holding fingers, as the bench measures
    // them: only for a grasp with no problem so far (a named problem is the
    // cause when it never closes)
    if problems.is_empty() {
        match holding::measure_holding(&m, 1) {
            Ok(h) => println!(
                "holding      {}: a re-planning trial re-plans a closing that misses one of them",
                holding::log_line(&m.spec.name, &h)
            ),
            Err(e) => problems.push(format!("{e:#}")),
        }
    }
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

/// Draws the hand at the target grasp into `out` and says where (or why
/// not: the report stands without it).
fn picture(c: &ObjectCheck, out: &std::path::Path) {
    let path = out.join(format!("check_{}.png", c.name));
    let drawn = std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", out.display()))
        .and_then(|_| draw_hand_check(&path, c));
    match drawn {
        Ok(true) => println!("picture      {}", path.display()),
        Ok(false) => {
            println!("picture      none: the target grasp is unreachable at the central placement")
        }
        Err(e) => println!("picture      not drawn: {e:#}"),
    }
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
