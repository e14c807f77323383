//! The push suite's charts: the thesis's Figs. 5.1 and 5.2 (errors, cost and
//! time at the k-th node of the solution path), and executed success against
//! the re-plan budget.

use super::*;

/// Figs. 5.1 and 5.2 from the node rows: per configuration, the mean (and a
/// ±1 sd band) over trials of each quantity at the k-th node of the first
/// plan's solution path.
pub fn charts(out: &Path, runs: &[PushRunRow], nodes: &[PushNodeRow]) -> Result<()> {
    replan_budget_chart(out, runs)?;
    let mut configs: Vec<&str> = Vec::new();
    for n in nodes {
        if !configs.contains(&n.config.as_str()) {
            configs.push(&n.config);
        }
    }
    let series = |f: &dyn Fn(&PushNodeRow) -> f64| -> Vec<BandSeries> {
        configs
            .iter()
            .map(|c| {
                let mut by_depth: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
                for n in nodes
                    .iter()
                    .filter(|n| n.config == *c && n.plan == 0 && n.on_path)
                {
                    by_depth.entry(n.depth).or_default().push(f(n));
                }
                BandSeries {
                    label: c.to_string(),
                    points: by_depth
                        .into_iter()
                        .filter_map(|(d, v)| mean_band(&v).map(|(m, lo, hi)| (d as f64, m, lo, hi)))
                        .collect(),
                    color: None,
                }
            })
            .collect()
    };
    let x = "nodes in the solution path";
    band_panels(
        &out.join("push_fig5_1.png"),
        "Fig. 5.1 — error to the goal along the solution path (mean ± sd over trials)",
        &[
            Panel {
                title: "(a) translational error".into(),
                x_label: x.into(),
                y_label: "m".into(),
                series: series(&|n| n.trans_err_m),
                y_range: None,
            },
            Panel {
                title: "(b) rotational error".into(),
                x_label: x.into(),
                y_label: "degrees".into(),
                series: series(&|n| n.rot_err_deg),
                y_range: None,
            },
        ],
    )?;
    band_panels(
        &out.join("push_fig5_2.png"),
        "Fig. 5.2 — combined cost and computation time along the solution path",
        &[
            Panel {
                title: "(a) combined cost ρ (eq. 5.4)".into(),
                x_label: x.into(),
                y_label: "ρ".into(),
                series: series(&|n| n.rho),
                y_range: None,
            },
            Panel {
                title: "(b) computation time".into(),
                x_label: x.into(),
                y_label: "s".into(),
                series: series(&|n| n.elapsed_s),
                y_range: None,
            },
        ],
    )?;
    Ok(())
}

/// Largest re-plan budget the chart shows (the default cap).
const BUDGET_CHART_MAX: usize = 10;

/// `push_replan_budget.png`: per configuration, the share of trials that
/// reached the goal after at most b re-plans (b = 0..10; exact from one run
/// with the largest cap, as `summary.md`'s table, which also lists the
/// planned success), with 95 % Wilson intervals.
fn replan_budget_chart(out: &Path, runs: &[PushRunRow]) -> Result<()> {
    let mut configs: Vec<&str> = Vec::new();
    for r in runs {
        if !configs.contains(&r.config.as_str()) {
            configs.push(&r.config);
        }
    }
    let series: Vec<BandSeries> = configs
        .iter()
        .map(|c| {
            let rs: Vec<&PushRunRow> = runs.iter().filter(|r| r.config == *c).collect();
            let n = rs.len();
            let point = |x: f64, k: usize| {
                crate::bench::stats::wilson95(k, n).map(|(p, lo, hi)| (x, p, lo, hi))
            };
            BandSeries {
                label: c.to_string(),
                points: (0..=BUDGET_CHART_MAX)
                    .filter_map(|b| {
                        point(
                            b as f64,
                            rs.iter().filter(|r| r.success && r.replans <= b).count(),
                        )
                    })
                    .collect(),
                color: None,
            }
        })
        .collect();
    band_panels(
        &out.join("push_replan_budget.png"),
        "Push: executed success against the re-plan budget",
        &[Panel {
            title: "reached within b re-plans (95 % Wilson intervals)".into(),
            x_label: "re-plan budget b".into(),
            y_label: "share of trials".into(),
            series,
            y_range: Some((0.0, 1.0)),
        }],
    )
}
