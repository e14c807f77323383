//! Probing closings (`--probe`, `spamplan::grasp::planning::probe`) on the
//! real robot and stapler: a spread of poses along the stapler's length,
//! which no closing at the target grasp tells apart, makes a probe along
//! that length the most informative closing; poses that agree make none;
//! and a re-planning run with probes closes there, updates its belief and
//! goes on.

use std::path::Path;

use nalgebra::{Isometry3, Translation3};
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::planning::planner::PlannerParams;
use spamplan::grasp::planning::probe::{choose, ProbeParams};
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::{IterationEnd, Strategy, StrategyParams};
use spamplan::perception::calibration::Calibration;

fn mjcf() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"))
}

#[test]
fn a_spread_along_the_length_chooses_a_probe_along_it_and_agreement_none() {
    let s = Scenario::truth_only("stapler", mjcf(), 2).unwrap();
    let planner = PlannerParams::default();
    let params = ProbeParams::default();
    // the stapler shifted along its own length (object x) by −6 … +6 cm
    let along: Vec<Isometry3<f64>> = (-6..=6)
        .map(|cm| s.truth * Translation3::new(f64::from(cm) * 0.01, 0.0, 0.0))
        .collect();
    let p = choose(
        &s.world, &s.object, &s.cloud, &s.truth, &along, &planner, &params,
    )
    .expect("a probe where the grasp's closing cannot tell the poses apart");
    println!("shift {:?}, entropy {:.3}", p.shift, p.entropy);
    assert!(p.shift.x != 0.0 && p.shift.y == 0.0, "shift {:?}", p.shift);
    assert!(p.entropy >= params.min_entropy);
    assert!(p.entropy <= (along.len() as f64).ln() + 1e-12);
    let w0 = s.object.grasp.grasp.wrist_pos;
    assert!((p.object.grasp.grasp.wrist_pos[0] - w0[0] - p.shift.x).abs() < 1e-12);

    let agree = vec![s.truth; 8];
    let none = choose(
        &s.world, &s.object, &s.cloud, &s.truth, &agree, &planner, &params,
    );
    assert!(none.is_none(), "poses that agree need no probe: {none:?}");
}

#[test]
fn a_run_with_probes_closes_away_from_the_grasp_updates_and_goes_on() {
    let mut m = ObjectModel::new("stapler", mjcf(), model_seed(1, "stapler")).unwrap();
    let params = StrategyParams {
        probe: Some(ProbeParams::default()),
        ..StrategyParams::default()
    };
    holding::prepare(&mut m, &params, model_seed(1, "stapler"))
        .unwrap()
        .unwrap();
    let cal = Calibration::new(6.0);
    let mut probed = 0;
    for t in [0, 5] {
        let seed = trial_seed(1, "stapler", 1, t);
        let s = Scenario::perceive_with(&m, Some(1), &cal, seed).unwrap();
        let o = run_strategy(&s, Strategy::MYCROFT, &params, seed);
        let ends: Vec<&str> = o.iterations.iter().map(|i| i.end.name()).collect();
        println!("trial {t}: {ends:?}");
        let probes: Vec<_> = o
            .iterations
            .iter()
            .filter(|i| i.end == IterationEnd::Probe)
            .collect();
        assert!(probes.len() <= ProbeParams::default().probes);
        for p in &probes {
            assert!(p.updated, "a probing closing updates the belief");
            assert!(p.index < params.max_iterations);
        }
        if let Some(last) = o.iterations.last() {
            assert_ne!(last.end, IterationEnd::Probe, "a run never ends on a probe");
        }
        probed += probes.len();
    }
    assert!(probed > 0, "no probing closing in two 6 cm stapler runs");
}
