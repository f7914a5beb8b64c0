//! The paper's formulation: the body as a chain rooted at the support ball, which is pinned by a
//! revolute joint to the surface (on an inertial belt, to the belt body, itself on a free prismatic
//! joint along x).
//!
//! Chain order (body = its inboard joint): support foot (support contact), support shank (support
//! ankle), support thigh (support knee), trunk (support hip), front thigh (front hip), front shank
//! (front knee), front foot (front ankle). The trunk and both thighs meet at the hip: the support
//! hip joint carries everything above it, the front hip joint the front leg.
//! Joint coordinates: relative angles, rad, CCW +; the belt coordinate in m.

use crate::model::{Model, SegmentKind};
use crate::posture::{Posture, Side};
use crate::scenario::Surface;
use crate::tree::{JointKind, Kinematics, Tree, TreeBody};
use nalgebra::{DVector, Vector2};
use serde::{Deserialize, Serialize};

/// A human segment by its role in a heel strike, in chain order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    SupportFoot,
    SupportShank,
    SupportThigh,
    Trunk,
    FrontThigh,
    FrontShank,
    FrontFoot,
}

impl Role {
    /// The seven segments in chain order.
    pub const ALL: [Role; 7] = [
        Role::SupportFoot,
        Role::SupportShank,
        Role::SupportThigh,
        Role::Trunk,
        Role::FrontThigh,
        Role::FrontShank,
        Role::FrontFoot,
    ];

    /// The segment's kind.
    pub fn kind(self) -> SegmentKind {
        match self {
            Role::SupportFoot | Role::FrontFoot => SegmentKind::Foot,
            Role::SupportShank | Role::FrontShank => SegmentKind::Shank,
            Role::SupportThigh | Role::FrontThigh => SegmentKind::Thigh,
            Role::Trunk => SegmentKind::Trunk,
        }
    }

    /// The body side of the segment when `front` strikes (`None` for the trunk): the one
    /// role → segment mapping.
    pub fn side(self, front: Side) -> Option<Side> {
        match self {
            Role::SupportFoot | Role::SupportShank | Role::SupportThigh => Some(front.other()),
            Role::Trunk => None,
            Role::FrontThigh | Role::FrontShank | Role::FrontFoot => Some(front),
        }
    }

    /// Anatomical name of the segment when `front` strikes: `trunk`, `thigh_r`, … `foot_l`.
    pub fn anatomical(self, front: Side) -> String {
        let side = self.side(front).map_or("", Side::suffix);
        format!("{}{side}", self.kind().name())
    }

    /// Report name of the segment.
    pub fn name(self) -> &'static str {
        match self {
            Role::SupportFoot => "support_foot",
            Role::SupportShank => "support_shank",
            Role::SupportThigh => "support_thigh",
            Role::Trunk => "trunk",
            Role::FrontThigh => "front_thigh",
            Role::FrontShank => "front_shank",
            Role::FrontFoot => "front_foot",
        }
    }

    /// Report name of the segment's inboard joint in the support-rooted chain.
    pub fn inboard_joint(self) -> &'static str {
        JOINTS[self as usize]
    }
}

/// The seven internal-impulse sites' names, in chain order (the inboard joint of each [`Role`]).
pub const JOINTS: [&str; 7] = super::site::JOINT_NAMES;

/// The support-pinned chain of one posture on one surface.
#[derive(Debug, Clone)]
pub struct PinnedChain {
    /// The kinematic tree (belt body first, if any).
    pub tree: Tree,
    /// Joint coordinates of the posture.
    pub q: DVector<f64>,
    /// Forward kinematics at `q`.
    pub kinematics: Kinematics,
    /// Index of the belt body, for `belt_inertial`.
    pub belt: Option<usize>,
    /// Tree index of each human segment, in [`Role`] order.
    pub segment: [usize; 7],
    /// Heel contact point in the front foot frame, m.
    pub heel_local: Vector2<f64>,
}

impl PinnedChain {
    /// Builds the chain for a (closed) posture with the support ball at the origin: the belt
    /// body (for `belt_inertial`), then the seven segments from the support foot out.
    pub fn new(model: &Model, posture: &Posture, surface: Surface) -> PinnedChain {
        let mut bodies = Vec::new();
        let mut q = Vec::new();
        let belt = belt_body(surface).map(|body| {
            bodies.push(body);
            q.push(0.0);
            0
        });
        let mut segment = [0; 7];
        for (k, link) in links(model, posture).into_iter().enumerate() {
            let inertial = model.inertial(link.role.kind());
            let parent = if k == 0 { belt } else { Some(segment[k - 1]) };
            segment[k] = bodies.len();
            bodies.push(TreeBody {
                name: link.role.name().into(),
                parent,
                joint: JointKind::Revolute,
                parent_anchor: link.parent_anchor,
                child_anchor: link.child_anchor,
                mass: inertial.mass,
                inertia: inertial.inertia,
                com: inertial.com,
            });
            q.push(link.angle);
        }
        let tree = Tree { bodies };
        let q = DVector::from_vec(q);
        let kinematics = tree.kinematics(&q);
        PinnedChain {
            tree,
            q,
            kinematics,
            belt,
            segment,
            heel_local: model.heel_local(),
        }
    }

    /// Tree index of a segment.
    pub fn body(&self, role: Role) -> usize {
        self.segment[role as usize]
    }

    /// World position of the front heel, m.
    pub fn heel_world(&self) -> Vector2<f64> {
        self.tree.point_world(
            &self.kinematics,
            self.body(Role::FrontFoot),
            self.heel_local,
        )
    }
}

/// The belt's body on its prismatic degree of freedom along x, for `belt_inertial` only.
fn belt_body(surface: Surface) -> Option<TreeBody> {
    match surface {
        Surface::BeltInertial { mass_kg } => Some(TreeBody {
            name: "belt".into(),
            parent: None,
            joint: JointKind::Prismatic(Vector2::x()),
            parent_anchor: Vector2::zeros(),
            child_anchor: Vector2::zeros(),
            mass: mass_kg,
            inertia: 0.0,
            com: Vector2::zeros(),
        }),
        Surface::Ground | Surface::BeltKinematic => None,
    }
}

/// One segment of the chain: its joint's anchors (parent frame, own frame; m) and relative angle
/// (rad).
pub(crate) struct Link {
    pub(crate) role: Role,
    pub(crate) parent_anchor: Vector2<f64>,
    pub(crate) child_anchor: Vector2<f64>,
    pub(crate) angle: f64,
}

/// The seven segments from the support foot (pinned at its ball) to the front foot.
pub(crate) fn links(model: &Model, posture: &Posture) -> [Link; 7] {
    let a = posture.segment_angles();
    let origin = Vector2::zeros();
    let lt = model.thigh.length_m;
    let ls = model.shank.length_m;
    let link = |role, parent_anchor, child_anchor, angle| Link {
        role,
        parent_anchor,
        child_anchor,
        angle,
    };
    [
        // The ball at the world (or belt) origin.
        link(
            Role::SupportFoot,
            origin,
            model.ball_local(),
            a.support_foot,
        ),
        // Ankle = foot origin, knee = shank origin, hip = thigh origin.
        link(
            Role::SupportShank,
            origin,
            Vector2::new(0.0, -ls),
            a.support_shank - a.support_foot,
        ),
        link(
            Role::SupportThigh,
            origin,
            Vector2::new(0.0, -lt),
            a.support_thigh - a.support_shank,
        ),
        link(Role::Trunk, origin, origin, a.trunk - a.support_thigh),
        // Hip = trunk origin.
        link(Role::FrontThigh, origin, origin, a.front_thigh - a.trunk),
        link(
            Role::FrontShank,
            Vector2::new(0.0, -lt),
            origin,
            a.front_shank - a.front_thigh,
        ),
        link(
            Role::FrontFoot,
            Vector2::new(0.0, -ls),
            origin,
            a.front_foot - a.front_shank,
        ),
    ]
}
