//! How much the information-gain cost (eq. 6.6) can move a plan: on the
//! grasp bench's 6 cm scenarios (`--seed 1`, one view), the first plan of
//! the plain cost (MYCROFT) and of the IG cost (IR3ne) for the scenario's
//! hypotheses, with the default planner (the IG cost on the fitted finger
//! links). For each plan, along its trajectory densified at the PRM's edge
//! resolution: the wrist's workspace travel Σd (m, with the cost's
//! rotation weight), the IG discount Σ(1−J̄)·d (m: what α·J̄·d saves against
//! α·d), and the approach the plan took. The discount is the only term
//! through which information can pay for a different path.
//!
//! `cargo run --release --example ig_leverage -- [TRIALS] [POSE_ERROR_CM] [mean|least]`
//! (defaults 5 trials per object, 6 cm, d_A's covariance normalised by the
//! mean variance, the default; `least` by the least,
//! [`spamplan::belief::hypotheses::MahalanobisScale`]). Prints markdown.

use std::path::Path;

use anyhow::Result;
use spamplan::belief::hypotheses::MahalanobisScale;
use spamplan::belief::observation::ObservationModel;
use spamplan::bench::grasp::{model_seed, trial_seed};
use spamplan::grasp::planning::cost::{Cost, CostKind, CostParams};
use spamplan::grasp::planning::planner::{PlanResult, PlannerParams};
use spamplan::grasp::planning::prm::densify;
use spamplan::grasp::planning::robot::GraspRobot;
use spamplan::grasp::planning::space::{PrmStatus, RobotFeatures};
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::strategy::StrategyParams;
use spamplan::perception::calibration::Calibration;

/// Travel Σd and discount Σ(1−J̄)·d (m) along each plan's densified
/// trajectory, with one kinematics and one IG cost for all of them.
fn travel_and_discount(
    s: &Scenario,
    params: &PlannerParams,
    plans: &[&PlanResult],
) -> Result<Vec<(f64, f64)>> {
    let robot = GraspRobot::new(&s.world)?;
    let mut kin = robot.kinematics(true)?;
    let ranges = robot.ranges()?;
    let obs = ObservationModel::new(s.cloud.clone(), params.observation)?;
    let cost = Cost::new(
        CostParams {
            kind: CostKind::InformationGain,
            ..params.cost
        },
        ranges.clone(),
        Some((s.hypotheses.clone(), obs)),
    );
    let mut out = Vec::with_capacity(plans.len());
    for plan in plans {
        let qs = densify(&plan.trajectory, &ranges, params.prm.edge_resolution);
        // each point's J once, not once per window it is in
        let fs: Vec<_> = qs
            .iter()
            .filter_map(|q| kin.features(q))
            .map(|f| {
                let j = cost.information(&f);
                (f, j)
            })
            .collect();
        let (mut travel, mut discount) = (0.0, 0.0);
        for w in fs.windows(2) {
            let d = cost.workspace_distance(&w[0].0.wrist, &w[1].0.wrist);
            travel += d;
            discount += (1.0 - 0.5 * (w[0].1 + w[1].1)) * d;
        }
        out.push((travel, discount));
    }
    Ok(out)
}

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let trials: usize = a.get(1).map_or(Ok(5), |s| s.parse())?;
    let cm: f64 = a.get(2).map_or(Ok(6.0), |s| s.parse())?;
    let mut params = StrategyParams::default().planner;
    let scale = a.get(3).map_or("mean", |s| s.as_str());
    params.cost.mahalanobis_scale = match scale {
        "mean" => MahalanobisScale::Mean,
        "least" => MahalanobisScale::Least,
        _ => anyhow::bail!("unknown d_A scale {scale:?}: mean or least"),
    };
    let calibration = Calibration::new(cm);
    println!("# The information-gain cost's leverage on the first plan\n");
    println!(
        "`cargo run --release --example ig_leverage -- {trials} {cm} {scale}`: the grasp bench's first {trials} one-view scenarios per object at {cm} cm, d_A normalised by the {scale} variance; travel and discount in m along each plan.\n"
    );
    println!("| object | trial | hypotheses | same path | approach plain / IG | travel plain / IG | discount plain / IG | discount / travel, IG |");
    println!("|---|---|---|---|---|---|---|---|");
    let (mut shares, mut gains, mut same) = (Vec::new(), Vec::new(), 0);
    for name in ["jug", "coke_bottle", "stapler", "spray_bottle"] {
        let m = ObjectModel::new(name, Path::new("mjcf"), model_seed(1, name))?;
        for t in 0..trials {
            let seed = trial_seed(1, name, 1, t);
            let Ok(s) = Scenario::perceive_with(&m, Some(1), &calibration, seed) else {
                continue;
            };
            let plain = s.plan(CostKind::Plain, &params, seed);
            let ig = s.plan(CostKind::InformationGain, &params, seed);
            if plain.status != PrmStatus::Exact || ig.status != PrmStatus::Exact {
                println!(
                    "| {name} | {t} | {} | – | – | – | – | plans {:?} / {:?} |",
                    s.hypotheses.k(),
                    plain.status,
                    ig.status
                );
                continue;
            }
            let td = travel_and_discount(&s, &params, &[&plain, &ig])?;
            let ((tp, dp), (ti, di)) = (td[0], td[1]);
            let same_path = plain.trajectory == ig.trajectory;
            same += usize::from(same_path);
            shares.push(di / ti.max(1e-9));
            gains.push(di - dp);
            let ap = |p: &PlanResult| p.stats.approach.map_or("–".to_string(), |i| i.to_string());
            println!(
                "| {name} | {t} | {} | {} | {} / {} | {tp:.3} / {ti:.3} | {dp:.4} / {di:.4} | {:.3} |",
                s.hypotheses.k(),
                if same_path { "yes" } else { "no" },
                ap(&plain),
                ap(&ig),
                di / ti.max(1e-9)
            );
        }
    }
    let n = shares.len();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    println!(
        "\n{n} scenarios with both plans exact; the same path in {same}. The IG plan's discount is {:.1} % of its travel on average (max {:.1} %); it exceeds the plain plan's by {:.4} m on average.",
        100.0 * mean(&shares),
        100.0 * shares.iter().copied().fold(0.0, f64::max),
        mean(&gains)
    );
    Ok(())
}
