//! Where each impulse site sits on the body, and its name in figure labels.

use crate::posture::PosturePoints;
use nalgebra::Vector2;

/// The world point (m) at which a site's impulse acts; `None` for an unknown site name.
pub fn site_point(p: &PosturePoints, site: &str) -> Option<Vector2<f64>> {
    Some(match site {
        "front_heel" => p.front_heel,
        "support_contact" => p.support_ball,
        "support_ankle" => p.support_ankle,
        "support_knee" => p.support_knee,
        "support_hip" | "front_hip" => p.hip,
        "front_knee" => p.front_knee,
        "front_ankle" => p.front_ankle,
        _ => return None,
    })
}

/// The label of a site in figures.
pub fn site_label(site: &str) -> &str {
    match site {
        "front_heel" => "front heel (external)",
        "support_contact" => "support ball (contact)",
        "support_ankle" => "support ankle",
        "support_knee" => "support knee",
        "support_hip" => "support hip",
        "front_hip" => "front hip",
        "front_knee" => "front knee",
        "front_ankle" => "front ankle",
        other => other,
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
