//! Batch sweeps: a grid of runs (speeds × surfaces × belt masses × restitutions), run in
//! parallel, each into its own folder, with a summary table that is bit-identical for the same
//! inputs whatever the thread count, completion order or sharding.
//!
//! - [`grid`]: [`SweepGrid`] → ordered [`RunSpec`]s with stable ids;
//! - [`shard`]: [`Shard`], a deterministic 1/N of a grid;
//! - [`runner`]: the [`Runner`] trait a simulation implements, and what it returns;
//! - [`row`]: one summary row per run and law, and the columns;
//! - [`table`]: `summary.csv` / `summary.json`, atomic writes;
//! - [`manifest`]: `sweep.json`, what a sweep folder holds;
//! - [`progress`]: bar or plain lines on stderr;
//! - [`run`]: [`run_sweep`], with resume;
//! - [`mod@merge`]: [`merge()`], joining shard folders;
//! - [`closed_form`]: [`ClosedFormRunner`], one closed-form heel strike per run;
//! - [`walking`]: [`walking::WalkRunner`], one walk per run;
//! - [`trial`]: [`trial::TrialRunner`], one motion-capture trial per run.
//!
//! `docs/sweeps.md` describes the folder layout, the columns and running on a cluster.

pub mod closed_form;
pub mod grid;
pub mod manifest;
pub mod merge;
pub mod paper;
pub mod progress;
pub mod row;
pub mod run;
pub mod runner;
pub mod shard;
pub mod table;
pub mod trial;
pub mod walking;

pub use closed_form::ClosedFormRunner;
pub use grid::{RunSpec, SurfaceKind, SweepGrid};
pub use merge::{MergeReport, merge};
pub use progress::Progress;
pub use row::{RowStatus, SummaryRow, columns};
pub use run::{SweepReport, run_sweep};
pub use runner::{LawSummary, MeasuredRun, RunOutcome, RunStatus, Runner, Stat};
pub use shard::Shard;
