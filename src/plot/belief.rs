//! Per-iteration picture of `spamplan grasp`: the belief before and after
//! one contact update (cf. thesis Figs. 7.13–7.15), top (x–y) and side (x–z)
//! views around the object.

use std::path::Path;

use anyhow::{Context as _, Result};
use nalgebra::{Isometry3, Point3};
use plotters::prelude::*;

use crate::grasp::scenario::Scenario;
use crate::grasp::strategy::BeliefSnapshot;
use crate::plot::style::{ensure_font, legend_upper_left, Chart};

/// Draws `snap` to `path` (PNG) with `title`.
pub fn draw_update(path: &Path, title: &str, s: &Scenario, snap: &BeliefSnapshot) -> Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1400, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let panels = root.split_evenly((1, 2));
    for (k, area) in panels.iter().enumerate() {
        draw_view(area, k, s, snap)?;
    }
    root.present()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// Panel `k`: the top view (x–y) for 0, the side view (x–z) otherwise,
/// 0.4 m wide around the true pose.
fn draw_view(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    k: usize,
    s: &Scenario,
    snap: &BeliefSnapshot,
) -> Result<()> {
    let c = snap.truth.translation.vector;
    let half = 0.2;
    let ax = if k == 0 { 1 } else { 2 };
    let (ylo, yhi) = if ax == 1 {
        (c.y - half, c.y + half)
    } else {
        (c.z - 0.05, c.z + 2.0 * half - 0.05)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(
            if k == 0 {
                "top view (x–y)"
            } else {
                "side view (x–z)"
            },
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d((c.x - half)..(c.x + half), ylo..yhi)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc(if ax == 1 { "y (m)" } else { "z (m)" })
        .draw()?;
    draw_clouds(&mut chart, ax, s, snap)?;
    draw_particles_and_tips(&mut chart, ax, snap)?;
    if k == 0 {
        legend_upper_left(&mut chart)?;
    }
    Ok(())
}

/// The object's cloud (every fourth point) at the true pose and at the
/// estimates before and after the update, x against world axis `ax`.
fn draw_clouds(chart: &mut Chart, ax: usize, s: &Scenario, snap: &BeliefSnapshot) -> Result<()> {
    let cloud_at = |p: &Isometry3<f64>| -> Vec<Point3<f64>> {
        s.model.points.iter().step_by(4).map(|q| p * q).collect()
    };
    let proj = move |p: &Point3<f64>| (p.x, p[ax]);
    let layers: [(&str, Isometry3<f64>, RGBAColor); 3] = [
        ("ground truth", snap.truth, BLACK.mix(0.35)),
        (
            "estimate before",
            snap.estimate_before,
            RGBColor(230, 120, 20).mix(0.5),
        ),
        (
            "estimate after",
            snap.estimate_after,
            RGBColor(30, 90, 220).mix(0.5),
        ),
    ];
    for (label, pose, col) in layers {
        chart
            .draw_series(
                cloud_at(&pose)
                    .iter()
                    .map(|p| Circle::new(proj(p), 1, col.filled())),
            )?
            .label(label)
            .legend(move |(x, y)| Circle::new((x, y), 4, col.filled()));
    }
    Ok(())
}

/// The particles' positions before and after the update and the fingertips
/// (red: contact read, green: none).
fn draw_particles_and_tips(chart: &mut Chart, ax: usize, snap: &BeliefSnapshot) -> Result<()> {
    let proj = move |p: &Point3<f64>| (p.x, p[ax]);
    // particle positions before (grey) and after (blue)
    for (label, poses, col) in [
        (
            "particles before",
            &snap.before,
            RGBColor(120, 120, 120).mix(0.6),
        ),
        (
            "particles after",
            &snap.after,
            RGBColor(20, 60, 200).mix(0.8),
        ),
    ] {
        chart
            .draw_series(poses.iter().map(|p| {
                let o = Point3::from(p.translation.vector);
                Cross::new(proj(&o), 3, col.stroke_width(1))
            }))?
            .label(label)
            .legend(move |(x, y)| Cross::new((x, y), 4, col.stroke_width(2)));
    }
    // fingertips: red = read contact, green = no contact
    for (label, read, col) in [
        ("fingertip, contact read", true, RED),
        ("fingertip, no contact", false, RGBColor(0, 150, 0)),
    ] {
        let tips: Vec<_> = snap
            .tips
            .iter()
            .zip(&snap.contact)
            .filter(|&(_, &c)| c == read)
            .map(|(t, _)| Circle::new(proj(&Point3::from(t.translation.vector)), 6, col.filled()))
            .collect();
        if !tips.is_empty() {
            chart
                .draw_series(tips)?
                .label(label)
                .legend(move |(x, y)| Circle::new((x, y), 5, col.filled()));
        }
    }
    Ok(())
}
