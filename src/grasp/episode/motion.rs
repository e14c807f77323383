//! The episode's moves between plans: backing off along the executed path,
//! retreating to x_root, and the squeeze and lift at a reached grasp.

use nalgebra::Isometry3;

use super::Episode;
use crate::grasp::execution::backoff::{backoff_path, executed_prefix};
use crate::grasp::execution::execute::{execute, ExecStatus, Execution, NoMonitor};
use crate::grasp::execution::lift::lift;
use crate::grasp::execution::quality::grasp_quality;
use crate::grasp::planning::planner::PlanResult;
use crate::grasp::strategy::{Iteration, ReplanFrom, RunStatus};

impl Episode<'_> {
    /// Backs off along the executed path and sets where the next plan
    /// starts; false when the simulation failed on the way. The path goes
    /// back at least to where the closing began (after a closing) or to
    /// `clear_progress`, where the robot was before an approach contact
    /// ([`super::CLEAR_BEFORE_DETECTION`]).
    pub(super) fn back_off(
        &mut self,
        plan: &PlanResult,
        exec: &Execution,
        clear_progress: Option<f64>,
        est_after: &Isometry3<f64>,
        it: &mut Iteration,
    ) -> bool {
        let (s, params) = (self.s, self.params);
        let closing = plan
            .closing_index
            .filter(|&c| exec.progress > c as f64)
            .map(|c| c as f64);
        let (executed, back_to) = executed_prefix(
            &plan.trajectory,
            exec.progress,
            &exec.final_q,
            closing.or(clear_progress),
        );
        let back = backoff_path(
            &s.cloud,
            &self.robot,
            &executed,
            &self.ranges,
            est_after,
            params.replan_from == ReplanFrom::Safe,
            back_to,
        );
        if back.len() >= 2 {
            let e = execute(
                &s.world,
                &mut self.data,
                &back,
                &params.exec,
                &mut NoMonitor,
            );
            it.exec_steps += e.steps;
            if let ExecStatus::SimulationError(_) = e.status {
                return false;
            }
        }
        self.trail.extend(executed);
        self.trail.extend(back.iter().cloned());
        self.trail.dedup();
        self.x = back.last().cloned().unwrap_or_else(|| self.x_root.clone());
        true
    }

    /// Goes back along the trail to x_root (the way the robot came, so free
    /// of the object as it was); false when the simulation failed.
    pub(super) fn retreat(&mut self, it: &mut Iteration) -> bool {
        let mut back: Vec<Vec<f64>> = self.trail.iter().rev().cloned().collect();
        back.push(self.x_root.clone());
        back.dedup();
        if back.len() >= 2 {
            let e = execute(
                &self.s.world,
                &mut self.data,
                &back,
                &self.params.exec,
                &mut NoMonitor,
            );
            it.exec_steps += e.steps;
            if let ExecStatus::SimulationError(_) = e.status {
                return false;
            }
        }
        it.retreated = true;
        self.trail.clear();
        self.x = self.x_root.clone();
        true
    }

    /// Squeezes and lifts at the reached grasp: quality, success, status.
    pub(super) fn lift(&mut self) {
        let (s, params) = (self.s, self.params);
        self.out.quality = grasp_quality(&s.world, &self.data, &params.quality).ok();
        let l = lift(&s.world, &mut self.data, &params.lift);
        self.out.success = l.success;
        self.out.status = if l.success {
            RunStatus::Success
        } else {
            RunStatus::LiftFailed
        };
        self.out.lift = Some(l);
    }
}
