//! The first-contact approach choice of the information-gain planner
//! (`--approach-choice first-contact`) on the real robot and objects: the
//! predicted observation of a guarded move tells a hypothesis the hand
//! reaches from one it cannot, and the planner with the choice still plans
//! exactly through fewer (the most informative) approaches.

use std::path::Path;

use nalgebra::Isometry3;
use spamplan::grasp::planning::collision::CollisionParams;
use spamplan::grasp::planning::cost::CostKind;
use spamplan::grasp::planning::first_contact::{
    entropy, predict, ApproachChoice, FirstContactParams, PredictedContact,
};
use spamplan::grasp::planning::ik::IkOptions;
use spamplan::grasp::planning::planner::{goal_config, start_config, PlannerParams};
use spamplan::grasp::planning::prm::densify;
use spamplan::grasp::planning::robot::GraspRobot;
use spamplan::grasp::planning::space::PrmStatus;
use spamplan::grasp::scenario::Scenario;

fn mjcf() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"))
}

/// Along the straight move home → grasp, the stapler where it stands is
/// touched (late on the way, or by the closed hand), and the stapler 1 m above
/// it is not: the two predictions differ, entropy ln 2; two equal
/// hypotheses predict alike, entropy 0.
#[test]
fn predicted_first_contact_separates_a_reachable_from_an_unreachable_hypothesis() {
    let s = Scenario::truth_only("stapler", mjcf(), 2).unwrap();
    let robot = GraspRobot::new(&s.world).unwrap();
    let params = PlannerParams::default();
    let terminal = CollisionParams {
        safety_radius: params.terminal_safety_radius,
        ..params.collision
    };
    let mut checker = robot
        .validity(s.cloud.clone(), &s.truth, &terminal)
        .unwrap();
    let goal = goal_config(&s.world, &s.object, &s.truth, &IkOptions::default()).unwrap();
    let ranges = robot.ranges().unwrap();
    let line = densify(&[start_config(&s.object), goal.clone()], &ranges, 0.01);
    assert!(line.len() > 10);
    let far = Isometry3::translation(0.0, 0.0, 1.0) * s.truth;
    let fc = FirstContactParams::default();

    let p = predict(&mut checker, &line, &goal, &[s.truth, far], &fc).unwrap();
    println!("truth: {:?}\nfar:   {:?}", p[0], p[1]);
    assert_eq!(p[1], PredictedContact::Closed(vec![]));
    assert_ne!(p[0], p[1]);
    // home is far from the stapler: the move touches it, if at all before
    // the closed grasp, only in its second half
    match &p[0] {
        PredictedContact::Touch { bin, .. } => assert!(*bin >= fc.bins / 2, "bin {bin}"),
        PredictedContact::Closed(links) => assert!(!links.is_empty()),
    }
    assert!((entropy(&p) - 2f64.ln()).abs() < 1e-12);

    let same = predict(&mut checker, &line, &goal, &[s.truth, s.truth], &fc).unwrap();
    assert_eq!(same[0], p[0]);
    assert_eq!(entropy(&same), 0.0);
}

/// From a one-view belief with several hypotheses, IR3ne with the
/// first-contact choice plans exactly to the same goal through no more
/// approaches than the cost alone considers.
#[test]
fn first_contact_choice_plans_exactly_through_the_most_informative_approaches() {
    let by_cost = PlannerParams::default();
    let by_contact = PlannerParams {
        approach_choice: ApproachChoice::FirstContact,
        ..PlannerParams::default()
    };
    let s = (1u64..=8)
        .map(|seed| Scenario::new("stapler", mjcf(), 1, seed).unwrap())
        .find(|s| s.hypotheses.k() >= 2)
        .expect("a one-view stapler belief with two or more hypotheses");
    let cost = s.plan(CostKind::InformationGain, &by_cost, 1);
    let contact = s.plan(CostKind::InformationGain, &by_contact, 1);
    println!("cost: {:?}\nfirst-contact: {:?}", cost.stats, contact.stats);
    assert_eq!(cost.status, PrmStatus::Exact);
    assert_eq!(contact.status, PrmStatus::Exact);
    assert_eq!(contact.goal, cost.goal);
    assert_eq!(contact.trajectory.first(), Some(&start_config(&s.object)));
    assert!(contact.stats.approaches >= 1);
    assert!(contact.stats.approaches <= cost.stats.approaches);
}
