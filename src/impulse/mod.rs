//! The paper's closed-form impulse model (§2–4), free of engine types.
//!
//! - [`chain`]: the body as a chain pinned at the support ball (the paper's formulation);
//! - [`fast`]: the same on fixed-size (stack) matrices, the production path;
//! - [`system`]: configuration-dependent matrices (M, J, K = J M⁻¹ Jᵀ, the S matrix of eq 22);
//! - [`laws`]: the external heel impulse under each contact law (eqs 10, 12, 13 and consistent ones);
//! - [`internal`]: internal impulses by impulsive Newton–Euler, and moment residuals;
//! - [`measure`]: impulse measure (eq 25) and belted ellipsoids (eq 24);
//! - [`unilateral`]: a floating body with unilateral contacts and joint limits (the engine's
//!   support), its impact resolved as the engine resolves it;
//! - [`analysis`]: all of it for one scenario, as the `impulse` command reports it.

pub mod analysis;
pub mod chain;
pub mod fast;
pub mod internal;
pub mod laws;
pub mod measure;
pub mod site;
pub mod system;
pub mod unilateral;

pub use analysis::{Analysis, analyse, evaluate_law, evaluate_law_reference};
pub use chain::{JOINTS, PinnedChain, Role};
pub use fast::{FastSystem, LawRoutes, MeasureSet, StrikeLaw};
pub use laws::{Law, Regime};
pub use site::Site;
pub use system::ImpactSystem;
