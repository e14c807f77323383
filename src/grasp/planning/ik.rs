//! Inverse kinematics of the 6-DoF arm for a wrist (hand_base) pose: damped least
//! squares on MuJoCo's body Jacobian. Used to turn a target grasp at a pose
//! hypothesis into an arm configuration (the thesis's `x̂_goal`, Sec. 6.4.1).

use anyhow::{bail, Result};
use nalgebra::{DMatrix, DVector, Isometry3, Vector6};

use crate::mujoco::{Data, ObjKind};
use crate::world::grasp_world::GraspWorld;
use crate::world::joints::NUM_ARM;

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Position tolerance (m).
    pub pos_tol: f64,
    /// Orientation tolerance (rad).
    pub rot_tol: f64,
    /// Damping λ of (J Jᵀ + λ² I)⁻¹ (m or rad): keeps steps finite near singularities.
    pub damping: f64,
    /// Largest joint step per iteration (rad).
    pub max_step: f64,
    pub max_iters: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            pos_tol: 1e-4,
            rot_tol: 1e-3,
            damping: 0.02,
            max_step: 0.2,
            max_iters: 300,
        }
    }
}

/// How close the arm came to a wrist target it could not reach: the
/// residual of the best iterate, and the arm joints at a limit there.
#[derive(Debug, Clone, PartialEq)]
pub struct IkMiss {
    /// Wrist position error (m).
    pub position_m: f64,
    /// Wrist orientation error (rad).
    pub rotation_rad: f64,
    /// Names of the arm joints at a limit of their range.
    pub at_limit: Vec<String>,
}

impl std::fmt::Display for IkMiss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "out of reach by {:.3} m and {:.1}°",
            self.position_m,
            self.rotation_rad.to_degrees()
        )?;
        if !self.at_limit.is_empty() {
            write!(f, " ({} at its limit)", self.at_limit.join(", "))?;
        }
        Ok(())
    }
}

/// Arm angles (rad) that put hand_base at `target` (world), starting from `seed`.
/// Works on a scratch copy of `data` (hand joints and object as in `data`); joint
/// limits are respected by clamping. Errors if the tolerance is not reached.
pub fn solve(
    world: &GraspWorld,
    data: &Data,
    target: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Result<[f64; NUM_ARM]> {
    match solve_or_miss(world, data, target, seed, opt)? {
        Ok(q) => Ok(q),
        Err(_) => bail!("IK did not converge for wrist target {target}"),
    }
}

/// [`solve`], with the closest approach when the tolerance is not reached
/// (the inner error); the outer error is MuJoCo's.
pub fn solve_or_miss(
    world: &GraspWorld,
    data: &Data,
    target: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Result<std::result::Result<[f64; NUM_ARM], IkMiss>> {
    let rb = world.robot()?;
    let m = &world.model;
    let mut d = data.clone();
    let mut q = *seed;
    let dofs = rb.arm_joints.map(|j| m.jnt_dofadr()[j] as usize);
    let range = m.jnt_range();
    // the iterate with the smallest position error: (error m, error rad, q)
    let mut best = (f64::INFINITY, f64::INFINITY, q);
    for _ in 0..opt.max_iters {
        world.set_arm(&mut d, &q)?;
        d.kinematics()?;
        let cur = world.hand_base_pose(&d)?;
        let ep = target.translation.vector - cur.translation.vector;
        let er = (target.rotation * cur.rotation.inverse()).scaled_axis();
        if ep.norm() < opt.pos_tol && er.norm() < opt.rot_tol {
            return Ok(Ok(q));
        }
        if (ep.norm(), er.norm()) < (best.0, best.1) {
            best = (ep.norm(), er.norm(), q);
        }
        let (jp, jr) = d.jac_body(rb.hand_base_body)?;
        let mut j = DMatrix::zeros(6, NUM_ARM);
        for (c, &dof) in dofs.iter().enumerate() {
            for r in 0..3 {
                j[(r, c)] = jp[(r, dof)];
                j[(r + 3, c)] = jr[(r, dof)];
            }
        }
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        let jjt = &j * j.transpose() + DMatrix::identity(6, 6) * opt.damping.powi(2);
        let Some(inv) = jjt.try_inverse() else {
            bail!("IK: singular Jacobian");
        };
        let dq: DVector<f64> = j.transpose() * inv * DVector::from_column_slice(e.as_slice());
        let scale = (opt.max_step / dq.amax()).min(1.0);
        for (i, qi) in q.iter_mut().enumerate() {
            let jid = rb.arm_joints[i];
            *qi = (*qi + scale * dq[i]).clamp(range[2 * jid], range[2 * jid + 1]);
        }
    }
    const AT_LIMIT: f64 = 1e-6;
    let at_limit = (0..NUM_ARM)
        .filter(|&i| {
            let jid = rb.arm_joints[i];
            let (lo, hi) = (range[2 * jid], range[2 * jid + 1]);
            lo < hi && (best.2[i] - lo < AT_LIMIT || hi - best.2[i] < AT_LIMIT)
        })
        .map(|i| {
            m.name(ObjKind::Joint, rb.arm_joints[i])
                .map_or_else(|| format!("arm joint {}", i + 1), String::from)
        })
        .collect();
    Ok(Err(IkMiss {
        position_m: best.0,
        rotation_rad: best.1,
        at_limit,
    }))
}

/// [`solve`] from several seeds (the given one, then A6 turned by ±π, and the
/// "ready" pose variants); returns the solution closest to `seed`.
pub fn solve_multi(
    world: &GraspWorld,
    data: &Data,
    target: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Result<[f64; NUM_ARM]> {
    solve_multi_or_miss(world, data, target, seed, opt)?
        .map_err(|_| anyhow::anyhow!("IK found no solution for wrist target {target}"))
}

/// [`solve_multi`], with the closest approach over every seed (smallest
/// position error) when none reaches the tolerance.
pub fn solve_multi_or_miss(
    world: &GraspWorld,
    data: &Data,
    target: &Isometry3<f64>,
    seed: &[f64; NUM_ARM],
    opt: &IkOptions,
) -> Result<std::result::Result<[f64; NUM_ARM], IkMiss>> {
    use std::f64::consts::PI;
    let mut seeds = vec![*seed];
    for base in [*seed, crate::world::joints::ARM_READY] {
        for turn in [PI, -PI, PI / 2.0, -PI / 2.0] {
            let mut s = base;
            s[5] += turn;
            seeds.push(s);
        }
        seeds.push(base);
    }
    let dist = |a: &[f64; NUM_ARM]| -> f64 {
        a.iter()
            .zip(seed.iter())
            .map(|(x, y)| (x - y).powi(2))
            .sum()
    };
    let mut best: Option<[f64; NUM_ARM]> = None;
    let mut miss: Option<IkMiss> = None;
    for s in &seeds {
        match solve_or_miss(world, data, target, s, opt) {
            Ok(Ok(q)) => {
                if best.as_ref().map_or(true, |b| dist(&q) < dist(b)) {
                    best = Some(q);
                }
            }
            Ok(Err(m)) => {
                if miss.as_ref().map_or(true, |b| m.position_m < b.position_m) {
                    miss = Some(m);
                }
            }
            Err(_) => {}
        }
    }
    match (best, miss) {
        (Some(q), _) => Ok(Ok(q)),
        (None, Some(m)) => Ok(Err(m)),
        (None, None) => bail!("IK failed from every seed for wrist target {target}"),
    }
}
