//! Fig 8 (walking version): impulse at every site against speed from the walks' heel strikes:
//! mean ± spread over each run's settled heel strikes under the `engine` law (the closed form at the
//! engine's pre-impact state), ground vs driven belt vs inertial belts, supporting leg and front
//! leg; at the heel also the engine's own contact impulse.

use super::chart::{error_bars, grid, line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series, surface_key};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::{HEEL, site_label, surface_label};
use super::walks::WalkRun;
use crate::impulse::{JOINTS, Law};
use crate::scenario::Surface;
use crate::sim::summary::StartUp;
use crate::sweep::Stat;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::collections::BTreeMap;

/// The law of the figure: the one the engine follows.
pub const LAW: Law = Law::Engine;

/// Panels, supporting leg (top row) then front leg (bottom row), from the foot up.
pub const PANELS: [[&str; 4]; 2] = super::sites::PANELS;

/// How far right (m/s) the engine's own heel impulse is drawn beside the law's, so that the two,
/// which agree to ~1 %, do not hide each other.
pub const OWN_DX_M_PER_S: f64 = 0.035;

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
            .settled_heel_strikes()
            .filter_map(|s| s.laws.get(law.name()).map(|l| (s, l)))
            .collect();
        let stat = |f: &dyn Fn(usize) -> f64| Stat::of(&(0..rows.len()).map(f).collect::<Vec<_>>());
        let Some(external) = stat(&|k| rows[k].1.magnitude) else {
            continue;
        };
        let mut sites = BTreeMap::from([(HEEL.to_string(), external)]);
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

    /// Whether `s`'s surface has several series (one per e).
    fn several_on_surface(&self, s: &WalkSeries) -> bool {
        self.series
            .iter()
            .filter(|o| o.surface == s.surface)
            .count()
            > 1
    }

    /// The label of a series: its surface, and e when one surface has several.
    fn label(&self, s: &WalkSeries) -> String {
        if self.several_on_surface(s) {
            format!("{}, e = {}", surface_label(s.surface), s.restitution)
        } else {
            surface_label(s.surface)
        }
    }
}

const W: u32 = 1800;
const H: u32 = 1050;

/// Key of a walk point in `figures.json`: `{surface}.{speed:.2}`, e.g. `ground.1.20`.
fn point_key(surface: &str, p: &WalkPoint) -> String {
    format!("{surface}.{:.2}", p.speed_m_per_s)
}

impl WalkSpeedFigure {
    /// A series' key in `figures.json`: its surface, and e when one surface has several.
    fn key(&self, s: &WalkSeries) -> String {
        let surface = surface_key(s.surface);
        if self.several_on_surface(s) {
            format!("{surface}_e{:.2}", s.restitution)
        } else {
            surface
        }
    }

    /// Every point's mean, s.d., strike count, engine's own heel impulse and ratio to the
    /// ground's mean at the same speed (N·s; ratios dimensionless; `…_percent` in %).
    fn point_numbers(&self, n: &mut Numbers) {
        let ground = self.series.iter().find(|s| s.surface == Surface::Ground);
        for s in &self.series {
            let key = self.key(s);
            for p in &s.points {
                let k = point_key(&key, p);
                n.put(format!("{k}.strikes"), p.strikes as f64);
                n.put(format!("{k}.engine_heel.mean"), p.engine_heel.mean);
                n.put(format!("{k}.engine_heel.sd"), p.engine_heel.std);
                if let Some(law) = p.sites.get(HEEL) {
                    let off = 100.0 * (p.engine_heel.mean / law.mean - 1.0);
                    n.put(format!("{k}.engine_heel.vs_law_percent"), off);
                }
                let g = ground.and_then(|g| g.at(p.speed_m_per_s));
                for (site, st) in &p.sites {
                    n.put(format!("{k}.{site}.mean"), st.mean);
                    n.put(format!("{k}.{site}.sd"), st.std);
                    if let Some(gs) = g.and_then(|g| g.sites.get(site)) {
                        n.put(format!("{k}.{site}.ratio_to_ground"), st.mean / gs.mean);
                    }
                }
            }
        }
    }
}

impl Figure for WalkSpeedFigure {
    fn stem(&self) -> &str {
        "fig8_speed_walks"
    }

    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        n.put("duration_s", self.duration_s);
        self.point_numbers(&mut n);
        let counts = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.strikes));
        n.put(
            "strikes.min",
            counts.clone().min().map_or(f64::NAN, |c| c as f64),
        );
        n.put("strikes.max", counts.max().map_or(f64::NAN, |c| c as f64));
        for s in &self.series {
            for site in PANELS.iter().flatten() {
                let pts: Vec<_> = s
                    .points
                    .iter()
                    .filter_map(|p| p.sites.get(*site).map(|st| (p, st)))
                    .collect();
                let mut sr = series(
                    site,
                    &self.label(s),
                    ("m/s", "N·s"),
                    pts.iter().map(|(p, st)| (p.speed_m_per_s, st.mean)),
                );
                sr.sd = Some(pts.iter().map(|(_, st)| st.std).collect());
                n.series.push(sr);
            }
            let mut own = series(
                HEEL,
                &format!("{}, the engine's own", self.label(s)),
                ("m/s", "N·s"),
                s.points
                    .iter()
                    .map(|p| (p.speed_m_per_s, p.engine_heel.mean)),
            );
            own.sd = Some(s.points.iter().map(|p| p.engine_heel.std).collect());
            n.series.push(own);
        }
        n
    }

    fn size(&self) -> (u32, u32) {
        (W, H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Fig 8 (walks) — impulse per site against speed: mean ± s.d. over each walk's settled \
             heel strikes, law `engine`",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(H - 40 - 60);
        self.draw_notes(&foot)?;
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
        let cells = body.split_evenly((2, 4));
        for (row, sites) in PANELS.iter().enumerate() {
            for (col, &site) in sites.iter().enumerate() {
                let legend = row == 0 && col == 0;
                self.draw_panel(&cells[4 * row + col], row, site, v0..v1, legend)?;
            }
        }
        Ok(())
    }
}

impl WalkSpeedFigure {
    /// The two lines under the panels: what a point is, and the heel panel's extra series.
    fn draw_notes<DB: DrawingBackend>(&self, foot: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let strikes: Vec<usize> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.strikes))
            .collect();
        let first = format!(
            "Each point: one {:.0} s walk, {}–{} settled heel strikes (after {:.0} s and {} strikes); \
             bars ± 1 s.d. (population). Law \
             `engine`: the closed form at the engine's pre-impact state of each strike \
             (inelastic Coulomb, then normal restitution).",
            self.duration_s,
            strikes.iter().min().copied().unwrap_or(0),
            strikes.iter().max().copied().unwrap_or(0),
            StartUp::DEFAULT.min_time_s,
            StartUp::DEFAULT.min_strikes,
        );
        notes(
            foot,
            &[
                (&first, (20, 8)),
                (
                    &format!(
                        "Heel panel, open squares and dashed: the engine's own heel contact \
                         impulse over the impact step, drawn {OWN_DX_M_PER_S} m/s right of the \
                         law's point. Points of one speed are spread sideways by 0.01 m/s to keep \
                         the bars apart."
                    ),
                    (20, 30),
                ),
            ],
        )
    }

    /// One site's panel (`row` 0: supporting leg, 1: front leg) over the speeds `x`, m/s.
    fn draw_panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        row: usize,
        site: &str,
        x: std::ops::Range<f64>,
        legend: bool,
    ) -> DrawResult<DB> {
        let top = self
            .series
            .iter()
            .flat_map(|s| &s.points)
            .flat_map(|p| {
                let own = (site == HEEL).then_some(p.engine_heel.mean + p.engine_heel.std);
                p.sites
                    .get(site)
                    .map(|st| st.mean + st.std)
                    .into_iter()
                    .chain(own)
            })
            .filter(|x| x.is_finite())
            .fold(0.0, f64::max);
        // The heel panel's legend holds the surfaces and both markers.
        let headroom = if site == HEEL { 1.75 } else { 1.3 };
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
            .build_cartesian_2d(x, 0.0..(headroom * top).max(1e-3))?;
        grid(&mut chart, "speed v (m/s)", "impulse (N·s)")
            .x_labels(5)
            .x_label_formatter(&|v| palette::tick(*v, 1))
            .draw()?;
        let n = self.series.len() as f64;
        for (k, s) in self.series.iter().enumerate() {
            let dx = 0.01 * (k as f64 - (n - 1.0) / 2.0);
            self.draw_series(&mut chart, s, site, dx)?;
        }
        if site == HEEL {
            marker_keys(&mut chart)?;
        }
        if legend || site == HEEL {
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        Ok(())
    }

    /// One surface's points at `site`, shifted by `dx` m/s: the mean line, bars and dots; on the
    /// heel panel also the engine's own heel impulse (dashed, open squares).
    fn draw_series<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        s: &WalkSeries,
        site: &str,
        dx: f64,
    ) -> DrawResult<DB> {
        let colour = palette::surface_colour(s.surface);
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
            .legend(line_key(colour));
        error_bars(
            chart,
            pts.iter().map(|(v, st)| (*v, st.mean, st.std)),
            0.004,
            colour,
        )?;
        chart.draw_series(
            pts.iter()
                .map(|(v, st)| Circle::new((*v, st.mean), 4, colour.filled())),
        )?;
        if site == HEEL {
            let own: Vec<(f64, Stat)> = s
                .points
                .iter()
                .map(|p| (p.speed_m_per_s + dx + OWN_DX_M_PER_S, p.engine_heel))
                .collect();
            chart.draw_series(DashedLineSeries::new(
                own.iter().map(|(v, st)| (*v, st.mean)),
                6,
                4,
                colour.stroke_width(1),
            ))?;
            error_bars(
                chart,
                own.iter().map(|(v, st)| (*v, st.mean, st.std)),
                0.004,
                colour,
            )?;
            chart.draw_series(own.iter().map(|(v, st)| {
                EmptyElement::at((*v, st.mean))
                    + Rectangle::new([(-5, -5), (5, 5)], WHITE.filled())
                    + Rectangle::new([(-5, -5), (5, 5)], colour.stroke_width(2))
            }))?;
        }
        Ok(())
    }
}

/// The heel panel's legend keys of the two markers: the law's filled dots, the engine's own open
/// squares.
fn marker_keys<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
) -> DrawResult<DB> {
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label("● solid: law `engine` (closed form)")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
    chart
        .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
        .label(format!(
            "□ dashed: the engine's own, drawn {OWN_DX_M_PER_S} m/s to the right"
        ))
        .legend(|(x, y)| Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], BLACK.stroke_width(2)));
    Ok(())
}
