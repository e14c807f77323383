//! The PRM's A* cost, eqs. 6.4–6.7.
//!
//! ```text
//! c(x')  = c1(x, x_root) + c2(x, x', x̂_goal)                              (6.4)
//! c2     = α·d_bound(x,x')   + β·d(x', x̂_goal)   + γ·d_cfg(x')    plain    (6.5)
//! c̄2     = α·J·d_bound(x,x') + β·d_A(x', x̂_goal) + γ·d_cfg(x')    IG       (6.6)
//! J      = 1/(k−1)·Σ_{i≥2} exp(−‖h(x',pⁱ) − h(x',p¹)‖₂)                   (6.7)
//! ```
//!
//! How we map this onto A*: the *edge* cost of x → x' is
//! `α·[J]·d_bound(x,x') + γ·d_cfg(x')`, the cost-to-come `c1` is the sum of
//! edge costs from the root ("cumulative travelled distances"), and the
//! *heuristic* is `β·d(x', x̂_goal)` (or `β·d_A`). So A*'s `f = g + h` is
//! exactly `c1 + c2`. As the thesis notes, with J < 1 the heuristic is not
//! admissible; the search is then a weighted A* that prefers informative
//! edges.
//!
//! Distances live in the **wrist workspace**: `W(x)` is the wrist pose after
//! kinematics, and `d(a, b) = ‖t_a − t_b‖ + w_r·∠(R_a, R_b)` (m, with w_r in
//! m/rad) is the thesis's "linear combination of rotational and translational
//! distances". `d_A` uses the hypotheses' diagonal covariance on the tangent
//! `[Δt ; w_r·ω]` of the wrist pose about the goal's (see
//! [`Hypotheses::mahalanobis_norm`]) — the object's pose uncertainty shapes
//! how far the wrist is from where the grasp would be.
//!
//! Neighbours (d_bound): the thesis fixes the threshold to 0.01 on Golem's
//! internal scale, which we cannot reproduce; in metres a 0.01 ball holds no
//! roadmap neighbour at ~1,000 samples (measured on the test arm: 0 edges
//! among 476 arm-roadmap nodes, status `NoPath`; test
//! `literal_thesis_neighbour_threshold_disconnects_roadmap`). We therefore implement `Neighbour(x)` as the
//! `k_neighbours` nearest roadmap nodes in configuration space (see `prm`)
//! **whose wrist distance d is ≤ [`CostParams::neighbour_distance`]**;
//! `d_bound = d` for those and `+∞` otherwise. Setting
//! `neighbour_distance = 0.01` gives the thesis's literal rule.

use nalgebra::{Isometry3, Vector6};

use crate::belief::hypotheses::{Hypotheses, MahalanobisScale};
use crate::belief::observation::{information_factor, ContactModel, ObservationModel};
use crate::grasp::planning::space::Features;

/// Plain (MYCROFT, eq. 6.5) or information-gain (IR3ne, eq. 6.6) cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CostKind {
    #[default]
    Plain,
    InformationGain,
}

/// Weights and thresholds of the cost — the one documented place.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostParams {
    pub kind: CostKind,
    /// α ≥ 0: weight of the travelled workspace distance (per m).
    pub alpha: f64,
    /// β ≥ 0: weight of the distance to the goal (heuristic).
    pub beta: f64,
    /// γ ≥ 0: weight of the joint-limit penalty d_cfg ∈ [0, 1].
    pub gamma: f64,
    /// w_r (m/rad) converting wrist rotation into the combined distance;
    /// 0.1 makes 1 rad count like 10 cm.
    pub rotation_weight: f64,
    /// Fraction of each joint range near either limit where d_cfg rises
    /// quadratically from 0 to 1, in (0, 0.5].
    pub joint_limit_margin: f64,
    /// Neighbour threshold on d (m), see the module doc.
    pub neighbour_distance: f64,
    /// Which readings J compares (eq. 6.7's `h`): the fingertip pads of
    /// §6.4.1 (the default) or each finger's links
    /// ([`crate::belief::observation::ObservationModel::finger_likelihood`]),
    /// the belief update's model.
    pub contact_model: ContactModel,
    /// How d_A normalises the hypotheses' covariance (IG cost only).
    pub mahalanobis_scale: MahalanobisScale,
}

impl Default for CostParams {
    fn default() -> Self {
        CostParams {
            kind: CostKind::Plain,
            alpha: 1.0,
            beta: 1.0,
            gamma: 0.05,
            rotation_weight: 0.1,
            joint_limit_margin: 0.1,
            neighbour_distance: 0.5,
            contact_model: ContactModel::Fingertip,
            mahalanobis_scale: MahalanobisScale::Mean,
        }
    }
}

/// Per-node terms, computed once per roadmap node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeCost {
    /// J(·, x') of eq. 6.7 (1 without hypotheses).
    pub information: f64,
    /// d_cfg(x').
    pub limits: f64,
    /// β·d(x', x̂_goal) or β·d_A(x', x̂_goal): the A* heuristic.
    pub to_goal: f64,
}

/// The cost of eqs. 6.4–6.7 for one planning query.
#[derive(Debug, Clone)]
pub struct Cost {
    pub params: CostParams,
    ranges: Vec<(f64, f64)>,
    info: Option<(Hypotheses, ObservationModel)>,
}

impl Cost {
    /// A cost over a configuration space with joint `ranges`. With
    /// hypotheses and an observation model J is computed (and reported as
    /// Σ(1−J) in both modes); only `CostKind::InformationGain` uses it.
    pub fn new(
        params: CostParams,
        ranges: Vec<(f64, f64)>,
        info: Option<(Hypotheses, ObservationModel)>,
    ) -> Self {
        Cost {
            params,
            ranges,
            info,
        }
    }

    pub fn ranges(&self) -> &[(f64, f64)] {
        &self.ranges
    }

    pub fn has_information(&self) -> bool {
        self.info.is_some()
    }

    /// d(a, b) = ‖Δt‖ + w_r·angle (m).
    pub fn workspace_distance(&self, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
        (a.translation.vector - b.translation.vector).norm()
            + self.params.rotation_weight * a.rotation.angle_to(&b.rotation)
    }

    /// d_bound(x, x') of eq. 6.5: d for neighbours, +∞ otherwise.
    pub fn d_bound(&self, a: &Features, b: &Features) -> f64 {
        let d = self.workspace_distance(&a.wrist, &b.wrist);
        if d <= self.params.neighbour_distance {
            d
        } else {
            f64::INFINITY
        }
    }

    /// d_cfg(x) ∈ [0, 1]: mean over joints of ((m − u)/m)² where u is the
    /// normalised distance to the nearer limit and m the margin (0 if u ≥ m).
    pub fn d_cfg(&self, q: &[f64]) -> f64 {
        if q.is_empty() {
            return 0.0;
        }
        let m = self.params.joint_limit_margin.clamp(1e-6, 0.5);
        let s: f64 = q
            .iter()
            .zip(&self.ranges)
            .map(|(&v, &(lo, hi))| {
                let span = (hi - lo).max(1e-12);
                let u = ((v - lo) / span).min((hi - v) / span).max(0.0);
                if u >= m {
                    0.0
                } else {
                    ((m - u) / m).powi(2)
                }
            })
            .sum();
        s / q.len() as f64
    }

    /// J(x, x', p^{1:k}) of eq. 6.7 with `h_t(x,x',pⁱ) = h(x',pⁱ)` (as the
    /// thesis implements it): 1 without hypotheses. `h` stacks the
    /// fingertips' or the fingers' likelihoods ([`CostParams::contact_model`];
    /// the finger-link model needs [`Features::fingers`]).
    pub fn information(&self, f: &Features) -> f64 {
        match &self.info {
            None => 1.0,
            Some((hyp, obs)) => {
                let hs: Vec<Vec<f64>> = match self.params.contact_model {
                    ContactModel::Fingertip => {
                        hyp.poses.iter().map(|p| obs.h(&f.fingertips, p)).collect()
                    }
                    ContactModel::FingerLinks => hyp
                        .poses
                        .iter()
                        .map(|p| {
                            f.fingers
                                .iter()
                                .map(|s| obs.finger_likelihood(s, p))
                                .collect()
                        })
                        .collect(),
                };
                information_factor(&hs)
            }
        }
    }

    /// d(x', x̂_goal) (plain) or d_A(x', x̂_goal) (IG), unweighted.
    pub fn goal_distance(&self, f: &Features, goal: &Features) -> f64 {
        match (&self.info, self.params.kind) {
            (Some((hyp, _)), CostKind::InformationGain) => {
                let xi = crate::belief::hypotheses::tangent(&goal.wrist, &f.wrist);
                let w = self.params.rotation_weight;
                let xi = Vector6::new(xi[0], xi[1], xi[2], w * xi[3], w * xi[4], w * xi[5]);
                hyp.mahalanobis_norm_by(&xi, self.params.mahalanobis_scale)
            }
            _ => self.workspace_distance(&f.wrist, &goal.wrist),
        }
    }

    /// Factor on the A* heuristic β·d for a roadmap whose nodes have the
    /// given J values: 1 for the plain cost, J_min for IG (edges cost at
    /// least α·J_min·d there, so β·J_min·d keeps the search from overrunning
    /// the discounted, informative paths).
    pub fn heuristic_scale(&self, js: impl Iterator<Item = f64>) -> f64 {
        match self.params.kind {
            CostKind::Plain => 1.0,
            CostKind::InformationGain => js.fold(1.0, f64::min).clamp(1e-3, 1.0),
        }
    }

    /// The per-node terms for configuration `q` with features `f`.
    pub fn node(&self, q: &[f64], f: &Features, goal: &Features) -> NodeCost {
        NodeCost {
            information: self.information(f),
            limits: self.d_cfg(q),
            to_goal: self.params.beta * self.goal_distance(f, goal),
        }
    }

    /// The A* edge cost x → x': α·[J̄]·d_bound + γ·d_cfg(x'); +∞ for
    /// non-neighbours. `bounded = false` drops the neighbour cut-off (used by
    /// the smoother to price shortcuts with the same terms).
    ///
    /// J̄ = (J(x) + J(x'))/2, the trapezoid estimate of J along the edge,
    /// where the thesis takes J(x') alone (`h_t(x,x',p) = h(x',p)`). With
    /// J(x') alone one long edge that *ends* next to the object is discounted
    /// over its whole length, so the cheapest IG path (and every IG shortcut
    /// of the smoother) was the straight line into the informative region —
    /// the same path as the plain cost (measured on the 21-DoF jug: identical
    /// trajectories in 3/3 seeds). The trapezoid rewards length actually
    /// travelled where J is small. The approach edges into x_open, which run
    /// through the region where J changes fastest, are priced by this edge
    /// travel α·J̄·d summed over the segment sampled at the PRM's edge
    /// resolution, plus γ·d_cfg of the end once, as for any edge
    /// (`prm::plan_with_approaches`), not by their end points.
    pub fn edge(
        &self,
        a: &Features,
        b: &Features,
        na: &NodeCost,
        nb: &NodeCost,
        bounded: bool,
    ) -> f64 {
        let d = if bounded {
            self.d_bound(a, b)
        } else {
            self.workspace_distance(&a.wrist, &b.wrist)
        };
        self.travel(d, na, nb) + self.params.gamma * nb.limits
    }

    /// α·[J̄]·d: the travel part of [`Self::edge`] for a step of workspace
    /// length `d` between nodes with terms `na`, `nb`.
    pub fn travel(&self, d: f64, na: &NodeCost, nb: &NodeCost) -> f64 {
        let j = match self.params.kind {
            CostKind::Plain => 1.0,
            CostKind::InformationGain => 0.5 * (na.information + nb.information),
        };
        self.params.alpha * j * d
    }
}
