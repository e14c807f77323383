//! `spamplan plan`'s picture: the planned wrist and fingertip paths over the
//! object cloud in three projections, coloured by the observation model's J.

use std::path::Path;

use anyhow::{Context as _, Result};
use nalgebra::Point3;
use plotters::prelude::*;

use crate::grasp::planning::cost::CostKind;
use crate::grasp::planning::planner::PlanResult;
use crate::grasp::planning::prm::densify;
use crate::grasp::planning::robot::GraspRobot;
use crate::grasp::scenario::Scenario;
use crate::plot::style::{ensure_font, legend_upper_left, PALETTE};

/// Wrist and fingertip paths (world, m) with J along the densified trajectory.
pub struct Paths {
    pub wrist: Vec<Point3<f64>>,
    pub tips: Vec<Vec<Point3<f64>>>,
    pub j: Vec<f64>,
}

/// FK along the densified trajectory, with J of the scenario's hypotheses.
pub fn trajectory_paths(s: &Scenario, r: &PlanResult) -> Result<Paths> {
    use crate::belief::observation::{ObservationModel, ObservationParams};
    use crate::grasp::planning::cost::{Cost, CostParams};
    use crate::grasp::planning::space::RobotFeatures;
    let robot = GraspRobot::new(&s.world)?;
    let ranges = robot.ranges()?;
    let mut kin = robot.kinematics(false)?;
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
    // everything drawn: the paths and the object at every hypothesis
    let mut drawn: Vec<Point3<f64>> = paths.wrist.clone();
    drawn.extend(paths.tips.iter().flatten().copied());
    for h in &s.hypotheses.poses {
        drawn.extend(s.model.points.iter().step_by(3).map(|p| h * p));
    }
    for (k, area) in panels.iter().enumerate() {
        let (label, ax) = if k == 0 {
            ("top view (x–y)", 1)
        } else {
            ("side view (x–z)", 2)
        };
        let (xr, yr) = view_extent(&drawn, ax);
        let mut chart = ChartBuilder::on(area)
            .caption(label, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(xr, yr)?;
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
            chart
                .draw_series([Circle::new(proj(a), 5, BLACK.filled())])?
                .label("wrist at the start")
                .legend(|(x, y)| Circle::new((x, y), 4, BLACK.filled()));
            chart
                .draw_series([Circle::new(proj(b), 5, RED.filled())])?
                .label("wrist at the grasp")
                .legend(|(x, y)| Circle::new((x, y), 4, RED.filled()));
        }
        if k == 0 {
            for (name, j) in [
                ("wrist, fingertip paths: J = 1 (nothing to learn)", 1.0),
                ("… the smallest J along the path", j_lo),
            ] {
                let col = j_colour(j, j_lo);
                chart
                    .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
                    .label(name)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x - 7, y), (x + 7, y)], col.stroke_width(2))
                    });
            }
            legend_upper_left(&mut chart)?;
        }
    }
    root.present()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Equal-scale x and `ax` ranges (m) holding every point, padded by 5 cm;
/// the side view starts at the table.
fn view_extent(points: &[Point3<f64>], ax: usize) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in points
        .iter()
        .filter(|p| p.x.is_finite() && p[ax].is_finite())
    {
        (x0, x1) = (x0.min(p.x), x1.max(p.x));
        (y0, y1) = (y0.min(p[ax]), y1.max(p[ax]));
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (-0.5, 0.5, -0.5, 0.5);
    }
    if ax == 2 {
        y0 = y0.min(0.0);
    }
    let half = 0.5 * (x1 - x0).max(y1 - y0) + 0.05;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let ylo = if ax == 2 { y0 - 0.05 } else { cy - half };
    (cx - half..cx + half, ylo..ylo + 2.0 * half)
}
