//! Fig 8 (closed-form version): impulse at every site against speed, 0.8–1.6 m/s, ground (solid)
//! and treadmill (dashed), supporting leg and front leg, under the paper's law and under `stick`.

use super::chart::{grid, line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::{site_label, surface_label};
use crate::error::Result;
use crate::impulse::Law;
use crate::scenario::Scenario;
use crate::study::{SpeedSweep, speed_sweep};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Speeds of the figure, m/s.
pub fn speeds() -> Vec<f64> {
    (0..=8).map(|i| 0.8 + 0.1 * i as f64).collect()
}

/// The laws of Fig 8, top row first.
pub const LAWS: [Law; 2] = [Law::Paper, Law::Stick];

/// Sites of each leg's panel (the front leg's includes the external heel impulse).
const SUPPORT: [&str; 4] = super::sites::PANELS[0];
const FRONT: [&str; 4] = super::sites::PANELS[1];

/// Fig 8 for a ground and a treadmill scenario.
pub struct SpeedFigure {
    ground: SpeedSweep,
    treadmill: SpeedSweep,
    treadmill_surface: String,
    e_ground: f64,
    e_treadmill: f64,
}

impl SpeedFigure {
    /// Sweeps both scenarios over [`speeds`].
    pub fn new(ground: &Scenario, treadmill: &Scenario) -> Result<SpeedFigure> {
        let v = speeds();
        Ok(SpeedFigure {
            ground: speed_sweep(ground, &v, &LAWS)?,
            treadmill: speed_sweep(treadmill, &v, &LAWS)?,
            treadmill_surface: surface_label(treadmill.surface),
            e_ground: ground.restitution,
            e_treadmill: treadmill.restitution,
        })
    }
}

impl Figure for SpeedFigure {
    fn stem(&self) -> &str {
        "fig8_speed_closed_form"
    }

    /// Per law, surface (`ground`, `treadmill`), speed and site: the impulse magnitude, N·s
    /// (`stick.ground.1.20.front_heel`); the curves as drawn.
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for law in LAWS {
            for (name, sweep) in [("ground", &self.ground), ("treadmill", &self.treadmill)] {
                for site in SUPPORT.iter().chain(&FRONT) {
                    let values = sweep.series(law, site).unwrap_or(&[]);
                    let v = &sweep.speeds_m_per_s;
                    for (speed, x) in v.iter().zip(values) {
                        n.put(format!("{}.{name}.{speed:.2}.{site}", law.name()), *x);
                    }
                    let label = format!("{}, {name}", law.name());
                    n.series.push(series(
                        site,
                        &label,
                        ("m/s", "N·s"),
                        v.iter().copied().zip(values.iter().copied()),
                    ));
                }
            }
        }
        n
    }

    fn size(&self) -> (u32, u32) {
        (1500, 1150)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Fig 8 — impulse per site against speed (closed form): ground solid, treadmill dashed",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(1150 - 40 - 50);
        let note = format!(
            "Ground: heel (v, −0.15) m/s, e = {}. Treadmill ({}): heel (0, −0.15) m/s, belt (−v, 0) m/s, \
             e = {}. Same heel velocity relative to the surface: only e differs.",
            self.e_ground, self.treadmill_surface, self.e_treadmill
        );
        notes(&foot, &[(&note, (20, 10))])?;
        let cells = body.split_evenly((2, 2));
        for (row, law) in LAWS.into_iter().enumerate() {
            for (col, (leg, sites)) in [("supporting leg", SUPPORT), ("front leg", FRONT)]
                .into_iter()
                .enumerate()
            {
                self.draw_panel(&cells[2 * row + col], law, leg, &sites)?;
            }
        }
        Ok(())
    }
}

type SpeedChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

impl SpeedFigure {
    /// One law's panel for one leg's `sites`: impulse (N·s) against speed (m/s).
    fn draw_panel<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        law: Law,
        leg: &str,
        sites: &[&str],
    ) -> DrawResult<DB> {
        let v = &self.ground.speeds_m_per_s;
        let (v0, v1) = (v[0] - 0.02, v[v.len() - 1] + 0.02);
        let top = sites
            .iter()
            .flat_map(|s| {
                [&self.ground, &self.treadmill]
                    .into_iter()
                    .flat_map(move |sw| sw.series(law, s).unwrap_or(&[]).iter().copied())
            })
            .fold(0.0, f64::max);
        let law_name = match law {
            Law::Paper => "law `paper` (as printed)",
            _ => "law `stick` (consistent)",
        };
        let mut chart = ChartBuilder::on(cell)
            .caption(format!("{leg}, {law_name}"), (F, palette::CAPTION))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(v0..v1, 0.0..1.75 * top)?;
        grid(&mut chart, "speed v (m/s)", "impulse (N·s)")
            .x_labels(9)
            .draw()?;
        for site in sites {
            self.draw_site(&mut chart, law, site)?;
        }
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("ground (solid, ●)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("treadmill (dashed, △)")
            .legend(|(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (6, 0)], BLACK.stroke_width(2))
                    + PathElement::new(vec![(10, 0), (16, 0)], BLACK.stroke_width(2))
            });
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    }

    /// One site's impulse under `law`: the ground solid with dots, the treadmill dashed with
    /// triangles.
    fn draw_site<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut SpeedChart<'a, DB>,
        law: Law,
        site: &str,
    ) -> DrawResult<DB> {
        let v = &self.ground.speeds_m_per_s;
        let colour = palette::site_colour(site);
        let along = |sweep: &SpeedSweep| -> Vec<(f64, f64)> {
            v.iter()
                .copied()
                .zip(sweep.series(law, site).unwrap_or(&[]).iter().copied())
                .collect()
        };
        let (g, t) = (along(&self.ground), along(&self.treadmill));
        chart
            .draw_series(LineSeries::new(g.clone(), colour.stroke_width(2)))?
            .label(if site == "support_contact" {
                "support ball (contact), ≈ support ankle"
            } else {
                site_label(site)
            })
            .legend(line_key(colour));
        chart.draw_series(g.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
        chart.draw_series(DashedLineSeries::new(
            t.clone(),
            8,
            5,
            colour.stroke_width(2),
        ))?;
        chart.draw_series(
            t.iter()
                .map(|&p| TriangleMarker::new(p, 5, colour.stroke_width(1))),
        )?;
        Ok(())
    }
}
