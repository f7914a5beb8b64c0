//! Colours and font sizes shared by the figures, so a site or a law looks the same in every one.

use plotters::style::RGBColor;

/// Title, axis-description, tick-label and annotation font sizes, px.
pub const TITLE: u32 = 24;
pub const CAPTION: u32 = 19;
pub const AXIS: u32 = 17;
pub const TICK: u32 = 14;
pub const NOTE: u32 = 14;

/// The support leg and the front (striking) leg of the stick figure.
pub const SUPPORT_LEG: RGBColor = RGBColor(70, 110, 170);
pub const FRONT_LEG: RGBColor = RGBColor(200, 100, 30);
pub const TRUNK: RGBColor = RGBColor(60, 60, 60);
/// The surface: ground and belt.
pub const GROUND: RGBColor = RGBColor(120, 100, 80);
pub const BELT: RGBColor = RGBColor(40, 40, 40);
/// External impulse arrows (at the heel) and internal ones (at the joints).
pub const EXTERNAL: RGBColor = RGBColor(200, 30, 30);
pub const INTERNAL: RGBColor = RGBColor(30, 60, 200);

/// One colour per impulse site (`study::SITES` order: heel, then the joints in chain order).
pub const SITE: [RGBColor; 8] = [
    RGBColor(214, 39, 40),   // front_heel
    RGBColor(140, 86, 75),   // support_contact
    RGBColor(148, 103, 189), // support_ankle
    RGBColor(44, 160, 44),   // support_knee
    RGBColor(31, 119, 180),  // support_hip
    RGBColor(23, 190, 207),  // front_hip
    RGBColor(188, 189, 34),  // front_knee
    RGBColor(255, 127, 14),  // front_ankle
];

/// One colour per law in the law-comparison figures.
pub fn law(law: crate::impulse::Law) -> RGBColor {
    use crate::impulse::Law;
    match law {
        Law::Paper => RGBColor(214, 39, 40),
        Law::Normal => RGBColor(127, 127, 127),
        Law::Stick => RGBColor(31, 119, 180),
        Law::Coulomb => RGBColor(148, 103, 189),
        Law::Engine => RGBColor(44, 160, 44),
    }
}

/// A tick label with `decimals` decimals, without the "-0.0" of a value that rounds to zero.
pub fn tick(value: f64, decimals: usize) -> String {
    let s = format!("{value:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        format!("{:.decimals$}", 0.0)
    } else {
        s
    }
}

/// The colour of an impulse site by name (`study::SITES`); black for an unknown name.
pub fn site_colour(site: &str) -> RGBColor {
    crate::study::SITES
        .iter()
        .position(|&s| s == site)
        .map(|k| SITE[k])
        .unwrap_or(plotters::style::BLACK)
}

/// The colour of a walking surface in the walk figures: ground black, driven belt red, inertial
/// belts from orange (5 kg) to purple (200 kg and over) on a log scale of the belt mass.
pub fn surface_colour(surface: crate::scenario::Surface) -> RGBColor {
    use crate::scenario::Surface;
    match surface {
        Surface::Ground => RGBColor(30, 30, 30),
        Surface::BeltKinematic => RGBColor(214, 39, 40),
        Surface::BeltInertial { mass_kg } => {
            let s = ((mass_kg / 5.0).ln() / 40f64.ln()).clamp(0.0, 1.0);
            let mix =
                |a: u8, b: u8| (f64::from(a) + s * (f64::from(b) - f64::from(a))).round() as u8;
            RGBColor(mix(255, 110), mix(150, 50), mix(20, 170))
        }
    }
}
