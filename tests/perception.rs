//! Perception pipeline against real MuJoCo on the test scenes in
//! tests/data/perception/ (independent of the grasp world's files).

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use spamplan::belief::hypotheses::Hypotheses;
use spamplan::belief::{Belief, Particle};
use spamplan::mujoco::{Data, Model, ObjKind};
use spamplan::perception::*;

struct Scene {
    data: Data,
    geoms: Vec<usize>,
    joint: usize,
    canonical: Isometry3<f64>,
}

fn scene(name: &str) -> Scene {
    let path = format!(
        "{}/tests/data/perception/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let model = Arc::new(Model::from_file(&path).expect("test scene loads"));
    let body = model.id(ObjKind::Body, "object").unwrap();
    let joint = model.id(ObjKind::Joint, "object_free").unwrap();
    let data = Data::new(model).unwrap();
    let geoms = body_geoms(&data, body);
    let canonical = data.free_joint_pose(joint).unwrap();
    Scene {
        data,
        geoms,
        joint,
        canonical,
    }
}

impl Scene {
    fn place(&mut self, pose: &Isometry3<f64>) {
        self.data.set_free_joint_pose(self.joint, pose).unwrap();
        self.data.forward().unwrap();
    }
}

fn noiseless() -> DepthCamera {
    DepthCamera::new(CameraParams {
        sensor: SensorModel::ideal(),
        ..CameraParams::default()
    })
}

/// Ray / axis-aligned box intersection (slab method): entry distance, if any.
fn ray_aabb(o: &Vector3<f64>, d: &Vector3<f64>, lo: Vector3<f64>, hi: Vector3<f64>) -> Option<f64> {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for a in 0..3 {
        let (ta, tb) = ((lo[a] - o[a]) / d[a], (hi[a] - o[a]) / d[a]);
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
    }
    (t0 <= t1).then_some(t0)
}

const BOX_C: Vector3<f64> = Vector3::new(0.0, 0.0, 0.43);
const BOX_H: Vector3<f64> = Vector3::new(0.05, 0.04, 0.03);

#[test]
fn rays_hit_the_object_at_the_right_distance_and_nothing_else() {
    let s = scene("box.xml");
    let cam = noiseless();
    // Looking along +x at the box's -x face from 0.5 m, from slightly above so
    // the table is in view too (its rays must give nothing).
    let eye = Point3::new(-0.5, 0.0, 0.5);
    let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
    let view = cam.capture(&s.data, &pose, &s.geoms, &mut ChaCha8Rng::seed_from_u64(1));
    // Analytic hits in pixel order, like the camera's output.
    let mut expected = Vec::new();
    for v in 0..cam.params.height {
        for u in 0..cam.params.width {
            let d = pose.rotation * cam.pixel_dir(u, v);
            if let Some(t) = ray_aabb(&eye.coords, &d, BOX_C - BOX_H, BOX_C + BOX_H) {
                expected.push(t);
            }
        }
    }
    assert!(
        expected.len() > 100,
        "the box should fill part of the image"
    );
    assert_eq!(
        view.points.len(),
        expected.len(),
        "one point per pixel whose ray meets the box"
    );
    for (p, t) in view.points.iter().zip(&expected) {
        let r = (p - eye).norm();
        assert!((r - t).abs() < 1e-9, "hit at {r:.6} m, analytic {t:.6} m");
    }
    for p in &view.points {
        let q = p.coords - BOX_C;
        let inside = (0..3).all(|a| q[a].abs() <= BOX_H[a] + 1e-9);
        let on_face = (0..3).any(|a| (q[a].abs() - BOX_H[a]).abs() < 1e-9);
        assert!(inside && on_face, "point {p} is not on the box surface");
        // Only the -x face and the top face are visible from there.
        assert!(
            (q.x + BOX_H.x).abs() < 1e-9 || (q.z - BOX_H.z).abs() < 1e-9,
            "point {p} on a hidden face"
        );
    }
    // A camera looking away from the object sees nothing (table geoms only).
    let away = look_at(&eye, &Point3::new(-1.0, 0.0, 0.0), &Vector3::z());
    let none = cam.capture(&s.data, &away, &s.geoms, &mut ChaCha8Rng::seed_from_u64(1));
    assert!(
        none.points.is_empty(),
        "rays that miss the object give no points"
    );
}

#[test]
fn occlusion_by_non_object_geoms_is_respected() {
    let s = scene("box.xml");
    let cam = noiseless();
    // From -y through the occluder plate at y = -0.25.
    let eye = Point3::new(0.0, -0.6, 0.43);
    let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
    let view = cam.capture(&s.data, &pose, &s.geoms, &mut ChaCha8Rng::seed_from_u64(1));
    let (oc, oh) = (
        Vector3::new(0.0, -0.25, 0.43),
        Vector3::new(0.02, 0.005, 0.015),
    );
    let (mut expected, mut blocked) = (0, 0);
    for v in 0..cam.params.height {
        for u in 0..cam.params.width {
            let d = pose.rotation * cam.pixel_dir(u, v);
            let hit = ray_aabb(&eye.coords, &d, BOX_C - BOX_H, BOX_C + BOX_H);
            let occ = ray_aabb(&eye.coords, &d, oc - oh, oc + oh);
            match (hit, occ) {
                (Some(_), Some(_)) => blocked += 1,
                (Some(_), None) => expected += 1,
                _ => {}
            }
        }
    }
    assert!(
        blocked > 20,
        "the occluder should hide part of the box ({blocked} pixels)"
    );
    assert_eq!(
        view.points.len(),
        expected,
        "occluded pixels must give no point"
    );
    for p in &view.points {
        let occ = ray_aabb(&eye.coords, &(p - eye).normalize(), oc - oh, oc + oh);
        assert!(occ.is_none(), "point {p} lies behind the occluder");
    }
}

#[test]
fn normals_face_the_camera_and_match_the_box_face() {
    let s = scene("box.xml");
    let eye = Point3::new(-0.5, 0.0, 0.43);
    let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
    // Exact depths, then the Kinect model with its working range opened to
    // this test scene's 0.5 m (its noise there: σ_z ≈ 1.2 mm head-on).
    let kinect = SensorModel {
        min_range: 0.4,
        ..SensorModel::default()
    };
    for (sensor, tol_deg) in [(SensorModel::ideal(), 1.0), (kinect, 8.0)] {
        let sigma = sensor.sigma_z(0.5, 0.0);
        let cam = DepthCamera::new(CameraParams {
            sensor,
            ..CameraParams::default()
        });
        let view = cam.capture(&s.data, &pose, &s.geoms, &mut ChaCha8Rng::seed_from_u64(2));
        let cloud = Cloud::from_view(&view, &CloudParams::default());
        let mut errs = Vec::new();
        for (p, n) in cloud.points.iter().zip(&cloud.normals) {
            assert!(
                n.dot(&(eye - p)) > 0.0,
                "normal at {p} faces away from the camera"
            );
            // Interior of the -x face (away from its edges, where PCA patches bend).
            let q = p.coords - BOX_C;
            if q.y.abs() < BOX_H.y - 0.015 && q.z.abs() < BOX_H.z - 0.015 {
                errs.push(n.angle(&-Vector3::x()).to_degrees());
            }
        }
        errs.sort_by(f64::total_cmp);
        let median = errs[errs.len() / 2];
        assert!(errs.len() > 20, "face interior has points");
        assert!(
            median < tol_deg,
            "σ={sigma}: median normal error {median:.2}° ≥ {tol_deg}°"
        );
        eprintln!(
            "normals σ={sigma}: median error {median:.2}° over {} points",
            errs.len()
        );
    }
}

#[test]
fn kd_tree_queries_match_brute_force() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let pts: Vec<Point3<f64>> = (0..3000)
        .map(|_| Point3::new(rng.gen(), rng.gen(), rng.gen::<f64>() * 0.2))
        .collect();
    let index = PointIndex::new(&pts);
    for _ in 0..200 {
        let q = Point3::new(rng.gen(), rng.gen(), rng.gen::<f64>() * 0.2);
        let mut brute: Vec<(usize, f64)> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p - q).norm_squared()))
            .collect();
        brute.sort_by(|a, b| a.1.total_cmp(&b.1));
        let knn = index.nearest_k(&q, 10);
        for (a, b) in knn.iter().zip(&brute[..10]) {
            assert!(
                (a.1 - b.1).abs() < 1e-12,
                "k-NN distance {} vs brute {}",
                a.1,
                b.1
            );
        }
        assert_eq!(index.nearest(&q).0, brute[0].0, "nearest point");
        let r = 0.05;
        let mut within: Vec<usize> = index.within(&q, r).into_iter().map(|n| n.0).collect();
        let mut expect: Vec<usize> = brute.iter().filter(|b| b.1 <= r * r).map(|b| b.0).collect();
        within.sort_unstable();
        expect.sort_unstable();
        assert_eq!(within, expect, "within radius {r} (kiddo takes r²)");
    }
}

/// The jug's model (object frame) from the default 7-view layout at its
/// canonical pose, and its table.
fn jug_model(s: &Scene, params: &PerceptionParams) -> Cloud {
    let cam = DepthCamera::new(params.camera.clone());
    model_cloud(
        &s.data,
        &cam,
        &params.layout,
        &s.geoms,
        &s.canonical,
        &params.cloud,
        &mut ChaCha8Rng::seed_from_u64(11),
    )
}

fn trial_pose(s: &Scene, yaw_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(s.canonical.translation.vector + Vector3::new(0.08, -0.05, 0.0)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians()),
    )
}

#[test]
fn coverage_rises_with_the_number_of_views() {
    let params = PerceptionParams::default();
    let mut s = scene("jug.xml");
    let model = jug_model(&s, &params);
    let truth = trial_pose(&s, 70.0);
    s.place(&truth);
    let cam = DepthCamera::new(params.camera.clone());
    let target = Point3::from(truth.translation.vector);
    let views = cam.capture_layout(
        &s.data,
        &params.layout,
        &target,
        &s.geoms,
        &mut ChaCha8Rng::seed_from_u64(3),
    );
    // Nested subsets in a shuffled order, so more views ⊇ fewer views.
    let order = [4usize, 1, 6, 2, 5, 0, 3];
    let mut last = 0.0;
    for k in [1usize, 3, 5, 7] {
        let sub: Vec<View> = order[..k].iter().map(|&i| views[i].clone()).collect();
        let q = merge_views(&sub, &params.cloud);
        let c = coverage(&model, &q, &truth, params.cloud.coverage_radius);
        eprintln!(
            "coverage with {k} views: {:.1}% ({} query points, {} model)",
            100.0 * c,
            q.len(),
            model.len()
        );
        // Strictly more until the model is fully covered.
        assert!(
            c > last || (c >= last && last > 0.99),
            "coverage {c:.3} with {k} views not above {last:.3}"
        );
        last = c;
    }
    assert!(
        last > 0.85,
        "7 views cover {:.1}% of the model",
        100.0 * last
    );
}

fn jug_belief(views: &[usize], yaw_deg: f64, seed: u64) -> (Belief, Isometry3<f64>, ModelTable) {
    let params = PerceptionParams::default();
    let mut s = scene("jug.xml");
    let model = jug_model(&s, &params);
    let table = ModelTable::build(model, &params.fitting, 5);
    let truth = trial_pose(&s, yaw_deg);
    s.place(&truth);
    let cam = DepthCamera::new(params.camera.clone());
    let poses = params
        .layout
        .camera_poses(&Point3::from(truth.translation.vector));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let vs: Vec<View> = views
        .iter()
        .map(|&i| cam.capture(&s.data, &poses[i], &s.geoms, &mut rng))
        .collect();
    let query = merge_views(&vs, &params.cloud);
    (table.belief(&query, seed), truth, table)
}

#[test]
fn seven_views_recover_the_pose_of_a_non_symmetric_object() {
    let params = EstimateParams::default();
    for (yaw, seed) in [(70.0, 1u64), (-130.0, 2)] {
        let (belief, truth, _) = jug_belief(&[0, 1, 2, 3, 4, 5, 6], yaw, seed);
        for est in [Estimator::MeanShift, Estimator::MeanShiftClustering] {
            let e = estimate(&belief, est, &params).expect("non-empty belief");
            let err = PoseError::between(&e.pose, &truth);
            let spread = belief.spread(&e.pose);
            eprintln!(
                "yaw {yaw}° {est:?}: {:.1} mm, {:.2}° (quat dist {:.5}); spread {:.1} mm, {:.1}°; {} particles",
                err.trans * 1e3, err.rot_deg, err.quaternion,
                spread.position_std * 1e3, spread.mean_angle_deg, belief.len()
            );
            assert!(
                err.trans < 0.01,
                "{est:?}: linear error {:.1} mm",
                err.trans * 1e3
            );
            assert!(
                err.rot_deg < 5.0,
                "{est:?}: rotation error {:.2}°",
                err.rot_deg
            );
        }
    }
}

#[test]
fn a_view_hiding_the_handle_gives_a_wider_belief_than_seven_views() {
    let params = EstimateParams::default();
    // Yaw 0: the handle points to +x; view 3 (azimuth 180°) looks from -x.
    let (all, truth, _) = jug_belief(&[0, 1, 2, 3, 4, 5, 6], 0.0, 3);
    let (hidden, _, _) = jug_belief(&[3], 0.0, 3);
    let s_all = all.spread(&estimate(&all, Estimator::MeanShift, &params).unwrap().pose);
    let s_hid = hidden.spread(
        &estimate(&hidden, Estimator::MeanShift, &params)
            .unwrap()
            .pose,
    );
    let e_hid = PoseError::between(
        &estimate(&hidden, Estimator::MeanShiftClustering, &params)
            .unwrap()
            .pose,
        &truth,
    );
    eprintln!(
        "spread 7 views: {:.1} mm {:.1}°; handle hidden: {:.1} mm {:.1}° (clustered estimate off by {:.1}°)",
        s_all.position_std * 1e3, s_all.mean_angle_deg,
        s_hid.position_std * 1e3, s_hid.mean_angle_deg, e_hid.rot_deg
    );
    assert!(
        s_hid.mean_angle_deg > 2.0 * s_all.mean_angle_deg + 5.0,
        "hidden handle: {:.1}° vs 7 views {:.1}°",
        s_hid.mean_angle_deg,
        s_all.mean_angle_deg
    );
}

#[test]
fn same_seed_gives_the_same_belief_on_one_and_two_threads() {
    let params = PerceptionParams::default();
    let mut s = scene("jug.xml");
    let model = jug_model(&s, &params);
    let fitting = FittingParams {
        particles: 60,
        ..params.fitting.clone()
    };
    let table = ModelTable::build(model, &fitting, 5);
    let truth = trial_pose(&s, 30.0);
    s.place(&truth);
    let cam = DepthCamera::new(params.camera.clone());
    let scene = QueryScene {
        data: &s.data,
        camera: &cam,
        layout: &params.layout,
        object_geoms: &s.geoms,
        object_position: &Point3::from(truth.translation.vector),
    };
    let (query, _) = query_cloud(&scene, 3, &params.cloud, &mut ChaCha8Rng::seed_from_u64(9));
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| table.belief(&query, 42))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.len(), 60);
    assert_eq!(one, two, "belief depends on the thread count");
    assert_ne!(
        one.particles[0].pose, one.particles[1].pose,
        "particles should differ"
    );
}

#[test]
fn ply_has_a_valid_header_and_one_row_per_point() {
    let c = Cloud::new(
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 2.0, 3.0)],
        vec![Vector3::z(), Vector3::x()],
    );
    let bare = Cloud::new(vec![Point3::new(PI, 0.0, 0.0)], Vec::new());
    let s = ply_string(&[(&c, [255, 0, 0]), (&bare, [0, 0, 255])]);
    let (head, body) = s.split_once("end_header\n").unwrap();
    assert!(head.starts_with("ply\nformat ascii 1.0\n"));
    assert!(head.contains("element vertex 3\n"));
    let rows: Vec<&str> = body.lines().collect();
    assert_eq!(rows.len(), 3);
    assert!(rows.iter().all(|r| r.split_whitespace().count() == 9));
    assert!(rows[2].ends_with("0 0 255"));
}

#[test]
fn write_fit_writes_the_five_files() {
    let model = Cloud::new(vec![Point3::new(0.01, 0.0, 0.0)], vec![Vector3::z()]);
    let belief = Belief::new(vec![Particle {
        pose: Isometry3::translation(0.0, 0.0, 0.4),
        weight: 1.0,
    }]);
    let truth = Isometry3::translation(0.0, 0.0, 0.4);
    let query = model.transformed(&truth);
    let dir = tempfile::tempdir().unwrap();
    write_fit(dir.path(), &model, &query, &truth, &belief, 5).unwrap();
    for f in [
        "model",
        "query",
        "model_at_truth",
        "top_particles",
        "overlay",
    ] {
        let s = std::fs::read_to_string(dir.path().join(format!("{f}.ply"))).unwrap();
        assert!(s.starts_with("ply\n"), "{f}.ply is not PLY");
    }
    let overlay = std::fs::read_to_string(dir.path().join("overlay.ply")).unwrap();
    assert!(
        overlay.contains("element vertex 3\n"),
        "overlay = query + truth + 1 particle"
    );
}

#[test]
fn object_geoms_and_hypotheses() {
    let s = scene("jug.xml");
    let body = s.data.model().id(ObjKind::Body, "object").unwrap();
    assert_eq!(s.geoms.len(), 4, "jug body + 3 handle boxes");
    assert_eq!(subtree_geoms(&s.data, body), s.geoms);
    assert_eq!(
        subtree_geoms(&s.data, 0).len(),
        5,
        "world subtree holds every geom"
    );
    let belief = Belief::new(vec![
        Particle {
            pose: Isometry3::translation(0.0, 0.0, 0.0),
            weight: 0.0,
        },
        Particle {
            pose: Isometry3::translation(1.0, 0.0, 0.0),
            weight: 3.0,
        },
    ]);
    assert!(
        (belief.particles[1].weight - 1.0).abs() < 1e-12,
        "weights normalised"
    );
    let est = Isometry3::translation(0.5, 0.0, 0.0);
    let weighted: Vec<_> = belief
        .particles
        .iter()
        .map(|p| (p.pose, p.weight))
        .collect();
    let h = Hypotheses::sample(&weighted, &est, 5, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
    assert_eq!(h.poses.len(), 5);
    assert_eq!(h.poses[0], est, "p¹ is the estimate");
    assert!(
        h.poses[1..].iter().all(|p| p.translation.x == 1.0),
        "zero-weight particle never drawn"
    );
}

fn random_iso(rng: &mut ChaCha8Rng) -> Isometry3<f64> {
    let axis = Vector3::new(
        rng.gen::<f64>() - 0.5,
        rng.gen::<f64>() - 0.5,
        rng.gen::<f64>() - 0.5,
    );
    Isometry3::from_parts(
        Translation3::new(rng.gen(), rng.gen(), rng.gen()),
        UnitQuaternion::from_scaled_axis(axis.normalize() * rng.gen_range(0.0..PI)),
    )
}

#[test]
fn pair_features_are_invariant_and_pair_frames_recover_rigid_motions() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut checked = 0;
    for _ in 0..500 {
        let unit = |r: &mut ChaCha8Rng| {
            Vector3::new(
                r.gen::<f64>() - 0.5,
                r.gen::<f64>() - 0.5,
                r.gen::<f64>() - 0.5,
            )
            .normalize()
        };
        let (p1, p2) = (
            Point3::new(rng.gen(), rng.gen(), rng.gen()),
            Point3::new(rng.gen(), rng.gen(), rng.gen()),
        );
        let (n1, n2) = (unit(&mut rng), unit(&mut rng));
        let t = random_iso(&mut rng);
        let (q1, q2, m1, m2) = (t * p1, t * p2, t.rotation * n1, t.rotation * n2);
        let (f, g) = (
            pair_feature(&p1, &n1, &p2, &n2),
            pair_feature(&q1, &m1, &q2, &m2),
        );
        for i in 0..4 {
            assert!(
                (f[i] - g[i]).abs() < 1e-9,
                "feature {i} changed under a rigid motion"
            );
        }
        let (Some(fm), Some(fq)) = (pair_frame(&p1, &n1, &p2), pair_frame(&q1, &m1, &q2)) else {
            continue;
        };
        let est = fq * fm.inverse();
        let e = PoseError::between(&est, &t);
        // acos near 1 limits the angle's precision to ~1e-6 rad.
        assert!(
            e.trans < 1e-9 && e.rot_deg < 1e-4,
            "pair frames off by {e:?}"
        );
        checked += 1;
    }
    assert!(
        checked > 400,
        "most random pairs have a well-defined frame ({checked})"
    );
}

#[test]
fn quaternion_distance_and_angle_agree_with_the_thesis_scale() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for _ in 0..200 {
        let (a, b) = (random_iso(&mut rng), random_iso(&mut rng));
        let e = PoseError::between(&a, &b);
        let d = 1.0 - (e.rot_deg.to_radians() / 2.0).cos();
        assert!((e.quaternion - d).abs() < 1e-9, "1 − |q·q'| = 1 − cos(θ/2)");
        assert!((0.0..=1.0).contains(&e.quaternion));
        assert!(PoseError::between(&a, &a).quaternion < 1e-12);
    }
    let half_turn = Isometry3::rotation(Vector3::z() * PI);
    let e = PoseError::between(&half_turn, &Isometry3::identity());
    assert!((e.quaternion - 1.0).abs() < 1e-12 && (e.rot_deg - 180.0).abs() < 1e-9);
}

/// Points of `view` on the box's −x face (within 1 mm of its plane by the
/// analytic box), and their offsets along x from that plane.
fn minus_x_face_offsets(view: &View) -> Vec<f64> {
    view.points
        .iter()
        .map(|p| p.coords - BOX_C)
        .filter(|q| q.y.abs() < BOX_H.y - 0.005 && q.z.abs() < BOX_H.z - 0.005)
        .filter(|q| (q.x + BOX_H.x).abs() < 0.02)
        .map(|q| q.x + BOX_H.x)
        .collect()
}

#[test]
fn the_sensor_returns_only_within_its_working_range_with_noise_that_grows_with_range() {
    let s = scene("box.xml");
    let cam = DepthCamera::new(CameraParams::default());
    let capture_from = |dist: f64, seed: u64| {
        let eye = Point3::from(BOX_C) - Vector3::x() * dist;
        let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
        cam.capture(
            &s.data,
            &pose,
            &s.geoms,
            &mut ChaCha8Rng::seed_from_u64(seed),
        )
    };
    // 0.6 m is closer than a Kinect v1's 0.8 m: no return at all.
    assert!(capture_from(0.6, 1).points.is_empty(), "returns at 0.6 m");
    let sensor = &cam.params.sensor;
    let mut last = 0.0;
    for dist in [1.0, 1.5, 2.0] {
        // The face is 5 cm nearer than the box centre; ten views pooled.
        let z = dist - BOX_H.x;
        let e: Vec<f64> = (0..10)
            .flat_map(|seed| minus_x_face_offsets(&capture_from(dist, seed)))
            .collect();
        assert!(e.len() > 200, "{} face points at {dist} m", e.len());
        let mean = e.iter().sum::<f64>() / e.len() as f64;
        let sd = (e.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (e.len() - 1) as f64).sqrt();
        // Rays are within 3° of the face normal: σ_z's angle term is negligible.
        let sz = sensor.sigma_z(z, 0.0);
        eprintln!(
            "{dist} m: {} points, std {:.2} mm, σ_z {:.2} mm",
            e.len(),
            sd * 1e3,
            sz * 1e3
        );
        assert!(
            (sd / sz - 1.0).abs() < 0.25,
            "std {sd} vs σ_z {sz} at {dist} m"
        );
        assert!(
            mean.abs() < 4.0 * sz / (e.len() as f64).sqrt() + sensor.depth_step(z),
            "bias {mean}"
        );
        assert!(sd > last, "noise does not grow with range");
        last = sd;
    }
}

#[test]
fn grazing_surfaces_give_no_return() {
    let s = scene("box.xml");
    // Level with the box's top face plus 5°: the top face is seen at ~85°
    // incidence, the −x face at ~5°.
    let eye =
        Point3::from(BOX_C) + Vector3::new(-1.2, 0.0, BOX_H.z + 1.2 * 5f64.to_radians().tan());
    let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
    let top = |view: &View| {
        view.points
            .iter()
            .filter(|p| (p.z - (BOX_C.z + BOX_H.z)).abs() < 0.01 && p.x - BOX_C.x > -BOX_H.x + 0.01)
            .count()
    };
    let ideal = DepthCamera::new(CameraParams {
        sensor: SensorModel::ideal(),
        ..CameraParams::default()
    })
    .capture(&s.data, &pose, &s.geoms, &mut ChaCha8Rng::seed_from_u64(3));
    let kinect = DepthCamera::new(CameraParams::default()).capture(
        &s.data,
        &pose,
        &s.geoms,
        &mut ChaCha8Rng::seed_from_u64(3),
    );
    assert!(
        top(&ideal) > 10,
        "the ideal sensor sees the top face ({})",
        top(&ideal)
    );
    assert_eq!(top(&kinect), 0, "top-face returns beyond the 80° cut-off");
    assert!(
        minus_x_face_offsets(&kinect).len() > 30,
        "the front face still returns"
    );
}

#[test]
fn flying_pixels_lie_between_the_object_and_what_is_behind_it() {
    let s = scene("box.xml");
    let eye = Point3::from(BOX_C) + Vector3::new(-1.0, 0.0, 0.3);
    let pose = look_at(&eye, &Point3::from(BOX_C), &Vector3::z());
    let with = |flying: bool| {
        let sensor = SensorModel {
            flying_pixels: flying,
            flying_probability: 1.0,
            ..SensorModel::ideal()
        };
        DepthCamera::new(CameraParams {
            sensor,
            ..CameraParams::default()
        })
        .capture(&s.data, &pose, &s.geoms, &mut ChaCha8Rng::seed_from_u64(4))
    };
    let (off, on) = (with(false), with(true));
    let off_surface = |v: &View| {
        v.points
            .iter()
            .filter(|p| {
                let q = p.coords - BOX_C;
                (0..3).any(|a| q[a].abs() > BOX_H[a] + 0.005)
            })
            .count()
    };
    assert_eq!(
        off_surface(&off),
        0,
        "without flying pixels every point is on the box"
    );
    assert!(off_surface(&on) > 20, "{} flying pixels", off_surface(&on));
    assert!(on.points.len() > off.points.len());
}
