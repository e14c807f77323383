//! The calibration axis of `summary.md`: per pose-error condition and
//! strategy, success (converged and lifted) and lift rates, iterations, the
//! initial estimate's error and how often the truth was a plausible member
//! of the belief; then the paired tests of each strategy against ELEMENTARY
//! at each condition.

use super::*;
use crate::bench::paired::{mcnemar_exact, paired_proportion_diff_ci95};

/// The overview table over `conditions` (cm).
pub(crate) fn pose_error_overview(s: &mut String, runs: &[GraspRunRow], conditions: &[f64]) {
    let _ = writeln!(s, "## Grasping against the calibration error\n");
    let _ = writeln!(
        s,
        "Success = the hand converged to the target grasp on the true object (wrist within {} cm / {}°) and the object was lifted and held; *lifted* counts any lift. Chart: `grasp_pose_error.png`.\n",
        GRASP_TOLERANCE_M * 100.0,
        GRASP_TOLERANCE_DEG
    );
    let _ = writeln!(
        s,
        "| pose error (cm) | strategy | trials | success [95 % CI] | lifted | mean iterations [95 % CI] | median initial error (cm) | truth in belief |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for &pe in conditions {
        let rows: Vec<&GraspRunRow> = runs
            .iter()
            .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
            .collect();
        for st in Strategy::ALL {
            let r = of(&rows, st);
            let n = r.len();
            let ok = successes(&r);
            let lifted = r.iter().filter(|x| x.lifted).count();
            let init = median(r.iter().filter_map(|x| x.initial_error_linear_m).collect());
            let plausible: Vec<bool> = r.iter().filter_map(|x| x.truth_in_belief).collect();
            let _ = writeln!(
                s,
                "| {pe} | {} | {n} | {} {} | {} | {} | {} | {} |",
                st.label(),
                pct(ok, n),
                wilson_text(ok, n),
                pct(lifted, n),
                mean_text(&iterations(&r), 2),
                init.map_or("–".into(), |m| format!("{:.1}", m * 100.0)),
                pct(plausible.iter().filter(|&&b| b).count(), plausible.len()),
            );
        }
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "Paired against ELEMENTARY on the same scenarios (exact McNemar on success; difference in percentage points with the Agresti–Min 95 % interval):\n"
    );
    let _ = writeln!(
        s,
        "| pose error (cm) | comparison | discordant | difference [95 % CI] | p |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for &pe in conditions {
        for st in [Strategy::MYCROFT, Strategy::IR3NE] {
            let (b, c, n) = discordant(runs, pe, st);
            let (d, lo, hi) = paired_proportion_diff_ci95(n, b, c);
            let _ = writeln!(
                s,
                "| {pe} | {} vs ELEMENTARY | {b} vs {c} | {} | {} |",
                st.label(),
                crate::bench::paired::pp_diff(d, lo, hi, ""),
                crate::bench::paired::p_text(mcnemar_exact(b, c))
            );
        }
    }
    let _ = writeln!(s);
}

/// Scenarios of condition `pe` where `st` succeeded and ELEMENTARY failed,
/// the reverse, and the number of pairs.
fn discordant(runs: &[GraspRunRow], pe: f64, st: Strategy) -> (usize, usize, usize) {
    let at: Vec<&GraspRunRow> = runs
        .iter()
        .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
        .collect();
    let p = pairs(&at, st, Strategy::ELEMENTARY);
    let b = p.iter().filter(|(x, e)| x.success && !e.success).count();
    let c = p.iter().filter(|(x, e)| !x.success && e.success).count();
    (b, c, p.len())
}
