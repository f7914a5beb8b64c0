//! The pre-impact velocity field, computed in the engine's coordinates.
//!
//! In the surface's frame, the minimum-kinetic-energy body velocity whose heel velocity relative
//! to the surface is the scenario's and whose support ball is at rest on the surface:
//! q̇ = M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹b over the body's coordinates, with A the heel and support-ball Jacobians
//! relative to the surface and b = (v_heel,rel, 0). The world velocity adds the belt velocity to
//! the trunk's translation (every body point then moves with the belt in addition) and sets an
//! inertial belt's coordinate to its set speed. This is the closed form's
//! `ImpactSystem::pre_impact_velocity` (the same kinetic-energy metric over the same
//! constrained set), recomputed here rather than mapped between coordinate systems.

use crate::engine::{SegmentId, World};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, Vector2};

/// The pre-impact generalized velocity of `world` (engine coordinates) for a heel velocity
/// `heel_relative` relative to the surface and a surface moving at `surface_velocity`.
pub fn pre_impact_velocity(
    world: &World,
    heel_relative: Vector2<f64>,
    surface_velocity: Vector2<f64>,
) -> Result<DVector<f64>> {
    let layout = world.layout();
    let h = layout.human_dof;
    let front = world.front();
    let support = front.other();
    let model = world.model();
    let surface = world.surface_jacobian();
    let heel = world.point_jacobian(SegmentId::Foot(front), model.heel_local()) - &surface;
    let ball = world.point_jacobian(SegmentId::Foot(support), model.ball_local()) - &surface;
    let mut a = DMatrix::zeros(4, h);
    a.view_mut((0, 0), (2, h)).copy_from(&heel.columns(0, h));
    a.view_mut((2, 0), (2, h)).copy_from(&ball.columns(0, h));
    let m = world.mass_matrix().view((0, 0), (h, h)).into_owned();
    let minv_at = m
        .cholesky()
        .ok_or_else(|| Error::Engine("the body's inertia matrix is not positive definite".into()))?
        .solve(&a.transpose());
    let b = DVector::from_vec(vec![heel_relative.x, heel_relative.y, 0.0, 0.0]);
    let lambda = (&a * &minv_at).lu().solve(&b).ok_or_else(|| {
        Error::Engine("the heel and support ball velocities cannot be set independently".into())
    })?;
    let mut qd = DVector::zeros(layout.dof());
    qd.rows_mut(0, h).copy_from(&(minv_at * lambda));
    qd[0] += surface_velocity.x;
    qd[1] += surface_velocity.y;
    if let Some(belt) = layout.belt {
        qd[belt] = surface_velocity.x;
    }
    Ok(qd)
}
