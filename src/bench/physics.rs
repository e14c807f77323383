//! Physics suite: simulated steps per second of every world scene under
//! `mjcf/`, through our safe layer, on 1 thread and on all threads (one `Data`
//! per thread over one shared `Model`), next to Debian's `mujoco-testspeed` on
//! the same scene, step count and thread count when it is installed.
//!
//! Definitions (the same as `mujoco-testspeed`'s): each worker steps `steps`
//! times with Gaussian control noise (σ = 0.01, precomputed, seeded);
//! steps/s = threads × steps / mean per-thread wall time.

use std::path::Path;
use std::process::Command;
use std::sync::{Arc, Barrier, Mutex};
use std::time::Instant;

use anyhow::{Context as _, Result};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use plotters::prelude::*;

use crate::bench::Context;
use crate::mujoco::{Data, MjError, Model};
use crate::plot::style::{ensure_font, PALETTE};
use crate::world::scenes;

/// Control noise σ, as `mujoco-testspeed`'s default `ctrlnoise`.
pub const CTRL_NOISE: f64 = 0.01;

/// One row of `physics.csv`: one scene × thread count.
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
pub struct PhysicsRow {
    pub scene: String,
    pub threads: usize,
    pub steps_per_thread: usize,
    pub repeats: usize,
    /// Best over repeats, steps/s summed over threads; empty when MuJoCo
    /// raised a warning (a diverged run measures nothing).
    pub steps_per_s: Option<f64>,
    /// `mujoco-testspeed` on the same scene/steps/threads (best over repeats), if installed.
    pub testspeed_steps_per_s: Option<f64>,
    /// steps_per_s / testspeed_steps_per_s.
    pub ratio_vs_testspeed: Option<f64>,
    pub warnings: usize,
    /// `ok`, or `diverged` when any step raised a MuJoCo warning.
    pub status: String,
    pub nq: usize,
    pub nv: usize,
    pub ngeom: usize,
    pub timestep: f64,
    pub seed: u64,
    pub mujoco_version: String,
    pub host_cores: usize,
    pub git_commit: String,
}

/// Result of one timed run of our stepping loop.
#[derive(Debug, Clone, Copy)]
pub struct Throughput {
    pub steps_per_s: f64,
    pub warnings: usize,
}

/// Steps `model` on `threads` workers, each with its own `Data`; returns the
/// aggregate steps/s. Noise for worker w comes from seed (seed, w) only.
pub fn measure(model: &Arc<Model>, threads: usize, steps: usize, seed: u64) -> Result<Throughput> {
    let pool = Context::pool(threads)?;
    let barrier = Barrier::new(threads);
    let results: Mutex<Vec<Result<(f64, usize), MjError>>> = Mutex::new(Vec::new());
    pool.broadcast(|bc| {
        let r = (|| {
            let mut data = Data::new(model.clone())?;
            let nu = model.nu();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(bc.index() as u64);
            let normal = Normal::new(0.0, CTRL_NOISE).expect("σ > 0");
            let noise: Vec<f64> = (0..steps * nu).map(|_| normal.sample(&mut rng)).collect();
            let mut warnings = 0;
            barrier.wait();
            let t0 = Instant::now();
            for i in 0..steps {
                data.ctrl_mut()
                    .copy_from_slice(&noise[i * nu..(i + 1) * nu]);
                match data.step() {
                    Ok(()) => {}
                    Err(MjError::Warning { .. }) => {
                        warnings += 1;
                        data.reset()?;
                    }
                    Err(e) => return Err(e),
                }
            }
            Ok((t0.elapsed().as_secs_f64(), warnings))
        })();
        results.lock().expect("no poisoned lock").push(r);
    });
    let results = results.into_inner().expect("no poisoned lock");
    let mut total_time = 0.0;
    let mut warnings = 0;
    for r in results {
        let (t, w) = r?;
        total_time += t;
        warnings += w;
    }
    let mean_time = total_time / threads as f64;
    Ok(Throughput {
        steps_per_s: (threads * steps) as f64 / mean_time.max(1e-12),
        warnings,
    })
}

/// Runs `mujoco-testspeed FILE steps threads 0.01` in a scratch directory and
/// returns its aggregate steps/s (its per-thread figure × threads), or None if
/// the tool is not installed or its output cannot be read.
pub fn testspeed(scene: &Path, steps: usize, threads: usize) -> Option<f64> {
    let scene = std::fs::canonicalize(scene).ok()?;
    let scratch = tempfile::tempdir().ok()?;
    let out = Command::new("mujoco-testspeed")
        .arg(&scene)
        .arg(steps.to_string())
        .arg(threads.to_string())
        .arg(CTRL_NOISE.to_string())
        .current_dir(scratch.path())
        .stdin(std::process::Stdio::null())
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let per_thread: f64 = text
        .lines()
        .find(|l| l.trim_start().starts_with("Steps per second"))?
        .split(':')
        .nth(1)?
        .trim()
        .parse()
        .ok()?;
    Some(per_thread * threads as f64)
}

/// Best of `repeats` timed runs (ours, mujoco-testspeed's if installed) and
/// the warnings raised over all of them.
fn best_of(
    model: &Arc<Model>,
    file: &Path,
    threads: usize,
    steps: usize,
    repeats: usize,
    seed: u64,
) -> Result<(f64, Option<f64>, usize)> {
    let mut best = 0.0f64;
    let mut best_ref: Option<f64> = None;
    let mut warnings = 0;
    for _ in 0..repeats {
        let m = measure(model, threads, steps, seed)
            .with_context(|| format!("stepping {}", file.display()))?;
        best = best.max(m.steps_per_s);
        warnings += m.warnings;
        if let Some(r) = testspeed(file, steps, threads) {
            best_ref = Some(best_ref.map_or(r, |b: f64| b.max(r)));
        }
    }
    Ok((best, best_ref, warnings))
}

pub fn run(ctx: &Context) -> Result<()> {
    let scene_files = scenes::world_scenes(&ctx.mjcf)?;
    anyhow::ensure!(
        !scene_files.is_empty(),
        "no world scenes under {}",
        ctx.mjcf.display()
    );
    let (steps, repeats) = if ctx.quick { (4_000, 1) } else { (20_000, 3) };
    let mut thread_counts = vec![1];
    if ctx.threads > 1 {
        thread_counts.push(ctx.threads);
    }
    let csv_path = ctx.out.join("physics.csv");
    let mut rows = Vec::new();
    for file in &scene_files {
        let name = scenes::scene_name(&ctx.mjcf, file);
        let model = Arc::new(Model::from_file(file)?);
        for &t in &thread_counts {
            let (best, best_ref, warnings) = best_of(&model, file, t, steps, repeats, ctx.seed)?;
            let row = PhysicsRow {
                scene: name.clone(),
                threads: t,
                steps_per_thread: steps,
                repeats,
                steps_per_s: (warnings == 0).then(|| best.round()),
                testspeed_steps_per_s: best_ref.map(f64::round),
                ratio_vs_testspeed: best_ref
                    .filter(|_| warnings == 0)
                    .map(|r| (best / r * 1000.0).round() / 1000.0),
                warnings,
                status: if warnings == 0 { "ok" } else { "diverged" }.into(),
                nq: model.nq(),
                nv: model.nv(),
                ngeom: model.ngeom(),
                timestep: model.timestep(),
                seed: ctx.seed,
                mujoco_version: ctx.meta.mujoco_version.clone(),
                host_cores: ctx.meta.host_cores,
                git_commit: ctx.meta.git_commit.clone(),
            };
            eprintln!(
                "physics  {:<28} threads {:>2}  {:>9} steps/s  (mujoco-testspeed {})",
                row.scene,
                row.threads,
                row.steps_per_s.map_or_else(
                    || format!("diverged: {warnings} MuJoCo warning(s)"),
                    |v| format!("{v:.0}")
                ),
                row.testspeed_steps_per_s
                    .map_or("not installed".to_string(), |r| format!("{r:.0}"))
            );
            rows.push(row);
        }
    }
    crate::bench::record::write_csv(&csv_path, &rows)?;
    physics_chart(&ctx.out.join("physics.png"), &rows)?;
    eprintln!("physics  wrote {} and physics.png", csv_path.display());
    let diverged: Vec<String> = rows
        .iter()
        .filter(|r| r.status != "ok")
        .map(|r| {
            format!(
                "{} ({} thread(s), {} warnings)",
                r.scene, r.threads, r.warnings
            )
        })
        .collect();
    anyhow::ensure!(
        diverged.is_empty(),
        "physics: no steps/s for scenes whose simulation diverged: {}",
        diverged.join(", ")
    );
    Ok(())
}

/// Redraws `physics.png` from `physics.csv` in `dir` (false if there is none).
pub fn replot(dir: &Path) -> Result<bool> {
    let csv = dir.join("physics.csv");
    if !csv.exists() {
        return Ok(false);
    }
    let rows: Vec<PhysicsRow> = crate::bench::sweep::read_rows(&csv)?;
    physics_chart(&dir.join("physics.png"), &rows)?;
    Ok(true)
}

/// One bar series of [`physics_chart`]: label, thread count, ours (or mujoco-testspeed's).
type Series = (String, usize, bool);

/// The chart's series: ours at every thread count, and mujoco-testspeed's where measured.
fn chart_series(rows: &[PhysicsRow], threads: &[usize]) -> Vec<Series> {
    let mut series = Vec::new();
    for &t in threads {
        series.push((format!("spamplan, {t} thread(s)"), t, true));
        if rows
            .iter()
            .any(|r| r.threads == t && r.testspeed_steps_per_s.is_some())
        {
            series.push((format!("mujoco-testspeed, {t} thread(s)"), t, false));
        }
    }
    series
}

/// The log-scale y range over every measured speed.
fn y_range(rows: &[PhysicsRow]) -> (f64, f64) {
    let vals = || {
        rows.iter()
            .flat_map(|r| [r.steps_per_s, r.testspeed_steps_per_s])
            .flatten()
            .filter(|v| *v > 0.0)
    };
    let ymax = vals().fold(1.0f64, f64::max) * 2.0;
    let ymin = (vals().fold(f64::INFINITY, f64::min) / 2.0).clamp(1.0, ymax / 10.0);
    (ymin, ymax)
}

/// Grouped bars: per scene, ours and mujoco-testspeed's steps/s at each thread count.
pub fn physics_chart(path: &Path, rows: &[PhysicsRow]) -> Result<()> {
    ensure_font()?;
    let mut scenes: Vec<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    let mut threads: Vec<usize> = rows.iter().map(|r| r.threads).collect();
    threads.sort_unstable();
    threads.dedup();
    let series = chart_series(rows, &threads);
    let value = |scene: &str, t: usize, ours: bool| -> Option<f64> {
        let r = rows.iter().find(|r| r.scene == scene && r.threads == t)?;
        if ours {
            r.steps_per_s
        } else {
            r.testspeed_steps_per_s
        }
    };
    // Log scale: the scenes' speeds differ by orders of magnitude.
    let (ymin, ymax) = y_range(rows);

    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let n = scenes.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Simulated steps per second (MuJoCo 2.2.2)",
            ("sans-serif", 24),
        )
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..n as f64, (ymin..ymax).log_scale())?;
    let labels = scenes.clone();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n.max(1) * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 && i < labels.len() {
                labels[i].to_string()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| format!("{y:.0}"))
        .y_desc("steps / s (log scale)")
        .label_style(("sans-serif", 15))
        .draw()?;
    let k = series.len().max(1) as f64;
    let width = 0.8 / k;
    for (si, (label, t, ours)) in series.iter().enumerate() {
        let color = PALETTE[si % PALETTE.len()];
        let bars: Vec<_> = scenes
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                let v = value(s, *t, *ours)?;
                let x0 = i as f64 + 0.1 + si as f64 * width;
                Some(Rectangle::new(
                    [(x0, ymin), (x0 + width * 0.92, v)],
                    color.filled(),
                ))
            })
            .collect();
        chart
            .draw_series(bars)?
            .label(label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
