//! `spamplan perceive`: one perception trial in the grasp world, reported,
//! drawn (PNG) and optionally exported (PLY).

use anyhow::{Context as _, Result};

use crate::cli::{EstimatorName, PerceiveArgs};
use crate::perception::estimate::Estimator;
use crate::perception::model::ObjectModel;
use crate::perception::params::PerceptionParams;
use crate::perception::pipeline::{perceive, Estimated, Perception};
use crate::perception::ply::{write_fit, write_ply, PARTICLE_RGB};
use crate::plot::perception::draw_perception;
use crate::world::scenes::{default_objects_dir, mjcf_dir};
use crate::world::ObjectSpec;

/// Top particles exported to PLY.
const PLY_TOP: usize = 10;
/// Yaw modes holding less than this share of the belief's weight are not
/// listed (a uniform spread puts ~8 % in each 30° window).
const MODE_SHARE: f64 = 0.10;

pub fn estimator(e: EstimatorName) -> Estimator {
    match e {
        EstimatorName::Meanshift => Estimator::MeanShift,
        EstimatorName::Cluster => Estimator::MeanShiftClustering,
    }
}

fn estimator_name(e: Estimator) -> &'static str {
    match e {
        Estimator::MeanShift => "mean-shift (§6.3.2)",
        Estimator::MeanShiftClustering => "mean-shift + clustering (§7.3.1)",
    }
}

pub fn run(a: PerceiveArgs) -> Result<()> {
    let object = ObjectSpec::resolve(&a.object, &default_objects_dir()?)?;
    let mut params = PerceptionParams::default();
    params.fitting.particles = a.particles as usize;
    params.calibration.pose_error_cm = a.pose_error;
    params.calibration.draws = a.belief_draws;
    let est = estimator(a.estimator);
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    super::probe_writable(&a.out.join("perceive.png"))?;
    if let Some(dir) = &a.ply {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("--ply {}: cannot create the directory", dir.display()))?;
        super::probe_writable(&dir.join("model.ply"))
            .with_context(|| format!("--ply {}", dir.display()))?;
    }
    // the model from the trial's seed, as `spamplan grasp` builds it
    let model = ObjectModel::build(object, &mjcf_dir("mjcf".as_ref())?, params, a.seed)?;
    let p = perceive(&model, a.views as usize, a.seed)?;
    let e = p.estimate(&model, est)?;
    report(&model, &p, &e);
    let png = a.out.join("perceive.png");
    let object = &model.spec;
    draw_perception(
        &png,
        &format!(
            "{}: {} view(s) {:?}, seed {} — error {:.1} mm / {:.1}°, coverage {:.0} %",
            object.name,
            a.views,
            p.views,
            a.seed,
            e.error_sym.trans * 1e3,
            e.error_sym.rot_deg,
            p.coverage * 100.0
        ),
        &model.model,
        &p,
        &e.estimate.pose,
    )?;
    println!("wrote        {}", png.display());
    if let Some(dir) = &a.ply {
        let model = &model.model;
        write_fit(dir, model, &p.query, &p.truth, &p.belief, PLY_TOP)
            .with_context(|| format!("writing PLY files into {}", dir.display()))?;
        let aligned = model.transformed(&e.estimate.pose);
        write_ply(
            dir.join("model_at_estimate.ply"),
            &[(&aligned, PARTICLE_RGB)],
        )
        .with_context(|| format!("writing PLY files into {}", dir.display()))?;
        println!(
            "wrote        {}/{{model,query,model_at_truth,model_at_estimate,top_particles,overlay}}.ply",
            dir.display()
        );
    }
    Ok(())
}

fn report(m: &ObjectModel, p: &Perception, e: &Estimated) {
    let params = &m.params;
    let t = &p.timings;
    let (_, _, yaw) = p.truth.rotation.euler_angles();
    println!(
        "object       {} (model: {} views, {} points, {} pairs)",
        m.name(),
        m.views,
        m.model.len(),
        m.table.pairs,
    );
    println!(
        "truth        x {:.3} y {:.3} z {:.3} m, yaw {:.1}° (settled, seed {})",
        p.truth.translation.x,
        p.truth.translation.y,
        p.truth.translation.z,
        yaw.to_degrees(),
        p.seed
    );
    let per_view: Vec<String> = p.view_points.iter().map(|n| n.to_string()).collect();
    println!(
        "query        views {:?} ({} raw points), {} points after downsampling",
        p.views,
        per_view.join(" + "),
        p.query.len()
    );
    println!(
        "coverage     {:.1} % of the model within {:.0} mm of the query",
        p.coverage * 100.0,
        params.cloud.coverage_radius * 1e3
    );
    // the error that counts is modulo the object's symmetries (as in the
    // bench); the raw rotation error follows it for a symmetric object
    let symmetric = m.symmetry.is_some() || !m.turns.is_empty();
    println!(
        "estimate     {}: error {:.1} mm, {:.2}° (quaternion distance {:.5}){}",
        estimator_name(e.estimator),
        e.error_sym.trans * 1e3,
        e.error_sym.rot_deg,
        e.error_sym.quaternion,
        if symmetric {
            " modulo the object's symmetries"
        } else {
            ""
        }
    );
    if symmetric {
        println!(
            "             without its symmetries: {:.2}° (quaternion distance {:.5})",
            e.error.rot_deg, e.error.quaternion
        );
    }
    let modes: Vec<String> = if m.symmetry.is_some() {
        vec!["n/a (yaw unobservable)".into()]
    } else {
        p.yaw_modes(true, MODE_SHARE)
            .iter()
            .map(|(y, s)| format!("{y:+.0}° ({:.0} % of the weight)", s * 100.0))
            .collect()
    };
    println!(
        "belief       {} particles; spread {:.1} mm, {:.1}° about the estimate; yaw modes vs truth: {}",
        p.belief.len(),
        e.spread.position_std * 1e3,
        e.spread.mean_angle_deg,
        modes.join(", ")
    );
    if let Some(hidden) = p.handle_hidden() {
        println!(
            "handle       {} ({} query points on it)",
            if hidden { "hidden" } else { "visible" },
            p.part_points("handle").unwrap_or(0)
        );
    }
    println!(
        "timing       model {:.0} ms, settle {:.0} ms, ray casting {:.1} ms/view ({} views), cloud {:.0} ms, belief {:.0} ms, estimate {:.0} ms",
        m.build_ms,
        t.settle_ms,
        p.ray_ms_per_view(),
        t.ray_ms.len(),
        t.cloud_ms,
        t.belief_ms,
        e.estimate_ms
    );
}
