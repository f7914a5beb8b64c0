//! The paper's figures as PNG and SVG (plotters, with a vendored font so that text renders on any
//! machine): those that need only the closed-form model, and those drawn from walks.
//!
//! - [`ellipsoids`]: Fig 6, belted impulse ellipsoids on the body;
//! - [`arrows`]: Fig 7, impulse arrows on the stick figure, ground vs treadmill;
//! - [`speed`]: Fig 8 (closed form), impulse per site against speed;
//! - [`belt_mass`]: support-leg treadmill ÷ ground ratio against belt mass;
//! - [`speed_walks`]: Fig 8 (walks), impulse per site against speed from the walks' strikes;
//! - [`force_plate`]: Fig 10, the 1 ms force-platform trace around heel strikes;
//! - [`walks`]: what the walk figures read from a walking sweep folder;
//! - [`trial`]: a measured trial's plate strikes against the closed form, and its fits;
//! - [`numbers`]: `figures.json`, the numbers every figure shows, for documents to cite;
//! - [`render`], [`chart`], [`font`], [`palette`], [`stick`], [`sites`]: what they share.

pub mod arrows;
pub mod belt_mass;
pub mod chart;
pub mod ellipsoids;
pub mod font;
pub mod force_plate;
pub mod numbers;
pub mod optimise;
pub mod palette;
pub mod render;
pub mod sites;
pub mod speed;
pub mod speed_walks;
pub mod stick;
pub mod trial;
pub mod walks;

pub use render::{Figure, render};

use crate::error::Result;
use crate::impulse::analyse;
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};

/// Default output folder of the figures.
pub const DEFAULT_OUT: &str = "output/paper/figures";

/// Writes every closed-form figure (PNG and SVG) and their numbers (`figures.json`) into
/// `out_dir`; returns the files written.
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
    files.push(out_dir.join(numbers::FILE));
    Ok(files)
}

/// Writes the walk figures (PNG and SVG) of the walking sweep folder `walks` into `out_dir`:
/// Fig 8 from the walks and Fig 10 (forces in body weights of `weight_n`, N), and their numbers
/// into `figures.json`; returns the files written.
pub fn walk_figures(walks: &Path, weight_n: f64, out_dir: &Path) -> Result<Vec<PathBuf>> {
    let runs = walks::load_runs(walks)?;
    let mut files = render(&speed_walks::WalkSpeedFigure::new(&runs), out_dir)?;
    files.extend(render(
        &force_plate::ForcePlateFigure::new(&runs, weight_n)?,
        out_dir,
    )?);
    files.push(out_dir.join(numbers::FILE));
    Ok(files)
}
