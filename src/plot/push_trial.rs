//! A picture of a push solution (cf. thesis Fig. 5.3): top and side views of
//! the polyflap outline at every node, the pushes as arrows, the goal as a
//! phantom, and a legend saying which is which.

use std::path::Path;

use anyhow::{Context as _, Result};
use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use plotters::prelude::*;

use crate::mujoco::quat_from_mj;
use crate::plot::style::{ensure_font, Chart};

use crate::push::world::PushWorld;

/// One pose of the object to draw, with the push that led to it (tip start, end).
#[derive(Debug, Clone)]
pub struct Frame {
    pub pose: Isometry3<f64>,
    pub push: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// The 8 corners of each flange box at `pose` (world frame).
fn flange_corners(world: &PushWorld, pose: &Isometry3<f64>) -> [Vec<Point3<f64>>; 2] {
    let m = &world.model;
    world.flanges.map(|g| {
        let s = &m.geom_size()[g * 3..g * 3 + 3];
        let p = &m.geom_pos()[g * 3..g * 3 + 3];
        let local = Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            quat_from_mj(&m.geom_quat()[g * 4..g * 4 + 4]),
        );
        let mut out = Vec::with_capacity(8);
        for i in 0..8 {
            let c = Point3::new(
                if i & 1 == 0 { -s[0] } else { s[0] },
                if i & 2 == 0 { -s[1] } else { s[1] },
                if i & 4 == 0 { -s[2] } else { s[2] },
            );
            out.push(pose * local * c);
        }
        out
    })
}

/// Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

const FLANGE_COLOURS: [RGBColor; 2] = [RGBColor(217, 51, 51), RGBColor(51, 89, 217)];

/// Draws `frames` (start first) and the `goal` phantom in top (x–y) and side (x–z) views.
pub fn draw_solution(
    path: &Path,
    title: &str,
    world: &PushWorld,
    frames: &[Frame],
    goal: &Isometry3<f64>,
) -> Result<()> {
    ensure_font()?;
    let root = BitMapBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 20))?;
    let panels = root.split_evenly((1, 2));
    let solution = Solution {
        world,
        frames,
        goal,
    };
    // Axes: (0,1) = top view x–y, (0,2) = side view x–z.
    for (panel, (axis, name)) in panels
        .iter()
        .zip([(1usize, "top view (x–y)"), (2, "side view (x–z)")])
    {
        solution.draw_view(panel, axis, name)?;
    }
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// What [`draw_solution`] draws.
struct Solution<'a> {
    world: &'a PushWorld,
    frames: &'a [Frame],
    goal: &'a Isometry3<f64>,
}

impl Solution<'_> {
    /// One view: x against world axis `axis` (1 = y, top view; 2 = z, side view).
    fn draw_view(
        &self,
        panel: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
        axis: usize,
        name: &str,
    ) -> Result<()> {
        let world = self.world;
        let (x0, x1, y0, y1) = self.extent(axis);
        // Equal scale on both axes.
        let span = (x1 - x0).max(y1 - y0) * 1.1 + 0.02;
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let yr = if axis == 2 {
            (world.table_top - 0.01)..(world.table_top - 0.01 + span * 0.9)
        } else {
            (cy - span / 2.0)..(cy + span / 2.0)
        };
        let mut chart = ChartBuilder::on(panel)
            .caption(name, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d((cx - span / 2.0)..(cx + span / 2.0), yr)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("x (m)")
            .y_desc(if axis == 1 { "y (m)" } else { "z (m)" })
            .label_style(("sans-serif", 12))
            .draw()?;
        if axis == 2 {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(cx - span, world.table_top), (cx + span, world.table_top)],
                RGBColor(120, 90, 60).stroke_width(2),
            )))?;
        }
        self.draw_frames(&mut chart, axis)?;
        self.draw_goal(&mut chart, axis)?;
        if axis == 1 {
            legend(&mut chart)?;
        }
        Ok(())
    }

    /// Bounds `(x0, x1, y0, y1)` of every flange corner and push in the view.
    fn extent(&self, axis: usize) -> (f64, f64, f64, f64) {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        let poses = self.frames.iter().map(|f| f.pose);
        for f in poses.chain(std::iter::once(*self.goal)) {
            for c in flange_corners(self.world, &f).iter().flatten() {
                xs.push(c.x);
                ys.push(c[axis]);
            }
        }
        for f in self.frames {
            if let Some((a, b)) = f.push {
                xs.extend([a.x, b.x]);
                ys.extend([a[axis], b[axis]]);
            }
        }
        let (x0, x1) = bounds(&xs);
        let (y0, y1) = bounds(&ys);
        (x0, x1, y0, y1)
    }

    /// Each frame's flanges, fainter the earlier, and the push that led to it.
    fn draw_frames(&self, chart: &mut Chart, axis: usize) -> Result<()> {
        let n = self.frames.len().max(1);
        for (i, f) in self.frames.iter().enumerate() {
            let alpha = 0.25 + 0.75 * (i + 1) as f64 / n as f64;
            for (k, corners) in flange_corners(self.world, &f.pose).iter().enumerate() {
                let poly = hull(corners.iter().map(|c| (c.x, c[axis])).collect());
                let col = FLANGE_COLOURS[k];
                chart.draw_series(std::iter::once(Polygon::new(
                    poly.clone(),
                    col.mix(alpha * 0.35).filled(),
                )))?;
                let mut ring = poly;
                if let Some(&p0) = ring.first() {
                    ring.push(p0);
                }
                chart.draw_series(std::iter::once(PathElement::new(
                    ring,
                    col.mix(alpha).stroke_width(1),
                )))?;
            }
            if let Some((a, b)) = f.push {
                arrow(chart, (a.x, a[axis]), (b.x, b[axis]), RGBColor(0, 140, 90))?;
            }
        }
        Ok(())
    }

    /// The goal phantom and the start and goal labels.
    fn draw_goal(&self, chart: &mut Chart, axis: usize) -> Result<()> {
        // The goal phantom: outline only, dashed look by a light grey stroke.
        for corners in flange_corners(self.world, self.goal).iter() {
            let mut ring = hull(corners.iter().map(|c| (c.x, c[axis])).collect());
            if let Some(&p0) = ring.first() {
                ring.push(p0);
            }
            chart.draw_series(std::iter::once(PathElement::new(
                ring,
                BLACK.mix(0.6).stroke_width(2),
            )))?;
        }
        if let Some(f0) = self.frames.first() {
            let p = f0.pose.translation.vector;
            chart.draw_series(std::iter::once(Text::new(
                "start",
                (p.x, p[axis]),
                ("sans-serif", 13),
            )))?;
        }
        let g = self.goal.translation.vector;
        chart.draw_series(std::iter::once(Text::new(
            "goal",
            (g.x, g[axis]),
            ("sans-serif", 13),
        )))?;
        Ok(())
    }
}

/// What the colours mean, in the top view's corner: an empty series per entry.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> Result<()> {
    let none = || std::iter::empty::<Circle<(f64, f64), i32>>();
    for (k, name) in ["flange 1", "flange 2"].into_iter().enumerate() {
        let col = FLANGE_COLOURS[k];
        chart
            .draw_series(none())?
            .label(format!("{name} at each node (fainter = earlier)"))
            .legend(move |(x, y)| {
                Rectangle::new([(x - 7, y - 4), (x + 7, y + 4)], col.mix(0.5).filled())
            });
    }
    let push = RGBColor(0, 140, 90);
    chart
        .draw_series(none())?
        .label("push (fingertip path)")
        .legend(move |(x, y)| PathElement::new(vec![(x - 7, y), (x + 7, y)], push.stroke_width(2)));
    chart
        .draw_series(none())?
        .label("goal pose")
        .legend(|(x, y)| {
            PathElement::new(vec![(x - 7, y), (x + 7, y)], BLACK.mix(0.6).stroke_width(2))
        });
    crate::plot::style::legend_upper_left(chart)
}

fn bounds(v: &[f64]) -> (f64, f64) {
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

fn arrow<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    a: (f64, f64),
    b: (f64, f64),
    colour: RGBColor,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![a, b],
            colour.stroke_width(2),
        )))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt();
    if len > 1e-9 {
        let (ux, uy) = (dx / len, dy / len);
        let h = (len * 0.25).min(0.015);
        let left = (b.0 - h * (ux - 0.5 * uy), b.1 - h * (uy + 0.5 * ux));
        let right = (b.0 - h * (ux + 0.5 * uy), b.1 - h * (uy - 0.5 * ux));
        chart
            .draw_series(std::iter::once(Polygon::new(
                vec![b, left, right],
                colour.filled(),
            )))
            .map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::hull;

    #[test]
    fn hull_of_a_square_with_an_inner_point() {
        let h = hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
    }
}
