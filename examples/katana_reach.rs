//! Scans where the Katana's IK succeeds (thesis §5.4.1: the arm's "limited
//! envelope"): for tip heights 0.005–0.10 m, over distance r from the base
//! axis and azimuth, prints the share of solved points and the worst finger
//! axis z (−1 = straight down). Used to choose `katana::Envelope::default()`.
//!
//! `cargo run --release --example katana_reach [mjcf/push/katana_polyflap.xml]`

use std::sync::Arc;
use std::time::Instant;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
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
        "scan: mean IK time from home {:.1} us",
        1e6 * time / solves as f64
    );
    timings(&arm, &mut scratch);
    Ok(())
}

/// Solve rate and time per solve for random points in the default envelope
/// (fixed seed), from home and from a solution 5 mm away (a line step); and the
/// cost of one approach check.
fn timings(arm: &Katana, scratch: &mut Data) {
    let env = arm.envelope;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 2000;
    let (mut ok_home, mut ok_near, mut free) = (0, 0, 0);
    let (mut t_home, mut t_near, mut t_free) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        let r = rng.gen_range(env.r_min..=env.r_max);
        let az = rng.gen_range(-env.half_angle..=env.half_angle);
        let z = rng.gen_range(env.z_min..=env.z_max);
        let p = arm.base() + Vector3::new(r * az.cos(), r * az.sin(), z);
        let t = Instant::now();
        let q = arm.solve_ik(scratch, &p, &arm.home());
        t_home += t.elapsed().as_secs_f64();
        let Some(q) = q else { continue };
        ok_home += 1;
        let step = Vector3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), 0.0);
        let p2 = p + step.normalize() * 0.005;
        let t = Instant::now();
        let q2 = arm.solve_ik(scratch, &p2, &q);
        t_near += t.elapsed().as_secs_f64();
        ok_near += q2.is_some() as usize;
        let t = Instant::now();
        free += arm.approach_is_free(scratch, &q).unwrap_or(false) as usize;
        t_free += t.elapsed().as_secs_f64();
    }
    println!(
        "random envelope points: {ok_home}/{n} solved from home ({:.1} us each), \
         {ok_near}/{ok_home} 5 mm steps solved from the previous answer ({:.1} us each)",
        1e6 * t_home / n as f64,
        1e6 * t_near / ok_home.max(1) as f64
    );
    println!(
        "approach check: {free}/{ok_home} free with the polyflap at the origin ({:.0} us each)",
        1e6 * t_free / ok_home.max(1) as f64
    );
}
