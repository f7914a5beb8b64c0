//! Reading the walker's state off the engine for the controller and the records.

use crate::engine::{FootPoint, SegmentId, World};
use crate::gait::{BodyState, LegState};
use crate::posture::{Posture, SegmentAngles, Side};
use nalgebra::Vector2;

/// The legs in controller order (0 right, 1 left).
pub const SIDES: [Side; 2] = [Side::Right, Side::Left];

/// Whole-body centre of mass position and velocity, world frame, m and m/s; the velocity as the
/// controller senses it (`World::sensed_segment_velocity`, one step late).
pub fn centre_of_mass(world: &World) -> (Vector2<f64>, Vector2<f64>) {
    let model = world.model();
    let mut p = Vector2::zeros();
    let mut v = Vector2::zeros();
    let mut m = 0.0;
    for segment in SegmentId::ALL {
        let mass = model.inertial(segment.kind()).mass;
        p += mass * world.com_world(segment);
        v += mass * world.sensed_segment_velocity(segment).0;
        m += mass;
    }
    (p / m, v / m)
}

/// Normal contact impulse of the last step on a foot (heel + ball), N·s.
pub fn foot_normal_impulse(world: &World, side: Side) -> f64 {
    FootPoint::ALL
        .iter()
        .map(|&p| world.contact_impulse(side, p).normal)
        .sum()
}

/// The controller's view of the body after the last step, rates as sensed (one step late).
/// `touchdown[leg]` is set by the caller.
pub fn body_state(world: &World) -> BodyState {
    let (com, com_v) = centre_of_mass(world);
    let surface_v = world.surface_velocity();
    let dt = world.last_step_s();
    let angle = |s| world.segment_angle(s);
    let rate = |s| world.sensed_segment_velocity(s).1;
    let trunk = SegmentId::Trunk;
    let legs = SIDES.map(|side| {
        let (thigh, shank, foot) = (
            SegmentId::Thigh(side),
            SegmentId::Shank(side),
            SegmentId::Foot(side),
        );
        LegState {
            hip: angle(thigh) - angle(trunk),
            hip_rate: rate(thigh) - rate(trunk),
            knee: angle(shank) - angle(thigh),
            knee_rate: rate(shank) - rate(thigh),
            ankle: angle(foot) - angle(shank),
            ankle_rate: rate(foot) - rate(shank),
            thigh_angle: angle(thigh),
            thigh_rate: rate(thigh),
            ankle_x: world.point_world(foot, Vector2::zeros()).x,
            load_n: foot_normal_impulse(world, side) / dt,
            touchdown: false,
        }
    });
    BodyState {
        time: world.time_s(),
        trunk_angle: angle(trunk),
        trunk_rate: rate(trunk),
        com_x: com.x,
        com_vx: com_v.x - surface_v.x,
        legs,
    }
}

/// The posture of the body with `front` as the striking leg, from the engine's segment angles.
pub fn posture_of(world: &World, front: Side) -> Posture {
    let support = front.other();
    let angle = |s| world.segment_angle(s);
    Posture::from_segment_angles(&SegmentAngles {
        trunk: angle(SegmentId::Trunk),
        support_thigh: angle(SegmentId::Thigh(support)),
        support_shank: angle(SegmentId::Shank(support)),
        support_foot: angle(SegmentId::Foot(support)),
        front_thigh: angle(SegmentId::Thigh(front)),
        front_shank: angle(SegmentId::Shank(front)),
        front_foot: angle(SegmentId::Foot(front)),
    })
}

/// Velocity of a foot point relative to the surface, m/s.
pub fn foot_point_velocity(world: &World, side: Side, point: FootPoint) -> Vector2<f64> {
    let local = match point {
        FootPoint::Heel => world.model().heel_local(),
        FootPoint::Ball => world.model().ball_local(),
    };
    let j = world.point_jacobian(SegmentId::Foot(side), local);
    let v = j * world.generalized_velocity();
    Vector2::new(v[0], v[1]) - world.surface_velocity()
}

/// Linear momentum of every segment, [`SegmentId::ALL`] order, world frame, N·s.
pub fn segment_momenta(world: &World) -> [Vector2<f64>; 7] {
    SegmentId::ALL.map(|s| world.segment_velocity(s).0 * world.model().inertial(s.kind()).mass)
}
