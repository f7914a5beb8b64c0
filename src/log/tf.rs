//! Builders of `/tf` messages: one `foxglove.FrameTransform` per body frame, parent `world`.
//! Sagittal (x, y) maps to Foxglove's (x, 0, z) as in [`super::scene`].

use super::foxglove::{FrameTransform, FrameTransforms};
use super::scene::{WORLD_FRAME, sagittal_rotation, to_3d};
use super::time::{Timestamp, log_time_ns};
use crate::error::Result;
use crate::model::Model;
use crate::posture::{Posture, Side};
use nalgebra::Vector2;

/// A body frame in the sagittal plane.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyFrame {
    /// Frame name, e.g. `thigh_r`.
    pub name: String,
    /// Origin in the world, m.
    pub origin: [f64; 2],
    /// Orientation, rad, CCW from the world frame.
    pub angle: f64,
}

/// The frames at simulated time `t_s` (s), each a child of `world`.
pub fn frame_transforms(t_s: f64, frames: &[BodyFrame]) -> Result<FrameTransforms> {
    let stamp = Timestamp::from_ns(log_time_ns(t_s)?);
    Ok(FrameTransforms {
        transforms: frames
            .iter()
            .map(|f| FrameTransform {
                timestamp: stamp,
                parent_frame_id: WORLD_FRAME.into(),
                child_frame_id: f.name.clone(),
                translation: to_3d(f.origin),
                rotation: sagittal_rotation(f.angle),
            })
            .collect(),
    })
}

/// The seven segment frames of a heel-strike posture (origin at each segment's proximal joint,
/// angles of `crate::model`), named anatomically with `front` the striking leg; `offset` (m)
/// moves the body.
pub fn posture_frames(
    model: &Model,
    posture: &Posture,
    front: Side,
    offset: [f64; 2],
) -> Vec<BodyFrame> {
    let p = posture.points(model);
    let a = posture.segment_angles();
    let o = Vector2::from(offset);
    let support = front.other();
    let frame = |name: String, origin: Vector2<f64>, angle: f64| BodyFrame {
        name,
        origin: [origin.x + o.x, origin.y + o.y],
        angle,
    };
    vec![
        frame("trunk".into(), p.hip, a.trunk),
        frame(format!("thigh{}", front.suffix()), p.hip, a.front_thigh),
        frame(
            format!("shank{}", front.suffix()),
            p.front_knee,
            a.front_shank,
        ),
        frame(
            format!("foot{}", front.suffix()),
            p.front_ankle,
            a.front_foot,
        ),
        frame(format!("thigh{}", support.suffix()), p.hip, a.support_thigh),
        frame(
            format!("shank{}", support.suffix()),
            p.support_knee,
            a.support_shank,
        ),
        frame(
            format!("foot{}", support.suffix()),
            p.support_ankle,
            a.support_foot,
        ),
    ]
}
