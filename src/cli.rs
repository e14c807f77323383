//! Command-line interface (clap derive only; the work is done in `app`).

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

/// Planning Simultaneous Perception and Manipulation — benchmarks on MuJoCo 2.2.
#[derive(Debug, Parser)]
#[command(name = "spamplan", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Load an MJCF scene, print its sizes, simulate one second and report steps/s.
    Scene(SceneArgs),
    /// Run the benchmark suites and write CSV + PNG charts (the main job).
    Bench(BenchArgs),
}

#[derive(Debug, clap::Args)]
pub struct SceneArgs {
    /// The MJCF file to load.
    pub file: PathBuf,
    /// Simulated seconds to step.
    #[arg(long, default_value_t = 1.0, value_parser = positive_f64)]
    pub seconds: f64,
}

/// Which benchmark suite(s) to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SuiteName {
    /// Simulated steps per second of every world scene under mjcf/, on 1 and on all threads.
    Physics,
    /// Every suite.
    All,
}

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Suite to run.
    #[arg(long, value_enum, default_value_t = SuiteName::All)]
    pub suite: SuiteName,
    /// Output directory for CSV and PNG files.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Worker threads for the parallel runs (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Seed of every random source in the run.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Directory holding the MJCF scenes.
    #[arg(long, default_value = "mjcf")]
    pub mjcf: PathBuf,
    /// A short run (fewer steps/trials) for CI and smoke tests.
    #[arg(long)]
    pub quick: bool,
}

fn positive_f64(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' must be a positive number"))
    }
}
