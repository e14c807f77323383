//! Runs every strategy on seeded scenarios and prints one line per run.
//!
//! `cargo run --release --example grasp_strategies -- [OBJECT] [VIEWS|truth] [SEEDS] [FIRST_SEED]`

#[path = "common/sequential.rs"]
mod sequential;
use sequential::sequential_defaults;
use std::path::Path;

use anyhow::Result;
use spamplan::grasp::episode::run_strategy;
use spamplan::grasp::holding;
use spamplan::grasp::scenario::{ObjectModel, Scenario};
use spamplan::grasp::scoring::fmt_error;
use spamplan::grasp::strategy::Strategy;

fn main() -> Result<()> {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).map_or("jug", |s| s.as_str());
    let views = a.get(2).map_or("1", |s| s.as_str());
    let n: u64 = a.get(3).map_or(Ok(4), |s| s.parse())?;
    let first: u64 = a.get(4).map_or(Ok(0), |s| s.parse())?;
    let mjcf = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/mjcf"));
    let model_seed: u64 = std::env::var("MODEL_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7);
    let mut m = ObjectModel::new(name, mjcf, model_seed)?;
    let params = sequential_defaults();
    // the finger test's holding fingers, measured as the bench measures them
    if let Some(r) = holding::prepare(&mut m, &params, model_seed) {
        eprintln!("{}", holding::report(name, &r));
    }
    for seed in first..first + n {
        let v = if views == "truth" {
            None
        } else {
            Some(views.parse()?)
        };
        let s = match Scenario::perceive(&m, v, seed) {
            Ok(s) => s,
            Err(e) => {
                println!("seed {seed}: {e:#}");
                continue;
            }
        };
        for st in Strategy::ALL {
            let o = run_strategy(&s, st, &params, seed);
            let its: Vec<String> = o
                .iterations
                .iter()
                .map(|i| {
                    format!(
                        "{}@{:.2}/{:.0}{}{:?}{}",
                        i.end.name(),
                        i.progress,
                        i.closing_at,
                        if i.truth_contact { "(T)" } else { "" },
                        i.fingers.map(u8::from),
                        if i.updated {
                            format!(
                                " {}→{}",
                                fmt_error(&i.error_before),
                                fmt_error(&i.error_after)
                            )
                        } else {
                            String::new()
                        }
                    )
                })
                .collect();
            println!(
                "seed {seed} cov {:.0}% {:<10} {:<15} it {} init {} final {} grasp {:.1} mm q {:?} plan {:.1}s total {:.1}s | {} | {}",
                s.coverage * 100.0,
                st.name(),
                o.status.name(),
                o.iterations.len(),
                fmt_error(&o.initial_error),
                fmt_error(&o.final_error),
                o.grasp_error_linear * 1e3,
                o.quality.map(|q| format!("{q:.2e}")),
                o.plan_time,
                o.total_time,
                its.join(", "),
                o.lift.as_ref().map_or(String::new(), |l| l.note.clone())
            );
        }
    }
    Ok(())
}
