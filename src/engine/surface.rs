//! The surface under the feet, always the line y = 0 with the body above it:
//! - `ground`: a fixed half-space;
//! - `belt_kinematic`: the same fixed half-space whose solver contacts carry the belt velocity as
//!   a tangent velocity ([`super::conveyor::ConveyorHooks`]): infinite inertia, exactly the set
//!   speed, and a surface that never moves away;
//! - `belt_inertial`: a half-space on a dynamic belt body of mass m_B, attached to the world by a
//!   prismatic multibody joint along x (exact reduced coordinates, no joint drift) and driven by
//!   [`super::drive::BeltDrive`].
//!
//! The surface colliders have friction and restitution 0 and the feet's contact spheres use the
//! `Max` combine rule, so each foot point's own material decides its contact.

use crate::error::{Error, Result};
use crate::scenario::Surface;
use rapier2d_f64::na::Unit;
use rapier2d_f64::prelude::*;

/// Handles of the surface's rapier objects.
#[derive(Debug, Clone)]
pub struct SurfaceBodies {
    /// The world-fixed body (the ground, or the frame the belt slides in).
    pub fixed: RigidBodyHandle,
    /// The collider the feet touch.
    pub collider: ColliderHandle,
    /// The belt body, for `belt_inertial`.
    pub belt: Option<RigidBodyHandle>,
    /// Surface model.
    pub kind: Surface,
    /// Belt velocity along x (0 on the ground), m/s.
    pub belt_speed: f64,
}

/// The surface's half-plane y ≤ 0, massless; the feet's spheres carry the contact material.
fn plane() -> ColliderBuilder {
    ColliderBuilder::halfspace(Unit::new_unchecked(Vector::Y))
        .friction(0.0)
        .restitution(0.0)
        .density(0.0)
}

/// The inertial belt: a body of `mass_kg` (kg) carrying the plane, on a prismatic multibody
/// joint to `fixed`, moving at `belt_speed` (m/s); its collider and body.
fn insert_belt(
    physics: &mut PhysicsWorld,
    fixed: RigidBodyHandle,
    mass_kg: f64,
    belt_speed: f64,
) -> Result<(ColliderHandle, RigidBodyHandle)> {
    if !mass_kg.is_finite() || mass_kg <= 0.0 {
        return Err(Error::Engine(format!(
            "belt mass {mass_kg} kg: an inertial belt needs a finite mass > 0"
        )));
    }
    // The prismatic joint removes rotation; the inertia only has to be positive.
    let belt = physics.bodies.insert(
        RigidBodyBuilder::dynamic()
            .additional_mass_properties(MassProperties::new(Vector::ZERO, mass_kg, mass_kg))
            .can_sleep(false)
            .build(),
    );
    let collider = physics
        .colliders
        .insert_with_parent(plane().build(), belt, &mut physics.bodies);
    let slide = PrismaticJointBuilder::new(Vector::X)
        .contacts_enabled(false)
        .build();
    physics
        .multibody_joints
        .insert(fixed, belt, slide, true)
        .ok_or_else(|| Error::Engine("cannot attach the belt to the world".into()))?;
    let link = *physics
        .multibody_joints
        .rigid_body_link(belt)
        .expect("the belt is a multibody link");
    physics.bodies[belt].recompute_mass_properties_from_colliders(&physics.colliders);
    let mb = physics
        .multibody_joints
        .get_multibody_mut(link.multibody)
        .expect("the belt's multibody");
    mb.damping_mut().fill(0.0);
    mb.forward_kinematics(&physics.bodies, true);
    mb.generalized_velocity_mut().fill(belt_speed);
    Ok((collider, belt))
}

impl SurfaceBodies {
    /// Builds the surface in `physics`; an inertial belt starts at `belt_speed`.
    pub fn build(physics: &mut PhysicsWorld, kind: Surface, belt_speed: f64) -> Result<Self> {
        if !belt_speed.is_finite() {
            return Err(Error::Engine(format!(
                "belt speed {belt_speed} m/s is not finite"
            )));
        }
        if kind == Surface::Ground && belt_speed != 0.0 {
            return Err(Error::Engine(format!(
                "the ground cannot move (belt speed {belt_speed} m/s)"
            )));
        }
        let fixed = physics.bodies.insert(RigidBodyBuilder::fixed().build());
        let (collider, belt) = match kind {
            Surface::Ground => (
                physics
                    .colliders
                    .insert_with_parent(plane().build(), fixed, &mut physics.bodies),
                None,
            ),
            Surface::BeltKinematic => (
                physics.colliders.insert_with_parent(
                    plane()
                        .active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
                        .build(),
                    fixed,
                    &mut physics.bodies,
                ),
                None,
            ),
            Surface::BeltInertial { mass_kg } => {
                let (collider, belt) = insert_belt(physics, fixed, mass_kg, belt_speed)?;
                (collider, Some(belt))
            }
        };
        Ok(SurfaceBodies {
            fixed,
            collider,
            belt,
            kind,
            belt_speed,
        })
    }

    /// The belt's multibody (fixed root, one prismatic link), for `belt_inertial`.
    pub fn belt_multibody<'a>(&self, physics: &'a PhysicsWorld) -> Option<&'a Multibody> {
        let belt = self.belt?;
        let link = physics.multibody_joints.rigid_body_link(belt)?;
        Some(&physics.multibody_joints[link.multibody])
    }

    /// The belt's multibody, mutable.
    pub fn belt_multibody_mut<'a>(
        &self,
        physics: &'a mut PhysicsWorld,
    ) -> Option<&'a mut Multibody> {
        let belt = self.belt?;
        let link = *physics.multibody_joints.rigid_body_link(belt)?;
        physics.multibody_joints.get_multibody_mut(link.multibody)
    }

    /// The belt's multibody link id.
    pub fn belt_link(&self, physics: &PhysicsWorld) -> Option<usize> {
        Some(physics.multibody_joints.rigid_body_link(self.belt?)?.id)
    }
}
