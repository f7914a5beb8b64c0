//! The single-impact cross-check: the engine's heel strike against the closed form.
//!
//! - [`initial`]: the pre-impact velocity field in engine coordinates;
//! - [`roles`]: which segments lie outboard of each internal-impulse site;
//! - [`experiment`]: one impact in the engine, measured, post-impact drift extrapolated out;
//! - [`law`]: the `unilateral` law built for the impact from the engine's pre-impact state;
//! - [`compare`]: engine against closed form, row by row;
//! - [`check`]: the whole cross-check over a list of time steps;
//! - [`table`]: the terminal table.

pub mod check;
pub mod compare;
pub mod experiment;
pub mod initial;
pub mod law;
pub mod roles;
pub mod table;

pub use check::{CrossCheck, CrossCheckOptions, crosscheck};
pub use experiment::{EngineMeasurement, measure};
pub use table::crosscheck_table;
