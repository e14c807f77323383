//! The grasp suite's charts: `grasp_OBJECT.png` per object (Figs. 7.9–7.12)
//! and `grasp_summary.png` (all objects pooled).

use super::*;

/// Objects in `runs`, in `order`.
pub fn objects_in(runs: &[GraspRunRow], order: &Order) -> Vec<String> {
    let mut v: Vec<String> = runs.iter().map(|r| r.object.clone()).collect();
    v.sort_by_cached_key(|o| (rank(&order.objects, o), o.clone()));
    v.dedup();
    v
}
/// View conditions in `runs`, in `order`.
pub fn views_in(runs: &[&GraspRunRow], order: &Order) -> Vec<usize> {
    let mut v: Vec<usize> = runs.iter().map(|r| r.views).collect();
    v.sort_by_key(|x| (rank(&order.views, x), *x));
    v.dedup();
    v
}
/// Mean coverage (%) of the trials of one view condition (each trial once;
/// trials whose perception failed have none).
pub fn mean_coverage(rows: &[&GraspRunRow]) -> Option<f64> {
    let mut seen = BTreeSet::new();
    let c: Vec<f64> = rows
        .iter()
        .filter(|r| seen.insert((r.object.clone(), r.views, r.trial)))
        .filter_map(|r| r.coverage_pct)
        .collect();
    (!c.is_empty()).then(|| c.iter().sum::<f64>() / c.len() as f64)
}
pub(crate) const INITIAL_COLOR: usize = 3;
pub(crate) fn strategy_color(st: Strategy) -> usize {
    rank(&STRATEGIES, &st)
}
/// The four panels of Figs. 7.9–7.12 for `rows` (one object, or all pooled):
/// x = mean model coverage of each view condition; means with 95 % t
/// intervals, success rates with 95 % Wilson intervals.
pub(crate) fn figure_panels(rows: &[&GraspRunRow], order: &Order) -> Vec<Panel> {
    let conditions = Conditions::of(rows, order);
    vec![
        conditions.iterations_panel(),
        conditions.success_panel(),
        conditions.error_panel(
            "(c) linear error: initial vs final",
            "mm",
            |r| r.initial_error_linear_m.map(|e| e * 1e3),
            |r| r.final_error_linear_m.map(|e| e * 1e3),
        ),
        conditions.error_panel(
            "(d) rotational error: initial vs final",
            "quaternion distance 1 − |⟨q, q′⟩|",
            |r| r.initial_error_quat,
            |r| r.final_error_quat,
        ),
    ]
}

/// [`figure_panels`] for each calibration condition of `rows`, one block of
/// four after the other, each panel's title naming its condition; a run of
/// one condition gets its four panels as they are. Pooling conditions would
/// mix an exact calibration's success and errors with the 6 cm regime's.
pub(crate) fn condition_panels(rows: &[&GraspRunRow], order: &Order) -> Vec<Panel> {
    let pes = conditions(rows, order);
    if pes.len() <= 1 {
        return figure_panels(rows, order);
    }
    pes.iter()
        .flat_map(|&pe| {
            let at: Vec<&GraspRunRow> = rows
                .iter()
                .copied()
                .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
                .collect();
            figure_panels(&at, order).into_iter().map(move |p| Panel {
                title: format!("{}, {pe} cm calibration error", p.title),
                ..p
            })
        })
        .collect()
}

/// The strategies that re-plan, whose iterations and final errors are drawn.
const REPLANNING: [Strategy; 2] = [Strategy::MYCROFT, Strategy::IR3NE];

/// The rows of each view condition with their mean coverage, by coverage.
struct Conditions<'a>(Vec<(f64, Vec<&'a GraspRunRow>)>);

impl<'a> Conditions<'a> {
    fn of(rows: &[&'a GraspRunRow], order: &Order) -> Conditions<'a> {
        let conditions: Vec<(f64, Vec<&GraspRunRow>)> = views_in(rows, order)
            .into_iter()
            .filter_map(|v| {
                let rs: Vec<&GraspRunRow> = rows.iter().copied().filter(|r| r.views == v).collect();
                mean_coverage(&rs).map(|x| (x, rs))
            })
            .collect();
        let mut conditions = conditions;
        conditions.sort_by(|a, b| a.0.total_cmp(&b.0));
        Conditions(conditions)
    }

    /// Means over the trials that ran (perception succeeded), clipped at 0:
    /// every plotted quantity is non-negative.
    fn mean_series(
        &self,
        label: String,
        color: usize,
        f: &dyn Fn(&[&GraspRunRow]) -> Vec<f64>,
    ) -> BandSeries {
        BandSeries {
            label,
            color: Some(color),
            points: self
                .0
                .iter()
                .filter_map(|(x, rs)| mean_ci95(&f(rs)).map(|(m, lo, hi)| (*x, m, lo.max(0.0), hi)))
                .collect(),
        }
    }

    fn iterations_panel(&self) -> Panel {
        Panel {
            title: "(a) mean iterations".into(),
            x_label: X_LABEL.into(),
            y_label: "iterations".into(),
            series: REPLANNING
                .iter()
                .map(|&st| {
                    self.mean_series(
                        st.label().into(),
                        strategy_color(st),
                        &per_strategy(st, |r| Some(r.iterations as f64)),
                    )
                })
                .collect(),
            y_range: None,
        }
    }

    fn success_panel(&self) -> Panel {
        Panel {
            title: "(b) success rate".into(),
            x_label: X_LABEL.into(),
            y_label: "success (%)".into(),
            series: STRATEGIES
                .iter()
                .map(|&st| BandSeries {
                    label: st.label().into(),
                    color: Some(strategy_color(st)),
                    points: self
                        .0
                        .iter()
                        .filter_map(|(x, rs)| {
                            let r = of_strategy(st, rs);
                            let k = r.iter().filter(|r| r.success).count();
                            wilson95(k, r.len())
                                .map(|(p, lo, hi)| (*x, p * 100.0, lo * 100.0, hi * 100.0))
                        })
                        .collect(),
                })
                .collect(),
            y_range: Some((-2.0, 102.0)),
        }
    }

    /// The initial estimate's error `init` against each re-planning
    /// strategy's final error `fin`.
    fn error_panel(
        &self,
        title: &str,
        y_label: &str,
        init: fn(&GraspRunRow) -> Option<f64>,
        fin: fn(&GraspRunRow) -> Option<f64>,
    ) -> Panel {
        let mut series =
            vec![self.mean_series("initial estimate".into(), INITIAL_COLOR, &initial(init))];
        for &st in &REPLANNING {
            series.push(self.mean_series(
                format!("{} final", st.label()),
                strategy_color(st),
                &per_strategy(st, fin),
            ));
        }
        Panel {
            title: title.into(),
            x_label: X_LABEL.into(),
            y_label: y_label.into(),
            series,
            y_range: None,
        }
    }
}

const X_LABEL: &str = "model coverage (%)";

/// The rows of strategy `st`.
fn of_strategy(st: Strategy, rs: &[&GraspRunRow]) -> Vec<GraspRunRow> {
    rs.iter()
        .filter(|r| r.strategy == st.name())
        .map(|r| (*r).clone())
        .collect()
}

/// `g` of strategy `st`'s trials that ran.
fn per_strategy(
    st: Strategy,
    g: fn(&GraspRunRow) -> Option<f64>,
) -> impl Fn(&[&GraspRunRow]) -> Vec<f64> {
    move |rs: &[&GraspRunRow]| -> Vec<f64> {
        of_strategy(st, rs)
            .iter()
            .filter(|r| r.coverage_pct.is_some())
            .filter_map(g)
            .collect()
    }
}

/// `g` of each trial once: the initial estimate is shared by the strategies
/// of a trial.
fn initial(g: fn(&GraspRunRow) -> Option<f64>) -> impl Fn(&[&GraspRunRow]) -> Vec<f64> {
    move |rs: &[&GraspRunRow]| -> Vec<f64> {
        let mut seen = BTreeSet::new();
        rs.iter()
            .filter(|r| seen.insert(r.key()))
            .filter_map(|r| g(r))
            .collect()
    }
}
/// Chart file of one object.
pub fn chart_name(object: &str) -> String {
    format!("grasp_{object}.png")
}
/// One sheet per object (Figs. 7.9–7.12) and one with all objects pooled.
/// With several estimators, the charts show the primary one
/// ([`primary_estimator`]).
pub fn charts(out: &Path, runs: &[GraspRunRow], order: &Order) -> Result<()> {
    if runs.is_empty() {
        return Ok(());
    }
    let primary = primary_estimator(runs, order);
    let runs = &of_primary_estimator(runs, |r| &r.estimator, primary.as_deref());
    let trials_of = |rs: &[&GraspRunRow]| rs.iter().map(|r| r.key()).collect::<BTreeSet<_>>().len();
    for object in objects_in(runs, order) {
        let rows: Vec<&GraspRunRow> = runs.iter().filter(|r| r.object == object).collect();
        band_grid(
            &out.join(chart_name(&object)),
            &format!(
                "{object} against model coverage ({} trials, 95 % CI): thesis Figs. 7.9–7.12",
                trials_of(&rows)
            ),
            &condition_panels(&rows, order),
            2,
        )?;
    }
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    band_grid(
        &out.join("grasp_summary.png"),
        &format!(
            "All objects pooled ({}; {} trials): means/rates with 95 % CI vs model coverage",
            objects_in(runs, order).join(", "),
            trials_of(&all)
        ),
        &condition_panels(&all, order),
        2,
    )?;
    pose_error_chart(out, &all, order)?;
    write_table_6_1(out, runs)
}

/// A per-condition statistic of rows: (estimate, low, high).
type RateOrMean = dyn Fn(&[&GraspRunRow]) -> Option<(f64, f64, f64)>;

/// The headline chart, `grasp_pose_error.png`: success rate (Wilson 95 %)
/// and mean iterations (t 95 %) against the calibration error, one line per
/// strategy, all objects and view conditions pooled.
pub fn pose_error_chart(out: &Path, runs: &[&GraspRunRow], order: &Order) -> Result<()> {
    let mut xs = conditions(runs, order);
    xs.sort_by(f64::total_cmp);
    let at = |st: Strategy, x: f64| -> Vec<&GraspRunRow> {
        runs.iter()
            .copied()
            .filter(|r| r.strategy == st.name() && pe_key(r.pose_error_cm) == pe_key(x))
            .collect()
    };
    let series = |metric: &RateOrMean| -> Vec<BandSeries> {
        Strategy::ALL
            .iter()
            .map(|&st| BandSeries {
                label: st.label().into(),
                points: xs
                    .iter()
                    .filter_map(|&x| metric(&at(st, x)).map(|(m, lo, hi)| (x, m, lo, hi)))
                    .collect(),
                color: Some(strategy_color(st)),
            })
            .collect()
    };
    let success = |rs: &[&GraspRunRow]| wilson95(rs.iter().filter(|r| r.success).count(), rs.len());
    let iterations = |rs: &[&GraspRunRow]| {
        let v: Vec<f64> = rs
            .iter()
            .filter(|r| r.coverage_pct.is_some())
            .map(|r| r.iterations as f64)
            .collect();
        mean_ci95(&v)
    };
    let panels = [
        Panel {
            title: "success (converged to the target grasp and lifted)".into(),
            x_label: "median calibration pose error (cm)".into(),
            y_label: "success rate".into(),
            series: series(&success),
            y_range: Some((0.0, 1.0)),
        },
        Panel {
            title: "iterations per trial".into(),
            x_label: "median calibration pose error (cm)".into(),
            y_label: "mean iterations".into(),
            series: series(&iterations),
            y_range: None,
        },
    ];
    band_grid(
        &out.join("grasp_pose_error.png"),
        &format!(
            "ELEMENTARY, MYCROFT, IR3ne against the calibration error ({} trials; 95 % CI)",
            runs.iter().map(|r| r.key()).collect::<BTreeSet<_>>().len()
        ),
        &panels,
        2,
    )
}
