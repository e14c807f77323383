//! OMPL benchmark log export, so `ompl_benchmark_statistics.py` and Planner
//! Arena read our runs. Follows the EBNF of OMPL's `doc/markdown/benchmark.md`
//! ("The benchmark logfile format"): a preamble (version, experiment,
//! experiment properties, host, date, setup, seed, limits, run count, total
//! time, planner count), then per planner its common properties, its typed
//! per-run properties and one `v; v; …; ` line per run, closed by ".".

use std::fmt::Write as _;

/// Types OMPL's log grammar allows for properties.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OmplType {
    Boolean,
    Integer,
    Real,
}

impl OmplType {
    fn name(self) -> &'static str {
        match self {
            OmplType::Boolean => "BOOLEAN",
            OmplType::Integer => "INTEGER",
            OmplType::Real => "REAL",
        }
    }
}

/// One planner (configuration/strategy) section.
#[derive(Debug, Clone)]
pub struct OmplPlanner {
    /// No whitespace (OMPL's grammar); spaces are replaced by `_` on export.
    pub name: String,
    pub common: Vec<(String, String)>,
    pub properties: Vec<(String, OmplType)>,
    /// One row per run, aligned with `properties`; `None` = no data.
    pub runs: Vec<Vec<Option<f64>>>,
}

/// A whole experiment.
#[derive(Debug, Clone)]
pub struct OmplExperiment {
    pub name: String,
    pub version: String,
    pub properties: Vec<(String, OmplType, f64)>,
    pub host: String,
    pub date: String,
    pub setup: String,
    pub seed: u64,
    pub time_limit: f64,
    pub memory_limit: f64,
    pub total_time: f64,
    pub planners: Vec<OmplPlanner>,
}

fn token(s: &str) -> String {
    let t: String = s.split_whitespace().collect::<Vec<_>>().join("_");
    if t.is_empty() {
        "unnamed".into()
    } else {
        t
    }
}

fn num(v: f64, t: OmplType) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        "inf".into()
    } else {
        match t {
            OmplType::Boolean => (if v != 0.0 { "1" } else { "0" }).into(),
            OmplType::Integer => format!("{}", v.round() as i64),
            OmplType::Real => format!("{v}"),
        }
    }
}

impl OmplExperiment {
    /// The log text.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "spamplan version {}", token(&self.version));
        let _ = writeln!(s, "Experiment {}", token(&self.name));
        let _ = writeln!(s, "{} experiment properties", self.properties.len());
        for (n, t, v) in &self.properties {
            let _ = writeln!(s, "{} {} = {}", token(n), t.name(), num(*v, *t));
        }
        let _ = writeln!(s, "Running on {}", token(&self.host));
        let _ = writeln!(s, "Starting at {}", self.date.trim());
        let _ = writeln!(s, "<<<|");
        for line in self.setup.lines() {
            let _ = writeln!(s, "{line}");
        }
        let _ = writeln!(s, "|>>>");
        let _ = writeln!(s, "<<<|");
        let _ = writeln!(
            s,
            "{} cores",
            std::thread::available_parallelism().map_or(1, |n| n.get())
        );
        let _ = writeln!(s, "|>>>");
        let _ = writeln!(s, "{} is the random seed", self.seed);
        let _ = writeln!(s, "{} seconds per run", self.time_limit);
        let _ = writeln!(s, "{} MB per run", self.memory_limit);
        let runs = self
            .planners
            .iter()
            .map(|p| p.runs.len())
            .max()
            .unwrap_or(0);
        let _ = writeln!(s, "{runs} runs per planner");
        let _ = writeln!(s, "{} seconds spent to collect the data", self.total_time);
        let _ = writeln!(s, "0 enum types");
        let _ = writeln!(s, "{} planners", self.planners.len());
        for p in &self.planners {
            let _ = writeln!(s, "{}", token(&p.name));
            let _ = writeln!(s, "{} common properties", p.common.len());
            for (k, v) in &p.common {
                let _ = writeln!(s, "{} = {}", k.trim(), v.trim());
            }
            let _ = writeln!(s, "{} properties for each run", p.properties.len());
            for (k, t) in &p.properties {
                let _ = writeln!(s, "{} {}", k.trim(), t.name());
            }
            let _ = writeln!(s, "{} runs", p.runs.len());
            for run in &p.runs {
                for (i, (_, t)) in p.properties.iter().enumerate() {
                    if let Some(v) = run.get(i).copied().flatten() {
                        s.push_str(&num(v, *t));
                    }
                    s.push_str("; ");
                }
                s.push('\n');
            }
            let _ = writeln!(s, ".");
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Parses a log by OMPL's grammar, returning (planner, run count, property count).
    fn parse(log: &str) -> Vec<(String, usize, usize)> {
        let mut l = log.lines();
        let mut next = || l.next().expect("log ends early");
        assert!(next().contains(" version "));
        assert!(next().starts_with("Experiment "));
        let n: usize = next()
            .strip_suffix(" experiment properties")
            .unwrap()
            .parse()
            .unwrap();
        for _ in 0..n {
            let p = next();
            assert!(p.contains('='), "{p}");
        }
        assert!(next().starts_with("Running on "));
        assert!(next().starts_with("Starting at "));
        for _ in 0..2 {
            assert_eq!(next(), "<<<|");
            while next() != "|>>>" {}
        }
        assert!(next().ends_with(" is the random seed"));
        assert!(next().ends_with(" seconds per run"));
        assert!(next().ends_with(" MB per run"));
        assert!(next().ends_with(" runs per planner"));
        assert!(next().ends_with(" seconds spent to collect the data"));
        assert_eq!(next(), "0 enum types");
        let planners: usize = next().strip_suffix(" planners").unwrap().parse().unwrap();
        let mut out = Vec::new();
        for _ in 0..planners {
            let name = next().to_string();
            assert!(!name.contains(char::is_whitespace));
            let c: usize = next()
                .strip_suffix(" common properties")
                .unwrap()
                .parse()
                .unwrap();
            for _ in 0..c {
                assert!(next().contains(" = "));
            }
            let k: usize = next()
                .strip_suffix(" properties for each run")
                .unwrap()
                .parse()
                .unwrap();
            for _ in 0..k {
                let p = next();
                let t = p.rsplit(' ').next().unwrap();
                assert!(["BOOLEAN", "INTEGER", "REAL"].contains(&t), "{p}");
            }
            let r: usize = next().strip_suffix(" runs").unwrap().parse().unwrap();
            for _ in 0..r {
                let line = next();
                assert!(line.ends_with("; "), "{line:?}");
                assert_eq!(line.matches("; ").count(), k, "{line:?}");
            }
            assert_eq!(next(), ".");
            out.push((name, r, k));
        }
        out
    }

    #[test]
    fn rendered_log_follows_the_grammar() {
        let e = OmplExperiment {
            name: "push sweep".into(),
            version: "0.1.0".into(),
            properties: vec![("trials".into(), OmplType::Integer, 2.0)],
            host: "my host".into(),
            date: "2026-12-12T00:00:00Z".into(),
            setup: "robot finger\nperturb 0.1".into(),
            seed: 7,
            time_limit: 600.0,
            memory_limit: 0.0,
            total_time: 12.5,
            planners: vec![OmplPlanner {
                name: "push N=8".into(),
                common: vec![("n".into(), "8".into())],
                properties: vec![
                    ("time".into(), OmplType::Real),
                    ("solved".into(), OmplType::Boolean),
                    ("graph states".into(), OmplType::Integer),
                ],
                runs: vec![
                    vec![Some(1.5), Some(1.0), Some(40.0)],
                    vec![Some(f64::INFINITY), Some(0.0), None],
                ],
            }],
        };
        let log = e.render();
        assert_eq!(parse(&log), vec![("push_N=8".to_string(), 2, 3)]);
        assert!(log.contains("1.5; 1; 40; \ninf; 0; ; \n"), "{log}");
    }
}
