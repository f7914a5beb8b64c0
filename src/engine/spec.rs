//! What the surface under the feet is, as the engine is asked to build it.

use crate::scenario::{Scenario, Surface};

/// The surface and the heel contact's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSpec {
    /// Surface model.
    pub kind: Surface,
    /// Belt velocity along x (0 for the ground), m/s.
    pub belt_speed_m_per_s: f64,
    /// Coefficient of restitution of the foot contacts.
    pub restitution: f64,
    /// Coulomb friction coefficient of the foot contacts.
    pub friction: f64,
}

impl SurfaceSpec {
    /// The surface of a scenario.
    pub fn of(scenario: &Scenario) -> SurfaceSpec {
        SurfaceSpec {
            kind: scenario.surface,
            belt_speed_m_per_s: scenario.belt_velocity.x,
            restitution: scenario.restitution,
            friction: scenario.friction,
        }
    }
}
