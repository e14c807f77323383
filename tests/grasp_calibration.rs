//! The calibration-error condition of the grasp benchmark: one error per
//! trial, shared by all its views, that moves the estimate; none at 0 cm.

use std::path::Path;

use spamplan::geometry::trans_distance;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::perception::calibration::Calibration;

fn model() -> ObjectModel {
    ObjectModel::new("stapler", Path::new("mjcf"), 5).unwrap()
}

#[test]
fn an_exact_calibration_reproduces_the_plain_perception() {
    let m = model();
    let plain = Scenario::perceive(&m, Some(1), 11).unwrap();
    let exact = Scenario::perceive_with(&m, Some(1), &Calibration::exact(), 11).unwrap();
    assert_eq!(plain.belief.particles, exact.belief.particles);
    assert_eq!(exact.calibration_error, nalgebra::Isometry3::identity());
}

#[test]
fn the_error_is_drawn_once_per_trial_and_moves_the_estimate() {
    let m = model();
    let cal = Calibration::new(6.0);
    let one = Scenario::perceive_with(&m, Some(1), &cal, 11).unwrap();
    let three = Scenario::perceive_with(&m, Some(3), &cal, 11).unwrap();
    // one draw per trial, whatever the number of views
    assert_eq!(one.calibration_error, three.calibration_error);
    let t = one.calibration_error.translation.vector.norm();
    assert!(t > 0.005, "a 6 cm condition draws a real error: {t} m");
    // the estimate moves with the error; at 0 cm it stays at the fit
    let exact = Scenario::perceive_with(&m, Some(3), &Calibration::exact(), 11).unwrap();
    let off = |s: &Scenario| trans_distance(&s.hypotheses.poses[0], &s.truth);
    assert!(
        off(&three) > off(&exact) + 0.005,
        "estimate error {} m at 6 cm vs {} m exact",
        off(&three),
        off(&exact)
    );
    // the robot's belief covers the truth it cannot see
    assert!(three.truth_in_belief, "truth outside the spread belief");
}

#[test]
fn every_perceived_particle_rests_on_the_table() {
    let m = model();
    let s = Scenario::perceive_with(&m, Some(1), &Calibration::new(6.0), 11).unwrap();
    // the truth itself rests there: its lowest model point is at the rest height
    assert!((s.rest.lowest_at(&s.truth) - s.rest.lowest).abs() < 0.005);
    for p in &s.belief.particles {
        let z = s.rest.lowest_at(&p.pose);
        assert!(
            (z - s.rest.lowest).abs() < 1e-9,
            "a particle's lowest point at {z} m, the table rest height {} m",
            s.rest.lowest
        );
    }
}

#[test]
#[ignore = "slow (a minute): run with --include-ignored, as CI does"]
fn every_particle_rests_on_the_table_after_a_contact_update() {
    use spamplan::grasp::episode::run_strategy;
    use spamplan::grasp::strategy::{Strategy, StrategyParams};
    let m = model();
    let params = StrategyParams {
        max_iterations: 3,
        keep_beliefs: true,
        ..Default::default()
    };
    let mut updates = 0;
    for seed in [11u64, 12, 13] {
        let s = Scenario::perceive_with(&m, Some(1), &Calibration::new(6.0), seed).unwrap();
        let out = run_strategy(&s, Strategy::MYCROFT, &params, seed);
        for it in out.iterations.iter().filter(|i| i.updated) {
            let snap = it.snapshot.as_ref().expect("kept beliefs");
            updates += 1;
            for p in &snap.after {
                let z = s.rest.lowest_at(p);
                assert!(
                    (z - s.rest.lowest).abs() < 1e-9,
                    "seed {seed} iteration {}: a particle's lowest point at {z} m after the update, rest height {} m",
                    it.index,
                    s.rest.lowest
                );
            }
        }
    }
    assert!(
        updates > 0,
        "no contact updated a belief in three 6 cm trials"
    );
}
