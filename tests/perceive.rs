//! The grasp-world perception pipeline: the four objects in the robot world,
//! `perceive`, and the `spamplan perceive` CLI.
//! Particle counts are cut where the claim does not need 500, to keep the
//! file well under 90 s on 2 cores.

mod common;
use common::{copy_stapler, spamplan};

use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use spamplan::belief::{Belief, Particle};
use spamplan::perception::*;
use spamplan::world::scenes::default_objects_dir;
use spamplan::world::ObjectSpec;

fn spec(name: &str) -> ObjectSpec {
    ObjectSpec::resolve(name, &default_objects_dir().unwrap()).unwrap()
}

fn params(particles: usize) -> PerceptionParams {
    let mut p = PerceptionParams::default();
    p.fitting.particles = particles;
    p
}

/// The object model of `name` with `p`, from seed 1.
fn model(name: &str, p: PerceptionParams) -> ObjectModel {
    ObjectModel::build(spec(name), Path::new("mjcf"), p, 1).unwrap()
}

#[test]
fn each_object_settles_and_every_one_of_the_7_views_sees_it() {
    let p = PerceptionParams::default();
    for name in ["jug", "coke_bottle", "stapler", "spray_bottle"] {
        let s = spec(name);
        let model = model(name, p.clone());
        assert_eq!(model.views, s.grasp.model_views as usize, "{name}");
        assert!(
            model.model.len() > 300,
            "{name}: model {}",
            model.model.len()
        );
        let placed = place(&model, 3).unwrap();
        let (h, tilt) = placed.world.object_height_tilt(&placed.data).unwrap();
        assert!(
            h.abs() < 0.005 && tilt < 0.05,
            "{name} rests upright: z {h}, tilt {tilt}"
        );
        let all: Vec<usize> = (0..7).collect();
        let (views, _) = placed
            .capture(&model, &p, &all, &mut ChaCha8Rng::seed_from_u64(1))
            .unwrap();
        for (i, v) in views.iter().enumerate() {
            assert!(
                v.points.len() > 50,
                "{name}: view {i} has {} points",
                v.points.len()
            );
        }
    }
}

#[test]
fn seven_views_recover_the_pose_within_1_cm_and_5_degrees() {
    let m = model("stapler", params(200));
    let p = perceive(&m, 7, 4).unwrap();
    let e = p.estimate(&m, Estimator::MeanShiftClustering).unwrap();
    assert!(e.error.trans < 0.01, "linear {} m", e.error.trans);
    assert!(e.error.rot_deg < 5.0, "rotation {}°", e.error.rot_deg);
    assert!(p.coverage > 0.5, "coverage {}", p.coverage);
    // The settled state restores to the same object pose.
    let d = p.new_data().unwrap();
    let back = p.world.object_pose(&d).unwrap();
    assert!((back.translation.vector - p.truth.translation.vector).norm() < 1e-9);
}

/// Item 10's "1 view: belief spread larger than with 7 views", as a mean over
/// five fixed seeds: per seed one of the two spread components can go the
/// other way, when a few heavy wrong-yaw particles sit in the 7-view belief.
#[test]
fn one_view_of_the_jug_spreads_the_belief_more_than_seven() {
    let p = PerceptionParams::default();
    let model = model("jug", p.clone());
    let (mut one, mut seven) = ([0.0; 2], [0.0; 2]);
    for seed in 0..5 {
        let placed = place(&model, seed).unwrap();
        for (k, acc) in [(1, &mut one), (7, &mut seven)] {
            let o = observe(&placed, &model, k, &p).unwrap();
            let e = o.estimate(&model, Estimator::MeanShiftClustering).unwrap();
            acc[0] += e.spread.position_std / 5.0;
            acc[1] += e.spread.mean_angle_deg / 5.0;
        }
    }
    assert!(
        one[0] > seven[0] && one[1] > seven[1],
        "mean spread (m, °): 1 view {one:?}, 7 views {seven:?}"
    );
}

#[test]
fn results_depend_on_the_seed_not_on_the_thread_count() {
    let m = model("spray_bottle", params(60));
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let p = perceive(&m, 3, 9).unwrap();
                let e = p.estimate(&m, Estimator::MeanShift).unwrap();
                (p, e.estimate)
            })
    };
    let ((a, ea), (b, eb)) = (run(1), run(2));
    assert_eq!(a.truth, b.truth);
    assert_eq!(a.query, b.query);
    assert_eq!(a.belief, b.belief);
    assert_eq!(ea, eb);
}

#[test]
fn the_coke_bottle_is_symmetric_and_the_jug_is_not() {
    let coke = model("coke_bottle", params(30));
    let p = perceive(&coke, 1, 5).unwrap();
    let e = p.estimate(&coke, Estimator::MeanShift).unwrap();
    assert!(coke.symmetry.is_some());
    assert!(e.error_sym.rot_deg <= e.error.rot_deg + 1e-9);
    assert!(p.handle_hidden().is_none());
    let jug = model("jug", params(30));
    let p = perceive(&jug, 1, 5).unwrap();
    let e = p.estimate(&jug, Estimator::MeanShift).unwrap();
    assert!(jug.symmetry.is_none());
    assert_eq!(e.error_sym, e.error);
    assert!(p.handle_hidden().is_some());
}

#[test]
fn cli_perceives_an_object_copied_outside_mjcf_by_its_path() {
    let dir = tempfile::tempdir().unwrap();
    let xml = copy_stapler(dir.path(), |t| t);
    let out = spamplan(dir.path())
        .args(["perceive", "--object", xml.to_str().unwrap()])
        .args([
            "--views",
            "2",
            "--seed",
            "3",
            "--particles",
            "40",
            "--estimator",
            "meanshift",
            "--pose-error",
            "4",
            "--belief-draws",
            "3",
        ])
        .args(["--out", "res", "--ply", "ply"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}\n{text}",
        String::from_utf8_lossy(&out.stderr)
    );
    for key in [
        "object       my_stapler",
        "coverage",
        "estimate",
        // 40 fitted particles, each composed with 3 calibration draws
        "belief       120 particles",
        "ray casting",
        "wrote",
    ] {
        assert!(text.contains(key), "missing '{key}' in:\n{text}");
    }
    assert!(dir.path().join("res/perceive.png").is_file());
    for f in [
        "model",
        "query",
        "model_at_truth",
        "model_at_estimate",
        "top_particles",
    ] {
        assert!(dir.path().join(format!("ply/{f}.ply")).is_file(), "{f}.ply");
    }
}

/// Runs `spamplan perceive ARGS` and returns its single stderr line.
fn one_error_line(cwd: &Path, args: &[&str]) -> String {
    let out = spamplan(cwd).arg("perceive").args(args).output().unwrap();
    assert!(!out.status.success(), "{args:?} succeeded");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: expected one line, got:\n{err}"
    );
    assert!(err.starts_with("error:"), "{err}");
    err
}

#[test]
fn cli_bad_inputs_give_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let e = one_error_line(d, &["--object", "teapot"]);
    assert!(
        e.contains("teapot") && e.contains("jug") && e.contains("coke_bottle"),
        "{e}"
    );
    for (flag, v) in [
        ("--views", "0"),
        ("--views", "8"),
        ("--particles", "0"),
        ("--particles", "-5"),
        ("--belief-draws", "0"),
        ("--belief-draws", "17"),
    ] {
        let e = one_error_line(d, &["--object", "jug", flag, v]);
        assert!(e.contains(v) || e.contains(flag), "{e}");
    }
    let e = one_error_line(d, &["--object", "jug", "--estimator", "median"]);
    assert!(e.contains("median"), "{e}");
    // A grasp file without model_views names the file and the field.
    let xml = copy_stapler(d, |t| t.replace("model_views = 7", ""));
    let e = one_error_line(d, &["--object", xml.to_str().unwrap()]);
    assert!(
        e.contains("my_stapler.grasp.toml") && e.contains("model_views"),
        "{e}"
    );
    // A missing grasp file is named.
    std::fs::remove_file(d.join("my_stapler.grasp.toml")).unwrap();
    let e = one_error_line(d, &["--object", xml.to_str().unwrap()]);
    assert!(e.contains("my_stapler.grasp.toml"), "{e}");
    // A missing object file is named.
    let e = one_error_line(d, &["--object", "nowhere/ghost.xml"]);
    assert!(e.contains("ghost.xml"), "{e}");
}

#[test]
fn symmetric_error_ignores_spin_and_yaw_modes_find_two_peaks() {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use spamplan::perception::truth::{symmetric_pose_error, yaw_mass_off, yaw_modes};
    let yaw = |deg: f64| {
        Isometry3::from_parts(
            Translation3::new(0.1, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), deg.to_radians()),
        )
    };
    let truth = yaw(20.0);
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 3f64.to_radians());
    let est = Isometry3::from_parts(truth.translation, yaw(110.0).rotation * tilt);
    let axis = Vector3::z_axis();
    let raw = symmetric_pose_error(&est, &truth, None);
    let sym = symmetric_pose_error(&est, &truth, Some(&axis));
    assert!(raw.rot_deg > 89.0, "{raw:?}");
    assert!((sym.rot_deg - 3.0).abs() < 1e-6, "{sym:?}");
    assert!((sym.quaternion - (1.0 - 1.5f64.to_radians().cos())).abs() < 1e-12);
    // 60 % of the weight at the true yaw, 40 % at +180°: two modes, 40 % off.
    let particle = |deg: f64, weight: f64| Particle {
        pose: yaw(20.0 + deg),
        weight,
    };
    let mut ps: Vec<Particle> = (0..6).map(|i| particle(i as f64, 0.1)).collect();
    ps.extend((0..4).map(|i| particle(178.0 - i as f64, 0.1)));
    let belief = Belief::new(ps);
    let modes = yaw_modes(&belief, &truth, true, 0.1);
    assert_eq!(modes.len(), 2, "{modes:?}");
    assert!(
        modes[0].0.abs() < 10.0 && modes[1].0.abs() > 170.0,
        "{modes:?}"
    );
    assert!((yaw_mass_off(&belief, &truth, 30.0) - 0.4).abs() < 1e-9);
}

/// The sensor model's disparity levels give the bowl's view from above
/// hundreds of points at one world z, which kiddo 4.2 cannot index as they
/// are: perception must still run, silently, to an estimate.
#[test]
fn a_view_from_above_at_one_depth_level_is_perceived() {
    let dir = tempfile::tempdir().unwrap();
    let out = spamplan(dir.path())
        .args([
            "perceive", "--object", "bowl", "--views", "7", "--seed", "1",
        ])
        .args(["--particles", "40", "--out", "res"])
        .output()
        .unwrap();
    let text = common::stdout_of(&out);
    assert!(
        text.contains("estimate     mean-shift + clustering"),
        "{text}"
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("internal error"), "{err}");
}
