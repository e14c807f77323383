//! The benchmark suites behind `spamplan bench`. Each suite is a module with a
//! `run(&Context) -> Result<()>` that writes its CSV and charts into `ctx.out`;
//! adding a suite means adding a module and a `Suite` variant. After the
//! suites, `summary.md` ([`summary`]) and `meta.json` ([`meta`]) are rewritten
//! from what the directory holds.

pub mod charts;
pub mod grasp;
pub mod identity;
pub mod interrupt;
pub mod meta;
pub mod ompl_log;
pub mod paired;
pub mod physics;
pub mod push;
pub mod record;
pub mod stats;
pub mod summary;
pub mod sweep;
pub mod workers;

use std::path::PathBuf;

use anyhow::{Context as _, Result};

pub use meta::RunMeta;

/// Which benchmark suite(s) a run holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Suite {
    Physics,
    Push,
    Grasp,
    /// Every suite (physics, push, grasp).
    All,
}

/// Everything a suite needs to know about the run.
#[derive(Debug, Clone)]
pub struct Context {
    pub out: PathBuf,
    pub mjcf: PathBuf,
    pub threads: usize,
    pub seed: u64,
    pub quick: bool,
    pub meta: RunMeta,
    pub push: push::PushOptions,
    pub grasp: grasp::GraspOptions,
}

impl Context {
    /// A rayon pool with exactly `n` workers.
    pub fn pool(n: usize) -> Result<rayon::ThreadPool> {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .context("cannot start worker threads")
    }
}

/// `dir/stem_suffix.ext` for `dir/stem.ext`.
pub fn suffixed(p: &std::path::Path, suffix: &str) -> PathBuf {
    let stem = p.file_stem().map_or("ompl".into(), |s| s.to_string_lossy());
    let name = match p.extension() {
        Some(e) => format!("{stem}_{suffix}.{}", e.to_string_lossy()),
        None => format!("{stem}_{suffix}"),
    };
    p.with_file_name(name)
}

/// Runs the chosen suite(s), then rewrites `meta.json` and `summary.md`
/// from what the output directory now holds.
pub fn run(ctx: &Context, suite: Suite) -> Result<()> {
    if matches!(suite, Suite::Physics | Suite::All) {
        physics::run(ctx)?;
    }
    if matches!(suite, Suite::Push | Suite::All) {
        push::run(ctx, &ctx.push)?;
    }
    if matches!(suite, Suite::Grasp | Suite::All) {
        grasp::run(ctx, &ctx.grasp)?;
    }
    meta::write_combined(&ctx.out, "bench", Some(&ctx.meta))?;
    summary::write(&ctx.out)?;
    Ok(())
}

/// `spamplan plot DIR`: every chart whose CSVs are in `dir`, `summary.md`,
/// and `meta.json` when the suites' meta files are there.
pub fn replot(dir: &std::path::Path) -> Result<()> {
    anyhow::ensure!(
        dir.is_dir(),
        "results directory {} not found",
        dir.display()
    );
    // every CSV the summary reads parses before anything is redrawn
    let summary = summary::compose(dir)?;
    let mut drawn = 0;
    if physics::replot(dir)? {
        drawn += 1;
    }
    if push::replot(dir)? {
        drawn += 1;
    }
    if grasp::replot(dir)? {
        drawn += 1;
    }
    anyhow::ensure!(drawn > 0, "no benchmark CSVs in {}", dir.display());
    if let Some(text) = summary {
        summary::write_text(dir, &text)?;
    }
    if std::fs::read_dir(dir)?
        .filter_map(|e| e.ok())
        .any(|e| e.file_name().to_string_lossy().ends_with("_meta.json"))
    {
        meta::write_combined(dir, "plot", None)?;
    }
    Ok(())
}

/// `spamplan merge DIR… --out OUT`.
pub fn merge(dirs: &[PathBuf], out: &std::path::Path) -> Result<()> {
    sweep::check_dirs(dirs)?;
    let pushed = push::merge(dirs, out)?;
    let grasped = grasp::merge(dirs, out)?;
    anyhow::ensure!(
        pushed || grasped,
        "no shard results (push_runs.csv, grasp_runs.csv) in the given directories"
    );
    meta::write_combined(out, "merge", None)?;
    summary::write(out)?;
    Ok(())
}
