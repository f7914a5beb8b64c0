//! Walking simulation: the controller drives the engine body; every heel strike is analysed with
//! the closed form as it happens ([`walk`], [`strike`], [`state`]).

pub mod log;
pub mod setup;
pub mod state;
pub mod strike;
pub mod walk;

pub use strike::StrikeRecord;
pub use walk::{
    LimitExcursion, PeakTorque, RunSummary, Status, WalkOptions, WalkOutcome, walk, walk_report,
};
