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

/// One planner section as `ompl_benchmark_statistics.py` reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedPlanner {
    pub name: String,
    pub common: Vec<(String, String)>,
    pub properties: Vec<(String, OmplType)>,
    /// One row per run; `None` = an empty field (SQL NULL).
    pub runs: Vec<Vec<Option<f64>>>,
}

impl ParsedPlanner {
    /// The values of property `name` over the runs.
    pub fn column(&self, name: &str) -> Option<Vec<Option<f64>>> {
        let i = self.properties.iter().position(|(n, _)| n == name)?;
        Some(self.runs.iter().map(|r| r[i]).collect())
    }
}

/// A log read back by the grammar of OMPL's `doc/markdown/benchmark.md`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParsedLog {
    pub experiment: String,
    pub seed: u64,
    pub runs_per_planner: usize,
    pub planners: Vec<ParsedPlanner>,
}

/// Reads a log the way `ompl_benchmark_statistics.py` does (line by line,
/// counts first, run values split on "; "), checking what the script takes
/// for granted: every count matches, every type is BOOLEAN, INTEGER or REAL,
/// booleans are 0/1 and integers integral. For tests and for checking logs.
pub fn parse(log: &str) -> Result<ParsedLog, String> {
    let mut r = LogReader(log.lines());
    let experiment = r.experiment()?;
    r.host_and_date()?;
    let seed = r.seed()?;
    let runs_per_planner = r.limits_and_enums()?;
    let mut planners = Vec::new();
    for _ in 0..count(r.next("the planner count")?, " planners")? {
        planners.push(r.planner()?);
    }
    Ok(ParsedLog {
        experiment,
        seed,
        runs_per_planner,
        planners,
    })
}

/// The lines of a log, each section read by one method.
struct LogReader<'a>(std::str::Lines<'a>);

impl<'a> LogReader<'a> {
    /// The next line; `what` names it in the error at the end of the log.
    fn next(&mut self, what: &str) -> Result<&'a str, String> {
        self.0.next().ok_or(format!("log ends before {what}"))
    }

    /// The optional version line, then `Experiment <name>`.
    fn experiment(&mut self) -> Result<String, String> {
        let mut line = self.next("the version")?;
        if line.contains(" version ") {
            line = self.next("the experiment")?;
        }
        Ok(line
            .strip_prefix("Experiment ")
            .ok_or(format!("expected 'Experiment <name>', got {line:?}"))?
            .to_string())
    }

    /// The optional experiment properties, the host and the date.
    fn host_and_date(&mut self) -> Result<(), String> {
        let mut line = self.next("the host")?;
        if line.ends_with(" experiment properties") {
            for _ in 0..count(line, " experiment properties")? {
                let p = self.next("an experiment property")?;
                let (lhs, _) = p
                    .split_once(" = ")
                    .ok_or(format!("bad experiment property {p:?}"))?;
                property_type(lhs.rsplit(' ').next().unwrap_or(""))?;
            }
            line = self.next("the host")?;
        }
        if !line.starts_with("Running on ") {
            return Err(format!("expected 'Running on <host>', got {line:?}"));
        }
        let line = self.next("the date")?;
        if !line.starts_with("Starting at ") {
            return Err(format!("expected 'Starting at <date>', got {line:?}"));
        }
        Ok(())
    }

    /// The setup, then the optional cpu info (multi-line strings), then the seed.
    fn seed(&mut self) -> Result<u64, String> {
        let mut line = self.next("the setup")?;
        while line == "<<<|" {
            while self.next("the end of a multi-line string")? != "|>>>" {}
            line = self.next("the seed")?;
        }
        line.strip_suffix(" is the random seed")
            .and_then(|n| n.parse().ok())
            .ok_or(format!(
                "expected '<seed> is the random seed', got {line:?}"
            ))
    }

    /// Time and memory limits, the run count (returned), the total time and
    /// the enum types.
    fn limits_and_enums(&mut self) -> Result<usize, String> {
        for suffix in [" seconds per run", " MB per run"] {
            let l = self.next(suffix)?;
            l.strip_suffix(suffix)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or(format!("expected '<x>{suffix}', got {l:?}"))?;
        }
        let runs_per_planner = count(self.next("the run count")?, " runs per planner")?;
        let l = self.next("the total time")?;
        l.strip_suffix(" seconds spent to collect the data")
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or(format!("bad total time line {l:?}"))?;
        let l = self.next("the enum count")?;
        let enums = count(l, " enum types").or_else(|_| count(l, " enum type"))?;
        for _ in 0..enums {
            self.next("an enum")?;
        }
        Ok(runs_per_planner)
    }

    /// One planner: its name, common properties, run properties, runs and
    /// the closing '.'.
    fn planner(&mut self) -> Result<ParsedPlanner, String> {
        let name = self.next("a planner name")?.to_string();
        if name.contains(char::is_whitespace) || name.is_empty() {
            return Err(format!("planner name {name:?} must be one word"));
        }
        let mut common = Vec::new();
        for _ in 0..count(
            self.next("the common property count")?,
            " common properties",
        )? {
            let p = self.next("a common property")?;
            let (k, v) = p
                .split_once(" = ")
                .ok_or(format!("bad common property {p:?}"))?;
            common.push((k.to_string(), v.to_string()));
        }
        let mut properties = Vec::new();
        for _ in 0..count(self.next("the property count")?, " properties for each run")? {
            let p = self.next("a property")?;
            let (n, t) = p.rsplit_once(' ').ok_or(format!("bad property {p:?}"))?;
            properties.push((n.to_string(), property_type(t)?));
        }
        let mut runs = Vec::new();
        for _ in 0..count(self.next("the run count")?, " runs")? {
            runs.push(run_values(self.next("a run")?, &properties)?);
        }
        let end = self.next("the end of a planner")?;
        if end != "." {
            return Err(format!("planner {name} must end with '.', got {end:?}"));
        }
        Ok(ParsedPlanner {
            name,
            common,
            properties,
            runs,
        })
    }
}

/// `<n><suffix>`: the count n.
fn count(line: &str, suffix: &str) -> Result<usize, String> {
    line.strip_suffix(suffix)
        .and_then(|n| n.trim().parse().ok())
        .ok_or(format!("expected '<n>{suffix}', got {line:?}"))
}

fn property_type(t: &str) -> Result<OmplType, String> {
    match t {
        "BOOLEAN" => Ok(OmplType::Boolean),
        "INTEGER" => Ok(OmplType::Integer),
        "REAL" => Ok(OmplType::Real),
        o => Err(format!("unknown property type {o:?}")),
    }
}

/// The values of run line `l`, one per property (`None` where empty), each
/// valid for its type.
fn run_values(l: &str, properties: &[(String, OmplType)]) -> Result<Vec<Option<f64>>, String> {
    let body = l
        .strip_suffix("; ")
        .ok_or(format!("run line {l:?} must end with '; '"))?;
    let values: Vec<&str> = body.split("; ").collect();
    if values.len() != properties.len() {
        return Err(format!(
            "run line {l:?} has {} values for {} properties",
            values.len(),
            properties.len()
        ));
    }
    let mut row = Vec::new();
    for (v, (n, t)) in values.iter().zip(properties) {
        if v.is_empty() {
            row.push(None);
            continue;
        }
        let x: f64 = v
            .parse()
            .map_err(|_| format!("{n}: {v:?} is not a number"))?;
        let ok = match t {
            OmplType::Boolean => x == 0.0 || x == 1.0,
            OmplType::Integer => !x.is_finite() || x.fract() == 0.0,
            OmplType::Real => true,
        };
        if !ok {
            return Err(format!("{n}: {v:?} is not a valid {t:?}"));
        }
        row.push(Some(x));
    }
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let p = parse(&log).unwrap();
        assert_eq!(p.experiment, "push_sweep");
        assert_eq!((p.seed, p.runs_per_planner), (7, 2));
        assert_eq!(p.planners.len(), 1);
        let pl = &p.planners[0];
        assert_eq!(pl.name, "push_N=8");
        assert_eq!(
            pl.properties[2],
            ("graph states".to_string(), OmplType::Integer)
        );
        assert_eq!(pl.column("solved").unwrap(), vec![Some(1.0), Some(0.0)]);
        assert_eq!(pl.column("graph states").unwrap(), vec![Some(40.0), None]);
        assert!(log.contains("1.5; 1; 40; \ninf; 0; ; \n"), "{log}");
    }

    #[test]
    fn malformed_logs_are_rejected() {
        let good = OmplExperiment {
            name: "x".into(),
            version: "1".into(),
            properties: vec![],
            host: "h".into(),
            date: "d".into(),
            setup: "s".into(),
            seed: 1,
            time_limit: 0.0,
            memory_limit: 0.0,
            total_time: 1.0,
            planners: vec![OmplPlanner {
                name: "p".into(),
                common: vec![],
                properties: vec![("solved".into(), OmplType::Boolean)],
                runs: vec![vec![Some(1.0)]],
            }],
        }
        .render();
        assert!(parse(&good).is_ok());
        for (from, to) in [
            ("1; \n", "2; \n"),    // a boolean that is not 0/1
            ("1; \n", "1;\n"),     // no "; " terminator
            ("1; \n", "1; 2; \n"), // too many values
            ("solved BOOLEAN", "solved STRING"),
            ("1 planners", "2 planners"),
        ] {
            let bad = good.replacen(from, to, 1);
            assert!(parse(&bad).is_err(), "accepted {from:?} → {to:?}:\n{bad}");
        }
    }
}
