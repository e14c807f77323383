//! The executing world of a push trial: the planner's scene with the
//! polyflap's friction and mass scaled (thesis §5.3's "real" world, whose
//! physics differ from the planner's model).

use std::sync::Arc;

use crate::mujoco::{MjError, MjResult, Model};
use crate::push::world::PushWorld;

/// How the executing world differs from the planner's model (relative changes:
/// 0.2 = 20 % more). Applied to the polyflap only: its flanges' sliding
/// friction and its mass (with inertia scaled alike).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    pub friction: f64,
    pub mass: f64,
}

impl Perturbation {
    pub const NONE: Perturbation = Perturbation {
        friction: 0.0,
        mass: 0.0,
    };

    /// Friction and mass both scaled by (1 + p).
    pub fn uniform(p: f64) -> Perturbation {
        Perturbation {
            friction: p,
            mass: p,
        }
    }

    /// A copy of the planner's model with the perturbation applied.
    pub fn apply(&self, world: &PushWorld) -> MjResult<Model> {
        let ok = |v: f64| v > -1.0 && v.is_finite();
        if !(ok(self.friction) && ok(self.mass)) {
            return Err(MjError::InvalidArgument(format!(
                "perturbation must keep friction and mass positive: {self:?}"
            )));
        }
        let mut m = (*world.model).clone();
        for g in world.flanges {
            m.geom_friction_mut()[g * 3] *= 1.0 + self.friction;
        }
        m.scale_body_mass(world.object_body, 1.0 + self.mass)?;
        Ok(m)
    }
}

/// The executing world: `world`'s scene with `p` applied. Its workspace is
/// the planner's reach: the planner keeps nodes inside its (inset) workspace,
/// and the executed object is lost only when it leaves the reach, since
/// anywhere inside it the planner can start again.
pub fn perturbed_world(world: &PushWorld, p: &Perturbation) -> MjResult<PushWorld> {
    let mut real = PushWorld::new(Arc::new(p.apply(world)?), world.reach)?;
    real.reach = world.reach;
    Ok(real)
}
