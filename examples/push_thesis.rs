//! The Fig. 5.3 task (thesis §5.4.2) on the Katana, or random tasks (§5.4.3),
//! over seeds: `cargo run --release --example push_thesis -- [thesis|random|random_any]
//! [seeds, e.g. 1-5] [N] [max_iterations]`. Threads: `RAYON_NUM_THREADS`.
//!
//! Prints per seed: status, RRT nodes, iterations, pushes on the path, final
//! errors, planning time and MuJoCo steps per second of wall time.
//!
//! Measured (default parameters, N = 8, 2 threads on a shared, loaded 2-core
//! VM): Fig. 5.3 task solved on seeds 1–10 (10/10), 45–197 iterations,
//! 18–52 pushes, final 4.7–5.9 cm / 0.1–7.3°, 17–82 s (median ≈ 57 s);
//! random flat tasks seeds 1–5: 5/5 in 3–39 s. Again after the planner's
//! speed work (same plans, bit for bit), 2 threads, the VM otherwise idle:
//! seeds 1–5 solved in 10.1, 17.2, 25.2, 33.8, 42.7 s (median 25 s; the
//! code before it: 10.1, 18.6, 30.4, 34.1 s and seed 5 disturbed, median 30 s).

use std::sync::Arc;

use spamplan::mujoco::Model;
use spamplan::push::{build_rrt, PushParams, PushTask, PushWorld, RrtParams};

fn seeds(arg: Option<&String>) -> Vec<u64> {
    let s = arg.map(String::as_str).unwrap_or("1-5");
    match s.split_once('-') {
        Some((a, b)) => (a.parse().unwrap()..=b.parse().unwrap()).collect(),
        None => s.split(',').map(|v| v.parse().unwrap()).collect(),
    }
}

/// Which resting class a pose is in: the object axis pointing up.
fn class(x: &nalgebra::Isometry3<f64>) -> &'static str {
    let up = x.rotation.inverse() * nalgebra::Vector3::z();
    if up.z > 0.9 {
        "a-flat"
    } else if up.x > 0.9 {
        "b-flat"
    } else {
        "V"
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map(String::as_str).unwrap_or("thesis");
    let seeds = seeds(args.get(2));
    let n: usize = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(8);
    let max_iter: usize = args.get(4).and_then(|a| a.parse().ok()).unwrap_or(400);
    let model = Arc::new(Model::from_file("mjcf/push/katana_polyflap.xml")?);
    let (world, arm) = PushWorld::katana(model)?;
    let params = PushParams {
        n,
        ..PushParams::default()
    };
    let rrt = RrtParams {
        max_iterations: Some(max_iter),
        ..RrtParams::default()
    };
    println!(
        "L = {:.3} m, N = {n}, max {max_iter} iterations, {} threads",
        world.workspace.l(),
        rayon::current_num_threads()
    );
    let (mut solved, mut times) = (0, Vec::new());
    for &seed in &seeds {
        let task = match kind {
            "random" => PushTask::random(&world, &arm, seed)?,
            "random_any" => PushTask::random_any(&world, &arm, seed)?,
            _ => PushTask::thesis_example(&world, &arm)?,
        };
        let (dt, dr) = task.separation();
        let p = build_rrt(&world, &arm, &task.start, &task.goal, &params, &rrt, seed)?;
        solved += p.is_solved() as usize;
        times.push(p.elapsed);
        println!(
            "seed {seed}: task {}→{} {:.1} cm / {:.0}°: {:?} nodes {} iters {} pushes {} err {:.1} cm {:.1}° (rho {:.3}), {:.1} s, {} steps, {:.0} steps/s (mj_step {:.0} % of worker time), {} candidates",
            class(&task.start),
            class(&task.goal),
            dt * 100.0,
            dr,
            p.status,
            p.nodes.len(),
            p.iterations,
            p.pushes(),
            p.goal_error.pose.trans * 100.0,
            p.goal_error.pose.rot_deg,
            p.goal_error.rho,
            p.elapsed,
            p.sim_steps,
            p.sim_steps as f64 / p.elapsed,
            100.0 * p.step_time / (rayon::current_num_threads() as f64 * p.elapsed),
            p.candidates
        );
    }
    times.sort_by(f64::total_cmp);
    println!(
        "solved {solved}/{}; median time {:.1} s",
        seeds.len(),
        times[times.len() / 2]
    );
    Ok(())
}
