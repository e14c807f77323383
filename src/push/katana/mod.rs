//! The five-axis Katana arm with one rigid finger (thesis §5.4.1, Fig. 5.3):
//! the [`Pusher`] of `mjcf/push/katana_polyflap.xml`.
//!
//! * IK (§5.3.2, "converted into joint space via an inverse kinematics
//!   solver"): damped least squares on the fingertip centre (the tip is a
//!   sphere, so position only), with the arm's one redundant degree of
//!   freedom spent in the Jacobian's null space on pointing the finger down,
//!   so pushes come from the side or above, never from under the table.
//! * Envelope (§5.4.1: "a very limited envelope of effective operation"): a
//!   conservative annular sector in front of the base, see [`Envelope`].
//! * Approach check: a kinematic sweep in MuJoCo standing in for the thesis's
//!   PRM (§5.3.2); see [`Katana::approach_is_free`].

use nalgebra::{SMatrix, SVector, Vector3};

use crate::mujoco::{Data, MjError, MjResult, Model, ObjKind};
use crate::push::workspace::{Sector, Workspace};
use crate::push::Pusher;

mod approach;
mod ik;
#[cfg(test)]
mod tests;

/// Number of arm joints (base yaw, shoulder, elbow, wrist pitch, wrist roll).
pub const DOF: usize = 5;
type Q = SVector<f64, DOF>;
type Jac = SMatrix<f64, 3, DOF>;

/// Joint, actuator and body names in the MJCF, in joint order.
const JOINTS: [&str; DOF] = [
    "katana_j1",
    "katana_j2",
    "katana_j3",
    "katana_j4",
    "katana_j5",
];
/// Bodies that carry the elbow, wrist and flange: kept above the table by the IK.
const HIGH_BODIES: [&str; 3] = ["katana_link3", "katana_link4", "katana_link5"];

/// Parked pose (rad): upper arm nearly upright, forearm raised forward, finger
/// tilted 20° below horizontal; the tip is ≈ 0.42 m above the table and 0.28 m
/// in front of the base, well above anything the polyflap can reach (≤ 0.15 m).
const HOME: [f64; DOF] = [0.0, -0.2, 0.8, 1.3, 0.0];

/// A solution from the guess is kept at once if the finger's axis points at
/// least this far down (z component of the unit axis; −0.5 ≙ 30° below horizontal).
const DOWN_ENOUGH: f64 = -0.5;
/// The region of tip positions treated as reachable for pushing (§5.4.1).
///
/// An annular sector around the base axis: horizontal distance `r` from the
/// axis in `[r_min, r_max]`, azimuth within `±half_angle` of the base's +x
/// direction, tip-centre height in `[z_min, z_max]` above the table.
///
/// Chosen from a scan of IK from home over r = 0.10–0.60 m, azimuth ±1.2 rad
/// and tip heights 0.005–0.10 m (`cargo run --release --example katana_reach`):
/// every point with r in 0.16–0.52 m solved, the finger axis at least 38°
/// below horizontal; azimuth does not matter (base yaw ±173°). The defaults
/// take 2 cm off the inner edge and 4 cm off the outer one, where the arm
/// nears full stretch (finger ≥ 50° below horizontal inside), and limit the
/// sector to ±0.9 rad so the envelope stays on the 0.8 m wide table. The
/// lowest tip centre is 0.012 m: IK works lower, but a tip (radius 0.01 m)
/// below that presses into the table, so no approach to it is free.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    pub r_min: f64,
    pub r_max: f64,
    pub half_angle: f64,
    pub z_min: f64,
    pub z_max: f64,
}

impl Default for Envelope {
    fn default() -> Self {
        Envelope {
            r_min: 0.18,
            r_max: 0.48,
            half_angle: 0.9,
            z_min: 0.012,
            z_max: 0.10,
        }
    }
}

/// The object workspace inside the tip envelope (§5.4.1, "the object is never
/// pushed out of the effective reach of the arm"): the object frame (fold
/// line centre) stays `OBJECT_INSET_IN` m outside the inner radius, `OBJECT_INSET_OUT`
/// m inside the outer radius and `OBJECT_INSET_AZ` rad inside the sector edges of
/// the tip envelope. The polyflap reaches 0.1 m from its frame, so with the
/// default envelope (r 0.18–0.48 m) every object face keeps some reachable
/// push points: 0.22–0.44 m and ±0.8 rad. Heights: any resting pose (the
/// inverted V lifts the frame ≈ 7 cm), z ∈ [−0.01, 0.15] m as for the finger.
pub const OBJECT_INSET_IN: f64 = 0.04;
/// See [`OBJECT_INSET_IN`] (m).
pub const OBJECT_INSET_OUT: f64 = 0.04;
/// See [`OBJECT_INSET_IN`] (rad).
pub const OBJECT_INSET_AZ: f64 = 0.1;

/// The Katana pusher: ids into one model, no simulation state of its own.
#[derive(Debug, Clone)]
pub struct Katana {
    qpos_adr: [usize; DOF],
    dof_adr: [usize; DOF],
    actuator: [usize; DOF],
    lo: Q,
    hi: Q,
    site: usize,
    tip_geom: usize,
    tip_radius: f64,
    high_bodies: [usize; 3],
    /// Per geom: true if it belongs to the arm (base plate included).
    arm_geom: Vec<bool>,
    /// The geom pairs (arm geom, other geom, contact margin) MuJoCo could
    /// make an arm contact from, for the approach sweep's bounding-sphere
    /// pre-test; `None` if the model has explicit contact pairs or a margin
    /// override, and every sample goes to `mj_collision`.
    sweep_pairs: Option<Vec<(usize, usize, f64)>>,
    /// World position of the base axis foot (m).
    base: Vector3<f64>,
    /// The envelope used by [`Pusher::in_envelope`]; public so experiments can narrow it.
    pub envelope: Envelope,
}

impl Katana {
    /// Looks the arm up by name in `model` (`katana_j1..5` joints and
    /// actuators, site and geom `fingertip`, body `katana_base`).
    pub fn new(model: &Model) -> MjResult<Katana> {
        let mut qpos_adr = [0; DOF];
        let mut dof_adr = [0; DOF];
        let mut actuator = [0; DOF];
        let (mut lo, mut hi) = (Q::zeros(), Q::zeros());
        for (i, name) in JOINTS.iter().enumerate() {
            let j = model.id(ObjKind::Joint, name)?;
            qpos_adr[i] = model.jnt_qposadr()[j] as usize;
            dof_adr[i] = model.jnt_dofadr()[j] as usize;
            lo[i] = model.jnt_range()[2 * j];
            hi[i] = model.jnt_range()[2 * j + 1];
            actuator[i] = model.id(ObjKind::Actuator, name)?;
        }
        let site = model.id(ObjKind::Site, "fingertip")?;
        let tip_geom = model.id(ObjKind::Geom, "fingertip")?;
        let base_body = model.id(ObjKind::Body, "katana_base")?;
        let mut high_bodies = [0; 3];
        for (b, name) in high_bodies.iter_mut().zip(HIGH_BODIES) {
            *b = model.id(ObjKind::Body, name)?;
        }
        if model.body_parentid()[base_body] != 0 {
            return Err(MjError::InvalidArgument(
                "katana_base must be a child of the world body".into(),
            ));
        }
        let parents = model.body_parentid();
        let in_arm = |mut b: usize| loop {
            if b == base_body {
                return true;
            }
            if b == 0 {
                return false;
            }
            b = parents[b] as usize;
        };
        let arm_geom: Vec<bool> = model
            .geom_bodyid()
            .iter()
            .map(|&b| in_arm(b as usize))
            .collect();
        let sweep_pairs = Self::sweep_pairs(model, &arm_geom);
        let bp = &model.body_pos()[3 * base_body..3 * base_body + 3];
        Ok(Katana {
            qpos_adr,
            dof_adr,
            actuator,
            lo,
            hi,
            site,
            tip_geom,
            tip_radius: model.geom_size()[3 * tip_geom],
            high_bodies,
            arm_geom,
            sweep_pairs,
            base: Vector3::new(bp[0], bp[1], bp[2]),
            envelope: Envelope::default(),
        })
    }

    /// World position of the foot of the base (yaw) axis (m).
    pub fn base(&self) -> Vector3<f64> {
        self.base
    }

    /// The object workspace derived from [`Katana::envelope`] (see
    /// [`OBJECT_INSET_IN`]): an annular sector about the base axis. Its `L`
    /// (eq. 5.4) is ≈ 0.65 m with the default envelope.
    pub fn workspace(&self) -> Workspace {
        let e = &self.envelope;
        let sector = Sector {
            centre: self.base.xy(),
            r_min: e.r_min + OBJECT_INSET_IN,
            r_max: e.r_max - OBJECT_INSET_OUT,
            half_angle: e.half_angle - OBJECT_INSET_AZ,
        };
        Workspace::sector(sector, -0.01, 0.15)
    }

    /// Where the object can still be pushed at all: its frame inside the tip
    /// envelope itself (no inset). The planner keeps nodes in the inset
    /// [`Katana::workspace`]; an executed push that lands a few centimetres off
    /// a node near its edge leaves the object in here, and execution re-plans
    /// from it rather than giving the object up (§5.3 re-planning).
    pub fn reach(&self) -> Workspace {
        let e = &self.envelope;
        let sector = Sector {
            centre: self.base.xy(),
            r_min: e.r_min,
            r_max: e.r_max,
            half_angle: e.half_angle,
        };
        Workspace::sector(sector, -0.01, 0.15)
    }

    /// Lower and upper joint limits (rad).
    pub fn limits(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lo.as_slice().to_vec(), self.hi.as_slice().to_vec())
    }

    /// Geom id of the fingertip sphere.
    pub fn tip_geom(&self) -> usize {
        self.tip_geom
    }

    /// Whether geom `g` is part of the arm (base plate to fingertip).
    pub fn is_arm_geom(&self, g: usize) -> bool {
        self.arm_geom.get(g).copied().unwrap_or(false)
    }

    /// Unit axis of the finger (wrist → tip) in the world frame, after kinematics.
    pub fn finger_axis(&self, data: &Data) -> Vector3<f64> {
        let m = &data.site_xmat()[9 * self.site..9 * self.site + 9];
        Vector3::new(m[2], m[5], m[8])
    }

    fn clamp(&self, q: &Q) -> Q {
        q.zip_zip_map(&self.lo, &self.hi, |v, l, h| v.clamp(l, h))
    }

    fn to_q(&self, q: &[f64]) -> Q {
        let mut out = Q::from_row_slice(&HOME);
        for (o, v) in out.iter_mut().zip(q) {
            *o = *v;
        }
        self.clamp(&out)
    }

    fn set_arm(&self, data: &mut Data, q: &Q) {
        let qpos = data.qpos_mut();
        for (a, v) in self.qpos_adr.iter().zip(q.iter()) {
            qpos[*a] = *v;
        }
    }

    fn tip(&self, data: &Data) -> Vector3<f64> {
        Vector3::from_column_slice(&data.site_xpos()[3 * self.site..3 * self.site + 3])
    }
}

impl Pusher for Katana {
    fn dof(&self) -> usize {
        DOF
    }

    fn tip_radius(&self) -> f64 {
        self.tip_radius
    }

    fn tip_position(&self, data: &Data) -> Vector3<f64> {
        self.tip(data)
    }

    fn joints(&self, data: &Data) -> Vec<f64> {
        self.qpos_adr.iter().map(|&a| data.qpos()[a]).collect()
    }

    /// Tries the guess, then the fixed seeds; returns the first solution whose
    /// finger points at least `DOWN_ENOUGH` down, else the most downward one.
    /// On success `scratch` is left at the solution (kinematics done).
    fn solve_ik(
        &self,
        scratch: &mut Data,
        target: &Vector3<f64>,
        guess: &[f64],
    ) -> Option<Vec<f64>> {
        let guess = self.to_q(guess);
        let mut best: Option<(Q, f64)> = None;
        for start in std::iter::once(guess).chain(self.seeds(target, &guess)) {
            if let Some((q, down)) = self.descend(scratch, target, &start) {
                if down <= DOWN_ENOUGH {
                    return Some(q.as_slice().to_vec());
                }
                if best.map_or(true, |(_, d)| down < d) {
                    best = Some((q, down));
                }
            }
        }
        let (q, _) = best?;
        self.set_arm(scratch, &q);
        scratch.kinematics().ok()?;
        Some(q.as_slice().to_vec())
    }

    fn command(&self, data: &mut Data, q: &[f64]) {
        let q = self.to_q(q);
        let ctrl = data.ctrl_mut();
        for (a, v) in self.actuator.iter().zip(q.iter()) {
            ctrl[*a] = *v;
        }
    }

    fn place(&self, data: &mut Data, q: &[f64]) {
        let qq = self.to_q(q);
        self.set_arm(data, &qq);
        let qvel = data.qvel_mut();
        for &d in &self.dof_adr {
            qvel[d] = 0.0;
        }
        self.command(data, q);
    }

    fn home(&self) -> Vec<f64> {
        self.to_q(&HOME).as_slice().to_vec()
    }

    /// See [`Envelope`]: r, azimuth and height measured from the base axis foot.
    fn in_envelope(&self, p: &Vector3<f64>) -> bool {
        let e = &self.envelope;
        let d = p - self.base;
        let r = d.xy().norm();
        let az = d.y.atan2(d.x).abs();
        (e.r_min..=e.r_max).contains(&r) && az <= e.half_angle && (e.z_min..=e.z_max).contains(&d.z)
    }

    /// Kinematic sweep standing in for the thesis's PRM (§5.3.2): home → a
    /// pre-pose with the tip raised above its position at `q` (to
    /// `approach::PRE_HEIGHT`, at least 8 cm) → straight down
    /// to `q` (see `approach_path`), sampled every
    /// `approach::APPROACH_STEP` rad, each sample
    /// checked with MuJoCo's collision detection on `scratch` (its object pose
    /// as given, so copy the world state in first; only the arm joints are
    /// moved). No arm geom may touch the table or object; the fingertip may
    /// touch only at `q` itself. `scratch` is restored afterwards (state and
    /// kinematics; its contact list is left stale).
    fn approach_is_free(&self, scratch: &mut Data, q: &[f64]) -> MjResult<bool> {
        let saved = scratch.save();
        let goal = self.to_q(q);
        let result = (|| {
            let path = self.approach_path(scratch, &goal)?;
            for (i, w) in path.windows(2).enumerate() {
                let last = i + 2 == path.len();
                if !self.sweep_free(scratch, &w[0], &w[1], last)? {
                    return Ok(false);
                }
            }
            Ok(true)
        })();
        scratch.restore(&saved)?;
        // Poses only (what the callers read); the contact list is stale.
        scratch.kinematics()?;
        result
    }
}
