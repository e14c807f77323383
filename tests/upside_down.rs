//! The table constraint on a box's one-view beliefs: the estimates that came
//! out upside down as fitted are gone once the belief rests on the table.

use std::path::Path;

use spamplan::bench::grasp::upside_down::one_view_trials;

#[test]
#[ignore = "slow (20 perceptions): run with --include-ignored, as CI does"]
fn twenty_one_view_box_estimates_none_upside_down_at_rest() {
    let trials = one_view_trials("cereal_box", Path::new("mjcf"), 1, 20).unwrap();
    assert_eq!(trials.len(), 20, "every trial saw the box");
    let before = trials.iter().filter(|t| t.fitted.upside_down).count();
    let after = trials.iter().filter(|t| t.at_rest.upside_down).count();
    let sunk = trials.iter().filter(|t| t.at_rest.sunk).count();
    eprintln!("upside down: {before}/20 as fitted, {after}/20 at rest");
    // the scenarios still hold the failure the constraint removes
    assert!(
        before >= 1,
        "no fitted estimate was upside down: the test says nothing"
    );
    assert_eq!(after, 0, "{after}/20 estimates upside down at rest");
    assert_eq!(sunk, 0, "{sunk}/20 estimates sunk into the table at rest");
}
