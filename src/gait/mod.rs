//! Walking: controller parameters as data ([`params`]), a gait-file field by its [`path`], and the
//! controller ([`controller`]).

pub mod controller;
pub mod params;
pub mod path;
pub mod scaling;

pub use controller::{BodyState, Controller, JointTorques, LegMode, LegState, Strike};
pub use params::Gait;
pub use scaling::{BodyScale, ReferenceBody};
