//! The engine's generalized coordinates: the human multibody's degrees of freedom (free trunk
//! root first: trunk COM velocity x, y in m/s and trunk angular velocity in rad/s, world frame;
//! then one relative joint rate per hip, knee and ankle, rad/s), followed by the belt's
//! translation along x (m/s) when the belt is a body.

use super::segment::SegmentId;

/// Index and name of every engine generalized coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Coordinate names, in order: `trunk_vx`, `trunk_vy`, `trunk_w`, then joint names
    /// (`hip_r`, …), then `belt_x` if present.
    pub names: Vec<String>,
    /// Index of each segment's proximal-joint coordinate, [`SegmentId::ALL`] order
    /// (`None` for the trunk, whose three coordinates are 0, 1, 2).
    pub joint: [Option<usize>; 7],
    /// Index of the belt coordinate, for an inertial belt.
    pub belt: Option<usize>,
    /// Number of human coordinates (the belt's, if any, comes after them).
    pub human_dof: usize,
}

impl Layout {
    /// Total number of generalized coordinates.
    pub fn dof(&self) -> usize {
        self.names.len()
    }

    /// The coordinate of a segment's proximal joint.
    pub fn joint_of(&self, segment: SegmentId) -> Option<usize> {
        self.joint[segment.index()]
    }
}
