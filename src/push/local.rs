//! SELECT_ACTION (Alg. 3) and the batches of LOCAL_PUSH_PLANNER (Alg. 2),
//! thesis §5.3.2; the loop below runs in
//! [`crate::push::pipeline::local_push_planner`].
//!
//! ```text
//! x ← x_near; π ← ∅
//! repeat
//!     Û ← SAMPLE_RANDOM_ACTIONS(x, N)
//!     x_best, u_best, ρ_best ← SELECT_ACTION(x, Û, x_rand, Δt)
//!     if u_best = ∅ then store as failure and goto repeat
//!     π.add(x_best, u_best, ρ_best); x ← x_best
//! until ρ_best < ε or ζ2 pushes or ζ3 failures
//! ```
//!
//! ζ2 counts the pushes appended to π, ζ3 the failed iterations (so at most
//! ζ2 + ζ3 iterations). A push is useful only if it brings the object nearer
//! to x_rand than it was (§5.3.2: "If no trajectory reduces ρ, then the planner
//! stores this iteration as a failure").
//!
//! Parallelism: the N candidates of one iteration are sampled and simulated
//! on the current rayon pool in one pass (each slot samples its candidate and
//! simulates it on the same worker), one MuJoCo `Data` per worker taken from
//! the world's pool ([`PushWorld::with_data`]). Candidate i of local
//! iteration j draws from `derive_rng(seed, [j, i])`, fixed before the
//! parallel section; the best candidate is the lowest ρ, ties to the lowest
//! index. The result depends only on the seed, never on the thread count.

use std::time::Duration;

use nalgebra::Isometry3;
use rayon::prelude::*;

use crate::mujoco::{MjResult, State};

use crate::push::actions::{sample_random_action, Push};
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::simulate::{simulate_action, SimOutcome};
use crate::push::world::PushWorld;
use crate::seed::derive_rng;

/// One element of π: the push, the settled pose it led to and ρ to x_rand.
#[derive(Debug, Clone, PartialEq)]
pub struct PushStep {
    pub push: Push,
    /// x_best: the settled pose after the push.
    pub pose: Isometry3<f64>,
    /// ρ(x_rand, x_best).
    pub rho: f64,
    /// The full state after the push (the next push starts here).
    pub state: State,
    /// Δt checkpoints the push ran for (see [`SimOutcome::checkpoints`]).
    pub checkpoints: usize,
    /// Tip path of the push (see [`SimOutcome::finger_path`]).
    pub finger_path: Vec<nalgebra::Vector3<f64>>,
}

/// The result of SELECT_ACTION over one set of candidates.
#[derive(Debug, Clone)]
pub struct Selection {
    /// The best useful push, if any.
    pub best: Option<(usize, Push, SimOutcome)>,
    /// All outcomes, in candidate order (for statistics).
    pub outcomes: Vec<SimOutcome>,
    /// MuJoCo steps over all candidates.
    pub steps: usize,
    /// Wall time inside `mj_step` over all candidates (summed over workers).
    pub step_time: Duration,
}

impl Selection {
    /// The batch's length on two workers, in MuJoCo steps ([`two_worker_steps`]).
    pub fn two_worker_steps(&self) -> usize {
        two_worker_steps(self.outcomes.iter().map(|o| o.steps))
    }
}

/// The steps two workers need for one batch whose candidates take `steps`
/// MuJoCo steps each, when each free worker takes the next candidate in
/// order (list scheduling, what the pool's work stealing approaches): the
/// busier worker's total. `Σ steps / two_worker_steps` is the speed-up the
/// batch allows on two threads if a step costs the same everywhere; the
/// wait at the batch's end is what keeps it below 2.
pub fn two_worker_steps(steps: impl IntoIterator<Item = usize>) -> usize {
    let mut w = [0usize; 2];
    for s in steps {
        let i = usize::from(w[1] < w[0]);
        w[i] += s;
    }
    w[0].max(w[1])
}

/// SELECT_ACTION(x, Û, x_rand, Δt) (Alg. 3): simulate every candidate from
/// `state` and keep the one with the lowest ρ(x_rand, x'); only pushes that
/// moved the object and reduced ρ below `rho_now` count.
pub fn select_action(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    candidates: &[Push],
    x_rand: &Isometry3<f64>,
    rho_now: f64,
    params: &PushParams,
) -> MjResult<Selection> {
    let outcomes: Vec<MjResult<SimOutcome>> = crate::push::batches::run(|| {
        candidates
            .par_iter()
            .map(|push| {
                world.with_data(|data| {
                    simulate_action(world, pusher, data, state, push, x_rand, params)
                })
            })
            .collect()
    });
    let outcomes: Vec<SimOutcome> = outcomes.into_iter().collect::<MjResult<_>>()?;
    Ok(select_best(candidates.to_vec(), outcomes, rho_now))
}

/// ρ_best ← ∞; for all u: if ρ' < ρ_best then keep (ties: first index wins).
pub(crate) fn select_best(
    candidates: Vec<Push>,
    outcomes: Vec<SimOutcome>,
    rho_now: f64,
) -> Selection {
    let steps = outcomes.iter().map(|o| o.steps).sum();
    let step_time = outcomes.iter().map(|o| o.step_time).sum();
    let mut best: Option<usize> = None;
    for (i, o) in outcomes.iter().enumerate() {
        if o.is_candidate() && o.rho < rho_now && best.map_or(true, |b| o.rho < outcomes[b].rho) {
            best = Some(i);
        }
    }
    Selection {
        best: best.map(|i| (i, candidates[i].clone(), outcomes[i].clone())),
        outcomes,
        steps,
        step_time,
    }
}

/// One local iteration's SAMPLE_RANDOM_ACTIONS(x, N) and SELECT_ACTION in a
/// single parallel pass: slot i draws its candidate from `derive_rng(seed,
/// [i])` (as [`sample_random_actions`](crate::push::actions::sample_random_actions)) and simulates it at once on the same
/// worker and `Data`, so no worker waits at a barrier between sampling and
/// simulating. Candidates, outcomes and the selection are exactly those of
/// `sample_random_actions` followed by [`select_action`].
pub(crate) fn sample_and_select(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    x_rand: &Isometry3<f64>,
    rho_now: f64,
    params: &PushParams,
    seed: u64,
) -> MjResult<Selection> {
    let slots: Vec<MjResult<Option<(Push, SimOutcome)>>> = crate::push::batches::run(|| {
        (0..params.n)
            .into_par_iter()
            .map(|i| {
                world.with_data(|data| {
                    sample_and_simulate(world, pusher, data, state, x_rand, params, seed, i)
                })?
            })
            .collect()
    });
    let (mut candidates, mut outcomes) = (Vec::new(), Vec::new());
    for slot in slots {
        if let Some((push, out)) = slot? {
            candidates.push(push);
            outcomes.push(out);
        }
    }
    Ok(select_best(candidates, outcomes, rho_now))
}

/// Slot `i` of a batch whose streams derive from `seed`: its candidate
/// drawn from `derive_rng(seed, [i])` and simulated from `state` (`None`
/// if no push could be sampled).
#[allow(clippy::too_many_arguments)]
pub(crate) fn sample_and_simulate(
    world: &PushWorld,
    pusher: &dyn Pusher,
    data: &mut crate::mujoco::Data,
    state: &State,
    x_rand: &Isometry3<f64>,
    params: &PushParams,
    seed: u64,
    i: usize,
) -> MjResult<Option<(Push, SimOutcome)>> {
    let mut rng = derive_rng(seed, &[i as u64]);
    let Some(push) = sample_random_action(world, pusher, data, state, params, &mut rng)? else {
        return Ok(None);
    };
    let out = simulate_action(world, pusher, data, state, &push, x_rand, params);
    Ok(Some((push, out)))
}

/// π and what it cost.
#[derive(Debug, Clone, Default)]
pub struct LocalPlan {
    /// π: the pushes found, in order (empty: the tree is not extended).
    pub steps: Vec<PushStep>,
    /// Local iterations run (successful + failed).
    pub iterations: usize,
    /// Failed iterations (no useful push).
    pub failures: usize,
    /// Candidate pushes sampled and simulated.
    pub candidates: usize,
    /// MuJoCo steps simulated.
    pub sim_steps: usize,
    /// Wall time inside `mj_step` (summed over workers).
    pub step_time: Duration,
    /// Σ over the batches of their length on two workers, in steps
    /// ([`two_worker_steps`]).
    pub two_worker_steps: usize,
    /// What the pipelined batches guessed ([`crate::push::pipeline`]).
    pub speculation: Speculation,
}

/// Batches started before the batch they follow was complete
/// ([`crate::push::pipeline`]): how many, and what they cost. Timing only:
/// the plan is the same with or without them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Speculation {
    /// Speculative batches started.
    pub batches: usize,
    /// Of those, the batches whose guess held.
    pub kept: usize,
    /// Candidates simulated speculatively (kept or not).
    pub candidates: usize,
    /// MuJoCo steps of the speculative candidates that were dropped.
    pub wasted_steps: usize,
}

impl std::ops::AddAssign for Speculation {
    fn add_assign(&mut self, o: Self) {
        self.batches += o.batches;
        self.kept += o.kept;
        self.candidates += o.candidates;
        self.wasted_steps += o.wasted_steps;
    }
}

impl LocalPlan {
    /// NEW_STATE(x_near, π): the last pose reached, if any.
    pub fn last(&self) -> Option<&PushStep> {
        self.steps.last()
    }
}

#[cfg(test)]
mod tests {
    use super::two_worker_steps;

    #[test]
    fn two_workers_take_the_next_candidate_in_order() {
        // 4 | 3 → 4 | 3+2 → 4+1 | 5: both finish at 5
        assert_eq!(two_worker_steps([4, 3, 2, 1]), 5);
        // the order matters: longest first would give 2
        assert_eq!(two_worker_steps([1, 1, 2]), 3);
        // one long candidate last keeps the other worker waiting
        assert_eq!(two_worker_steps([1, 1, 1, 9]), 10);
        assert_eq!(two_worker_steps([5, 5]), 5);
        assert_eq!(two_worker_steps([]), 0);
    }
}
