//! The marker map: which labels of a trial are which anatomical landmark (TOML, `--markers`).
//!
//! Per side and landmark a list of candidate labels, tried in order; the first that is in the file
//! and holds data wins (a labelled but empty marker counts as missing). The default map
//! ([`MarkerMap::builtin`], `models/markers.toml`) covers Plug-in-Gait and Helen Hayes names.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::c3d::{Marker, Trial};
use crate::builtin::MARKERS;
use crate::error::{Error, Result, read_text, require_positive};
use crate::input::parse_error;
use crate::posture::Side;

/// The candidate labels of one side's landmarks.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SideLabels {
    /// Anterior superior iliac spine.
    pub asis: Vec<String>,
    /// Posterior superior iliac spine (the map's `sacrum` stands in for the PSIS midpoint).
    #[serde(default)]
    pub psis: Vec<String>,
    /// Thigh wand: with the hip centre and the knee marker it gives the plane of the knee
    /// centre (optional: without it the knee centre is the knee marker, reported).
    #[serde(default)]
    pub thigh: Vec<String>,
    /// Lateral femoral epicondyle.
    pub knee: Vec<String>,
    /// Shank wand: the plane of the ankle centre (optional, as the thigh wand).
    #[serde(default)]
    pub shank: Vec<String>,
    /// Lateral malleolus.
    pub ankle: Vec<String>,
    /// Posterior calcaneus (optional: the heel fallback covers it).
    #[serde(default)]
    pub heel: Vec<String>,
    /// Second metatarsal head, on the forefoot.
    pub toe: Vec<String>,
    /// Acromion (optional: the trunk fallback covers it).
    #[serde(default)]
    pub shoulder: Vec<String>,
}

/// The foot geometry of the no-heel-marker fallback, as fractions of the measured sagittal
/// ankle → toe-marker distance along the sole.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FallbackFoot {
    /// Heel contact point behind the ankle centre, along the sole (default 0.25: 0.05 m of a
    /// 0.2 m foot, So, Yi & Han 2008).
    pub heel_behind_ankle_per_foot: f64,
    /// Ankle centre above the sole (default 0.35: 0.0706 m = 0.039 H of a 1.81 m subject,
    /// Winter 2009 Fig. 4.1, over the 0.2 m foot).
    pub ankle_height_per_foot: f64,
}

impl Default for FallbackFoot {
    fn default() -> Self {
        FallbackFoot {
            heel_behind_ankle_per_foot: 0.25,
            ankle_height_per_foot: 0.35,
        }
    }
}

/// Widths of the marker set, m.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Widths {
    /// Marker diameter, m (default 0.014, the common Plug-in-Gait marker). The heel marker's
    /// centre sits one radius behind the heel.
    pub marker_diameter_m: f64,
    /// Knee width (across the femoral epicondyles), m (default 0.10: a round adult value, to be
    /// replaced by the subject's measurement).
    #[serde(default = "default_knee_width")]
    pub knee_width_m: f64,
    /// Ankle width (across the malleoli), m (default 0.07: a round adult value, as the knee's).
    #[serde(default = "default_ankle_width")]
    pub ankle_width_m: f64,
}

fn default_knee_width() -> f64 {
    0.10
}

fn default_ankle_width() -> f64 {
    0.07
}

impl Default for Widths {
    fn default() -> Self {
        Widths {
            marker_diameter_m: 0.014,
            knee_width_m: default_knee_width(),
            ankle_width_m: default_ankle_width(),
        }
    }
}

/// A marker map as read from TOML.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerMap {
    /// What marker set(s) this map covers.
    pub name: String,
    /// Sacral marker labels: the PSIS midpoint where the PSIS markers are missing.
    #[serde(default)]
    pub sacrum: Vec<String>,
    /// Left-side landmarks.
    pub left: SideLabels,
    /// Right-side landmarks.
    pub right: SideLabels,
    /// Foot geometry of the heel fallback.
    #[serde(default)]
    pub fallback_foot: FallbackFoot,
    /// Marker widths.
    #[serde(default)]
    pub widths: Widths,
    /// The file the map was read from (`models/markers.toml` for the built-in map).
    #[serde(skip)]
    pub file: PathBuf,
}

/// The markers of one side found in a trial (`None`: not in the file, or labelled but empty).
#[derive(Debug, Clone, Copy)]
pub struct SideMarkers<'a> {
    /// Left and right ASIS are required.
    pub asis: &'a Marker,
    /// PSIS, where present.
    pub psis: Option<&'a Marker>,
    /// Thigh wand, where present.
    pub thigh: Option<&'a Marker>,
    /// Lateral knee.
    pub knee: &'a Marker,
    /// Shank wand, where present.
    pub shank: Option<&'a Marker>,
    /// Lateral ankle.
    pub ankle: &'a Marker,
    /// Heel, where present.
    pub heel: Option<&'a Marker>,
    /// Toe.
    pub toe: &'a Marker,
    /// Shoulder, where present.
    pub shoulder: Option<&'a Marker>,
}

/// The trial's markers for every landmark of the map.
#[derive(Debug, Clone, Copy)]
pub struct FoundMarkers<'a> {
    /// Sacrum, where present.
    pub sacrum: Option<&'a Marker>,
    /// Left side.
    pub left: SideMarkers<'a>,
    /// Right side.
    pub right: SideMarkers<'a>,
}

impl<'a> FoundMarkers<'a> {
    /// One side's markers.
    pub fn side(&self, side: Side) -> &SideMarkers<'a> {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }
}

/// The default map's path (also the key of its built-in text).
pub const DEFAULT_MAP: &str = "models/markers.toml";

impl MarkerMap {
    /// Reads a map file; errors name the file and the field (unknown fields are refused).
    pub fn load(file: &Path) -> Result<MarkerMap> {
        let text = read_text(file)?;
        Self::from_toml(&text, file)
    }

    /// The default map, built into the binary (Plug-in-Gait and Helen Hayes names).
    pub fn builtin() -> MarkerMap {
        Self::from_toml(MARKERS, Path::new(DEFAULT_MAP))
            .expect("the built-in marker map is valid (checked by a test)")
    }

    /// Parses and checks map TOML; `file` names the map in errors.
    pub fn from_toml(text: &str, file: &Path) -> Result<MarkerMap> {
        let mut map: MarkerMap = toml::from_str(text)
            .map_err(|e| parse_error(file, text, "a marker map", e.to_string()))?;
        map.file = file.to_path_buf();
        require_positive(
            file,
            "widths.marker_diameter_m",
            map.widths.marker_diameter_m,
        )?;
        require_positive(file, "widths.knee_width_m", map.widths.knee_width_m)?;
        require_positive(file, "widths.ankle_width_m", map.widths.ankle_width_m)?;
        let foot = map.fallback_foot;
        require_positive(
            file,
            "fallback_foot.heel_behind_ankle_per_foot",
            foot.heel_behind_ankle_per_foot,
        )?;
        require_positive(
            file,
            "fallback_foot.ankle_height_per_foot",
            foot.ankle_height_per_foot,
        )?;
        Ok(map)
    }

    /// One side's labels.
    pub fn side(&self, side: Side) -> &SideLabels {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// The trial's marker for every landmark; a required landmark none of whose labels holds data
    /// is an error naming the trial, the map, the landmark and the labels tried.
    pub fn find<'a>(&self, trial: &'a Trial) -> Result<FoundMarkers<'a>> {
        let found = FoundMarkers {
            sacrum: first_with_data(trial, &self.sacrum),
            left: self.find_side(trial, Side::Left)?,
            right: self.find_side(trial, Side::Right)?,
        };
        let both_psis = found.left.psis.is_some() && found.right.psis.is_some();
        if found.sacrum.is_none() && !both_psis {
            let tried: Vec<String> = (self.sacrum.iter())
                .chain(&self.left.psis)
                .chain(&self.right.psis)
                .cloned()
                .collect();
            return Err(self.missing(trial, "sacrum (or left.psis and right.psis)", &tried));
        }
        Ok(found)
    }

    fn find_side<'a>(&self, trial: &'a Trial, side: Side) -> Result<SideMarkers<'a>> {
        let labels = self.side(side);
        let name = side.name();
        let required = |landmark: &str, candidates: &[String]| {
            first_with_data(trial, candidates)
                .ok_or_else(|| self.missing(trial, &format!("{name}.{landmark}"), candidates))
        };
        Ok(SideMarkers {
            asis: required("asis", &labels.asis)?,
            psis: first_with_data(trial, &labels.psis),
            thigh: first_with_data(trial, &labels.thigh),
            knee: required("knee", &labels.knee)?,
            shank: first_with_data(trial, &labels.shank),
            ankle: required("ankle", &labels.ankle)?,
            heel: first_with_data(trial, &labels.heel),
            toe: required("toe", &labels.toe)?,
            shoulder: first_with_data(trial, &labels.shoulder),
        })
    }

    fn missing(&self, trial: &Trial, landmark: &str, tried: &[String]) -> Error {
        Error::invalid(
            &trial.file,
            format!("marker {landmark} (map {})", self.file.display()),
            format!("labels tried: [{}]", tried.join(", ")),
            "none of them is in the file with data (absent, or labelled but empty)",
        )
    }
}

/// The first candidate label that is in the trial and holds data.
fn first_with_data<'a>(trial: &'a Trial, candidates: &[String]) -> Option<&'a Marker> {
    candidates
        .iter()
        .filter_map(|label| trial.marker(label))
        .find(|m| !m.is_empty())
}
