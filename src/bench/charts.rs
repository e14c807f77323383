//! The benchmark's charts (plotters, bitmap backend): mean ± band panels for
//! the push and grasp suites.

use std::path::Path;

use anyhow::{Context as _, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::plot::style::{ensure_font, Chart, PALETTE};

/// One line of a band chart: `(x, mean, low, high)` points, sorted by x.
#[derive(Debug, Clone)]
pub struct BandSeries {
    pub label: String,
    pub points: Vec<(f64, f64, f64, f64)>,
    /// Index into [`PALETTE`] (None: the series' position in its panel), so
    /// one strategy keeps its colour across panels that show different subsets.
    pub color: Option<usize>,
}

/// One panel of a multi-panel figure.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<BandSeries>,
    /// Fixed y range (e.g. 0..1 for rates); None: fitted to the data.
    pub y_range: Option<(f64, f64)>,
}

/// Side-by-side panels, each with one mean line per series and a shaded
/// spread band (low..high) — the shape of the thesis's Figs. 5.1, 5.2, 7.9–7.12.
pub fn band_panels(path: &Path, title: &str, panels: &[Panel]) -> Result<()> {
    band_grid(path, title, panels, panels.len().max(1))
}

/// [`band_panels`] laid out on a grid of `cols` columns.
pub fn band_grid(path: &Path, title: &str, panels: &[Panel], cols: usize) -> Result<()> {
    ensure_font()?;
    let cols = cols.clamp(1, panels.len().max(1));
    let rows = panels.len().max(1).div_ceil(cols);
    let root =
        BitMapBackend::new(path, (560 * cols as u32, 30 + 450 * rows as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let areas = root.split_evenly((rows, cols));
    for (area, panel) in areas.iter().zip(panels) {
        draw_panel(area, panel)?;
    }
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

/// One panel: axes fitted to its series (or its fixed y range), the series
/// and the legend.
fn draw_panel(area: &DrawingArea<BitMapBackend, Shift>, panel: &Panel) -> Result<()> {
    let (x0, x1, y0, y1) = panel_range(panel);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    // whole-number x values (views, budgets, node indices, cm) get whole-number
    // tick labels ("3", not "3.0"); a tick between them keeps its decimal
    let whole_x = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter())
        .all(|p| p.0.fract() == 0.0);
    let x_tick = |x: &f64| {
        if x.fract() == 0.0 {
            format!("{x:.0}")
        } else {
            format!("{x:.1}")
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 13));
    if whole_x {
        mesh.x_label_formatter(&x_tick);
    }
    mesh.draw()?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = PALETTE[s.color.unwrap_or(i) % PALETTE.len()];
        let width = 2 + covered(&panel.series, i).min(3) as u32;
        draw_band_series(&mut chart, s, color, width)?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// The panel's x range and y range `(x0, x1, y0, y1)`: the data's, padded in y.
fn panel_range(panel: &Panel) -> (f64, f64, f64, f64) {
    let pts = panel.series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, m, lo, hi) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(lo.min(m));
        y1 = y1.max(hi.max(m));
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if (x1 - x0).abs() < 1e-12 {
        x1 = x0 + 1.0;
    }
    // A flat panel (every value equal) gets a range around its value.
    let pad = if y1 - y0 > 1e-12 * y1.abs().max(1e-300) {
        (y1 - y0) * 0.08
    } else {
        (y1.abs() * 0.5).max(1e-6)
    };
    let (y0, y1) = panel.y_range.unwrap_or((y0 - pad, y1 + pad));
    (x0, x1, y0, y1)
}

/// How many later series lie on series `i` (equal values at half its points
/// or more): it is drawn wider, so it stays visible as an outline around them.
fn covered(series: &[BandSeries], i: usize) -> usize {
    let s = &series[i];
    series[i + 1..series.len()]
        .iter()
        .filter(|t| {
            let shared = s
                .points
                .iter()
                .filter(|p| {
                    t.points.iter().any(|q| {
                        (p.0 - q.0).abs() <= 1e-9 * p.0.abs().max(1.0)
                            && (p.1 - q.1).abs() <= 1e-9 * p.1.abs().max(1e-12)
                    })
                })
                .count();
            2 * shared >= s.points.len() && shared > 0
        })
        .count()
}

/// One series: its band (or error bars for a single point), mean line with
/// legend entry, and point markers.
fn draw_band_series(chart: &mut Chart, s: &BandSeries, color: RGBColor, width: u32) -> Result<()> {
    if s.points.len() > 1 {
        let mut band: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0, p.3)).collect();
        band.extend(s.points.iter().rev().map(|p| (p.0, p.2)));
        chart.draw_series(std::iter::once(Polygon::new(
            band,
            color.mix(0.18).filled(),
        )))?;
    } else {
        chart.draw_series(
            s.points
                .iter()
                .map(|p| PathElement::new(vec![(p.0, p.2), (p.0, p.3)], color.stroke_width(2))),
        )?;
    }
    chart
        .draw_series(LineSeries::new(
            s.points.iter().map(|p| (p.0, p.1)),
            color.stroke_width(width),
        ))?
        .label(s.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], color.stroke_width(2)));
    chart.draw_series(
        s.points
            .iter()
            .map(|p| Circle::new((p.0, p.1), width + 1, color.filled())),
    )?;
    Ok(())
}

/// Mean and a spread band (mean ± one standard deviation, clipped to the data range).
pub fn mean_band(values: &[f64]) -> Option<(f64, f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let (min, max) = values
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let sd = var.sqrt();
    Some((mean, (mean - sd).max(min), (mean + sd).min(max)))
}
