//! The estimator axis of `summary.md` (thesis Fig. 7.8): mean-shift alone
//! (§6.3.2) against mean-shift + hierarchical clustering (§7.3.1) on the same
//! scenarios. Each trial's belief is the same for both estimators (the
//! estimator only reads it), so the initial estimate errors and every
//! strategy's success are compared by paired tests: Wilcoxon signed-rank on
//! the errors with a Hodges–Lehmann 95 % interval, exact McNemar on success.

use super::*;
use crate::bench::paired::{
    hodges_lehmann_ci95, mcnemar_exact, p_is, paired_proportion_diff_ci95, pp_diff,
    wilcoxon_signed_rank,
};

/// A scenario and strategy: object, views, pose-error condition, trial, strategy.
type PairKey = (String, usize, i64, usize, String);

fn pair_key(r: &GraspRunRow) -> PairKey {
    (
        r.object.clone(),
        r.views,
        pe_key(r.pose_error_cm),
        r.trial,
        r.strategy.clone(),
    )
}

/// Rows of estimator `a` and `b` paired by scenario and strategy (only pairs
/// both ran, with perception).
fn estimator_pairs<'r>(
    runs: &'r [GraspRunRow],
    a: &str,
    b: &str,
) -> Vec<(&'r GraspRunRow, &'r GraspRunRow)> {
    let bs: BTreeMap<PairKey, &GraspRunRow> = runs
        .iter()
        .filter(|r| r.estimator == b && r.coverage_pct.is_some())
        .map(|r| (pair_key(r), r))
        .collect();
    runs.iter()
        .filter(|r| r.estimator == a && r.coverage_pct.is_some())
        .filter_map(|r| bs.get(&pair_key(r)).map(|&q| (r, q)))
        .collect()
}

/// "median a vs b, Wilcoxon p, HL difference [interval]" of a paired error.
fn error_line(
    pairs: &[(&GraspRunRow, &GraspRunRow)],
    what: fn(&GraspRunRow) -> Option<f64>,
    scale: f64,
    unit: &str,
) -> String {
    let (xa, xb): (Vec<f64>, Vec<f64>) = pairs
        .iter()
        .filter_map(|(x, y)| Some((what(x)? * scale, what(y)? * scale)))
        .unzip();
    if xa.is_empty() {
        return "no pair".into();
    }
    let med = |v: &[f64]| median(v.to_vec()).unwrap_or(f64::NAN);
    let w = wilcoxon_signed_rank(&xa, &xb);
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let hl = hodges_lehmann_ci95(&xa, &xb).map_or("–".into(), |h| {
        format!("{:+.4} [{:+.4}, {:+.4}]{unit}", h.estimate, h.low, h.high)
    });
    format!(
        "median {:.4} vs {:.4}{unit} over {} trials; difference (Hodges–Lehmann) {hl}; Wilcoxon {}",
        med(&xa),
        med(&xb),
        xa.len(),
        p_is(w.p_value)
    )
}

/// The section comparing every other estimator with the primary one.
pub(crate) fn estimator_section(s: &mut String, runs: &[GraspRunRow], order: &Order) {
    let names = estimators_in(runs, order);
    let Some((first, others)) = names.split_first() else {
        return;
    };
    let _ = writeln!(s, "## Pose estimators (thesis Fig. 7.8)\n");
    let _ = writeln!(
        s,
        "The rest of this summary and the charts describe `{first}`. Every estimator ran on the same scenarios (same placement, views, calibration draw and belief), so the initial estimate errors and each strategy's success are paired (α = {ALPHA}; the error columns are the estimate's, modulo the object's symmetries).\n"
    );
    for other in others {
        // one row per trial for the errors (they do not depend on the strategy)
        let all = estimator_pairs(runs, first, other);
        let per_trial: Vec<_> = all
            .iter()
            .copied()
            .filter(|(r, _)| r.strategy == Strategy::ALL[0].name())
            .collect();
        let _ = writeln!(s, "**{first} vs {other}**\n");
        let _ = writeln!(
            s,
            "- initial linear error: {}",
            error_line(&per_trial, |r| r.initial_error_linear_m, 100.0, "cm")
        );
        let _ = writeln!(
            s,
            "- initial quaternion distance: {}",
            error_line(&per_trial, |r| r.initial_error_quat, 1.0, "")
        );
        for st in Strategy::ALL {
            let p: Vec<_> = all
                .iter()
                .copied()
                .filter(|(r, _)| r.strategy == st.name())
                .collect();
            let n = p.len();
            let ka = p.iter().filter(|(x, _)| x.success).count();
            let kb = p.iter().filter(|(_, y)| y.success).count();
            let ab = p.iter().filter(|(x, y)| x.success && !y.success).count();
            let ba = p.iter().filter(|(x, y)| !x.success && y.success).count();
            let (d, lo, hi) = paired_proportion_diff_ci95(n, ab, ba);
            let pv = mcnemar_exact(ab, ba);
            let _ = writeln!(
                s,
                "- {} success: {first} {}, {other} {}; discordant {ab} vs {ba}, difference {}, McNemar {} — {}",
                st.label(),
                pct(ka, n),
                pct(kb, n),
                pp_diff(d, lo, hi, " pp"),
                p_is(pv),
                if pv < ALPHA { "a detectable difference" } else { "no detectable difference" }
            );
        }
        let _ = writeln!(s);
    }
}
