//! `grasp_table_6_1.csv`: the thesis's Table 6.1 for this run — per trial of
//! the largest calibration condition, the initial estimate's linear and
//! quaternion error, ELEMENTARY's success, and MYCROFT's and IR3ne's
//! iterations and grasp quality ε.

use super::*;

/// One trial of the Table 6.1 listing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table61Row {
    pub object: String,
    pub views: usize,
    pub pose_error_cm: f64,
    pub trial: usize,
    pub initial_error_linear_m: Option<f64>,
    pub initial_error_quat: Option<f64>,
    pub elementary_success: bool,
    pub mycroft_success: bool,
    pub mycroft_iterations: usize,
    pub mycroft_quality: Option<f64>,
    pub ir3ne_success: bool,
    pub ir3ne_iterations: usize,
    pub ir3ne_quality: Option<f64>,
}

pub const TABLE_6_1_CSV: &str = "grasp_table_6_1.csv";

/// The Table 6.1 rows of the largest pose-error condition in `runs`, in
/// their canonical order.
pub fn table_6_1_rows(runs: &[GraspRunRow]) -> Vec<Table61Row> {
    let Some(pe) = runs.iter().map(|r| r.pose_error_cm).max_by(f64::total_cmp) else {
        return Vec::new();
    };
    let mut by: BTreeMap<Key, BTreeMap<String, &GraspRunRow>> = BTreeMap::new();
    let mut keys: Vec<Key> = Vec::new();
    for r in runs
        .iter()
        .filter(|r| pe_key(r.pose_error_cm) == pe_key(pe))
    {
        if !by.contains_key(&r.key()) {
            keys.push(r.key());
        }
        by.entry(r.key()).or_default().insert(r.strategy.clone(), r);
    }
    keys.iter()
        .filter_map(|k| {
            let m = &by[k];
            let (e, my, ir) = (
                m.get(Strategy::ELEMENTARY.name())?,
                m.get(Strategy::MYCROFT.name())?,
                m.get(Strategy::IR3NE.name())?,
            );
            Some(Table61Row {
                object: e.object.clone(),
                views: e.views,
                pose_error_cm: e.pose_error_cm,
                trial: e.trial,
                initial_error_linear_m: e.initial_error_linear_m,
                initial_error_quat: e.initial_error_quat,
                elementary_success: e.success,
                mycroft_success: my.success,
                mycroft_iterations: my.iterations,
                mycroft_quality: my.grasp_quality,
                ir3ne_success: ir.success,
                ir3ne_iterations: ir.iterations,
                ir3ne_quality: ir.grasp_quality,
            })
        })
        .collect()
}

/// Writes `out/grasp_table_6_1.csv` (nothing without grasp rows).
pub fn write_table_6_1(out: &Path, runs: &[GraspRunRow]) -> Result<()> {
    let rows = table_6_1_rows(runs);
    if rows.is_empty() {
        return Ok(());
    }
    crate::bench::record::write_csv(&out.join(TABLE_6_1_CSV), &rows)
}
