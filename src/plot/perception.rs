//! The picture of one perception trial: two orthographic projections (top
//! x–y, side x–z, world frame, equal axis scales) of the query, the model at
//! the estimate and at the ground truth, and the particle positions — the
//! content of the thesis's Figs. 7.6 / 7.13(b) in 2-D.

use std::path::Path;

use anyhow::Result;
use nalgebra::{Isometry3, Point3};
use plotters::prelude::*;

use crate::perception::cloud::Cloud;
use crate::perception::pipeline::Perception;
use crate::plot::style::{ensure_font, PALETTE};

/// Points drawn per cloud at most (evenly strided), to keep the PNG legible.
const MAX_DRAWN: usize = 3000;
/// Margin around the query and the true model (m).
const MARGIN: f64 = 0.04;

fn strided(points: &[Point3<f64>]) -> impl Iterator<Item = &Point3<f64>> {
    let step = points.len().div_ceil(MAX_DRAWN).max(1);
    points.iter().step_by(step)
}

/// Writes the two-panel PNG of `p` to `path`, `title` on top: `model` (the
/// model cloud, object frame) drawn at the truth and at `estimate`.
pub fn draw_perception(
    path: &Path,
    title: &str,
    model: &Cloud,
    p: &Perception,
    estimate: &Isometry3<f64>,
) -> Result<()> {
    ensure_font()?;
    let at_truth = model.transformed(&p.truth);
    let at_est = model.transformed(estimate);
    let particles: Vec<Point3<f64>> = p
        .belief
        .particles
        .iter()
        .map(|q| Point3::from(q.pose.translation.vector))
        .collect();
    // Frame on what is known to matter: the query and the truth.
    let (mut lo, mut hi) = (
        Point3::from([f64::INFINITY; 3]),
        Point3::from([-f64::INFINITY; 3]),
    );
    for q in p.query.points.iter().chain(&at_truth.points) {
        lo = lo.inf(q);
        hi = hi.sup(q);
    }
    let truth_grey = RGBColor(40, 40, 40);
    // (label, points, colour, radius px)
    let layers: [(&str, &[Point3<f64>], RGBColor, u32); 4] = [
        ("model at ground truth", &at_truth.points, truth_grey, 1),
        ("model at estimate", &at_est.points, PALETTE[1], 1),
        ("query", &p.query.points, PALETTE[0], 1),
        ("particle positions", &particles, PALETTE[5], 2),
    ];
    let root = BitMapBackend::new(path, (1200, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let panels = root.split_evenly((1, 2));
    for (panel, (ax, name)) in panels
        .iter()
        .zip([(1usize, "top view: x–y"), (2, "side view: x–z")])
    {
        // Equal scales: one half-span for both axes.
        let half = ((hi.x - lo.x).max(hi[ax] - lo[ax]) / 2.0 + MARGIN).max(0.05);
        let (cx, cy) = ((lo.x + hi.x) / 2.0, (lo[ax] + hi[ax]) / 2.0);
        let (xr, yr) = (cx - half..cx + half, cy - half..cy + half);
        let mut chart = ChartBuilder::on(panel)
            .caption(name, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(xr.clone(), yr.clone())?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc(if ax == 1 { "y (m)" } else { "z (m)" })
            .label_style(("sans-serif", 13))
            .draw()?;
        for (label, pts, colour, r) in layers {
            let inside = strided(pts)
                .map(|q| (q.x, q[ax]))
                .filter(|(x, y)| xr.contains(x) && yr.contains(y));
            chart
                .draw_series(inside.map(|c| Circle::new(c, r, colour.filled())))?
                .label(label)
                .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()?;
    }
    root.present()?;
    Ok(())
}
