//! Hand-computed and textbook checks of the paired tests.

use super::*;

macro_rules! assert_close {
    ($x:expr, $y:expr, $tol:expr) => {{
        let (x, y): (f64, f64) = ($x, $y);
        assert!((x - y).abs() <= $tol, "{x} vs {y}");
    }};
}

/// Two-sided signed-rank p by enumerating all 2^n sign patterns, with
/// mid-ranks computed by counting (independent of the DP).
fn brute_force_wilcoxon_p(d: &[f64]) -> f64 {
    let d: Vec<f64> = d.iter().copied().filter(|&x| x != 0.0).collect();
    let count = |f: &dyn Fn(f64) -> bool| d.iter().filter(|y| f(y.abs())).count() as f64;
    let rank = |x: f64| count(&|y| y < x.abs()) + (count(&|y| y == x.abs()) + 1.0) / 2.0;
    let ranks: Vec<f64> = d.iter().map(|&x| rank(x)).collect();
    let n = d.len();
    let obs: f64 = (0..n).filter(|&i| d[i] > 0.0).map(|i| ranks[i]).sum();
    let (mut le, mut ge) = (0u32, 0u32);
    for mask in 0u32..(1 << n) {
        let w: f64 = (0..n)
            .filter(|&i| mask >> i & 1 == 1)
            .map(|i| ranks[i])
            .sum();
        le += u32::from(w <= obs + 1e-9);
        ge += u32::from(w >= obs - 1e-9);
    }
    (2.0 * f64::from(le.min(ge)) / f64::from(1u32 << n)).min(1.0)
}

#[test]
fn mcnemar_exact_values() {
    assert_close!(mcnemar_exact(6, 0), 2.0 / 64.0, 1e-15);
    assert_close!(mcnemar_exact(0, 6), 2.0 / 64.0, 1e-15);
    assert_close!(mcnemar_exact(10, 2), 2.0 * 79.0 / 4096.0, 1e-15); // 0.03857
    assert_eq!((mcnemar_exact(0, 0), mcnemar_exact(5, 5)), (1.0, 1.0));
    let p = mcnemar_exact(600, 500); // normal approx: z = 99/sqrt(1100), p ~ 0.0028
    assert!(p > 0.0015 && p < 0.004, "{p}");
    assert!(mcnemar_exact(100_000, 0) >= 0.0);
    // log-space binomial cdf against exact integer sums, n = 20
    let (mut choose, mut acc) = (1u64, 0u64);
    for k in 0..=20 {
        acc += choose;
        assert_close!(binom_half_cdf(k, 20), acc as f64 / 1048576.0, 1e-13);
        choose = choose * (20 - k as u64) / (k as u64 + 1);
    }
}

#[test]
fn agresti_min_interval() {
    // Agresti (2002) CDA presidential approval: n = 1600, b = 150, c = 86;
    // by hand: centre 64/1602, se = sqrt(237 - 64^2/1602)/1602
    let (est, lo, hi) = paired_proportion_diff_ci95(1600, 150, 86);
    assert_close!(est, 0.04, 1e-15);
    assert_close!(lo, 0.021_217_189, 1e-8);
    assert_close!(hi, 0.058_682_936, 1e-8);
    let (est, lo, hi) = paired_proportion_diff_ci95(20, 3, 3);
    assert!(est == 0.0 && (lo + hi).abs() < 1e-15 && lo < 0.0);
    let (_, lo, hi) = paired_proportion_diff_ci95(10, 10, 0);
    assert!(lo > 0.0 && hi == 1.0);
    assert_eq!(paired_proportion_diff_ci95(0, 0, 0), (0.0, -1.0, 1.0));
}

#[test]
#[allow(clippy::approx_constant)] // 3.14 below is a data value, not pi
fn wilcoxon_textbook_examples() {
    let r = wilcoxon_signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], &[0.0; 6]);
    assert_eq!((r.n_nonzero, r.w_plus, r.w_minus), (6, 21.0, 0.0));
    assert_close!(r.p_value, 2.0 / 64.0, 1e-15);
    assert_eq!(r.method, WilcoxonMethod::Exact);
    // Hollander & Wolfe (1973) p. 29, also R's ?wilcox.test: V = 40, p = 20/512
    let x = [1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30];
    let y = [0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29];
    let r = wilcoxon_signed_rank(&x, &y);
    assert_eq!((r.w_plus, r.w_minus), (40.0, 5.0));
    assert_close!(r.p_value, 20.0 / 512.0, 1e-15);
}

#[test]
fn wilcoxon_ties_match_brute_force_enumeration() {
    let cases: [&[f64]; 4] = [
        &[1.0, -1.0, 2.0, 2.0, -3.0, 3.0, 4.0, 5.0, -2.0],
        &[1.0, 1.0, 1.0, 2.0, 2.0, -2.0, 3.0, 3.0, 3.0, 3.0],
        &[0.5, -0.5, 0.5, 1.5, -1.5, 2.5, 2.5, 2.5],
        &[2.0, 2.0, -2.0, 2.0, 2.0, 2.0, 2.0],
    ];
    for d in cases {
        let r = wilcoxon_signed_rank(d, &vec![0.0; d.len()]);
        assert_close!(r.p_value, brute_force_wilcoxon_p(d), 1e-12);
    }
}

#[test]
fn wilcoxon_zeros_empty_and_normal_approximation() {
    let r1 = wilcoxon_signed_rank(&[1.0, -2.0, 3.0, 4.0], &[0.0; 4]);
    let r2 = wilcoxon_signed_rank(&[1.0, 0.0, -2.0, 5.0, 3.0, 4.0], &[0., 0., 0., 5., 0., 0.]);
    assert_eq!(r1, r2); // zero differences are dropped
    let e = wilcoxon_signed_rank(&[], &[]);
    assert_eq!((e.n_nonzero, e.p_value), (0, 1.0));
    assert_eq!(wilcoxon_signed_rank(&[1.0, 2.0], &[1.0, 2.0]).p_value, 1.0);
    // n = 30 with ties: normal approximation vs the exact DP on the same ranks
    let d: Vec<f64> = (0..30)
        .map(|i| f64::from(i % 12 + 1) * if i % 4 == 0 { -1.0 } else { 1.0 })
        .collect();
    let r = wilcoxon_signed_rank(&d, &[0.0; 30]);
    assert_eq!(r.method, WilcoxonMethod::NormalApprox);
    let (ranks2, _) = doubled_midranks(&d.iter().map(|x| x.abs()).collect::<Vec<_>>());
    let exact = exact_two_sided(&signed_rank_null(&ranks2), (2.0 * r.w_plus) as usize);
    assert_close!(r.p_value, exact, 2e-3);
}

#[test]
fn sign_test_counts_and_p() {
    let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
    let s = sign_test(&a, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 7.0, 8.0]);
    assert_eq!((s.n_pos, s.n_neg, s.n_zero), (6, 0, 2));
    assert_close!(s.p_value, 0.03125, 1e-15);
    assert_eq!(sign_test(&[], &[1.0]).p_value, 1.0);
}

#[test]
fn hodges_lehmann_intervals() {
    let h = hodges_lehmann_ci95(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], &[0.0; 6]).unwrap();
    assert_eq!(
        (h.estimate, h.low, h.high, h.full_range),
        (3.5, 1., 6., false)
    );
    assert_close!(h.coverage, 62.0 / 64.0, 1e-15); // k = 1: 1 - 2 P(W+ = 0)
    let h = hodges_lehmann_ci95(&[3.0, -1.0, 2.0, 5.0, 4.0], &[0.0; 5]).unwrap();
    assert!(h.full_range && h.low == -1.0 && h.high == 5.0);
    assert_close!(h.coverage, 1.0 - 1.0 / 16.0, 1e-15);
    assert!(hodges_lehmann_ci95(&[], &[]).is_none());
    // n = 10: P(W+ <= 8) = 25/1024 <= 0.025 < P(W+ <= 9) = 33/1024, so k = 9
    let d = [0.3, -1.2, 2.5, 0.9, 4.1, 1.7, -0.4, 3.3, 2.2, 5.0];
    let mut walsh: Vec<f64> = Vec::new();
    for i in 0..10 {
        walsh.extend((i..10).map(|j| (d[i] + d[j]) / 2.0));
    }
    walsh.sort_by(f64::total_cmp);
    let h = hodges_lehmann_ci95(&d, &[0.0; 10]).unwrap();
    assert_close!(h.low, walsh[8], 1e-12);
    assert_close!(h.high, walsh[46], 1e-12);
    assert_close!(h.estimate, walsh[27], 1e-12);
    assert_close!(h.coverage, 1.0 - 50.0 / 1024.0, 1e-15);
}

#[test]
fn hodges_lehmann_normal_rank_matches_exact() {
    for n in [50, 200, 400] {
        let ((ke, _), (kn, cov)) = (hl_rank_exact(n).unwrap(), hl_rank_normal(n).unwrap());
        let sd = ((n * (n + 1) * (2 * n + 1)) as f64 / 24.0).sqrt();
        assert!(
            ke.abs_diff(kn) as f64 <= (0.005 * sd).max(1.0),
            "{ke} vs {kn}"
        );
        assert_close!(cov, 0.95, 2e-3);
    }
}

#[test]
fn holm_adjustment() {
    let adj = holm(&[0.01, 0.04, 0.03]);
    for (x, y) in adj.iter().zip([0.03, 0.06, 0.06]) {
        assert_close!(*x, y, 1e-12);
    }
    assert!(holm(&[]).is_empty());
    assert_eq!(holm(&[0.5, 0.9, f64::NAN]), vec![1.0, 1.0, 1.0]);
}

#[test]
fn friedman_worked_examples() {
    let blocks = |flat: &[f64]| flat.chunks(3).map(<[f64]>::to_vec).collect::<Vec<_>>();
    // no ties, R = (5, 10, 9): chi2 = 12/(n k (k+1)) sum R^2 - 3n(k+1) = 206/4 - 48
    let (chi2, df, p) = friedman(&blocks(&[1., 2., 3., 2., 3., 1., 1., 3., 2., 1., 2., 3.]));
    assert!(df == 2 && (chi2 - 3.5).abs() < 1e-12);
    assert_close!(p, (-1.75f64).exp(), 1e-12); // df = 2: sf(x) = exp(-x/2)
                                               // ties, ranks (1.5,1.5,3), (3,1,2), (2,1,3), R = (6.5, 3.5, 8); Conover's form
                                               // (k-1) sum (R_j - 6)^2 / (sum r^2 - n k (k+1)^2/4) = 2 * 10.5 / (41.5 - 36)
    let (chi2, df, p) = friedman(&blocks(&[1., 1., 2., 3., 1., 2., 2., 1., 3.]));
    assert!(df == 2 && (chi2 - 42.0 / 11.0).abs() < 1e-12);
    assert_close!(p, (-21.0f64 / 11.0).exp(), 1e-12);
    assert_eq!(friedman(&[]), (0.0, 0, 1.0));
    assert_eq!(friedman(&[vec![1.0, 1.0], vec![2.0, 2.0]]), (0.0, 1, 1.0));
}

#[test]
fn chi_square_survival_values() {
    let cases = [
        (3.841, 1, 0.05, 1e-3),
        (5.991, 2, 0.05, 1e-3),
        (Z975 * Z975, 1, 0.05, 1e-12),
        (18.307, 10, 0.05, 1e-4),
        (7.0, 2, (-3.5f64).exp(), 1e-14), // df = 2: e^(-x/2)
        (20.0, 4, 11.0 * (-10.0f64).exp(), 1e-15), // df = 4: e^(-x/2)(1 + x/2)
        (0.5, 3, 0.918_891_411_654_675_8, 1e-12), // series branch
        (0.0, 3, 1.0, 0.0),
        (1.0, 0, 1.0, 0.0),
    ];
    for (x, df, want, tol) in cases {
        assert_close!(chi_square_sf(x, df), want, tol);
    }
    assert_close!(ln_gamma_half(5.0), 24f64.ln(), 1e-14);
    assert_close!(ln_gamma_half(3.5), (1.875 * PI.sqrt()).ln(), 1e-14);
}

#[test]
fn verdict_and_display() {
    assert_eq!(verdict(0.01, 0.3, 0.05), Verdict::Supported { alpha: 0.05 });
    assert_eq!(verdict(0.01, 0.0, 0.05), Verdict::NoDetectableDifference);
    let cases = [
        (0.01, 0.3, 0.05, "supported (p < 0.05)"),
        (0.01, -0.3, 0.05, "contradicted (p < 0.05)"),
        (0.2, 0.3, 0.05, "no detectable difference"),
        (f64::NAN, 1.0, 0.05, "no detectable difference"),
        (0.001, 1.0, 0.01, "supported (p < 0.01)"),
    ];
    for (p, effect, alpha, text) in cases {
        assert_eq!(verdict(p, effect, alpha).to_string(), text);
    }
}

#[test]
fn differences_within_a_point_of_zero_keep_a_decimal() {
    assert_eq!(pp_diff(0.47, 0.42, 0.51, " pp"), "+47 pp [+42, +51]");
    assert_eq!(pp_diff(-0.02, -0.09, 0.04, ""), "-2 [-9, +4]");
    // 0 vs 0 discordant of 480: the interval is a fraction of a point wide,
    // which whole points would print as "[-0, +0]"
    let (d, lo, hi) = paired_proportion_diff_ci95(480, 0, 0);
    assert!(lo < 0.0 && hi > 0.0 && hi < 0.01, "{lo} {hi}");
    let s = pp_diff(d, lo, hi, " pp");
    assert!(s.starts_with("+0.0 pp [-0.") && s.contains(", +0."), "{s}");
    assert_eq!(p_is(0.0004), "p < 0.001");
    assert_eq!(p_is(0.031), "p = 0.031");
    assert_eq!(p_text(0.0004), "< 0.001");
}
