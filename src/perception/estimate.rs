//! One pose from a belief: mean-shift (§6.3.2) or mean-shift + hierarchical
//! clustering (§7.3.1); errors against ground truth.

use nalgebra::{Isometry3, Matrix6, Vector6};

use crate::belief::particles::Belief;
use crate::geometry::rot_angle_dot;
use crate::geometry::se3::{weighted_mean, PoseKernel};
use crate::perception::params::EstimateParams;

/// Which estimator to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimator {
    /// Ch. 6 (§6.3.2): the densest weighted mean-shift mode of the particles.
    MeanShift,
    /// Ch. 7 (§7.3.1): mean-shift modes agglomerated into clusters; the mean of
    /// the cluster maximising |C|/Σ|C_j| · s_C.
    MeanShiftClustering,
}

impl Estimator {
    /// Both, in CSV order.
    pub const ALL: [Estimator; 2] = [Estimator::MeanShift, Estimator::MeanShiftClustering];

    /// The CSV and command-line name: `meanshift` | `cluster`.
    pub fn name(self) -> &'static str {
        match self {
            Estimator::MeanShift => "meanshift",
            Estimator::MeanShiftClustering => "cluster",
        }
    }

    /// The estimator called `name` ([`Estimator::name`]).
    pub fn from_name(name: &str) -> Option<Estimator> {
        Estimator::ALL.into_iter().find(|e| e.name() == name)
    }
}

/// A cluster of particles (§7.3.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Centre c: the densest mean-shift mode merged into the cluster.
    pub centre: Isometry3<f64>,
    /// Weighted mean of the members.
    pub mean: Isometry3<f64>,
    /// Indices of member particles.
    pub members: Vec<usize>,
    /// s_C = Σ_k w_k exp(−½ Δ(c,p_k)ᵀ Q⁻¹ Δ(c,p_k)) over all particles.
    pub score: f64,
}

/// An estimate and, for [`Estimator::MeanShiftClustering`], the clusters
/// (best first).
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    pub pose: Isometry3<f64>,
    pub clusters: Vec<Cluster>,
}

/// 6-D difference of `p` from `c`: (position offset m, rotation vector of
/// c⁻¹·p rad).
fn delta(c: &Isometry3<f64>, p: &Isometry3<f64>) -> Vector6<f64> {
    let t = p.translation.vector - c.translation.vector;
    let r = (c.rotation.inverse() * p.rotation).scaled_axis();
    Vector6::new(t.x, t.y, t.z, r.x, r.y, r.z)
}

/// Normalised distance between two poses for merging: max(Δt / merge_pos, θ / merge_rot).
fn merge_dist(a: &Isometry3<f64>, b: &Isometry3<f64>, p: &EstimateParams) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).norm() / p.merge_pos;
    let dr = rot_angle_dot(&a.rotation, &b.rotation) / p.merge_rot_deg.to_radians();
    dt.max(dr)
}

/// Mean-shift modes started from the `params.starts` heaviest particles, as
/// (mode, density), densest first.
fn modes(belief: &Belief, params: &EstimateParams) -> Vec<(Isometry3<f64>, f64)> {
    let kernel = PoseKernel {
        h_pos: params.bandwidth_pos,
        h_rot: params.bandwidth_rot_deg.to_radians(),
    };
    let (poses, weights) = (belief.poses(), belief.weights());
    let mut out: Vec<_> = belief
        .top(params.starts)
        .iter()
        .map(|s| kernel.mean_shift(&poses, &weights, s.pose, params.iters))
        .collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

/// The kernel and merge scales for `belief`: the defaults, widened to
/// Silverman's rule of thumb when the belief is broader than they suit.
///
/// The defaults (1.5 cm, 12°) fit the surflet-pair beliefs of a good
/// calibration (millimetre spread). A belief spread by a centimetre-scale
/// calibration error (σ ≈ 4 cm per axis at 6 cm) holds only a few particles
/// per 1.5 cm kernel, so its mean-shift modes are sampling noise: measured
/// with `examples/initial_error.rs`, the estimate then lands 1–3 cm farther
/// from the truth than the fit it was spread from. Silverman's bandwidth for
/// N samples in d = 6 dimensions, `h = σ · (4 / ((d + 2) N))^(1/(d+4))`
/// (Silverman 1986, eq. 4.14), with σ the belief's per-axis spread, scales
/// with the belief; the merge thresholds keep their ratio to the bandwidth.
/// For a millimetre belief the defaults are larger and stay as they are.
pub fn adapted_params(belief: &Belief, params: &EstimateParams) -> EstimateParams {
    let Some(best) = belief.best() else {
        return *params;
    };
    let n = belief.len().max(1) as f64;
    let d = 6.0;
    let factor = (4.0 / ((d + 2.0) * n)).powf(1.0 / (d + 4.0));
    let spread = belief.spread(&best.pose);
    let per_axis = 1.0 / 3f64.sqrt();
    let h_pos = factor * spread.position_std * per_axis;
    let h_rot = factor * spread.mean_angle_deg * per_axis;
    let scale_pos = (h_pos / params.bandwidth_pos).max(1.0);
    let scale_rot = (h_rot / params.bandwidth_rot_deg).max(1.0);
    EstimateParams {
        bandwidth_pos: params.bandwidth_pos * scale_pos,
        merge_pos: params.merge_pos * scale_pos,
        bandwidth_rot_deg: params.bandwidth_rot_deg * scale_rot,
        merge_rot_deg: params.merge_rot_deg * scale_rot,
        ..*params
    }
}

/// Estimates one pose from `belief` with the [`adapted_params`] scales.
/// None for an empty belief.
pub fn estimate(
    belief: &Belief,
    estimator: Estimator,
    params: &EstimateParams,
) -> Option<Estimate> {
    if belief.is_empty() {
        return None;
    }
    let params = &adapted_params(belief, params);
    let modes = modes(belief, params);
    match estimator {
        Estimator::MeanShift => Some(Estimate {
            pose: modes.first()?.0,
            clusters: Vec::new(),
        }),
        Estimator::MeanShiftClustering => {
            let clusters = clusters(belief, &modes, params);
            Some(Estimate {
                pose: clusters.first()?.mean,
                clusters,
            })
        }
    }
}

/// §7.3.1. Agglomerative (hierarchical) clustering of the modes: repeatedly
/// merge the two closest clusters while their centres are within the merge
/// thresholds; each particle then joins the nearest centre. Clusters come back
/// sorted by |C|/Σ|C_j| · s_C, best first.
///
/// The thesis prints s_C = Σ_k w_k exp(+‖c − p_k‖_Q) with ‖a‖_Q = aᵀQa and Q the
/// particle covariance. Taken literally the exponent grows with distance, so
/// the cluster *farthest* from the particles would score best, and aᵀQa has
/// units of m⁴ — contradicting the text ("how well the estimate represents the
/// entire set of particles"). We implement the Gaussian it evidently means:
/// s_C = Σ_k w_k exp(−½ Δᵀ Q⁻¹ Δ), Δ = Δ(c, p_k) in (m, rad), Q the weighted
/// 6×6 covariance of the particles about their weighted mean, plus a small
/// ridge (1 mm², 1°²) so a collapsed belief stays invertible.
fn clusters(
    belief: &Belief,
    modes: &[(Isometry3<f64>, f64)],
    params: &EstimateParams,
) -> Vec<Cluster> {
    let groups = agglomerate(modes, params);
    let members = nearest_members(belief, &groups, params);
    let q_inv = particle_precision(belief);
    let total = belief.len() as f64;
    let mut out: Vec<(f64, Cluster)> = groups
        .into_iter()
        .zip(members)
        .filter(|(_, m)| !m.is_empty())
        .map(|(centre, members)| ranked_cluster(belief, centre, members, &q_inv, total))
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out.into_iter().map(|(_, c)| c).collect()
}

/// The centres of the agglomerated modes: while two groups are within the
/// merge thresholds, the closest two merge; each group keeps its densest
/// mode as centre.
fn agglomerate(modes: &[(Isometry3<f64>, f64)], params: &EstimateParams) -> Vec<Isometry3<f64>> {
    let mut groups: Vec<Isometry3<f64>> = modes.iter().map(|m| m.0).collect();
    loop {
        let mut best: Option<(usize, usize, f64)> = None;
        for i in 0..groups.len() {
            for j in i + 1..groups.len() {
                let d = merge_dist(&groups[i], &groups[j], params);
                if d < 1.0 && best.map_or(true, |b| d < b.2) {
                    best = Some((i, j, d));
                }
            }
        }
        let Some((_, j, _)) = best else { break };
        // i < j and modes are densest first, so group i keeps its centre.
        groups.remove(j);
    }
    groups
}

/// The particles (indices) nearest to each centre of `groups`.
fn nearest_members(
    belief: &Belief,
    groups: &[Isometry3<f64>],
    params: &EstimateParams,
) -> Vec<Vec<usize>> {
    let mut members = vec![Vec::new(); groups.len()];
    for (k, p) in belief.particles.iter().enumerate() {
        let c = (0..groups.len())
            .min_by(|&a, &b| {
                merge_dist(&groups[a], &p.pose, params)
                    .total_cmp(&merge_dist(&groups[b], &p.pose, params))
            })
            .expect("at least one mode");
        members[c].push(k);
    }
    members
}

/// Q⁻¹: the inverse of the particle covariance Q (6×6) about the weighted
/// mean, plus the ridge (identity if Q is singular all the same).
fn particle_precision(belief: &Belief) -> Matrix6<f64> {
    let best = belief.best().expect("non-empty belief").pose;
    let mean = weighted_mean(
        belief.particles.iter().map(|p| (p.pose, p.weight)),
        &best.rotation,
    )
    .unwrap_or(best);
    let mut q = Matrix6::zeros();
    for p in &belief.particles {
        let d = delta(&mean, &p.pose);
        q += d * d.transpose() * p.weight;
    }
    let ridge = Vector6::new(1e-6, 1e-6, 1e-6, 3e-4, 3e-4, 3e-4);
    q += Matrix6::from_diagonal(&ridge);
    q.try_inverse().unwrap_or_else(Matrix6::identity)
}

/// The cluster of `members` around `centre` with its rank |C|/`total` · s_C.
fn ranked_cluster(
    belief: &Belief,
    centre: Isometry3<f64>,
    members: Vec<usize>,
    q_inv: &Matrix6<f64>,
    total: f64,
) -> (f64, Cluster) {
    let score: f64 = belief
        .particles
        .iter()
        .map(|p| {
            let d = delta(&centre, &p.pose);
            p.weight * (-0.5 * (d.transpose() * q_inv * d)[(0, 0)]).exp()
        })
        .sum();
    let mean = weighted_mean(
        members
            .iter()
            .map(|&k| (belief.particles[k].pose, belief.particles[k].weight)),
        &centre.rotation,
    )
    .unwrap_or(centre);
    let rank = members.len() as f64 / total * score;
    (
        rank,
        Cluster {
            centre,
            mean,
            members,
            score,
        },
    )
}
