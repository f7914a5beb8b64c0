//! The driven belt: a fixed collider whose solver contacts get the belt velocity as their tangent
//! velocity. Rapier treats `tangent_velocity` as the first collider's surface moving, so the sign
//! flips when the belt is the pair's second collider.

use rapier2d_f64::prelude::*;

/// Physics hooks that make one fixed collider a conveyor moving at `velocity`.
#[derive(Debug, Clone, Copy)]
pub struct ConveyorHooks {
    /// The belt collider, if there is a driven belt.
    pub belt: Option<ColliderHandle>,
    /// Belt surface velocity, world frame, m/s.
    pub velocity: Vector,
}

impl ConveyorHooks {
    /// Hooks that do nothing (no driven belt).
    pub fn none() -> Self {
        ConveyorHooks {
            belt: None,
            velocity: Vector::ZERO,
        }
    }
}

impl PhysicsHooks for ConveyorHooks {
    fn modify_solver_contacts(&self, context: &mut ContactModificationContext) {
        let Some(belt) = self.belt else {
            return;
        };
        let sign = if context.collider1 == belt {
            1.0
        } else if context.collider2 == belt {
            -1.0
        } else {
            return;
        };
        if let Some(rigid) = context.rigid_mut() {
            for contact in rigid.solver_contacts.iter_mut() {
                contact.tangent_velocity = self.velocity * sign;
            }
        }
    }
}
