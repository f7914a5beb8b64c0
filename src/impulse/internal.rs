//! Internal impulses by impulsive Newton–Euler, independent of the S matrix: the impulse through a
//! joint equals the momentum change of everything outboard of it minus the external impulses
//! applied outboard. Also the angular impulse–momentum residual of every segment, which vanishes
//! when every joint transmits no moment (free revolute joints).

use super::chain::Role;
use super::system::ImpactSystem;
use crate::tree::cross;
use nalgebra::{DVector, Vector2};

/// Impulse at each joint (`JOINTS` order) on the outer segment, N·s, from the velocity jump `dqd`
/// and the heel impulse, by accumulating segment momentum changes from the leaves inwards.
pub fn newton_euler_internal(
    system: &ImpactSystem,
    dqd: &DVector<f64>,
    heel_impulse: Vector2<f64>,
) -> [Vector2<f64>; 7] {
    let tree = &system.chain.tree;
    let momentum: [Vector2<f64>; 7] = std::array::from_fn(|i| {
        let dv = &system.com_jacobian[i] * dqd;
        tree.bodies[system.chain.body(Role::ALL[i])].mass * Vector2::new(dv[0], dv[1])
    });
    let mut through = [Vector2::zeros(); 7];
    // Chain order: every segment's children come after it.
    for i in (0..7).rev() {
        let body = system.chain.body(Role::ALL[i]);
        let mut total = momentum[i];
        if Role::ALL[i] == Role::FrontFoot {
            total -= heel_impulse;
        }
        for (j, role) in Role::ALL.into_iter().enumerate().skip(i + 1) {
            if tree.bodies[system.chain.body(role)].parent == Some(body) {
                total += through[j];
            }
        }
        through[i] = total;
    }
    through
}

/// Angular impulse–momentum residual of each segment about its COM, N·m·s:
/// Iᵢ Δωᵢ − [(aᵢ − cᵢ) × F̃ᵢ − Σ_c (a_c − cᵢ) × F̃_c + (heel − cᵢ) × F̃_ext]. Zero when the joints
/// carry no impulsive moment.
pub fn moment_residuals(
    system: &ImpactSystem,
    dqd: &DVector<f64>,
    heel_impulse: Vector2<f64>,
    internal: &[Vector2<f64>; 7],
) -> [f64; 7] {
    let chain = &system.chain;
    let tree = &chain.tree;
    let k = &chain.kinematics;
    let heel = chain.heel_world();
    std::array::from_fn(|i| {
        let body = chain.body(Role::ALL[i]);
        let com = tree.point_world(k, body, tree.bodies[body].com);
        let dw = (&system.angular_jacobian[i] * dqd)[0];
        let mut moment = cross(k.anchor[body] - com, internal[i]);
        for (j, role) in Role::ALL.into_iter().enumerate() {
            let child = chain.body(role);
            if tree.bodies[child].parent == Some(body) {
                moment -= cross(k.anchor[child] - com, internal[j]);
            }
        }
        if Role::ALL[i] == Role::FrontFoot {
            moment += cross(heel - com, heel_impulse);
        }
        tree.bodies[body].inertia * dw - moment
    })
}
