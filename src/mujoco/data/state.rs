//! Saving and restoring a [`Data`]'s simulation state.

use std::sync::Arc;

use super::{ffi, handlers, Data, MjError, MjResult, NWARN};

/// Everything `mj_step` depends on: restoring it makes the next rollout bitwise
/// identical to the one that followed the save (shared/MUJOCO-2.2.md).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub time: f64,
    pub qpos: Vec<f64>,
    pub qvel: Vec<f64>,
    pub act: Vec<f64>,
    pub ctrl: Vec<f64>,
    pub qfrc_applied: Vec<f64>,
    pub xfrc_applied: Vec<f64>,
    pub mocap_pos: Vec<f64>,
    pub mocap_quat: Vec<f64>,
    pub qacc_warmstart: Vec<f64>,
}

impl Data {
    /// Saves the full simulation state.
    pub fn save(&self) -> State {
        State {
            time: self.time(),
            qpos: self.qpos().to_vec(),
            qvel: self.qvel().to_vec(),
            act: self.act().to_vec(),
            ctrl: self.ctrl().to_vec(),
            qfrc_applied: self.qfrc_applied().to_vec(),
            xfrc_applied: self.xfrc_applied().to_vec(),
            mocap_pos: self.mocap_pos().to_vec(),
            mocap_quat: self.mocap_quat().to_vec(),
            qacc_warmstart: self.qacc_warmstart().to_vec(),
        }
    }

    /// [`Data::save`] into an existing `State`, reusing its buffers (no
    /// allocation once `s` has the model's sizes).
    pub fn save_into(&self, s: &mut State) {
        fn put(dst: &mut Vec<f64>, src: &[f64]) {
            dst.clear();
            dst.extend_from_slice(src);
        }
        s.time = self.time();
        put(&mut s.qpos, self.qpos());
        put(&mut s.qvel, self.qvel());
        put(&mut s.act, self.act());
        put(&mut s.ctrl, self.ctrl());
        put(&mut s.qfrc_applied, self.qfrc_applied());
        put(&mut s.xfrc_applied, self.xfrc_applied());
        put(&mut s.mocap_pos, self.mocap_pos());
        put(&mut s.mocap_quat, self.mocap_quat());
        put(&mut s.qacc_warmstart, self.qacc_warmstart());
    }

    /// Restores a state saved from a Data of the same model (resets first if poisoned).
    /// Derived quantities (poses, contacts) are stale until `forward`.
    pub fn restore(&mut self, s: &State) -> MjResult<()> {
        let check = |what: &str, got: usize, want: usize| {
            if got == want {
                Ok(())
            } else {
                Err(MjError::InvalidArgument(format!(
                    "state {what} has {got} values, model needs {want}"
                )))
            }
        };
        check("qpos", s.qpos.len(), self.qpos().len())?;
        check("qvel", s.qvel.len(), self.qvel().len())?;
        check("act", s.act.len(), self.act().len())?;
        check("ctrl", s.ctrl.len(), self.ctrl().len())?;
        check(
            "qfrc_applied",
            s.qfrc_applied.len(),
            self.qfrc_applied().len(),
        )?;
        check(
            "xfrc_applied",
            s.xfrc_applied.len(),
            self.xfrc_applied().len(),
        )?;
        check("mocap_pos", s.mocap_pos.len(), self.mocap_pos().len())?;
        check("mocap_quat", s.mocap_quat.len(), self.mocap_quat().len())?;
        check(
            "qacc_warmstart",
            s.qacc_warmstart.len(),
            self.qacc_warmstart().len(),
        )?;
        if self.poisoned {
            let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
            // SAFETY: as in `reset`.
            handlers::guard("mj_resetData", || unsafe { ffi::mj_resetData(m, d) })?;
            self.poisoned = false;
        }
        self.set_time(s.time);
        self.qpos_mut().copy_from_slice(&s.qpos);
        self.qvel_mut().copy_from_slice(&s.qvel);
        self.act_mut().copy_from_slice(&s.act);
        self.ctrl_mut().copy_from_slice(&s.ctrl);
        self.qfrc_applied_mut().copy_from_slice(&s.qfrc_applied);
        self.xfrc_applied_mut().copy_from_slice(&s.xfrc_applied);
        self.mocap_pos_mut().copy_from_slice(&s.mocap_pos);
        self.mocap_quat_mut().copy_from_slice(&s.mocap_quat);
        self.qacc_warmstart_mut().copy_from_slice(&s.qacc_warmstart);
        for i in 0..NWARN {
            self.seen_warnings[i] = self.raw().warning[i].number;
        }
        Ok(())
    }

    /// Copies the whole state of `src` (same model) into self, like `mj_copyData`.
    pub fn copy_from(&mut self, src: &Data) -> MjResult<()> {
        if !Arc::ptr_eq(&self.model, &src.model) {
            return Err(MjError::InvalidArgument(
                "copy_from needs Data of the same Model".into(),
            ));
        }
        let s = src.save();
        self.restore(&s)
    }
}
