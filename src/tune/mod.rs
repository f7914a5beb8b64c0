//! `heelstrike tune`: a seeded, reproducible search of gait parameters (CMA-ES or a coordinate
//! search) with the objective as data (docs/walking.md, "Tuning"). The [`recipe`] names the free
//! parameters (gait-file field paths, [`crate::gait::path`], with bounds), the scenarios and the
//! weighted [`target`]s; the [`objective`] scores what a walk showed; [`evaluate`] walks one
//! candidate; [`search`] runs CMA-ES or the coordinate search; [`output`] writes the best gait,
//! the per-generation CSV and the best candidate's terms.

pub mod evaluate;
pub mod objective;
pub mod output;
pub mod recipe;
pub mod search;
pub mod target;

pub use evaluate::{Candidate, Evaluator};
pub use recipe::Recipe;
pub use search::{Progress, SearchRun, Searched, Step, search};
