//! The grasp suite as an OMPL benchmark log (one experiment, one planner per
//! strategy).

use super::*;
use crate::grasp::planning::cost::CostKind;

/// The runs as one OMPL benchmark experiment with one planner section per
/// strategy; each run is one trial (object and view condition are per-run
/// properties: `object` indexes the list in the setup text).
pub fn ompl_experiment(
    runs: &[GraspRunRow],
    ctx: &Context,
    opts: &GraspOptions,
    total: f64,
) -> OmplExperiment {
    use OmplType::*;
    let objects: Vec<String> = {
        let mut v: Vec<String> = opts.objects.iter().map(|o| object_name(o)).collect();
        for r in runs {
            if !v.contains(&r.object) {
                v.push(r.object.clone());
            }
        }
        v
    };
    let props = run_columns();
    let planners = STRATEGIES
        .into_iter()
        .map(|st| strategy_planner(st, runs, &objects, &props, opts))
        .collect();
    OmplExperiment {
        name: "spamplan_grasp".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        properties: vec![
            (
                "trials_per_condition".into(),
                Integer,
                opts.trials as f64,
            ),
            ("objects".into(), Integer, objects.len() as f64),
            ("view_conditions".into(), Integer, opts.views.len() as f64),
            (
                "max_iterations".into(),
                Integer,
                opts.params.max_iterations as f64,
            ),
        ],
        host: std::env::var("HOSTNAME").unwrap_or_else(|_| "localhost".into()),
        date: format!(
            "unix {}",
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs())
        ),
        setup: format!(
            "objects (per-run property object = index) {}\nviews {}\nmujoco {}\ncommit {}\nstrategy params {:?}",
            objects
                .iter()
                .enumerate()
                .map(|(i, o)| format!("{i}={o}"))
                .collect::<Vec<_>>()
                .join(" "),
            opts.views
                .iter()
                .map(|v| v.to_string())
                .collect::<Vec<_>>()
                .join(" "),
            ctx.meta.mujoco_version,
            ctx.meta.git_commit,
            opts.params
        ),
        seed: ctx.seed,
        time_limit: 0.0,
        memory_limit: 0.0,
        total_time: total,
        planners,
    }
}

/// A per-run property: name, type and value of a run row.
type Column = (&'static str, OmplType, fn(&GraspRunRow) -> Option<f64>);

/// The per-run properties after `object`.
fn run_columns() -> Vec<Column> {
    use OmplType::*;
    vec![
        ("time", Real, |r| Some(r.plan_time_s)),
        ("solved", Boolean, |r| Some(r.success as u8 as f64)),
        ("first attempt success", Boolean, |r| {
            Some(r.first_attempt_success as u8 as f64)
        }),
        ("iterations", Integer, |r| Some(r.iterations as f64)),
        ("contacts", Integer, |r| Some(r.contacts as f64)),
        ("belief updates", Integer, |r| Some(r.updates as f64)),
        ("views", Integer, |r| Some(r.views as f64)),
        ("pose_error_cm", Real, |r| Some(r.pose_error_cm)),
        ("trial", Integer, |r| Some(r.trial as f64)),
        ("coverage", Real, |r| r.coverage_pct),
        ("initial linear error", Real, |r| r.initial_error_linear_m),
        ("final linear error", Real, |r| r.final_error_linear_m),
        ("initial rotational error", Real, |r| r.initial_error_quat),
        ("final rotational error", Real, |r| r.final_error_quat),
        ("grasp linear error", Real, |r| r.grasp_error_linear_m),
        ("grasp angular error", Real, |r| r.grasp_error_deg),
        ("grasp quality", Real, |r| r.grasp_quality),
        ("total time", Real, |r| Some(r.total_time_s)),
    ]
}

/// The planner section of strategy `st`: its settings and one run per trial.
fn strategy_planner(
    st: Strategy,
    runs: &[GraspRunRow],
    objects: &[String],
    props: &[Column],
    opts: &GraspOptions,
) -> OmplPlanner {
    let rs: Vec<&GraspRunRow> = runs.iter().filter(|r| r.strategy == st.name()).collect();
    let mut run_values: Vec<Vec<Option<f64>>> = Vec::new();
    for r in &rs {
        let mut v = vec![Some(rank(objects, &r.object) as f64)];
        v.extend(props.iter().map(|(_, _, f)| f(r)));
        run_values.push(v);
    }
    let mut properties = vec![("object".to_string(), OmplType::Integer)];
    properties.extend(props.iter().map(|(n, t, _)| (n.to_string(), *t)));
    OmplPlanner {
        name: format!("grasp_{}", st.label()),
        common: vec![
            (
                "cost".into(),
                match st.cost() {
                    CostKind::InformationGain => "information_gain".into(),
                    CostKind::Plain => "plain".into(),
                },
            ),
            ("replans".into(), st.replans().to_string()),
            ("replan_from".into(), opts.params.replan_from.name().into()),
            (
                "max_iterations".into(),
                opts.params.max_iterations.to_string(),
            ),
        ],
        properties,
        runs: run_values,
    }
}
