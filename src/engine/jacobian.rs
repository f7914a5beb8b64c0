//! Jacobians and the joint-space inertia matrix assembled from rapier's multibody body Jacobians.
//!
//! `Multibody::body_jacobian(link)` (refreshed by `forward_kinematics`) maps the generalized
//! velocity to the link's COM velocity (rows vx, vy, world frame, m/s) and angular velocity (row ω,
//! rad/s). Rapier has no public mass-matrix getter; M = Σᵢ Jᵢᵀ diag(mᵢ, mᵢ, Iᵢ) Jᵢ is the same
//! matrix its solver factorises (without damping, which the world zeroes).

use nalgebra::{DMatrix, Vector2};
use rapier2d_f64::prelude::*;

/// The COM / angular-velocity Jacobian (3 × ndofs) of one multibody link.
pub fn com_jacobian(multibody: &Multibody, link: usize) -> DMatrix<f64> {
    let j = multibody.body_jacobian(link);
    DMatrix::from_fn(3, j.ncols(), |r, c| j[(r, c)])
}

/// Velocity Jacobian (2 × ndofs) of a world point rigidly attached to a link whose COM is at
/// `com_world`: v = v_com + ω ẑ × (p − c).
pub fn point_jacobian(
    multibody: &Multibody,
    link: usize,
    com_world: Vector2<f64>,
    point_world: Vector2<f64>,
) -> DMatrix<f64> {
    let j = com_jacobian(multibody, link);
    let r = point_world - com_world;
    let mut out = j.rows(0, 2).into_owned();
    for c in 0..j.ncols() {
        out[(0, c)] -= r.y * j[(2, c)];
        out[(1, c)] += r.x * j[(2, c)];
    }
    out
}

/// Joint-space inertia matrix Σᵢ Jᵢᵀ diag(mᵢ, mᵢ, Iᵢ) Jᵢ over `links` = (link id, mass kg,
/// inertia about the COM kg·m²).
pub fn mass_matrix(
    multibody: &Multibody,
    links: impl IntoIterator<Item = (usize, f64, f64)>,
) -> DMatrix<f64> {
    let n = multibody.ndofs();
    let mut m = DMatrix::zeros(n, n);
    for (link, mass, inertia) in links {
        let j = com_jacobian(multibody, link);
        let w = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![mass, mass, inertia]));
        m += j.transpose() * w * &j;
    }
    m
}
