//! heelstrike: impulses at heel strike in human walking, on the ground and on a treadmill.
//!
//! The closed-form model of So, Yi & Han (2008) on a planar 7-link body, evaluated at heel
//! strikes that a rapier2d-f64 multibody walks into, and cross-checked against what the engine
//! did. The modules, from the data in to the results out:
//!
//! - inputs: [`model`] (the body: segments, contact points, joint ranges; Winter's generator),
//!   [`posture`] (clinical angles → segment angles and world points), [`scenario`] (one heel
//!   strike: posture, surface, velocities, e, μ, laws), [`gait`] (the walking controller's
//!   parameters and the controller), [`input`] (the one checking layer: every number's range),
//!   [`builtin`] (the default inputs built into the binary), [`error`] (the one error type);
//! - the closed form, free of engine types: [`tree`] (a planar kinematic tree as data) and
//!   [`impulse`] (the paper's §2–4: pinned chain, system matrices, laws, internal impulses,
//!   measures, the analysis of one strike);
//! - the engine: [`engine`] (the only module with rapier types: the body, the surface, the
//!   world) and [`crosscheck`] (one impact in the engine against the closed form);
//! - walking: [`sim`] (a walk, every strike analysed as it happens) and [`realism`] (gait cycles
//!   against Winter's normal gait);
//! - real trials: [`trial`] (C3D files: markers, events, force plates at the analog rate);
//! - batches and studies: [`sweep`] (grids of runs in parallel, resumable, shardable),
//!   [`study`] (closed-form parameter studies);
//! - outputs: [`log`] (MCAP logs), [`figures`] (PNG and SVG), [`report`] (terminal tables);
//! - [`jobs`]: one function per command-line subcommand (`main.rs` only parses and calls them).
//!
//! One heel strike, from the command line to its line in `strikes.jsonl`: `main` →
//! [`sim::simulate`] → [`sim::walk()`], whose loop runs the stages of `sim::walk::WalkData`
//! (`sense`, `close_window`, `accept_strike`, `record`, `fell`, `choose_step`, `actuate`,
//! `advance`). `advance` captures the pre-impact state ([`sim::strike::PreImpact`]) before every
//! step; when the controller accepts a touchdown as a strike, `accept_strike`
//! opens an `sim::window::ImpactWindow` on that state; `close_window` adds the engine's
//! contact impulses of each step and, once the window has its steps,
//! `ImpactWindow::close` builds the complete [`sim::StrikeRecord`] (the closed
//! form of every law at the pre-impact state, [`impulse::evaluate_law`], beside the engine's
//! impulses), which is appended to `strikes.jsonl` at once.

pub mod builtin;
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
pub mod optimise;
pub mod posture;
pub mod realism;
pub mod report;
pub mod scenario;
pub mod sim;
pub mod study;
pub mod sweep;
pub mod tree;
pub mod trial;
pub mod tune;

pub use error::{Error, Result};
