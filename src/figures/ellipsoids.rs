//! Fig 6: the belted impulse ellipsoids of eq (24) at the front heel and at every joint, drawn on
//! the body at heel strike (ground case), each centred on its site; and each one alone at its own
//! scale, since the support leg's are two orders of magnitude smaller than the front leg's.

use super::chart::{line_key, notes};
use super::font::FAMILY as F;
use super::numbers::{Numbers, series};
use super::palette;
use super::render::{DrawResult, Figure, draw_legend};
use super::sites::{site_label, site_point, surface_label};
use super::stick::{draw_body, draw_surface, equal_aspect, y_range};
use crate::impulse::analysis::Analysis;
use crate::posture::PosturePoints;
use crate::scenario::Scenario;
use crate::study::SITES;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Drawing scale of the body panel: metres of drawing per N·s of impulse per m/s of normal heel
/// velocity.
pub const SCALE_M_PER_UNIT: f64 = 0.02;

/// Fig 6 for one scenario.
pub struct EllipsoidFigure {
    points: PosturePoints,
    /// By site ([`SITES`] order): boundary points, N·s per m/s.
    sites: Vec<(&'static str, Vec<[f64; 2]>)>,
    restitution: f64,
    surface: crate::scenario::Surface,
    /// Eigenvalues of the heel Delassus matrix K, 1/kg, smaller first.
    k_eigenvalues: [f64; 2],
}

impl EllipsoidFigure {
    /// From a scenario and its analysis.
    pub fn new(scenario: &Scenario, analysis: &Analysis) -> EllipsoidFigure {
        let sites = SITES
            .iter()
            .filter_map(|&s| analysis.ellipsoids.sites.get(s).map(|pts| (s, pts.clone())))
            .collect();
        EllipsoidFigure {
            points: scenario.posture.points(&scenario.model),
            sites,
            restitution: scenario.restitution,
            surface: scenario.surface,
            k_eigenvalues: eigenvalues(analysis.delassus),
        }
    }
}

/// Eigenvalues of a symmetric 2×2 matrix, smaller first.
fn eigenvalues(k: [[f64; 2]; 2]) -> [f64; 2] {
    let (mean, half) = (0.5 * (k[0][0] + k[1][1]), 0.5 * (k[0][0] - k[1][1]));
    let r = half.hypot(k[0][1]);
    [mean - r, mean + r]
}

fn radius_min(points: &[[f64; 2]]) -> f64 {
    points
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(f64::INFINITY, f64::min)
}

fn radius_max(points: &[[f64; 2]]) -> f64 {
    points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max)
}

impl Figure for EllipsoidFigure {
    fn stem(&self) -> &str {
        "fig6_ellipsoids"
    }

    /// Per site its largest and smallest radius (`front_heel.max_n_s_per_m_s`, N·s per m/s),
    /// K's eigenvalues (1/kg) and their ratio (the heel curve has a waist when it exceeds 2),
    /// the support-to-front size ratios; each outline as drawn (alone, N·s per m/s).
    fn numbers(&self) -> Numbers {
        let mut n = Numbers::default();
        for (site, b) in &self.sites {
            n.put(format!("{site}.max_n_s_per_m_s"), radius_max(b));
            n.put(format!("{site}.min_n_s_per_m_s"), radius_min(b));
            n.series.push(series(
                site,
                site_label(site),
                ("N·s per m/s", "N·s per m/s"),
                b.iter().map(|p| (p[0], p[1])),
            ));
        }
        let [lo, hi] = self.k_eigenvalues;
        n.put("heel.k_eigenvalue_small_per_kg", lo);
        n.put("heel.k_eigenvalue_large_per_kg", hi);
        n.put("heel.k_eigenvalue_ratio", hi / lo);
        let (front, support) = (self.size_of("front"), self.size_of("support"));
        n.put("front_over_support.min", front.0 / support.1);
        n.put("front_over_support.max", front.1 / support.0);
        n
    }

    fn size(&self) -> (u32, u32) {
        (1600, 950)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let root = root.titled(
            &format!(
                "Fig 6 — belted impulse ellipsoids (eq 24) at heel strike on the {}, e = {}",
                surface_label(self.surface),
                self.restitution
            ),
            (F, palette::TITLE),
        )?;
        let (left, right) = root.split_horizontally(860);
        self.draw_on_body(&left)?;
        self.draw_each_alone(&right.margin(30, 10, 10, 10))
    }
}

/// The closed outline through `boundary`, each point mapped by `at`.
fn outline(boundary: &[[f64; 2]], at: impl Fn(&[f64; 2]) -> (f64, f64)) -> Vec<(f64, f64)> {
    boundary.iter().chain(boundary.first()).map(at).collect()
}

impl EllipsoidFigure {
    /// Smallest and largest of the largest radii (N·s per m/s) of one leg's sites (`front`,
    /// `support`).
    fn size_of(&self, leg: &str) -> (f64, f64) {
        self.sites
            .iter()
            .filter(|(s, _)| s.starts_with(leg))
            .map(|(_, b)| radius_max(b))
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
                (lo.min(r), hi.max(r))
            })
    }

    /// Why the heel outline is peanut-shaped, last line.
    fn waist_note(&self) -> String {
        let [lo, hi] = self.k_eigenvalues;
        format!(
            "so it has a waist across K's mobile direction when K's eigenvalues differ over 2× \
             (here {:.1}×).",
            hi / lo
        )
    }

    /// The body panel, world metres at equal aspect: every ellipsoid centred on its site at
    /// [`SCALE_M_PER_UNIT`].
    fn draw_on_body<DB: DrawingBackend>(&self, left: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (w_px, h_px) = (860.0 - 80.0, 880.0 - 120.0);
        let y = y_range(&self.points, -0.3, 1.55, 0.25);
        let (xr, yr) = equal_aspect((-0.4, 0.75), y, w_px, h_px);
        let mut chart = ChartBuilder::on(left)
            .caption(
                format!(
                    "on the body, common scale: 1 N·s per m/s = {:.0} cm",
                    SCALE_M_PER_UNIT * 100.0
                ),
                (F, palette::CAPTION),
            )
            .margin(10)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x, forward (m)")
            .y_desc("y, up (m)")
            .axis_desc_style((F, palette::AXIS))
            .label_style((F, palette::TICK))
            .x_label_formatter(&|v| palette::tick(*v, 1))
            .y_label_formatter(&|v| palette::tick(*v, 1))
            .draw()?;
        draw_surface(&mut chart, xr, self.surface, 0.0)?;
        draw_body(&mut chart, &self.points)?;
        for (site, boundary) in &self.sites {
            let Some(centre) = site_point(&self.points, site) else {
                continue;
            };
            let colour = palette::site_colour(site);
            let outline = outline(boundary, |p| {
                (
                    centre.x + SCALE_M_PER_UNIT * p[0],
                    centre.y + SCALE_M_PER_UNIT * p[1],
                )
            });
            chart.draw_series(std::iter::once(Polygon::new(
                outline.clone(),
                colour.mix(0.12).filled(),
            )))?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    outline,
                    colour.stroke_width(2),
                )))?
                .label(format!(
                    "{}: up to {:.2} N·s per m/s",
                    site_label(site),
                    radius_max(boundary)
                ))
                .legend(line_key(colour));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
    }

    /// Each site alone at its own scale, under a note on how much smaller the support leg's are.
    fn draw_each_alone<DB: DrawingBackend>(
        &self,
        right: &DrawingArea<DB, Shift>,
    ) -> DrawResult<DB> {
        let (note, grid) = right.split_vertically(125);
        let (front, support) = (self.size_of("front"), self.size_of("support"));
        let smaller = format!(
            "the support leg's ellipsoids are {:.0}–{:.0}× smaller than the front leg's",
            front.0 / support.1,
            front.1 / support.0
        );
        notes(
            &note,
            &[
                (
                    "each site alone, own scale (axes: impulse per unit normal heel velocity, \
                     N·s per m/s)",
                    (0, 5),
                ),
                (&smaller, (0, 28)),
                (
                    "Not ellipses: eq 24 gives F(d) = (1 + e) d / (dᵀKd) for unit directions d; \
                     the radius is",
                    (0, 51),
                ),
                (
                    "(1 + e) × the effective mass 1/(dᵀKd) along d, the inverse of a quadratic \
                     form (an ellipse: of its root),",
                    (0, 74),
                ),
                (&self.waist_note(), (0, 97)),
            ],
        )?;
        let cells = grid.split_evenly((4, 2));
        for (cell, (site, boundary)) in cells.iter().zip(&self.sites) {
            draw_alone(cell, site, boundary)?;
        }
        Ok(())
    }
}

/// One site's ellipsoid on `cell`, equal aspect, N·s per m/s, its centre marked.
fn draw_alone<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    site: &str,
    boundary: &[[f64; 2]],
) -> DrawResult<DB> {
    let r = 1.1 * radius_max(boundary);
    let colour = palette::site_colour(site);
    let (cw, ch) = cell.dim_in_pixel();
    let (xr, yr) = equal_aspect(
        (-r, r),
        (-r, r),
        f64::from(cw) - 12.0 - 46.0,
        f64::from(ch) - 12.0 - 26.0 - 22.0,
    );
    let decimals = if r < 1.0 { 2 } else { 0 };
    let mut c = ChartBuilder::on(cell)
        .caption(
            format!("{} (max {:.2})", site_label(site), radius_max(boundary)),
            (F, palette::NOTE + 1),
        )
        .margin(6)
        .x_label_area_size(26)
        .y_label_area_size(46)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    c.configure_mesh()
        .x_labels(7)
        .y_labels(5)
        .light_line_style(WHITE)
        .label_style((F, palette::TICK - 2))
        .x_label_formatter(&|v| palette::tick(*v, decimals))
        .y_label_formatter(&|v| palette::tick(*v, decimals))
        .draw()?;
    let outline = outline(boundary, |p| (p[0], p[1]));
    c.draw_series(std::iter::once(Polygon::new(
        outline.clone(),
        colour.mix(0.15).filled(),
    )))?;
    c.draw_series(std::iter::once(PathElement::new(
        outline,
        colour.stroke_width(2),
    )))?;
    c.draw_series(std::iter::once(Circle::new((0.0, 0.0), 2, BLACK.filled())))?;
    Ok(())
}
