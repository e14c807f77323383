//! The strategies' defaults with the sequential filter (`moves = 0`): the
//! belief update the examples' committed figures were measured with, before
//! `spamplan::grasp::strategy::DEFAULT_MOVES` made resample-move the
//! default. Each example that quotes such figures builds on these, so its
//! command still prints them.

use spamplan::grasp::strategy::StrategyParams;

/// [`StrategyParams::default`] with the sequential filter.
pub fn sequential_defaults() -> StrategyParams {
    let mut p = StrategyParams::default();
    p.update.moves = 0;
    p
}
