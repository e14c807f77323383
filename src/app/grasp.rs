//! `spamplan grasp`: one grasp trial (§7.4.2) — perceive the object, then run
//! each requested strategy from the same belief and ground truth, print one
//! line per iteration and a summary per strategy, and draw the belief before
//! and after every update.

use std::path::PathBuf;

use anyhow::{bail, Context as _, Result};

use crate::belief::observation::ContactModel;
use crate::cli::{ContactModelName, GraspArgs, SensingArgs, TerminalArgs};
use crate::grasp::holding;
use crate::grasp::planning::planner::goal_config;
use crate::grasp::planning::probe::ProbeParams;
use crate::grasp::scenario::{ObjectModel, Scenario};
use crate::grasp::scoring::{fmt_error, GRASP_TOLERANCE_DEG, GRASP_TOLERANCE_M};
use crate::grasp::strategy::{
    Iteration, ReplanFrom, Strategy, StrategyOutcome, StrategyParams, EXPLAINED_CONTACT_ESS,
};
use crate::grasp::trial::{run_trial, GraspTrial, TrialCondition};
use crate::perception::calibration::Calibration;
use crate::plot::belief::draw_update;

/// Validated arguments: every check that can fail runs before any simulation.
fn params_of(a: &GraspArgs) -> Result<(Vec<Strategy>, StrategyParams)> {
    let strategies = Strategy::parse_list(&a.strategy).map_err(anyhow::Error::msg)?;
    let replan_from: ReplanFrom = a.replan_from.parse().map_err(anyhow::Error::msg)?;
    if a.max_iterations == 0 {
        bail!("--max-iterations must be at least 1");
    }
    let mut p = StrategyParams {
        max_iterations: a.max_iterations as usize,
        replan_from,
        keep_beliefs: true,
        ..StrategyParams::default()
    };
    p.exec.glued = a.glued;
    terminal(&mut p, &a.terminal);
    sensing(&mut p, &a.sensing);
    Ok((strategies, p))
}

/// `--grasp-check MM`, `--no-holding-check`, `--close-near-grasp`,
/// `--confirm-grasp` (at the bench's grasp tolerance) and
/// `--pass-explained-contacts` onto `p` (`grasp` and `bench`).
pub(super) fn terminal(p: &mut StrategyParams, t: &TerminalArgs) {
    if let Some(mm) = t.grasp_check {
        p.grasp_check_m = mm * 1e-3;
    }
    p.check_holding = !t.no_holding_check;
    if t.close_near_grasp {
        p.close_near_grasp = Some((GRASP_TOLERANCE_M, GRASP_TOLERANCE_DEG));
    }
    if t.confirm_grasp {
        p.confirm_grasp = Some((GRASP_TOLERANCE_M, GRASP_TOLERANCE_DEG));
    }
    if t.pass_explained_contacts {
        p.pass_explained_contact = Some(EXPLAINED_CONTACT_ESS);
    }
}

/// `--contact-model`, `--ig-model`, `--approach-choice`, `--probe` and `--moves` onto `p` (`grasp` and
/// `bench`), each model with its own parameters.
pub(super) fn sensing(p: &mut StrategyParams, s: &SensingArgs) {
    let model = |m: ContactModelName| match m {
        ContactModelName::Fingertip => ContactModel::Fingertip,
        ContactModelName::Links => ContactModel::FingerLinks,
    };
    *p = p
        .with_contact_model(model(s.contact_model))
        .with_information_model(model(s.ig_model.unwrap_or(s.contact_model)));
    p.planner.approach_choice = s.approach_choice;
    if s.probe {
        p.probe = Some(ProbeParams::default());
    }
    p.update.moves = s.moves;
}

pub fn run(a: GraspArgs) -> Result<()> {
    let (strategies, params) = params_of(&a)?;
    let mut model = ObjectModel::new(&a.object, &a.mjcf, a.seed)?;
    if let Some(r) = holding::prepare(&mut model, &params, a.seed) {
        println!("holding   {}", holding::report(&model.spec.name, &r));
    }
    let views = (a.views > 0).then_some(a.views as usize);
    check_reachable(&model, &params, a.seed)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let condition = TrialCondition {
        views,
        calibration: Calibration {
            draws: a.belief_draws,
            ..Calibration::new(a.pose_error)
        },
        estimator: super::perceive::estimator(a.estimator),
    };
    let (s, trial) = run_trial(
        &model,
        &condition,
        a.seed,
        &strategies,
        &params,
        &mut print_iteration,
    )?;
    println!(
        "object    {} at ({:.3}, {:.3}, {:.3}); {} view(s), coverage {:.0} %",
        trial.object,
        s.truth.translation.x,
        s.truth.translation.y,
        s.truth.translation.z,
        trial.views,
        trial.coverage * 100.0
    );
    let mut written: Vec<PathBuf> = Vec::new();
    for o in &trial.outcomes {
        print_outcome(o);
        draw_updates(&a, &s, &trial, o, &mut written)?;
    }
    for p in &written {
        println!("wrote     {}", p.display());
    }
    Ok(())
}

/// Refuses an object whose grasp file the arm cannot reach where the object
/// stands.
fn check_reachable(model: &ObjectModel, params: &StrategyParams, seed: u64) -> Result<()> {
    let probe = crate::grasp::scenario::Scenario::perceive(model, None, seed)?;
    if goal_config(
        &probe.world,
        &probe.object,
        &probe.truth,
        &params.planner.ik,
    )
    .is_none()
    {
        bail!(
            "the grasp of {} ({}) is unreachable by the arm at the object's pose",
            model.spec.name,
            model.spec.grasp_file.display()
        );
    }
    drop(probe);
    Ok(())
}

/// One line per strategy iteration: the plan, how the episode ended, the
/// fingers in contact and the estimate's error.
fn print_iteration(st: Strategy, it: &Iteration) {
    let plan = match (&it.plan_why, it.plan_reason()) {
        (Some(why), _) => format!("{:?} ({why}) in {:.2} s", it.plan_status, it.plan_time),
        (None, Some(reason)) => format!("{:?} ({reason}) in {:.2} s", it.plan_status, it.plan_time),
        (None, None) => format!("{:?} in {:.2} s", it.plan_status, it.plan_time),
    };
    let fingers: Vec<&str> = (0..5)
        .filter(|&f| it.fingers[f])
        .map(|f| crate::world::joints::FINGERS[f])
        .collect();
    let update = if it.updated {
        format!(
            "; estimate error {} → {}{}",
            fmt_error(&it.error_before),
            fmt_error(&it.error_after),
            if it.recovered { " (re-seeded)" } else { "" }
        )
    } else {
        format!("; estimate error {}", fmt_error(&it.error_before))
    };
    println!(
        "{:<10} iteration {:>2}: plan {plan}; {} [{}]{}{update}",
        st.name(),
        it.index,
        it.end.name(),
        fingers.join(","),
        match it.touched {
            Some(t) => format!(" touched {t:?}"),
            None => String::new(),
        },
    );
}

/// The summary line of one strategy: SUCCESS is the thesis's (converged to
/// the target grasp within 2 cm / 10° and lifted, as the bench's `success`);
/// a lift elsewhere says so.
fn print_outcome(o: &StrategyOutcome) {
    let verdict = match (o.success, o.converged()) {
        (true, true) => "SUCCESS".to_string(),
        (true, false) => format!(
            "FAILURE (lifted, but not at the target grasp: tolerance {:.0} mm / {:.0}°)",
            GRASP_TOLERANCE_M * 1e3,
            GRASP_TOLERANCE_DEG
        ),
        (false, _) => "FAILURE".to_string(),
    };
    println!(
        "{:<10} {}: {} iteration(s); error initial {} final {}; grasp error {:.1} mm / {:.1}°; quality {}; plan {:.2} s; total {:.2} s{}",
        o.strategy.label(),
        verdict,
        o.iterations.len(),
        fmt_error(&o.initial_error),
        fmt_error(&o.final_error),
        o.grasp_error_linear * 1e3,
        o.grasp_error_deg,
        o.quality.map_or("-".to_string(), |q| format!("{q:.3e}")),
        o.plan_time,
        o.total_time,
        if o.success {
            String::new()
        } else {
            format!(" [{}{}]", o.status.name(), o.lift.as_ref().map_or(String::new(), |l| format!(": {}", l.note)))
        }
    );
}

/// The belief before and after every update of strategy outcome `o`, one
/// image per iteration with a snapshot, added to `written`.
fn draw_updates(
    a: &GraspArgs,
    s: &Scenario,
    trial: &GraspTrial,
    o: &StrategyOutcome,
    written: &mut Vec<PathBuf>,
) -> Result<()> {
    for it in &o.iterations {
        let Some(snap) = &it.snapshot else { continue };
        let png = a.out.join(format!(
            "grasp_{}_{}_{}_it{}.png",
            trial.object,
            a.seed,
            o.strategy.name(),
            it.index
        ));
        let title = format!(
            "{} {} iteration {}: {} — error {} → {}",
            trial.object,
            o.strategy.label(),
            it.index,
            it.end.name(),
            fmt_error(&it.error_before),
            fmt_error(&it.error_after)
        );
        draw_update(&png, &title, s, snap)?;
        written.push(png);
    }
    Ok(())
}
