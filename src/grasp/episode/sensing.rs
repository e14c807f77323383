//! The episode's sensing and belief steps: what the robot senses when an
//! execution ends (a detected contact, Alg. 5; the closed hand's servo
//! torques, §7.3.6) as a [`ContactObservation`], and the belief update it
//! feeds (§6.4.4). A different sensor or filter replaces these two steps.

use nalgebra::Isometry3;

use super::{estimate_of, Episode};
use crate::belief::moves::rejuvenate;
use crate::belief::observation::{ContactModel, Touched};
use crate::belief::update::{gate, update, ContactObservation, UpdateParams};
use crate::grasp::execution::contact::{classify_detection, Detection};
use crate::grasp::execution::execute::{ExecStatus, Execution};
use crate::grasp::scenario::Scenario;
use crate::grasp::strategy::{BeliefSnapshot, Iteration, IterationEnd};
use crate::mujoco::Data;

impl Episode<'_> {
    /// What the robot senses after executing: a detected contact (classified
    /// table / object by the finger's height), the target grasp reached
    /// (None), the open-loop end (None), too few fingers on the object, or
    /// a completed probing closing (`probing`).
    pub(super) fn sense(
        &mut self,
        exec: &Execution,
        detection: Option<Detection>,
        path: Vec<Vec<Isometry3<f64>>>,
        probing: bool,
        it: &mut Iteration,
    ) -> Option<ContactObservation> {
        let (s, params) = (self.s, self.params);
        let tips = || {
            s.world
                .fingertip_poses(&self.data)
                .map(|t| t.to_vec())
                .unwrap_or_default()
        };
        match (&exec.status, detection) {
            (ExecStatus::Stopped, Some(det)) => {
                it.end = IterationEnd::Contact;
                let tips = tips();
                let tip_z: [f64; 5] =
                    std::array::from_fn(|f| tips.get(f).map_or(f64::INFINITY, |t| t.translation.z));
                let (on_object, touched) =
                    classify_detection(&det, &tip_z, 0.0, params.table_margin);
                it.fingers = det.fingers;
                it.touched = Some(touched);
                Some(ContactObservation {
                    tips,
                    contact: on_object.to_vec(),
                    touched,
                    path,
                    fingers: self.finger_shapes(),
                })
            }
            _ if !self.strategy.replans() => {
                it.end = IterationEnd::OpenLoop;
                None
            }
            _ if probing => {
                let sensed = sensed_fingers(s, &self.data, params.grasp_contact_torque);
                it.fingers = sensed;
                it.end = IterationEnd::Probe;
                it.touched = sensed.iter().any(|&f| f).then_some(Touched::Object);
                Some(self.closing_observation(&sensed, path))
            }
            _ => {
                let sensed = sensed_fingers(s, &self.data, params.grasp_contact_torque);
                it.fingers = sensed;
                let mismatch = || {
                    if it.index >= params.max_iterations.max(1) {
                        return false; // the last iteration lifts
                    }
                    (params.check_holding && !s.object.grasp.held_by(&sensed))
                        || (params.grasp_check_m.is_finite()
                            && self.grasp_mismatch(&sensed, params.grasp_check_m))
                };
                if sensed[0] && sensed[1..].iter().any(|&f| f) && !mismatch() {
                    it.end = IterationEnd::GraspReached;
                    it.touched = Some(Touched::Object);
                    // judged again under the belief updated with this closing
                    (params.confirm_grasp.is_some() && it.index < params.max_iterations.max(1))
                        .then(|| self.closing_observation(&sensed, path))
                } else {
                    it.end = if sensed[0] && sensed[1..].iter().any(|&f| f) {
                        IterationEnd::GraspMismatch
                    } else {
                        IterationEnd::TooFewContacts
                    };
                    it.touched = sensed.iter().any(|&f| f).then_some(Touched::Object);
                    Some(self.closing_observation(&sensed, path))
                }
            }
        }
    }

    /// The readings at the end of a completed closing, an observation of
    /// the object: which fingers sense it, where the fingertips and links are.
    pub(super) fn closing_observation(
        &self,
        sensed: &[bool; 5],
        path: Vec<Vec<Isometry3<f64>>>,
    ) -> ContactObservation {
        ContactObservation {
            tips: self
                .s
                .world
                .fingertip_poses(&self.data)
                .map(|t| t.to_vec())
                .unwrap_or_default(),
            contact: sensed.to_vec(),
            touched: Touched::Object,
            path,
            fingers: self.finger_shapes(),
        }
    }

    /// Do the closed fingers disagree with the estimate the plan was made
    /// for ([`StrategyParams::grasp_check_m`]): a sensed finger farther than
    /// `tol` from the estimated object, or an unsensed one deeper than `tol`
    /// inside it?
    pub(super) fn grasp_mismatch(&self, sensed: &[bool; 5], tol: f64) -> bool {
        let Ok(fingers) = self.s.world.finger_spheres(&self.data) else {
            return false;
        };
        let est = &self.score.0;
        fingers.iter().zip(sensed).any(|(f, &touch)| {
            let gap = self.om.finger_signed_gap(f, est);
            if touch {
                gap > tol
            } else {
                gap < -tol
            }
        })
    }

    /// The fingers' link spheres for the finger-link contact model (empty
    /// with the fingertip model, or when the pose cannot be read).
    pub(super) fn finger_shapes(&self) -> Vec<Vec<(nalgebra::Point3<f64>, f64)>> {
        if self.params.update.contact_model != ContactModel::FingerLinks {
            return Vec::new();
        }
        self.s
            .world
            .finger_spheres(&self.data)
            .map(|f| f.to_vec())
            .unwrap_or_default()
    }

    /// The belief update on an observation (§6.4.4), gated around the
    /// estimate `est`; the new estimate.
    pub(super) fn update(
        &mut self,
        obs: &ContactObservation,
        est: &Isometry3<f64>,
        it: &mut Iteration,
    ) -> Isometry3<f64> {
        let (s, params) = (self.s, self.params);
        let before = params.keep_beliefs.then(|| self.belief.poses());
        gate(&mut self.belief, est, params.update.max_recovery_shift);
        let update_params = UpdateParams {
            moves: if self.history.is_some() {
                params.update.moves
            } else {
                0
            },
            ..params.update
        };
        let report = update(
            &mut self.belief,
            &self.om,
            obs,
            &update_params,
            &mut self.rng,
        );
        if !report.skipped {
            self.belief = s.rest.project(&self.belief);
            if let (Some(history), Some(prior)) = (self.history.as_mut(), s.prior.as_ref()) {
                history.push(obs, &update_params);
                rejuvenate(
                    &mut self.belief,
                    prior,
                    history,
                    &self.om,
                    &update_params,
                    &mut self.rng,
                );
            }
            if let Some(reset) = self.reset.as_mut() {
                reset.observe(&self.om, obs, report.ln_evidence, &update_params);
                if reset.check(
                    &mut self.belief,
                    est,
                    params.update.max_recovery_shift,
                    &update_params,
                    &mut self.rng,
                ) {
                    self.belief = s.rest.project(&self.belief);
                    it.reset = true;
                }
            }
        }
        it.updated = !report.skipped;
        it.recovered = report.recovered;
        it.ess = report.ess;
        let est_after = estimate_of(s, &self.belief, &mut self.rng.clone());
        let truth_now = s.world.object_pose(&self.data).unwrap_or(s.truth);
        it.error_after = s.error(&est_after, &truth_now);
        self.score = (est_after, truth_now);
        if let Some(before) = before {
            it.snapshot = Some(BeliefSnapshot {
                before,
                after: self.belief.poses(),
                estimate_before: *est,
                estimate_after: est_after,
                truth: truth_now,
                tips: obs.tips.clone(),
                contact: obs.contact.clone(),
                // the finger-link model's own shapes, read once
                fingers: if obs.has_fingers() {
                    obs.fingers.clone()
                } else {
                    s.world
                        .finger_spheres(&self.data)
                        .map(|f| f.to_vec())
                        .unwrap_or_default()
                },
            });
        }
        est_after
    }
}

/// Fingers whose flexion servos hold at least `threshold` N m.
fn sensed_fingers(s: &Scenario, data: &Data, threshold: f64) -> [bool; 5] {
    let Ok(tau) = s.world.hand_torques(data) else {
        return [false; 5];
    };
    std::array::from_fn(|f| tau[3 * f + 1].abs() >= threshold || tau[3 * f + 2].abs() >= threshold)
}
