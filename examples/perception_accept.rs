//! Acceptance of the perception pipeline on the four grasp
//! objects in the robot world: prints markdown tables.
//!
//! `cargo run --release --example perception_accept [trials] [objects] [extra_jug_seeds]`
//! (defaults: 20 seeded trials per object and k ∈ {1, 3, 5, 7}; all four
//! objects, comma-separated; 80 extra 1-view jug trials from a 15° ring for
//! the handle study).
//! One placement per seed is shared by the four k, so the k are compared on
//! the same poses. Both estimators run on the same belief. Per-trial CSV rows
//! go to stderr (progress).

use std::collections::BTreeMap;

use spamplan::perception::truth::{symmetric_pose_error, yaw_mass_off};
use spamplan::perception::*;
use spamplan::world::scenes::mjcf_dir;
use spamplan::world::ObjectSpec;

const KS: [usize; 4] = [1, 3, 5, 7];
/// Seed of every object model (the model scan's depth noise, the pair table).
const MODEL_SEED: u64 = 2016;
/// Share of the weight a yaw mode needs to count (the belief proper; a
/// uniform spread puts 8 % in each 30° window, so counting particles rather
/// than weight would call pure noise multi-modal).
const MODE_SHARE: f64 = 0.10;
/// Particles more than this off the true yaw are "on a wrong yaw" (degrees).
const YAW_TOL: f64 = 30.0;

/// One trial's numbers.
#[derive(Clone)]
struct Row {
    coverage: f64,
    /// Coverage at 2 voxels = 1 cm, the radius before it was cut to one voxel
    /// (it saturated from 3 views).
    coverage_2vox: f64,
    lin_mm: f64,
    rot_deg: f64,
    rot_sym_deg: f64,
    ms_lin_mm: f64,
    ms_rot_deg: f64,
    spread_mm: f64,
    spread_deg: f64,
    spread_sym_deg: f64,
    handle_hidden: Option<bool>,
    /// Weighted yaw modes (see `truth::yaw_modes`).
    modes: usize,
    /// Belief weight more than YAW_TOL off the true yaw.
    yaw_off: f64,
    ray_ms: f64,
    belief_ms: f64,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn mean(v: impl IntoIterator<Item = f64>) -> f64 {
    let (s, n) = v
        .into_iter()
        .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    s / n.max(1) as f64
}

/// Camera elevation of the handle study (degrees). From the default 40° ring
/// the jug's handle is never hidden: its top bar (z 0.142–0.158 m) shows over
/// the far rim (z 0.17 m) in ~10 points even from the opposite side. At 15° the
/// opposite views of the old camera (0.6 m) hid it completely, as in the
/// thesis's Fig. 7.13 (15 of 160 trials); from the sensor model's 1 m they
/// do not (0 of 160 in results/perception_accept.md), so the hidden-handle
/// row is empty until the study's views are chosen again.
const HANDLE_STUDY_ELEVATION: f64 = 15.0;

fn trial(
    placed: &Placed,
    model: &ObjectModel,
    k: usize,
    params: &PerceptionParams,
) -> anyhow::Result<Row> {
    let p = observe(placed, model, k, params)?;
    let e = p.estimate(model, Estimator::MeanShiftClustering)?;
    let ms = estimate(&p.belief, Estimator::MeanShift, &params.estimate).expect("non-empty belief");
    let ems = symmetric_pose_error(&ms.pose, &p.truth, model.symmetry.as_ref());
    Ok(Row {
        coverage: p.coverage,
        coverage_2vox: coverage(&model.model, &p.query, &p.truth, 2.0 * params.cloud.voxel),
        lin_mm: e.error.trans * 1e3,
        rot_deg: e.error.rot_deg,
        rot_sym_deg: e.error_sym.rot_deg,
        ms_lin_mm: ems.trans * 1e3,
        ms_rot_deg: ems.rot_deg,
        spread_mm: e.spread.position_std * 1e3,
        spread_deg: e.spread.mean_angle_deg,
        spread_sym_deg: e.spread_angle_sym_deg,
        handle_hidden: p.handle_hidden(),
        modes: p.yaw_modes(true, MODE_SHARE).len(),
        yaw_off: yaw_mass_off(&p.belief, &p.truth, YAW_TOL),
        ray_ms: p.ray_ms_per_view(),
        belief_ms: p.timings.belief_ms,
    })
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let trials: u64 = args.get(1).map_or(Ok(20), |s| s.parse())?;
    let mjcf = mjcf_dir("mjcf".as_ref())?;
    let dir = mjcf.join("objects");
    let objects: Vec<String> = match args.get(2) {
        Some(s) => s.split(',').map(String::from).collect(),
        None => ObjectSpec::available(&dir)?,
    };
    let extra_jug: u64 = args.get(3).map_or(Ok(80), |s| s.parse())?;
    let params = PerceptionParams::default();
    let mut rows: BTreeMap<(String, usize), Vec<Row>> = BTreeMap::new();
    let mut loads = Vec::new();
    eprintln!("object,seed,k,coverage,lin_mm,rot_deg,rot_sym_deg,ms_rot_deg,spread_mm,spread_deg,handle_hidden,modes");
    for name in &objects {
        let spec = ObjectSpec::resolve(name, &dir)?;
        let model = ObjectModel::build(spec, &mjcf, params.clone(), MODEL_SEED)?;
        for seed in 0..trials {
            let placed = place(&model, seed)?;
            if seed == 0 {
                // Item 10a: settles, and every one of the 7 views sees it.
                let all: Vec<usize> = (0..params.layout.len()).collect();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
                let (views, ms) = placed.capture(&model, &params, &all, &mut rng)?;
                let (h, tilt) = placed.world.object_height_tilt(&placed.data)?;
                loads.push((
                    name.clone(),
                    model.views,
                    model.model.len(),
                    model.build_ms,
                    h,
                    tilt.to_degrees(),
                    views.iter().map(|v| v.points.len()).collect::<Vec<_>>(),
                    mean(ms),
                ));
            }
            for k in KS {
                let r = trial(&placed, &model, k, &params)?;
                eprintln!(
                    "{name},{seed},{k},{:.3},{:.1},{:.2},{:.2},{:.2},{:.1},{:.1},{:?},{}",
                    r.coverage,
                    r.lin_mm,
                    r.rot_deg,
                    r.rot_sym_deg,
                    r.ms_rot_deg,
                    r.spread_mm,
                    r.spread_deg,
                    r.handle_hidden,
                    r.modes
                );
                rows.entry((name.clone(), k)).or_default().push(r);
            }
        }
    }
    // Extra 1-view jug trials: the handle is hidden in only some single views.
    let mut handle_rows: Vec<Row> = rows
        .iter()
        .filter(|((n, _), _)| n == "jug")
        .flat_map(|(_, v)| v.iter().cloned())
        .collect();
    if objects.iter().any(|n| n == "jug") && extra_jug > 0 {
        let spec = ObjectSpec::resolve("jug", &dir)?;
        // The usual model (7 views at 40°); only the query cameras are lower.
        let model = ObjectModel::build(spec, &mjcf, params.clone(), MODEL_SEED)?;
        let mut low = params.clone();
        low.layout.elevation_deg = HANDLE_STUDY_ELEVATION;
        for seed in 1000..1000 + extra_jug {
            let placed = place(&model, seed)?;
            let r = trial(&placed, &model, 1, &low)?;
            eprintln!(
                "jug,{seed},1,{:.3},{:.1},{:.2},{:.2},{:.2},{:.1},{:.1},{:?},{}",
                r.coverage,
                r.lin_mm,
                r.rot_deg,
                r.rot_sym_deg,
                r.ms_rot_deg,
                r.spread_mm,
                r.spread_deg,
                r.handle_hidden,
                r.modes
            );
            handle_rows.push(r);
        }
    }

    println!("## Objects: model, settling, the 7 views (seed 0)\n");
    println!("| object | model views | model points | model build ms | settled z mm | tilt ° | raw points per view (0–6) | ray ms/view |");
    println!("|---|---|---|---|---|---|---|---|");
    for (n, mv, mp, bms, h, tilt, pts, rms) in &loads {
        let p: Vec<String> = pts.iter().map(|x| x.to_string()).collect();
        println!(
            "| {n} | {mv} | {mp} | {bms:.0} | {:.1} | {tilt:.2} | {} | {rms:.1} |",
            h * 1e3,
            p.join(" ")
        );
    }
    println!("\n## Per object and k ({trials} seeds; clustering estimator unless noted; rot. error modulo yaw for symmetric objects in 'sym')\n");
    println!("| object | k | mean coverage % (5 mm) | mean coverage % at 1 cm | median lin mm | median rot ° | median rot sym ° | mean-shift median rot ° | mean spread mm | mean spread ° | mean spread sym ° | belief ms | ray ms/view |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for ((n, k), v) in &rows {
        let col = |f: fn(&Row) -> f64| v.iter().map(f).collect::<Vec<_>>();
        println!(
            "| {n} | {k} | {:.1} | {:.1} | {:.1} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} | {:.1} | {:.0} | {:.1} |",
            mean(col(|r| r.coverage)) * 100.0,
            mean(col(|r| r.coverage_2vox)) * 100.0,
            median(&mut col(|r| r.lin_mm)),
            median(&mut col(|r| r.rot_deg)),
            median(&mut col(|r| r.rot_sym_deg)),
            median(&mut col(|r| r.ms_rot_deg)),
            mean(col(|r| r.spread_mm)),
            mean(col(|r| r.spread_deg)),
            mean(col(|r| r.spread_sym_deg)),
            mean(col(|r| r.belief_ms)),
            mean(col(|r| r.ray_ms)),
        );
    }
    println!("\n## Claims\n");
    println!("| object | 7 views: median ≤ 1 cm & ≤ 5° (sym) | 1 view errors > 7 views (lin, rot sym) | 1 view spread > 7 views (mm, ° sym) | coverage rises with k |");
    println!("|---|---|---|---|---|");
    for n in &objects {
        let get = |k: usize| rows.get(&(n.clone(), k)).cloned().unwrap_or_default();
        let (r1, r7) = (get(1), get(7));
        let med = |v: &[Row], f: fn(&Row) -> f64| median(&mut v.iter().map(f).collect::<Vec<_>>());
        let avg = |v: &[Row], f: fn(&Row) -> f64| mean(v.iter().map(f));
        let (l7, a7) = (med(&r7, |r| r.lin_mm), med(&r7, |r| r.rot_sym_deg));
        let (l1, a1) = (med(&r1, |r| r.lin_mm), med(&r1, |r| r.rot_sym_deg));
        let (s1, s7) = (avg(&r1, |r| r.spread_mm), avg(&r7, |r| r.spread_mm));
        let (d1, d7) = (
            avg(&r1, |r| r.spread_sym_deg),
            avg(&r7, |r| r.spread_sym_deg),
        );
        let cov: Vec<f64> = KS
            .iter()
            .map(|&k| avg(&get(k), |r| r.coverage) * 100.0)
            .collect();
        let rises = cov.windows(2).all(|w| w[1] > w[0]);
        let yes = |b: bool| if b { "PASS" } else { "FAIL" };
        println!(
            "| {n} | {} ({l7:.1} mm, {a7:.2}°) | {} ({l1:.1} > {l7:.1} mm, {a1:.2} > {a7:.2}°) | {} ({s1:.1} > {s7:.1} mm, {d1:.1} > {d7:.1}°) | {} ({}) |",
            yes(l7 <= 10.0 && a7 <= 5.0),
            yes(l1 > l7 && a1 > a7),
            yes(s1 > s7 && d1 > d7),
            yes(rises),
            cov.iter().map(|c| format!("{c:.1}")).collect::<Vec<_>>().join(" < ")
        );
    }
    if !handle_rows.is_empty() {
        let hidden: Vec<&Row> = handle_rows
            .iter()
            .filter(|r| r.handle_hidden == Some(true))
            .collect();
        let seen: Vec<&Row> = handle_rows
            .iter()
            .filter(|r| r.handle_hidden == Some(false))
            .collect();
        println!("\n## Jug: handle hidden vs visible (§7.5.1; all jug trials above, any k, plus {extra_jug} extra 1-view seeds from a {HANDLE_STUDY_ELEVATION}° ring)\n");
        println!("| handle | trials | multi-modal in yaw (≥ 2 weighted modes of ≥ {:.0} %) | mean belief weight > {YAW_TOL:.0}° off the true yaw | mean rot ° mean-shift | mean rot ° clustering | median rot ° mean-shift | median rot ° clustering | mean lin mm mean-shift | mean lin mm clustering |", MODE_SHARE * 100.0);
        println!("|---|---|---|---|---|---|---|---|---|---|");
        for (label, v) in [("hidden", &hidden), ("visible", &seen)] {
            let n = v.len();
            println!(
                "| {label} | {n} | {} ({:.0} %) | {:.0} % | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1} |",
                v.iter().filter(|r| r.modes >= 2).count(),
                100.0 * v.iter().filter(|r| r.modes >= 2).count() as f64 / n.max(1) as f64,
                100.0 * mean(v.iter().map(|r| r.yaw_off)),
                mean(v.iter().map(|r| r.ms_rot_deg)),
                mean(v.iter().map(|r| r.rot_deg)),
                median(&mut v.iter().map(|r| r.ms_rot_deg).collect::<Vec<_>>()),
                median(&mut v.iter().map(|r| r.rot_deg).collect::<Vec<_>>()),
                mean(v.iter().map(|r| r.ms_lin_mm)),
                mean(v.iter().map(|r| r.lin_mm)),
            );
        }
    }
    Ok(())
}

use rand::SeedableRng as _;
