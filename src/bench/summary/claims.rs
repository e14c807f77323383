//! The thesis's claims, each judged by a paired test on this run's rows.
//!
//! All strategies run on the same scenarios (object, view condition, trial),
//! so every comparison pairs them scenario by scenario:
//! - success and first-attempt success: exact McNemar test on the discordant
//!   pairs, with the Agresti–Min 95 % interval on the paired difference;
//! - iterations: Wilcoxon signed-rank (the sign test when most pairs tie),
//!   with the Hodges–Lehmann estimate and its 95 % interval;
//! - belief updates: sign test on the error before vs after each update.
//!
//! A verdict is "supported (p < 0.05)", "no detectable difference" or
//! "contradicted (p < 0.05)", never read off point estimates.

use super::*;
use crate::bench::paired::{
    hodges_lehmann_ci95, mcnemar_exact, p_is, paired_proportion_diff_ci95, pp_diff, sign_test,
    verdict, wilcoxon_signed_rank, SignResult,
};

/// Significance level of every claim.
pub const ALPHA: f64 = 0.05;

/// A scenario: object, view condition, trial.
type Key = (String, usize, usize);

/// `a` and `b`'s rows paired by scenario (only scenarios both ran).
pub(crate) fn pairs<'a>(
    rows: &[&'a GraspRunRow],
    a: Strategy,
    b: Strategy,
) -> Vec<(&'a GraspRunRow, &'a GraspRunRow)> {
    let key = |r: &GraspRunRow| -> Key { (r.object.clone(), r.views, r.trial) };
    let bs: BTreeMap<Key, &GraspRunRow> = of(rows, b).into_iter().map(|r| (key(r), r)).collect();
    of(rows, a)
        .into_iter()
        .filter_map(|r| bs.get(&key(r)).map(|&q| (r, q)))
        .collect()
}

/// "a vs b on `what`": the paired proportions, McNemar's p, the interval on
/// the difference a − b and the verdict on "a > b".
fn binary_line(
    rows: &[&GraspRunRow],
    (a, b): (Strategy, Strategy),
    what: fn(&GraspRunRow) -> bool,
) -> (String, f64, f64) {
    let p = pairs(rows, a, b);
    let n = p.len();
    let (ka, kb) = (
        p.iter().filter(|(x, _)| what(x)).count(),
        p.iter().filter(|(_, y)| what(y)).count(),
    );
    let ab = p.iter().filter(|(x, y)| what(x) && !what(y)).count();
    let ba = p.iter().filter(|(x, y)| !what(x) && what(y)).count();
    let pv = mcnemar_exact(ab, ba);
    let (d, lo, hi) = paired_proportion_diff_ci95(n, ab, ba);
    let text = format!(
        "{} {}, {} {}; discordant {ab} vs {ba}, difference {}, McNemar {}",
        a.label(),
        pct(ka, n),
        b.label(),
        pct(kb, n),
        pp_diff(d, lo, hi, " pp"),
        p_is(pv)
    );
    (text, pv, d)
}

/// Verdict on "a > b" (or "a < b" with `sign` = −1) from p and the effect.
fn judged(p: f64, effect: f64, sign: f64) -> String {
    format!("**{}**", verdict(p, effect * sign, ALPHA))
}

/// The thesis's claims on this run's numbers.
pub(crate) fn claims(
    s: &mut String,
    runs: &[GraspRunRow],
    iters: &[GraspIterationRow],
    order: &Order,
) {
    let all: Vec<&GraspRunRow> = runs.iter().collect();
    let objects = objects_in(runs, order);
    let _ = writeln!(s, "### The thesis's claims on this run\n");
    let _ = writeln!(
        s,
        "Each claim is judged by a paired test over the scenarios all strategies shared (α = {ALPHA}): supported or contradicted only when p < {ALPHA}; otherwise no detectable difference. Per-object lines show the same test on that object's scenarios.\n"
    );
    success_claim(s, &all, &objects);
    iteration_claim(s, &all, &objects);
    first_attempt_claim(s, &all, &objects);
    update_claim(s, iters, &objects);
    let _ = writeln!(s);
}

/// Claim 1: success(IR3ne) ≥ success(MYCROFT) > success(ELEMENTARY).
fn success_claim(s: &mut String, all: &[&GraspRunRow], objects: &[String]) {
    let success = |r: &GraspRunRow| r.success;
    let (me, p1, d1) = binary_line(all, (Strategy::MYCROFT, Strategy::ELEMENTARY), success);
    let (im, p2, d2) = binary_line(all, (Strategy::IR3NE, Strategy::MYCROFT), success);
    let _ = writeln!(
        s,
        "1. **success(MYCROFT) > success(ELEMENTARY)** — {}: {me}",
        judged(p1, d1, 1.0)
    );
    let _ = writeln!(
        s,
        "   **success(IR3ne) ≥ success(MYCROFT)** — {} (contradicted only if IR3ne is significantly lower): {im}",
        judged(p2, d2, 1.0)
    );
    for o in objects {
        let rows: Vec<&GraspRunRow> = all.iter().copied().filter(|r| &r.object == o).collect();
        let (me, ..) = binary_line(&rows, (Strategy::MYCROFT, Strategy::ELEMENTARY), success);
        let (im, ..) = binary_line(&rows, (Strategy::IR3NE, Strategy::MYCROFT), success);
        let _ = writeln!(s, "  - {o}: {me}; {im}");
    }
}

/// The iteration counts of IR3ne and MYCROFT on the scenarios both ran.
fn paired_iterations(rows: &[&GraspRunRow]) -> (Vec<f64>, Vec<f64>) {
    pairs(&ran(rows), Strategy::IR3NE, Strategy::MYCROFT)
        .iter()
        .map(|(i, m)| (i.iterations as f64, m.iterations as f64))
        .unzip()
}

/// Wilcoxon (or the sign test when most pairs tie) on IR3ne − MYCROFT
/// iterations: the text, p, and the test's direction (> 0: IR3ne needed
/// more).
fn iteration_test(rows: &[&GraspRunRow]) -> (String, f64, f64) {
    let (i, m) = paired_iterations(rows);
    let n = i.len();
    if n == 0 {
        return ("no scenario ran both".into(), 1.0, 0.0);
    }
    let ties = i.iter().zip(&m).filter(|(a, b)| a == b).count();
    // the direction is the test's own: with most pairs tied the median
    // difference is 0 whatever the untied pairs say
    let (test, p, direction) = if 2 * ties > n {
        let t = sign_test(&i, &m);
        ("sign test", t.p_value, t.n_pos as f64 - t.n_neg as f64)
    } else {
        let w = wilcoxon_signed_rank(&i, &m);
        ("Wilcoxon", w.p_value, w.w_plus - w.w_minus)
    };
    let hl = hodges_lehmann_ci95(&i, &m);
    let (d, ci) = hl.map_or((0.0, "–".to_string()), |h| {
        (h.estimate, format!("[{:+.2}, {:+.2}]", h.low, h.high))
    });
    let text = format!(
        "IR3ne {:.2}, MYCROFT {:.2} mean iterations over {n} pairs ({ties} tied); median difference {d:+.2} {ci}, {test} {}",
        mean(&i).unwrap_or(0.0),
        mean(&m).unwrap_or(0.0),
        p_is(p)
    );
    (text, p, direction)
}

/// Claim 2: iterations(IR3ne) ≤ iterations(MYCROFT).
fn iteration_claim(s: &mut String, all: &[&GraspRunRow], objects: &[String]) {
    let (text, p, d) = iteration_test(all);
    let _ = writeln!(
        s,
        "2. **iterations(IR3ne) < iterations(MYCROFT)** (thesis Table 6.1: 1.42 vs 2.08) — {}: {text}",
        judged(p, d, -1.0)
    );
    for o in objects {
        let rows: Vec<&GraspRunRow> = all.iter().copied().filter(|r| &r.object == o).collect();
        let _ = writeln!(s, "  - {o}: {}", iteration_test(&rows).0);
    }
}

/// Claim 3: first-attempt success of IR3ne ≈ 2× ELEMENTARY's (Zito et al. 2019).
fn first_attempt_claim(s: &mut String, all: &[&GraspRunRow], objects: &[String]) {
    let first = |r: &GraspRunRow| r.first_attempt_success;
    let (text, p, d) = binary_line(all, (Strategy::IR3NE, Strategy::ELEMENTARY), first);
    let fe = first_attempts(&of(all, Strategy::ELEMENTARY));
    let fi = first_attempts(&of(all, Strategy::IR3NE));
    let ratio = if fe == 0 {
        "–".to_string()
    } else {
        format!("{:.2}", fi as f64 / fe as f64)
    };
    let _ = writeln!(
        s,
        "3. **first-attempt success(IR3ne) > ELEMENTARY's** (Zito et al. 2019: about 2×; ratio here {ratio}) — {}: {text}",
        judged(p, d, 1.0)
    );
    for o in objects {
        let rows: Vec<&GraspRunRow> = all.iter().copied().filter(|r| &r.object == o).collect();
        let (t, ..) = binary_line(&rows, (Strategy::IR3NE, Strategy::ELEMENTARY), first);
        let _ = writeln!(s, "  - {o}: {t}");
    }
}

/// Claim 4: a contact update leaves the estimate closer to the truth (sign
/// test on the linear error before vs after each update; the verdict). The
/// rotational error gets the same test beside it, and each object a line of
/// both: a solid of revolution's rotational error is its tilt alone, which
/// the table holds within the visual fit's degree or two, so pooled counts
/// of it would mix that noise with the headings of the other objects.
fn update_claim(s: &mut String, iters: &[GraspIterationRow], objects: &[String]) {
    let events: Vec<&GraspIterationRow> = iters.iter().filter(|r| r.contact && r.updated).collect();
    if events.is_empty() {
        let _ = writeln!(
            s,
            "4. **a contact update leaves the estimate closer to the truth** — **not tested**: no contact led to a belief update in this run"
        );
        return;
    }
    let (lin, rot) = update_tests(&events);
    let ne = events.len();
    let _ = writeln!(
        s,
        "4. **a contact update leaves the estimate closer to the truth** — position {}, rotation {}: linear error smaller after {} of the {ne} contact updates, larger after {} (sign test {}); rotational (quaternion distance) smaller after {}, larger after {} (sign test {})",
        judged(lin.p_value, lin.n_pos as f64 - lin.n_neg as f64, 1.0),
        judged(rot.p_value, rot.n_pos as f64 - rot.n_neg as f64, 1.0),
        pct(lin.n_pos, ne),
        lin.n_neg,
        p_is(lin.p_value),
        pct(rot.n_pos, ne),
        rot.n_neg,
        p_is(rot.p_value),
    );
    for st in [Strategy::MYCROFT, Strategy::IR3NE] {
        let ev: Vec<_> = events.iter().filter(|r| r.strategy == st.name()).collect();
        let l = ev
            .iter()
            .filter(|r| r.error_after_linear_m < r.error_before_linear_m)
            .count();
        let _ = writeln!(
            s,
            "  - {}: {} updates; linear improved {}",
            st.label(),
            ev.len(),
            pct(l, ev.len())
        );
    }
    for o in objects {
        let ev: Vec<&GraspIterationRow> =
            events.iter().copied().filter(|r| &r.object == o).collect();
        if ev.is_empty() {
            continue;
        }
        let (lin, rot) = update_tests(&ev);
        let _ = writeln!(
            s,
            "  - {o}: {} updates; linear smaller {}, larger {} ({}); rotational smaller {}, larger {} ({})",
            ev.len(),
            pct(lin.n_pos, ev.len()),
            lin.n_neg,
            p_is(lin.p_value),
            pct(rot.n_pos, ev.len()),
            rot.n_neg,
            p_is(rot.p_value),
        );
    }
}

/// Sign tests of the linear and the rotational error before vs after each
/// update (a positive difference: the update made it smaller).
fn update_tests(events: &[&GraspIterationRow]) -> (SignResult, SignResult) {
    let col =
        |f: fn(&GraspIterationRow) -> f64| -> Vec<f64> { events.iter().map(|r| f(r)).collect() };
    (
        sign_test(
            &col(|r| r.error_before_linear_m),
            &col(|r| r.error_after_linear_m),
        ),
        sign_test(&col(|r| r.error_before_quat), &col(|r| r.error_after_quat)),
    )
}
