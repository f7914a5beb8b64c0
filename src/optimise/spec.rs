//! Reading the optimiser's command-line words: sites with weights, angle lists, the solved angle,
//! and the assembly of a checked [`Problem`].

use super::bounds::StrikeBounds;
use super::problem::{Keep, Measure, Objective, Problem};
use crate::error::{Error, Result};
use crate::impulse::{Law, Site};
use crate::posture::PostureAngle;
use crate::scenario::Scenario;

/// The default varied angles: the front leg and the trunk.
pub const DEFAULT_VARY: [PostureAngle; 4] = [
    PostureAngle::TrunkLean,
    PostureAngle::FrontHip,
    PostureAngle::FrontKnee,
    PostureAngle::FrontAnkle,
];

fn argument(argument: &str, value: &str, reason: impl Into<String>) -> Error {
    Error::Argument {
        argument: argument.into(),
        value: value.into(),
        reason: reason.into(),
    }
}

/// The angle of a name, with or without `_deg` (`front_hip`, `front_hip_deg`).
pub fn angle_named(name: &str) -> Option<PostureAngle> {
    let name = name.trim();
    PostureAngle::ALL
        .into_iter()
        .find(|a| a.field() == name || a.field().strip_suffix("_deg") == Some(name))
}

/// Short name of an angle (`front_hip`).
pub fn angle_name(which: PostureAngle) -> &'static str {
    which.field().strip_suffix("_deg").unwrap_or(which.field())
}

/// Parses `--vary`: comma-separated angle names, each at most once.
pub fn parse_angles(text: &str) -> Result<Vec<PostureAngle>> {
    let mut angles = Vec::new();
    for word in text.split(',') {
        let which = angle_named(word).ok_or_else(|| {
            argument(
                "vary",
                text,
                format!(
                    "`{}` is not an angle; the angles are {}",
                    word.trim(),
                    PostureAngle::ALL.map(angle_name).join(", ")
                ),
            )
        })?;
        if angles.contains(&which) {
            return Err(argument(
                "vary",
                text,
                format!("`{}` is named twice", angle_name(which)),
            ));
        }
        angles.push(which);
    }
    Ok(angles)
}

/// Parses `--minimise`: comma-separated site names, each optionally `:WEIGHT` (> 0, default 1),
/// each at most once; the front heel has no eq (25) measure.
pub fn parse_sites(text: &str, measure: Measure) -> Result<Vec<(Site, f64)>> {
    let mut sites: Vec<(Site, f64)> = Vec::new();
    for word in text.split(',') {
        let (name, weight) = match word.split_once(':') {
            Some((n, w)) => (n.trim(), Some(w.trim())),
            None => (word.trim(), None),
        };
        let site = Site::named(name).ok_or_else(|| {
            argument(
                "minimise",
                text,
                format!(
                    "`{name}` is not a site; the sites are {}",
                    Site::ALL.map(Site::name).join(", ")
                ),
            )
        })?;
        let weight = match weight {
            None => 1.0,
            Some(w) => match w.parse::<f64>() {
                Ok(v) if v.is_finite() && v > 0.0 => v,
                _ => {
                    return Err(argument(
                        "minimise",
                        text,
                        format!("the weight of `{name}`, `{w}`, must be a finite number > 0"),
                    ));
                }
            },
        };
        if sites.iter().any(|(s, _)| *s == site) {
            return Err(argument(
                "minimise",
                text,
                format!("`{name}` is named twice"),
            ));
        }
        if site == Site::FrontHeel && measure == Measure::ImpulseMeasure {
            return Err(argument(
                "minimise",
                text,
                "the front heel has no impulse measure (eq 25 is of the joints); use --measure \
                 impulse, or joints only",
            ));
        }
        sites.push((site, weight));
    }
    Ok(sites)
}

/// Parses `--measure`: `impulse` or `measure`.
pub fn parse_measure(text: &str) -> Result<Measure> {
    [Measure::Impulse, Measure::ImpulseMeasure]
        .into_iter()
        .find(|m| m.name() == text)
        .ok_or_else(|| argument("measure", text, "must be impulse or measure"))
}

/// Parses `--law`.
pub fn parse_law(text: &str) -> Result<Law> {
    Law::from_name(text).ok_or_else(|| {
        argument(
            "law",
            text,
            "unknown law; known: paper, normal, stick, coulomb, engine",
        )
    })
}

/// Parses `--keep`: `heel_velocity` or `walking_speed` (fitted to `scenario`).
pub fn parse_keep(text: &str, scenario: &Scenario) -> Result<Keep> {
    match text {
        "heel_velocity" => Ok(Keep::HeelVelocity),
        "walking_speed" => Keep::walking_speed(scenario),
        _ => Err(argument(
            "keep",
            text,
            "must be heel_velocity or walking_speed",
        )),
    }
}

/// A checked problem: `vary` must hold the solved angle (`solve`, else the scenario's) and at
/// least one other; the scenario's own posture need not be inside the bounds.
pub fn problem(
    scenario: Scenario,
    objective: Objective,
    keep: Keep,
    vary: &[PostureAngle],
    solve: Option<PostureAngle>,
    bounds: StrikeBounds,
) -> Result<Problem> {
    let shown = vary
        .iter()
        .map(|&a| angle_name(a))
        .collect::<Vec<_>>()
        .join(",");
    let solved = solve.or(scenario.solved).ok_or_else(|| {
        argument(
            "solve",
            "(none)",
            format!(
                "{} solves no angle; name the angle that keeps the heel on the surface",
                scenario.file.display()
            ),
        )
    })?;
    if !vary.contains(&solved) {
        return Err(argument(
            "vary",
            &shown,
            format!(
                "must include the solved angle `{}` (it moves to keep the heel on the surface)",
                angle_name(solved)
            ),
        ));
    }
    let free: Vec<PostureAngle> = vary.iter().copied().filter(|&a| a != solved).collect();
    if free.is_empty() {
        return Err(argument(
            "vary",
            &shown,
            format!(
                "name at least one angle besides the solved `{}`",
                angle_name(solved)
            ),
        ));
    }
    Ok(Problem {
        scenario,
        objective,
        keep,
        free,
        solved,
        bounds,
    })
}
