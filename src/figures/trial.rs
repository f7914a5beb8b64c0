//! A measured trial's figures:
//!
//! - [`PlateStrikesFigure`] (`trial_plate_strikes`): per plate strike, the plate's forward and
//!   vertical force around contact, and the measured impulse ∫F dt from contact against time with
//!   each law's closed-form heel impulse as a horizontal line. Where the measured curve reaches a
//!   law's line is the window over which the plate's impulse equals the rigid one;
//! - [`FitsFigure`] (`trial_fits`): per strike, the fitted 7-link figure over the markers
//!   projected on the sagittal plane, at equal aspect, so the fit can be judged by eye.

use super::chart::{grid, line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::stick::equal_aspect;
use crate::error::{Error, Result};
use crate::impulse::Law;
use crate::log::scene::StickFigure;
use crate::log::trial::figure_points;
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The measured windows after contact, ms ([`crate::trial::WINDOWS_MS`], the one list).
pub const WINDOWS_MS: [f64; 5] = {
    let w = crate::trial::WINDOWS_MS;
    [
        w[0] as f64,
        w[1] as f64,
        w[2] as f64,
        w[3] as f64,
        w[4] as f64,
    ]
};

/// One law's closed-form heel impulse at a strike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawPrediction {
    pub law: Law,
    /// Restitution the law was evaluated with.
    pub restitution: f64,
    /// The external impulse on the heel, [forward, up], N·s.
    pub impulse_n_s: [f64; 2],
}

impl LawPrediction {
    /// The legend's name of the law, e.g. `stick, e = 0`.
    pub fn label(&self) -> String {
        format!("{}, e = {}", self.law.name(), self.restitution)
    }
}

/// One plate strike's trace: samples from a little before contact to about 60 ms after.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateStrikeTrace {
    /// Row title: file, foot, plate and time, e.g. `gait-raw.c3d, right foot, plate 1, 1.234 s`.
    pub title: String,
    /// Time of each sample since contact, ms, increasing; the first ≤ 0 < the last.
    pub time_ms: Vec<f64>,
    /// Forward (progression) ground reaction force on the subject, N, one per sample.
    pub forward_n: Vec<f64>,
    /// Vertical ground reaction force on the subject, N, one per sample.
    pub vertical_n: Vec<f64>,
    /// The closed form's heel impulse per law.
    pub predictions: Vec<LawPrediction>,
}

/// A measured impulse curve: (time since contact ms, ∫₀ᵗ F dt N·s), from (0, 0).
pub type ImpulseCurve = Vec<(f64, f64)>;

/// The impulse ∫₀ᵗ F dt (N·s) at each sample from contact (t = 0, force interpolated there) by
/// the trapezoidal rule; `time_ms` increasing with the first ≤ 0 < the last.
pub fn cumulative_impulse(time_ms: &[f64], force_n: &[f64]) -> ImpulseCurve {
    let mut curve = vec![(0.0, 0.0)];
    let mut previous: Option<(f64, f64)> = None;
    for (&t, &f) in time_ms.iter().zip(force_n) {
        if t <= 0.0 {
            previous = Some((t, f));
            continue;
        }
        let (t0, f0) = match (curve.len(), previous) {
            (1, Some((ta, fa))) => (0.0, fa + (f - fa) * (0.0 - ta) / (t - ta)),
            _ => previous.unwrap_or((0.0, f)),
        };
        let start = curve.last().map_or(0.0, |p| p.1);
        curve.push((t, start + 0.5 * (f0 + f) * (t - t0) * 1e-3));
        previous = Some((t, f));
    }
    curve
}

/// The first time (ms) the curve reaches `level` (N·s) from 0, linearly interpolated; `None` if
/// it never does.
pub fn crossing_ms(curve: &[(f64, f64)], level: f64) -> Option<f64> {
    if level == 0.0 {
        return Some(0.0);
    }
    let s = level.signum();
    curve.windows(2).find_map(|w| {
        let ((ta, ja), (tb, jb)) = (w[0], w[1]);
        (s * jb >= s * level).then(|| {
            if jb == ja {
                tb
            } else {
                ta + (tb - ta) * (level - ja) / (jb - ja)
            }
        })
    })
}

/// The curve's impulse (N·s) at `t_ms`, linearly interpolated; `None` outside the curve.
pub fn impulse_at_ms(curve: &[(f64, f64)], t_ms: f64) -> Option<f64> {
    curve.windows(2).find_map(|w| {
        let ((ta, ja), (tb, jb)) = (w[0], w[1]);
        (ta <= t_ms && t_ms <= tb).then(|| ja + (jb - ja) * (t_ms - ta) / (tb - ta))
    })
}

fn invalid(file: &Path, field: String, value: String, reason: &str) -> Error {
    Error::Invalid {
        file: file.to_path_buf(),
        field,
        value,
        reason: reason.into(),
    }
}

/// The index and value of the first non-finite entry of `values`.
fn first_bad(values: &[f64]) -> Option<(usize, f64)> {
    values
        .iter()
        .position(|v| !v.is_finite())
        .map(|i| (i, values[i]))
}

impl PlateStrikeTrace {
    /// Checks lengths, times and values; errors name `file` and the field, e.g.
    /// `plate_strikes[1].vertical_n[40]`.
    pub fn validate(&self, file: &Path, k: usize) -> Result<()> {
        let field = |name: &str| format!("plate_strikes[{k}].{name}");
        let n = self.time_ms.len();
        for (name, values) in [
            ("forward_n", &self.forward_n),
            ("vertical_n", &self.vertical_n),
        ] {
            if values.len() != n {
                let reason = format!("one entry per sample of time_ms ({n})");
                return Err(invalid(
                    file,
                    field(name),
                    format!("{} entries", values.len()),
                    &reason,
                ));
            }
            if let Some((i, v)) = first_bad(values) {
                let reason = "finite, N";
                return Err(invalid(
                    file,
                    format!("{}[{i}]", field(name)),
                    v.to_string(),
                    reason,
                ));
            }
        }
        if let Some((i, v)) = first_bad(&self.time_ms) {
            return Err(invalid(
                file,
                format!("{}[{i}]", field("time_ms")),
                v.to_string(),
                "finite",
            ));
        }
        if let Some(i) = self.time_ms.windows(2).position(|w| w[1] <= w[0]) {
            let value = self.time_ms[i + 1].to_string();
            return Err(invalid(
                file,
                format!("{}[{}]", field("time_ms"), i + 1),
                value,
                "increasing",
            ));
        }
        let (first, last) = (self.time_ms.first(), self.time_ms.last());
        if !matches!((first, last), (Some(&a), Some(&b)) if a <= 0.0 && b > 0.0) {
            let value = format!("{first:?} to {last:?}");
            return Err(invalid(
                file,
                field("time_ms"),
                value,
                "must span contact (first ≤ 0 < last)",
            ));
        }
        for (j, p) in self.predictions.iter().enumerate() {
            let [a, b] = p.impulse_n_s;
            if !(a.is_finite() && b.is_finite() && p.restitution.is_finite()) {
                let value = format!("{:?}", p.impulse_n_s);
                return Err(invalid(
                    file,
                    field(&format!("predictions[{j}]")),
                    value,
                    "finite",
                ));
            }
        }
        Ok(())
    }

    /// The measured impulse curves from contact, [forward, up].
    pub fn impulse_curves(&self) -> [ImpulseCurve; 2] {
        [
            cumulative_impulse(&self.time_ms, &self.forward_n),
            cumulative_impulse(&self.time_ms, &self.vertical_n),
        ]
    }
}

/// The plate-strike figure of a trial.
#[derive(Debug, Clone)]
pub struct PlateStrikesFigure {
    /// The strikes, one row each.
    pub strikes: Vec<PlateStrikeTrace>,
    /// The window ends marked, ms after contact ([`WINDOWS_MS`] by default).
    pub windows_ms: Vec<f64>,
    /// Per strike, [forward, up] measured impulse curves.
    curves: Vec<[ImpulseCurve; 2]>,
}

impl PlateStrikesFigure {
    /// Checks every strike (errors name `file`, the trial) and integrates the measured impulses.
    pub fn new(
        file: &Path,
        strikes: Vec<PlateStrikeTrace>,
        windows_ms: Vec<f64>,
    ) -> Result<PlateStrikesFigure> {
        for (k, s) in strikes.iter().enumerate() {
            s.validate(file, k)?;
        }
        if let Some(&w) = windows_ms.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(invalid(
                file,
                "windows_ms".into(),
                w.to_string(),
                "finite, > 0 ms",
            ));
        }
        let curves = strikes
            .iter()
            .map(PlateStrikeTrace::impulse_curves)
            .collect();
        Ok(PlateStrikesFigure {
            strikes,
            windows_ms,
            curves,
        })
    }

    /// Per strike and law, the time (ms) the measured impulse reaches the law's, [forward, up].
    pub fn crossings_ms(&self, k: usize) -> Vec<[Option<f64>; 2]> {
        self.strikes[k]
            .predictions
            .iter()
            .map(|p| [0, 1].map(|c| crossing_ms(&self.curves[k][c], p.impulse_n_s[c])))
            .collect()
    }
}

const W: u32 = 1800;
const ROW: u32 = 380;
const TOP: u32 = 44;
const FOOT: u32 = 64;
const VERTICAL: RGBColor = RGBColor(30, 30, 30);
const FORWARD: RGBColor = RGBColor(200, 100, 30);
const WINDOW: RGBColor = RGBColor(150, 150, 150);

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A range over `values` with 8 % padding, always including 0 and never empty.
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((0.0f64, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.08 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

/// Tick decimals for a range (N·s): fewer the wider it is.
fn decimals(y: (f64, f64)) -> usize {
    match y.1 - y.0 {
        s if s > 20.0 => 0,
        s if s > 2.0 => 1,
        _ => 2,
    }
}

/// Dashed vertical lines at contact and at each window end, the windows labelled at the top.
fn draw_windows<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    windows_ms: &[f64],
    y: (f64, f64),
    x_max: f64,
) -> DrawResult<DB> {
    let contact = [(0.0, y.0), (0.0, y.1)];
    chart.draw_series(DashedLineSeries::new(
        contact,
        6,
        4,
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    for &w in windows_ms.iter().filter(|&&w| w <= x_max) {
        let line = [(w, y.0), (w, y.1)];
        chart.draw_series(DashedLineSeries::new(line, 3, 3, WINDOW.stroke_width(1)))?;
        let style = (F, palette::TICK).into_font().color(&WINDOW);
        let at = (w, y.1 - 0.02 * (y.1 - y.0));
        chart.draw_series(std::iter::once(Text::new(format!("{w}"), at, style)))?;
    }
    Ok(())
}

impl PlateStrikesFigure {
    /// Left panel of row `k`: the vertical and forward force with the windows marked.
    fn draw_forces<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        k: usize,
    ) -> DrawResult<DB> {
        let s = &self.strikes[k];
        let x = (s.time_ms[0], *s.time_ms.last().expect("validated"));
        let y = padded(s.vertical_n.iter().chain(&s.forward_n).copied());
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{}: plate force", s.title), (F, palette::CAPTION))
            .margin(10)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        grid(
            &mut chart,
            "time from contact (ms)",
            "force on the subject (N)",
        )
        .x_label_formatter(&|v| palette::tick(*v, 0))
        .y_label_formatter(&|v| palette::tick(*v, 0))
        .draw()?;
        draw_windows(&mut chart, &self.windows_ms, y, x.1)?;
        for (values, colour, label) in [
            (&s.vertical_n, VERTICAL, "vertical (up +)"),
            (&s.forward_n, FORWARD, "forward (progression +)"),
        ] {
            let points = s.time_ms.iter().copied().zip(values.iter().copied());
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                .label(label)
                .legend(line_key(colour));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    }

    /// Right panels of row `k`: measured impulse of component `c` (0 forward, 1 up) and each
    /// law's prediction, labelled with where the measured curve reaches it.
    fn draw_impulse<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        k: usize,
        c: usize,
    ) -> DrawResult<DB> {
        let s = &self.strikes[k];
        let curve = &self.curves[k][c];
        let x_max = curve.last().map_or(1.0, |p| p.0);
        let predicted = s.predictions.iter().map(|p| p.impulse_n_s[c]);
        let y = padded(curve.iter().map(|p| p.1).chain(predicted));
        let name = ["forward", "up"][c];
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("impulse {name}: measured vs closed form"),
                (F, palette::CAPTION),
            )
            .margin(10)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max, y.0..y.1)?;
        grid(
            &mut chart,
            "time from contact (ms)",
            &format!("∫F dt, {name} (N·s)"),
        )
        .x_label_formatter(&|v| palette::tick(*v, 0))
        .y_label_formatter(&|v| palette::tick(*v, decimals(y)))
        .draw()?;
        draw_windows(&mut chart, &self.windows_ms, y, x_max)?;
        let crossings = self.crossings_ms(k);
        for (p, crossing) in s.predictions.iter().zip(&crossings) {
            let colour = palette::law(p.law);
            let level = p.impulse_n_s[c];
            let reached = crossing[c].map_or(format!("not reached by {x_max:.0} ms"), |t| {
                format!("reached at {t:.1} ms")
            });
            let label = format!("{}: {level:+.3} N·s, {reached}", p.label());
            let line = [(0.0, level), (x_max, level)];
            let style = colour.stroke_width(2);
            let drawn = if p.restitution == 0.0 {
                chart.draw_series(DashedLineSeries::new(line, 8, 5, style))?
            } else {
                chart.draw_series(LineSeries::new(line, style))?
            };
            drawn.label(label).legend(line_key(colour));
        }
        let colour = if c == 1 { VERTICAL } else { FORWARD };
        chart
            .draw_series(LineSeries::new(
                curve.iter().copied(),
                colour.stroke_width(3),
            ))?
            .label("measured ∫F dt from contact")
            .legend(line_key(colour));
        // The curve runs from (0, 0) to its end: the corner opposite its end is clear of it.
        let end = curve.last().map_or(0.0, |p| p.1);
        let corner = if end >= 0.0 {
            SeriesLabelPosition::UpperLeft
        } else {
            SeriesLabelPosition::LowerLeft
        };
        draw_legend(&mut chart, corner)
    }
}

impl Figure for PlateStrikesFigure {
    fn stem(&self) -> &str {
        "trial_plate_strikes"
    }

    fn size(&self) -> (u32, u32) {
        (W, TOP + ROW * (self.strikes.len().max(1) as u32) + FOOT)
    }

    /// Per strike `strike{k}`: the measured impulse at each window (`.{forward|up}_n_s_at_{w}ms`),
    /// each law's prediction and the time the measured curve reaches it (`.{law}_e{e}.…`); the
    /// measured curves as series.
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for (k, s) in self.strikes.iter().enumerate() {
            for (c, name) in [(0, "forward"), (1, "up")] {
                let curve = &self.curves[k][c];
                for &w in &self.windows_ms {
                    let at = impulse_at_ms(curve, w).unwrap_or(f64::NAN);
                    n.put(format!("strike{k}.{name}_n_s_at_{w}ms"), at);
                }
                let points = curve.iter().copied();
                n.series
                    .push(series(name, &format!("strike{k}"), ("ms", "N·s"), points));
            }
            for (p, crossing) in s.predictions.iter().zip(self.crossings_ms(k)) {
                let key = format!("strike{k}.{}_e{}", p.law.name(), p.restitution);
                for (c, name) in [(0, "forward"), (1, "up")] {
                    n.put(format!("{key}.{name}_n_s"), p.impulse_n_s[c]);
                    n.put(
                        format!("{key}.{name}_reached_ms"),
                        crossing[c].unwrap_or(f64::NAN),
                    );
                }
            }
        }
        n
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (_, height) = self.size();
        let root = root.titled(
            "Plate strikes: measured impulse from contact against the closed form's rigid heel impulse",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(height - TOP - FOOT);
        if self.strikes.is_empty() {
            body.draw(&Text::new(
                "no plate strikes in this trial",
                (40, 60),
                (F, palette::CAPTION),
            ))?;
        }
        for (k, row) in body
            .split_evenly((self.strikes.len().max(1), 1))
            .iter()
            .enumerate()
        {
            if k >= self.strikes.len() {
                break;
            }
            let (left, right) = row.split_horizontally(W * 2 / 5);
            let (forward, up) = right.split_horizontally(W * 3 / 10);
            self.draw_forces(&left, k)?;
            self.draw_impulse(&up, k, 1)?;
            self.draw_impulse(&forward, k, 0)?;
        }
        notes(
            &foot,
            &[
                (
                    "Dashed grey lines: the measured windows (ms after contact). A law's line is its \
                     rigid, instantaneous heel impulse (dashed: e = 0); where the measured ∫F dt \
                     reaches it is the window over which the plate's impulse equals the rigid one.",
                    (20, 6),
                ),
                (
                    "Forces and impulses are the ground's on the subject: up +, forward along the \
                     progression +.",
                    (20, 30),
                ),
            ],
        )
    }
}

/// A marker projected on the sagittal plane.
#[derive(Debug, Clone, PartialEq)]
pub struct SagittalMarker {
    /// Its label, drawn beside it if given.
    pub label: Option<String>,
    /// (forward, up), m.
    pub point_m: [f64; 2],
}

/// One strike's fit: the projected markers and the fitted figure, sagittal m.
#[derive(Debug, Clone, PartialEq)]
pub struct StrikeFit {
    /// Panel title: file, foot, time.
    pub title: String,
    pub markers: Vec<SagittalMarker>,
    pub figure: StickFigure,
}

/// The fits figure of a trial.
#[derive(Debug, Clone)]
pub struct FitsFigure {
    pub fits: Vec<StrikeFit>,
}

impl FitsFigure {
    /// Checks every point is finite (errors name `file` and the field, e.g.
    /// `fits[0].markers[LHEE]`).
    pub fn new(file: &Path, fits: Vec<StrikeFit>) -> Result<FitsFigure> {
        for (k, fit) in fits.iter().enumerate() {
            for (j, m) in fit.markers.iter().enumerate() {
                if !m.point_m.iter().all(|v| v.is_finite()) {
                    let name = m.label.clone().unwrap_or_else(|| j.to_string());
                    let field = format!("fits[{k}].markers[{name}]");
                    return Err(invalid(
                        file,
                        field,
                        format!("{:?}", m.point_m),
                        "finite, m",
                    ));
                }
            }
            if !figure_points(&fit.figure)
                .iter()
                .flatten()
                .all(|v| v.is_finite())
            {
                let field = format!("fits[{k}].figure");
                return Err(invalid(
                    file,
                    field,
                    format!("{:?}", fit.figure),
                    "finite, m",
                ));
            }
        }
        Ok(FitsFigure { fits })
    }

    fn columns(&self) -> usize {
        self.fits.len().clamp(1, 4)
    }

    fn rows(&self) -> usize {
        self.fits.len().max(1).div_ceil(self.columns())
    }
}

const PANEL_W: u32 = 450;
const PANEL_H: u32 = 560;

/// One leg's polyline: hip, knee, ankle, heel, ball and back to the ankle (the foot triangle).
fn leg_line(hip: [f64; 2], leg: &crate::log::scene::LegPoints) -> Vec<(f64, f64)> {
    [hip, leg.knee, leg.ankle, leg.heel, leg.ball, leg.ankle]
        .into_iter()
        .map(|p| (p[0], p[1]))
        .collect()
}

/// One fit's panel: floor, markers (crosses, labelled), both legs and the trunk.
fn draw_fit<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, fit: &StrikeFit) -> DrawResult<DB> {
    let all = figure_points(&fit.figure)
        .into_iter()
        .chain(fit.markers.iter().map(|m| m.point_m));
    let (x0, x1, y1) = all.fold(
        (f64::INFINITY, f64::NEG_INFINITY, 0.0f64),
        |(a, b, c), p| (a.min(p[0]), b.max(p[0]), c.max(p[1])),
    );
    let (x, y) = equal_aspect((x0 - 0.1, x1 + 0.1), (-0.05, y1 + 0.1), 370.0, 440.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&fit.title, (F, palette::CAPTION))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    grid(&mut chart, "forward (m)", "up (m)")
        .x_label_formatter(&|v| palette::tick(*v, 1))
        .y_label_formatter(&|v| palette::tick(*v, 1))
        .draw()?;
    chart.draw_series(LineSeries::new(
        [(x.0, 0.0), (x.1, 0.0)],
        palette::GROUND.stroke_width(2),
    ))?;
    let f = &fit.figure;
    for (leg, colour, label) in [
        (&f.right, palette::FRONT_LEG, "right leg (fit)"),
        (&f.left, palette::SUPPORT_LEG, "left leg (fit)"),
    ] {
        chart
            .draw_series(LineSeries::new(
                leg_line(f.hip, leg),
                colour.stroke_width(3),
            ))?
            .label(label)
            .legend(line_key(colour));
    }
    chart
        .draw_series(LineSeries::new(
            [(f.hip[0], f.hip[1]), (f.trunk_top[0], f.trunk_top[1])],
            palette::TRUNK.stroke_width(4),
        ))?
        .label("trunk (fit)")
        .legend(line_key(palette::TRUNK));
    let joints = figure_points(f);
    chart.draw_series(
        joints
            .iter()
            .map(|p| Circle::new((p[0], p[1]), 3, BLACK.filled())),
    )?;
    let crosses = fit
        .markers
        .iter()
        .map(|m| Cross::new((m.point_m[0], m.point_m[1]), 5, RED.stroke_width(2)));
    chart
        .draw_series(crosses)?
        .label("markers (projected)")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
    let text = (F, palette::TICK).into_font().color(&RED.mix(0.8));
    for m in &fit.markers {
        if let Some(label) = &m.label {
            let at = (m.point_m[0] + 0.015, m.point_m[1]);
            chart.draw_series(std::iter::once(Text::new(label.clone(), at, text.clone())))?;
        }
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

impl Figure for FitsFigure {
    fn stem(&self) -> &str {
        "trial_fits"
    }

    fn size(&self) -> (u32, u32) {
        (
            PANEL_W * self.columns() as u32,
            TOP + PANEL_H * self.rows() as u32,
        )
    }

    /// Per strike `strike{k}`: markers drawn, the fitted hip's height (m) and the fitted
    /// figure's points as a series (`figure`, x forward m, y up m).
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for (k, fit) in self.fits.iter().enumerate() {
            n.put(format!("strike{k}.markers"), fit.markers.len() as f64);
            n.put(format!("strike{k}.hip_height_m"), fit.figure.hip[1]);
            let points = figure_points(&fit.figure).map(|p| (p[0], p[1]));
            n.series
                .push(series("figure", &format!("strike{k}"), ("m", "m"), points));
        }
        n
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Fitted 7-link figure over the projected markers at each strike",
            (F, palette::TITLE),
        )?;
        if self.fits.is_empty() {
            root.draw(&Text::new(
                "no strikes in this trial",
                (40, 60),
                (F, palette::CAPTION),
            ))?;
        }
        let panels = root.split_evenly((self.rows(), self.columns()));
        for (area, fit) in panels.iter().zip(&self.fits) {
            draw_fit(area, fit)?;
        }
        Ok(())
    }
}

/// Renders both figures of a trial into `dir`; returns the four files.
pub fn trial_figures(
    strikes: &PlateStrikesFigure,
    fits: &FitsFigure,
    dir: &Path,
) -> Result<Vec<PathBuf>> {
    let mut files = super::render(strikes, dir)?;
    files.extend(super::render(fits, dir)?);
    Ok(files)
}
