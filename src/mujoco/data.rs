//! `Data`: one simulation state (`mjData`) bound to a shared `Model`.
//! One per thread: `Data` is `Send` but not `Sync`.

use std::cell::Cell;
use std::marker::PhantomData;
use std::ptr::NonNull;
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::Vector3;

use super::error::{MjError, MjResult};
use super::model::{JointType, Model};
use super::{ffi, handlers};

mod contacts;
mod jacobians;
mod poses;
mod state;

pub use contacts::Contact;
pub use poses::{quat_from_mj, quat_to_mj};
pub use state::State;

/// Names of `mjtWarning`, index = warning id.
pub const WARNING_NAMES: [&str; 8] = [
    "near-singular inertia matrix",
    "contact buffer full (raise <size nconmax>)",
    "constraint buffer full (raise <size njmax>)",
    "visual geom buffer full",
    "bad number in qpos",
    "bad number in qvel",
    "bad number in qacc",
    "bad number in ctrl",
];
const NWARN: usize = WARNING_NAMES.len();

/// A simulation state over a shared model.
pub struct Data {
    ptr: NonNull<ffi::mjData>,
    model: Arc<Model>,
    poisoned: bool,
    seen_warnings: [i32; NWARN],
    /// `mj_step` calls made on this Data (see [`Data::steps_taken`]).
    steps_taken: u64,
    /// Wall time spent inside those calls.
    step_time: Duration,
    _not_sync: PhantomData<Cell<()>>,
}

// SAFETY: an mjData is only touched through &mut self / &self of its single owner;
// moving it to another thread is fine (MuJoCo keeps no thread-local state per mjData).
unsafe impl Send for Data {}

macro_rules! data_slices {
    ($( $(#[$doc:meta])* $name:ident, $name_mut:ident : $field:ident [ $count:ident * $w:expr ] ;)*) => {
        impl Data {
            $(
                $(#[$doc])*
                pub fn $name(&self) -> &[f64] {
                    let len = self.model.raw().$count as usize * $w;
                    if len == 0 {
                        return &[];
                    }
                    // SAFETY: mj_makeData allocates `$field` with `$count*$w` doubles for
                    // the life of the mjData; the borrow is tied to &self.
                    unsafe { std::slice::from_raw_parts(self.raw().$field, len) }
                }
                pub fn $name_mut(&mut self) -> &mut [f64] {
                    let len = self.model.raw().$count as usize * $w;
                    if len == 0 {
                        return &mut [];
                    }
                    // SAFETY: as above, and &mut self gives exclusive access.
                    unsafe { std::slice::from_raw_parts_mut(self.raw_mut().$field, len) }
                }
            )*
        }
    };
}

data_slices! {
    /// Generalised positions (nq).
    qpos, qpos_mut: qpos[nq * 1];
    /// Generalised velocities (nv).
    qvel, qvel_mut: qvel[nv * 1];
    /// Actuator activations (na).
    act, act_mut: act[na * 1];
    /// Controls (nu).
    ctrl, ctrl_mut: ctrl[nu * 1];
    /// Applied generalised forces (nv).
    qfrc_applied, qfrc_applied_mut: qfrc_applied[nv * 1];
    /// Applied Cartesian wrenches (nbody × 6).
    xfrc_applied, xfrc_applied_mut: xfrc_applied[nbody * 6];
    /// Mocap positions (nmocap × 3).
    mocap_pos, mocap_pos_mut: mocap_pos[nmocap * 3];
    /// Mocap orientations (nmocap × 4, w x y z).
    mocap_quat, mocap_quat_mut: mocap_quat[nmocap * 4];
    /// Warm-start accelerations (nv).
    qacc_warmstart, qacc_warmstart_mut: qacc_warmstart[nv * 1];
    /// Sensor readings (nsensordata).
    sensordata, sensordata_mut: sensordata[nsensordata * 1];
    /// Actuator forces (nu).
    actuator_force, actuator_force_mut: actuator_force[nu * 1];
    /// Body frame positions (nbody × 3), valid after `forward`.
    xpos, xpos_mut: xpos[nbody * 3];
    /// Body frame orientations (nbody × 4), valid after `forward`.
    xquat, xquat_mut: xquat[nbody * 4];
    /// Geom positions (ngeom × 3), valid after `forward`.
    geom_xpos, geom_xpos_mut: geom_xpos[ngeom * 3];
    /// Geom orientations (ngeom × 9, row-major), valid after `forward`.
    geom_xmat, geom_xmat_mut: geom_xmat[ngeom * 9];
    /// Site positions (nsite × 3), valid after `forward`.
    site_xpos, site_xpos_mut: site_xpos[nsite * 3];
    /// Site orientations (nsite × 9, row-major), valid after `forward`.
    site_xmat, site_xmat_mut: site_xmat[nsite * 9];
    /// Body velocities in com-based coordinates (nbody × 6: rot, lin).
    cvel, cvel_mut: cvel[nbody * 6];
    /// Body centres of mass, world frame (nbody × 3), valid after `forward`/`kinematics`.
    xipos, xipos_mut: xipos[nbody * 3];
}

impl Data {
    /// A fresh state at the model's reference configuration (after `mj_forward`).
    pub fn new(model: Arc<Model>) -> MjResult<Data> {
        // SAFETY: model pointer is valid; mj_makeData returns null on allocation failure.
        let raw = handlers::guard("mj_makeData", || unsafe {
            ffi::mj_makeData(model.as_ptr())
        })?;
        let ptr = NonNull::new(raw).ok_or_else(|| MjError::Engine {
            call: "mj_makeData",
            message: "allocation failed".into(),
        })?;
        let mut d = Data {
            ptr,
            model,
            poisoned: false,
            seen_warnings: [0; NWARN],
            steps_taken: 0,
            step_time: Duration::ZERO,
            _not_sync: PhantomData,
        };
        d.forward()?;
        Ok(d)
    }

    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    fn raw(&self) -> &ffi::mjData {
        // SAFETY: ptr came from mj_makeData and lives until Drop.
        unsafe { self.ptr.as_ref() }
    }

    fn raw_mut(&mut self) -> &mut ffi::mjData {
        // SAFETY: as above, with exclusive access through &mut self.
        unsafe { self.ptr.as_mut() }
    }

    /// True once an engine error or warning was seen; cleared by `reset`/`restore`.
    pub fn is_poisoned(&self) -> bool {
        self.poisoned
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.raw().time
    }

    pub fn set_time(&mut self, t: f64) {
        self.raw_mut().time = t;
    }

    /// Number of active contacts.
    pub fn ncon(&self) -> usize {
        self.raw().ncon.max(0) as usize
    }

    /// Runs one MuJoCo call on this data with error capture and warning polling.
    fn call(
        &mut self,
        name: &'static str,
        f: impl FnOnce(*const ffi::mjModel, *mut ffi::mjData),
    ) -> MjResult<()> {
        if self.poisoned {
            return Err(MjError::Poisoned);
        }
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        if let Err(e) = handlers::guard(name, || f(m, d)) {
            self.poisoned = true;
            return Err(e);
        }
        self.check_warnings(name)
    }

    fn check_warnings(&mut self, call: &'static str) -> MjResult<()> {
        let mut raised = None;
        for (i, stat) in self.raw().warning.iter().enumerate().take(NWARN) {
            if stat.number > self.seen_warnings[i] && raised.is_none() {
                raised = Some((i, stat.lastinfo));
            }
        }
        for i in 0..NWARN {
            self.seen_warnings[i] = self.raw().warning[i].number;
        }
        let _ = handlers::take_last_warning();
        match raised {
            None => Ok(()),
            Some((i, info)) => {
                self.poisoned = true;
                Err(MjError::Warning {
                    call,
                    warning: WARNING_NAMES[i],
                    time: self.time(),
                    info,
                })
            }
        }
    }

    /// `mj_step`: advance one timestep. Counted in [`Data::steps_taken`] and
    /// timed in [`Data::step_time`] (also when it fails).
    pub fn step(&mut self) -> MjResult<()> {
        let t0 = Instant::now();
        // SAFETY: m and d are valid and belong together (d was made from m).
        let r = self.call("mj_step", |m, d| unsafe { ffi::mj_step(m, d) });
        self.step_time += t0.elapsed();
        if !matches!(r, Err(MjError::Poisoned)) {
            self.steps_taken += 1;
        }
        r
    }

    /// Number of `mj_step` calls made on this Data since it was created (not
    /// reset by `reset`/`restore`; a call refused because the Data was
    /// poisoned does not count). Differences of this counter are how the push
    /// planner counts its simulated steps, so every step it takes is counted
    /// exactly once.
    pub fn steps_taken(&self) -> u64 {
        self.steps_taken
    }

    /// Every MuJoCo warning raised on this Data so far, with its count
    /// (`mjData.warning[i].number`), in `mjtWarning` order.
    pub fn warnings(&self) -> Vec<(&'static str, i32)> {
        self.raw()
            .warning
            .iter()
            .take(NWARN)
            .enumerate()
            .filter(|(_, w)| w.number > 0)
            .map(|(i, w)| (WARNING_NAMES[i], w.number))
            .collect()
    }

    /// Wall time spent inside `mj_step` on this Data since it was created
    /// (two clock reads per step, ≈ 0.1 % of a step of the push scenes).
    pub fn step_time(&self) -> Duration {
        self.step_time
    }

    /// `n` steps; stops at the first error.
    pub fn step_n(&mut self, n: usize) -> MjResult<()> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// `mj_forward`: recompute positions, contacts and forces from the state
    /// without integrating. Call it before reading poses after `set_*`/`step`.
    pub fn forward(&mut self) -> MjResult<()> {
        // SAFETY: m and d are valid and belong together.
        self.call("mj_forward", |m, d| unsafe { ffi::mj_forward(m, d) })
    }

    /// `mj_kinematics` + `mj_comPos`: poses and com quantities only (cheaper than
    /// `forward`; enough for poses and Jacobians, not for contacts or sensors).
    pub fn kinematics(&mut self) -> MjResult<()> {
        // SAFETY: m and d are valid and belong together.
        self.call("mj_kinematics", |m, d| unsafe {
            ffi::mj_kinematics(m, d);
            ffi::mj_comPos(m, d);
        })
    }

    /// `mj_kinematics` alone: body, geom and site poses (not the com
    /// quantities Jacobians need, see [`Data::kinematics`]).
    pub fn positions(&mut self) -> MjResult<()> {
        // SAFETY: m and d are valid and belong together.
        self.call("mj_kinematics", |m, d| unsafe { ffi::mj_kinematics(m, d) })
    }

    /// `mj_collision` on the poses already computed (by `positions`,
    /// `kinematics` or `forward`): the contact list, no constraint solve.
    pub fn collide(&mut self) -> MjResult<()> {
        // SAFETY: as in `collision`.
        self.call("mj_collision", |m, d| unsafe {
            ffi::mj_collision(m, d);
            for i in 0..(*d).ncon.max(0) as usize {
                (*(*d).contact.add(i)).efc_address = -1;
            }
        })
    }

    /// `mj_kinematics` + `mj_collision`: poses and the contact list only, no
    /// constraint solve — what a collision query needs, several times cheaper
    /// than `forward` (which also runs the solver on the contacts).
    pub fn collision(&mut self) -> MjResult<()> {
        // SAFETY: m and d are valid and belong together; mj_collision reads the
        // geom poses mj_kinematics has just written; the loop stays below ncon,
        // which MuJoCo keeps ≤ nconmax, the length of d->contact.
        self.call("mj_collision", |m, d| unsafe {
            ffi::mj_kinematics(m, d);
            ffi::mj_collision(m, d);
            // No constraints were made for these contacts: mark them so, so that
            // mj_contactForce (in `contacts`) reports zero instead of indexing
            // efc arrays with whatever address the contact struct held.
            for i in 0..(*d).ncon.max(0) as usize {
                (*(*d).contact.add(i)).efc_address = -1;
            }
        })
    }

    /// `mj_resetData` + `mj_forward`: back to the model's reference state; clears poisoning.
    pub fn reset(&mut self) -> MjResult<()> {
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        // SAFETY: m and d are valid; mj_resetData rebuilds the stack pointer and all
        // state even after an abandoned call.
        handlers::guard("mj_resetData", || unsafe { ffi::mj_resetData(m, d) })?;
        self.poisoned = false;
        self.seen_warnings = [0; NWARN];
        self.forward()
    }

    fn check_id(&self, what: &str, id: usize, n: usize) -> MjResult<()> {
        if id < n {
            Ok(())
        } else {
            Err(MjError::InvalidArgument(format!(
                "{what} id {id} out of range (model has {n})"
            )))
        }
    }

    /// World pose of a body frame (valid after `forward`/`kinematics`).
    /// Readings of one sensor (its `dim` values).
    pub fn sensor(&self, sensor: usize) -> MjResult<&[f64]> {
        self.check_id("sensor", sensor, self.model.nsensor())?;
        let adr = self.model.sensor_adr()[sensor] as usize;
        let dim = self.model.sensor_dim()[sensor] as usize;
        Ok(&self.sensordata()[adr..adr + dim])
    }

    /// Sets all controls at once.
    pub fn set_ctrl(&mut self, ctrl: &[f64]) -> MjResult<()> {
        if ctrl.len() != self.model.nu() {
            return Err(MjError::InvalidArgument(format!(
                "{} controls given, model has {} actuators",
                ctrl.len(),
                self.model.nu()
            )));
        }
        self.ctrl_mut().copy_from_slice(ctrl);
        Ok(())
    }

    /// `mj_ray`: first geom hit from `origin` along `dir` (need not be unit). Returns
    /// (distance in units of |dir|, geom id). `groups`: which geom groups count (None = all);
    /// `include_static`: whether world-body geoms count; `exclude_body`: body to ignore.
    pub fn ray(
        &self,
        origin: &Vector3<f64>,
        dir: &Vector3<f64>,
        groups: Option<&[u8; 6]>,
        include_static: bool,
        exclude_body: Option<usize>,
    ) -> Option<(f64, usize)> {
        let mut geom: i32 = -1;
        let gp = groups.map_or(std::ptr::null(), |g| g.as_ptr());
        let ex = exclude_body.map_or(-1, |b| b as i32);
        // SAFETY: origin/dir point to 3 doubles each; `gp` is null or 6 bytes (mjNGROUP);
        // mj_ray only reads model and data.
        let dist = unsafe {
            ffi::mj_ray(
                self.model.as_ptr(),
                self.ptr.as_ptr(),
                origin.as_ptr(),
                dir.as_ptr(),
                gp,
                include_static as u8,
                ex,
                &mut geom,
            )
        };
        (geom >= 0 && dist >= 0.0).then_some((dist, geom as usize))
    }
}

impl Clone for Data {
    /// A new Data with the same state (derived quantities recomputed).
    fn clone(&self) -> Data {
        let mut d = Data::new(self.model.clone()).expect("mj_makeData failed: out of memory");
        let _ = d.restore(&self.save());
        let _ = d.forward();
        d
    }
}

impl Drop for Data {
    fn drop(&mut self) {
        // SAFETY: we own the mjData; the model it was made from is kept alive by `self.model`.
        unsafe { ffi::mj_deleteData(self.ptr.as_ptr()) }
    }
}
