//! Confidence intervals for the charts and the summary: Student-t intervals
//! for means, Wilson score intervals for success rates (both 95 %).

/// Two-sided 95 % Student-t quantile t_{0.975, df}, df = 1..=30.
const T975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
    2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
    2.052, 2.048, 2.045, 2.042,
];

/// z_{0.975}.
pub const Z975: f64 = 1.959_964;

/// t_{0.975, df}: the table up to 30 degrees of freedom, then the
/// Cornish–Fisher expansion around z (error < 1e-4 for df > 30).
pub fn t975(df: usize) -> f64 {
    match df {
        0 => f64::INFINITY,
        1..=30 => T975[df - 1],
        _ => {
            let (z, n) = (Z975, df as f64);
            z + (z.powi(3) + z) / (4.0 * n)
                + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * n * n)
        }
    }
}

/// Mean and its 95 % t-interval `(mean, low, high)`; with one value the
/// interval is that value (no spread to estimate). None for no values.
pub fn mean_ci95(values: &[f64]) -> Option<(f64, f64, f64)> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return Some((mean, mean, mean));
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    let half = t975(n - 1) * (var / n as f64).sqrt();
    Some((mean, mean - half, mean + half))
}

/// Success rate k/n and its 95 % Wilson score interval `(p, low, high)`,
/// all in [0, 1]. None for n = 0.
pub fn wilson95(k: usize, n: usize) -> Option<(f64, f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n, z) = (k as f64, n as f64, Z975);
    let p = k / n;
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    Some((p, (centre - half).max(0.0), (centre + half).min(1.0)))
}

/// The upper median of the finite values (`v[n / 2]` of the sorted finite
/// values; None when there are none): the summary's and the examples'
/// medians of errors and spreads.
pub fn median(mut v: Vec<f64>) -> Option<f64> {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    (!v.is_empty()).then(|| v[v.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_quantiles_match_tables() {
        assert_eq!(t975(1), 12.706);
        assert_eq!(t975(30), 2.042);
        // tables: t(40) = 2.021, t(60) = 2.000, t(120) = 1.980
        for (df, t) in [(40, 2.021), (60, 2.000), (120, 1.980)] {
            assert!((t975(df) - t).abs() < 1e-3, "df {df}: {}", t975(df));
        }
        assert!(t975(0).is_infinite());
    }

    #[test]
    fn mean_interval_of_known_data() {
        // mean 2, sd 1, n = 3: half width = 4.303 / sqrt(3)
        let (m, lo, hi) = mean_ci95(&[1.0, 2.0, 3.0]).unwrap();
        assert_eq!(m, 2.0);
        assert!((hi - m - 4.303 / 3f64.sqrt()).abs() < 1e-9);
        assert!((m - lo - (hi - m)).abs() < 1e-12);
        assert_eq!(mean_ci95(&[5.0]), Some((5.0, 5.0, 5.0)));
        assert_eq!(mean_ci95(&[]), None);
    }

    #[test]
    fn wilson_interval_of_known_rates() {
        // 7/12: Wilson 95 % = [0.320, 0.807]
        let (p, lo, hi) = wilson95(7, 12).unwrap();
        assert!((p - 7.0 / 12.0).abs() < 1e-12);
        assert!(
            (lo - 0.3195).abs() < 1e-3 && (hi - 0.8067).abs() < 1e-3,
            "{lo} {hi}"
        );
        let (p, lo, hi) = wilson95(0, 5).unwrap();
        assert_eq!((p, lo), (0.0, 0.0));
        assert!(hi > 0.4 && hi < 0.5, "{hi}");
        let (_, lo, hi) = wilson95(5, 5).unwrap();
        assert!(hi == 1.0 && lo > 0.5);
        assert_eq!(wilson95(0, 0), None);
    }

    #[test]
    fn the_median_is_the_upper_middle_of_the_finite_values() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), Some(3.0));
        assert_eq!(median(vec![f64::NAN, 5.0, f64::INFINITY, 1.0]), Some(5.0));
        assert_eq!(median(vec![f64::NAN]), None);
        assert_eq!(median(Vec::new()), None);
    }
}
