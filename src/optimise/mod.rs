//! The heel-strike posture that spares the joints (issue 16, the paper's "ongoing work"): the
//! posture within human heel-strike bounds that minimises the closed form's impulses at chosen
//! sites, keeping the front heel and the support ball on the surface (docs/optimise.md).
//!
//! - [`bounds`]: the bounds file (`gaits/strike_bounds.toml`), checked against the model;
//! - [`problem`]: the objective, what is held fixed, the closing solve and feasibility;
//! - [`spec`]: the command-line words (sites, angles, law, keep) and the checked problem;
//! - [`search`]: seeded particle swarms from several seeds, each best point refined;
//! - [`refine`]: projected Newton with active constraints, and the first-order (KKT) check;
//! - [`report`]: the document written to `optimum.json`;
//! - [`subjects`]: the measured subjects' strikes (C3D trials) beside the optimum.
//!
//! The global search is argmin's `ParticleSwarm`: argmin is a maintained, general optimisation
//! framework whose solvers take a seeded generator and bounds, and which runs on plain `Vec<f64>`
//! (no second nalgebra beside this crate's 0.35; the `cmaes` crate pins nalgebra 0.33). argmin has
//! no bound-constrained Newton method, so the refinement (a projected Newton on at most six
//! angles with finite-difference derivatives) is written here.

pub mod bounds;
pub mod problem;
pub mod refine;
pub mod report;
pub mod search;
pub mod spec;
pub mod subjects;

pub use bounds::{DEFAULT_BOUNDS, StrikeBounds};
pub use problem::{Keep, Measure, Objective, Problem};
pub use report::{OptimumReport, report};
pub use search::{SearchResult, SearchSettings, search};
