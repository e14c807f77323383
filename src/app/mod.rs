//! What each subcommand does: the only place that knows both the command-line
//! types ([`crate::cli`]) and the domain. One file per subcommand.

pub mod bench;
pub mod grasp;
pub mod object;
pub mod perceive;
pub mod plan;
pub mod push;
pub mod scene;

use anyhow::{Context, Result};

use crate::cli::{Cli, Command, RobotName};
use crate::push::trial::Robot;

pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Scene(a) => scene::scene(a),
        Command::Bench(a) => bench::run(a),
        Command::Push(a) => push::run(a),
        Command::Plot(a) => crate::bench::replot(&a.dir),
        Command::Merge(a) => crate::bench::merge(&a.dirs, &a.out),
        Command::Plan(a) => plan::run(a),
        Command::Grasp(a) => grasp::run(a),
        Command::Perceive(a) => perceive::run(a),
        Command::Object(c) => object::run(c),
    }
}

/// The robot a CLI name stands for.
pub fn robot(r: RobotName) -> Robot {
    match r {
        RobotName::Katana => Robot::Katana,
        RobotName::Finger => Robot::Finger,
    }
}

/// Fails unless `path` can be written, before anything runs: its
/// directory must exist, and the file is opened for appending (created and
/// removed again when it did not exist), so nothing already there is lost.
pub fn probe_writable(path: &std::path::Path) -> Result<()> {
    let existed = path.exists();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .with_context(|| format!("cannot write {}", path.display()))?;
    if !existed {
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}
