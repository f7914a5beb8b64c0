//! The physics engine boundary: the body of a [`crate::model::Model`] as one rapier2d-f64
//! multibody on a ground or belt surface. This module is the only place with rapier types and
//! with glam ⇄ nalgebra conversion; its public API is nalgebra and SI units.
//!
//! - [`world`]: [`World`], the body placed at a posture on a surface, stepped, read out;
//! - [`body`]: the human multibody (segments, foot contacts, joints, limits);
//! - [`surface`], [`spec`], [`conveyor`], [`drive`]: the ground or belt under the feet, the
//!   driven belt's tangent velocity and the inertial belt's speed servo;
//! - [`settings`], [`support_hold`], [`material`], [`validate`]: how a world is set up and
//!   what it refuses;
//! - [`layout`], [`segment`], [`foot_point`], [`placement`]: coordinates and names;
//! - [`jacobian`], [`contact`], [`convert`]: Jacobians and the inertia matrix, contact impulses,
//!   the glam ⇄ nalgebra boundary.

pub mod body;
pub mod contact;
pub mod convert;
pub mod conveyor;
pub mod drive;
pub mod foot_point;
pub mod jacobian;
pub mod layout;
pub mod material;
pub mod placement;
pub mod segment;
pub mod settings;
pub mod spec;
pub mod support_hold;
pub mod surface;
pub mod validate;
pub mod world;

pub use contact::ContactImpulse;
pub use drive::DriveSettings;
pub use foot_point::FootPoint;
pub use layout::Layout;
pub use material::ContactMaterial;
pub use placement::{Placement, SegmentPose};
pub use segment::SegmentId;
pub use settings::{
    EngineSettings, GRAVITY_M_PER_S2, LIMIT_SAFETY_RAD, RAPIER_CONTACT_FREQUENCY_HZ, SphereCentre,
    WALK_CONTACT_FREQUENCY_HZ,
};
pub use spec::SurfaceSpec;
pub use support_hold::SupportHold;
pub use world::World;
