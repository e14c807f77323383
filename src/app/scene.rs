//! `spamplan scene FILE.xml`: load a scene, print its sizes, simulate it and
//! report steps/s and MuJoCo's warnings.

use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};

use crate::cli::SceneArgs;
use crate::mujoco::{Data, MjError, Model};

/// Longest simulation `scene` runs (s of simulated time): a day.
pub const MAX_SECONDS: f64 = 86_400.0;

pub fn scene(a: SceneArgs) -> Result<()> {
    anyhow::ensure!(
        a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= MAX_SECONDS,
        "--seconds {:?} must be a positive number of seconds up to {MAX_SECONDS}",
        a.seconds
    );
    let model = Arc::new(Model::from_file(&a.file)?);
    println!("scene     {}", a.file.display());
    println!(
        "nq {}  nv {}  nbody {}  ngeom {}  nu {}  nsensor {}  timestep {} s",
        model.nq(),
        model.nv(),
        model.nbody(),
        model.ngeom(),
        model.nu(),
        model.nsensor(),
        model.timestep()
    );
    let mut data = Data::new(model.clone())?;
    let steps = (a.seconds / model.timestep()).ceil() as usize;
    let t0 = Instant::now();
    let mut done = 0usize;
    let mut warning = None;
    for _ in 0..steps {
        match data.step() {
            Ok(()) => done += 1,
            Err(e @ MjError::Warning { .. }) => {
                warning = Some(e);
                break;
            }
            Err(e) => return Err(e).with_context(|| format!("stepping {}", a.file.display())),
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "stepped   {done} steps ({:.3} s simulated) in {:.3} s wall: {:.0} steps/s",
        done as f64 * model.timestep(),
        wall,
        done as f64 / wall.max(1e-12)
    );
    let all = data.warnings();
    if all.is_empty() {
        println!("warnings  none");
    }
    for (name, count) in &all {
        println!("warning   {name}: raised {count} time(s)");
    }
    match warning {
        Some(w) => anyhow::bail!("{}: the simulation failed: {w}", a.file.display()),
        None => Ok(()),
    }
}
