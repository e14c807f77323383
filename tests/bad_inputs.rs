//! Bad input, as a new user would type it: every case is one `error:` line
//! that names the bad thing, exit ≠ 0, no panic, and no CSV or meta left in
//! the output directory that a later `--resume` would trust.

mod common;

use std::path::{Path, PathBuf};

use common::{one_error_line, spamplan};

/// A copy of the shipped stapler as `dir/NAME.{xml,grasp.toml}`, with
/// `edit` applied to the grasp file and `edit_xml` to the MJCF.
fn stapler_variant(
    dir: &Path,
    name: &str,
    edit: impl Fn(String) -> String,
    edit_xml: impl Fn(String) -> String,
) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/objects");
    let xml = std::fs::read_to_string(src.join("stapler.xml")).unwrap();
    let grasp = std::fs::read_to_string(src.join("stapler.grasp.toml")).unwrap();
    let path = dir.join(format!("{name}.xml"));
    std::fs::write(&path, edit_xml(xml)).unwrap();
    std::fs::write(dir.join(format!("{name}.grasp.toml")), edit(grasp)).unwrap();
    path
}

/// Replaces the first line starting with `key` by `line`.
fn set(text: String, key: &str, line: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(key) {
                done = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The object files of the table, each broken in one way.
fn objects(dir: &Path) -> Vec<(&'static str, PathBuf, &'static str)> {
    let same = |t: String| t;
    let grasp = |name: &'static str, key: &'static str, line: &'static str, want| {
        (
            name,
            stapler_variant(dir, name, move |t| set(t, key, line), same),
            want,
        )
    };
    let mjcf = |name: &'static str, from: &'static str, to: &'static str, want| {
        (
            name,
            stapler_variant(dir, name, same, move |t| t.replacen(from, to, 1)),
            want,
        )
    };
    let nograsp = dir.join("nograsp.xml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("mjcf/objects/stapler.xml"),
        &nograsp,
    )
    .unwrap();
    vec![
        grasp(
            "nanjoint",
            "thumb_prox",
            "thumb_prox = nan",
            "grasp.joints.thumb_prox = NaN rad",
        ),
        grasp(
            "infjoint",
            "index_mid",
            "index_mid = -inf",
            "grasp.joints.index_mid",
        ),
        grasp(
            "farjoint",
            "index_prox",
            "index_prox = 9.0",
            "grasp.joints.index_prox = 9 rad",
        ),
        grasp(
            "infpos",
            "wrist_pos",
            "wrist_pos = [0.02, inf, 0.25]",
            "grasp.wrist_pos[1] = inf m",
        ),
        grasp(
            "farpos",
            "wrist_pos",
            "wrist_pos = [0.02, 3.0, 0.25]",
            "grasp.wrist_pos[1] = 3 m",
        ),
        grasp(
            "zeroquat",
            "wrist_quat",
            "wrist_quat = [0.0, 0.0, 0.0, 0.0]",
            "grasp.wrist_quat",
        ),
        grasp(
            "nanquat",
            "wrist_quat",
            "wrist_quat = [nan, 0.0, 0.0, 1.0]",
            "grasp.wrist_quat",
        ),
        grasp(
            "shortpos",
            "wrist_pos",
            "wrist_pos = [0.02, 0.25]",
            "wrist_pos",
        ),
        grasp("textpos", "wrist_pos", "wrist_pos = \"up\"", "wrist_pos"),
        grasp("nojoint", "ring_mid", "", "ring_mid"),
        grasp(
            "extrajoint",
            "ring_mid",
            "ring_mid = 0.06\nsixth_finger = 0.1",
            "sixth_finger",
        ),
        grasp("views0", "model_views", "model_views = 0", "model_views"),
        grasp(
            "views99",
            "model_views",
            "model_views = 99",
            "model_views = 99",
        ),
        grasp(
            "nanoffset",
            "wrist_offset",
            "wrist_offset = [0.0, nan, 0.1]",
            "pregrasp.wrist_offset[1]",
        ),
        grasp(
            "badtoml",
            "model_views",
            "model_views = = 7",
            "badtoml.grasp.toml",
        ),
        mjcf("massnan", "mass=\"0.2\"", "mass=\"nan\"", "mass=\"nan\""),
        mjcf("massneg", "mass=\"0.2\"", "mass=\"-1\"", "mass"),
        mjcf(
            "sizenan",
            "size=\"0.09 0.02 0.0075\"",
            "size=\"nan 0.02 0.0075\"",
            "size=\"nan 0.02 0.0075\"",
        ),
        mjcf(
            "posinf",
            "pos=\"0 0 0.0075\"",
            "pos=\"0 inf 0.0075\"",
            "pos=\"0 inf 0.0075\"",
        ),
        mjcf("brokenxml", "</mujoco>", "", "brokenxml"),
        ("nograsp", nograsp, "nograsp.grasp.toml"),
    ]
}

/// The flag cases: arguments (`{OUT}` = the case's output directory, `{DIR}`
/// = a scratch directory) and what the error line must name.
fn flags(dir: &Path, obj: &Path) -> Vec<(Vec<String>, String)> {
    let s = |v: &str| v.to_string();
    let file = dir.join("a_file");
    std::fs::write(&file, "not a directory").unwrap();
    let (file, obj) = (file.display().to_string(), obj.display().to_string());
    let grasp = |extra: &[&str]| -> Vec<String> {
        [
            "bench",
            "--suite",
            "grasp",
            "--objects",
            "stapler",
            "--trials",
            "1",
            "--out",
            "{OUT}",
        ]
        .iter()
        .chain(extra)
        .map(|x| s(x))
        .collect()
    };
    let cmd = |a: &[&str]| -> Vec<String> { a.iter().map(|x| s(x)).collect() };
    vec![
        (grasp(&["--views", "0"]), s("view count 0")),
        (grasp(&["--views", "8"]), s("view count 8")),
        (grasp(&["--views", "one"]), s("--views")),
        (grasp(&["--views", "-1"]), s("--views")),
        (grasp(&["--pose-error", "-1"]), s("pose error -1 cm")),
        (grasp(&["--pose-error", "50"]), s("pose error 50 cm")),
        (grasp(&["--pose-error", "nan"]), s("--pose-error")),
        (grasp(&["--belief-draws", "0"]), s("belief draws '0'")),
        (grasp(&["--belief-draws", "17"]), s("belief draws '17'")),
        (
            grasp(&["--moves", "21"]),
            s("'21' must be a whole number of sweeps"),
        ),
        (grasp(&["--moves", "-1"]), s("--moves")),
        (grasp(&["--trials", "0"]), s("--trials")),
        (grasp(&["--trials", "99999999999"]), s("--trials")),
        (grasp(&["--threads", "0"]), s("--threads")),
        (grasp(&["--seed", "-1"]), s("--seed")),
        (grasp(&["--shard", "2/2"]), s("shard '2/2'")),
        (grasp(&["--shard", "a/b"]), s("shard index 'a'")),
        (grasp(&["--quick", "--full"]), s("--full")),
        (grasp(&["--mjcf", "/no/such/dir"]), s("/no/such/dir")),
        (
            grasp(&["--ompl-log", "/no/such/dir/x.log"]),
            s("/no/such/dir/x.log"),
        ),
        (
            cmd(&[
                "bench",
                "--suite",
                "grasp",
                "--objects",
                "teapot",
                "--out",
                "{OUT}",
            ]),
            s("teapot"),
        ),
        (
            cmd(&["bench", "--suite", "nope", "--out", "{OUT}"]),
            s("nope"),
        ),
        (
            cmd(&["bench", "--suite", "grasp", "--out", &file]),
            file.clone(),
        ),
        (
            cmd(&[
                "bench",
                "--suite",
                "push",
                "--configs",
                "N=5",
                "--out",
                "{OUT}",
            ]),
            s("N=5"),
        ),
        (
            cmd(&[
                "bench",
                "--suite",
                "push",
                "--perturb",
                "nan",
                "--out",
                "{OUT}",
            ]),
            s("--perturb"),
        ),
        (
            cmd(&[
                "bench",
                "--suite",
                "push",
                "--perturb",
                "10",
                "--out",
                "{OUT}",
            ]),
            s("--perturb"),
        ),
        (
            cmd(&[
                "bench",
                "--suite",
                "grasp",
                "--grasp-check",
                "0",
                "--out",
                "{OUT}",
            ]),
            s("--grasp-check"),
        ),
        (cmd(&["push", "--n", "0", "--out", "{OUT}"]), s("--n")),
        (
            cmd(&["push", "--goal", "nan,0,0", "--out", "{OUT}"]),
            s("--goal"),
        ),
        (
            cmd(&["push", "--goal", "0.1", "--out", "{OUT}"]),
            s("--goal"),
        ),
        (
            cmd(&["push", "--start", "5,5,0", "--out", "{OUT}"]),
            s("--start"),
        ),
        (
            cmd(&["push", "--max-nodes", "0", "--out", "{OUT}"]),
            s("--max-nodes"),
        ),
        (
            cmd(&["push", "--robot", "r2d2", "--out", "{OUT}"]),
            s("r2d2"),
        ),
        (
            cmd(&[
                "grasp",
                "--object",
                "stapler",
                "--strategy",
                "greedy",
                "--out",
                "{OUT}",
            ]),
            s("greedy"),
        ),
        (
            cmd(&[
                "grasp",
                "--object",
                "stapler",
                "--replan-from",
                "moon",
                "--out",
                "{OUT}",
            ]),
            s("moon"),
        ),
        (
            cmd(&[
                "grasp", "--object", "stapler", "--views", "9", "--out", "{OUT}",
            ]),
            s("--views"),
        ),
        (
            cmd(&["grasp", "--object", &obj, "--out", "{OUT}"]),
            s("thumb_prox"),
        ),
        (
            cmd(&["plan", "--object", "teapot", "--out", "{OUT}"]),
            s("teapot"),
        ),
        (
            cmd(&[
                "perceive",
                "--object",
                "stapler",
                "--particles",
                "0",
                "--out",
                "{OUT}",
            ]),
            s("--particles"),
        ),
        (
            cmd(&[
                "perceive",
                "--object",
                "stapler",
                "--estimator",
                "magic",
                "--out",
                "{OUT}",
            ]),
            s("magic"),
        ),
        (
            cmd(&[
                "perceive",
                "--object",
                "stapler",
                "--ply",
                &format!("{file}/ply"),
                "--out",
                "{OUT}",
            ]),
            format!("--ply {file}/ply"),
        ),
        (cmd(&["scene", "/no/file.xml"]), s("/no/file.xml")),
        (
            cmd(&["scene", "{DIR}", "--seconds", "1"]),
            s("cannot load MuJoCo model"),
        ),
        (
            cmd(&["scene", "{DIR}/nanjoint.xml", "--seconds", "-1"]),
            s("--seconds"),
        ),
        (
            cmd(&["scene", "{DIR}/nanjoint.xml", "--seconds", "1e300"]),
            s("--seconds 1e300"),
        ),
        (cmd(&["scene", "{DIR}/massnan.xml"]), s("mass=\"nan\"")),
        (
            cmd(&["merge", "/no/such/a", "/no/such/b", "--out", "{OUT}"]),
            s("/no/such/a"),
        ),
        (cmd(&["plot", "/no/such/res"]), s("/no/such/res")),
        (cmd(&["frobnicate"]), s("frobnicate")),
    ]
}

/// No file a later `--resume`, `merge` or `plot` would read.
fn nothing_trusted(out: &Path) {
    for f in [
        "grasp_runs.csv",
        "grasp_iterations.csv",
        "grasp_meta.json",
        "push_runs.csv",
        "push_nodes.csv",
        "push_meta.json",
        "meta.json",
    ] {
        assert!(
            !out.join(f).exists(),
            "{} left behind",
            out.join(f).display()
        );
    }
}

#[test]
fn every_bad_input_is_one_error_line_naming_it_and_leaves_nothing_to_resume() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let mut cases: Vec<(Vec<String>, String)> = objects(dir)
        .into_iter()
        .map(|(name, path, want)| {
            let args = [
                "bench",
                "--suite",
                "grasp",
                "--views",
                "1",
                "--trials",
                "1",
                "--out",
                "{OUT}",
                "--objects",
            ];
            let mut a: Vec<String> = args.iter().map(|s| s.to_string()).collect();
            a.push(path.display().to_string());
            (a, format!("{want}|{name}"))
        })
        .collect();
    let nan_object = dir.join("nanjoint.xml");
    cases.extend(flags(dir, &nan_object));
    assert!(cases.len() >= 60, "{} cases", cases.len());
    for (k, (args, want)) in cases.iter().enumerate() {
        let out = dir.join(format!("out{k}"));
        let dir_s = dir.display().to_string();
        let args: Vec<String> = args
            .iter()
            .map(|a| {
                a.replace("{OUT}", out.to_str().unwrap())
                    .replace("{DIR}", &dir_s)
            })
            .collect();
        let o = spamplan(dir).args(&args).output().unwrap();
        let line = one_error_line(&o);
        let named = want.split('|').next().unwrap();
        assert!(
            line.contains(named),
            "{args:?}: the error does not name '{named}':\n{line}"
        );
        nothing_trusted(&out);
    }
}

#[test]
fn plot_on_a_stale_csv_redraws_nothing() {
    // the committed quick run's trials with an iteration file of an older
    // layout (no `retreated` column): the error names the file, and no chart
    // or summary is written from the half that parses
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("results");
    std::fs::copy(results.join("grasp_runs.csv"), dir.join("grasp_runs.csv")).unwrap();
    let iterations = std::fs::read_to_string(results.join("grasp_iterations.csv")).unwrap();
    let stale: String = iterations
        .lines()
        .take(3)
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.truncate(cells.len() - 5);
            cells.join(",") + "\n"
        })
        .collect();
    std::fs::write(dir.join("grasp_iterations.csv"), stale).unwrap();
    let out = spamplan(dir)
        .args(["plot", dir.to_str().unwrap()])
        .output()
        .unwrap();
    let err = one_error_line(&out);
    assert!(err.contains("grasp_iterations.csv"), "{err}");
    let mut written: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    assert_eq!(written, ["grasp_iterations.csv", "grasp_runs.csv"]);
}
