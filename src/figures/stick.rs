//! The stick figure and the surface it stands on, drawn in world metres on a chart (support ball
//! at the origin, x forward, y up), plus the arrow and equal-aspect helpers the body figures share.

use super::font::FAMILY as F;
use super::palette;
use super::render::DrawResult;
use crate::posture::PosturePoints;
use crate::scenario::Surface;
use nalgebra::Vector2;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// A chart in world metres.
pub type WorldChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A body panel's chart on `cell`: `caption`, x from `x.0` to `x.1` and y likewise (m, from
/// [`equal_aspect`]), labelled axes, no mesh.
pub fn world_chart<'a, DB: DrawingBackend>(
    cell: &'a DrawingArea<DB, Shift>,
    caption: &str,
    (x, y): ((f64, f64), (f64, f64)),
) -> Result<WorldChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = ChartBuilder::on(cell)
        .caption(caption, (F, palette::CAPTION))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x, forward (m)")
        .y_desc("y, up (m)")
        .axis_desc_style((F, palette::AXIS))
        .label_style((F, palette::TICK))
        .draw()?;
    Ok(chart)
}

fn xy(p: Vector2<f64>) -> (f64, f64) {
    (p.x, p.y)
}

/// Draws the seven segments (trunk, thighs, shanks, feet as heel–ball–ankle triangles) and the
/// joints; support leg and front leg in their own colours. The trunk is the model's head–arms–
/// trunk segment from the hip to its top end (the shoulder; no head is drawn), capped by a bar.
pub fn draw_body<DB: DrawingBackend>(
    chart: &mut WorldChart<'_, DB>,
    p: &PosturePoints,
) -> DrawResult<DB> {
    let leg = |hip, knee, ankle, heel, ball| vec![hip, knee, ankle, heel, ball, ankle];
    let support = leg(
        p.hip,
        p.support_knee,
        p.support_ankle,
        p.support_heel,
        p.support_ball,
    );
    let front = leg(
        p.hip,
        p.front_knee,
        p.front_ankle,
        p.front_heel,
        p.front_ball,
    );
    for (points, colour) in [(support, palette::SUPPORT_LEG), (front, palette::FRONT_LEG)] {
        chart.draw_series(std::iter::once(PathElement::new(
            points.into_iter().map(xy).collect::<Vec<_>>(),
            colour.mix(0.55).stroke_width(4),
        )))?;
    }
    chart.draw_series(std::iter::once(PathElement::new(
        vec![xy(p.hip), xy(p.trunk_top)],
        palette::TRUNK.mix(0.55).stroke_width(6),
    )))?;
    let along = (p.trunk_top - p.hip).normalize();
    let cap = Vector2::new(-along.y, along.x) * 0.03;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![xy(p.trunk_top - cap), xy(p.trunk_top + cap)],
        palette::TRUNK.stroke_width(3),
    )))?;
    let joints = [
        p.hip,
        p.support_knee,
        p.support_ankle,
        p.front_knee,
        p.front_ankle,
    ];
    chart.draw_series(
        joints
            .into_iter()
            .map(|j| Circle::new(xy(j), 4, BLACK.filled())),
    )?;
    Ok(())
}

/// Draws the surface line over `x` (m); a belt is a dark band with its velocity (m/s) marked.
pub fn draw_surface<DB: DrawingBackend>(
    chart: &mut WorldChart<'_, DB>,
    x: (f64, f64),
    surface: Surface,
    belt_velocity_x: f64,
) -> DrawResult<DB> {
    match surface {
        Surface::Ground => {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                palette::GROUND.stroke_width(3),
            )))?;
            let hatch = 0.04;
            let mut h = x.0;
            while h < x.1 - hatch {
                chart.draw_series(std::iter::once(PathElement::new(
                    vec![(h + hatch, 0.0), (h, -hatch)],
                    palette::GROUND.stroke_width(1),
                )))?;
                h += hatch;
            }
        }
        Surface::BeltKinematic | Surface::BeltInertial { .. } => {
            let depth = 0.035;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x.0, -depth), (x.1, 0.0)],
                palette::BELT.mix(0.85).filled(),
            )))?;
            let label = match surface {
                Surface::BeltInertial { mass_kg } => {
                    format!("belt {belt_velocity_x:+.2} m/s, {mass_kg:.0} kg")
                }
                _ => format!("driven belt {belt_velocity_x:+.2} m/s"),
            };
            let y = -depth - 0.05;
            let from = x.0 + 0.12 * (x.1 - x.0);
            let length = 0.12 * belt_velocity_x.signum();
            draw_arrow(
                chart,
                Vector2::new(from, y),
                Vector2::new(length, 0.0),
                palette::BELT,
                2,
            )?;
            chart.draw_series(std::iter::once(Text::new(
                label,
                (from + 0.03, y - 0.015),
                (super::font::FAMILY, palette::NOTE)
                    .into_font()
                    .color(&palette::BELT),
            )))?;
        }
    }
    Ok(())
}

/// An arrow from `tail` along `vector` (both m) with a head a quarter of its length (at most
/// 3 cm); nothing for a zero vector.
pub fn draw_arrow<DB: DrawingBackend>(
    chart: &mut WorldChart<'_, DB>,
    tail: Vector2<f64>,
    vector: Vector2<f64>,
    colour: RGBColor,
    width: u32,
) -> DrawResult<DB> {
    let length = vector.norm();
    if length <= 0.0 {
        return Ok(());
    }
    let tip = tail + vector;
    let dir = vector / length;
    let normal = Vector2::new(-dir.y, dir.x);
    let head = (0.25 * length).min(0.03);
    let base = tip - dir * head;
    let style = colour.stroke_width(width);
    chart.draw_series(std::iter::once(PathElement::new(
        vec![xy(tail), xy(tip)],
        style,
    )))?;
    chart.draw_series(std::iter::once(Polygon::new(
        vec![
            xy(tip),
            xy(base + normal * 0.45 * head),
            xy(base - normal * 0.45 * head),
        ],
        colour.filled(),
    )))?;
    Ok(())
}

/// The world y range (m) a body panel shows: from `bottom` to above the highest point of the
/// body (the trunk's top) by `margin`, never below `top`.
pub fn y_range(p: &PosturePoints, bottom: f64, top: f64, margin: f64) -> (f64, f64) {
    let highest = p
        .named()
        .iter()
        .map(|(_, q)| q.y)
        .fold(f64::NEG_INFINITY, f64::max);
    (bottom, top.max(highest + margin))
}

/// Widens the smaller of two world ranges (m) so that a plot area of `width_px` × `height_px`
/// shows metres at the same scale along x and y.
pub fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    width_px: f64,
    height_px: f64,
) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    let scale = (w / width_px).max(h / height_px);
    let grow = |r: (f64, f64), span: f64| {
        let pad = 0.5 * (span - (r.1 - r.0));
        (r.0 - pad, r.1 + pad)
    };
    (grow(x, scale * width_px), grow(y, scale * height_px))
}
