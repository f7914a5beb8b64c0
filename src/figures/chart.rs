//! What the chart panels of the figures share: the grid's style, the legend's line key, lines of
//! note text, and ± 1 s.d. error bars.

use super::font::FAMILY as F;
use super::palette;
use super::render::DrawResult;
use plotters::chart::MeshStyle;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

/// The mesh of a panel in the figures' style: axis descriptions, tick labels, no light lines
/// and light-grey bold lines. The caller adds tick counts and formatters, then draws.
pub fn grid<'a, 'b, DB, X, Y>(
    chart: &'b mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
) -> MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style((F, palette::AXIS))
        .label_style((F, palette::TICK))
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225));
    mesh
}

/// A legend key: a 20 px line of `colour`, 3 px wide.
pub fn line_key(colour: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
}

/// Lines of note text on `area`, each at its pixel position.
pub fn notes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lines: &[(&str, (i32, i32))],
) -> DrawResult<DB> {
    for &(text, at) in lines {
        area.draw(&Text::new(text.to_string(), at, (F, palette::NOTE)))?;
    }
    Ok(())
}

/// Error bars at each `(x, mean, s.d.)`: a vertical line over mean ± s.d. with caps `cap` wide
/// either side (x units), 1 px of `colour`.
pub fn error_bars<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    points: impl IntoIterator<Item = (f64, f64, f64)>,
    cap: f64,
    colour: RGBColor,
) -> DrawResult<DB>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (v, mean, sd) in points {
        let (lo, hi) = (mean - sd, mean + sd);
        for line in [
            vec![(v, lo), (v, hi)],
            vec![(v - cap, lo), (v + cap, lo)],
            vec![(v - cap, hi), (v + cap, hi)],
        ] {
            chart.draw_series(std::iter::once(PathElement::new(
                line,
                colour.stroke_width(1),
            )))?;
        }
    }
    Ok(())
}
