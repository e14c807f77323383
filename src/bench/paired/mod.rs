//! Paired statistical tests for comparing strategies that ran on the same
//! scenarios (each scenario is a block/pair, so scenario difficulty cancels).
//!
//! * binary outcomes (success/failure per scenario): [`mcnemar_exact`] and
//!   [`paired_proportion_diff_ci95`];
//! * continuous outcomes (cost, time, ...): [`wilcoxon_signed_rank`],
//!   [`sign_test`] and [`hodges_lehmann_ci95`];
//! * more than two strategies: [`friedman`]; many comparisons: [`holm`];
//! * reporting: [`verdict`], [`p_text`], [`p_is`] and [`pp_diff`].
//!
//! Conventions shared by every function:
//! * all p-values are two-sided and lie in `[0, 1]`;
//! * empty input (no pairs, or no informative pairs) gives p = 1, never a panic;
//! * `a[i]` and `b[i]` are the two strategies on scenario `i`; slices of
//!   different length are paired up to the shorter one, and pairs whose
//!   difference `a[i] - b[i]` is NaN are dropped.

use std::f64::consts::PI;
use std::fmt;

/// Standard normal quantile z_{0.975}, for 95 % intervals.
const Z975: f64 = 1.959_963_984_540_054;
/// Largest number of non-zero pairs for which [`wilcoxon_signed_rank`] is exact.
pub const WILCOXON_EXACT_MAX_N: usize = 25;
/// Largest n for which [`hodges_lehmann_ci95`] uses the exact null distribution.
const HL_EXACT_MAX_N: usize = 400;

/// P(X <= k) for X ~ Binomial(n, 1/2), summed in log space so large n cannot
/// overflow or underflow.
fn binom_half_cdf(k: usize, n: usize) -> f64 {
    if k >= n {
        return 1.0;
    }
    let mut log_terms = Vec::with_capacity(k + 1);
    let mut l = -(n as f64) * std::f64::consts::LN_2;
    for i in 0..=k {
        log_terms.push(l);
        l += ((n - i) as f64).ln() - ((i + 1) as f64).ln();
    }
    let max = log_terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = log_terms.iter().map(|t| (t - max).exp()).sum();
    (max + sum.ln()).exp().min(1.0)
}

/// Exact two-sided McNemar test.
///
/// `b` = pairs where A succeeded and B failed, `c` = the reverse. Under H0 the
/// discordant pairs split as Binomial(b + c, 1/2), so
/// p = min(1, 2 P(X <= min(b, c))) (McNemar 1947, exact binomial form; see
/// Fagerland, Lydersen & Laake (2013) BMC Med. Res. Methodol. 13:91).
/// `b + c = 0` gives p = 1.
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    (2.0 * binom_half_cdf(b.min(c), n)).min(1.0)
}

/// 95 % interval for the paired difference in success proportions p_A - p_B.
///
/// Returns `(estimate, low, high)` with estimate = (b - c) / n. The interval is
/// the Agresti–Min adjusted Wald ("Wald+2") interval: add 1/2 to each of the
/// four cells, then centre = (b - c)/(n + 2) and
/// se = sqrt((b + c + 1) - (b - c)^2/(n + 2)) / (n + 2), interval
/// centre ± z_{0.975} se truncated to [-1, 1]
/// (Agresti & Min (2005) Stat. Med. 24:729–740). It needs only n and the
/// discordant counts. `n` below `b + c` is raised to `b + c`; n = 0 gives
/// (0, -1, 1).
pub fn paired_proportion_diff_ci95(n: usize, b: usize, c: usize) -> (f64, f64, f64) {
    let n = n.max(b + c);
    if n == 0 {
        return (0.0, -1.0, 1.0);
    }
    let (nf, bf, cf) = (n as f64, b as f64, c as f64);
    let n2 = nf + 2.0;
    let centre = (bf - cf) / n2;
    let se = ((bf + cf + 1.0) - (bf - cf).powi(2) / n2).max(0.0).sqrt() / n2;
    let low = (centre - Z975 * se).max(-1.0);
    let high = (centre + Z975 * se).min(1.0);
    ((bf - cf) / nf, low, high)
}

/// Differences `a[i] - b[i]`, paired up to the shorter slice, NaN dropped.
fn paired_diffs(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| x - y)
        .filter(|d| !d.is_nan())
        .collect()
}

/// Mid-ranks of `values` doubled to integers (rank r -> 2r), in input order,
/// and the tie term sum(t^3 - t) over groups of t equal values.
fn doubled_midranks(values: &[f64]) -> (Vec<usize>, f64) {
    let mut idx: Vec<usize> = (0..values.len()).collect();
    idx.sort_by(|&i, &j| values[i].total_cmp(&values[j]));
    let mut ranks2 = vec![0; values.len()];
    let mut ties = 0.0;
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && values[idx[j + 1]] == values[idx[i]] {
            j += 1;
        }
        // sorted positions i..=j hold 1-based ranks i+1..=j+1; doubled mean = i+j+2
        for &k in &idx[i..=j] {
            ranks2[k] = i + j + 2;
        }
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        i = j + 1;
    }
    (ranks2, ties)
}

/// Null distribution of a signed-rank sum: entry s = P(sum of the weights that
/// carry a + sign = s) when each sign is + with probability 1/2 independently.
/// Dynamic programming over the weights, O(len * sum) time.
fn signed_rank_null(weights: &[usize]) -> Vec<f64> {
    let total: usize = weights.iter().sum();
    let mut dist = vec![0.0; total + 1];
    dist[0] = 1.0;
    let mut reach = 0;
    for &w in weights {
        reach += w;
        for s in (w..=reach).rev() {
            dist[s] = 0.5 * (dist[s] + dist[s - w]);
        }
        for v in &mut dist[..w.min(reach + 1)] {
            *v *= 0.5;
        }
    }
    dist
}

/// Two-sided p = min(1, 2 min(P(S <= obs), P(S >= obs))) from a null pmf.
fn exact_two_sided(dist: &[f64], obs: usize) -> f64 {
    let obs = obs.min(dist.len() - 1);
    let lower: f64 = dist[..=obs].iter().sum();
    let upper: f64 = dist[obs..].iter().sum();
    (2.0 * lower.min(upper)).min(1.0)
}

/// How a Wilcoxon p-value was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WilcoxonMethod {
    /// Exact permutation distribution of W+ (n_nonzero <= 25), ties included.
    Exact,
    /// Normal approximation with tie and continuity corrections.
    NormalApprox,
}

/// Result of [`wilcoxon_signed_rank`]: `n_nonzero` pairs were ranked, `w_plus`
/// (`w_minus`) is the rank sum of differences a - b > 0 (< 0), `p_value` is
/// two-sided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WilcoxonResult {
    pub n_nonzero: usize,
    pub w_plus: f64,
    pub w_minus: f64,
    pub p_value: f64,
    pub method: WilcoxonMethod,
}

/// Wilcoxon signed-rank test for paired samples (Wilcoxon 1945).
///
/// d = a - b; zero differences are dropped before ranking (Wilcoxon's
/// convention); |d| receive mid-ranks for ties (zeros and ties are exact float
/// equality, so round inputs first if needed). For n_nonzero <= 25 the p-value
/// is exact: the null distribution of W+ given the observed ranks is enumerated
/// by dynamic programming over the doubled (integer) mid-ranks, and
/// p = min(1, 2 min(P(W+ <= w), P(W+ >= w))). Otherwise
/// z = (|W+ - n(n+1)/4| - 1/2) / sqrt(n(n+1)(2n+1)/24 - sum(t^3 - t)/48) and
/// p = 2(1 - Phi(z)) (Hollander, Wolfe & Chicken (2014) Nonparametric
/// Statistical Methods, 3rd ed., Sec. 3.1). No non-zero pair gives p = 1.
pub fn wilcoxon_signed_rank(a: &[f64], b: &[f64]) -> WilcoxonResult {
    let mut d = paired_diffs(a, b);
    d.retain(|&x| x != 0.0);
    let abs: Vec<f64> = d.iter().map(|x| x.abs()).collect();
    let (ranks2, ties) = doubled_midranks(&abs);
    let n = d.len();
    let wp2: usize = (0..n).filter(|&i| d[i] > 0.0).map(|i| ranks2[i]).sum();
    let w_plus = wp2 as f64 / 2.0;
    let w_minus = (n * (n + 1) - wp2) as f64 / 2.0;
    use WilcoxonMethod::{Exact, NormalApprox};
    let (p_value, method) = if n <= WILCOXON_EXACT_MAX_N {
        (exact_two_sided(&signed_rank_null(&ranks2), wp2), Exact)
    } else {
        (wilcoxon_normal_p(n, w_plus, ties), NormalApprox)
    };
    WilcoxonResult {
        n_nonzero: n,
        w_plus,
        w_minus,
        p_value,
        method,
    }
}

/// Normal-approximation p for W+ with tie and continuity corrections.
fn wilcoxon_normal_p(n: usize, w_plus: f64, ties: f64) -> f64 {
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0;
    if var <= 0.0 {
        return 1.0;
    }
    let z = ((w_plus - mean).abs() - 0.5).max(0.0) / var.sqrt();
    normal_two_sided(z)
}

/// Result of [`sign_test`]: counts of pairs with a > b, a < b and a == b (the
/// last are ignored by the test), and the two-sided exact p-value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignResult {
    pub n_pos: usize,
    pub n_neg: usize,
    pub n_zero: usize,
    pub p_value: f64,
}

/// Sign test: exact two-sided binomial test of n_pos vs n_neg under
/// Binomial(n_pos + n_neg, 1/2), ties dropped; p = min(1, 2 P(X <= min))
/// (Conover (1999) Practical Nonparametric Statistics, 3rd ed., Sec. 3.4).
/// Suited to outcomes where most pairs tie. No non-tied pair gives p = 1.
pub fn sign_test(a: &[f64], b: &[f64]) -> SignResult {
    let d = paired_diffs(a, b);
    let n_pos = d.iter().filter(|&&x| x > 0.0).count();
    let n_neg = d.iter().filter(|&&x| x < 0.0).count();
    SignResult {
        n_pos,
        n_neg,
        n_zero: d.len() - n_pos - n_neg,
        p_value: mcnemar_exact(n_pos, n_neg),
    }
}

/// Result of [`hodges_lehmann_ci95`]: `estimate` (median of the Walsh averages),
/// interval `[low, high]`, `n` differences used (zeros included) and the
/// interval's `coverage` for continuous data (>= 0.95 unless `full_range`).
/// `full_range` is true when n < 6 is too small for 95 %: `[low, high]` is then
/// the full range [min d, max d], whose coverage 1 - 2^(1-n) is below 95 %.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HodgesLehmann {
    pub estimate: f64,
    pub low: f64,
    pub high: f64,
    pub n: usize,
    pub coverage: f64,
    pub full_range: bool,
}

/// Hodges–Lehmann estimate of the median paired difference a - b with its
/// distribution-free 95 % interval [W_(k), W_(M+1-k)] over the M = n(n+1)/2
/// sorted Walsh averages, k the largest rank with P(W+ <= k - 1) <= 0.025
/// under the exact signed-rank null (normal approximation with continuity
/// correction for n > 400) (Hollander, Wolfe & Chicken (2014) Sec. 3.2–3.3;
/// Hodges & Lehmann (1963) Ann. Math. Stat. 34:598). All differences,
/// zeros included, are used; coverage is exact for continuous data. Memory is
/// O(n^2). Empty input gives `None`.
pub fn hodges_lehmann_ci95(a: &[f64], b: &[f64]) -> Option<HodgesLehmann> {
    let d = paired_diffs(a, b);
    let n = d.len();
    if n == 0 {
        return None;
    }
    let mut walsh = Vec::with_capacity(n * (n + 1) / 2);
    for (i, &x) in d.iter().enumerate() {
        walsh.extend(d[i..].iter().map(|&y| 0.5 * x + 0.5 * y));
    }
    walsh.sort_by(f64::total_cmp);
    let m = walsh.len();
    let estimate = 0.5 * (walsh[(m - 1) / 2] + walsh[m / 2]); // median
    let critical = if n <= HL_EXACT_MAX_N {
        hl_rank_exact(n)
    } else {
        hl_rank_normal(n)
    };
    let (k, coverage, full_range) = match critical {
        Some((k, cov)) => (k, cov, false),
        None => (1, 1.0 - 2f64.powi(1 - n as i32), true),
    };
    Some(HodgesLehmann {
        estimate,
        low: walsh[k - 1],
        high: walsh[m - k],
        n,
        coverage,
        full_range,
    })
}

/// Largest k >= 1 with P(W+ <= k - 1) <= 0.025 (exact null) and the coverage
/// 1 - 2 P(W+ <= k - 1); `None` if even k = 1 fails (n < 6).
fn hl_rank_exact(n: usize) -> Option<(usize, f64)> {
    let ranks: Vec<usize> = (1..=n).collect();
    let dist = signed_rank_null(&ranks);
    let (mut cdf, mut k) = (0.0, 0);
    for &p in &dist {
        if cdf + p > 0.025 {
            break;
        }
        cdf += p;
        k += 1;
    }
    (k > 0).then_some((k, 1.0 - 2.0 * cdf))
}

/// Normal approximation of [`hl_rank_exact`] with continuity correction:
/// k = floor(n(n+1)/4 - z sd + 1/2), sd^2 = n(n+1)(2n+1)/24.
fn hl_rank_normal(n: usize) -> Option<(usize, f64)> {
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let sd = (nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0).sqrt();
    let k = (mean - Z975 * sd + 0.5).floor();
    (k >= 1.0).then(|| (k as usize, 1.0 - normal_two_sided((mean - k + 0.5) / sd)))
}

/// Holm–Bonferroni adjusted p-values (Holm (1979) Scand. J. Stat. 6:65–70):
/// with p sorted ascending, adj_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)),
/// returned in input order. Monotone in p and capped at 1; NaN counts as 1.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let clean = |x: f64| if x.is_nan() { 1.0 } else { x.clamp(0.0, 1.0) };
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| clean(p[i]).total_cmp(&clean(p[j])));
    let mut out = vec![1.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * clean(p[i])).min(1.0));
        out[i] = running;
    }
    out
}

/// Friedman test of k treatments over n blocks (Friedman 1937); each block is
/// one scenario holding one value per treatment. Values are mid-ranked within
/// each block (compared with `f64::total_cmp`), R_j = rank sum of treatment j,
/// chi2 = 12 sum_j (R_j - n(k+1)/2)^2 / (n k (k+1) - sum(t^3 - t)/(k - 1))
/// (tie-corrected; Hollander, Wolfe & Chicken (2014) Sec. 7.1), df = k - 1,
/// p = [`chi_square_sf`]. k is the length of the first block and blocks of a
/// different length are skipped. Returns (chi2, df, p); fewer than 2
/// treatments or no blocks gives (0, 0, 1), all values tied gives (0, df, 1).
pub fn friedman(blocks: &[Vec<f64>]) -> (f64, usize, f64) {
    let k = blocks.first().map_or(0, Vec::len);
    if k < 2 {
        return (0.0, 0, 1.0);
    }
    let mut rank_sums2 = vec![0usize; k];
    let (mut ties, mut n) = (0.0, 0usize);
    for block in blocks.iter().filter(|b| b.len() == k) {
        let (r2, t) = doubled_midranks(block);
        for (s, r) in rank_sums2.iter_mut().zip(&r2) {
            *s += r;
        }
        ties += t;
        n += 1;
    }
    let (nf, kf) = (n as f64, k as f64);
    let centre = nf * (kf + 1.0) / 2.0;
    let ss: f64 = rank_sums2
        .iter()
        .map(|&r| (r as f64 / 2.0 - centre).powi(2))
        .sum();
    let denom = nf * kf * (kf + 1.0) - ties / (kf - 1.0);
    if denom <= 0.0 {
        return (0.0, k - 1, 1.0);
    }
    let chi2 = 12.0 * ss / denom;
    (chi2, k - 1, chi_square_sf(chi2, k - 1))
}

/// Chi-square survival function P(X > x) with df degrees of freedom, computed
/// here as the regularized upper incomplete gamma Q(df/2, x/2) (see
/// `upper_gamma_q`). x <= 0, NaN x or df = 0 give 1.
pub fn chi_square_sf(x: f64, df: usize) -> f64 {
    if df == 0 || x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    upper_gamma_q(df as f64 / 2.0, x / 2.0)
}

/// Two-sided standard normal tail 2(1 - Phi(z)) = erfc(z/sqrt 2) = Q(1/2, z^2/2).
fn normal_two_sided(z: f64) -> f64 {
    upper_gamma_q(0.5, 0.5 * z * z)
}

/// Regularized upper incomplete gamma Q(a, x) = Gamma(a, x)/Gamma(a) for a a
/// positive multiple of 1/2: power series for P = 1 - Q when x < a + 1,
/// modified-Lentz continued fraction for Q otherwise (Press et al. (2007)
/// Numerical Recipes, 3rd ed., Sec. 6.2); accurate to ~1e-14.
fn upper_gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 || x.is_infinite() {
        return if x <= 0.0 { 1.0 } else { 0.0 };
    }
    let prefactor = (a * x.ln() - x - ln_gamma_half(a)).exp();
    let q = if x < a + 1.0 {
        1.0 - prefactor * gamma_series(a, x)
    } else {
        prefactor * gamma_cont_frac(a, x)
    };
    q.clamp(0.0, 1.0)
}

const GAMMA_EPS: f64 = 1e-15;
const GAMMA_MAX_ITER: usize = 10_000;

/// sum_{n>=0} x^n / (a (a+1) ... (a+n)), so P(a, x) = prefactor * series.
fn gamma_series(a: f64, x: f64) -> f64 {
    let (mut ap, mut term) = (a, 1.0 / a);
    let mut sum = term;
    for _ in 0..GAMMA_MAX_ITER {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * GAMMA_EPS {
            break;
        }
    }
    sum
}

/// Continued fraction 1/(x+1-a- 1(1-a)/(x+3-a- 2(2-a)/(x+5-a- ...))) for Q.
fn gamma_cont_frac(a: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / TINY;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..GAMMA_MAX_ITER {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        d = if d.abs() < TINY { TINY } else { d };
        c = b + an / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < GAMMA_EPS {
            break;
        }
    }
    h
}

/// ln Gamma(a) for a positive multiple of 1/2 (all this module needs: a = df/2),
/// exactly by Gamma(a + 1) = a Gamma(a) from Gamma(1) = 1 or Gamma(1/2) = sqrt(pi).
fn ln_gamma_half(a: f64) -> f64 {
    let mut x = if a.fract() == 0.0 { 1.0 } else { 0.5 };
    let mut acc = if x < 1.0 { 0.5 * PI.ln() } else { 0.0 };
    while x < a {
        acc += x.ln();
        x += 1.0;
    }
    acc
}

/// Outcome of a directional claim ("A is better than B") at level alpha.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// p < alpha and the effect has the claimed sign.
    Supported { alpha: f64 },
    /// p >= alpha (or no direction).
    NoDetectableDifference,
    /// p < alpha and the effect has the opposite sign.
    Contradicted { alpha: f64 },
}

/// Supported when p < alpha and effect_sign > 0, Contradicted when p < alpha
/// and effect_sign < 0, otherwise (p >= alpha, NaN, or effect_sign 0/NaN)
/// NoDetectableDifference. effect_sign is the signed effect in the claimed
/// direction (e.g. the Hodges–Lehmann estimate or p_A - p_B).
pub fn verdict(p: f64, effect_sign: f64, alpha: f64) -> Verdict {
    if p < alpha && effect_sign > 0.0 {
        Verdict::Supported { alpha }
    } else if p < alpha && effect_sign < 0.0 {
        Verdict::Contradicted { alpha }
    } else {
        Verdict::NoDetectableDifference
    }
}

/// A p-value for a table cell: three decimals, or "< 0.001".
pub fn p_text(p: f64) -> String {
    if p < 0.001 {
        "< 0.001".into()
    } else {
        format!("{p:.3}")
    }
}

/// A p-value in a sentence: "p = 0.031", or "p < 0.001" ([`p_text`]'s
/// bound).
pub fn p_is(p: f64) -> String {
    let t = p_text(p);
    if t.starts_with('<') {
        format!("p {t}")
    } else {
        format!("p = {t}")
    }
}

/// A paired difference of proportions `d` and its interval `[lo, hi]`
/// (fractions) in percentage points: "+47{unit} [+42, +51]", or with one
/// decimal, "+0.0{unit} [-0.4, +0.4]", when the whole interval lies within
/// 1 pp of 0 and whole points would print it as "[-0, +0]".
pub fn pp_diff(d: f64, lo: f64, hi: f64, unit: &str) -> String {
    let (d, lo, hi) = (100.0 * d, 100.0 * lo, 100.0 * hi);
    if lo.abs() < 1.0 && hi.abs() < 1.0 {
        format!("{d:+.1}{unit} [{lo:+.1}, {hi:+.1}]")
    } else {
        format!("{d:+.0}{unit} [{lo:+.0}, {hi:+.0}]")
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Supported { alpha } => write!(f, "supported (p < {alpha})"),
            Verdict::NoDetectableDifference => write!(f, "no detectable difference"),
            Verdict::Contradicted { alpha } => write!(f, "contradicted (p < {alpha})"),
        }
    }
}

#[cfg(test)]
mod tests;
