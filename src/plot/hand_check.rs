//! `spamplan object check`'s picture: the object at the central placement
//! and the hand at the target grasp in three projections. Each robot link
//! is drawn as the outline of the planner's bound (Alg. 6–8), filled by its
//! clearance with the hand open at the target wrist pose: red inside the
//! object beyond ρ_term, orange closer than ρ, blue clear. The outlines of
//! the links with the fingers at the grasp's joints are drawn over them.

use std::path::Path;

use anyhow::{Context as _, Result};
use nalgebra::Point3;
use plotters::prelude::*;

use crate::grasp::check::{HandScene, ObjectCheck};
use crate::plot::style::{ensure_font, PALETTE};

/// Margin (m) around the object's box that each panel shows.
const MARGIN_M: f64 = 0.12;

/// The convex hull (counter-clockwise, Andrew's monotone chain) of `pts`.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(2 * pts.len());
    for pass in [pts.clone(), pts.iter().rev().copied().collect()] {
        let start = out.len();
        for p in pass {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], p) <= 0.0
            {
                out.pop();
            }
            out.push(p);
        }
        out.pop();
    }
    out
}

/// Fill colour of a link with clearance `c` (m) against the check's radii.
fn clearance_colour(c: f64, check: &ObjectCheck) -> RGBAColor {
    if c < check.terminal_radius {
        RED.mix(0.55)
    } else if c < check.safety_radius {
        PALETTE[1].mix(0.55)
    } else {
        PALETTE[0].mix(0.25)
    }
}

/// Draws `check`'s hand scene to `path` (PNG); Ok(false) when the check has
/// none (the grasp is unreachable at the central placement).
pub fn draw_hand_check(path: &Path, check: &ObjectCheck) -> Result<bool> {
    let Some(scene) = &check.scene else {
        return Ok(false);
    };
    ensure_font()?;
    let root = BitMapBackend::new(path, (1500, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = format!(
        "{}: the hand at the target grasp (fill: clearance with the hand open; red < {:.0} mm, orange < {:.0} mm; green outline: the fingers closed to the grasp's joints)",
        check.name,
        check.terminal_radius * 1e3,
        check.safety_radius * 1e3
    );
    let root = root.titled(&title, ("sans-serif", 18))?;
    let panels = root.split_evenly((1, 3));
    for (area, (label, a, b)) in panels.iter().zip([
        ("top view (x–y)", 0, 1),
        ("front view (x–z)", 0, 2),
        ("side view (y–z)", 1, 2),
    ]) {
        draw_panel(area, scene, check, label, (a, b))?;
    }
    root.present()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(true)
}

/// The object's box grown by [`MARGIN_M`] (world, per axis).
fn view_box(scene: &HandScene) -> [(f64, f64); 3] {
    std::array::from_fn(|k| {
        let (lo, hi) = scene
            .object
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                (l.min(p[k]), h.max(p[k]))
            });
        (lo - MARGIN_M, hi + MARGIN_M)
    })
}

fn draw_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    scene: &HandScene,
    check: &ObjectCheck,
    label: &str,
    (a, b): (usize, usize),
) -> Result<()> {
    let bx = view_box(scene);
    let ((xlo, xhi), (ylo, yhi)) = (bx[a], bx[b]);
    // equal scale on both axes: widen the shorter range
    let half = 0.5 * (xhi - xlo).max(yhi - ylo);
    let (cx, cy) = (0.5 * (xlo + xhi), 0.5 * (ylo + yhi));
    let mut chart = ChartBuilder::on(area)
        .caption(label, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(50)
        .build_cartesian_2d((cx - half)..(cx + half), (cy - half)..(cy + half))?;
    let axis = ["x (m)", "y (m)", "z (m)"];
    chart
        .configure_mesh()
        .x_desc(axis[a])
        .y_desc(axis[b])
        .draw()?;
    let proj = |p: &Point3<f64>| (p[a], p[b]);
    chart.draw_series(
        scene
            .object
            .iter()
            .map(|p| Circle::new(proj(p), 1, BLACK.mix(0.35).filled())),
    )?;
    // links near the object only (a projection would bring in the far arm)
    let near = |corners: &[Point3<f64>]| {
        corners
            .iter()
            .any(|p| (0..3).all(|k| p[k] > bx[k].0 && p[k] < bx[k].1))
    };
    for (c, corners) in scene.open.iter().filter(|(_, c)| near(c)) {
        let h = hull(corners.iter().map(proj).collect());
        if h.len() >= 3 {
            chart.draw_series([Polygon::new(
                h,
                clearance_colour(c.clearance, check).filled(),
            )])?;
        }
    }
    // the links the closing moves, where they end
    for (closed, (_, open)) in scene.closed.iter().zip(&scene.open) {
        let moved = closed.iter().zip(open).any(|(p, q)| (p - q).norm() > 1e-6);
        let mut h = hull(closed.iter().map(proj).collect());
        if moved && near(closed) && h.len() >= 3 {
            h.push(h[0]);
            chart.draw_series([PathElement::new(h, PALETTE[2].stroke_width(2))])?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::hull;

    #[test]
    fn the_hull_of_a_square_and_its_centre_is_the_square() {
        let h = hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (0.5, 0.5),
            (1.0, 1.0),
            (0.0, 1.0),
        ]);
        assert_eq!(h, vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]);
    }
}
