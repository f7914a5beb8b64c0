//! Internal impulses by impulsive Newton–Euler, independent of the S matrix: the impulse through a
//! joint equals the momentum change of everything outboard of it minus the external impulses
//! applied outboard. Also the angular impulse–momentum residual of every segment, which vanishes
//! when every joint transmits no moment (free revolute joints).

use super::chain::Role;
use super::system::ImpactSystem;
use crate::tree::cross;
use nalgebra::{DVector, Vector2};

/// How [`outboard_impulses`] adds up a joint's outboard momentum changes. The sums are the same
/// up to rounding; each route keeps the order it has always had, so its outputs keep their bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Accumulation {
    /// From the front foot inwards: the front ankle's impulse is the foot's change less the
    /// external impulse, each inner joint's is its segment's change plus the next joint's (the
    /// closed form's Newton–Euler route).
    Inwards,
    /// Per joint: its outboard segments' changes summed from the joint out, then the external
    /// impulse subtracted (the engine's: the cross-check and the walk).
    PerJoint,
}

/// Impulse through every joint of the support-rooted chain ([`JOINTS`](super::JOINTS) order) on
/// its outer segment, N·s, by impulsive Newton–Euler: the momentum change of the segments outboard
/// of the joint (`change`, [`Role::ALL`] order, N·s, less any smooth impulse such as weight) minus
/// the external impulse on the front foot, which is outboard of every joint. The chain is serial:
/// joint `i` carries chain segments `i..`.
pub fn outboard_impulses(
    change: &[Vector2<f64>; 7],
    front_foot_external: Vector2<f64>,
    accumulation: Accumulation,
) -> [Vector2<f64>; 7] {
    match accumulation {
        Accumulation::Inwards => {
            let mut through = [Vector2::zeros(); 7];
            through[6] = change[6] - front_foot_external;
            for i in (0..6).rev() {
                through[i] = change[i] + through[i + 1];
            }
            through
        }
        Accumulation::PerJoint => {
            std::array::from_fn(|i| change[i..].iter().sum::<Vector2<f64>>() - front_foot_external)
        }
    }
}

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
    outboard_impulses(&momentum, heel_impulse, Accumulation::Inwards)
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
