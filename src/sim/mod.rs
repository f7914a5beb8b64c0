//! Walking simulation: the controller drives the engine body; every heel strike is analysed with
//! the closed form as it happens ([`walk`], its stages over [`walk::WalkData`]; a strike's
//! [`window`] and [`strike`] record; the body's [`state`]; the [`summary`]; the [`log`]; the
//! options from the command line in [`setup`] and [`cli`]).

pub mod cli;
pub mod log;
pub mod second;
pub mod setup;
pub mod state;
pub mod strike;
pub mod summary;
pub mod support;
pub mod torque;
pub mod walk;
pub mod window;

pub use cli::{SimulateArgs, StepArgs, simulate};
pub use strike::{FirstContact, StrikeRecord};
pub use torque::JointValues;
pub use walk::{LimitExcursion, RunSummary, Status, WalkOptions, WalkOutcome, walk, walk_report};
