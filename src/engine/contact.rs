//! Reading one collider pair's contact impulse of the last step, with rapier's conventions
//! resolved: rapier stores, per solver contact, the normal impulse `impulse` (N·s, summed over the
//! substeps and the restitution pass) acting on collider 1's body along −n, and the friction
//! impulse `tangent_impulse` acting on collider 1's body along t = ẑ × (−n), where n is the
//! manifold normal (world frame, pointing from collider 1 to collider 2). Collider 2's body gets
//! the opposite.

use super::convert::to_na;
use nalgebra::Vector2;
use rapier2d_f64::geometry::NEW_CONTACT_BIT;
use rapier2d_f64::prelude::*;

/// The impulse one contact pair applied during the last step to a body.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactImpulse {
    /// Impulse on the body, world frame, N·s.
    pub on_body: Vector2<f64>,
    /// Normal part (along the surface normal pointing into the body), N·s, ≥ 0.
    pub normal: f64,
    /// Number of solver contact points of the pair.
    pub points: usize,
}

/// The impulse that the pair (`body_collider`, `other`) applied to `body_collider`'s body in the
/// last step; zero if the pair has no solver contact.
pub fn contact_impulse(
    narrow_phase: &NarrowPhase,
    body_collider: ColliderHandle,
    other: ColliderHandle,
) -> ContactImpulse {
    let Some(pair) = narrow_phase.contact_pair(body_collider, other) else {
        return ContactImpulse::default();
    };
    let body_is_first = pair.collider1 == body_collider;
    let mut out = ContactImpulse::default();
    for manifold in pair.manifolds() {
        let force_dir1 = -manifold.data.normal;
        let tangent1 = Vector::new(-force_dir1.y, force_dir1.x);
        for solver_contact in &manifold.data.solver_contacts {
            let id = (solver_contact.contact_id[0] & !NEW_CONTACT_BIT) as usize;
            let Some(point) = manifold.points.get(id) else {
                continue;
            };
            let on_first =
                force_dir1 * point.data.impulse + tangent1 * point.data.tangent_impulse[0];
            let on_body = if body_is_first { on_first } else { -on_first };
            out.on_body += to_na(on_body);
            out.normal += point.data.impulse;
            out.points += 1;
        }
    }
    out
}
