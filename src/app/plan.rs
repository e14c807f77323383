//! `spamplan plan`: perceive the object (belief, estimate, k hypotheses), plan
//! one reach-to-grasp trajectory, print status and statistics, draw it.
//!
//! [`Scenario`] (in [`crate::grasp::scenario`]) is the reusable part.

use anyhow::{Context as _, Result};

use crate::cli::PlanArgs;
use crate::grasp::planning::cost::CostKind;
use crate::grasp::planning::planner::PlannerParams;

use crate::grasp::scenario::Scenario;
use crate::plot::plan::draw_plan;

pub fn run(a: PlanArgs) -> Result<()> {
    let s = match a.views {
        0 => Scenario::truth_only(&a.object, &a.mjcf, a.seed)?,
        v => Scenario::new(&a.object, &a.mjcf, v as usize, a.seed)?,
    };
    let kind = if a.ig {
        CostKind::InformationGain
    } else {
        CostKind::Plain
    };
    let est = s.hypotheses.estimate();
    let e = crate::geometry::PoseError::between(est, &s.truth);
    println!(
        "object    {} at ({:.3}, {:.3}, {:.3}); estimate error {}",
        s.object.name,
        s.truth.translation.x,
        s.truth.translation.y,
        s.truth.translation.z,
        crate::grasp::scoring::fmt_error(&e)
    );
    let r = s.plan(kind, &PlannerParams::default(), a.seed);
    let st = &r.stats;
    println!("cost      {kind:?}");
    match &r.why {
        Some(why) => println!("status    {:?}: {why}", r.status),
        None => println!("status    {:?}", r.status),
    }
    println!(
        "stats     samples {}  edges {}  collision checks {}  time {:.3} s  path length {:.3} rad  information Σ(1−J) {:.3}  waypoints {}",
        st.samples,
        st.edges,
        st.collision_checks,
        st.time,
        st.path_length,
        st.information,
        r.trajectory.len()
    );
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let png = a.out.join(format!("plan_{}_{}.png", s.object.name, a.seed));
    draw_plan(&png, &s, &r, kind)?;
    println!("wrote     {}", png.display());
    Ok(())
}
