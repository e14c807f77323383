//! Checks that the summary's claims are judged from the rows.

use super::*;

fn row(
    object: &str,
    views: usize,
    trial: usize,
    st: Strategy,
    ok: bool,
    its: usize,
) -> GraspRunRow {
    GraspRunRow {
        object: object.into(),
        views,
        pose_error_cm: 0.0,
        estimator: "cluster".into(),
        coverage_pct: Some(20.0 + 10.0 * views as f64),
        trial,
        seed: trial as u64,
        strategy: st.name().into(),
        replan_from: "current".into(),
        truth_in_belief: Some(true),
        success: ok,
        lifted: ok,
        first_attempt_success: ok && its == 1,
        iterations: its,
        contacts: its - 1,
        updates: its - 1,
        initial_error_linear_m: Some(0.01),
        initial_error_quat: Some(0.001),
        initial_error_deg: Some(5.0),
        final_error_linear_m: Some(0.005),
        final_error_quat: Some(0.0005),
        final_error_deg: Some(2.0),
        grasp_error_linear_m: Some(0.004),
        grasp_error_deg: Some(2.0),
        grasp_quality: ok.then_some(0.05),
        plan_time_per_iteration_s: 1.0,
        plan_time_s: its as f64,
        total_time_s: 2.0 * its as f64,
        status: if ok { "success" } else { "lift_failed" }.into(),
    }
}

fn update(strategy: Strategy, better: bool) -> GraspIterationRow {
    let (b, a) = if better { (0.01, 0.005) } else { (0.005, 0.01) };
    GraspIterationRow {
        object: "jug".into(),
        views: 1,
        pose_error_cm: 0.0,
        estimator: "cluster".into(),
        trial: 0,
        seed: 0,
        strategy: strategy.name().into(),
        iteration: 1,
        end: "contact".into(),
        plan_status: "Exact".into(),
        contact: true,
        fingers: "index".into(),
        touched: "object".into(),
        truth_contact: true,
        error_before_linear_m: b,
        error_before_quat: b,
        error_before_deg: b,
        error_after_linear_m: a,
        error_after_quat: a,
        error_after_deg: a,
        object_moved_m: Some(0.0),
        object_tilt_deg: Some(0.0),
        updated: true,
        recovered: false,
        retreated: false,
        ess: 10.0,
        plan_samples: 1000,
        path_length: 1.0,
        information: 0.0,
        exec_steps: 100,
        plan_time_s: 1.0,
        time_s: 2.0,
    }
}

/// Three conditions × 4 trials (IR3ne 4/4 in 1-2 iterations, MYCROFT 3/4 in
/// 2, ELEMENTARY 1/4) and a trial whose perception failed.
fn sample_runs() -> Vec<GraspRunRow> {
    let mut runs = Vec::new();
    for (o, views) in [("jug", 1), ("jug", 3), ("stapler", 1)] {
        for t in 0..4 {
            runs.push(row(o, views, t, Strategy::ELEMENTARY, t == 0, 1));
            runs.push(row(o, views, t, Strategy::MYCROFT, t > 0, 2));
            runs.push(row(o, views, t, Strategy::IR3NE, true, 1 + t % 2));
        }
    }
    // a trial whose perception failed: counted as a failure, left out of means
    for st in Strategy::ALL {
        let mut r = row("stapler", 1, 9, st, false, 1);
        r.coverage_pct = None;
        r.iterations = 0;
        r.status = "perception_error: the query views saw no point of the object".into();
        runs.push(r);
    }
    runs
}

/// Two MYCROFT updates that reduce the error, one IR3ne update that does not.
fn sample_updates() -> Vec<GraspIterationRow> {
    vec![
        update(Strategy::MYCROFT, true),
        update(Strategy::MYCROFT, true),
        update(Strategy::IR3NE, false),
    ]
}

fn sample_order() -> Order {
    Order {
        objects: vec!["jug".into(), "stapler".into()],
        views: vec![1, 3],
        pose_errors: vec![0.0],
        estimators: vec!["cluster".into()],
    }
}

/// The line of claim `n` in `md`.
fn claim(md: &str, n: &str) -> String {
    md.lines()
        .find(|l| l.starts_with(&format!("{n}. ")))
        .unwrap_or_else(|| panic!("claim {n} missing:\n{md}"))
        .to_string()
}

/// The verdicts on the claims of the [`sample_runs`] summary.
fn assert_claims(md: &str) {
    let claim = |n: &str| claim(md, n);
    // success: MYCROFT wins 9 scenarios, ELEMENTARY 3: McNemar 2·P(X ≤ 3 | 12) = 0.146
    assert!(
        claim("1").contains("discordant 9 vs 3")
            && claim("1").contains("McNemar p = 0.146")
            && claim("1").contains("**no detectable difference**"),
        "{}",
        claim("1")
    );
    assert!(
        md.contains("stapler: MYCROFT 3/5 (60 %), ELEMENTARY 1/5 (20 %)"),
        "{md}"
    );
    // iterations: IR3ne one fewer in 6 scenarios, tied in 6: exact Wilcoxon 2/64
    assert!(
        claim("2").contains("Wilcoxon p = 0.031")
            && claim("2").contains("**supported (p < 0.05)**"),
        "{}",
        claim("2")
    );
    // first attempts: IR3ne 6 of 13, ELEMENTARY 3; discordant 3 vs 0, p = 0.25
    assert!(
        claim("3").contains("ratio here 2.00")
            && claim("3").contains("discordant 3 vs 0")
            && claim("3").contains("**no detectable difference**"),
        "{}",
        claim("3")
    );
    assert!(
        claim("4").contains("smaller after 2/3 (67 %)") && claim("4").contains("p = 1.000"),
        "{}",
        claim("4")
    );
    assert!(md.contains("1 trial(s) had no usable perception"), "{md}");
}

/// Table 6.1: trial 0 of every condition first, at most 12 trials.
fn assert_table_6_1(md: &str) {
    let table: Vec<&str> = md
        .lines()
        .skip_while(|l| !l.starts_with("### Table 6.1"))
        .filter(|l| l.starts_with("| ") && !l.starts_with("| #"))
        .collect();
    assert_eq!(table.len(), 13, "12 trials + total:\n{}", table.join("\n"));
    assert!(
        table[0].starts_with("| 1 | jug | 1 |") && table[1].starts_with("| 2 | stapler | 1 |"),
        "{table:?}"
    );
    assert!(table[12].starts_with("| total |"), "{table:?}");
}

#[test]
fn claims_are_judged_from_the_rows() {
    let runs = sample_runs();
    let order = sample_order();
    let md = render(&runs, &sample_updates(), &[], &order, "");
    assert_claims(&md);
    assert_table_6_1(&md);

    // a run where the ordering fails says so
    let flipped: Vec<GraspRunRow> = runs
        .iter()
        .map(|r| GraspRunRow {
            success: r.strategy == "elementary",
            ..r.clone()
        })
        .collect();
    let md = render(&flipped, &[], &[], &order, "");
    assert!(
        md.contains("success(MYCROFT) > success(ELEMENTARY)** — **contradicted (p < 0.05)**"),
        "{md}"
    );
    assert!(md.contains("**not tested**"), "{md}");
}

#[test]
fn an_iteration_difference_in_few_untied_pairs_is_judged_by_its_sign_test() {
    // 40 scenarios, 32 tied; IR3ne needs one more iteration in the other 8:
    // 528 of the 820 Walsh averages are 0, so the median difference is 0,
    // and the sign test gives 2/256 = 0.008
    let mut runs = Vec::new();
    for t in 0..40 {
        runs.push(row("jug", 1, t, Strategy::ELEMENTARY, false, 1));
        runs.push(row("jug", 1, t, Strategy::MYCROFT, true, 2));
        runs.push(row(
            "jug",
            1,
            t,
            Strategy::IR3NE,
            true,
            if t < 8 { 3 } else { 2 },
        ));
    }
    let order = Order {
        objects: vec!["jug".into()],
        views: vec![1],
        ..sample_order()
    };
    let md = render(&runs, &[], &[], &order, "");
    // MYCROFT lifts in all 40, ELEMENTARY in none: 2 · 2⁻⁴⁰, written as a bound
    let c1 = claim(&md, "1");
    assert!(
        c1.contains("discordant 40 vs 0") && c1.contains("McNemar p < 0.001"),
        "{c1}"
    );
    assert!(!md.contains("p = <"), "{md}");
    let c2 = claim(&md, "2");
    assert!(
        c2.contains("(32 tied); median difference +0.00")
            && c2.contains("sign test p = 0.008")
            && c2.contains("**contradicted (p < 0.05)**"),
        "{c2}"
    );
}

#[test]
fn the_update_claim_tests_the_rotation_and_each_object_apart() {
    // the stapler's updates pull the position in and turn the heading away
    let turned = |strategy| GraspIterationRow {
        object: "stapler".into(),
        error_before_quat: 0.001,
        error_after_quat: 0.01,
        ..update(strategy, true)
    };
    let iters = vec![
        update(Strategy::MYCROFT, true),
        turned(Strategy::MYCROFT),
        turned(Strategy::MYCROFT),
        turned(Strategy::IR3NE),
    ];
    let md = render(&sample_runs(), &iters, &[], &sample_order(), "");
    let c4 = claim(&md, "4");
    // linear 4 vs 0: 2/16; rotation 1 vs 3: p = 0.625
    assert!(
        c4.contains("linear error smaller after 4/4 (100 %) of the 4 contact updates, larger after 0 (sign test p = 0.125)")
            && c4.contains("rotational (quaternion distance) smaller after 1/4 (25 %), larger after 3 (sign test p = 0.625)"),
        "{c4}"
    );
    assert!(
        md.contains("  - jug: 1 updates; linear smaller 1/1 (100 %), larger 0 (p = 1.000); rotational smaller 1/1 (100 %), larger 0 (p = 1.000)"),
        "{md}"
    );
    assert!(
        md.contains("  - stapler: 3 updates; linear smaller 3/3 (100 %), larger 0 (p = 0.250); rotational smaller 0/3 (0 %), larger 3 (p = 0.250)"),
        "{md}"
    );
}

#[test]
fn the_update_claim_judges_the_position_and_the_rotation_each_by_its_own_test() {
    // twelve updates that pull the position in and turn the estimate away:
    // both sign tests 12 vs 0, p = 2 · 2⁻¹² < 0.001, in opposite directions
    let turned = |trial| GraspIterationRow {
        trial,
        error_before_quat: 0.001,
        error_after_quat: 0.01,
        ..update(Strategy::MYCROFT, true)
    };
    let iters: Vec<GraspIterationRow> = (0..12).map(turned).collect();
    let c4 = claim(
        &render(&sample_runs(), &iters, &[], &sample_order(), ""),
        "4",
    );
    assert!(
        c4.contains("position **supported (p < 0.05)**, rotation **contradicted (p < 0.05)**")
            && c4.contains("larger after 0 (sign test p < 0.001)")
            && c4.contains("smaller after 0/12 (0 %), larger after 12 (sign test p < 0.001)"),
        "{c4}"
    );
}

#[test]
fn a_second_estimator_gets_its_paired_section_and_leaves_the_rest_alone() {
    let runs = sample_runs();
    let order = Order {
        estimators: vec!["cluster".into(), "meanshift".into()],
        ..sample_order()
    };
    // the same scenarios by mean-shift: every MYCROFT run fails, errors 1 cm larger
    let other: Vec<GraspRunRow> = runs
        .iter()
        .map(|r| GraspRunRow {
            estimator: "meanshift".into(),
            success: r.success && r.strategy != "mycroft",
            initial_error_linear_m: r.initial_error_linear_m.map(|e| e + 0.01),
            ..r.clone()
        })
        .collect();
    let both: Vec<GraspRunRow> = runs.iter().chain(&other).cloned().collect();
    let md = render(&both, &sample_updates(), &[], &order, "");
    assert!(md.contains("**cluster vs meanshift**"), "{md}");
    // 12 scenarios with perception: MYCROFT succeeded in 9 by cluster, 0 by mean-shift
    assert!(
        md.contains(
            "MYCROFT success: cluster 9/12 (75 %), meanshift 0/12 (0 %); discordant 9 vs 0"
        ),
        "{md}"
    );
    assert!(md.contains("difference (Hodges–Lehmann) -1.0000"), "{md}");
    // the claims and tables still describe cluster alone
    assert_claims(&md);
    assert_eq!(
        md.split("## Pose estimators")
            .nth(1)
            .unwrap()
            .split("## Grasping")
            .nth(1)
            .unwrap(),
        render(&runs, &sample_updates(), &[], &order, "")
            .split("## Grasping")
            .nth(1)
            .unwrap()
    );
}

/// A push row of `config` on task `trial`, from a recorded row's template.
fn push_row(config: &str, trial: usize, success: bool, replans: usize, nodes: usize) -> PushRunRow {
    const TEMPLATE: &str = "config,trial,seed,robot,success,planned_success,status,first_plan,nodes,iterations,planned_pushes,pushes,replans,reselected,final_trans_err_m,final_rot_err_deg,final_rho,start_trans_err_m,start_rot_err_deg,planning_time_s,sim_steps,steps_per_s,perturb,exec_sim_steps,threads,mj_step_share,stepping_steps_per_s\n\
N=4,0,1,katana,true,true,reached,Solved,194,207,36,26,1,22,0.04,6.1,0.048,0.29,102.0,75.8,1666565,21980.5,0.1,16484,2,0.81,27014.1\n";
    let mut r: PushRunRow = csv::Reader::from_reader(TEMPLATE.as_bytes())
        .deserialize()
        .next()
        .unwrap()
        .unwrap();
    r.config = config.into();
    r.trial = trial;
    r.success = success;
    r.replans = replans;
    r.nodes = nodes;
    r.planning_time_s = nodes as f64 / 10.0;
    r
}

#[test]
fn push_success_is_reported_by_re_plan_budget_and_configurations_by_friedman() {
    // four tasks; N=8 always needs 2 re-plans, N=4 none, N=12 fails task 3
    let mut rows = Vec::new();
    for t in 0..4 {
        rows.push(push_row("N=4", t, true, 0, 100 + t));
        rows.push(push_row("N=8", t, true, 2, 200 + t));
        rows.push(push_row("N=12", t, t != 3, 1, 300 + t));
    }
    let mut s = String::new();
    super::push::push_section(&mut s, &rows);
    let line = |c: &str| {
        s.lines()
            .find(|l| {
                l.starts_with(&format!("| {c} |"))
                    && l.split('|').nth(2).is_some_and(|cell| cell.contains('/'))
            })
            .unwrap_or_else(|| panic!("no budget row for {c}:\n{s}"))
            .to_string()
    };
    // columns: planned, ≤0, ≤1, ≤2, ≤5, ≤10
    let n8 = line("N=8");
    let cells: Vec<&str> = n8.split('|').map(str::trim).collect();
    assert!(
        cells[3].starts_with("0/4") && cells[4].starts_with("0/4"),
        "{n8}"
    );
    assert!(
        cells[5].starts_with("4/4") && cells[7].starts_with("4/4"),
        "{n8}"
    );
    let n12: Vec<String> = line("N=12")
        .split('|')
        .map(|c| c.trim().to_string())
        .collect();
    assert!(
        n12[3].starts_with("0/4") && n12[4].starts_with("3/4"),
        "{n12:?}"
    );
    // 11/12 executed: P(X ≥ 11 | n = 12, 0.9) = 12·0.9¹¹·0.1 + 0.9¹² = 0.659
    assert!(
        s.contains("p = 0.659 — no detectable difference from 90 %"),
        "{s}"
    );
    // nodes rank N=4 < N=8 < N=12 on every task: Friedman χ² = n(k−1) = 8, df 2
    let f = s
        .lines()
        .find(|l| l.starts_with("- nodes: χ²"))
        .unwrap_or_else(|| panic!("no Friedman line:\n{s}"));
    assert!(
        f.contains("χ² = 8.00, df = 2, p = 0.018") && f.contains("differ"),
        "{f}"
    );
}

#[test]
fn the_displacement_section_reads_each_run_s_last_iteration() {
    let runs = sample_runs();
    let order = sample_order();
    let mycroft: Vec<&GraspRunRow> = runs.iter().filter(|r| r.strategy == "mycroft").collect();
    let row = |r: &GraspRunRow, iteration: usize, moved: f64, tilt: f64| GraspIterationRow {
        object: r.object.clone(),
        views: r.views,
        pose_error_cm: r.pose_error_cm,
        estimator: r.estimator.clone(),
        trial: r.trial,
        iteration,
        object_moved_m: Some(moved),
        object_tilt_deg: Some(tilt),
        ..update(Strategy::MYCROFT, true)
    };
    let mut iters = Vec::new();
    for (i, r) in mycroft.iter().enumerate() {
        iters.push(row(r, 1, 0.0, 0.0));
        match i {
            // moved 5 cm before its second plan: counts as moved
            0 => iters.push(row(r, 2, 0.05, 3.0)),
            // knocked over before its second plan
            1 => iters.push(row(r, 2, 0.03, 80.0)),
            _ => {}
        }
    }
    let md = render(&runs, &iters, &[], &order, "");
    let ok = |rs: &[&GraspRunRow]| rs.iter().filter(|r| r.success).count();
    let rest = &mycroft[2..];
    let expected = format!(
        "- MYCROFT: in place {} (success {}/{} ({:.0} %)); moved more than 2 cm 1 (success {}/1 ({:.0} %)); knocked over 1 (success {}/1 ({:.0} %))",
        rest.len(),
        ok(rest),
        rest.len(),
        100.0 * ok(rest) as f64 / rest.len() as f64,
        ok(&mycroft[..1]),
        100.0 * ok(&mycroft[..1]) as f64,
        ok(&mycroft[1..2]),
        100.0 * ok(&mycroft[1..2]) as f64,
    );
    assert!(md.contains("### The object under the robot's hand"), "{md}");
    assert!(md.contains(&expected), "{expected}\n{md}");
    // IR3ne has no iteration rows here, and rows without the columns give no section
    assert!(!md.contains("- IR3ne: in place"), "{md}");
    let old: Vec<GraspIterationRow> = iters
        .into_iter()
        .map(|r| GraspIterationRow {
            object_moved_m: None,
            object_tilt_deg: None,
            ..r
        })
        .collect();
    let md = render(&runs, &old, &[], &order, "");
    assert!(!md.contains("under the robot's hand"), "{md}");
}

#[test]
fn the_table_6_1_listing_marks_success_not_a_lift_elsewhere() {
    // MYCROFT's trial 0 lifts the jug off the target grasp: lifted, no success
    let runs: Vec<GraspRunRow> = sample_runs()
        .into_iter()
        .map(|r| GraspRunRow {
            lifted: r.lifted || r.strategy == "mycroft",
            ..r
        })
        .collect();
    let md = render(&runs, &[], &[], &sample_order(), "");
    assert!(
        md.contains("✓ = success (converged to the target grasp and lifted)"),
        "{md}"
    );
    let first = md
        .lines()
        .find(|l| l.starts_with("| 1 | jug | 1 |"))
        .expect("the listing's first trial");
    let cells: Vec<&str> = first.split('|').map(str::trim).collect();
    // | # | object | views | seed | error | single | MYCROFT its | ε | IR3ne its | ε |
    assert_eq!(cells[7], "2 ✗", "{first}");
    assert_eq!(cells[9], "1 ✓", "{first}");
}
