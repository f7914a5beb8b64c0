//! The human heel-strike bounds of the optimiser (`gaits/strike_bounds.toml`): a [lower, upper]
//! range for each of the seven clinical angles, checked against the model's joint ranges.

use crate::error::{Error, Result, read_text};
use crate::input::parse_error;
use crate::model::Model;
use crate::posture::PostureAngle;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The default bounds file (built into the binary).
pub const DEFAULT_BOUNDS: &str = "gaits/strike_bounds.toml";

/// How far the trunk may lean either way in a bounds file, degrees (the closing solve's range).
pub const TRUNK_LEAN_LIMIT_DEG: f64 = 90.0;

/// Bounds on the seven clinical angles, rad, [`PostureAngle::ALL`] order.
#[derive(Debug, Clone, PartialEq)]
pub struct StrikeBounds {
    /// The file they came from (for messages).
    pub file: PathBuf,
    /// [lower, upper] per angle, rad.
    pub rad: [[f64; 2]; 7],
    /// [lower, upper] of the heel's approach speed −v_y relative to the surface, m/s; applied
    /// when the walking speed is held (the heel velocity then changes with the posture).
    pub heel_approach_m_per_s: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsTable {
    #[serde(deserialize_with = "crate::input::pair")]
    trunk_lean_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    front_hip_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    front_knee_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    front_ankle_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    support_hip_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    support_knee_deg: [f64; 2],
    #[serde(deserialize_with = "crate::input::pair")]
    support_ankle_deg: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BoundsFile {
    /// Free text for the reader; not used.
    #[serde(default, rename = "description")]
    _description: String,
    bounds: BoundsTable,
    #[serde(deserialize_with = "crate::input::pair")]
    heel_approach_m_per_s: [f64; 2],
}

impl StrikeBounds {
    /// Reads `file` and checks every range: finite, lower < upper, and inside `model`'s joint
    /// range (the trunk lean within ±90°). Errors name the file, the field and the value.
    pub fn load(file: &Path, model: &Model) -> Result<StrikeBounds> {
        let text = read_text(file)?;
        let raw: BoundsFile = toml::from_str(&text)
            .map_err(|e| parse_error(file, &text, "a bounds file", e.to_string()))?;
        let b = raw.bounds;
        let deg = [
            b.trunk_lean_deg,
            b.front_hip_deg,
            b.front_knee_deg,
            b.front_ankle_deg,
            b.support_hip_deg,
            b.support_knee_deg,
            b.support_ankle_deg,
        ];
        for (which, range) in PostureAngle::ALL.into_iter().zip(deg) {
            check_range(file, model, which, range)?;
        }
        let [lo, hi] = raw.heel_approach_m_per_s;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi) {
            return Err(Error::invalid(
                file,
                "heel_approach_m_per_s",
                format!("[{lo}, {hi}]"),
                "must be [lower, upper] m/s, finite, with 0 < lower < upper (the heel approaches \
                 the surface)",
            ));
        }
        Ok(StrikeBounds {
            file: file.to_path_buf(),
            rad: deg.map(|[lo, hi]| [lo.to_radians(), hi.to_radians()]),
            heel_approach_m_per_s: [lo, hi],
        })
    }

    /// The [lower, upper] bounds of `which`, rad.
    pub fn of(&self, which: PostureAngle) -> [f64; 2] {
        self.rad[angle_index(which)]
    }

    /// True if `value` (rad) is within the bounds of `which`, to `slack` rad.
    pub fn contains(&self, which: PostureAngle, value: f64, slack: f64) -> bool {
        let [lo, hi] = self.of(which);
        value >= lo - slack && value <= hi + slack
    }
}

/// Index of `which` in [`PostureAngle::ALL`].
pub fn angle_index(which: PostureAngle) -> usize {
    PostureAngle::ALL
        .iter()
        .position(|&a| a == which)
        .expect("every angle is in ALL")
}

/// The model's anatomical range of `which`, degrees (`None` for the trunk, which has none).
pub fn model_range(model: &Model, which: PostureAngle) -> Option<[f64; 2]> {
    let l = model.joint_limits;
    match which {
        PostureAngle::TrunkLean => None,
        PostureAngle::FrontHip | PostureAngle::SupportHip => Some(l.hip_deg),
        PostureAngle::FrontKnee | PostureAngle::SupportKnee => Some(l.knee_deg),
        PostureAngle::FrontAnkle | PostureAngle::SupportAnkle => Some(l.ankle_deg),
    }
}

/// One range of the file: finite, ordered, inside the model's range.
fn check_range(file: &Path, model: &Model, which: PostureAngle, [lo, hi]: [f64; 2]) -> Result<()> {
    let field = format!("bounds.{}", which.field());
    let value = format!("[{lo}, {hi}]");
    if !lo.is_finite() || !hi.is_finite() || lo >= hi {
        return Err(Error::invalid(
            file,
            field,
            value,
            "must be [lower, upper] degrees, finite, with lower < upper",
        ));
    }
    let (allowed, whose) = match model_range(model, which) {
        Some(range) => (
            range,
            format!("the model's joint range (model {})", model.name),
        ),
        None => (
            [-TRUNK_LEAN_LIMIT_DEG, TRUNK_LEAN_LIMIT_DEG],
            "the closing solve's range".to_string(),
        ),
    };
    if lo < allowed[0] || hi > allowed[1] {
        return Err(Error::invalid(
            file,
            field,
            value,
            format!("outside {whose} [{}°, {}°]", allowed[0], allowed[1]),
        ));
    }
    Ok(())
}
