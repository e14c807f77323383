//! Executed success of the push suite's trials, one line per executed push:
//! where each push went against where the plan said (thesis §5.3 execution
//! with re-planning). Reproduces `spamplan bench --suite push --full`'s
//! tasks and seeds (bench seed 1, ≤ 1000 RRT iterations per plan).
//!
//! `cargo run --release --example push_exec_study -- CONFIG FIRST LAST [MAX_REPLANS] [PERTURB]`
//! e.g. `-- N=8 0 9 10 0.1`. CONFIG is N=4, N=8, N=12 or nRRT.

use std::path::Path;

use spamplan::push::execute::Perturbation;
use spamplan::push::trial::{run_trial, Config, Robot, Setup, TrialSpec};
use spamplan::push::{ExecParams, RrtParams};
use spamplan::seed::derive_seed;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let label = args.get(1).map(String::as_str).unwrap_or("N=8");
    let first: usize = args.get(2).map_or(Ok(0), |a| a.parse())?;
    let last: usize = args.get(3).map_or(Ok(first), |a| a.parse())?;
    let max_replans: usize = args.get(4).map_or(Ok(5), |a| a.parse())?;
    let perturb: f64 = args.get(5).map_or(Ok(0.1), |a| a.parse())?;

    let (c, config) = Config::thesis()
        .into_iter()
        .enumerate()
        .find(|(_, c)| c.label == label)
        .ok_or_else(|| anyhow::anyhow!("unknown configuration {label}"))?;
    let setup = Setup::load(Robot::Katana, Path::new("mjcf"))?;
    let seed = 1;
    let mut reached = 0;
    for t in first..=last {
        let spec = TrialSpec {
            config: config.clone(),
            trial: t,
            seed: derive_seed(seed, &[11, c as u64, t as u64]),
            task: setup.random_task(derive_seed(seed, &[10, t as u64]))?,
            perturbation: Perturbation::uniform(perturb),
            rrt: RrtParams {
                max_iterations: Some(1000),
                ..RrtParams::default()
            },
            exec: ExecParams {
                max_replans,
                ..ExecParams::default()
            },
        };
        let r = run_trial(&setup, &spec, &mut |_, _| {})?;
        let metric = setup.world.metric();
        for (i, p) in r.plans.iter().enumerate() {
            println!(
                "  plan {i}: {:?} nodes {} pushes {} goal err {:.3} m / {:.1}°",
                p.status,
                p.nodes.len(),
                p.pushes(),
                p.goal_error.pose.trans,
                p.goal_error.pose.rot_deg
            );
        }
        for e in &r.executed {
            let d = metric.error(&e.observed, &e.planned);
            let m = metric.error(&e.predicted, &e.planned);
            println!(
                "    plan {} push{}: deviation {:.3} m / {:5.1}° (predicted {:.3} m / {:5.1}°)  observed z {:.3}",
                e.plan,
                if e.reselected { " (re-selected)" } else { "" },
                d.pose.trans,
                d.pose.rot_deg,
                m.pose.trans,
                m.pose.rot_deg,
                e.observed.translation.z
            );
        }
        reached += r.reached() as usize;
        println!(
            "{label} trial {t}: {} re-plans {} re-selected {} final {:.3} m / {:.1}° at {:.3?}  planning {:.1} s",
            r.status.name(),
            r.replans,
            r.reselected,
            r.final_error.pose.trans,
            r.final_error.pose.rot_deg,
            r.final_pose.translation.vector.as_slice(),
            r.planning_time
        );
    }
    println!("{label}: reached {reached}/{}", last + 1 - first);
    Ok(())
}
