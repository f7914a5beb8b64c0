//! Where each impulse site sits on the body, and its name in figure labels.

use crate::impulse::Site;
use crate::posture::PosturePoints;
use nalgebra::Vector2;

/// The external site's name (`front_heel`).
pub const HEEL: &str = Site::FrontHeel.name();

/// The sites of the two leg panels of the speed figures, supporting leg (top row) then front leg
/// (bottom row), from the foot up.
pub const PANELS: [[&str; 4]; 2] = [
    [
        Site::SupportContact.name(),
        Site::SupportAnkle.name(),
        Site::SupportKnee.name(),
        Site::SupportHip.name(),
    ],
    [
        HEEL,
        Site::FrontAnkle.name(),
        Site::FrontKnee.name(),
        Site::FrontHip.name(),
    ],
];

/// The world point (m) at which a site's impulse acts; `None` for an unknown site name.
pub fn site_point(p: &PosturePoints, site: &str) -> Option<Vector2<f64>> {
    Some(match Site::named(site)? {
        Site::FrontHeel => p.front_heel,
        Site::SupportContact => p.support_ball,
        Site::SupportAnkle => p.support_ankle,
        Site::SupportKnee => p.support_knee,
        Site::SupportHip | Site::FrontHip => p.hip,
        Site::FrontKnee => p.front_knee,
        Site::FrontAnkle => p.front_ankle,
    })
}

/// The label of a site in figures.
pub fn site_label(site: &str) -> &str {
    match Site::named(site) {
        Some(known) => known.label(),
        None => site,
    }
}

/// The label of a surface in figures.
pub fn surface_label(surface: crate::scenario::Surface) -> String {
    use crate::scenario::Surface;
    match surface {
        Surface::Ground => "ground".into(),
        Surface::BeltKinematic => "driven belt".into(),
        Surface::BeltInertial { mass_kg } => format!("belt of {mass_kg:.0} kg"),
    }
}
