//! Ablation of the contact observation model (§6.4.1): which λ / d_max the
//! information-gain cost (planning) and the belief update (filtering) should
//! use. IR3ne is the strategy that uses both, so it runs three times on each
//! scenario:
//!
//! * `split`: the cost with the smooth model (`SMOOTH_OBSERVATION`:
//!   λ = 10 /m, d_max = 10 cm), the update with the sharp one
//!   (`CONTACT_OBSERVATION`: λ = 200 /m, d_max = 3 cm), the default before
//!   this ablation;
//! * `update model for both`: the sharp model for the cost too, the
//!   default since (one contact model);
//! * `planning model for both`: the smooth model for the update too;
//! * `MYCROFT`: the plain cost, for reference.
//!
//! The scenarios are the grasp bench's (`--seed 1`: the same trial and model
//! seeds), so the `update model for both` column repeats the bench's IR3ne
//! rows and `MYCROFT` its MYCROFT rows. Success as the bench's: converged to
//! the target grasp (2 cm / 10°) and lifted. Each variant is compared with
//! the first by exact McNemar on success and a sign test on iterations, on
//! the same scenarios. Prints markdown.
//!
//! `cargo run --release --example sensor_ablation -- [TRIALS] [POSE_ERROR_CM] [VIEWS] [OBJECTS]`
//! (defaults 10, 6, 1, jug,coke_bottle,stapler,spray_bottle).
//! `cargo run --release --example sensor_ablation -- 10 6 1 jug,coke_bottle,stapler,spray_bottle free-space`
//! runs the other study: MYCROFT and IR3ne with the update's free-space
//! test (`FREE_SPACE_DEPTH`) and without it (the default: §6.4.1's distance model alone).
//! `… 10 6 1 jug,coke_bottle,stapler,spray_bottle kernel` runs MYCROFT with
//! the defaults and with the resampling kernel built per mode
//! (`UpdateParams::kernel_mode_deg` = 30°).
//! `… mode-kernel` runs MYCROFT and IR3ne with today's defaults, one
//! kernel against a kernel per mode.
//! `… moves` runs MYCROFT and IR3ne with the sequential filter and with
//! resample-move (`UpdateParams::moves` = 5 sweeps).
//! `… terminal` runs MYCROFT and IR3ne lifting whenever the closed hand
//! holds, and only when the closed fingers also agree with the estimate
//! (`StrategyParams::grasp_check_m` = 1 cm and 4 mm; thesis §7.3.6).
//! `… fitted` runs both with the update's fingertip model and with the
//! finger links fitted to the detector; `… ig-model` IR3ne with the IG
//! cost's fingertip model at its own or the fitted parameters; `… ig-links`
//! IR3ne with the IG cost on the fingertips or on the fitted finger links
//! (the update's model, the default); `… confirm` both lifting after the
//! finger test or only when the closing's update keeps the estimate within
//! the grasp tolerance (`StrategyParams::confirm_grasp`); `… reset` both
//! with the sequential filter alone and with the prior check
//! (`UpdateParams::prior_reset`, `spamplan::belief::reset`);
//! `… first-contact` IR3ne choosing its approach by the A* cost or by the
//! predicted first contact (`ApproachChoice::FirstContact`), MYCROFT beside;
//! `… probe` both with grasp attempts only and with probing closings
//! (`StrategyParams::probe`, `spamplan::grasp::planning::probe`).
//! `… bandwidth` runs both with the kernel's bandwidth by Silverman's rule
//! (the default) and by Liu & West's discount (`Bandwidth::Discount`);
//! `… rot-bandwidth` with the discount on the rotation block only.
//! `… resample-move` runs both with today's defaults, the sequential filter
//! against resample-move (`UpdateParams::moves` = 5 sweeps).
//! A sixth argument starts at that trial index of the bench's scenarios
//! (`… 20 6 1 stapler probe 20`: its trials 20–39), for a confirmation on
//! scenarios a study's first run has not seen.

#[path = "common/sequential.rs"]
mod sequential;
use sequential::sequential_defaults;
use std::path::Path;

use anyhow::Result;
use rayon::prelude::*;
use spamplan::belief::kernel::{Bandwidth, LIU_WEST_DELTA};
use spamplan::belief::observation::{
    ContactModel, ObservationParams, CONTACT_OBSERVATION, SMOOTH_OBSERVATION,
};
use spamplan::belief::update::{UpdateParams, FREE_SPACE_DEPTH};

/// The kernel study's mode (degrees): twice the estimator's 15° merge
/// threshold, so one mode holds what the estimator would call one heading.
const KERNEL_MODE_DEG: f64 = 30.0;
/// The moves study's sweeps per update.
const MOVE_SWEEPS: usize = 5;
/// The terminal study's looser tolerance (m) of the closed fingers against
/// the estimate; the tighter one is the library's `GRASP_CHECK_M` (4 mm).
const GRASP_CHECK_LOOSE_M: f64 = 0.01;
use spamplan::bench::grasp::{model_seed, trial_seed, GRASP_TOLERANCE_DEG, GRASP_TOLERANCE_M};
use spamplan::bench::paired::{mcnemar_exact, p_is, paired_proportion_diff_ci95, sign_test};
use spamplan::bench::summary::KNOCKED_OVER_DEG;
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::planning::first_contact::ApproachChoice;
use spamplan::grasp::planning::probe::ProbeParams;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::{
    IterationEnd, Strategy, StrategyOutcome, StrategyParams, GRASP_CHECK_M,
};
use spamplan::perception::calibration::Calibration;

/// One variant: its name, strategy and parameters.
type Variant = (String, Strategy, StrategyParams);

/// The paired studies' four variants: MYCROFT then IR3ne, each with `a`
/// (the one its other variant is compared with) and then `b`, named
/// "STRATEGY, label".
fn per_strategy(a: (&str, StrategyParams), b: (&str, StrategyParams)) -> Vec<Variant> {
    [Strategy::MYCROFT, Strategy::IR3NE]
        .into_iter()
        .flat_map(|st| [a, b].map(|(label, p)| (format!("{}, {label}", st.label()), st, p)))
        .collect()
}

/// Static names onto [`Variant`]s.
fn named(v: Vec<(&str, Strategy, StrategyParams)>) -> Vec<Variant> {
    v.into_iter()
        .map(|(name, st, p)| (name.to_string(), st, p))
        .collect()
}

/// One study: its name on the command line, the heading of its report,
/// and whether its variants are [`per_strategy`] pairs (each strategy's
/// second variant compared with its first) rather than all compared with
/// the first.
struct Study {
    name: &'static str,
    title: &'static str,
    paired: bool,
}

/// Every study, in the order the usage lists them.
const STUDIES: &[Study] = &[
    Study {
        name: "model",
        title: "Contact observation model: IR3ne with three model pairs, MYCROFT beside them",
        paired: false,
    },
    Study {
        name: "free-space",
        title: "Free space in the belief update: MYCROFT and IR3ne with and without it",
        paired: false,
    },
    Study {
        name: "kernel",
        title: "The resampling kernel: one for the belief, or one per heading mode",
        paired: false,
    },
    Study {
        name: "mode-kernel",
        title: "The resampling kernel with the current defaults: one for the belief, or one per heading mode",
        paired: true,
    },
    Study {
        name: "moves",
        title: "The belief update: the sequential filter, or resample-move against the prior and every reading",
        paired: false,
    },
    Study {
        name: "terminal",
        title: "The terminal condition: lift when thumb + a finger hold, or only when the closed fingers agree with the estimate",
        paired: false,
    },
    Study {
        name: "fitted",
        title: "The update's contact model: the fingertip pad (§6.4.1), or the finger links fitted to the detector",
        paired: true,
    },
    Study {
        name: "ig-model",
        title: "The IG cost's contact model with the default update: its own parameters, or the update's fitted ones",
        paired: false,
    },
    Study {
        name: "ig-links",
        title: "The IG cost's contact model with the default update: the fingertip pads, or the update's fitted finger links",
        paired: false,
    },
    Study {
        name: "confirm",
        title: "The terminal condition under the updated belief: lift after the finger test, or only when the closing's update keeps the estimate within the grasp tolerance",
        paired: true,
    },
    Study {
        name: "reset",
        title: "The belief update: the sequential filter alone, or checked against the perception prior weighted by every reading and reset to it when the prior explains the readings better",
        paired: true,
    },
    Study {
        name: "first-contact",
        title: "IR3ne's approach: chosen by the A* cost (eq. 6.6), or by the entropy of the predicted first contact over the planning hypotheses (Hsiao, Kaelbling & Lozano-Pérez 2010); MYCROFT beside them",
        paired: false,
    },
    Study {
        name: "probe",
        title: "Probing closings: up to two closings away from the target grasp, each where the predicted finger contacts differ most over the belief and more than at the grasp (`spamplan::grasp::planning::probe`), or grasp attempts only",
        paired: true,
    },
    Study {
        name: "bandwidth",
        title: "The resampling kernel's bandwidth: h by Silverman's rule (≈ 0.50 for 500 particles), or by Liu & West's discount δ = 0.98 (h ≈ 0.14)",
        paired: true,
    },
    Study {
        name: "resample-move",
        title: "The belief update with the current defaults: the sequential filter, or resample-move against the prior and every reading",
        paired: true,
    },
    Study {
        name: "rot-bandwidth",
        title: "The resampling kernel's bandwidth on rotation: h by Silverman's rule (≈ 0.50 for 500 particles) on both blocks, or Liu & West's discount δ = 0.98 (h ≈ 0.14) on the rotation block and Silverman's on position",
        paired: true,
    },
];

/// The study's variants (built from the two models explicitly, so the
/// variants do not move with the defaults). The first is the one the others
/// are compared with, or in the paired studies ([`per_strategy`]) each
/// strategy's first.
fn variants(study: &str) -> Vec<Variant> {
    // every study but `fitted` was measured with the fingertip model, the
    // default until that study
    let tips = sequential_defaults()
        .with_contact_model(ContactModel::Fingertip)
        .with_information_model(ContactModel::Fingertip);
    let mut split = tips;
    split.planner.observation = SMOOTH_OBSERVATION;
    split.observation = CONTACT_OBSERVATION;
    if study == "kernel" {
        // the current defaults (one contact model), with one kernel or a kernel per mode
        let (mut mode, global) = (tips, tips);
        assert!(
            global.update.kernel_mode_deg.is_infinite(),
            "default: one kernel"
        );
        mode.update.kernel_mode_deg = KERNEL_MODE_DEG;
        return named(vec![
            ("MYCROFT, one kernel", Strategy::MYCROFT, global),
            ("MYCROFT, kernel per mode", Strategy::MYCROFT, mode),
        ]);
    }
    if study == "mode-kernel" {
        // the current defaults (fitted finger links, finger test), with one
        // kernel or a kernel per mode
        let global = sequential_defaults();
        assert!(
            global.update.kernel_mode_deg.is_infinite(),
            "default: one kernel"
        );
        let mut mode = global;
        mode.update.kernel_mode_deg = KERNEL_MODE_DEG;
        return per_strategy(("one kernel", global), ("kernel per mode", mode));
    }
    if study == "moves" {
        // the sequential filter against resample-move (prior × every reading)
        let seq = tips;
        let (mut seq_f, mut rm, mut rm_f) = (seq, seq, seq);
        seq_f.update.contact_model = ContactModel::FingerLinks;
        rm.update.moves = MOVE_SWEEPS;
        rm_f.update.moves = MOVE_SWEEPS;
        rm_f.update.contact_model = ContactModel::FingerLinks;
        return named(vec![
            ("MYCROFT, fingertip, sequential", Strategy::MYCROFT, seq),
            (
                "MYCROFT, finger links, sequential",
                Strategy::MYCROFT,
                seq_f,
            ),
            ("MYCROFT, fingertip, resample-move", Strategy::MYCROFT, rm),
            (
                "MYCROFT, finger links, resample-move",
                Strategy::MYCROFT,
                rm_f,
            ),
        ]);
    }
    if study == "terminal" {
        // lift whenever thumb + a finger hold, or only when the fingers agree with the estimate
        let off = StrategyParams {
            grasp_check_m: f64::INFINITY,
            check_holding: false,
            ..tips
        };
        let (mut on, mut tight, mut tight_f) = (off, off, off);
        on.grasp_check_m = GRASP_CHECK_LOOSE_M;
        tight.grasp_check_m = GRASP_CHECK_M;
        tight_f.grasp_check_m = GRASP_CHECK_M;
        tight_f.update.contact_model = ContactModel::FingerLinks;
        return named(vec![
            ("MYCROFT, lift when held", Strategy::MYCROFT, off),
            (
                "MYCROFT, held and agreeing within 1 cm",
                Strategy::MYCROFT,
                on,
            ),
            (
                "MYCROFT, held and agreeing within 4 mm",
                Strategy::MYCROFT,
                tight,
            ),
            (
                "MYCROFT, agreeing within 4 mm, finger links",
                Strategy::MYCROFT,
                tight_f,
            ),
            ("IR3ne, lift when held", Strategy::IR3NE, off),
            (
                "IR3ne, held and agreeing within 4 mm",
                Strategy::IR3NE,
                tight,
            ),
        ]);
    }
    if study == "fitted" {
        // the fingertip model (defaults) against the finger-link model fitted to the detector
        let links = tips.with_contact_model(ContactModel::FingerLinks);
        return per_strategy(
            ("fingertip model", tips),
            ("fitted finger-link model", links),
        );
    }
    if study == "ig-model" {
        // the default update (fitted finger links); the IG cost's fingertip
        // model with its own parameters or with the update's fitted ones
        let own = sequential_defaults().with_information_model(ContactModel::Fingertip);
        let mut fitted = own;
        fitted.planner.observation = own.observation;
        return named(vec![
            ("IR3ne, IG fingertip model", Strategy::IR3NE, own),
            (
                "IR3ne, IG fingertip model with the fitted parameters",
                Strategy::IR3NE,
                fitted,
            ),
        ]);
    }
    if study == "bandwidth" || study == "rot-bandwidth" {
        // the defaults, with Liu & West's discount on both blocks or on rotation only
        let silverman = sequential_defaults();
        assert_eq!(
            (
                silverman.update.kernel_bandwidth,
                silverman.update.kernel_bandwidth_rot
            ),
            (Bandwidth::Silverman, Bandwidth::Silverman)
        );
        let mut discount = silverman;
        discount.update.kernel_bandwidth_rot = Bandwidth::Discount(LIU_WEST_DELTA);
        let label = if study == "bandwidth" {
            discount.update.kernel_bandwidth = Bandwidth::Discount(LIU_WEST_DELTA);
            "kernel h by Liu–West δ = 0.98"
        } else {
            "rotation h by Liu–West δ = 0.98"
        };
        return per_strategy(
            ("kernel h by Silverman's rule", silverman),
            (label, discount),
        );
    }
    if study == "resample-move" {
        // the defaults (fitted finger links, finger test), with the
        // sequential filter or with resample-move
        let seq = sequential_defaults();
        let mut rm = seq;
        rm.update.moves = MOVE_SWEEPS;
        return per_strategy(("sequential filter", seq), ("resample-move", rm));
    }
    if study == "probe" {
        // the defaults, with and without probing closings
        let plain = sequential_defaults();
        let probe = StrategyParams {
            probe: Some(ProbeParams::default()),
            ..plain
        };
        return per_strategy(
            ("grasp attempts only", plain),
            ("with probing closings", probe),
        );
    }
    if study == "reset" {
        // the defaults, with and without the check against prior × readings
        let plain = sequential_defaults();
        let reset = StrategyParams {
            update: UpdateParams {
                prior_reset: true,
                ..plain.update
            },
            ..plain
        };
        return per_strategy(
            ("sequential filter", plain),
            ("with the prior check", reset),
        );
    }
    if study == "confirm" {
        // the defaults, lifting after the finger test or only when the belief
        // updated with the closing keeps the estimate within the grasp tolerance
        let lift = sequential_defaults();
        let confirm = StrategyParams {
            confirm_grasp: Some((GRASP_TOLERANCE_M, GRASP_TOLERANCE_DEG)),
            ..lift
        };
        return per_strategy(
            ("lift after the finger test", lift),
            ("confirm under the updated belief", confirm),
        );
    }
    if study == "first-contact" {
        // the defaults; IR3ne's approach by the A* cost, or by the entropy of
        // the predicted first contact, and MYCROFT beside them
        let cost = sequential_defaults();
        let mut contact = cost;
        contact.planner.approach_choice = ApproachChoice::FirstContact;
        return named(vec![
            ("IR3ne, approach by the A* cost", Strategy::IR3NE, cost),
            ("IR3ne, approach by first contact", Strategy::IR3NE, contact),
            ("MYCROFT", Strategy::MYCROFT, cost),
        ]);
    }
    if study == "ig-links" {
        // the default update (fitted finger links); the IG cost's fingertip
        // model, or the update's finger-link model with its fitted parameters
        let tips_ig = sequential_defaults().with_information_model(ContactModel::Fingertip);
        let links_ig = tips_ig.with_information_model(ContactModel::FingerLinks);
        return named(vec![
            ("IR3ne, IG fingertip model", Strategy::IR3NE, tips_ig),
            ("IR3ne, IG finger-link model", Strategy::IR3NE, links_ig),
        ]);
    }
    if study == "free-space" {
        let (mut on, mut off) = (split, split);
        on.update.free_space_depth = FREE_SPACE_DEPTH;
        off.update.free_space_depth = f64::INFINITY;
        return named(vec![
            ("MYCROFT, free space", Strategy::MYCROFT, on),
            ("MYCROFT, distance only", Strategy::MYCROFT, off),
            ("IR3ne, free space", Strategy::IR3NE, on),
            ("IR3ne, distance only", Strategy::IR3NE, off),
        ]);
    }
    let mut update_both = split;
    update_both.planner.observation = CONTACT_OBSERVATION;
    let mut planning_both = split;
    planning_both.observation = SMOOTH_OBSERVATION;
    named(vec![
        ("split", Strategy::IR3NE, split),
        ("update model for both", Strategy::IR3NE, update_both),
        ("planning model for both", Strategy::IR3NE, planning_both),
        ("MYCROFT", Strategy::MYCROFT, split),
    ])
}

fn free_space_text(p: &StrategyParams) -> String {
    if p.update.free_space_depth.is_finite() {
        format!("{} cm", p.update.free_space_depth * 100.0)
    } else {
        "off".to_string()
    }
}

fn model_text(m: ContactModel, o: &ObservationParams) -> String {
    let what = match m {
        ContactModel::Fingertip => "fingertips",
        ContactModel::FingerLinks => "finger links",
    };
    if o.eta == 1.0 {
        format!(
            "{what}, λ = {} /m, d_max = {} cm",
            o.lambda,
            o.d_max * 100.0
        )
    } else {
        format!(
            "{what}, η = {}, λ = {} /m, d_max = {} cm",
            o.eta,
            o.lambda,
            o.d_max * 100.0
        )
    }
}

/// What one run measured.
#[derive(Clone, Copy)]
struct Run {
    success: bool,
    lifted: bool,
    iterations: f64,
    /// Linear error (m) of the last estimate.
    final_error: f64,
    /// Rotation error (degrees) of the last estimate.
    final_rot_deg: f64,
    /// Contact updates, and how many brought the estimate closer.
    updates: usize,
    closer: usize,
    /// Updates that brought the estimate's rotation closer.
    closer_rot: usize,
    /// Updates after which the belief was reset to the prior's posterior.
    resets: usize,
    /// Probing closings, and those whose update brought the estimate closer.
    probes: usize,
    probes_closer: usize,
    /// Where the object was when the last plan began: moved by more than
    /// the grasp tolerance, and knocked over (the summary's
    /// [`KNOCKED_OVER_DEG`]).
    moved: bool,
    knocked_over: bool,
}

fn run_of(o: &StrategyOutcome) -> Run {
    let updated: Vec<_> = o.iterations.iter().filter(|i| i.updated).collect();
    let probes: Vec<_> = o
        .iterations
        .iter()
        .filter(|i| i.end == IterationEnd::Probe)
        .collect();
    Run {
        success: o.thesis_success(),
        lifted: o.success,
        iterations: o.n_iterations() as f64,
        final_error: o.final_error.trans,
        final_rot_deg: o.final_error.rot_deg,
        updates: updated.len(),
        closer: updated
            .iter()
            .filter(|i| i.error_after.trans < i.error_before.trans)
            .count(),
        closer_rot: updated
            .iter()
            .filter(|i| i.error_after.rot_deg < i.error_before.rot_deg)
            .count(),
        resets: updated.iter().filter(|i| i.reset).count(),
        probes: probes.len(),
        probes_closer: probes
            .iter()
            .filter(|i| i.updated && i.error_after.trans < i.error_before.trans)
            .count(),
        moved: o
            .iterations
            .last()
            .is_some_and(|i| i.object_moved > GRASP_TOLERANCE_M),
        knocked_over: o
            .iterations
            .last()
            .is_some_and(|i| i.object_tilt_deg > KNOCKED_OVER_DEG),
    }
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let trials: usize = a.get(1).map_or(Ok(10), |s| s.parse())?;
    let cm: f64 = a.get(2).map_or(Ok(6.0), |s| s.parse())?;
    let views: usize = a.get(3).map_or(Ok(1), |s| s.parse())?;
    let study = a.get(5).map_or("model", |s| s.as_str());
    // the first of the bench's trial indices (0: the bench's first trials)
    let first: usize = a.get(6).map_or(Ok(0), |s| s.parse())?;
    let Some(study) = STUDIES.iter().find(|s| s.name == study) else {
        let names: Vec<&str> = STUDIES.iter().map(|s| s.name).collect();
        let (last, rest) = names.split_last().expect("studies");
        anyhow::bail!("unknown study {study:?}: {} or {last}", rest.join(", "));
    };
    let objects: Vec<String> = a
        .get(4)
        .map_or("jug,coke_bottle,stapler,spray_bottle", |s| s.as_str())
        .split(',')
        .map(String::from)
        .collect();
    let mjcf = Path::new("mjcf");
    let variants = variants(study.name);
    let calibration = Calibration::new(cm);
    // one row per scenario: the runs of every variant, None when perception failed
    let mut rows: Vec<(String, Vec<Run>)> = Vec::new();
    for name in &objects {
        let mut m = ObjectModel::new(name, mjcf, model_seed(1, name))?;
        // the finger test's holding fingers, measured as the bench measures them
        if let Some(r) = holding::prepare(&mut m, &sequential_defaults(), model_seed(1, name)) {
            eprintln!("{}", holding::report(name, &r));
        }
        let done: Vec<Option<Vec<Run>>> = (first..first + trials)
            .into_par_iter()
            .map(|t| {
                let seed = trial_seed(1, name, views, t);
                let s = Scenario::perceive_with(&m, Some(views), &calibration, seed).ok()?;
                Some(
                    variants
                        .iter()
                        .map(|(_, st, p)| run_of(&run_strategy(&s, *st, p, seed)))
                        .collect(),
                )
            })
            .collect();
        for (t, r) in (first..).zip(done) {
            match r {
                Some(r) => rows.push((name.clone(), r)),
                None => eprintln!("{name} trial {t}: no perception"),
            }
        }
        eprintln!("{name}: {trials} trials done");
    }
    report(
        &variants,
        &rows,
        (trials, cm, views, first),
        &objects,
        study,
    );
    Ok(())
}

fn report(
    variants: &[Variant],
    rows: &[(String, Vec<Run>)],
    (trials, cm, views, first): (usize, f64, usize, usize),
    objects: &[String],
    spec: &Study,
) {
    let study = spec.name;
    let n = rows.len();
    println!("# {}\n", spec.title);
    println!(
        "`cargo run --release --example sensor_ablation -- {trials} {cm} {views} {} {study}{}`: {n} scenarios ({} × {trials} trials, {views} view(s), {cm} cm calibration error; the grasp bench's `--seed 1` scenarios{}). Success = converged to the target grasp ({} cm / {}°) and lifted. Each variant against the first row on the same scenarios: exact McNemar on success (difference with its 95 % interval), sign test on iterations.\n",
        objects.join(","),
        if first > 0 { format!(" {first}") } else { String::new() },
        objects.join(", "),
        if first > 0 {
            format!(", trials {first}–{}", first + trials - 1)
        } else {
            String::new()
        },
        GRASP_TOLERANCE_M * 100.0,
        GRASP_TOLERANCE_DEG
    );
    println!("| variant | IG cost model | update model | free space | success | lifted | mean iterations | median final error (cm / °) | updates closer (position, rotation) | vs first: success | vs first: iterations |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, (name, st, p)) in variants.iter().enumerate() {
        let col: Vec<Run> = rows.iter().map(|(_, r)| r[k]).collect();
        // the paired studies compare each strategy's two variants; the others compare with the first row
        let b0 = if spec.paired { k - k % 2 } else { 0 };
        let base: Vec<Run> = rows.iter().map(|(_, r)| r[b0]).collect();
        let ok = col.iter().filter(|r| r.success).count();
        let lifted = col.iter().filter(|r| r.lifted).count();
        let its: Vec<f64> = col.iter().map(|r| r.iterations).collect();
        let upd: usize = col.iter().map(|r| r.updates).sum();
        let closer: usize = col.iter().map(|r| r.closer).sum();
        let closer_rot: usize = col.iter().map(|r| r.closer_rot).sum();
        let (vs_s, vs_i) = if k == b0 {
            ("–".to_string(), "–".to_string())
        } else {
            let ab = (0..n)
                .filter(|&i| col[i].success && !base[i].success)
                .count();
            let ba = (0..n)
                .filter(|&i| !col[i].success && base[i].success)
                .count();
            let (d, lo, hi) = paired_proportion_diff_ci95(n, ab, ba);
            let b_its: Vec<f64> = base.iter().map(|r| r.iterations).collect();
            let st = sign_test(&its, &b_its);
            (
                format!(
                    "discordant {ab} vs {ba}, {:+.0} pp [{:+.0}, {:+.0}], {}",
                    100.0 * d,
                    100.0 * lo,
                    100.0 * hi,
                    p_is(mcnemar_exact(ab, ba))
                ),
                format!(
                    "more {} / fewer {} / tied {}, {}",
                    st.n_pos,
                    st.n_neg,
                    st.n_zero,
                    p_is(st.p_value)
                ),
            )
        };
        println!(
            "| {name} | {} | {} | {} | {ok}/{n} | {lifted}/{n} | {:.2} | {:.1} / {:.1} | {closer}/{upd}, {closer_rot}/{upd} | {vs_s} | {vs_i} |",
            if *st == Strategy::MYCROFT {
                "– (plain cost)".to_string()
            } else {
                model_text(p.planner.cost.contact_model, &p.planner.observation)
            },
            model_text(p.update.contact_model, &p.observation),
            free_space_text(p),
            its.iter().sum::<f64>() / n.max(1) as f64,
            100.0 * median(col.iter().map(|r| r.final_error).collect()),
            median(col.iter().map(|r| r.final_rot_deg).collect()),
        );
    }
    let mycroft = variants.iter().position(|v| v.1 == Strategy::MYCROFT);
    if let Some(mk) = mycroft.filter(|_| study == "model") {
        println!("\nEach IR3ne variant against MYCROFT on the same scenarios (exact McNemar on success):\n");
        for (k, (name, _, _)) in variants.iter().enumerate().filter(|&(k, _)| k != mk) {
            let ab = rows
                .iter()
                .filter(|(_, r)| r[k].success && !r[mk].success)
                .count();
            let ba = rows
                .iter()
                .filter(|(_, r)| !r[k].success && r[mk].success)
                .count();
            let (d, lo, hi) = paired_proportion_diff_ci95(n, ab, ba);
            println!(
                "- {name}: discordant {ab} vs {ba}, {:+.0} pp [{:+.0}, {:+.0}], {}",
                100.0 * d,
                100.0 * lo,
                100.0 * hi,
                p_is(mcnemar_exact(ab, ba))
            );
        }
    }
    if study == "reset" {
        println!("\nResets of the belief to the prior's posterior (updates):\n");
        for (k, (name, _, _)) in variants.iter().enumerate() {
            let resets: usize = rows.iter().map(|(_, r)| r[k].resets).sum();
            let upd: usize = rows.iter().map(|(_, r)| r[k].updates).sum();
            println!("- {name}: {resets} of {upd}");
        }
    }
    if study == "probe" {
        println!("\nProbing closings (those whose update brought the estimate closer):\n");
        for (k, (name, _, _)) in variants.iter().enumerate() {
            let probes: usize = rows.iter().map(|(_, r)| r[k].probes).sum();
            let closer: usize = rows.iter().map(|(_, r)| r[k].probes_closer).sum();
            let moved = rows.iter().filter(|(_, r)| r[k].moved).count();
            let over = rows.iter().filter(|(_, r)| r[k].knocked_over).count();
            println!("- {name}: {probes} in {n} runs ({closer} closer); object moved more than {} cm by the last plan in {moved}, knocked over in {over}", GRASP_TOLERANCE_M * 100.0);
        }
    }
    let names: Vec<&str> = variants.iter().map(|v| v.0.as_str()).collect();
    println!("\nPer object (success, {}):\n", names.join(" / "));
    for o in objects {
        let of: Vec<&Vec<Run>> = rows
            .iter()
            .filter(|(n, _)| n == o)
            .map(|(_, r)| r)
            .collect();
        let counts: Vec<String> = (0..variants.len())
            .map(|k| {
                format!(
                    "{}/{}",
                    of.iter().filter(|r| r[k].success).count(),
                    of.len()
                )
            })
            .collect();
        println!("- {o}: {}", counts.join(" · "));
        if study == "probe" {
            // each strategy's probing variant against its grasp-only one
            for k in [1, 3] {
                let ab = of
                    .iter()
                    .filter(|r| r[k].success && !r[k - 1].success)
                    .count();
                let ba = of
                    .iter()
                    .filter(|r| !r[k].success && r[k - 1].success)
                    .count();
                println!(
                    "  - {}: discordant {ab} vs {ba}, McNemar {}",
                    variants[k].0,
                    p_is(mcnemar_exact(ab, ba))
                );
            }
        }
    }
}

/// The median of `v` (NaN when empty).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}
