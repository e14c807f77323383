//! `spamplan push`: one trial of the push planner, planned, executed with
//! re-planning in a perturbed world, reported and drawn.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

use anyhow::{Context as _, Result};

use std::sync::{Arc, Mutex};

use crate::bench::push::{rows, PushNodeRow, PushRunRow};
use crate::bench::record::write_csv;
use crate::bench::sweep::Appender;
use crate::bench::Context;
use crate::cli::PushArgs;
use crate::world::scenes;

use crate::plot::push_trial::{draw_solution, Frame};
use crate::push::execute::{ExecParams, ExecReport, ExecStatus, Perturbation};
use crate::push::rrt::validate_pose;
use crate::push::task_set::{hard_names, hard_task};
use crate::push::trial::{parse_pose, run_trial, Config, Setup, Task, TrialSpec};
use crate::push::{NodeRecord, RrtParams};

pub fn run(a: PushArgs) -> Result<()> {
    let mjcf = scenes::mjcf_dir(&a.mjcf)?;
    let setup = Setup::load(crate::app::robot(a.robot), &mjcf)?;
    let spec = trial_spec(&a, &setup)?;
    let (start, goal) = (spec.task.start, spec.task.goal);
    let threads = a
        .threads
        .map(|t| t as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = Context::pool(threads)?;
    let e0 = setup.world.metric().error(&start, &goal);
    eprintln!(
        "push  {} robot, {}, seed {}: start→goal {:.3} m, {:.1}°, executing world perturbed by {:+.0} %",
        setup.robot.name(),
        spec.config.label,
        a.seed,
        e0.pose.trans,
        e0.pose.rot_deg,
        a.perturb * 100.0
    );
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let csv = a.out.join("push_trial_nodes.csv");
    let png = a.out.join("push_trial.png");
    super::probe_writable(&png)?;
    // Nodes are appended as the planner adds them, so an interrupted trial
    // leaves them on disk; the file is rewritten complete when the trial ends.
    let mut stream = NodeStream::open(&csv, &spec)?;
    let tty = std::io::stderr().is_terminal();
    let mut progress = progress_line(tty);
    let mut on_node = |plan: usize, r: &NodeRecord| {
        progress(plan, r);
        stream.add(plan, r);
    };
    let report = pool.install(|| run_trial(&setup, &spec, &mut on_node))?;
    stream.finish()?;
    if tty {
        eprintln!();
    }
    let (run, nodes) = rows(&spec, &setup, &report, threads);
    print_summary(&run, &report);
    if report.status == ExecStatus::LostObject {
        let p = report.final_pose.translation.vector;
        println!(
            "lost at         ({:.3}, {:.3}, {:.3}) m: {}",
            p.x,
            p.y,
            p.z,
            match setup.world.reach.outside(&p) {
                o if o.is_empty() =>
                    "inside the reach, but the object fell or left the pusher's envelope"
                        .to_string(),
                o => format!("outside the reach: {o}"),
            }
        );
    }
    let scene = mjcf.join(setup.robot.scene());
    if let Some(t) = crate::bench::push::best_testspeed(&scene, threads, 20_000, 1) {
        println!(
            "testspeed       {t:.0} steps/s (mujoco-testspeed, same scene, {threads} thread(s)): planner {:.2}×, stepping alone {:.2}×",
            run.steps_per_s / t,
            run.stepping_steps_per_s / t
        );
    }

    write_csv(&csv, &nodes)?;
    draw_trial(&png, &spec, &setup, &report, &run)?;
    println!("wrote           {} and {}", csv.display(), png.display());
    Ok(())
}

/// What the trial has built so far, for the Ctrl-C report.
struct SoFar {
    nodes: usize,
    plans: usize,
    /// (ρ, m, degrees) of the node nearest the goal.
    best: (f64, f64, f64),
    clock: Instant,
}

/// The trial's nodes as the planner adds them: appended to
/// `push_trial_nodes.csv` (with `on_path` false: it is known only when the
/// plan ends) and tallied for the report Ctrl-C prints.
struct NodeStream {
    csv: Appender,
    path: String,
    row: PushNodeRow,
    so_far: Arc<Mutex<SoFar>>,
    failed: Option<anyhow::Error>,
}

impl NodeStream {
    /// Creates `csv` and installs the Ctrl-C report.
    fn open(csv: &Path, spec: &TrialSpec) -> Result<NodeStream> {
        let so_far = Arc::new(Mutex::new(SoFar {
            nodes: 0,
            plans: 0,
            best: (f64::INFINITY, f64::NAN, f64::NAN),
            clock: Instant::now(),
        }));
        let (shared, path) = (so_far.clone(), csv.display().to_string());
        let name = path.clone();
        crate::bench::interrupt::install_with("push", move || {
            let s = shared.lock().unwrap_or_else(|e| e.into_inner());
            format!(
                "{} node(s) over {} plan(s) in {:.1} s, best ρ {:.4} ({:.3} m / {:.1}° from the goal); the nodes so far are in {name}",
                s.nodes, s.plans, s.clock.elapsed().as_secs_f64(), s.best.0, s.best.1, s.best.2
            )
        });
        let row = PushNodeRow {
            config: spec.config.label.clone(),
            trial: spec.trial,
            seed: spec.seed,
            plan: 0,
            node: 0,
            iteration: 0,
            depth: 0,
            on_path: false,
            trans_err_m: 0.0,
            rot_err_deg: 0.0,
            rho: 0.0,
            elapsed_s: 0.0,
            sim_steps: 0,
        };
        Ok(NodeStream {
            csv: Appender::create(csv)?,
            path,
            row,
            so_far,
            failed: None,
        })
    }

    fn add(&mut self, plan: usize, r: &NodeRecord) {
        let mut s = self.so_far.lock().unwrap_or_else(|e| e.into_inner());
        s.nodes += 1;
        s.plans = s.plans.max(plan + 1);
        if r.error.rho < s.best.0 {
            s.best = (r.error.rho, r.error.pose.trans, r.error.pose.rot_deg);
        }
        let row = PushNodeRow {
            plan,
            node: r.node,
            iteration: r.iteration,
            depth: r.depth,
            trans_err_m: r.error.pose.trans,
            rot_err_deg: r.error.pose.rot_deg,
            rho: r.error.rho,
            elapsed_s: r.elapsed,
            sim_steps: r.sim_steps,
            ..self.row.clone()
        };
        if let Err(e) = self.csv.push(&row) {
            self.failed.get_or_insert(e);
        }
    }

    /// The first write error, if any.
    fn finish(self) -> Result<()> {
        match self.failed {
            Some(e) => Err(e.context(format!("writing {}", self.path))),
            None => Ok(()),
        }
    }
}

/// The trial the arguments ask for: the task (a random or the thesis's one,
/// with `--start`/`--goal` overriding its poses), planner and limits.
fn trial_spec(a: &PushArgs, setup: &Setup) -> Result<TrialSpec> {
    let random = if a.thesis_example {
        setup.thesis_task()?
    } else if let Some(name) = &a.task {
        let Some(def) = hard_task(name) else {
            anyhow::bail!("--task: unknown task '{name}' (known: {})", hard_names());
        };
        def.task(&setup.world, setup.pusher.as_ref())?
    } else {
        setup.random_task(a.seed)?
    };
    let start = match &a.start {
        Some(s) => parse_pose(s, &setup.world).context("--start")?,
        None => random.start,
    };
    let goal = match &a.goal {
        Some(s) => parse_pose(s, &setup.world).context("--goal")?,
        None => random.goal,
    };
    // Bad goals are refused before any planning starts.
    validate_pose(&setup.world, &goal).map_err(|e| anyhow::anyhow!("--goal: {e}"))?;
    validate_pose(&setup.world, &start).map_err(|e| anyhow::anyhow!("--start: {e}"))?;
    let mut config = if a.naive {
        Config::nrrt()
    } else {
        Config::rrt(a.n as usize)
    };
    config.push.n = a.n as usize;
    Ok(TrialSpec {
        config,
        trial: 0,
        seed: a.seed,
        task: Task { start, goal },
        perturbation: Perturbation::uniform(a.perturb),
        rrt: RrtParams {
            zeta1: a.max_nodes as usize,
            max_iterations: Some(a.max_iterations as usize),
            ..RrtParams::default()
        },
        exec: ExecParams {
            max_total_nodes: a.max_total_nodes.map(|n| n as usize),
            time_limit: a.time_limit.map(std::time::Duration::from_secs_f64),
            replan: a.replan,
            ..ExecParams::default()
        },
    })
}

/// Reports each new RRT node on stderr: on a terminal one line rewritten in
/// place, otherwise every tenth node.
fn progress_line(tty: bool) -> impl FnMut(usize, &NodeRecord) {
    let clock = Instant::now();
    let mut best = f64::INFINITY;
    move |plan: usize, r: &NodeRecord| {
        best = best.min(r.error.rho);
        let line = format!(
            "plan {plan}  nodes {:>4}  best ρ {:.4}  this node {:.3} m / {:.1}°  elapsed {:.1} s",
            r.node + 1,
            best,
            r.error.pose.trans,
            r.error.pose.rot_deg,
            clock.elapsed().as_secs_f64()
        );
        if tty {
            eprint!("\r{line}   ");
            let _ = std::io::stderr().flush();
        } else if (r.node + 1) % 10 == 0 {
            eprintln!("{line}");
        }
    }
}

/// The trial's outcome, cost and simulation speed on stdout.
fn print_summary(run: &PushRunRow, report: &ExecReport) {
    println!("status          {}", run.status);
    println!(
        "final error     {:.4} m, {:.2}° (ρ {:.4})",
        run.final_trans_err_m, run.final_rot_err_deg, run.final_rho
    );
    println!(
        "nodes           {} (over {} plan(s)), {} RRT iterations",
        run.nodes,
        report.plans.len(),
        run.iterations
    );
    println!(
        "pushes          {} executed ({} on the first plan; {} re-selected while tracking)",
        run.pushes, run.planned_pushes, run.reselected
    );
    println!("re-plans        {} ({})", run.replans, run.replan);
    for (i, why) in report.replan_reasons.iter().enumerate() {
        let plan = report.plans.get(i + 1);
        let joined = match plan.and_then(|p| p.grafted) {
            Some(j) => format!("; joined the previous path at its step {j}"),
            None => String::new(),
        };
        let nodes = plan.map_or(0, |p| p.nodes.len());
        println!("  re-plan {:>2}    {why} ({nodes} nodes{joined})", i + 1);
    }
    println!("planning time   {:.2} s", run.planning_time_s);
    println!(
        "simulated       {} steps, {:.0} steps/s while planning",
        run.sim_steps, run.steps_per_s
    );
    println!(
        "mj_step         {:.0} % of worker time while planning (stepping alone {:.0} steps/s); {} steps executing",
        run.mj_step_share * 100.0,
        run.stepping_steps_per_s,
        run.exec_sim_steps
    );
    let steps: usize = report.plans.iter().map(|p| p.sim_steps).sum();
    let two: usize = report.plans.iter().map(|p| p.two_worker_steps).sum();
    if two > 0 {
        println!(
            "2-worker bound  {:.3}× (planning steps over their batches' length on two workers, each taking the next candidate: the 2-thread speed-up the batches' ends allow)",
            steps as f64 / two as f64
        );
    }
    let mut guessed = crate::push::local::Speculation::default();
    for p in &report.plans {
        guessed += p.speculation;
    }
    if guessed.batches > 0 {
        println!(
            "speculation     {} of {} next batches started on a guess held; {} candidates simulated on guesses, {} steps of dropped guesses",
            guessed.kept, guessed.batches, guessed.candidates, guessed.wasted_steps
        );
    }
}

/// The start and every observed pose with the push that led there, drawn to `png`.
fn draw_trial(
    png: &Path,
    spec: &TrialSpec,
    setup: &Setup,
    report: &ExecReport,
    run: &PushRunRow,
) -> Result<()> {
    let mut frames = vec![Frame {
        pose: report.start,
        push: None,
    }];
    frames.extend(report.executed.iter().map(|e| Frame {
        pose: e.observed,
        push: Some((e.push.start, e.push.end)),
    }));
    draw_solution(
        png,
        &format!(
            "{} — {} push(es), {} re-plan(s), final error {:.1} cm / {:.1}° ({})",
            spec.config.label,
            run.pushes,
            run.replans,
            run.final_trans_err_m * 100.0,
            run.final_rot_err_deg,
            run.status
        ),
        &setup.world,
        &frames,
        &spec.task.goal,
    )
}
