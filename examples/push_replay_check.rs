//! Replays every push of a plan from the planner's own node states and
//! compares the settled pose with the planned one (determinism of execution).
use std::path::Path;

use spamplan::mujoco::Data;
use spamplan::push::rng::derive_seed;
use spamplan::push::simulate::{simulate_push, StopRule};
use spamplan::push::trial::{Config, Robot, Setup};
use spamplan::push::{build_rrt, RrtParams};

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let t: u64 = args.get(1).map_or(Ok(1), |a| a.parse())?;
    let setup = Setup::load(Robot::Katana, Path::new("mjcf"))?;
    let config = Config::rrt(4);
    let task = setup.random_task(derive_seed(1, &[10, t]))?;
    let rrt = RrtParams {
        max_iterations: Some(1000),
        ..RrtParams::default()
    };
    let plan = build_rrt(
        &setup.world,
        setup.pusher.as_ref(),
        &task.start,
        &task.goal,
        &config.push,
        &rrt,
        derive_seed(derive_seed(1, &[11, 0, t]), &[2, 0]),
    )?;
    let mut chain = vec![];
    let mut n = plan.best_node;
    while let Some(p) = plan.nodes[n].parent {
        chain.push((p, n));
        n = p;
    }
    chain.reverse();
    let metric = setup.world.metric();
    let reuse = args.get(2).map(String::as_str) == Some("reuse");
    let mut state0: Option<spamplan::mujoco::State> = None;
    let mut shared = Data::new(setup.world.model.clone())?;
    for (p, n) in chain {
        if state0.is_none() {
            state0 = Some(plan.nodes[p].state.clone());
        }
        let mut state = if args.get(3).map(String::as_str) == Some("chain") {
            state0.clone().unwrap()
        } else {
            plan.nodes[p].state.clone()
        };
        for step in &plan.nodes[n].edge {
            let mut fresh = Data::new(setup.world.model.clone())?;
            let d = if reuse { &mut shared } else { &mut fresh };
            let out = simulate_push(
                &setup.world,
                setup.pusher.as_ref(),
                d,
                &state,
                &step.push,
                &step.pose,
                StopRule::After(step.checkpoints),
                &config.push,
            );
            let e = metric.error(&out.pose, &step.pose);
            if args.get(3).map(String::as_str) == Some("chain") {
                state0 = Some(out.state.clone());
            }
            println!(
                "node {n} push: {:?} checkpoints {} replay error {:.2e} m / {:.2e}° steps {}",
                out.status, step.checkpoints, e.trans, e.rot_deg, out.steps
            );
            state = if args.get(3).map(String::as_str) == Some("chain") {
                out.state.clone()
            } else {
                step.state.clone()
            };
        }
    }
    Ok(())
}
