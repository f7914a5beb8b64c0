//! heelstrike: impulses at heel strike in human walking, on the ground and on a treadmill.
//!
//! The closed-form model of So, Yi & Han (2008) ([`impulse`]) on a planar 7-link body
//! ([`model`], [`posture`]), for impact scenarios read from files ([`scenario`]). The command
//! line's jobs, one function per subcommand, are in [`jobs`].

pub mod crosscheck;
pub mod engine;
pub mod error;
pub mod figures;
pub mod gait;
pub mod impulse;
pub mod input;
pub mod jobs;
pub mod log;
pub mod model;
pub mod posture;
pub mod realism;
pub mod report;
pub mod scenario;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod tree;

pub use error::{Error, Result};
