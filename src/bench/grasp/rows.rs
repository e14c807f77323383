//! The grasp suite's CSV rows (`grasp_runs.csv`, `grasp_iterations.csv`): one
//! per strategy run and one per iteration, built from a trial's outcomes, and
//! their canonical order.

use super::*;

/// One row of `grasp_runs.csv`: one strategy on one trial. Timing columns:
/// `plan_time_per_iteration_s`, `plan_time_s`, `total_time_s`; every other
/// column depends only on `--seed`. Errors: `linear` in metres, `quat` the
/// thesis's quaternion distance 1 − |⟨q, q′⟩| (Fig. 7.8), `deg` the rotation
/// angle; estimate errors are modulo the symmetry axis of a solid of revolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspRunRow {
    pub object: String,
    pub views: usize,
    /// The calibration condition: median camera-to-robot pose error (cm).
    #[serde(default)]
    pub pose_error_cm: f64,
    /// The pose estimator: meanshift (§6.3.2) | cluster (§7.3.1).
    #[serde(default = "default_estimator")]
    pub estimator: String,
    /// Share of the model surface the query covers (%); empty when perception failed.
    pub coverage_pct: Option<f64>,
    pub trial: usize,
    pub seed: u64,
    /// elementary | mycroft | ir3ne
    pub strategy: String,
    /// current (Ch. 7) | safe (Ch. 6)
    pub replan_from: String,
    /// The truth was a plausible member of the initial belief (empty: perception failed).
    #[serde(default)]
    pub truth_in_belief: Option<bool>,
    /// The thesis's success: the hand converged to the target grasp on the
    /// true object (within [`GRASP_TOLERANCE_M`] / [`GRASP_TOLERANCE_DEG`] of
    /// the wrist) and the object was lifted and held.
    pub success: bool,
    /// Lifted and held, wherever the hand was.
    #[serde(default)]
    pub lifted: bool,
    /// Success with a single iteration (plan + execution).
    pub first_attempt_success: bool,
    pub iterations: usize,
    /// Iterations stopped by an unexpected contact.
    pub contacts: usize,
    /// Belief updates.
    pub updates: usize,
    pub initial_error_linear_m: Option<f64>,
    pub initial_error_quat: Option<f64>,
    pub initial_error_deg: Option<f64>,
    pub final_error_linear_m: Option<f64>,
    pub final_error_quat: Option<f64>,
    pub final_error_deg: Option<f64>,
    /// Wrist of the target grasp at the final estimate vs at the truth (§7.3.6).
    pub grasp_error_linear_m: Option<f64>,
    pub grasp_error_deg: Option<f64>,
    /// Ferrari–Canny ε of the reached grasp (empty: not reached).
    pub grasp_quality: Option<f64>,
    pub plan_time_per_iteration_s: f64,
    pub plan_time_s: f64,
    pub total_time_s: f64,
    /// success | lift_failed | iteration_limit | no_plan: why | unstable |
    /// perception_error: … | panic: …
    pub status: String,
}
/// One row of `grasp_iterations.csv`: one plan + execution (+ belief update).
/// Timing columns: `plan_time_s`, `time_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspIterationRow {
    pub object: String,
    pub views: usize,
    #[serde(default)]
    pub pose_error_cm: f64,
    #[serde(default = "default_estimator")]
    pub estimator: String,
    pub trial: usize,
    pub seed: u64,
    pub strategy: String,
    /// 1-based.
    pub iteration: usize,
    /// contact | grasp_reached | too_few_contacts | open_loop | no_plan | unstable
    pub end: String,
    /// Exact | Approximate | NoPath | InvalidGoal | InvalidStart, a failure
    /// followed by its reason (`InvalidGoal: grasp wrist pose out of reach
    /// by 0.310 m and 12.0°`).
    pub plan_status: String,
    /// The detector stopped the approach (end = contact).
    pub contact: bool,
    /// Fingers that sensed contact, e.g. "thumb+index" ("none").
    pub fingers: String,
    /// What the sensed contact touched: object | environment | none.
    pub touched: String,
    /// MuJoCo's ground truth: a robot–object contact before the hand closed.
    pub truth_contact: bool,
    pub error_before_linear_m: f64,
    pub error_before_quat: f64,
    pub error_before_deg: f64,
    pub error_after_linear_m: f64,
    pub error_after_quat: f64,
    pub error_after_deg: f64,
    /// The object's displacement by the robot when the iteration began
    /// (origin, m) and its up axis's tilt (degrees; ~90 knocked over);
    /// empty in runs written before these columns.
    #[serde(default)]
    pub object_moved_m: Option<f64>,
    #[serde(default)]
    pub object_tilt_deg: Option<f64>,
    pub updated: bool,
    /// The update collapsed the belief and it was re-seeded.
    pub recovered: bool,
    /// The robot went back to x_root before this plan (its start was invalid).
    pub retreated: bool,
    /// Effective sample size before resampling.
    pub ess: f64,
    pub plan_samples: usize,
    pub path_length: f64,
    /// Σ(1 − J) over the planned part.
    pub information: f64,
    pub exec_steps: usize,
    pub plan_time_s: f64,
    pub time_s: f64,
}
/// The estimator of rows written before the estimator axis: mean-shift +
/// clustering (§7.3.1).
fn default_estimator() -> String {
    Estimator::MeanShiftClustering.name().into()
}
/// (linear m, quaternion distance, degrees).
pub(crate) fn pe(e: &crate::perception::PoseError) -> (f64, f64, f64) {
    (e.trans, e.quaternion, e.rot_deg)
}
pub(crate) fn fingers_text(f: &[bool; 5]) -> String {
    let on: Vec<&str> = (0..5)
        .filter(|&i| f[i])
        .map(|i| crate::world::joints::FINGERS[i])
        .collect();
    if on.is_empty() {
        "none".into()
    } else {
        on.join("+")
    }
}
pub(crate) fn iteration_row(job: &Job, st: Strategy, it: &Iteration) -> GraspIterationRow {
    let (b, a) = (pe(&it.error_before), pe(&it.error_after));
    GraspIterationRow {
        object: job.object.clone(),
        views: job.views,
        pose_error_cm: job.pose_error_cm,
        estimator: job.estimator.name().into(),
        trial: job.trial,
        seed: job.seed,
        strategy: st.name().into(),
        iteration: it.index,
        end: it.end.name().into(),
        plan_status: it.plan_status_text(),
        contact: it.end == IterationEnd::Contact,
        fingers: fingers_text(&it.fingers),
        touched: it
            .touched
            .map_or("none".into(), |t| format!("{t:?}").to_lowercase()),
        truth_contact: it.truth_contact,
        error_before_linear_m: b.0,
        error_before_quat: b.1,
        error_before_deg: b.2,
        error_after_linear_m: a.0,
        error_after_quat: a.1,
        error_after_deg: a.2,
        object_moved_m: Some(it.object_moved),
        object_tilt_deg: Some(it.object_tilt_deg),
        updated: it.updated,
        recovered: it.recovered,
        retreated: it.retreated,
        ess: it.ess,
        plan_samples: it.plan_samples,
        path_length: it.path_length,
        information: it.information,
        exec_steps: it.exec_steps,
        plan_time_s: it.plan_time,
        time_s: it.time,
    }
}
pub(crate) fn run_row(job: &Job, trial: &GraspTrial, o: &StrategyOutcome) -> GraspRunRow {
    let (i, f) = (pe(&o.initial_error), pe(&o.final_error));
    let converged = o.converged();
    GraspRunRow {
        object: job.object.clone(),
        views: job.views,
        pose_error_cm: job.pose_error_cm,
        estimator: job.estimator.name().into(),
        coverage_pct: Some(trial.coverage * 100.0),
        trial: job.trial,
        seed: job.seed,
        strategy: o.strategy.name().into(),
        replan_from: o.replan_from.name().into(),
        truth_in_belief: Some(trial.truth_in_belief),
        success: o.success && converged,
        lifted: o.success,
        first_attempt_success: o.first_attempt && converged,
        iterations: o.n_iterations(),
        contacts: o
            .iterations
            .iter()
            .filter(|it| it.end == IterationEnd::Contact)
            .count(),
        updates: o.iterations.iter().filter(|it| it.updated).count(),
        initial_error_linear_m: Some(i.0),
        initial_error_quat: Some(i.1),
        initial_error_deg: Some(i.2),
        final_error_linear_m: Some(f.0),
        final_error_quat: Some(f.1),
        final_error_deg: Some(f.2),
        grasp_error_linear_m: Some(o.grasp_error_linear),
        grasp_error_deg: Some(o.grasp_error_deg),
        grasp_quality: o.quality,
        plan_time_per_iteration_s: o.plan_time_per_iteration(),
        plan_time_s: o.plan_time,
        total_time_s: o.total_time,
        status: o.status_text(),
    }
}
/// Rows of a trial that could not run (perception failed, or a panic): one
/// per strategy, counted as failures.
pub(crate) fn failed_rows(job: &Job, params: &StrategyParams, status: &str) -> Vec<GraspRunRow> {
    STRATEGIES
        .iter()
        .map(|st| GraspRunRow {
            object: job.object.clone(),
            views: job.views,
            pose_error_cm: job.pose_error_cm,
            estimator: job.estimator.name().into(),
            coverage_pct: None,
            trial: job.trial,
            seed: job.seed,
            strategy: st.name().into(),
            replan_from: params.replan_from.name().into(),
            truth_in_belief: None,
            success: false,
            lifted: false,
            first_attempt_success: false,
            iterations: 0,
            contacts: 0,
            updates: 0,
            initial_error_linear_m: None,
            initial_error_quat: None,
            initial_error_deg: None,
            final_error_linear_m: None,
            final_error_quat: None,
            final_error_deg: None,
            grasp_error_linear_m: None,
            grasp_error_deg: None,
            grasp_quality: None,
            plan_time_per_iteration_s: 0.0,
            plan_time_s: 0.0,
            total_time_s: 0.0,
            status: status.to_string(),
        })
        .collect()
}
/// One line, no commas (a status cell).
pub(crate) fn one_line(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace(',', ";")
}
pub(crate) fn rows_of(job: &Job, trial: &GraspTrial) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>) {
    let mut runs = Vec::new();
    let mut iters = Vec::new();
    for o in &trial.outcomes {
        runs.push(run_row(job, trial, o));
        iters.extend(
            o.iterations
                .iter()
                .map(|it| iteration_row(job, o.strategy, it)),
        );
    }
    (runs, iters)
}
pub(crate) fn strategy_rank(name: &str) -> usize {
    STRATEGIES
        .iter()
        .position(|s| s.name() == name)
        .unwrap_or(usize::MAX)
}
pub(crate) fn rank<T: PartialEq>(list: &[T], x: &T) -> usize {
    list.iter().position(|y| y == x).unwrap_or(usize::MAX)
}
/// The canonical order of the CSVs: objects and views as listed (others
/// after, by name/number), then trial, strategy, iteration.
pub struct Order {
    pub objects: Vec<String>,
    pub views: Vec<usize>,
    pub pose_errors: Vec<f64>,
    /// Estimator names ([`Estimator::name`]) as listed.
    pub estimators: Vec<String>,
}
/// Where a trial sorts: (object rank, object, views rank, views, pose-error
/// rank, pose error, estimator rank, estimator, trial).
type SortKey = (
    usize,
    String,
    usize,
    usize,
    usize,
    i64,
    usize,
    String,
    usize,
);
impl Order {
    /// No listed order: everything sorts by name or number.
    pub fn none() -> Order {
        Order {
            objects: Vec::new(),
            views: Vec::new(),
            pose_errors: Vec::new(),
            estimators: Vec::new(),
        }
    }

    fn key(&self, k: Key) -> SortKey {
        let (object, views, pe, estimator, trial) = k;
        let pe_rank = self
            .pose_errors
            .iter()
            .position(|&p| pe_key(p) == pe)
            .unwrap_or(usize::MAX);
        (
            rank(&self.objects, &object),
            object,
            rank(&self.views, &views),
            views,
            pe_rank,
            pe,
            rank(&self.estimators, &estimator),
            estimator,
            trial,
        )
    }

    pub fn sort(&self, runs: &mut [GraspRunRow], iters: &mut [GraspIterationRow]) {
        runs.sort_by_cached_key(|r| (self.key(r.key()), strategy_rank(&r.strategy)));
        iters.sort_by_cached_key(|r| (self.key(r.key()), strategy_rank(&r.strategy), r.iteration));
    }

    /// The order recorded in a results directory's `grasp_meta.json`, if any.
    pub fn of_dir(dir: &Path) -> Option<Order> {
        let text = std::fs::read_to_string(dir.join(META_JSON)).ok()?;
        let v: serde_json::Value = serde_json::from_str(&text).ok()?;
        Some(Order {
            objects: serde_json::from_value(v.get("objects")?.clone()).ok()?,
            views: serde_json::from_value(v.get("views")?.clone()).ok()?,
            pose_errors: v
                .get("pose_errors")
                .and_then(|p| serde_json::from_value(p.clone()).ok())
                .unwrap_or_else(|| vec![0.0]),
            estimators: v
                .get("estimators")
                .and_then(|p| serde_json::from_value(p.clone()).ok())
                .unwrap_or_else(default_estimators),
        })
    }
}
/// Keeps only trials with a run row for every strategy (a run killed while
/// writing a trial leaves it incomplete), and their iteration rows.
pub(crate) fn complete_trials(
    runs: Vec<GraspRunRow>,
    iters: Vec<GraspIterationRow>,
) -> (Vec<GraspRunRow>, Vec<GraspIterationRow>, BTreeSet<Key>) {
    let mut seen: BTreeMap<Key, BTreeSet<String>> = BTreeMap::new();
    let mut unique = Vec::new();
    for r in runs {
        let k = r.key();
        if seen.entry(k).or_default().insert(r.strategy.clone()) {
            unique.push(r);
        }
    }
    let done: BTreeSet<Key> = seen
        .into_iter()
        .filter(|(_, s)| s.len() == STRATEGIES.len())
        .map(|(k, _)| k)
        .collect();
    let runs: Vec<_> = unique
        .into_iter()
        .filter(|r| done.contains(&r.key()))
        .collect();
    let mut seen_it = BTreeSet::new();
    let iters: Vec<_> = iters
        .into_iter()
        .filter(|r| done.contains(&r.key()))
        .filter(|r| seen_it.insert((r.key(), r.strategy.clone(), r.iteration)))
        .collect();
    (runs, iters, done)
}

/// The calibration conditions `runs` hold: those of `order` first, in its
/// order, then any other, as met.
pub fn conditions(runs: &[&GraspRunRow], order: &Order) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for &p in order
        .pose_errors
        .iter()
        .chain(runs.iter().map(|r| &r.pose_error_cm))
    {
        let held = runs.iter().any(|r| pe_key(r.pose_error_cm) == pe_key(p));
        if held && !out.iter().any(|&q| pe_key(q) == pe_key(p)) {
            out.push(p);
        }
    }
    out
}

/// The estimator `summary.md` (outside its estimator section) and the charts describe: the first
/// one `order` lists that `runs` hold, else the first one met.
pub fn primary_estimator(runs: &[GraspRunRow], order: &Order) -> Option<String> {
    order
        .estimators
        .iter()
        .find(|e| runs.iter().any(|r| &r.estimator == *e))
        .cloned()
        .or_else(|| runs.first().map(|r| r.estimator.clone()))
}

/// The rows of the primary estimator ([`primary_estimator`]): what the
/// charts and `summary.md` outside its estimator section describe.
pub fn of_primary_estimator<R: Clone>(
    rows: &[R],
    estimator: impl Fn(&R) -> &str,
    primary: Option<&str>,
) -> Vec<R> {
    rows.iter()
        .filter(|r| primary.map_or(true, |p| p == estimator(r)))
        .cloned()
        .collect()
}

/// Estimators `runs` hold: those of `order` first, then any other, as met.
pub fn estimators_in(runs: &[GraspRunRow], order: &Order) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for e in order
        .estimators
        .iter()
        .chain(runs.iter().map(|r| &r.estimator))
    {
        if runs.iter().any(|r| &r.estimator == e) && !out.contains(e) {
            out.push(e.clone());
        }
    }
    out
}

/// A pose-error condition as an exact key (in units of 10⁻⁴ cm).
pub fn pe_key(cm: f64) -> i64 {
    (cm * 1e4).round() as i64
}

impl GraspRunRow {
    /// The trial's identity: object, views, pose-error condition, estimator, trial.
    pub fn key(&self) -> Key {
        (
            self.object.clone(),
            self.views,
            pe_key(self.pose_error_cm),
            self.estimator.clone(),
            self.trial,
        )
    }
}

impl GraspIterationRow {
    /// The trial's identity: object, views, pose-error condition, estimator, trial.
    pub fn key(&self) -> Key {
        (
            self.object.clone(),
            self.views,
            pe_key(self.pose_error_cm),
            self.estimator.clone(),
            self.trial,
        )
    }
}

/// The estimator list of a results directory written before the estimator axis.
fn default_estimators() -> Vec<String> {
    vec![default_estimator()]
}
