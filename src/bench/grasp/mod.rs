//! Grasp suite (thesis §7.4.2, Figs. 7.9–7.12): objects × view conditions
//! {1, 3, 5, 7} × T trials; in each trial one perceived scenario (object
//! dropped at a random stable pose, `views` random query views, the belief)
//! on which ELEMENTARY, MYCROFT and IR3ne all run from the same belief and
//! ground truth ([`run_trial`]), so the strategies are compared on identical
//! cases.
//!
//! Trials run in parallel, one per worker (`--threads`); each finished trial
//! is appended and flushed at once (iteration rows first, then its run rows,
//! which mark it as done), and at the end both CSVs are rewritten in the
//! canonical order (object, views as given, trial, strategy), so the files do
//! not depend on the thread count, on sharding or on interruptions.
//!
//! Outputs: `grasp_runs.csv`, `grasp_iterations.csv`, `grasp_meta.json`, the
//! charts `grasp_OBJECT.png` (one sheet per object, Figs. 7.9–7.12) and
//! `grasp_summary.png` (all objects pooled).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context as _, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::bench::charts::{band_grid, BandSeries, Panel};
use crate::bench::ompl_log::{OmplExperiment, OmplPlanner, OmplType};
use crate::bench::stats::{mean_ci95, wilson95};
use crate::bench::sweep::{read_rows, read_shards, Appender, Shard};
use crate::bench::Context;
use crate::grasp::scenario::ObjectModel;
use crate::grasp::strategy::{Iteration, IterationEnd, Strategy, StrategyOutcome, StrategyParams};
use crate::grasp::trial::{run_trial, GraspTrial, TrialCondition};
use crate::perception::calibration::Calibration;
use crate::perception::estimate::Estimator;
use crate::seed::{derive_seed, stream};

mod charts;
mod ompl;
mod rows;
mod run;
mod table;
pub mod upside_down;

pub use charts::*;
pub use ompl::*;
pub use rows::*;
pub use run::*;
pub use table::*;

pub const RUNS_CSV: &str = "grasp_runs.csv";
pub const ITERATIONS_CSV: &str = "grasp_iterations.csv";
pub const META_JSON: &str = "grasp_meta.json";

/// The thesis's four objects (§7.4.2).
pub const DEFAULT_OBJECTS: [&str; 4] = ["jug", "coke_bottle", "stapler", "spray_bottle"];
/// The thesis's view conditions: query clouds of 1, 3, 5 or 7 random views.
pub const DEFAULT_VIEWS: [usize; 4] = [1, 3, 5, 7];
/// The calibration conditions: an exact calibration, and the thesis's
/// regime (Table 6.1's estimates start 5.3–6.4 cm off the truth).
pub const DEFAULT_POSE_ERRORS: [f64; 2] = [0.0, 6.0];
pub use crate::grasp::scoring::{GRASP_TOLERANCE_DEG, GRASP_TOLERANCE_M};

/// Trials per object and view condition.
pub struct GraspSize;

impl GraspSize {
    /// `--quick`: one trial per condition (16 trials, about a minute on 2 cores).
    pub const QUICK: usize = 1;
    /// Default: two per condition (32 trials, a few minutes on 2 cores).
    pub const DEFAULT: usize = 2;
    /// `--full`: the thesis's 120 trials per object = 30 per view condition.
    pub const FULL: usize = 30;
}

/// Options of the grasp suite beyond the common ones.
#[derive(Debug, Clone)]
pub struct GraspOptions {
    /// Object names (mjcf/objects) or paths to NAME.xml.
    pub objects: Vec<String>,
    pub views: Vec<usize>,
    /// Calibration conditions: median pose error (cm), [`DEFAULT_POSE_ERRORS`].
    pub pose_errors: Vec<f64>,
    /// Calibration draws per fitted particle ([`Calibration::draws`];
    /// `--belief-draws`).
    pub belief_draws: usize,
    /// Pose estimators, each run on the same scenarios (default: mean-shift
    /// + clustering, §7.3.1).
    pub estimators: Vec<Estimator>,
    /// Trials per object and view condition.
    pub trials: usize,
    pub resume: bool,
    pub shard: Shard,
    pub ompl_log: Option<PathBuf>,
    pub params: StrategyParams,
    /// Stop with an error once this many trials are written (a deterministic
    /// interruption, for testing `--resume`).
    pub stop_after: Option<usize>,
}

impl GraspOptions {
    pub fn new(objects: Option<Vec<String>>, views: Option<Vec<usize>>, trials: usize) -> Self {
        GraspOptions {
            objects: objects.unwrap_or_else(|| DEFAULT_OBJECTS.map(String::from).to_vec()),
            views: views.unwrap_or_else(|| DEFAULT_VIEWS.to_vec()),
            pose_errors: DEFAULT_POSE_ERRORS.to_vec(),
            belief_draws: crate::perception::calibration::DEFAULT_DRAWS,
            estimators: vec![Estimator::MeanShiftClustering],
            trials,
            resume: false,
            shard: Shard::ALL,
            ompl_log: None,
            params: StrategyParams::default(),
            stop_after: None,
        }
    }
}

/// The strategies every trial runs, in CSV order.
const STRATEGIES: [Strategy; 3] = Strategy::ALL;

/// One trial to run.
#[derive(Debug, Clone)]
pub(crate) struct Job {
    /// Position in the full sweep (object, views, trial): what `--shard` splits.
    index: usize,
    object: String,
    views: usize,
    pose_error_cm: f64,
    estimator: Estimator,
    trial: usize,
    seed: u64,
}

impl Job {
    /// The trial's identity in the CSVs.
    fn key(&self) -> Key {
        (
            self.object.clone(),
            self.views,
            pe_key(self.pose_error_cm),
            self.estimator.name().to_string(),
            self.trial,
        )
    }
}

/// A trial's identity in the CSVs: object, views, pose-error condition (see
/// [`pe_key`]), estimator, trial.
type Key = (String, usize, i64, String, usize);

/// FNV-1a: a stable hash of an object name for seed derivation (seeds must
/// not change when objects are added, removed or reordered).
fn name_hash(s: &str) -> u64 {
    crate::seed::fnv1a(s.as_bytes())
}

/// Seed of trial `trial` of `object` with `views` views.
pub fn trial_seed(seed: u64, object: &str, views: usize, trial: usize) -> u64 {
    derive_seed(
        seed,
        &[
            stream::GRASP_TRIAL,
            name_hash(object),
            views as u64,
            trial as u64,
        ],
    )
}

/// Seed of the object model (model cloud, surflet table) of `object`.
pub fn model_seed(seed: u64, object: &str) -> u64 {
    derive_seed(seed, &[stream::GRASP_OBJECT_MODEL, name_hash(object)])
}

fn looks_like_path(s: &str) -> bool {
    s.ends_with(".xml") || s.contains('/') || s.contains(std::path::MAIN_SEPARATOR)
}

/// The name an object argument stands for: a bare name, or a path's file stem.
pub fn object_name(arg: &str) -> String {
    if looks_like_path(arg) {
        Path::new(arg)
            .file_stem()
            .map_or(arg.to_string(), |s| s.to_string_lossy().into_owned())
    } else {
        arg.to_string()
    }
}

/// Checks every object before anything runs or is written, so a typo is one
/// error line, not an error after minutes of other objects.
fn check_objects(objects: &[String], mjcf: &Path) -> Result<()> {
    let dir = mjcf.join("objects");
    let mut names = BTreeSet::new();
    for o in objects {
        if !names.insert(object_name(o)) {
            bail!("object '{}' is given twice in --objects", object_name(o));
        }
        if looks_like_path(o) {
            let p = Path::new(o);
            if !p.is_file() {
                bail!("object file {o} not found");
            }
            let grasp = p.with_extension("grasp.toml");
            if !grasp.is_file() {
                bail!("object {o} has no grasp file {} beside it", grasp.display());
            }
        } else if !dir.join(format!("{o}.xml")).is_file() {
            let mut known: Vec<String> = std::fs::read_dir(&dir)
                .map(|rd| {
                    rd.filter_map(|e| e.ok())
                        .filter_map(|e| {
                            let n = e.file_name().to_string_lossy().into_owned();
                            n.strip_suffix(".xml").map(String::from)
                        })
                        .filter(|n| dir.join(format!("{n}.grasp.toml")).is_file())
                        .collect()
                })
                .unwrap_or_default();
            known.sort();
            bail!(
                "unknown object '{o}' in --objects (known in {}: {})",
                dir.display(),
                known.join(", ")
            );
        }
    }
    Ok(())
}

/// Every job of the sweep, in canonical order.
fn all_jobs(seed: u64, opts: &GraspOptions) -> Vec<Job> {
    let mut jobs = Vec::new();
    for o in &opts.objects {
        let name = object_name(o);
        for &v in &opts.views {
            for &pe in &opts.pose_errors {
                for &estimator in &opts.estimators {
                    for t in 0..opts.trials {
                        jobs.push(Job {
                            index: jobs.len(),
                            object: name.clone(),
                            views: v,
                            pose_error_cm: pe,
                            estimator,
                            trial: t,
                            seed: trial_seed(seed, &name, v, t),
                        });
                    }
                }
            }
        }
    }
    jobs
}

/// `spamplan merge` for the grasp suite: shard outputs → one results set in
/// the order a single run writes.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<bool> {
    crate::bench::identity::check_merge(dirs, META_JSON)?;
    let Some((runs, iters)) =
        read_shards::<GraspRunRow, GraspIterationRow>(dirs, RUNS_CSV, ITERATIONS_CSV)?
    else {
        return Ok(false);
    };
    let (mut runs, mut iters, _) = complete_trials(runs, iters);
    let meta_dir = dirs.iter().find(|d| d.join(META_JSON).exists());
    let order = meta_dir
        .and_then(|d| Order::of_dir(d))
        .unwrap_or_else(Order::none);
    order.sort(&mut runs, &mut iters);
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    crate::bench::record::write_csv(&out.join(RUNS_CSV), &runs)?;
    crate::bench::record::write_csv(&out.join(ITERATIONS_CSV), &iters)?;
    if let Some(d) = meta_dir {
        let text = std::fs::read_to_string(d.join(META_JSON))?;
        let mut v: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", d.join(META_JSON).display()))?;
        v["shard"] = serde_json::json!("0/1");
        v["merged_from"] = serde_json::json!(dirs
            .iter()
            .map(|d| d.display().to_string())
            .collect::<Vec<_>>());
        std::fs::write(out.join(META_JSON), serde_json::to_string_pretty(&v)?)?;
    }
    charts(out, &runs, &order)?;
    Ok(true)
}

/// `spamplan plot` for the grasp suite: redraw the charts from the CSV alone.
pub fn replot(dir: &Path) -> Result<bool> {
    if !dir.join(RUNS_CSV).exists() {
        return Ok(false);
    }
    let runs: Vec<GraspRunRow> = read_rows(&dir.join(RUNS_CSV))?;
    let order = Order::of_dir(dir).unwrap_or_else(Order::none);
    charts(dir, &runs, &order)?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_depend_on_the_trial_not_on_the_list() {
        let a = trial_seed(1, "jug", 3, 0);
        assert_eq!(a, trial_seed(1, "jug", 3, 0));
        assert_ne!(a, trial_seed(1, "jug", 3, 1));
        assert_ne!(a, trial_seed(1, "jug", 5, 0));
        assert_ne!(a, trial_seed(1, "stapler", 3, 0));
        assert_ne!(a, trial_seed(2, "jug", 3, 0));
        assert_eq!(object_name("some/dir/mug.xml"), "mug");
        assert_eq!(object_name("jug"), "jug");
    }

    /// The committed main job's `grasp_runs.csv` (`results/`).
    fn main_job_rows() -> Vec<GraspRunRow> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("results")
            .join(RUNS_CSV);
        crate::bench::sweep::read_rows(&path).unwrap()
    }

    #[test]
    fn the_progress_line_tells_a_lift_off_target_from_a_success() {
        // one committed row of the main job, its outcome set three ways
        let rows = main_job_rows();
        let r = GraspRunRow {
            strategy: "mycroft".into(),
            status: "success".into(),
            coverage_pct: Some(50.0),
            ..rows[0].clone()
        };
        let line = |success, lifted, status: &str| {
            progress_line(&[GraspRunRow {
                success,
                lifted,
                status: status.into(),
                ..r.clone()
            }])
        };
        let ok = line(true, true, "success");
        assert!(ok.contains("MYCROFT ok ("), "{ok}");
        let off = line(false, true, "success");
        assert!(off.contains("MYCROFT lifted off target ("), "{off}");
        let failed = line(false, false, "lift_failed");
        assert!(failed.contains("MYCROFT lift_failed ("), "{failed}");
    }

    #[test]
    fn each_calibration_condition_gets_its_own_coverage_panels() {
        // the main job's committed rows: 0 and 6 cm on the same scenarios
        let rows = main_job_rows();
        let jug: Vec<&GraspRunRow> = rows.iter().filter(|r| r.object == "jug").collect();
        let order = Order {
            objects: vec!["jug".into()],
            views: vec![1, 3, 5, 7],
            pose_errors: vec![0.0, 6.0],
            estimators: vec!["cluster".into()],
        };
        let panels = charts::condition_panels(&jug, &order);
        assert_eq!(panels.len(), 8);
        assert!(panels[..4]
            .iter()
            .all(|p| p.title.ends_with(", 0 cm calibration error")));
        assert!(panels[4..]
            .iter()
            .all(|p| p.title.ends_with(", 6 cm calibration error")));
        // the initial estimate's mean linear error (mm) in each block is its
        // own condition's: about 1 mm at 0 cm, centimetres at 6 cm
        let initial = |p: &crate::bench::charts::Panel| -> Vec<f64> {
            let s = p
                .series
                .iter()
                .find(|s| s.label == "initial estimate")
                .unwrap();
            s.points.iter().map(|q| q.1).collect()
        };
        assert!(
            initial(&panels[2]).iter().all(|&m| m < 10.0),
            "{:?}",
            initial(&panels[2])
        );
        assert!(
            initial(&panels[6]).iter().all(|&m| m > 20.0),
            "{:?}",
            initial(&panels[6])
        );
        // one condition: the four panels as they were
        let at6: Vec<&GraspRunRow> = jug
            .iter()
            .copied()
            .filter(|r| r.pose_error_cm == 6.0)
            .collect();
        let one = charts::condition_panels(&at6, &order);
        assert_eq!(one.len(), 4);
        assert_eq!(one[0].title, "(a) mean iterations");
    }

    #[test]
    fn durations_read_like_a_clock() {
        assert_eq!(fmt_duration(35.2), "35s");
        assert_eq!(fmt_duration(100.0), "1m40s");
        assert_eq!(fmt_duration(7500.0), "2h05m");
    }
}
