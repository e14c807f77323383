//! `spamplan plan`: perceive the object (belief, estimate, k hypotheses), plan
//! one reach-to-grasp trajectory, print status and statistics, draw it.
//!
//! [`Scenario`] is the reusable part (also used by the acceptance example and
//! the bench): the world with the object dropped at a random stable pose from
//! the seed, the model cloud (object frame, `model_views` views of the object
//! alone, §7.4.2), a query cloud of `views` random views, the surflet-pair
//! belief with default particles, its clustering estimate and k = 5 planning
//! hypotheses. Every random draw comes from the seed.

use std::path::Path;
use std::sync::Arc;

use anyhow::{bail, Context as _, Result};
use nalgebra::{Isometry3, Point3};
use plotters::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::collision::CloudTree;
use super::cost::CostKind;
use super::hypotheses::{Hypotheses, DEFAULT_K};
use super::object::ObjectSpec;
use super::planner::{plan_reach_to_grasp, PlanResult, PlannerParams};
use super::prm::densify;
use super::robot::GraspRobot;
use super::world::GraspWorld;
use crate::bench::plot::{ensure_font, PALETTE};
use crate::cli::PlanArgs;
use crate::perception::{
    estimate, model_cloud, query_cloud, subtree_geoms, Cloud, DepthCamera, Estimator, ModelTable,
    PerceptionParams, ViewLayout,
};

/// One perceived grasping task.
pub struct Scenario {
    pub world: GraspWorld,
    pub object: ObjectSpec,
    /// Ground-truth object pose (world).
    pub truth: Isometry3<f64>,
    /// Model cloud, object frame, with normals.
    pub model: Cloud,
    pub cloud: Arc<CloudTree>,
    /// The k = 5 planning hypotheses (p¹ = estimate).
    pub hypotheses: Hypotheses,
}

/// The model-cloud layout for `n` views: n − 1 around + 1 from above.
fn model_layout(n: u32) -> ViewLayout {
    ViewLayout {
        n_around: (n.max(2) - 1) as usize,
        ..ViewLayout::default()
    }
}

impl Scenario {
    /// Perceives `object` (name or path) in a fresh world; `views` ≥ 1 query views.
    pub fn new(object: &str, mjcf: &Path, views: usize, seed: u64) -> Result<Scenario> {
        Scenario::build(object, mjcf, Some(views), seed)
    }

    /// The same task with perfect perception: the model cloud and the true
    /// pose as the only hypothesis (no query, no belief; fast, for tests).
    pub fn truth_only(object: &str, mjcf: &Path, seed: u64) -> Result<Scenario> {
        Scenario::build(object, mjcf, None, seed)
    }

    fn build(object: &str, mjcf: &Path, views: Option<usize>, seed: u64) -> Result<Scenario> {
        if views == Some(0) {
            bail!("--views must be at least 1");
        }
        let mjcf = crate::scenes::mjcf_dir(mjcf)?;
        let spec = ObjectSpec::resolve(object, &mjcf.join("objects"))?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let p = PerceptionParams::default();
        let cam = DepthCamera::new(p.camera.clone());
        // model: the object alone at the origin (object frame = world frame)
        let alone = GraspWorld::object_only(&spec)?;
        let d0 = alone.new_data()?;
        let geoms0 = subtree_geoms(&d0, alone.object_body);
        let model = model_cloud(
            &d0,
            &cam,
            &model_layout(spec.grasp.model_views),
            &geoms0,
            &alone.initial_pose,
            &p.cloud,
            &mut rng,
        );
        // the task: robot world, object dropped at a random stable pose
        let world =
            GraspWorld::compose(&mjcf.join("grasp/robot.xml"), &spec, &Isometry3::identity())?;
        let mut data = world.new_data()?;
        let truth = world.place_random(&mut data, &mut rng)?;
        let world = GraspWorld {
            initial_pose: truth,
            ..world
        };
        data.forward()?;
        let cloud =
            Arc::new(CloudTree::new(&model.points, &model.normals).context("empty model cloud")?);
        let Some(views) = views else {
            return Ok(Scenario {
                world,
                object: spec,
                truth,
                model,
                cloud,
                hypotheses: Hypotheses::from_poses(vec![truth]),
            });
        };
        let geoms = subtree_geoms(&data, world.object_body);
        let at = Point3::from(truth.translation.vector);
        let (query, _) = query_cloud(
            &data, &cam, &p.layout, &geoms, &at, views, &p.cloud, &mut rng,
        );
        if query.is_empty() {
            bail!("the query views saw no point of the object");
        }
        let table = ModelTable::build(model.clone(), &p.fitting, seed);
        let belief = table.belief(&query, seed.wrapping_add(1));
        let est = estimate(&belief, Estimator::MeanShiftClustering, &p.estimate)
            .context("the belief is empty: no pose estimate")?;
        let particles: Vec<(Isometry3<f64>, f64)> = belief
            .particles
            .iter()
            .map(|q| (q.pose, q.weight))
            .collect();
        let hypotheses = Hypotheses::sample(&particles, &est.pose, DEFAULT_K, &mut rng)?;
        Ok(Scenario {
            world,
            object: spec,
            truth,
            model,
            cloud,
            hypotheses,
        })
    }

    /// Plans with this scenario's hypotheses.
    pub fn plan(&self, kind: CostKind, params: &PlannerParams, seed: u64) -> PlanResult {
        plan_reach_to_grasp(
            &self.world,
            &self.object,
            &self.cloud,
            &self.hypotheses,
            kind,
            params,
            seed,
        )
    }
}

pub fn run(a: PlanArgs) -> Result<()> {
    let s = Scenario::new(&a.object, &a.mjcf, a.views as usize, a.seed)?;
    let kind = if a.ig {
        CostKind::InformationGain
    } else {
        CostKind::Plain
    };
    let est = s.hypotheses.estimate();
    let e = crate::perception::pose_error(est, &s.truth);
    println!(
        "object    {} at ({:.3}, {:.3}, {:.3}); estimate error {:?}",
        s.object.name, s.truth.translation.x, s.truth.translation.y, s.truth.translation.z, e
    );
    let r = s.plan(kind, &PlannerParams::default(), a.seed);
    let st = &r.stats;
    println!("cost      {kind:?}");
    println!("status    {:?}", r.status);
    println!(
        "stats     samples {}  edges {}  collision checks {}  time {:.3} s  path length {:.3} rad  information Σ(1−J) {:.3}  waypoints {}",
        st.samples,
        st.edges,
        st.collision_checks,
        st.time,
        st.path_length,
        st.information,
        r.trajectory.len()
    );
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let png = a.out.join(format!("plan_{}_{}.png", s.object.name, a.seed));
    draw_plan(&png, &s, &r, kind)?;
    println!("wrote     {}", png.display());
    Ok(())
}

/// Wrist and fingertip paths (world, m) with J along the densified trajectory.
pub struct Paths {
    pub wrist: Vec<Point3<f64>>,
    pub tips: Vec<Vec<Point3<f64>>>,
    pub j: Vec<f64>,
}

/// FK along the densified trajectory, with J of the scenario's hypotheses.
pub fn trajectory_paths(s: &Scenario, r: &PlanResult) -> Result<Paths> {
    use super::cost::{Cost, CostParams};
    use super::observation::{ObservationModel, ObservationParams};
    use super::prm::RobotFeatures;
    let robot = GraspRobot::new(&s.world)?;
    let ranges = robot.ranges()?;
    let mut kin = robot.kinematics()?;
    let obs = ObservationModel::new(s.cloud.clone(), ObservationParams::default())?;
    let cost = Cost::new(
        CostParams::default(),
        ranges.clone(),
        Some((s.hypotheses.clone(), obs)),
    );
    let mut out = Paths {
        wrist: Vec::new(),
        tips: vec![Vec::new(); 5],
        j: Vec::new(),
    };
    for q in densify(&r.trajectory, &ranges, 0.005) {
        let Some(f) = kin.features(&q) else { continue };
        out.wrist.push(Point3::from(f.wrist.translation.vector));
        for (t, p) in out.tips.iter_mut().zip(&f.fingertips) {
            t.push(Point3::from(p.translation.vector));
        }
        out.j.push(cost.information(&f));
    }
    Ok(out)
}

/// Colour for J ∈ [j_lo, 1]: blue (J = 1, nothing to learn) → red (smallest J).
fn j_colour(j: f64, j_lo: f64) -> RGBColor {
    let t = if j_lo < 1.0 {
        ((1.0 - j) / (1.0 - j_lo)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    RGBColor((40.0 + 215.0 * t) as u8, 60, (230.0 - 200.0 * t) as u8)
}

/// Two panels, top (x–y) and side (x–z): the model cloud at each of the k
/// hypotheses, the wrist path and the five fingertip paths coloured by J.
pub fn draw_plan(path: &Path, s: &Scenario, r: &PlanResult, kind: CostKind) -> Result<()> {
    ensure_font()?;
    let paths = trajectory_paths(s, r)?;
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = format!(
        "{} — {:?} cost, {:?}, Σ(1−J) = {:.2}, path {:.2} rad",
        s.object.name, kind, r.status, r.stats.information, r.stats.path_length
    );
    let root = root.titled(&title, ("sans-serif", 24))?;
    let panels = root.split_evenly((1, 2));
    let j_lo = paths.j.iter().copied().fold(1.0, f64::min);
    // world extents: object region + robot reach towards it
    let c = s.truth.translation.vector;
    for (k, area) in panels.iter().enumerate() {
        let (label, ax) = if k == 0 {
            ("top view (x–y)", 1)
        } else {
            ("side view (x–z)", 2)
        };
        let (ylo, yhi) = if ax == 1 {
            (c.y - 0.45, c.y + 0.45)
        } else {
            (-0.05, 0.85)
        };
        let mut chart = ChartBuilder::on(area)
            .caption(label, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d((c.x - 0.75)..(c.x + 0.15), ylo..yhi)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc(if ax == 1 { "y (m)" } else { "z (m)" })
            .draw()?;
        let proj = |p: &Point3<f64>| (p.x, p[ax]);
        for (i, h) in s.hypotheses.poses.iter().enumerate() {
            let col = PALETTE[i % PALETTE.len()].mix(if i == 0 { 0.6 } else { 0.25 });
            chart
                .draw_series(
                    s.model
                        .points
                        .iter()
                        .step_by(3)
                        .map(|p| Circle::new(proj(&(h * p)), 1, col.filled())),
                )?
                .label(if i == 0 {
                    "cloud at p¹ (estimate)".to_string()
                } else {
                    format!("cloud at p{}", i + 1)
                })
                .legend(move |(x, y)| Circle::new((x, y), 4, col.filled()));
        }
        for line in std::iter::once(&paths.wrist).chain(paths.tips.iter()) {
            chart.draw_series(line.windows(2).zip(&paths.j).map(|(w, &j)| {
                PathElement::new(
                    vec![proj(&w[0]), proj(&w[1])],
                    j_colour(j, j_lo).stroke_width(2),
                )
            }))?;
        }
        if let (Some(a), Some(b)) = (paths.wrist.first(), paths.wrist.last()) {
            chart.draw_series([
                Circle::new(proj(a), 5, BLACK.filled()),
                Circle::new(proj(b), 5, RED.filled()),
            ])?;
        }
        if k == 0 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()?;
        }
    }
    root.present()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
