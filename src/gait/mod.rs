//! Walking: controller parameters as data ([`params`]), a gait-file field by its [`path`], the
//! controller ([`controller`]), its gains on another body ([`scaling`]) and the start of a walk
//! ([`start`]).

pub mod controller;
pub mod params;
pub mod path;
pub mod scaling;
pub mod start;

pub use controller::{BodyState, Controller, JointTorques, LegMode, LegState, Strike};
pub use params::Gait;
pub use scaling::{BodyScale, ReferenceBody};
pub use start::Start;
