//! The paper's figures that need only the closed-form model, as PNG and SVG (plotters, with a
//! vendored font so that text renders on any machine).
//!
//! - [`ellipsoids`]: Fig 6, belted impulse ellipsoids on the body;
//! - [`arrows`]: Fig 7, impulse arrows on the stick figure, ground vs treadmill;
//! - [`speed`]: Fig 8, impulse per site against speed;
//! - [`belt_mass`]: support-leg treadmill ÷ ground ratio against belt mass;
//! - [`render`], [`font`], [`palette`], [`stick`], [`sites`]: what they share.

pub mod arrows;
pub mod belt_mass;
pub mod ellipsoids;
pub mod font;
pub mod palette;
pub mod render;
pub mod sites;
pub mod speed;
pub mod stick;

pub use render::{Figure, render};

use crate::error::Result;
use crate::impulse::analyse;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Default output folder of the figures.
pub const DEFAULT_OUT: &str = "output/paper/figures";

/// Writes every closed-form figure (PNG and SVG) into `out_dir`; returns the files written.
/// Fig 6 uses the ground scenario; the others compare `ground` with `treadmill` (a belt scenario;
/// its belt is driven for Figs 7 and 8 if the file says so, and inertial in the belt-mass study).
pub fn closed_form_figures(
    ground: &Scenario,
    treadmill: &Scenario,
    out_dir: &Path,
) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    files.extend(render(
        &ellipsoids::EllipsoidFigure::new(ground, &analyse(ground)),
        out_dir,
    )?);
    files.extend(render(
        &arrows::ArrowFigure::new(ground, treadmill),
        out_dir,
    )?);
    files.extend(render(
        &speed::SpeedFigure::new(ground, treadmill)?,
        out_dir,
    )?);
    files.extend(render(
        &belt_mass::BeltMassFigure::new(ground, treadmill)?,
        out_dir,
    )?);
    Ok(files)
}
