//! Which segments lie outboard of each internal-impulse site in the support-rooted chain of the
//! closed form (support foot → support shank → support thigh → trunk → front thigh → front shank
//! → front foot; the trunk and both thighs meet at the hip).

use crate::engine::SegmentId;
use crate::impulse::Role;
use crate::impulse::internal::{Accumulation, outboard_impulses};
use crate::model::SegmentKind;
use crate::posture::Side;
use nalgebra::Vector2;

/// The seven segments in the chain order of the closed form, for a striking leg `front`.
pub fn chain(front: Side) -> [SegmentId; 7] {
    Role::ALL.map(|role| match (role.kind(), role.side(front)) {
        (SegmentKind::Foot, Some(side)) => SegmentId::Foot(side),
        (SegmentKind::Shank, Some(side)) => SegmentId::Shank(side),
        (SegmentKind::Thigh, Some(side)) => SegmentId::Thigh(side),
        _ => SegmentId::Trunk,
    })
}

/// Internal impulse at every site (`JOINTS` order) on the outer segment, N·s, by impulsive
/// Newton–Euler ([`outboard_impulses`]) on the segments' momentum changes (`change`,
/// [`SegmentId::ALL`] order, less any smooth impulse such as weight) with the external impulse on
/// the striking foot.
pub fn internal_impulses(
    change: &[Vector2<f64>; 7],
    front: Side,
    front_foot_external: Vector2<f64>,
) -> [Vector2<f64>; 7] {
    let in_chain = chain(front).map(|s| change[s.index()]);
    outboard_impulses(&in_chain, front_foot_external, Accumulation::PerJoint)
}

/// Internal impulse at every site (`JOINTS` order) on the outer segment, N·s, by impulsive
/// Newton–Euler from the support side outwards: the support contact's impulse
/// `support_external` at the first site, then each site the previous one less the momentum
/// change of the segment between them (`change` in [`SegmentId::ALL`] order; no other external
/// impulse on the support leg or the trunk). Equal to [`internal_impulses`] where the body's
/// momentum change is the sum of the two external impulses; where it is not, the difference at
/// every site is that momentum residual.
pub fn internal_impulses_from_support(
    change: &[Vector2<f64>; 7],
    front: Side,
    support_external: Vector2<f64>,
) -> [Vector2<f64>; 7] {
    let in_chain = chain(front).map(|s| change[s.index()]);
    let mut out = [support_external; 7];
    for i in 1..7 {
        out[i] = out[i - 1] - in_chain[i - 1];
    }
    out
}
