//! Fig 8 (walking version): impulse at every site against speed from the walks' heel strikes:
//! mean ± spread over each run's heel strikes under the `engine` law (the closed form at the
//! engine's pre-impact state), ground vs driven belt vs inertial belts, supporting leg and front
//! leg; at the heel also the engine's own contact impulse.

use super::font::FAMILY as F;
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::{site_label, surface_label};
use super::walks::WalkRun;
use crate::impulse::{JOINTS, Law};
use crate::scenario::Surface;
use crate::sweep::Stat;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;

/// The law of the figure: the one the engine follows.
pub const LAW: Law = Law::Engine;

/// Panels, supporting leg (top row) then front leg (bottom row), from the foot up.
pub const PANELS: [[&str; 4]; 2] = [
    [
        "support_contact",
        "support_ankle",
        "support_knee",
        "support_hip",
    ],
    ["front_heel", "front_ankle", "front_knee", "front_hip"],
];

/// One run's point: mean and spread over its heel strikes, N·s.
#[derive(Debug, Clone)]
pub struct WalkPoint {
    pub speed_m_per_s: f64,
    /// Heel strikes summarised.
    pub strikes: usize,
    /// By site: `front_heel` (the external heel impulse) and every joint of `impulse::JOINTS`.
    pub sites: BTreeMap<String, Stat>,
    /// The engine's own heel contact impulse magnitude over the impact window.
    pub engine_heel: Stat,
}

/// One surface (and restitution): its runs in order of speed.
#[derive(Debug, Clone)]
pub struct WalkSeries {
    pub surface: Surface,
    pub restitution: f64,
    pub points: Vec<WalkPoint>,
}

impl WalkSeries {
    /// The point at `speed` (m/s), if a run walked it.
    pub fn at(&self, speed: f64) -> Option<&WalkPoint> {
        self.points
            .iter()
            .find(|p| (p.speed_m_per_s - speed).abs() < 1e-9)
    }
}

/// The figure's data from a sweep's walks under `law`: one series per surface and restitution,
/// in grid order; runs without a heel strike under the law are left out.
pub fn walk_speed_data(runs: &[WalkRun], law: Law) -> Vec<WalkSeries> {
    let mut series: Vec<WalkSeries> = Vec::new();
    for run in runs {
        let rows: Vec<_> = run
            .heel_strikes()
            .filter_map(|s| s.laws.get(law.name()).map(|l| (s, l)))
            .collect();
        let stat = |f: &dyn Fn(usize) -> f64| Stat::of(&(0..rows.len()).map(f).collect::<Vec<_>>());
        let Some(external) = stat(&|k| rows[k].1.magnitude) else {
            continue;
        };
        let mut sites = BTreeMap::from([("front_heel".to_string(), external)]);
        for joint in JOINTS {
            if let Some(s) = stat(&|k| rows[k].1.internal.get(joint).copied().unwrap_or(f64::NAN)) {
                sites.insert(joint.to_string(), s);
            }
        }
        let engine_heel = stat(&|k| {
            let [x, y] = rows[k].0.engine_heel_impulse;
            x.hypot(y)
        })
        .expect("rows are not empty");
        let point = WalkPoint {
            speed_m_per_s: run.spec.speed_m_per_s,
            strikes: rows.len(),
            sites,
            engine_heel,
        };
        let (surface, e) = (run.spec.surface, run.spec.restitution);
        match series
            .iter_mut()
            .find(|s| s.surface == surface && s.restitution == e)
        {
            Some(s) => s.points.push(point),
            None => series.push(WalkSeries {
                surface,
                restitution: e,
                points: vec![point],
            }),
        }
    }
    for s in &mut series {
        s.points
            .sort_by(|a, b| a.speed_m_per_s.total_cmp(&b.speed_m_per_s));
    }
    series
}

/// Fig 8 from the walks.
pub struct WalkSpeedFigure {
    pub series: Vec<WalkSeries>,
    /// Simulated time of each walk, s (for the note).
    pub duration_s: f64,
}

impl WalkSpeedFigure {
    /// The figure for a sweep's walks (law [`LAW`]).
    pub fn new(runs: &[WalkRun]) -> WalkSpeedFigure {
        WalkSpeedFigure {
            series: walk_speed_data(runs, LAW),
            duration_s: runs.first().map_or(f64::NAN, |r| r.spec.duration_s),
        }
    }

    /// The label of a series: its surface, and e when one surface has several.
    fn label(&self, s: &WalkSeries) -> String {
        let several = self
            .series
            .iter()
            .filter(|o| o.surface == s.surface)
            .count()
            > 1;
        if several {
            format!("{}, e = {}", surface_label(s.surface), s.restitution)
        } else {
            surface_label(s.surface)
        }
    }
}

const W: u32 = 1800;
const H: u32 = 1050;

impl Figure for WalkSpeedFigure {
    fn stem(&self) -> &str {
        "fig8_speed_walks"
    }

    fn size(&self) -> (u32, u32) {
        (W, H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Fig 8 (walks) — impulse per site against speed: mean ± s.d. over each walk's heel \
             strikes, law `engine`",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(H - 40 - 60);
        let strikes: Vec<usize> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.strikes))
            .collect();
        foot.draw(&Text::new(
            format!(
                "Each point: one {:.0} s walk, {}–{} heel strikes; bars ± 1 s.d. (population). Law \
                 `engine`: the closed form at the engine's pre-impact state of each strike \
                 (inelastic Coulomb, then normal restitution).",
                self.duration_s,
                strikes.iter().min().copied().unwrap_or(0),
                strikes.iter().max().copied().unwrap_or(0),
            ),
            (20, 8),
            (F, palette::NOTE),
        ))?;
        foot.draw(&Text::new(
            "Heel panel, open squares and dashed: the engine's own heel contact impulse over the \
             impact step. Points of one speed are spread sideways by 0.01 m/s to keep the bars apart."
                .to_string(),
            (20, 30),
            (F, palette::NOTE),
        ))?;
        if self.series.is_empty() {
            body.draw(&Text::new(
                "no walks with heel strikes in this folder",
                (40, 60),
                (F, palette::CAPTION),
            ))?;
            return Ok(());
        }
        let speeds: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.speed_m_per_s))
            .collect();
        let v0 = speeds.iter().copied().fold(f64::INFINITY, f64::min) - 0.06;
        let v1 = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.06;
        let n = self.series.len() as f64;
        let cells = body.split_evenly((2, 4));
        for (row, sites) in PANELS.iter().enumerate() {
            for (col, &site) in sites.iter().enumerate() {
                let cell = &cells[4 * row + col];
                let top = self
                    .series
                    .iter()
                    .flat_map(|s| &s.points)
                    .flat_map(|p| {
                        let own = (site == "front_heel")
                            .then_some(p.engine_heel.mean + p.engine_heel.std);
                        p.sites
                            .get(site)
                            .map(|st| st.mean + st.std)
                            .into_iter()
                            .chain(own)
                    })
                    .filter(|x| x.is_finite())
                    .fold(0.0, f64::max);
                let leg = if row == 0 {
                    "supporting leg"
                } else {
                    "front leg"
                };
                let mut chart = ChartBuilder::on(cell)
                    .caption(
                        format!("{leg}: {}", site_label(site)),
                        (F, palette::CAPTION),
                    )
                    .margin(10)
                    .x_label_area_size(42)
                    .y_label_area_size(62)
                    .build_cartesian_2d(v0..v1, 0.0..(1.3 * top).max(1e-3))?;
                chart
                    .configure_mesh()
                    .x_desc("speed v (m/s)")
                    .y_desc("impulse (N·s)")
                    .axis_desc_style((F, palette::AXIS))
                    .label_style((F, palette::TICK))
                    .x_labels(5)
                    .x_label_formatter(&|v| palette::tick(*v, 1))
                    .light_line_style(WHITE)
                    .bold_line_style(RGBColor(225, 225, 225))
                    .draw()?;
                for (k, s) in self.series.iter().enumerate() {
                    let colour = palette::surface_colour(s.surface);
                    let dx = 0.01 * (k as f64 - (n - 1.0) / 2.0);
                    let pts: Vec<(f64, Stat)> = s
                        .points
                        .iter()
                        .filter_map(|p| p.sites.get(site).map(|st| (p.speed_m_per_s + dx, *st)))
                        .collect();
                    let width = if s.surface == Surface::Ground { 3 } else { 2 };
                    chart
                        .draw_series(LineSeries::new(
                            pts.iter().map(|(v, st)| (*v, st.mean)),
                            colour.stroke_width(width),
                        ))?
                        .label(self.label(s))
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                        });
                    for (v, st) in &pts {
                        let (lo, hi, c) = (st.mean - st.std, st.mean + st.std, 0.004);
                        for line in [
                            vec![(*v, lo), (*v, hi)],
                            vec![(v - c, lo), (v + c, lo)],
                            vec![(v - c, hi), (v + c, hi)],
                        ] {
                            chart.draw_series(std::iter::once(PathElement::new(
                                line,
                                colour.stroke_width(1),
                            )))?;
                        }
                    }
                    chart.draw_series(
                        pts.iter()
                            .map(|(v, st)| Circle::new((*v, st.mean), 4, colour.filled())),
                    )?;
                    if site == "front_heel" {
                        let own: Vec<(f64, Stat)> = s
                            .points
                            .iter()
                            .map(|p| (p.speed_m_per_s + dx, p.engine_heel))
                            .collect();
                        chart.draw_series(DashedLineSeries::new(
                            own.iter().map(|(v, st)| (*v, st.mean)),
                            6,
                            4,
                            colour.stroke_width(1),
                        ))?;
                        chart.draw_series(own.iter().map(|(v, st)| {
                            EmptyElement::at((*v, st.mean))
                                + Rectangle::new([(-4, -4), (4, 4)], colour.stroke_width(1))
                        }))?;
                    }
                }
                if row == 0 && col == 0 {
                    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
                }
            }
        }
        Ok(())
    }
}
