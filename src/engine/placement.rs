//! Where every segment of a posture sits in the world: segment-frame origin (the proximal joint)
//! and angle, with the support ball at the world origin on the surface line y = 0.

use super::segment::SegmentId;
use crate::model::Model;
use crate::posture::{Posture, Side};
use nalgebra::Vector2;

/// World pose of one segment's frame (the frames of [`crate::model`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentPose {
    /// Frame origin (the proximal joint; the hip for the trunk), m.
    pub origin: Vector2<f64>,
    /// Segment angle, rad, CCW from upright.
    pub angle: f64,
}

/// The seven segment poses of a posture, [`SegmentId::ALL`] order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub poses: [SegmentPose; 7],
}

impl Placement {
    /// Places a posture with `front` as the striking leg and the other leg as support.
    pub fn new(model: &Model, posture: &Posture, front: Side) -> Placement {
        let a = posture.segment_angles();
        let p = posture.points(model);
        let poses = SegmentId::ALL.map(|segment| {
            let front_leg = |side: Side| side == front;
            let (origin, angle) = match segment {
                SegmentId::Trunk => (p.hip, a.trunk),
                SegmentId::Thigh(side) if front_leg(side) => (p.hip, a.front_thigh),
                SegmentId::Thigh(_) => (p.hip, a.support_thigh),
                SegmentId::Shank(side) if front_leg(side) => (p.front_knee, a.front_shank),
                SegmentId::Shank(_) => (p.support_knee, a.support_shank),
                SegmentId::Foot(side) if front_leg(side) => (p.front_ankle, a.front_foot),
                SegmentId::Foot(_) => (p.support_ankle, a.support_foot),
            };
            SegmentPose { origin, angle }
        });
        Placement { poses }
    }

    /// Pose of one segment.
    pub fn pose(&self, segment: SegmentId) -> SegmentPose {
        self.poses[segment.index()]
    }

    /// Joint angle of a segment's proximal joint: its angle minus its parent's, rad.
    pub fn joint_angle(&self, segment: SegmentId) -> Option<f64> {
        segment
            .parent()
            .map(|parent| self.pose(segment).angle - self.pose(parent).angle)
    }
}
