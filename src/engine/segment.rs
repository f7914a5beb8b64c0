//! Names of the seven body segments as the engine addresses them (no role: `front`/`support`
//! belong to an impact, not to the body).

use crate::model::SegmentKind;
use crate::posture::Side;

/// One of the seven rigid segments of the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentId {
    Trunk,
    Thigh(Side),
    Shank(Side),
    Foot(Side),
}

impl SegmentId {
    /// Every segment, parents before children (the order links are added to the multibody).
    pub const ALL: [SegmentId; 7] = [
        SegmentId::Trunk,
        SegmentId::Thigh(Side::Right),
        SegmentId::Shank(Side::Right),
        SegmentId::Foot(Side::Right),
        SegmentId::Thigh(Side::Left),
        SegmentId::Shank(Side::Left),
        SegmentId::Foot(Side::Left),
    ];

    /// Position in [`SegmentId::ALL`].
    pub fn index(self) -> usize {
        SegmentId::ALL
            .iter()
            .position(|&s| s == self)
            .expect("every segment is listed")
    }

    /// The segment's kind (its parameters in the model).
    pub fn kind(self) -> SegmentKind {
        match self {
            SegmentId::Trunk => SegmentKind::Trunk,
            SegmentId::Thigh(_) => SegmentKind::Thigh,
            SegmentId::Shank(_) => SegmentKind::Shank,
            SegmentId::Foot(_) => SegmentKind::Foot,
        }
    }

    /// The segment its proximal joint attaches it to (`None` for the trunk, the free root).
    pub fn parent(self) -> Option<SegmentId> {
        match self {
            SegmentId::Trunk => None,
            SegmentId::Thigh(_) => Some(SegmentId::Trunk),
            SegmentId::Shank(side) => Some(SegmentId::Thigh(side)),
            SegmentId::Foot(side) => Some(SegmentId::Shank(side)),
        }
    }

    /// Anatomical name: `trunk`, `thigh_r`, … `foot_l`.
    pub fn name(self) -> String {
        match self {
            SegmentId::Trunk => "trunk".into(),
            SegmentId::Thigh(side) => format!("thigh{}", side.suffix()),
            SegmentId::Shank(side) => format!("shank{}", side.suffix()),
            SegmentId::Foot(side) => format!("foot{}", side.suffix()),
        }
    }

    /// Name of the proximal joint: `hip_r`, `knee_r`, `ankle_r`, … (`None` for the trunk).
    pub fn joint_name(self) -> Option<String> {
        match self {
            SegmentId::Trunk => None,
            SegmentId::Thigh(side) => Some(format!("hip{}", side.suffix())),
            SegmentId::Shank(side) => Some(format!("knee{}", side.suffix())),
            SegmentId::Foot(side) => Some(format!("ankle{}", side.suffix())),
        }
    }
}
