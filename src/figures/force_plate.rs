//! Fig 10: the force-platform trace around heel strikes, ground vs driven belt vs inertial belts
//! at one speed: the total ground reaction force under the walkway or treadmill (all foot
//! contacts), as the walks' MCAP `/force_plate` channel samples it every 1 ms, aligned on the
//! strike time, in body weights.

use super::chart::{grid, line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series, surface_key};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::surface_label;
use super::walks::{WalkRun, read_force_plate};
use crate::error::Result;
use crate::scenario::Surface;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// The window around each strike, ms: bins (−50, 150].
pub const WINDOW_MS: (i32, i32) = (-50, 150);
/// The speed of the figure, m/s (the nearest walked speed is taken).
pub const SPEED_M_PER_S: f64 = 1.2;
/// A first-ms sample above this (BW) holds the impact step.
pub const IMPACT_SEEN_BW: f64 = 2.0;

/// One run's windows, in body weights.
#[derive(Debug, Clone)]
pub struct PlateSeries {
    pub surface: Surface,
    pub restitution: f64,
    /// Per heel strike, per 1 ms bin of [`WINDOW_MS`]: [horizontal, vertical] force, BW.
    pub windows: Vec<Vec<[f64; 2]>>,
    /// Per bin: mean and population s.d. over the strikes, [horizontal, vertical], BW.
    pub mean_bw: Vec<[f64; 2]>,
    pub sd_bw: Vec<[f64; 2]>,
    /// Mean vertical force over the run's whole right-foot gait cycles, BW.
    pub cycle_mean_bw: Option<f64>,
}

impl PlateSeries {
    /// The bin times, ms (the end of each 1 ms bin after the strike).
    pub fn bins_ms() -> Vec<i32> {
        (WINDOW_MS.0 + 1..=WINDOW_MS.1).collect()
    }

    /// Strikes whose first-ms sample holds the impact step (above [`IMPACT_SEEN_BW`]).
    pub fn impacts_seen(&self) -> usize {
        let first = (1 - WINDOW_MS.0 - 1) as usize;
        self.windows
            .iter()
            .filter(|w| w[first][1] > IMPACT_SEEN_BW)
            .count()
    }
}

/// Fig 10 for a sweep's walks.
pub struct ForcePlateFigure {
    /// The speed drawn, m/s.
    pub speed_m_per_s: f64,
    /// Runs at that speed with a log, in grid order.
    pub series: Vec<PlateSeries>,
    /// Ids of the runs at that speed without `run.mcap`.
    pub without_log: Vec<String>,
}

impl ForcePlateFigure {
    /// Reads the `/force_plate` channel of the runs at the walked speed nearest
    /// [`SPEED_M_PER_S`]; forces in body weights of `weight_n` (N).
    pub fn new(runs: &[WalkRun], weight_n: f64) -> Result<ForcePlateFigure> {
        let speed = runs
            .iter()
            .map(|r| r.spec.speed_m_per_s)
            .min_by(|a, b| {
                (a - SPEED_M_PER_S)
                    .abs()
                    .total_cmp(&(b - SPEED_M_PER_S).abs())
            })
            .unwrap_or(SPEED_M_PER_S);
        let mut series = Vec::new();
        let mut without_log = Vec::new();
        for run in runs.iter().filter(|r| r.spec.speed_m_per_s == speed) {
            let Some(trace) = read_force_plate(&run.mcap())? else {
                without_log.push(run.spec.id.clone());
                continue;
            };
            let windows: Vec<Vec<[f64; 2]>> = run
                .settled_heel_strikes()
                .filter_map(|s| trace.window(s.time_s, WINDOW_MS.0, WINDOW_MS.1))
                .map(|w| w.iter().map(|f| f.map(|x| x / weight_n)).collect())
                .collect();
            let right: Vec<f64> = run
                .strikes
                .iter()
                .filter(|s| s.foot == "right" && s.is_first_impact())
                .map(|s| s.time_s)
                .collect();
            let bins = PlateSeries::bins_ms().len();
            let stat = |b: usize, c: usize| {
                crate::sweep::Stat::of(&windows.iter().map(|w| w[b][c]).collect::<Vec<_>>())
            };
            let (mut mean_bw, mut sd_bw) = (Vec::new(), Vec::new());
            for b in 0..bins {
                let [x, y] = [0, 1].map(|c| stat(b, c));
                if let (Some(x), Some(y)) = (x, y) {
                    mean_bw.push([x.mean, y.mean]);
                    sd_bw.push([x.std, y.std]);
                }
            }
            series.push(PlateSeries {
                surface: run.spec.surface,
                restitution: run.spec.restitution,
                windows,
                mean_bw,
                sd_bw,
                cycle_mean_bw: trace
                    .mean_vertical_over_cycles(&right)
                    .map(|f| f / weight_n),
            });
        }
        Ok(ForcePlateFigure {
            speed_m_per_s: speed,
            series,
            without_log,
        })
    }

    fn has_data(&self) -> bool {
        self.series.iter().any(|s| !s.windows.is_empty())
    }
}

const W: u32 = 1600;
const H: u32 = 1200;

type PlateChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws one panel: per series the mean (thick) and either the strikes (thin) or a ± s.d. band;
/// force `component` (0 horizontal, 1 vertical) in body weights over `y`.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &ForcePlateFigure,
    caption: &str,
    component: usize,
    y: (f64, f64),
    strikes: bool,
    legend: bool,
) -> DrawResult<DB> {
    let x = (f64::from(WINDOW_MS.0), f64::from(WINDOW_MS.1));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (F, palette::CAPTION))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let y_desc = if component == 1 {
        "vertical force (body weights)"
    } else {
        "horizontal force, + forward (body weights)"
    };
    grid(&mut chart, "time from heel strike (ms)", y_desc)
        .x_labels(11)
        .x_label_formatter(&|v| palette::tick(*v, 0))
        .y_label_formatter(&|v| palette::tick(*v, 1))
        .draw()?;
    for s in &fig.series {
        draw_plate_series(&mut chart, s, component, y, strikes)?;
    }
    chart.draw_series(LineSeries::new(
        [(x.0, 0.0), (x.1, 0.0)],
        BLACK.mix(0.5).stroke_width(1),
    ))?;
    if component == 1 {
        chart.draw_series(DashedLineSeries::new(
            [(x.0, 1.0), (x.1, 1.0)],
            6,
            4,
            BLACK.mix(0.6).stroke_width(1),
        ))?;
    }
    chart.draw_series(DashedLineSeries::new(
        [(0.0, y.0), (0.0, y.1)],
        6,
        4,
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    if legend {
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    Ok(())
}

/// One surface's trace of force `component` (BW, clipped to `y`): each strike (thin) or the
/// ± s.d. band, then the mean (thick).
fn draw_plate_series<'a, DB: DrawingBackend + 'a>(
    chart: &mut PlateChart<'a, DB>,
    s: &PlateSeries,
    component: usize,
    y: (f64, f64),
    strikes: bool,
) -> DrawResult<DB> {
    let bins = PlateSeries::bins_ms();
    let clip = |v: f64| v.clamp(y.0, y.1);
    let colour = palette::surface_colour(s.surface);
    if strikes {
        for w in &s.windows {
            chart.draw_series(LineSeries::new(
                bins.iter()
                    .zip(w)
                    .map(|(&t, f)| (f64::from(t), clip(f[component]))),
                colour.mix(0.25).stroke_width(1),
            ))?;
        }
    } else {
        let upper = bins
            .iter()
            .zip(s.mean_bw.iter().zip(&s.sd_bw))
            .map(|(&t, (m, d))| (f64::from(t), clip(m[component] + d[component])));
        let lower = bins
            .iter()
            .zip(s.mean_bw.iter().zip(&s.sd_bw))
            .map(|(&t, (m, d))| (f64::from(t), clip(m[component] - d[component])));
        let band: Vec<(f64, f64)> = upper.chain(lower.rev()).collect();
        chart.draw_series(std::iter::once(Polygon::new(
            band,
            colour.mix(0.15).filled(),
        )))?;
    }
    let label = format!(
        "{} (e = {}), {} settled strikes",
        surface_label(s.surface),
        s.restitution,
        s.windows.len()
    );
    chart
        .draw_series(LineSeries::new(
            bins.iter()
                .zip(&s.mean_bw)
                .map(|(&t, m)| (f64::from(t), clip(m[component]))),
            colour.stroke_width(if s.surface == Surface::Ground { 3 } else { 2 }),
        ))?
        .label(label)
        .legend(line_key(colour));
    Ok(())
}

/// The index of the bin `k` ms after the strike in [`PlateSeries::bins_ms`].
fn bin(k: i32) -> usize {
    (k - WINDOW_MS.0 - 1) as usize
}

/// The largest (or, with `sign` −1, the smallest) mean of force component `c` over bins `from`
/// to `to` ms: (time ms, force BW).
fn extreme(s: &PlateSeries, c: usize, (from, to): (i32, i32), sign: f64) -> Option<(f64, f64)> {
    (from..=to)
        .filter_map(|k| s.mean_bw.get(bin(k)).map(|m| (f64::from(k), m[c])))
        .max_by(|a, b| (sign * a.1).total_cmp(&(sign * b.1)))
}

/// One run's numbers under `k`: strikes, impacts seen, the impact sample (1st ms), the force
/// before the strike (−1 ms), the loading peak after the impact (2–40 ms), the force at 50 ms,
/// the horizontal minimum (1–40 ms), and the cycle mean, all BW (times in ms).
fn plate_numbers(n: &mut Numbers, k: &str, s: &PlateSeries) {
    n.put(format!("{k}.strikes"), s.windows.len() as f64);
    n.put(format!("{k}.impacts_seen"), s.impacts_seen() as f64);
    let at = |ms: i32, c: usize| s.mean_bw.get(bin(ms)).map_or(f64::NAN, |m| m[c]);
    n.put(format!("{k}.impact_sample_bw"), at(1, 1));
    n.put(format!("{k}.before_strike_bw"), at(-1, 1));
    n.put(format!("{k}.at_50ms_bw"), at(50, 1));
    if let Some((t, f)) = extreme(s, 1, (2, 40), 1.0) {
        n.put(format!("{k}.loading_peak_bw"), f);
        n.put(format!("{k}.loading_peak_ms"), t);
    }
    if let Some((t, f)) = extreme(s, 0, (1, 40), -1.0) {
        n.put(format!("{k}.horizontal_min_bw"), f);
        n.put(format!("{k}.horizontal_min_ms"), t);
    }
    if let Some(m) = s.cycle_mean_bw {
        n.put(format!("{k}.cycle_mean_bw"), m);
    }
    let bins = PlateSeries::bins_ms();
    for (c, name) in [(1, "vertical"), (0, "horizontal")] {
        let points = bins
            .iter()
            .zip(&s.mean_bw)
            .map(|(b, m)| (f64::from(*b), m[c]));
        let mut sr = series(name, k, ("ms", "BW"), points);
        sr.sd = Some(s.sd_bw.iter().map(|d| d[c]).collect());
        n.series.push(sr);
    }
}

impl Figure for ForcePlateFigure {
    fn stem(&self) -> &str {
        "fig10_force_plate"
    }

    /// The speed drawn (m/s) and per run (`ground…`) its [`plate_numbers`]; the mean traces.
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        n.put("speed_m_per_s", self.speed_m_per_s);
        for s in &self.series {
            let mut k = surface_key(s.surface);
            if n.key.contains_key(&format!("{k}.strikes")) {
                k = format!("{k}_e{:.2}", s.restitution);
            }
            plate_numbers(&mut n, &k, s);
        }
        n
    }

    fn size(&self) -> (u32, u32) {
        (W, H)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            &format!(
                "Fig 10 — force platform (all foot contacts, 1 ms samples) around heel strikes, \
                 walking at {} m/s",
                self.speed_m_per_s
            ),
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(H - 40 - 85);
        if !self.has_data() {
            let why = if self.without_log.is_empty() {
                "no walks at this speed".to_string()
            } else {
                format!(
                    "no force-platform data: {} have no run.mcap (walked with --no-mcap?)",
                    self.without_log.join(", ")
                )
            };
            body.draw(&Text::new(why, (40, 60), (F, palette::CAPTION)))?;
            return Ok(());
        }
        self.draw_panels(&body)?;
        self.draw_notes(&foot)
    }
}

impl ForcePlateFigure {
    /// The vertical force at full scale (every strike) over the vertical and horizontal means.
    fn draw_panels<DB: DrawingBackend>(&self, body: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let peak = self
            .series
            .iter()
            .flat_map(|s| s.windows.iter().flatten().map(|f| f[1]))
            .fold(1.0, f64::max);
        let (top, bottom) = body.split_vertically((H - 125) / 2);
        let (left, right) = bottom.split_horizontally(W / 2);
        panel(
            &top,
            self,
            "vertical force, every heel strike (thin) and the mean (thick), full scale",
            1,
            (0.0, 1.08 * peak),
            true,
            true,
        )?;
        panel(
            &left,
            self,
            "vertical force, mean ± s.d., up to 4 BW",
            1,
            (0.0, 4.0),
            false,
            false,
        )?;
        let hx = self
            .series
            .iter()
            .flat_map(|s| {
                s.mean_bw
                    .iter()
                    .zip(&s.sd_bw)
                    .map(|(m, d)| m[0].abs() + d[0])
            })
            .fold(0.2, f64::max)
            .min(3.0);
        panel(
            &right,
            self,
            "horizontal force, mean ± s.d.",
            0,
            (-1.1 * hx, 1.1 * hx),
            false,
            false,
        )
    }

    /// What the force is, how the impact sample reads, and the strikes with the impact seen.
    fn draw_notes<DB: DrawingBackend>(&self, foot: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let seen: Vec<String> = self
            .series
            .iter()
            .map(|s| {
                format!(
                    "{} {}/{}{}",
                    surface_label(s.surface),
                    s.impacts_seen(),
                    s.windows.len(),
                    s.cycle_mean_bw
                        .map_or(String::new(), |m| format!(" (cycle mean {m:.3} BW)"))
                )
            })
            .collect();
        let impact = format!(
            "The impact is resolved within one short engine step, so its sample is the impact \
             impulse spread over 1 ms. Strikes whose first-ms sample exceeds {IMPACT_SEEN_BW} BW:"
        );
        let seen = seen.join(", ");
        notes(
            foot,
            &[
                (
                    "Force of the surface on the body, total of both feet, in body weights (BW = \
                     m·g). Each 1 ms sample is the mean force over its 1 ms (the engine steps' \
                     contact impulses summed); bin k holds the sample nearest k ms after the strike.",
                    (20, 6),
                ),
                (&impact, (20, 30)),
                (&seen, (20, 54)),
            ],
        )
    }
}
