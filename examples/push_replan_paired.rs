//! Warm against cold re-planning on the same push tasks, paired trial by
//! trial: `cargo run --release --example push_replan_paired -- WARM_DIR COLD_DIR`
//! (e.g. `results/push_full_warm results/push_full`). Per configuration and
//! over all: reached, with the exact McNemar test and the 95 % interval on
//! the paired difference (warm − cold), mean RRT nodes over all plans, trials with fewer nodes,
//! the Wilcoxon signed-rank test on nodes (exact up to 25 non-zero pairs),
//! re-plans and the warm re-plans that joined the old path.

use std::path::Path;

use anyhow::{bail, Result};
use spamplan::bench::paired::{
    mcnemar_exact, p_is, paired_proportion_diff_ci95, wilcoxon_signed_rank,
};
use spamplan::bench::push::PushRunRow;
use spamplan::bench::sweep::read_rows;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [warm, cold] = args.as_slice() else {
        bail!("usage: push_replan_paired WARM_DIR COLD_DIR");
    };
    let warm: Vec<PushRunRow> = read_rows(&Path::new(warm).join("push_runs.csv"))?;
    let cold: Vec<PushRunRow> = read_rows(&Path::new(cold).join("push_runs.csv"))?;
    // the same trial number is the same task only under the same seed:
    // checked on every matched row before anything is printed
    for w in &warm {
        if let Some(k) = cold
            .iter()
            .find(|k| k.config == w.config && k.trial == w.trial)
        {
            if w.seed != k.seed {
                bail!(
                    "{} trial {}: task seed {} in the warm run but {} in the cold one: the runs are not on the same tasks (run them with the same --seed)",
                    w.config,
                    w.trial,
                    w.seed,
                    k.seed
                );
            }
        }
    }
    let mut configs: Vec<Option<&str>> = Vec::new();
    for r in &warm {
        if !configs.contains(&Some(r.config.as_str())) {
            configs.push(Some(&r.config));
        }
    }
    configs.push(None);
    for c in configs {
        let pairs: Vec<(&PushRunRow, &PushRunRow)> = warm
            .iter()
            .filter(|w| c.map_or(true, |c| w.config == c))
            .filter_map(|w| {
                let k = cold
                    .iter()
                    .find(|k| k.config == w.config && k.trial == w.trial)?;
                Some((w, k))
            })
            .collect();
        if pairs.is_empty() {
            continue;
        }
        let n = pairs.len();
        let wn: Vec<f64> = pairs.iter().map(|p| p.0.nodes as f64).collect();
        let cn: Vec<f64> = pairs.iter().map(|p| p.1.nodes as f64).collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let test = wilcoxon_signed_rank(&wn, &cn);
        let only_warm = pairs.iter().filter(|p| p.0.success && !p.1.success).count();
        let only_cold = pairs.iter().filter(|p| !p.0.success && p.1.success).count();
        let (d, lo, hi) = paired_proportion_diff_ci95(n, only_warm, only_cold);
        println!(
            "{:<5} trials {n:>2}  reached warm {} cold {} (discordant {only_warm} vs {only_cold}, \
             {:+.0} pp [{:+.0}, {:+.0}], McNemar {})  mean nodes warm {:.0} cold {:.0}  \
             fewer with warm {}/{n}  Wilcoxon p = {:.4} ({:?}, {} non-zero)  re-plans warm {} (joined {}) cold {}",
            c.unwrap_or("all"),
            pairs.iter().filter(|p| p.0.success).count(),
            pairs.iter().filter(|p| p.1.success).count(),
            100.0 * d,
            100.0 * lo,
            100.0 * hi,
            p_is(mcnemar_exact(only_warm, only_cold)),
            mean(&wn),
            mean(&cn),
            wn.iter().zip(&cn).filter(|(w, c)| w < c).count(),
            test.p_value,
            test.method,
            test.n_nonzero,
            pairs.iter().map(|p| p.0.replans).sum::<usize>(),
            pairs.iter().map(|p| p.0.joined).sum::<usize>(),
            pairs.iter().map(|p| p.1.replans).sum::<usize>(),
        );
    }
    Ok(())
}
