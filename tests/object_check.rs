//! `spamplan object check`: a shipped object passes, an edited grasp file
//! fails with the problem named, a broken one is one error line.

mod common;
use common::{copy_stapler, one_error_line, spamplan, stdout_of};

/// A copy of the stapler in `dir` whose wrist is `z` m above the object
/// origin (shipped: 0.25).
fn stapler_with_wrist_at(dir: &std::path::Path, z: &str) -> std::path::PathBuf {
    let shipped = "wrist_pos = [0.02, -0.0305, 0.25]";
    copy_stapler(dir, |t| {
        t.replace(shipped, &format!("wrist_pos = [0.02, -0.0305, {z}]"))
    })
}

/// `object check` on `xml` (run in `dir`) that fails: its one error line and its report.
fn failed_check(dir: &std::path::Path, xml: &std::path::Path) -> (String, String) {
    let o = spamplan(dir)
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    (
        one_error_line(&o),
        String::from_utf8_lossy(&o.stdout).into(),
    )
}

/// `object check` on [`stapler_with_wrist_at`] `z`: its one error line and its report.
fn check_with_wrist_at(z: &str) -> (String, String) {
    let dir = tempfile::tempdir().unwrap();
    let xml = stapler_with_wrist_at(dir.path(), z);
    failed_check(dir.path(), &xml)
}

/// Replaces the geoms of the object in `xml` by `geoms`.
fn with_geoms(xml: &std::path::Path, geoms: &str) {
    let text = std::fs::read_to_string(xml).unwrap();
    let (start, end) = (text.find("<geom").unwrap(), text.rfind("</body>").unwrap());
    std::fs::write(
        xml,
        format!("{}{geoms}\n    {}", &text[..start], &text[end..]),
    )
    .unwrap();
}

#[test]
fn the_shipped_objects_pass_with_their_measurements() {
    let dir = tempfile::tempdir().unwrap();
    let check = |o: &str| {
        stdout_of(
            &spamplan(dir.path())
                .args(["object", "check", o])
                .output()
                .unwrap(),
        )
    };
    for o in ["jug", "coke_bottle", "spray_bottle"] {
        let out = check(o);
        assert!(out.contains("verdict      no problem found"), "{o}:\n{out}");
    }
    let out = check("stapler");
    for key in [
        "files valid",
        "grasp reachable in 36/36, home pose free in 36/36",
        "approach     open hand at the approach start",
        "open hand    at the target wrist pose",
        "closed hand",
        "thumb_dist_geom",
        "fingertips",
        "verdict      no problem found",
    ] {
        assert!(out.contains(key), "missing '{key}' in:\n{out}");
    }
}

#[test]
fn a_grasp_out_of_reach_is_a_named_problem() {
    // 0.8 m above the stapler: out of the arm's reach over much of the region
    let (err, out) = check_with_wrist_at("0.8");
    assert!(err.contains("object my_stapler: 2 problem(s)"), "{err}");
    assert!(
        out.contains("the arm cannot reach the target grasp in") && out.contains("UNREACHABLE"),
        "{out}"
    );
}

#[test]
fn fingers_that_close_on_air_are_a_named_problem() {
    // 6 cm higher: reachable, but the closed fingers miss the stapler
    let (err, out) = check_with_wrist_at("0.31");
    assert!(err.contains("object my_stapler: 1 problem(s)"), "{err}");
    assert!(out.contains("the grasp closes on air"), "{out}");
}

#[test]
fn a_missing_grasp_file_is_one_error_line() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    std::fs::remove_file(dir.path().join("my_stapler.grasp.toml")).unwrap();
    let o = spamplan(dir.path())
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(err.contains("my_stapler.grasp.toml"), "{err}");
}

#[test]
fn plan_says_why_a_goal_is_invalid() {
    let dir = tempfile::tempdir().unwrap();
    // 0.95 m above the stapler: no arm pose reaches the wrist
    let xml = stapler_with_wrist_at(dir.path(), "0.95");
    let out = stdout_of(
        &spamplan(dir.path())
            .args(["plan", "--object", xml.to_str().unwrap(), "--views", "0"])
            .args(["--out", "res"])
            .output()
            .unwrap(),
    );
    assert!(
        out.contains("status    InvalidGoal: the arm cannot reach the grasp's wrist pose"),
        "{out}"
    );
    // with the closest approach the IK found: how far the wrist stays off
    let by: f64 = out
        .split("out of reach by ")
        .nth(1)
        .and_then(|r| r.split(" m").next())
        .and_then(|m| m.parse().ok())
        .unwrap_or_else(|| panic!("no distance in {out}"));
    assert!(by > 0.1 && by < 1.0, "{out}");
}

#[test]
fn the_bench_stores_and_prints_why_a_trial_had_no_plan() {
    let dir = tempfile::tempdir().unwrap();
    let xml = stapler_with_wrist_at(dir.path(), "0.95");
    let out = spamplan(dir.path())
        .args([
            "bench",
            "--suite",
            "grasp",
            "--objects",
            xml.to_str().unwrap(),
        ])
        .args(["--views", "1", "--pose-error", "0", "--trials", "1"])
        .args(["--out", "res", "--mjcf"])
        .arg(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{err}");
    let why = "no_plan: InvalidGoal: grasp wrist pose out of reach by";
    assert!(err.contains(why), "progress line: {err}");
    // a grasp that never closes has no holding fingers to test, and says so
    assert!(
        err.contains("in none of 8 true-pose placements")
            && err.contains("its trials run without the finger test"),
        "{err}"
    );
    let mut rd = csv::Reader::from_path(dir.path().join("res/grasp_runs.csv")).unwrap();
    let col = rd
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "status")
        .unwrap();
    let statuses: Vec<String> = rd.records().map(|r| r.unwrap()[col].to_string()).collect();
    assert_eq!(statuses.len(), 3, "{statuses:?}");
    assert!(statuses.iter().all(|s| s.starts_with(why)), "{statuses:?}");
    let it = std::fs::read_to_string(dir.path().join("res/grasp_iterations.csv")).unwrap();
    assert!(
        it.contains("InvalidGoal: grasp wrist pose out of reach by"),
        "{it}"
    );
}

#[test]
fn a_strategy_iteration_records_why_its_plan_was_invalid() {
    use spamplan::grasp::episode::run_strategy;
    use spamplan::grasp::planning::planner::PlanFailure;
    use spamplan::grasp::scenario::Scenario;
    use spamplan::grasp::strategy::{Strategy, StrategyParams};
    let dir = tempfile::tempdir().unwrap();
    let xml = stapler_with_wrist_at(dir.path(), "0.95");
    let mjcf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let s = Scenario::truth_only(xml.to_str().unwrap(), &mjcf, 1).unwrap();
    let o = run_strategy(&s, Strategy::ELEMENTARY, &StrategyParams::default(), 1);
    assert_eq!(o.iterations.len(), 1);
    let Some(PlanFailure::GoalUnreachable(Some(miss))) = &o.iterations[0].plan_why else {
        panic!("{:?}", o.iterations[0].plan_why);
    };
    // the wrist target is 0.7 m above the reachable one: the arm stretches
    // towards it and stays tens of centimetres short
    assert!(miss.position_m > 0.1, "{miss:?}");
}

#[test]
fn a_box_turned_half_way_is_the_same_pose_and_the_same_grasp() {
    use nalgebra::{UnitQuaternion, Vector3};
    use spamplan::grasp::scenario::Scenario;
    use spamplan::grasp::scoring::grasp_error;
    use std::f64::consts::{FRAC_PI_2, PI};
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    // the stapler's file with a 6 × 10 × 8 cm box as its geometry
    with_geoms(
        &xml,
        r#"<geom name="box" type="box" size="0.03 0.05 0.04" pos="0 0 0.04" mass="0.3" group="2"/>"#,
    );
    let mjcf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let s = Scenario::truth_only(xml.to_str().unwrap(), &mjcf, 3).unwrap();
    assert_eq!(s.turns.len(), 3, "a box has three half turns");
    let turned = |angle: f64| s.truth * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
    // a half turn about the vertical: the same box, the same grasp
    let e = s.error(&turned(PI), &s.truth);
    assert!(e.trans < 1e-9 && e.rot_deg < 1e-6, "{e:?}");
    let (lin, deg) = grasp_error(&s, &turned(PI), &s.truth);
    assert!(lin < 1e-9 && deg < 1e-6, "{lin} m, {deg}°");
    // a quarter turn is neither
    assert!(s.error(&turned(FRAC_PI_2), &s.truth).rot_deg > 89.0);
    let (lin, deg) = grasp_error(&s, &turned(FRAC_PI_2), &s.truth);
    assert!(deg > 89.0 && lin > 0.01, "{lin} m, {deg}°");
}

#[test]
fn an_open_hand_inside_the_object_is_a_named_problem() {
    // 3 cm towards the thumb: the open fingers land on the stapler's top
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| {
        t.replace(
            "wrist_pos = [0.02, -0.0305, 0.25]",
            "wrist_pos = [0.02, 0.0, 0.25]",
        )
    });
    let (err, out) = failed_check(dir.path(), &xml);
    assert!(err.contains("object my_stapler: 1 problem(s)"), "{err}");
    assert!(
        out.contains("at the target grasp with the hand open,")
            && out.contains("mm inside the object (the guarded approach allows 2.0 mm)"),
        "{out}"
    );
    // the picture of the hand at the grasp is written, and says where
    let png = dir.path().join("results/check_my_stapler.png");
    assert!(
        out.contains("picture      results/check_my_stapler.png"),
        "{out}"
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
        "{png:?}"
    );
}

#[test]
fn the_check_scene_shows_the_colliding_link_inside_the_object() {
    use spamplan::grasp::check::check_object;
    use spamplan::grasp::planning::problem::PlannerParams;
    use spamplan::perception::model::ObjectModel;
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| {
        t.replace(
            "wrist_pos = [0.02, -0.0305, 0.25]",
            "wrist_pos = [0.02, 0.0, 0.25]",
        )
    });
    let mjcf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let m = ObjectModel::new(xml.to_str().unwrap(), &mjcf, 1).unwrap();
    let c = check_object(&m, &PlannerParams::default()).unwrap();
    let scene = c
        .scene
        .as_ref()
        .expect("reachable at the central placement");
    assert_eq!(scene.open.len(), scene.closed.len());
    // the report's nearest link is the scene's deepest, drawn inside the object
    let worst = &c.clearances[0];
    let (drawn, corners) = scene
        .open
        .iter()
        .find(|(l, _)| l.link == worst.link)
        .unwrap();
    assert_eq!(drawn.clearance, worst.clearance);
    assert!(drawn.clearance < c.terminal_radius, "{drawn:?}");
    // its corners surround object points (it is where the picture puts it)
    let (lo, hi) = corners.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(mut lo, mut hi), p| {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            (lo, hi)
        },
    );
    assert!(
        scene
            .object
            .iter()
            .any(|p| (0..3).all(|k| p[k] > lo[k] && p[k] < hi[k])),
        "no object point inside {}'s box",
        worst.link
    );
}

#[test]
fn an_object_too_tall_for_the_home_pose_is_a_named_problem() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    // an 8 × 8 × 38 cm tower instead of the stapler: the arm's home pose
    // passes 0.43 m above the table, its links lower
    with_geoms(
        &xml,
        r#"<geom name="tower" type="box" size="0.04 0.04 0.19" pos="0 0 0.19" mass="0.3" group="2"/>"#,
    );
    let (err, out) = failed_check(dir.path(), &xml);
    assert!(err.contains("object my_stapler:"), "{err}");
    assert!(
        out.contains("the robot's home pose touches the object in")
            && out.contains("the object is too tall or too wide for the table region"),
        "{out}"
    );
}

#[test]
fn a_nan_in_the_grasp_file_is_one_error_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| {
        t.replace("thumb_prox = 0.45", "thumb_prox = nan")
    });
    let o = spamplan(dir.path())
        .args(["object", "check", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(
        err.contains("my_stapler.grasp.toml") && err.contains("grasp.joints.thumb_prox = NaN rad"),
        "{err}"
    );
}

#[test]
fn object_grasp_never_overwrites_a_grasp_file_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    let before = std::fs::read_to_string(dir.path().join("my_stapler.grasp.toml")).unwrap();
    let o = spamplan(dir.path())
        .args(["object", "grasp", xml.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&o);
    assert!(
        err.contains("my_stapler.grasp.toml exists: --force overwrites it"),
        "{err}"
    );
    let after = std::fs::read_to_string(dir.path().join("my_stapler.grasp.toml")).unwrap();
    assert_eq!(before, after);
}

#[test]
#[ignore = "slow (about a minute): run with --include-ignored, as CI does"]
fn synthesis_finds_a_grasp_that_lifts_the_stapler_without_its_grasp_file() {
    use spamplan::grasp::synthesis::candidates::CandidateParams;
    use spamplan::grasp::synthesis::grasp_file::grasp_file_text;
    use spamplan::grasp::synthesis::{synthesize, SynthesisParams};
    use spamplan::perception::model::ObjectModel;
    use spamplan::world::object::GraspSpec;
    let mjcf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf");
    let m = ObjectModel::new("stapler", &mjcf, 1).unwrap();
    // the default candidates (40 surface points × 12 headings × 3 depths),
    // few lift tests, one finalist: 8 × 8 × 1 candidates found none that
    // lifts on the sensor model's scan (commit a6ddb65), the default set does
    let params = SynthesisParams {
        candidates: CandidateParams::default(),
        shortlist: 3,
        first_placements: 2,
        finalists: 1,
        placements: 3,
        perturbations: 1,
        ..Default::default()
    };
    let syn = synthesize(&m, &params, 5).unwrap();
    // per depth, points × headings: the first round's depths, and the second
    // round's too when none of the first round's shortlist lifted
    let c = &params.candidates;
    let per_depth = c.points * c.headings;
    let first = per_depth * c.depths.len();
    let rounds = [first, first + per_depth * params.deeper.len()];
    assert!(
        rounds.contains(&syn.generated),
        "{} candidates",
        syn.generated
    );
    assert!(syn.closed >= 1 && syn.filtered >= syn.closed);
    assert!(
        syn.scores.lifts >= 2,
        "the synthesized grasp lifted {}/3",
        syn.scores.lifts
    );
    // the thumb and two fingers close on the stapler
    let j = syn.grasp.grasp.joints;
    assert!(j.thumb_prox > 0.0);
    // the file it writes parses back to the same grasp
    let text = grasp_file_text("stapler", &syn, "test");
    let back = GraspSpec::parse(&text, std::path::Path::new("test.grasp.toml")).unwrap();
    for (a, b) in back
        .grasp
        .joints
        .to_array()
        .iter()
        .zip(syn.grasp.grasp.joints.to_array())
    {
        assert!((a - b).abs() < 1e-4);
    }
    let (p, q) = (back.grasp.wrist_pos, syn.grasp.grasp.wrist_pos);
    assert!((0..3).all(|k| (p[k] - q[k]).abs() < 1e-4));
}
