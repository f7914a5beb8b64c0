//! Fig 7: the stick figure at heel strike with the external heel impulse and the internal impulse
//! at every joint as arrows (impulse on the outer segment), ground vs treadmill side by side, under
//! the paper's law as printed and under the consistent no-slip law `stick`.

use super::font::FAMILY as F;
use super::numbers::{Numbers, series, surface_key};
use super::palette;
use super::render::{DrawResult, Figure};
use super::sites::{HEEL, site_label, site_point};
use super::stick::{draw_arrow, draw_body, draw_surface, equal_aspect, world_chart, y_range};
use crate::impulse::{JOINTS, Law, analyse};
use crate::posture::PosturePoints;
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Arrow scale: metres of drawing per N·s.
pub const SCALE_M_PER_N_S: f64 = 0.08;

/// One panel: a law on one surface.
struct Panel {
    law: Law,
    surface: Surface,
    heel_velocity: Vector2<f64>,
    belt_velocity: Vector2<f64>,
    restitution: f64,
    points: PosturePoints,
    /// (site, impulse N·s) for the heel and every joint.
    impulses: Vec<(&'static str, Vector2<f64>)>,
    /// Heel velocity just after impact, world frame, m/s.
    heel_after: [f64; 2],
    /// Kinetic energy before and after, J (the analysis's frame).
    energy_j: (f64, f64),
}

/// Fig 7 for a ground and a treadmill scenario.
pub struct ArrowFigure {
    panels: Vec<Panel>,
}

/// The laws of Fig 7, top row first.
pub const LAWS: [Law; 2] = [Law::Paper, Law::Stick];

impl ArrowFigure {
    /// Evaluates both laws on both scenarios.
    pub fn new(ground: &Scenario, treadmill: &Scenario) -> ArrowFigure {
        let mut panels = Vec::new();
        for law in LAWS {
            for s in [ground, treadmill] {
                let mut s = s.clone();
                s.laws = vec![law];
                let a = analyse(&s);
                let r = &a.laws[law.name()];
                let mut impulses = vec![(HEEL, Vector2::from(r.external.vector))];
                for j in JOINTS {
                    impulses.push((j, Vector2::from(r.internal[j].vector)));
                }
                panels.push(Panel {
                    law,
                    surface: s.surface,
                    heel_velocity: s.heel_velocity,
                    belt_velocity: s.belt_velocity,
                    restitution: s.restitution,
                    points: s.posture.points(&s.model),
                    impulses,
                    heel_after: r.heel_velocity_after,
                    energy_j: (r.kinetic_energy_before, r.kinetic_energy_after),
                });
            }
        }
        ArrowFigure { panels }
    }
}

fn law_title(law: Law) -> &'static str {
    match law {
        Law::Paper => "law `paper` (eqs 10 + 12 as printed)",
        Law::Stick => "law `stick` (consistent no-slip, coupled 2×2)",
        Law::Normal => "law `normal` (eq 10 alone)",
        Law::Coulomb => "law `coulomb`",
        Law::Engine => "law `engine` (two-stage, as the engine)",
    }
}

/// Pixel offset of a site's label from its point, chosen so labels do not overlap.
fn label_offset(site: &str) -> (i32, i32) {
    match site {
        HEEL => (70, 22),
        "front_ankle" => (16, -8),
        "front_knee" => (14, -6),
        "front_hip" => (14, -22),
        "support_hip" => (-175, -22),
        "support_knee" => (-165, -8),
        "support_ankle" => (-170, -28),
        "support_contact" => (-150, 22),
        _ => (8, 8),
    }
}

impl Figure for ArrowFigure {
    fn stem(&self) -> &str {
        "fig7_arrows"
    }

    /// Per panel (`paper.ground…`): each site's impulse magnitude (`front_heel.n_s`, N·s) and
    /// vector (as a one-point series), the heel velocity after impact (m/s) and the kinetic
    /// energy before and after (J).
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for p in &self.panels {
            let k = format!("{}.{}", p.law.name(), surface_key(p.surface));
            for &(site, impulse) in &p.impulses {
                n.put(format!("{k}.{site}.n_s"), impulse.norm());
                n.series
                    .push(series(&k, site, ("N·s", "N·s"), [(impulse.x, impulse.y)]));
            }
            n.put(
                format!("{k}.heel_velocity_after.x_m_per_s"),
                p.heel_after[0],
            );
            n.put(
                format!("{k}.heel_velocity_after.y_m_per_s"),
                p.heel_after[1],
            );
            n.put(format!("{k}.kinetic_energy_before_j"), p.energy_j.0);
            n.put(format!("{k}.kinetic_energy_after_j"), p.energy_j.1);
        }
        n
    }

    fn size(&self) -> (u32, u32) {
        (1500, 1600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            "Fig 7 — external (red) and internal (blue) impulses at heel strike, ground vs treadmill",
            (F, palette::TITLE),
        )?;
        let (body, foot) = root.split_vertically(1600 - 40 - 60);
        foot.draw(&Text::new(
            format!(
                "Arrows: impulse on the outer segment at each joint (on the foot at the heel), \
                 {:.0} cm per N·s; numbers are magnitudes in N·s.",
                SCALE_M_PER_N_S * 100.0
            ),
            (20, 8),
            (F, palette::NOTE),
        ))?;
        foot.draw(&Text::new(
            "Top row: the paper's law as printed (not physically consistent: the heel rebounds backwards). \
             Bottom row: the consistent no-slip law.",
            (20, 30),
            (F, palette::NOTE),
        ))?;
        let cells = body.split_evenly((2, 2));
        for (cell, p) in cells.iter().zip(&self.panels) {
            draw_panel(cell, p)?;
        }
        Ok(())
    }
}

/// One panel of Fig 7: the stick figure on its surface with every site's impulse arrow and
/// magnitude.
fn draw_panel<DB: DrawingBackend>(cell: &DrawingArea<DB, Shift>, p: &Panel) -> DrawResult<DB> {
    let (w_px, h_px) = (750.0 - 70.0, 750.0 - 110.0);
    let y = y_range(&p.points, -0.3, 1.55, 0.25);
    let (xr, yr) = equal_aspect((-0.6, 0.85), y, w_px, h_px);
    let surface = match p.surface {
        Surface::Ground => format!(
            "ground: heel ({:.2}, {:.2}) m/s, e = {}",
            p.heel_velocity.x, p.heel_velocity.y, p.restitution
        ),
        _ => format!(
            "treadmill: heel ({:.2}, {:.2}) m/s, belt {:.2} m/s, e = {}",
            p.heel_velocity.x, p.heel_velocity.y, p.belt_velocity.x, p.restitution
        ),
    };
    let mut chart = world_chart(cell, law_title(p.law), (xr, yr))?;
    chart.draw_series(std::iter::once(Text::new(
        surface,
        (xr.0 + 0.03, yr.1 - 0.03),
        (F, palette::NOTE + 2),
    )))?;
    draw_surface(&mut chart, xr, p.surface, p.belt_velocity.x)?;
    draw_body(&mut chart, &p.points)?;
    for &(site, impulse) in &p.impulses {
        let Some(at) = site_point(&p.points, site) else {
            continue;
        };
        let colour = if site == HEEL {
            palette::EXTERNAL
        } else {
            palette::INTERNAL
        };
        draw_arrow(&mut chart, at, impulse * SCALE_M_PER_N_S, colour, 4)?;
        let (dx, dy) = label_offset(site);
        let label = format!("{} {:.3}", site_label(site), impulse.norm());
        chart.draw_series(std::iter::once(
            EmptyElement::at((at.x, at.y))
                + Text::new(
                    label,
                    (dx, dy),
                    (F, palette::NOTE).into_font().color(&colour),
                ),
        ))?;
    }
    Ok(())
}
