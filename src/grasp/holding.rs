//! The fingers a target grasp holds its object with, measured in MuJoCo:
//! what "the target grasp is achieved" means for the terminal condition of
//! the re-planning loop (thesis §7.3.6).
//!
//! The hand closes on the object at its true pose, exactly as a MYCROFT
//! trial closes it (plan, execute, servo the fingers to the grasp's joint
//! targets), at [`HOLDING_PLACEMENTS`] random placements on the table. The
//! fingers sensed (servo torque, as the robot senses them) in *every* one of
//! those closings are the grasp's holding fingers. A closing in a trial that
//! misses one of them is not the target grasp, whatever the estimate says:
//! the robot updates its belief and re-plans instead of lifting
//! ([`crate::grasp::strategy::StrategyParams::check_holding`]).
//!
//! Measured here, not read from the grasp file, because it is a fact of the
//! grasp *and* the hand's servos in this physics: e.g. the coke bottle's
//! top grasp holds with the thumb, middle, ring and little finger (the index
//! passes beside the bottle), and the jug's rim grasp with the thumb, index
//! and middle finger (the ring finger touches in some placements only).

use anyhow::{bail, Result};
use rayon::prelude::*;

use crate::grasp::episode::run_strategy;
use crate::grasp::scenario::{ObjectModel, Scenario};
use crate::grasp::strategy::{IterationEnd, Strategy, StrategyParams};
use crate::seed::{derive_seed, stream};
use crate::world::joints::FINGERS;

/// True-pose placements the holding fingers are measured at.
pub const HOLDING_PLACEMENTS: usize = 8;

/// What [`measure_holding`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Holding {
    /// Sensed in every closing (order of [`FINGERS`]).
    pub fingers: [bool; 5],
    /// Closings each finger was sensed in.
    pub counts: [usize; 5],
    /// Placements (of [`HOLDING_PLACEMENTS`]) whose true-pose run reached a closing.
    pub closings: usize,
}

impl Holding {
    /// "thumb+middle+ring+little" (the CSV's finger notation).
    pub fn names(&self) -> String {
        let n: Vec<&str> = FINGERS
            .iter()
            .zip(self.fingers)
            .filter(|(_, h)| *h)
            .map(|(f, _)| *f)
            .collect();
        n.join("+")
    }
}

/// The placement seeds of the measurement under `seed`.
fn placement_seed(seed: u64, k: usize) -> u64 {
    derive_seed(seed, &[stream::GRASP_HOLDING, k as u64])
}

/// Measures `m`'s holding fingers at [`HOLDING_PLACEMENTS`] true-pose
/// placements drawn from `seed` (module doc). Err when no placement reaches
/// a closing: the grasp file's grasp cannot be checked against anything.
pub fn measure_holding(m: &ObjectModel, seed: u64) -> Result<Holding> {
    // the measurement itself lifts whenever thumb + a finger hold
    let params = StrategyParams {
        check_holding: false,
        ..StrategyParams::default()
    };
    let closed: Vec<Option<[bool; 5]>> = (0..HOLDING_PLACEMENTS)
        .into_par_iter()
        .map(|k| {
            let s = Scenario::perceive(m, None, placement_seed(seed, k)).ok()?;
            let o = run_strategy(&s, Strategy::MYCROFT, &params, placement_seed(seed, k));
            o.iterations
                .iter()
                .find(|it| it.end == IterationEnd::GraspReached)
                .map(|it| it.fingers)
        })
        .collect();
    let closings: Vec<[bool; 5]> = closed.into_iter().flatten().collect();
    if closings.is_empty() {
        bail!(
            "object {}: the target grasp closed with the thumb and a finger in none of {HOLDING_PLACEMENTS} true-pose placements; check it with `spamplan object check`",
            m.spec.name
        );
    }
    let counts: [usize; 5] = std::array::from_fn(|f| closings.iter().filter(|c| c[f]).count());
    Ok(Holding {
        fingers: counts.map(|c| c == closings.len()),
        counts,
        closings: closings.len(),
    })
}

/// Measures `m`'s holding fingers from `seed` and stores them in its grasp
/// (`m.spec.grasp.holding`, which every scenario of `m` copies) when
/// `params` tests them; the measurement (None when it does not test them).
/// A grasp that never closed keeps no holding fingers: its trials run
/// without the finger test ([`report`] says so).
pub fn prepare(m: &mut ObjectModel, params: &StrategyParams, seed: u64) -> Option<Result<Holding>> {
    if !params.check_holding {
        return None;
    }
    let r = measure_holding(m, seed);
    if let Ok(h) = &r {
        m.spec.grasp.holding = Some(h.fingers);
    }
    Some(r)
}

/// The log line of [`prepare`]'s measurement of object `name`.
pub fn report(name: &str, r: &Result<Holding>) -> String {
    match r {
        Ok(h) => log_line(name, h),
        Err(e) => format!("warning: {e:#}; its trials run without the finger test"),
    }
}

/// The log line of a measurement: "coke_bottle holds with thumb+middle+ring+little (8 of 8 closings; …)".
pub fn log_line(name: &str, h: &Holding) -> String {
    let counts: Vec<String> = FINGERS
        .iter()
        .zip(h.counts)
        .map(|(f, c)| format!("{f} {c}"))
        .collect();
    format!(
        "{name} holds with {} ({} of {HOLDING_PLACEMENTS} true-pose placements closed; sensed: {})",
        h.names(),
        h.closings,
        counts.join(", ")
    )
}
