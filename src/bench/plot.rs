//! PNG charts (plotters, bitmap backend). Text is drawn with a TrueType font
//! found on the system (Debian: fonts-dejavu-core), registered once.

use std::path::Path;
use std::sync::OnceLock;

use anyhow::{anyhow, Context as _, Result};
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use super::physics::PhysicsRow;

const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

static FONT: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers "sans-serif" with plotters; errs with what to install if no font is found.
pub fn ensure_font() -> Result<()> {
    FONT.get_or_init(|| {
        let path = std::env::var("SPAMPLAN_FONT")
            .ok()
            .into_iter()
            .chain(FONT_CANDIDATES.iter().map(|s| s.to_string()))
            .find(|p| Path::new(p).is_file())
            .ok_or_else(|| "no TrueType font found for the charts; apt-get install -y fonts-dejavu-core (or set SPAMPLAN_FONT)".to_string())?;
        let bytes = std::fs::read(&path).map_err(|e| format!("cannot read font {path}: {e}"))?;
        // plotters keeps fonts for the life of the process.
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| format!("font {path} is not a usable TrueType font"))?;
        Ok(())
    })
    .clone()
    .map_err(|e| anyhow!(e))
}

/// Colour-blind-safe palette (Okabe–Ito).
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
];

/// Grouped bars: per scene, ours and mujoco-testspeed's steps/s at each thread count.
pub fn physics_chart(path: &Path, rows: &[PhysicsRow]) -> Result<()> {
    ensure_font()?;
    let mut scenes: Vec<&str> = rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    let mut threads: Vec<usize> = rows.iter().map(|r| r.threads).collect();
    threads.sort_unstable();
    threads.dedup();
    // Series: (label, threads, ours?)
    let mut series = Vec::new();
    for &t in &threads {
        series.push((format!("spamplan, {t} thread(s)"), t, true));
        if rows
            .iter()
            .any(|r| r.threads == t && r.testspeed_steps_per_s.is_some())
        {
            series.push((format!("mujoco-testspeed, {t} thread(s)"), t, false));
        }
    }
    let value = |scene: &str, t: usize, ours: bool| -> Option<f64> {
        let r = rows.iter().find(|r| r.scene == scene && r.threads == t)?;
        if ours {
            Some(r.steps_per_s)
        } else {
            r.testspeed_steps_per_s
        }
    };
    let ymax = rows
        .iter()
        .flat_map(|r| [Some(r.steps_per_s), r.testspeed_steps_per_s])
        .flatten()
        .fold(1.0f64, f64::max)
        * 1.2
        / 1000.0;

    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let n = scenes.len();
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Simulated steps per second (MuJoCo 2.2.2)",
            ("sans-serif", 24),
        )
        .margin(16)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..n as f64, 0.0..ymax)?;
    let labels = scenes.clone();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n.max(1) * 2 + 1)
        .x_label_formatter(&|x| {
            let i = x.floor() as usize;
            if (x - i as f64 - 0.5).abs() < 0.26 && i < labels.len() {
                labels[i].to_string()
            } else {
                String::new()
            }
        })
        .y_desc("thousand steps / s")
        .label_style(("sans-serif", 15))
        .draw()?;
    let k = series.len().max(1) as f64;
    let width = 0.8 / k;
    for (si, (label, t, ours)) in series.iter().enumerate() {
        let color = PALETTE[si % PALETTE.len()];
        let bars: Vec<_> = scenes
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                let v = value(s, *t, *ours)? / 1000.0;
                let x0 = i as f64 + 0.1 + si as f64 * width;
                Some(Rectangle::new(
                    [(x0, 0.0), (x0 + width * 0.92, v)],
                    color.filled(),
                ))
            })
            .collect();
        chart
            .draw_series(bars)?
            .label(label.clone())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    root.present()
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
