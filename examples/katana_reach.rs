//! Scans where the Katana's IK succeeds (thesis §5.4.1: the arm's "limited
//! envelope"): for tip heights 0.005–0.10 m, over distance r from the base
//! axis and azimuth, prints the share of solved points and the worst finger
//! axis z (−1 = straight down). Used to choose `katana::Envelope::default()`.
//!
//! `cargo run --release --example katana_reach [mjcf/push/katana_polyflap.xml]`

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;
use spamplan::mujoco::{Data, Model};
use spamplan::push::{Katana, Pusher};

fn main() -> anyhow::Result<()> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "mjcf/push/katana_polyflap.xml".into());
    let model = Arc::new(Model::from_file(&path)?);
    let arm = Katana::new(&model)?;
    let mut scratch = Data::new(model.clone())?;
    let heights = [0.005, 0.02, 0.05, 0.075, 0.10];
    let azimuths: Vec<f64> = (0..=12).map(|i| -1.2 + 0.2 * i as f64).collect();
    let (mut solves, mut time) = (0usize, 0.0f64);
    println!("rows: r (m); columns: tip height {heights:?} m;");
    println!(
        "cell: azimuths solved of {} in -1.2..1.2 rad (worst finger axis z)",
        azimuths.len()
    );
    for ri in 0..=25 {
        let r = 0.10 + 0.02 * ri as f64;
        let mut line = format!("r={r:.2} ");
        for &z in &heights {
            let (mut ok, mut worst) = (0, -1.0f64);
            for &az in &azimuths {
                let p = arm.base() + Vector3::new(r * az.cos(), r * az.sin(), z);
                let t = Instant::now();
                let q = arm.solve_ik(&mut scratch, &p, &arm.home());
                time += t.elapsed().as_secs_f64();
                solves += 1;
                if q.is_some() {
                    ok += 1;
                    worst = worst.max(arm.finger_axis(&scratch).z);
                }
            }
            line += &format!(" {ok:2}({worst:+.2})");
        }
        println!("{line}");
    }
    println!(
        "mean IK time from home: {:.1} us",
        1e6 * time / solves as f64
    );
    Ok(())
}
