//! The figure the paper lacks: support knee and ankle impulse, treadmill ÷ ground, against the
//! belt's effective mass (log axis), with the driven belt (m_B → ∞) as a horizontal limit. Above
//! the line ratio = 1 the paper's conclusion (the treadmill loads the support leg more) holds.

use super::chart::{grid, line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::site_label;
use crate::error::Result;
use crate::impulse::Law;
use crate::scenario::Scenario;
use crate::study::{BeltMassStudy, JointRatio, belt_mass_study, log_spaced};
use plotters::coord::Shift;
use plotters::coord::combinators::{LogCoord, WithKeyPoints};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

/// Belt mass range (kg) and sample count of the figure: up to 1000 kg, so that every crossing of
/// ratio 1 of the default cases is on the axis.
pub const MASS_RANGE_KG: (f64, f64) = (5.0, 1000.0);
pub const SAMPLES: usize = 40;
/// Laws and joints of the figure.
pub const LAWS: [Law; 3] = [Law::Paper, Law::Stick, Law::Engine];
pub const JOINTS: [&str; 2] = [
    crate::impulse::Site::SupportKnee.name(),
    crate::impulse::Site::SupportAnkle.name(),
];

/// The belt-mass figure.
pub struct BeltMassFigure {
    /// The data behind it.
    pub study: BeltMassStudy,
    e_ground: f64,
    e_treadmill: f64,
}

impl BeltMassFigure {
    /// Runs the study for the figure's masses, laws and joints.
    pub fn new(ground: &Scenario, treadmill: &Scenario) -> Result<BeltMassFigure> {
        let masses = log_spaced(MASS_RANGE_KG.0, MASS_RANGE_KG.1, SAMPLES);
        Ok(BeltMassFigure {
            study: belt_mass_study(ground, treadmill, &masses, &LAWS, &JOINTS)?,
            e_ground: ground.restitution,
            e_treadmill: treadmill.restitution,
        })
    }
}

fn law_label(law: Law) -> &'static str {
    match law {
        Law::Paper => "`paper` (as printed)",
        Law::Stick => "`stick` (consistent no-slip)",
        Law::Engine => "`engine` (two-stage, as the engine)",
        Law::Normal => "`normal`",
        Law::Coulomb => "`coulomb`",
    }
}

impl Figure for BeltMassFigure {
    fn stem(&self) -> &str {
        "belt_mass_ratio"
    }

    /// Per law and joint (`stick.support_knee…`): the ratio at the lightest and heaviest belt
    /// (`ratio_at_5kg`, `ratio_at_1000kg`), the driven belt's, the first crossing of 1 (kg) and
    /// the ground impulse (N·s); the curves as drawn.
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        let masses = &self.study.masses_kg;
        for c in &self.study.ratios {
            let k = format!("{}.{}", c.law.name(), c.joint);
            n.put(format!("{k}.ratio_at_{:.0}kg", masses[0]), c.ratio[0]);
            let last = masses.len() - 1;
            n.put(format!("{k}.ratio_at_{:.0}kg", masses[last]), c.ratio[last]);
            n.put(format!("{k}.driven"), c.driven);
            n.put(format!("{k}.ground_n_s"), c.ground_n_s);
            if let Some(m) = c.first_crossing_kg {
                n.put(format!("{k}.first_crossing_kg"), m);
            }
            n.series.push(series(
                c.joint,
                law_label(c.law),
                ("kg", "treadmill ÷ ground"),
                masses.iter().copied().zip(c.ratio.iter().copied()),
            ));
        }
        n
    }

    fn size(&self) -> (u32, u32) {
        (1500, 760)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Support-leg impulse, treadmill ÷ ground, against belt mass (closed form): the paper's conclusion needs a light belt",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(760 - 40 - 60);
        let inertial = format!(
            "Inertial belt: the belt's effective mass m_B on a free prismatic joint under the support foot; \
             ground e = {}, treadmill e = {}. Dashed: the driven belt (m_B → ∞).",
            self.e_ground, self.e_treadmill
        );
        notes(
            &foot,
            &[
                (&inertial, (20, 8)),
                (
                    "Above ratio 1 the paper's conclusion holds (treadmill loads the joint more); ◆ marks where it stops holding.",
                    (20, 30),
                ),
            ],
        )?;
        let cells = body.split_evenly((1, 2));
        for (cell, joint) in cells.iter().zip(JOINTS) {
            self.draw_joint(cell, joint)?;
        }
        Ok(())
    }
}

/// The legend's words on where a curve crosses ratio 1, naming only crossings on the axis.
fn crossing_label(c: &JointRatio) -> String {
    let (m0, m1) = MASS_RANGE_KG;
    match c.first_crossing_kg {
        Some(m) if (m0..=m1).contains(&m) => format!("ratio 1 at {m:.0} kg"),
        Some(_) if c.ratio[0] > 1.0 => format!("above 1 up to {m1:.0} kg"),
        Some(_) => format!("below 1 up to {m1:.0} kg"),
        None if c.ratio[0] > 1.0 => "above 1 at every mass".into(),
        None => "below 1 at every mass".into(),
    }
}

type MassChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<WithKeyPoints<LogCoord<f64>>, RangedCoordf64>>;

impl BeltMassFigure {
    /// One joint's panel: every law's ratio against m_B (kg, log axis) over the shaded
    /// treadmill > ground band.
    fn draw_joint<DB: DrawingBackend>(
        &self,
        cell: &DrawingArea<DB, Shift>,
        joint: &str,
    ) -> DrawResult<DB> {
        let (m0, m1) = MASS_RANGE_KG;
        let curves: Vec<_> = LAWS
            .iter()
            .filter_map(|&l| self.study.get(l, joint))
            .collect();
        let hi = curves
            .iter()
            .flat_map(|c| c.ratio.iter().copied().chain([c.driven]))
            .fold(1.0, f64::max);
        let lo = curves
            .iter()
            .flat_map(|c| c.ratio.iter().copied().chain([c.driven]))
            .fold(1.0, f64::min);
        let pad = 0.06 * (hi - lo);
        let mut chart = ChartBuilder::on(cell)
            .caption(site_label(joint), (F, palette::CAPTION))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (m0..m1)
                    .log_scale()
                    .with_key_points(vec![5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0]),
                (lo - pad)..(hi + pad),
            )?;
        grid(
            &mut chart,
            "belt mass m_B (kg, log scale)",
            "impulse ratio treadmill ÷ ground",
        )
        .x_label_formatter(&|m| format!("{m:.0}"))
        .draw()?;
        chart.draw_series(std::iter::once(Rectangle::new(
            [(m0, 1.0), (m1, hi + pad)],
            RGBColor(255, 235, 205).mix(0.5).filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(m0, 1.0), (m1, 1.0)],
            BLACK.stroke_width(2),
        )))?;
        chart.draw_series(std::iter::once(
            EmptyElement::at((m0, 1.0))
                + Text::new("treadmill > ground (shaded)", (8, -22), (F, palette::NOTE)),
        ))?;
        for c in curves {
            self.draw_curve(&mut chart, c)?;
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
    }

    /// One law's ratio curve with its driven-belt limit (dashed) and its crossings of 1 (◆, kg).
    fn draw_curve<'a, DB: DrawingBackend + 'a>(
        &self,
        chart: &mut MassChart<'a, DB>,
        c: &JointRatio,
    ) -> DrawResult<DB> {
        let (m0, m1) = MASS_RANGE_KG;
        let colour = palette::law(c.law);
        let points: Vec<(f64, f64)> = self
            .study
            .masses_kg
            .iter()
            .copied()
            .zip(c.ratio.iter().copied())
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(3)))?
            .label(format!(
                "{}: {}; driven belt {:.3}",
                law_label(c.law),
                crossing_label(c),
                c.driven
            ))
            .legend(line_key(colour));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))?;
        chart.draw_series(DashedLineSeries::new(
            vec![(m0, c.driven), (m1, c.driven)],
            10,
            6,
            colour.stroke_width(2),
        ))?;
        for &m in &c.crossings_kg {
            chart.draw_series(std::iter::once(
                EmptyElement::at((m, 1.0))
                    + Polygon::new(vec![(0, -7), (7, 0), (0, 7), (-7, 0)], colour.filled())
                    + Text::new(
                        format!("{m:.0} kg"),
                        (-16, -26),
                        (F, palette::NOTE).into_font().color(&colour),
                    ),
            ))?;
        }
        Ok(())
    }
}
