//! The strategy loop of §6.3 / §7.3 in real MuJoCo (issue 6 items 4, 6, 7):
//! with the true pose known every strategy grasps and lifts; with
//! a belief that is off, the re-planning strategies stop on the detected
//! contact, update the belief towards the truth and re-plan, while
//! ELEMENTARY makes one open-loop attempt; runs are deterministic; the CLI
//! rejects bad input with one line before anything runs.

mod common;

use std::path::Path;

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use spamplan::belief::hypotheses::Hypotheses;
use spamplan::belief::observation::{
    ObservationModel, Touched, CONTACT_OBSERVATION, FITTED_FINGER_OBSERVATION,
};
use spamplan::belief::update::{finger_log_likelihood, log_likelihood};
use spamplan::belief::{Belief, Particle};
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::{IterationEnd, RunStatus, Strategy, StrategyParams, GRASP_CHECK_M};

fn mjcf() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"))
}

const OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn with_the_true_pose_every_strategy_grasps_and_lifts() {
    for name in OBJECTS {
        let m = ObjectModel::new(name, mjcf(), 1).unwrap();
        let s = Scenario::perceive(&m, None, 3).unwrap();
        for st in Strategy::ALL {
            let o = run_strategy(&s, st, &StrategyParams::default(), 3);
            println!(
                "{name} {st}: {:?} in {} iteration(s), quality {:?}, lift {:?}",
                o.status,
                o.iterations.len(),
                o.quality,
                o.lift.as_ref().map(|l| &l.note)
            );
            assert_eq!(o.status, RunStatus::Success, "{name} {st}");
            assert!(o.initial_error.trans < 1e-9);
            // the guarded approach may graze the true object (the planner's
            // cloud model allows 2 mm, ρ_term); a re-planning strategy then
            // stops, updates and goes on from there
            let end = o.iterations.last().unwrap().end;
            if st == Strategy::ELEMENTARY {
                assert_eq!(end, IterationEnd::OpenLoop);
            } else {
                assert_eq!(end, IterationEnd::GraspReached, "{name} {st}");
                assert!(o.iterations.len() <= 3, "{name} {st}");
            }
        }
    }
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn the_terminal_check_accepts_the_closing_at_the_true_pose() {
    // §7.3.6's terminal condition at its measured tolerance (4 mm, `bench
    // --grasp-check 4`): with the true pose known, the closed fingers agree
    // with the estimate, so no closing is re-planned. Not the jug: its
    // model cloud has no inner wall, so fingers in its mouth read as inside
    // the object (GRASP_CHECK_M's doc), which is why the check is off by
    // default.
    let params = StrategyParams {
        grasp_check_m: GRASP_CHECK_M,
        ..StrategyParams::default()
    };
    assert!(StrategyParams::default().grasp_check_m.is_infinite());
    for name in ["coke_bottle", "stapler", "spray_bottle"] {
        let m = ObjectModel::new(name, mjcf(), 1).unwrap();
        let s = Scenario::perceive(&m, None, 3).unwrap();
        let o = run_strategy(&s, Strategy::MYCROFT, &params, 3);
        let ends: Vec<&str> = o.iterations.iter().map(|i| i.end.name()).collect();
        println!("{name}: {:?} {ends:?}", o.status);
        assert_eq!(o.status, RunStatus::Success, "{name} {ends:?}");
        assert!(!ends.contains(&"grasp_mismatch"), "{name} {ends:?}");
    }
}

/// The scenario of `seed` with its belief replaced by 300 particles around
/// a pose 3 cm (and 0.1 rad) off the truth, σ 1 cm / 0.05 rad: the truth is
/// near the belief but not at its estimate.
fn offset_scenario(m: &ObjectModel, seed: u64, dir: f64) -> Scenario {
    let s = Scenario::perceive(m, None, seed).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (np, ny) = (
        Normal::new(0.0, 0.01).unwrap(),
        Normal::new(0.0, 0.05).unwrap(),
    );
    let believed = Translation3::new(0.03 * dir.cos(), 0.03 * dir.sin(), 0.0)
        * s.truth
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.1);
    let particles: Vec<Particle> = (0..300)
        .map(|_| Particle {
            pose: Translation3::new(np.sample(&mut rng), np.sample(&mut rng), 0.0)
                * believed
                * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), ny.sample(&mut rng)),
            weight: 1.0,
        })
        .collect();
    Scenario {
        belief: Belief::new(particles),
        hypotheses: Hypotheses::from_poses(vec![believed]),
        views: 1,
        ..s
    }
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn replanning_strategies_update_on_contact_and_elementary_does_not() {
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let mut contacts = 0;
    let mut improved = 0;
    let mut replanned = 0;
    for (k, seed) in [11u64, 12, 13].into_iter().enumerate() {
        let s = offset_scenario(&m, seed, 1.0 + 2.0 * k as f64);
        let e = run_strategy(&s, Strategy::ELEMENTARY, &StrategyParams::default(), seed);
        assert_eq!(e.iterations.len(), 1, "ELEMENTARY never re-plans");
        assert!(e.iterations.iter().all(|i| !i.updated));
        for st in [Strategy::MYCROFT, Strategy::IR3NE] {
            let o = run_strategy(&s, st, &StrategyParams::default(), seed);
            let ends: Vec<&str> = o.iterations.iter().map(|i| i.end.name()).collect();
            println!(
                "seed {seed} {st}: {:?}, {ends:?}, error {:.1} → {:.1} mm",
                o.status,
                o.initial_error.trans * 1e3,
                o.final_error.trans * 1e3
            );
            assert!(o.initial_error.trans > 0.015);
            for it in o.iterations.iter().filter(|i| i.updated) {
                contacts += 1;
                if it.error_after.trans < it.error_before.trans {
                    improved += 1;
                }
            }
            if o.iterations.len() > 1 {
                replanned += 1;
                // every iteration but the last ended in an unexpected observation
                let n = o.iterations.len();
                assert!(o.iterations[..n - 1].iter().all(|i| matches!(
                    i.end,
                    IterationEnd::Contact | IterationEnd::TooFewContacts
                )));
            }
        }
    }
    println!("{contacts} updates, {improved} lowered the error, {replanned} runs re-planned");
    assert!(replanned >= 3, "a 3 cm offset must cause re-planning");
    assert!(
        contacts > 0 && improved > 0,
        "no update moved the estimate closer"
    );
    // Whether most updates move the estimate closer is a statistical claim:
    // it is judged by the sign test over the grasp bench's contact updates
    // (summary.md, claim 4). On this fixture (the truth 3σ outside the
    // belief) the posterior-shaped kernel lowers the error in 12 of 46.
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_run_depends_only_on_its_seed() {
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let s = offset_scenario(&m, 11, 1.0);
    let p = StrategyParams::default();
    let a = run_strategy(&s, Strategy::MYCROFT, &p, 5);
    let b = run_strategy(&s, Strategy::MYCROFT, &p, 5);
    let key = |o: &spamplan::grasp::strategy::StrategyOutcome| {
        (
            o.status,
            o.iterations
                .iter()
                .map(|i| (i.end, i.exec_steps, i.error_after.trans.to_bits()))
                .collect::<Vec<_>>(),
        )
    };
    assert_eq!(key(&a), key(&b));
}

#[test]
fn bad_grasp_input_is_one_line_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    for (args, needle) in [
        (vec!["grasp", "--strategy", "greedy"], "unknown strategy"),
        (vec!["grasp", "--object", "teapot"], "unknown object"),
        (vec!["grasp", "--max-iterations", "0"], "max-iterations"),
        (vec!["grasp", "--replan-from", "home"], "re-plan start"),
    ] {
        let out = common::spamplan(dir.path()).args(&args).output().unwrap();
        let err = common::one_error_line(&out);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn grasp_command_runs_a_trial_and_draws_each_update() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::spamplan(dir.path())
        .args([
            "grasp",
            "--object",
            "stapler",
            "--views",
            "0",
            "--strategy",
            "mycroft,elementary",
            "--seed",
            "3",
            "--out",
            "pics",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    println!("{text}");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("MYCROFT    SUCCESS"), "{text}");
    assert!(text.contains("ELEMENTARY SUCCESS"), "{text}");
    assert!(
        text.contains("mycroft    iteration  1: plan Exact"),
        "{text}"
    );
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn replan_from_safe_withdraws_to_the_start_and_current_goes_on_from_the_contact() {
    use spamplan::grasp::strategy::ReplanFrom;
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let s = offset_scenario(&m, 11, 1.0);
    let run = |from: ReplanFrom| {
        let p = StrategyParams {
            replan_from: from,
            max_iterations: 2,
            ..StrategyParams::default()
        };
        run_strategy(&s, Strategy::MYCROFT, &p, 11)
    };
    let (safe, current) = (run(ReplanFrom::Safe), run(ReplanFrom::Current));
    for o in [&safe, &current] {
        assert_eq!(o.iterations.len(), 2, "{:?}", o.status);
        assert_eq!(o.iterations[0].end, IterationEnd::Contact);
    }
    let len =
        |o: &spamplan::grasp::strategy::StrategyOutcome, i: usize| o.iterations[i].path_length;
    println!(
        "path length (rad): safe {:.2} then {:.2}; current {:.2} then {:.2}",
        len(&safe, 0),
        len(&safe, 1),
        len(&current, 0),
        len(&current, 1)
    );
    // the first plans are the same; safe's second reaches again from x_root
    assert_eq!(len(&safe, 0), len(&current, 0));
    assert!(len(&safe, 1) > 0.6 * len(&safe, 0));
    assert!(len(&current, 1) < 0.5 * len(&current, 0));
}

/// A lift away from the target grasp is not the thesis's success: the jug
/// seen from one view (seed 3) is estimated 139° off about its axis, and
/// ELEMENTARY lifts it by the rim 15 cm from the target grasp.
#[test]
fn a_lift_away_from_the_target_grasp_is_reported_as_a_failure() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::spamplan(dir.path())
        .args([
            "grasp",
            "--object",
            "jug",
            "--views",
            "1",
            "--strategy",
            "elementary",
        ])
        .args(["--seed", "3", "--out", "pics"])
        .output()
        .unwrap();
    let text = common::stdout_of(&out);
    let line = text
        .lines()
        .find(|l| l.starts_with("ELEMENTARY "))
        .unwrap_or_else(|| panic!("no summary line in {text}"));
    assert!(
        line.contains("FAILURE (lifted, but not at the target grasp: tolerance 20 mm / 10°)"),
        "{line}"
    );
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn the_finger_test_accepts_true_pose_closings_and_re_plans_one_missing_a_holding_finger() {
    // §7.3.6's terminal condition as the bench runs it by default: each
    // object's holding fingers are measured at true-pose placements, and a
    // closing at the true pose holds with all of them, so none is re-planned.
    let params = StrategyParams::default();
    assert!(params.check_holding);
    for name in OBJECTS {
        let mut m = ObjectModel::new(name, mjcf(), 1).unwrap();
        let h = holding::prepare(&mut m, &params, 1).unwrap().unwrap();
        println!("{}", holding::log_line(name, &h));
        assert!(
            h.fingers[0] && h.fingers[1..].iter().any(|&f| f),
            "{name}: {h:?}"
        );
        assert!(
            h.closings >= holding::HOLDING_PLACEMENTS / 2,
            "{name}: {h:?}"
        );
        assert_eq!(m.spec.grasp.holding, Some(h.fingers));
        let s = Scenario::perceive(&m, None, 3).unwrap();
        assert_eq!(s.object.grasp.holding, Some(h.fingers));
        let o = run_strategy(&s, Strategy::MYCROFT, &params, 3);
        let ends: Vec<&str> = o.iterations.iter().map(|i| i.end.name()).collect();
        println!("{name}: {:?} {ends:?}", o.status);
        assert_eq!(o.status, RunStatus::Success, "{name} {ends:?}");
        assert!(!ends.contains(&"grasp_mismatch"), "{name} {ends:?}");
        if name != "coke_bottle" {
            continue;
        }
        // its top grasp leaves the index beside the bottle (the grasp file)
        assert!(!h.fingers[1], "{h:?}");
        // demand the index too: the true-pose closing misses it, so it is an
        // observation the belief is updated on, not a grasp to lift
        let mut s = Scenario::perceive(&m, None, 3).unwrap();
        s.object.grasp.holding = Some([true; 5]);
        let p = StrategyParams {
            max_iterations: 3,
            ..params
        };
        let o = run_strategy(&s, Strategy::MYCROFT, &p, 3);
        let ends: Vec<&str> = o.iterations.iter().map(|i| i.end.name()).collect();
        println!("{name}, index demanded: {:?} {ends:?}", o.status);
        assert_eq!(o.iterations.len(), 3, "{ends:?}");
        for it in &o.iterations[..2] {
            assert_ne!(it.end, IterationEnd::GraspReached, "{ends:?}");
            if it.end == IterationEnd::GraspMismatch {
                assert!(!it.fingers[1] && it.updated, "{ends:?}");
            }
        }
        assert_eq!(o.iterations[0].end, IterationEnd::GraspMismatch, "{ends:?}");
    }
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_contact_near_the_grasp_closes_the_hand_only_when_asked_to() {
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let s = offset_scenario(&m, 11, 1.0);
    let first =
        |p: &StrategyParams| run_strategy(&s, Strategy::MYCROFT, p, 11).iterations[0].clone();
    let default = first(&StrategyParams::default());
    assert_eq!(
        default.end,
        IterationEnd::Contact,
        "the fixture's first approach must meet the object"
    );
    // a tolerance nothing is within: the same iteration as by default
    let tight = first(&StrategyParams {
        close_near_grasp: Some((1e-4, 0.01)),
        ..StrategyParams::default()
    });
    assert_eq!(tight.end, IterationEnd::Contact);
    assert_eq!(tight.exec_steps, default.exec_steps);
    // a tolerance every pose is within: the hand touches, goes on and closes
    let loose = first(&StrategyParams {
        close_near_grasp: Some((1.0, 180.0)),
        ..StrategyParams::default()
    });
    assert!(
        loose.truth_contact,
        "the object was touched on the approach"
    );
    assert_ne!(loose.end, IterationEnd::Contact, "{:?}", loose.end);
    assert!(loose.exec_steps > default.exec_steps);
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_contact_the_belief_explained_lets_the_next_approach_through_only_when_asked_to() {
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let s = offset_scenario(&m, 11, 1.0);
    let two = |pass: Option<f64>| {
        let p = StrategyParams {
            max_iterations: 2,
            pass_explained_contact: pass,
            ..StrategyParams::default()
        };
        run_strategy(&s, Strategy::MYCROFT, &p, 11).iterations
    };
    let default = two(None);
    assert_eq!(
        default[0].end,
        IterationEnd::Contact,
        "the fixture's first approach must meet the object"
    );
    assert!(default[0].updated && default[0].touched == Some(Touched::Object));
    assert_eq!(
        default[1].end,
        IterationEnd::Contact,
        "by default the second approach meets the object again"
    );
    // a fraction no update reaches (ESS ≤ N): the runs of the default
    let never = two(Some(1.1));
    assert_eq!(never.len(), default.len());
    for (a, b) in never.iter().zip(&default) {
        assert_eq!((a.end, a.exec_steps), (b.end, b.exec_steps));
    }
    // every updated object contact counts as explained: the first iteration
    // is the default's, the second goes through its contact and closes
    let always = two(Some(0.0));
    assert_eq!(always[0].end, IterationEnd::Contact);
    assert_eq!(always[0].exec_steps, default[0].exec_steps);
    assert!(
        always[1].truth_contact,
        "the second approach touched the object"
    );
    assert_ne!(always[1].end, IterationEnd::Contact, "{:?}", always[1].end);
    assert!(always[1].exec_steps > default[1].exec_steps);
}

#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn the_fitted_finger_link_model_explains_the_detector_better_than_the_fingertip_model() {
    // the readings of real MuJoCo contact observations, judged at the true
    // pose: the model fitted to the detector must make them likelier than
    // the fingertip model of §6.4.1 does (examples/contact_model_fit.rs)
    let m = ObjectModel::new("stapler", mjcf(), 1).unwrap();
    let params = StrategyParams {
        keep_beliefs: true,
        ..StrategyParams::default()
    };
    let tips = ObservationModel::new(m.cloud.clone(), CONTACT_OBSERVATION).unwrap();
    let links = ObservationModel::new(m.cloud.clone(), FITTED_FINGER_OBSERVATION).unwrap();
    let (mut ll_tips, mut ll_links, mut readings) = (0.0, 0.0, 0);
    for (k, seed) in [11u64, 12].into_iter().enumerate() {
        let s = offset_scenario(&m, seed, 1.0 + 2.0 * k as f64);
        let o = run_strategy(&s, Strategy::MYCROFT, &params, seed);
        for b in o
            .iterations
            .iter()
            .filter(|i| i.updated)
            .filter_map(|i| i.snapshot.as_ref())
        {
            assert_eq!(
                b.fingers.len(),
                b.contact.len(),
                "one sphere set per finger"
            );
            ll_tips += log_likelihood(&tips, &b.tips, &b.contact, &b.truth, &params.update);
            ll_links +=
                finger_log_likelihood(&links, &b.fingers, &b.contact, &b.truth, &params.update);
            readings += b.contact.len();
        }
    }
    println!("{readings} readings at the truth: ln L fingertip {ll_tips:.1}, fitted finger links {ll_links:.1}");
    assert!(readings > 0, "no contact observation to judge");
    assert!(
        ll_links > ll_tips,
        "fitted links {ll_links:.1} vs fingertip {ll_tips:.1}"
    );
}

/// `confirm_grasp`: a closing that passes the finger test updates the
/// belief too, and the robot lifts only if the updated estimate stays
/// within the tolerance of the one the grasp was planned for; otherwise it
/// re-plans. On the bench's one-view jug scenarios at 6 cm (the first whose
/// MYCROFT run re-plans after such a closing), every `EstimateMoved`
/// iteration moved the estimate beyond the tolerance and was followed by
/// another iteration, and an accepted closing before the last iteration
/// kept it within.
#[test]
#[ignore = "slow (minutes): run with --include-ignored, as CI does"]
fn a_confirmed_grasp_replans_when_its_closing_moves_the_estimate() {
    use spamplan::bench::grasp::{model_seed, trial_seed, GRASP_TOLERANCE_DEG, GRASP_TOLERANCE_M};
    use spamplan::perception::calibration::Calibration;
    let tol = (GRASP_TOLERANCE_M, GRASP_TOLERANCE_DEG);
    let p = StrategyParams {
        confirm_grasp: Some(tol),
        keep_beliefs: true,
        ..StrategyParams::default()
    };
    let m = ObjectModel::new("jug", mjcf(), model_seed(1, "jug")).unwrap();
    let o = (0..10)
        .find_map(|t| {
            let seed = trial_seed(1, "jug", 1, t);
            let s = Scenario::perceive_with(&m, Some(1), &Calibration::new(6.0), seed).ok()?;
            let o = run_strategy(&s, Strategy::MYCROFT, &p, seed);
            println!(
                "trial {t}: {:?}, ends {:?}",
                o.status,
                o.iterations.iter().map(|i| i.end).collect::<Vec<_>>()
            );
            o.iterations
                .iter()
                .any(|i| i.end == IterationEnd::EstimateMoved)
                .then_some(o)
        })
        .expect("no jug trial 0..10 re-planned after a closing");
    let moved = |it: &spamplan::grasp::strategy::Iteration| {
        let s = it.snapshot.as_ref().expect("beliefs kept");
        let (a, b) = (s.estimate_before, s.estimate_after);
        (a.translation.vector - b.translation.vector).norm() > tol.0
            || a.rotation.angle_to(&b.rotation).to_degrees() > tol.1
    };
    let n = o.iterations.len();
    for (k, it) in o.iterations.iter().enumerate() {
        if it.end == IterationEnd::EstimateMoved {
            assert!(it.updated && moved(it), "iteration {}", it.index);
            assert!(k + 1 < n, "an EstimateMoved iteration ended the run");
        }
        if it.end == IterationEnd::GraspReached && it.index < p.max_iterations {
            assert!(it.updated && !moved(it), "iteration {}", it.index);
        }
    }
}
