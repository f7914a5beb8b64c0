//! The pre-impact velocity field, computed in the engine's coordinates.
//!
//! In the surface's frame, the minimum-kinetic-energy body velocity whose heel velocity relative
//! to the surface is the scenario's and whose support ball is at rest on the surface:
//! q̇ = M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹b over the body's coordinates, with A the heel and support-ball Jacobians
//! relative to the surface and b = (v_heel,rel, 0). The world velocity adds the belt velocity to
//! the trunk's translation (every body point then moves with the belt in addition) and sets an
//! inertial belt's coordinate to its set speed. This is the closed form's
//! `ImpactSystem::pre_impact_velocity` (the same kinetic-energy metric over the same
//! constrained set, the same [`min_energy_velocity`]), recomputed here rather than mapped
//! between coordinate systems. A walk's starting velocity is another such field
//! ([`min_energy_world_velocity`]).

use crate::engine::{SegmentId, World};
use crate::error::{Error, Result};
use crate::impulse::system::{MinEnergyFailure, min_energy_velocity};
use nalgebra::{DMatrix, DVector, Vector2};

/// The pre-impact generalized velocity of `world` (engine coordinates) for a heel velocity
/// `heel_relative` relative to the surface and a surface moving at `surface_velocity`.
pub fn pre_impact_velocity(
    world: &World,
    heel_relative: Vector2<f64>,
    surface_velocity: Vector2<f64>,
) -> Result<DVector<f64>> {
    let front = world.front();
    let support = front.other();
    let model = world.model();
    let surface = world.surface_jacobian();
    let heel = world.point_jacobian(SegmentId::Foot(front), model.heel_local()) - &surface;
    let ball = world.point_jacobian(SegmentId::Foot(support), model.ball_local()) - &surface;
    min_energy_world_velocity(
        world,
        &[(heel, heel_relative), (ball, Vector2::zeros())],
        surface_velocity,
        "the heel and support ball velocities cannot be set independently",
    )
}

/// The minimum-kinetic-energy generalized velocity of `world` (engine coordinates) under
/// `constraints`, each a point's 2 × dof Jacobian (its body columns are used) and the velocity
/// it must give in the frame of the surface, m/s; the world velocity adds `surface_velocity`
/// to the trunk's translation and sets an inertial belt's coordinate to its x. `singular`: the
/// error when the constraints are not independent.
pub fn min_energy_world_velocity(
    world: &World,
    constraints: &[(DMatrix<f64>, Vector2<f64>)],
    surface_velocity: Vector2<f64>,
    singular: &str,
) -> Result<DVector<f64>> {
    let layout = world.layout();
    let h = layout.human_dof;
    let mut a = DMatrix::zeros(2 * constraints.len(), h);
    let mut b = Vec::with_capacity(2 * constraints.len());
    for (k, (jacobian, v)) in constraints.iter().enumerate() {
        a.view_mut((2 * k, 0), (2, h))
            .copy_from(&jacobian.columns(0, h));
        b.extend([v.x, v.y]);
    }
    let m = world.mass_matrix().view((0, 0), (h, h)).into_owned();
    let qd_h = min_energy_velocity(m, &a, &DVector::from_vec(b)).map_err(|f| {
        Error::Engine(match f {
            MinEnergyFailure::NotPositiveDefinite => {
                "the body's inertia matrix is not positive definite".into()
            }
            MinEnergyFailure::Singular => singular.into(),
        })
    })?;
    let mut qd = DVector::zeros(layout.dof());
    qd.rows_mut(0, h).copy_from(&qd_h);
    qd[0] += surface_velocity.x;
    qd[1] += surface_velocity.y;
    if let Some(belt) = layout.belt {
        qd[belt] = surface_velocity.x;
    }
    Ok(qd)
}
