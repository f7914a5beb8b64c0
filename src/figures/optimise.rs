//! The optimiser's figures: a contour map of the objective over the two most influential free
//! angles (the others at the optimum) with the start and the optimum marked, and the stick
//! figures of both postures.

use super::font::FAMILY as F;
use super::numbers::Numbers;
use super::palette;
use super::render::{DrawResult, Figure, render};
use super::stick::{draw_body, draw_surface, equal_aspect, world_chart, y_range};
use crate::error::Result;
use crate::optimise::Problem;
use crate::optimise::report::OptimumReport;
use crate::optimise::spec::angle_name;
use crate::posture::{PostureAngle, PosturePoints};
use crate::scenario::Surface;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Grid cells per axis of the contour map.
pub const GRID: usize = 41;
/// Filled contour bands between the map's lowest and highest value.
pub const BANDS: usize = 12;

/// Writes `optimise_contour` (when two or more angles are free) and `optimise_sticks`, PNG and
/// SVG, into `out`; returns the files.
pub fn optimum_figures(
    problem: &Problem,
    report: &OptimumReport,
    out: &Path,
) -> Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    if let Some(map) = ContourFigure::new(problem, report) {
        files.extend(render(&map, out)?);
    }
    files.extend(render(&StickFigures::new(problem, report), out)?);
    Ok(files)
}

/// The free angles at the optimum, rad.
fn optimum_x(problem: &Problem, report: &OptimumReport) -> Vec<f64> {
    problem
        .free
        .iter()
        .map(|a| report.optimum.posture_deg[a.field()].to_radians())
        .collect()
}

/// The objective's range (max − min over feasible points) along each free angle over its
/// bounds, the others at `x`.
fn influence(problem: &Problem, x: &[f64]) -> Vec<f64> {
    let bounds = problem.free_bounds();
    (0..x.len())
        .map(|i| {
            let values: Vec<f64> = (0..=20)
                .filter_map(|k| {
                    let mut y = x.to_vec();
                    y[i] = bounds[i][0] + (bounds[i][1] - bounds[i][0]) * k as f64 / 20.0;
                    problem.feasible_value(&y).ok().map(|(_, v)| v)
                })
                .collect();
            let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
            if values.is_empty() { 0.0 } else { hi - lo }
        })
        .collect()
}

/// The contour map.
pub struct ContourFigure {
    axes: [PostureAngle; 2],
    /// [lower, upper] of each axis, degrees.
    ranges: [[f64; 2]; 2],
    /// Value per cell (row-major along the first axis), `None` where infeasible.
    values: Vec<Option<f64>>,
    start_deg: [f64; 2],
    optimum_deg: [f64; 2],
    unit: String,
}

impl ContourFigure {
    /// The map over the two free angles of largest influence; `None` with fewer than two.
    pub fn new(problem: &Problem, report: &OptimumReport) -> Option<ContourFigure> {
        if problem.free.len() < 2 {
            return None;
        }
        let x = optimum_x(problem, report);
        let reach = influence(problem, &x);
        let mut order: Vec<usize> = (0..x.len()).collect();
        order.sort_by(|&a, &b| reach[b].total_cmp(&reach[a]));
        let (i, j) = (order[0], order[1]);
        let bounds = problem.free_bounds();
        let at = |k: usize, axis: usize| {
            bounds[axis][0] + (bounds[axis][1] - bounds[axis][0]) * k as f64 / (GRID - 1) as f64
        };
        let mut values = Vec::with_capacity(GRID * GRID);
        for a in 0..GRID {
            for b in 0..GRID {
                let mut y = x.clone();
                y[i] = at(a, i);
                y[j] = at(b, j);
                values.push(problem.feasible_value(&y).ok().map(|(_, v)| v));
            }
        }
        let axes = [problem.free[i], problem.free[j]];
        let deg =
            |p: &std::collections::BTreeMap<String, f64>| [p[axes[0].field()], p[axes[1].field()]];
        Some(ContourFigure {
            axes,
            ranges: [i, j].map(|k| bounds[k].map(f64::to_degrees)),
            values,
            start_deg: deg(&report.start.posture_deg),
            optimum_deg: deg(&report.optimum.posture_deg),
            unit: report.objective.unit.clone(),
        })
    }

    fn value_range(&self) -> (f64, f64) {
        let v = self.values.iter().flatten();
        let lo = v.clone().copied().fold(f64::INFINITY, f64::min);
        let hi = v.copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi.max(lo + 1e-12))
    }
}

/// The colour of band `k` of [`BANDS`]: dark blue (low) to pale yellow (high).
fn band_colour(k: usize) -> RGBColor {
    let t = k as f64 / (BANDS - 1) as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(mix(30.0, 250.0), mix(60.0, 230.0), mix(140.0, 120.0))
}

impl Figure for ContourFigure {
    fn stem(&self) -> &str {
        "optimise_contour"
    }

    fn size(&self) -> (u32, u32) {
        (900, 800)
    }

    /// `start_deg.*`, `optimum_deg.*` (the two axes' angles), `map_min`, `map_max` (the
    /// objective's unit).
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for (k, a) in self.axes.iter().enumerate() {
            n.put(format!("start_deg.{}", angle_name(*a)), self.start_deg[k]);
            n.put(
                format!("optimum_deg.{}", angle_name(*a)),
                self.optimum_deg[k],
            );
        }
        let (lo, hi) = self.value_range();
        n.put("map_min", lo);
        n.put("map_max", hi);
        n
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (lo, hi) = self.value_range();
        let [rx, ry] = self.ranges;
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!(
                    "objective ({}), {lo:.4} to {hi:.4}: {} bands; other angles at the optimum",
                    self.unit, BANDS
                ),
                (F, palette::CAPTION),
            )
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(rx[0]..rx[1], ry[0]..ry[1])?;
        super::chart::grid(
            &mut chart,
            &format!("{} (°)", angle_name(self.axes[0])),
            &format!("{} (°)", angle_name(self.axes[1])),
        )
        .draw()?;
        let step = |r: [f64; 2]| (r[1] - r[0]) / (GRID - 1) as f64;
        let (dx, dy) = (step(rx), step(ry));
        for a in 0..GRID {
            for b in 0..GRID {
                let Some(v) = self.values[a * GRID + b] else {
                    continue;
                };
                let band = (((v - lo) / (hi - lo)) * BANDS as f64).floor() as usize;
                let (x, y) = (rx[0] + a as f64 * dx, ry[0] + b as f64 * dy);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    band_colour(band.min(BANDS - 1)).filled(),
                )))?;
            }
        }
        let [sx, sy] = self.start_deg;
        let [ox, oy] = self.optimum_deg;
        chart
            .draw_series(std::iter::once(Circle::new(
                (sx, sy),
                8,
                BLACK.stroke_width(3),
            )))?
            .label("start (the scenario's posture)")
            .legend(|(x, y)| Circle::new((x + 10, y), 6, BLACK.stroke_width(3)));
        chart
            .draw_series(std::iter::once(Cross::new(
                (ox, oy),
                9,
                RED.stroke_width(4),
            )))?
            .label("optimum")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, RED.stroke_width(3)));
        super::render::draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    }
}

/// The stick figures of the start and the optimum.
pub struct StickFigures {
    panels: [(String, PosturePoints, f64); 2],
    surface: Surface,
    belt_velocity_x: f64,
    unit: String,
}

impl StickFigures {
    /// Both postures of the report.
    pub fn new(problem: &Problem, report: &OptimumReport) -> StickFigures {
        let model = &problem.scenario.model;
        let start = problem.scenario.posture;
        let x = optimum_x(problem, report);
        let optimum = problem.posture_at(&x).unwrap_or(start);
        StickFigures {
            panels: [
                ("start".into(), start.points(model), report.start.value),
                (
                    "optimum".into(),
                    optimum.points(model),
                    report.optimum.value,
                ),
            ],
            surface: problem.scenario.surface,
            belt_velocity_x: problem.scenario.belt_velocity.x,
            unit: report.objective.unit.clone(),
        }
    }
}

impl Figure for StickFigures {
    fn stem(&self) -> &str {
        "optimise_sticks"
    }

    fn size(&self) -> (u32, u32) {
        (1400, 760)
    }

    /// `start.value`, `optimum.value` (the objective's unit).
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for (name, _, value) in &self.panels {
            n.put(format!("{name}.value"), *value);
        }
        n
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let cells = root.split_evenly((1, 2));
        for (cell, (name, points, value)) in cells.iter().zip(&self.panels) {
            let y = y_range(points, -0.2, 1.55, 0.2);
            let (xr, yr) = equal_aspect((-0.6, 0.85), y, 700.0 - 80.0, 760.0 - 110.0);
            let caption = format!("{name}: objective {value:.4} {}", self.unit);
            let mut chart = world_chart(cell, &caption, (xr, yr))?;
            draw_surface(&mut chart, xr, self.surface, self.belt_velocity_x)?;
            draw_body(&mut chart, points)?;
        }
        Ok(())
    }
}
