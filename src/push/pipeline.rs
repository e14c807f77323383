//! The batches of one LOCAL_PUSH_PLANNER run (Alg. 2), pipelined: while the
//! last candidates of iteration j are still simulating, a worker with
//! nothing left to take starts iteration j + 1 from the state it will most
//! likely start from.
//!
//! Iteration j + 1 starts from x_best of iteration j, or from the same state
//! if j found no useful push (a failure). Both are known once j's batch is
//! complete; before that, the best useful candidate among those already
//! finished is a guess (the "base"): it stays the best unless one of the
//! candidates still running beats it. A speculative batch simulates j + 1's
//! candidates from the guessed base with j + 1's own seeds. When j is
//! complete, the guess is checked against SELECT_ACTION's result: if the
//! same candidate won (or both found none), every speculative candidate
//! simulated exactly what j + 1 would have, because a candidate depends only
//! on its start state, its seed and x_rand; the batch becomes iteration
//! j + 1 and its remaining candidates are taken as usual. Otherwise the
//! speculative results are dropped and j + 1 starts afresh.
//!
//! So the plan, its statistics and every random stream are those of running
//! the batches one after the other, at any thread count; only idle time is
//! spent on guesses. No guess is made for an iteration the loop would not
//! run (ρ_best < ε, ζ2 pushes or ζ3 failures under the guess), and with one
//! worker no guess is ever made: the only worker takes every candidate in
//! order, so a batch is complete before nothing is left to take.
//!
//! Work is handed out by "tokens" spawned on the rayon pool: a token takes
//! the next free candidate, simulates it, records it and takes the next one;
//! it ends when nothing is left to take. The token that completes a batch
//! runs the loop's step (selection, π, the stopping test), starts the next
//! batch and spawns tokens for it. A token never waits, so trials sharing a
//! pool ([`crate::push::batches`]) get the workers a plan cannot use.

use std::sync::{Arc, Mutex, PoisonError};

use nalgebra::Isometry3;

use crate::mujoco::{MjError, MjResult, State};
use crate::push::actions::Push;
use crate::push::local::{sample_and_simulate, select_best, LocalPlan, PushStep};
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::simulate::SimOutcome;
use crate::push::world::PushWorld;
use crate::seed::derive_seed;

/// One candidate slot's result: its push and outcome, or no push sampled.
type Slot = MjResult<Option<(Push, SimOutcome)>>;

/// What a speculative batch assumes about the batch before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Base {
    /// This slot's candidate wins.
    Slot(usize),
    /// No candidate is useful (a failed iteration).
    Failure,
}

/// One local iteration's batch of N candidate slots.
struct Batch {
    /// Distinguishes this batch from dropped ones whose slots still run.
    id: u64,
    /// The local iteration j.
    j: u64,
    /// The state every candidate starts from (x).
    state: Arc<State>,
    /// ρ(x_rand, x): a push is useful only below it.
    rho_now: f64,
    /// For a speculative batch, the guessed outcome of the batch before it.
    base: Option<Base>,
    /// The next slot not yet taken.
    next: usize,
    /// Results by slot.
    results: Vec<Option<Slot>>,
    done: usize,
}

impl Batch {
    fn new(id: u64, j: u64, state: Arc<State>, rho_now: f64, n: usize, base: Option<Base>) -> Self {
        Self {
            id,
            j,
            state,
            rho_now,
            base,
            next: 0,
            results: (0..n).map(|_| None).collect(),
            done: 0,
        }
    }

    /// The best useful candidate among those finished (lowest ρ below
    /// `rho_now`, ties to the lowest slot, as SELECT_ACTION), or `None` if a
    /// finished slot failed in the engine.
    fn best_so_far(&self) -> Option<Base> {
        let mut best: Option<(usize, f64)> = None;
        for (i, r) in self.results.iter().enumerate() {
            match r {
                Some(Err(_)) => return None,
                Some(Ok(Some((_, o))))
                    if o.is_candidate()
                        && o.rho < self.rho_now
                        && best.map_or(true, |(_, rho)| o.rho < rho) =>
                {
                    best = Some((i, o.rho));
                }
                _ => {}
            }
        }
        Some(best.map_or(Base::Failure, |(i, _)| Base::Slot(i)))
    }
}

/// A slot a token took.
struct Claim {
    batch: u64,
    j: u64,
    slot: usize,
    state: Arc<State>,
}

/// The loop's state between batches, shared by the tokens.
struct Loop {
    plan: LocalPlan,
    /// x and ρ(x_rand, x) of the iteration that runs next.
    state: Arc<State>,
    rho: f64,
    current: Option<Batch>,
    speculative: Option<Batch>,
    next_id: u64,
    error: Option<MjError>,
}

/// What the tokens share: the problem and the loop.
struct Shared<'a> {
    world: &'a PushWorld,
    pusher: &'a dyn Pusher,
    x_rand: &'a Isometry3<f64>,
    params: &'a PushParams,
    seed: u64,
    /// Workers of the pool the batches run on.
    workers: usize,
    state: Mutex<Loop>,
}

impl Shared<'_> {
    fn lock(&self) -> std::sync::MutexGuard<'_, Loop> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Whether the loop stops before iteration `plan.iterations` (Alg. 2's
    /// `until`) with `steps` pushes in π, `failures` failed iterations and ρ.
    fn stops(&self, steps: usize, failures: usize, rho: f64) -> bool {
        rho < self.params.epsilon || steps >= self.params.zeta2 || failures >= self.params.zeta3
    }

    /// Simulates one slot: candidate i of iteration j.
    fn simulate(&self, claim: &Claim) -> Slot {
        let seed = derive_seed(self.seed, &[claim.j]);
        self.world.with_data(|data| {
            sample_and_simulate(
                self.world,
                self.pusher,
                data,
                &claim.state,
                self.x_rand,
                self.params,
                seed,
                claim.slot,
            )
        })?
    }

    /// The next slot to simulate: the current batch's, else a speculative
    /// batch's (started from the best-so-far guess if there is none yet).
    fn claim(&self, l: &mut Loop) -> Option<Claim> {
        if l.error.is_some() {
            return None;
        }
        let n = self.params.n;
        let current = l.current.as_mut()?;
        if current.next < n {
            let slot = current.next;
            current.next += 1;
            return Some(take(current, slot));
        }
        if l.speculative.is_none() {
            let guess = current.best_so_far()?;
            let (j, rho_now) = (current.j, current.rho_now);
            let (state, rho, steps, failures) = match guess {
                Base::Slot(i) => {
                    let Some(Ok(Some((_, o)))) = &current.results[i] else {
                        unreachable!("best_so_far names a finished candidate");
                    };
                    (
                        Arc::new(o.state.clone()),
                        o.rho,
                        l.plan.steps.len() + 1,
                        l.plan.failures,
                    )
                }
                Base::Failure => (
                    current.state.clone(),
                    rho_now,
                    l.plan.steps.len(),
                    l.plan.failures + 1,
                ),
            };
            if self.stops(steps, failures, rho) {
                return None;
            }
            let id = l.next_id;
            l.next_id += 1;
            l.speculative = Some(Batch::new(id, j + 1, state, rho, n, Some(guess)));
            l.plan.speculation.batches += 1;
        }
        let spec = l.speculative.as_mut()?;
        if spec.next < n {
            let slot = spec.next;
            spec.next += 1;
            l.plan.speculation.candidates += 1;
            return Some(take(spec, slot));
        }
        None
    }

    /// Records a finished slot; completes the current batch if it was its
    /// last. Returns how many tokens to spawn for a batch that started.
    fn record(&self, l: &mut Loop, claim: Claim, slot: Slot) -> usize {
        if let Some(b) = l.current.as_mut().filter(|b| b.id == claim.batch) {
            b.results[claim.slot] = Some(slot);
            b.done += 1;
            if b.done == self.params.n {
                return self.complete(l);
            }
        } else if let Some(b) = l.speculative.as_mut().filter(|b| b.id == claim.batch) {
            b.results[claim.slot] = Some(slot);
            b.done += 1;
        } else if let Ok(Some((_, o))) = &slot {
            // a dropped guess
            l.plan.speculation.wasted_steps += o.steps;
        }
        0
    }

    /// One pass of Alg. 2's loop body on the complete current batch, then
    /// the next batch (the speculative one if its guess held).
    fn complete(&self, l: &mut Loop) -> usize {
        let batch = l.current.take().expect("a batch completes");
        let (mut candidates, mut outcomes, mut slots) = (Vec::new(), Vec::new(), Vec::new());
        for (i, r) in batch.results.into_iter().enumerate() {
            match r.expect("every slot of a complete batch is recorded") {
                Err(e) => {
                    // the first engine error in slot order ends the plan
                    l.error = Some(e);
                    l.speculative = None;
                    return 0;
                }
                Ok(Some((push, out))) => {
                    candidates.push(push);
                    outcomes.push(out);
                    slots.push(i);
                }
                Ok(None) => {}
            }
        }
        let sel = select_best(candidates, outcomes, batch.rho_now);
        let plan = &mut l.plan;
        plan.candidates += sel.outcomes.len();
        plan.sim_steps += sel.steps;
        plan.step_time += sel.step_time;
        plan.two_worker_steps += sel.two_worker_steps();
        let outcome = match sel.best {
            None => {
                plan.failures += 1;
                Base::Failure
            }
            Some((i, push, outcome)) => {
                l.rho = outcome.rho;
                l.state = Arc::new(outcome.state.clone());
                plan.steps.push(PushStep {
                    push,
                    pose: outcome.pose,
                    rho: outcome.rho,
                    state: outcome.state,
                    checkpoints: outcome.checkpoints,
                    finger_path: outcome.finger_path,
                });
                Base::Slot(slots[i])
            }
        };
        let speculative = l.speculative.take();
        if self.stops(l.plan.steps.len(), l.plan.failures, l.rho) {
            if let Some(spec) = speculative {
                l.plan.speculation.wasted_steps += finished_steps(&spec);
            }
            return 0;
        }
        l.plan.iterations += 1;
        let next = match speculative {
            Some(spec) if spec.base == Some(outcome) => {
                l.plan.speculation.kept += 1;
                spec
            }
            dropped => {
                if let Some(spec) = dropped {
                    l.plan.speculation.wasted_steps += finished_steps(&spec);
                }
                let id = l.next_id;
                l.next_id += 1;
                Batch::new(id, batch.j + 1, l.state.clone(), l.rho, self.params.n, None)
            }
        };
        let free = self.params.n - next.next;
        let complete = next.done == self.params.n;
        l.current = Some(next);
        if complete {
            // every guessed slot had already finished
            return self.complete(l);
        }
        free.min(self.workers)
    }
}

fn take(batch: &Batch, slot: usize) -> Claim {
    Claim {
        batch: batch.id,
        j: batch.j,
        slot,
        state: batch.state.clone(),
    }
}

/// MuJoCo steps of a batch's finished slots.
fn finished_steps(batch: &Batch) -> usize {
    batch
        .results
        .iter()
        .filter_map(|r| match r {
            Some(Ok(Some((_, o)))) => Some(o.steps),
            _ => None,
        })
        .sum()
}

/// A token: takes, simulates and records slots until none is left.
fn token<'s>(scope: &rayon::Scope<'s>, shared: &'s Shared<'s>) {
    loop {
        let Some(claim) = shared.claim(&mut shared.lock()) else {
            return;
        };
        let slot = shared.simulate(&claim);
        let spawn = shared.record(&mut shared.lock(), claim, slot);
        for _ in 0..spawn.saturating_sub(1) {
            scope.spawn(move |s| token(s, shared));
        }
    }
}

/// LOCAL_PUSH_PLANNER(x_near, x_rand, Δt) (Alg. 2) from the settled state
/// `near` (object at x_near). `seed` names this extension's random streams:
/// candidate i of iteration j draws from `derive_rng(derive_seed(seed, [j]),
/// [i])`, the scheme of the tracker's batches. The batches run
/// pipelined as the module docs describe, which leaves the plan unchanged.
pub fn local_push_planner(
    world: &PushWorld,
    pusher: &dyn Pusher,
    near: &State,
    x_rand: &Isometry3<f64>,
    params: &PushParams,
    seed: u64,
) -> MjResult<LocalPlan> {
    let rho = world.metric().rho(x_rand, &world.object_pose_in(near));
    crate::push::batches::run(|| {
        let state = Arc::new(near.clone());
        let shared = Shared {
            world,
            pusher,
            x_rand,
            params,
            seed,
            workers: rayon::current_num_threads(),
            state: Mutex::new(Loop {
                plan: LocalPlan::default(),
                state: state.clone(),
                rho,
                current: None,
                speculative: None,
                next_id: 1,
                error: None,
            }),
        };
        let tokens = {
            let mut l = shared.lock();
            if shared.stops(0, 0, rho) {
                0
            } else {
                l.plan.iterations = 1;
                l.current = Some(Batch::new(0, 0, state, rho, params.n, None));
                params.n.min(shared.workers)
            }
        };
        let tokens_share = &shared;
        rayon::scope(|s| {
            for _ in 0..tokens {
                s.spawn(move |s| token(s, tokens_share));
            }
        });
        let l = shared
            .state
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner);
        match l.error {
            Some(e) => Err(e),
            None => Ok(l.plan),
        }
    })
}
