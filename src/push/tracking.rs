//! Following a push plan from where the object really is (execution with
//! re-planning, thesis §5.3 and §1.4.1).
//!
//! A plan's push was chosen for the exact state of its parent node. Once the
//! executing world has disagreed a little (within [`ExecParams::deviation`](crate::push::ExecParams)),
//! replaying that push open loop from the observed state compounds the error:
//! the finger meets the object a few millimetres elsewhere and the next node
//! is missed by more. Before each executed push the tracker therefore runs
//! SELECT_ACTION (Alg. 3) once more in the planner's model, from the observed
//! state towards the planned node: the planned push (as planned, the same Δt
//! checkpoints), the same push carried along with the object to where it
//! really is, and N fresh SAMPLE_RANDOM_ACTIONS candidates (Alg. 4's
//! first-rise rule towards the node) compete, and the push predicted to land
//! nearest the node is executed. This is the local planner of Alg. 2 used as
//! the controller between re-plans; a whole new RRT is built only when the
//! model predicts no push that lands within the deviation of the node, or
//! the world still misses it after [`ExecParams::corrections`](crate::push::ExecParams) such pushes.
//!
//! When the observed state is the planned parent state itself (the first push
//! of every plan, and every push when the worlds agree), the planned push is
//! predicted to land on its node exactly and is executed as planned without
//! sampling, so an unperturbed execution still reproduces the plan.

use std::time::Duration;

use nalgebra::Isometry3;

use crate::mujoco::{MjResult, State};

use crate::push::actions::{free_faces, line_push, Push};
use crate::push::local::{sample_and_select, two_worker_steps};
use crate::push::params::PushParams;
use crate::push::pusher::Pusher;
use crate::push::simulate::{simulate_push, AimedPush, SimOutcome, StopRule};
use crate::push::world::{PushWorld, SurfacePoint};

/// ρ below which a predicted pose is the planned node itself (≈ 1 µm).
const EXACT: f64 = 1e-6;

/// The push the tracker executes next and what the model predicts of it.
#[derive(Debug, Clone)]
pub struct TrackedPush {
    pub push: Push,
    /// Δt checkpoints to execute (`StopRule::After`).
    pub checkpoints: usize,
    /// The settled pose the planner's model predicts.
    pub predicted: Isometry3<f64>,
    /// ρ(target, predicted).
    pub rho: f64,
    /// True when this is the plan's own push as planned, false when the push
    /// was carried along with the object or freshly sampled.
    pub planned: bool,
    /// Candidates simulated to choose it (0: the planned push alone).
    pub candidates: usize,
    /// MuJoCo steps of that choice, in the planner's model.
    pub sim_steps: usize,
    /// Wall time inside those steps' `mj_step` calls, summed over workers.
    pub step_time: Duration,
    /// Those steps as two workers would share the candidates
    /// ([`two_worker_steps`]).
    pub two_worker_steps: usize,
}

/// The plan's own push for the next node: the push, its Δt checkpoints and
/// the pose of the node it was planned from.
#[derive(Debug, Clone, Copy)]
pub struct PlannedPush<'a> {
    pub push: &'a Push,
    pub checkpoints: usize,
    pub parent: Isometry3<f64>,
}

/// `push` carried along with the object from `from` to `to`: the same line
/// through the same points of the object, re-solved by IK; `None` if it is no
/// longer a candidate there (see [`line_push`]).
pub fn relative_push(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    push: &Push,
    from: &Isometry3<f64>,
    to: &Isometry3<f64>,
    params: &PushParams,
) -> MjResult<Option<Push>> {
    let t = to * from.inverse();
    let carry = |p: &SurfacePoint| SurfacePoint {
        face: p.face,
        point: t.transform_point(&p.point.into()).coords,
        normal: t.transform_vector(&p.normal),
    };
    world.with_data(|d| {
        free_faces(world, pusher, d, state)?;
        line_push(
            world,
            pusher,
            d,
            carry(&push.entry),
            carry(&push.exit),
            params,
        )
    })?
}

/// SELECT_ACTION from the observed `state` towards `target` in the planner's
/// `world`. Candidates, in order (ties go to the first): the plan's own push
/// as planned, the same push carried along with the object to where it
/// really is ([`relative_push`]), then N random candidates drawn from
/// `seed`; the two own pushes are simulated while the N candidates are (one
/// rayon pass, as SELECT_ACTION's). When the object lies exactly at the
/// node the push was planned from, the model's prediction is the node
/// itself and the plan's push is taken without simulating anything. `None`
/// when no push is predicted to bring the object nearer to `target` than it is.
pub fn track(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    target: &Isometry3<f64>,
    planned: Option<PlannedPush>,
    params: &PushParams,
    seed: u64,
) -> MjResult<Option<TrackedPush>> {
    let metric = world.metric();
    let observed = world.object_pose_in(state);
    let rho_now = metric.rho(target, &observed);
    if let Some(plan) = planned.filter(|p| metric.rho(&p.parent, &observed) < EXACT) {
        return Ok(Some(TrackedPush {
            push: plan.push.clone(),
            checkpoints: plan.checkpoints,
            predicted: *target,
            rho: 0.0,
            planned: true,
            candidates: 0,
            sim_steps: 0,
            step_time: Duration::ZERO,
            two_worker_steps: 0,
        }));
    }
    let (own, sel) = crate::push::batches::run(|| {
        rayon::join(
            || own_candidates(world, pusher, state, target, planned, &observed, params),
            || sample_and_select(world, pusher, state, target, rho_now, params, seed),
        )
    });
    let (own, sel) = (own?, sel?);
    let sim_steps = own.iter().map(|o| o.2.steps).sum::<usize>() + sel.steps;
    let step_time = own.iter().map(|o| o.2.step_time).sum::<Duration>() + sel.step_time;
    let candidates = own.len() + sel.outcomes.len();
    let two_worker = two_worker_steps(
        own.iter()
            .map(|o| o.2.steps)
            .chain(sel.outcomes.iter().map(|o| o.steps)),
    );
    let mut best: Option<(Push, bool, SimOutcome)> = None;
    let random = sel.best.map(|(_, push, out)| (push, false, out));
    for (push, as_planned, out) in own.into_iter().chain(random) {
        let bar = best.as_ref().map_or(rho_now, |b| b.2.rho);
        if out.is_candidate() && out.rho < bar {
            best = Some((push, as_planned, out));
        }
    }
    Ok(best.map(|(push, planned, out)| TrackedPush {
        push,
        checkpoints: out.checkpoints,
        predicted: out.pose,
        rho: out.rho,
        planned,
        candidates,
        sim_steps,
        step_time,
        two_worker_steps: two_worker,
    }))
}

/// The plan's own push and the carried one, each with its predicted outcome
/// (the `bool` is true for the plan's own push as planned).
fn own_candidates(
    world: &PushWorld,
    pusher: &dyn Pusher,
    state: &State,
    target: &Isometry3<f64>,
    planned: Option<PlannedPush>,
    observed: &Isometry3<f64>,
    params: &PushParams,
) -> MjResult<Vec<(Push, bool, SimOutcome)>> {
    let Some(plan) = planned else {
        return Ok(Vec::new());
    };
    let carried = relative_push(
        world,
        pusher,
        state,
        plan.push,
        &plan.parent,
        observed,
        params,
    )?;
    let mut out = Vec::new();
    for (push, as_planned) in
        std::iter::once((plan.push.clone(), true)).chain(carried.map(|p| (p, false)))
    {
        let o = world.with_data(|d| {
            let aimed = AimedPush {
                push: &push,
                x_rand: target,
                stop: StopRule::After(plan.checkpoints),
            };
            simulate_push(world, pusher, d, state, &aimed, params)
        })?;
        out.push((push, as_planned, o));
    }
    Ok(out)
}
