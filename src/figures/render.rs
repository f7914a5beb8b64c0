//! One figure, two files: every figure draws onto a generic plotters backend and is rendered
//! once to PNG (bitmap) and once to SVG.

use super::font;
use super::numbers::{self, Numbers};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The result of drawing on a backend.
pub type DrawResult<DB> =
    std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can be drawn on any backend.
pub trait Figure {
    /// File stem, e.g. `fig6_ellipsoids`.
    fn stem(&self) -> &str;
    /// Size in pixels (PNG) or SVG user units, (width, height).
    fn size(&self) -> (u32, u32);
    /// Draws the whole figure on `root` (already filled white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
    /// The numbers the figure shows, for `figures.json`.
    fn numbers(&self) -> Numbers;
}

/// Writes `STEM.png` and `STEM.svg` into `dir` (created if missing) and the figure's numbers
/// into `dir/figures.json`; returns the two figure paths.
pub fn render(figure: &impl Figure, dir: &Path) -> Result<Vec<PathBuf>> {
    font::ensure_registered()?;
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        file: dir.to_path_buf(),
        source,
    })?;
    let png = dir.join(format!("{}.png", figure.stem()));
    let svg = dir.join(format!("{}.svg", figure.stem()));
    let failed = |file: &Path, e: &dyn std::fmt::Display| Error::Figure {
        file: file.to_path_buf(),
        reason: e.to_string(),
    };
    {
        let root = BitMapBackend::new(&png, figure.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&png, &e))?;
        figure.draw(&root).map_err(|e| failed(&png, &e))?;
        root.present().map_err(|e| failed(&png, &e))?;
    }
    {
        let root = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        root.fill(&WHITE).map_err(|e| failed(&svg, &e))?;
        figure.draw(&root).map_err(|e| failed(&svg, &e))?;
        root.present().map_err(|e| failed(&svg, &e))?;
    }
    numbers::record(dir, figure.stem(), figure.numbers())?;
    Ok(vec![png, svg])
}

/// Draws a chart's series labels in the figures' style (white box, black border, note font) at
/// `position`.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> DrawResult<DB> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((font::FAMILY, super::palette::NOTE))
        .draw()
}
