//! The information of a guarded move's first contact: an option of the
//! information-gain planner ([`ApproachChoice::FirstContact`]) that chooses
//! among whole candidate approaches by what each would tell the robot.
//!
//! Eq. 6.7's J scores each configuration by how much the hypotheses
//! disagree about a contact *there*; it is non-zero only within d_max of a
//! surface, so along a 10 cm approach it barely moves the A* search
//! (`results/ig_leverage.md`). This criterion scores a candidate move by the
//! observation the guarded move would end with under each planning
//! hypothesis p¹…pᵏ (§6.3.1), and prefers the move whose predicted
//! observations differ most between the hypotheses: the expected
//! information gain of a noise-free observation about which hypothesis is
//! true, which is the entropy of the predicted observation. This is how
//! Hsiao, Kaelbling & Lozano-Pérez (Task-driven tactile exploration, RSS
//! 2010) choose among world-relative trajectories.
//!
//! The prediction, per hypothesis p^z (equal weights, as the hypotheses are
//! drawn by weight): the move, densified at the PRM's edge resolution, is
//! swept with the links' bounds at ρ_term against the model cloud posed at
//! p^z. The observation is
//! * the first link that would touch and where along the move (one of
//!   [`FirstContactParams::bins`] equal parts of it): the torque detector
//!   stops the arm there; or, if the move is free,
//! * the set of links touching at the closed target grasp x̂_goal: what
//!   the end-of-grasp check senses.
//!
//! A candidate's value is `H = −Σ_o (n_o / k) ln(n_o / k)` over the distinct
//! predicted observations o, each predicted by n_o of the k hypotheses.

use nalgebra::Isometry3;

use crate::grasp::planning::collision::MujocoValidity;

/// How the information-gain planner chooses the approach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ApproachChoice {
    /// By the A* cost alone (eq. 6.6 integrated along each approach; the
    /// thesis's planner and the default).
    #[default]
    Cost,
    /// The approaches (and, when re-planning, the direct guarded move) whose
    /// predicted first contact has the largest entropy over the hypotheses
    /// (module doc); the A* cost chooses among those.
    FirstContact,
}

impl ApproachChoice {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            ApproachChoice::Cost => "cost",
            ApproachChoice::FirstContact => "first-contact",
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "cost" => Ok(ApproachChoice::Cost),
            "first-contact" => Ok(ApproachChoice::FirstContact),
            _ => Err(format!(
                "unknown approach choice {s:?}: expected cost or first-contact"
            )),
        }
    }
}

/// The first-contact criterion's tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstContactParams {
    /// Equal parts of a move that a stop is located in (10: about 1 cm
    /// along the 10 cm approach lines, a few times the detector's stopping
    /// distance).
    pub bins: usize,
}

impl Default for FirstContactParams {
    fn default() -> Self {
        FirstContactParams { bins: 10 }
    }
}

/// One predicted observation of a guarded move.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PredictedContact {
    /// The move stops at the first touch of `link` (index in the cloud
    /// check's links) in part `bin` of the move.
    Touch { link: usize, bin: usize },
    /// The move is free; these links touch at the closed grasp.
    Closed(Vec<usize>),
}

/// The observation the guarded move `line` (configurations, densified) ends
/// with under each of `hyps`, the closed grasp `goal` sensed when the line
/// is free (module doc); `checker` at ρ_term. None when the checker has no
/// cloud or the kinematics fail.
pub fn predict(
    checker: &mut MujocoValidity,
    line: &[Vec<f64>],
    goal: &[f64],
    hyps: &[Isometry3<f64>],
    params: &FirstContactParams,
) -> Option<Vec<PredictedContact>> {
    let mut out: Vec<Option<PredictedContact>> = vec![None; hyps.len()];
    let bins = params.bins.max(1);
    let n = line.len().max(1);
    // the hypotheses whose move has not touched yet, by index
    let mut open: Vec<usize> = (0..hyps.len()).collect();
    for (i, q) in line.iter().enumerate() {
        if open.is_empty() {
            break;
        }
        let poses: Vec<Isometry3<f64>> = open.iter().map(|&z| hyps[z]).collect();
        let hits = checker.first_cloud_link(q, &poses)?;
        for (&z, hit) in open.iter().zip(&hits) {
            if let Some(link) = *hit {
                out[z] = Some(PredictedContact::Touch {
                    link,
                    bin: (i * bins / n).min(bins - 1),
                });
            }
        }
        open.retain(|&z| out[z].is_none());
    }
    out.into_iter()
        .zip(hyps)
        .map(|(o, h)| match o {
            Some(o) => Some(o),
            None => checker.cloud_links(goal, h).map(PredictedContact::Closed),
        })
        .collect()
}

/// The entropy (nats) of the predicted observations, one per equally
/// weighted hypothesis: 0 when all agree, ln k when all differ.
pub fn entropy(predicted: &[PredictedContact]) -> f64 {
    let k = predicted.len() as f64;
    let mut counts: Vec<(&PredictedContact, usize)> = Vec::new();
    for p in predicted {
        match counts.iter_mut().find(|(o, _)| *o == p) {
            Some((_, n)) => *n += 1,
            None => counts.push((p, 1)),
        }
    }
    counts
        .iter()
        .map(|&(_, n)| {
            let f = n as f64 / k;
            -f * f.ln()
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entropy_is_zero_when_the_hypotheses_agree_and_ln_k_when_all_differ() {
        let touch = |link, bin| PredictedContact::Touch { link, bin };
        assert_eq!(entropy(&[touch(1, 2), touch(1, 2), touch(1, 2)]), 0.0);
        let all = [
            touch(1, 2),
            touch(1, 3),
            touch(2, 2),
            PredictedContact::Closed(vec![4]),
        ];
        assert!((entropy(&all) - 4f64.ln()).abs() < 1e-12);
        // two of four agree: −(½ ln ½ + 2 · ¼ ln ¼)
        let half = [
            touch(1, 2),
            touch(1, 2),
            touch(0, 0),
            PredictedContact::Closed(vec![]),
        ];
        let want = -(0.5 * 0.5f64.ln() + 0.5 * 0.25f64.ln());
        assert!((entropy(&half) - want).abs() < 1e-12);
    }

    #[test]
    fn approach_choice_names_parse_back() {
        for c in [ApproachChoice::Cost, ApproachChoice::FirstContact] {
            assert_eq!(ApproachChoice::parse(c.name()), Ok(c));
        }
        let err = ApproachChoice::parse("best").unwrap_err();
        assert!(err.contains("\"best\""), "{err}");
    }
}
