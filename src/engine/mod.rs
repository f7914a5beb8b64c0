//! The physics engine boundary: the body of a [`crate::model::Model`] as one rapier2d-f64
//! multibody on a ground or belt surface. This module is the only place with rapier types and
//! with glam ⇄ nalgebra conversion; its public API is nalgebra and SI units.

pub mod body;
pub mod contact;
pub mod convert;
pub mod conveyor;
pub mod drive;
pub mod jacobian;
pub mod layout;
pub mod placement;
pub mod segment;
pub mod settings;
pub mod surface;
pub mod world;

pub use contact::ContactImpulse;
pub use layout::Layout;
pub use placement::{Placement, SegmentPose};
pub use segment::{FootPoint, SegmentId};
pub use settings::{DriveSettings, EngineSettings, SupportHold};
pub use world::{SurfaceSpec, World};
