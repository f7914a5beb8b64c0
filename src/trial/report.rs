//! A trial's heel strikes analysed: the subject's body, each strike's posture and heel velocity
//! from the markers, the closed form at each (every law, at the chosen restitution and at e = 0),
//! and the plate's measured side of each plate strike. [`analyse`] makes the [`TrialReport`]
//! that `trial.json` is.

use super::filter::Filter;
use super::kinematics::{Kinematics, kinematics};
use super::markers::MarkerMap;
use super::measured::{Measured, body_mass_from_plates, measure};
use super::strikes::{Detection, FootPaths, Strike, StrikeSearch, find_strikes};
use super::{PlateSeries, Trial, plate_series};
use crate::error::{Error, Result};
use crate::impulse::Law;
use crate::model::{BodyLengths, Model, winter_model_measured};
use crate::posture::{Posture, PostureAngle, Side};
use crate::scenario::Surface;
use crate::sim::strike::{ClosedForm, LawRecord};
use nalgebra::Vector2;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a trial is analysed with, besides the file.
#[derive(Debug, Clone)]
pub struct TrialSettings {
    /// The marker map (labels of each landmark).
    pub markers: MarkerMap,
    /// Body mass, kg, overriding the file's `PROCESSING:Bodymass`.
    pub mass_kg: Option<f64>,
    /// A body model overriding the one built from the markers and Winter's table.
    pub model: Option<(PathBuf, Model)>,
    /// Heel restitution of the closed form (the laws are also evaluated at e = 0).
    pub restitution: f64,
    /// Heel friction coefficient of the closed form.
    pub friction: f64,
    /// Low-pass cut-off of the marker filter, Hz.
    pub cutoff_hz: f64,
    /// Vertical force over which a plate is loaded, N.
    pub threshold_n: f64,
}

/// Heel friction of the closed form at a trial's strikes unless told: the paper scenarios' 0.8.
pub const DEFAULT_FRICTION: f64 = 0.8;

impl TrialSettings {
    /// The defaults of `heelstrike trial` (and of the main job's trials): the built-in marker
    /// map, the file's or the plates' mass, the Winter body of the measured lengths, the paper's
    /// ground restitution, [`DEFAULT_FRICTION`], a 6 Hz filter.
    pub fn defaults() -> Result<TrialSettings> {
        TrialSettings::load(
            None,
            None,
            None,
            crate::scenario::GROUND_RESTITUTION,
            DEFAULT_FRICTION,
            super::filter::DEFAULT_CUTOFF_HZ,
        )
    }

    /// Reads and checks the inputs (the marker map, a model file; `None`: the built-in map, the
    /// Winter body of the measured lengths) with the contact threshold of the strike search.
    pub fn load(
        markers: Option<&Path>,
        model: Option<&Path>,
        mass_kg: Option<f64>,
        restitution: f64,
        friction: f64,
        cutoff_hz: f64,
    ) -> Result<TrialSettings> {
        let markers = match markers {
            Some(file) => MarkerMap::load(file)?,
            None => MarkerMap::builtin(),
        };
        let model = match model {
            Some(file) => Some((file.to_path_buf(), Model::load(file)?)),
            None => None,
        };
        Ok(TrialSettings {
            markers,
            mass_kg,
            model,
            restitution,
            friction,
            cutoff_hz,
            threshold_n: super::strikes::CONTACT_THRESHOLD_N,
        })
    }
}

/// Where the subject's mass came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MassSource {
    /// `PROCESSING:Bodymass` in the file.
    File,
    /// `--mass`.
    Argument,
    /// The force plates (mean vertical force over the stances on them).
    Plates,
}

/// The subject's body as analysed.
#[derive(Debug, Clone, Serialize)]
pub struct Subject {
    pub mass_kg: f64,
    pub mass_source: MassSource,
    /// How the mass was found (the plates' estimator, in words).
    pub mass_note: String,
    /// The body model's name and, for `--model`, its file.
    pub model: String,
    /// The model's segment lengths, m (measured medians unless `--model`).
    pub lengths: BodyLengths,
    /// The lengths measured on the markers, m (what `lengths` is built from).
    pub measured_lengths: BodyLengths,
    /// Which of `measured_lengths` are not measured (fallback geometry, or Winter's table for
    /// the height the legs give), as sentences.
    pub lengths_assumed: Vec<String>,
}

/// One heel strike of the trial, analysed (one entry of `trial.json`'s `strikes`).
#[derive(Debug, Clone, Serialize)]
pub struct TrialStrike {
    pub foot: Side,
    /// Contact time, s from the first stored frame.
    pub time_s: f64,
    pub detected_by: Detection,
    /// The plate (0-based), for plate strikes.
    pub plate: Option<usize>,
    /// The heel marker's velocity over the two marker frames before contact, [forward, up], world
    /// frame (the plate is fixed: also relative to it), m/s; the closed form's input.
    pub heel_velocity_m_per_s: [f64; 2],
    /// The same from the filtered heel path at the last frame before contact, m/s.
    pub heel_velocity_filtered_m_per_s: Option<[f64; 2]>,
    /// The seven clinical angles at the last frame before contact, deg (as in scenarios).
    pub posture_deg: BTreeMap<String, f64>,
    /// Height of the model's front heel above its support ball in this posture, m: how far the
    /// measured posture is from the closed form's (both on the surface); the closed form is
    /// evaluated at the measured posture as it is.
    pub closure_gap_m: f64,
    /// Documented fallbacks used at this strike (no heel marker, no shoulders, …).
    pub fallbacks: Vec<String>,
    /// Events, kinematic detections and other notes merged into this strike.
    pub notes: Vec<String>,
    /// The plate's side (plate strikes only).
    pub measured: Option<Measured>,
    /// The closed form at `restitution`, by law (as in `strikes.jsonl`).
    pub laws: BTreeMap<String, LawRecord>,
    /// The closed form at e = 0, by law.
    pub laws_inelastic: BTreeMap<String, LawRecord>,
    /// Impulse measure of the whole stack (eq 25).
    pub impulse_measure: f64,
}

/// `trial.json`.
#[derive(Debug, Clone, Serialize)]
pub struct TrialReport {
    pub file: PathBuf,
    pub marker_rate_hz: f64,
    pub analog_rate_hz: f64,
    pub filter: Filter,
    pub subject: Subject,
    /// Mean forward speed of the pelvis over the trial, m/s.
    pub speed_m_per_s: Option<f64>,
    /// Steps per minute from successive strikes of alternate feet.
    pub cadence_steps_per_min: Option<f64>,
    /// The lab's progression direction (unit, horizontal), lab frame.
    pub progression: [f64; 3],
    pub restitution: f64,
    pub friction: f64,
    /// Vertical force over which a plate counts as loaded, N.
    pub threshold_n: f64,
    /// Trial-wide fallbacks of the marker fit.
    pub fallbacks: Vec<String>,
    /// Events and plate contacts that disagree (never merged).
    pub disagreements: Vec<String>,
    /// Strikes, plates or events left out, each with its reason.
    pub skipped: Vec<String>,
    pub strikes: Vec<TrialStrike>,
}

/// Everything an analysis computed, for the files and figures beyond `trial.json`.
pub struct TrialAnalysis {
    pub trial: Trial,
    /// The marker map the kinematics used.
    pub markers: MarkerMap,
    pub plates: Vec<PlateSeries>,
    pub kinematics: Kinematics,
    pub model: Model,
    pub report: TrialReport,
}

impl TrialAnalysis {
    /// The trial's markers of every landmark of the map.
    pub fn markers_found(&self) -> Result<super::markers::FoundMarkers<'_>> {
        self.markers.find(&self.trial)
    }
}

/// Reads `file` and analyses it with `settings`.
pub fn analyse(file: &Path, settings: &TrialSettings) -> Result<TrialAnalysis> {
    analyse_trial(super::read(file)?, settings)
}

/// Analyses a trial already read (its `file` names it in messages).
pub fn analyse_trial(trial: Trial, settings: &TrialSettings) -> Result<TrialAnalysis> {
    let file = trial.file.clone();
    let file = file.as_path();
    if trial.plates.is_empty() {
        return Err(trial_error(
            file,
            "FORCE_PLATFORM",
            "the file has no force plates",
        ));
    }
    let plates: Vec<PlateSeries> = (0..trial.plates.len())
        .map(|k| plate_series(&trial, k))
        .collect();
    let kin = kinematics(&trial, &settings.markers, settings.cutoff_hz)?;
    let found = settings.markers.find(&trial)?;
    let search = find_strikes(
        &trial,
        &plates,
        &foot_paths(&kin, &found),
        settings.threshold_n,
    );
    let (subject, model) = subject(&trial, &plates, &kin, &search, settings)?;
    let weight_n = subject.mass_kg * crate::engine::GRAVITY_M_PER_S2;
    let mut skipped = search.skipped.clone();
    let mut strikes = Vec::new();
    for strike in &search.strikes {
        match analyse_strike(&trial, &plates, &kin, &model, strike, settings, weight_n) {
            Ok(s) => strikes.push(s),
            Err(reason) => skipped.push(format!(
                "{} strike at {:.4} s ({}): {reason}",
                strike.foot.name(),
                strike.time_s,
                strike.detected_by.name()
            )),
        }
    }
    let report = TrialReport {
        file: file.to_path_buf(),
        marker_rate_hz: trial.marker_rate_hz,
        analog_rate_hz: trial.analog_rate_hz,
        filter: kin.filter.clone(),
        subject,
        speed_m_per_s: pelvis_speed(&kin),
        cadence_steps_per_min: cadence(&search.strikes),
        progression: kin.progression,
        restitution: settings.restitution,
        friction: settings.friction,
        threshold_n: settings.threshold_n,
        fallbacks: kin.fallbacks.clone(),
        disagreements: search.disagreements.clone(),
        skipped,
        strikes,
    };
    Ok(TrialAnalysis {
        markers: settings.markers.clone(),
        trial,
        plates,
        kinematics: kin,
        model,
        report,
    })
}

/// The subject (mass, lengths) and the body the closed form uses.
fn subject(
    trial: &Trial,
    plates: &[PlateSeries],
    kin: &Kinematics,
    search: &StrikeSearch,
    settings: &TrialSettings,
) -> Result<(Subject, Model)> {
    let file = trial.file.as_path();
    let (mass_kg, mass_source, mass_note) = subject_mass(trial, plates, search, settings)?;
    let (measured_lengths, assumed) = body_lengths(&kin.lengths, file)?;
    let (model, model_name) = match &settings.model {
        Some((path, model)) => (
            model.clone(),
            format!("{} ({})", model.name, path.display()),
        ),
        None => {
            let what = PathBuf::from(format!(
                "{} (lengths measured on its markers)",
                file.display()
            ));
            let model = winter_model_measured(mass_kg, &measured_lengths, &what)?;
            let name = model.name.clone();
            (model, name)
        }
    };
    let subject = Subject {
        mass_kg,
        mass_source,
        mass_note,
        model: model_name,
        lengths: model_lengths(&model),
        measured_lengths,
        lengths_assumed: assumed,
    };
    Ok((subject, model))
}

/// One strike: posture, heel velocity, closed form, measured side; `Err` = skipped, why.
fn analyse_strike(
    trial: &Trial,
    plates: &[PlateSeries],
    kin: &Kinematics,
    model: &Model,
    strike: &Strike,
    settings: &TrialSettings,
    weight_n: f64,
) -> std::result::Result<TrialStrike, String> {
    let posture = kin.posture_at(strike.time_s, strike.foot)?;
    let v = kin
        .heel_velocity_at(strike.foot, strike.time_s)
        .ok_or("no heel velocity: the heel path has a gap in the two frames before contact")?;
    if v[1] >= 0.0 {
        return Err(format!(
            "the heel is not coming down before contact (up velocity {:+.3} m/s over the two \
             frames before): no impact for the closed form",
            v[1]
        ));
    }
    let heel_velocity = Vector2::new(v[0], v[1]);
    let closed = |restitution: f64| {
        let s = crate::sim::strike::Strike {
            posture: &posture,
            heel_velocity,
            surface: Surface::Ground,
            restitution,
            friction: settings.friction,
        };
        ClosedForm::of(model, &s, &Law::ALL)
    };
    let (at_e, at_0) = (closed(settings.restitution), closed(0.0));
    let measured = match strike.plate {
        Some(k) => Some(measure(
            &plates[k],
            trial,
            strike.time_s,
            kin.progression,
            weight_n,
        )?),
        None => None,
    };
    let points = posture.points(model);
    Ok(TrialStrike {
        foot: strike.foot,
        time_s: strike.time_s,
        detected_by: strike.detected_by,
        plate: strike.plate,
        heel_velocity_m_per_s: v,
        heel_velocity_filtered_m_per_s: kin.heel_velocity_filtered_at(strike.foot, strike.time_s),
        posture_deg: posture_deg(&posture),
        closure_gap_m: points.front_heel.y - points.support_ball.y,
        fallbacks: kin.fallbacks.clone(),
        notes: strike.notes.clone(),
        measured,
        laws: at_e.laws,
        laws_inelastic: at_0.laws,
        impulse_measure: at_e.impulse_measure,
    })
}

/// The heel and pelvis paths of the strike search, lab frame: the unfiltered heels (at a frame
/// where a heel is missing, that foot's ankle marker: the search asks which foot is on the
/// centre of pressure), and the hip centres' midpoint put back in the lab from the sagittal
/// plane (the search compares them along the progression only).
fn foot_paths(kin: &Kinematics, found: &super::markers::FoundMarkers) -> FootPaths {
    let heel = |side: Side| {
        let ankle = &found.side(side).ankle.positions_m;
        (0..kin.frames())
            .map(|i| kin.heel_lab(side, i).or(ankle.get(i).copied().flatten()))
            .collect()
    };
    let pelvis = (0..kin.frames())
        .map(|i| {
            let (l, r) = (
                kin.left.hip.get(i)?.as_ref()?,
                kin.right.hip.get(i)?.as_ref()?,
            );
            let (x, y) = ((l[0] + r[0]) / 2.0, (l[1] + r[1]) / 2.0);
            let (f, u) = (kin.progression, kin.vertical);
            Some([0, 1, 2].map(|k| f[k] * x + u[k] * y))
        })
        .collect();
    let mut heels: [Vec<Option<[f64; 3]>>; 2] = [Vec::new(), Vec::new()];
    heels[super::strikes::side_index(Side::Right)] = heel(Side::Right);
    heels[super::strikes::side_index(Side::Left)] = heel(Side::Left);
    FootPaths {
        progression: kin.progression,
        heel: heels,
        pelvis,
    }
}

/// Mean forward speed of the hip centres' midpoint: the slope of a least-squares line through
/// its forward position against time, m/s; `None` with fewer than 10 frames of both hips.
fn pelvis_speed(kin: &Kinematics) -> Option<f64> {
    let points: Vec<(f64, f64)> = (0..kin.frames())
        .filter_map(|i| {
            let (l, r) = (
                kin.left.hip.get(i)?.as_ref()?,
                kin.right.hip.get(i)?.as_ref()?,
            );
            Some((i as f64 / kin.rate_hz, (l[0] + r[0]) / 2.0))
        })
        .collect();
    if points.len() < 10 {
        return None;
    }
    let n = points.len() as f64;
    let (mt, mx) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, x)| (a + t / n, b + x / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), (t, x)| {
        (a + (t - mt) * (x - mx), b + (t - mt) * (t - mt))
    });
    Some(sxy / sxx)
}

/// The measured lengths as a body's: thigh and shank must be measured; the rest, where the
/// markers do not give it, from Winter's table at the height the legs give (each such length
/// said in the returned sentences, with the kinematics' own fallback notes).
fn body_lengths(m: &super::MeasuredLengths, file: &Path) -> Result<(BodyLengths, Vec<String>)> {
    let need = |v: Option<f64>, field: &str| {
        v.ok_or_else(|| {
            trial_error(
                file,
                field,
                "cannot be measured: no sample of its joint centres in the whole trial",
            )
        })
    };
    let thigh_m = need(m.thigh_m, "lengths.thigh_m")?;
    let shank_m = need(m.shank_m, "lengths.shank_m")?;
    let mut assumed = m.assumed.clone();
    // Winter: hip height 0.530 H = thigh + shank + ankle height (0.039 H where not measured).
    let height_m = match m.ankle_height_m {
        Some(ankle) => (thigh_m + shank_m + ankle) / 0.530,
        None => (thigh_m + shank_m) / (0.530 - 0.039),
    };
    let table = BodyLengths::winter(height_m);
    let mut pick = |v: Option<f64>, winter: f64, name: &str| {
        v.unwrap_or_else(|| {
            assumed.push(format!(
                "{name}: not measured; Winter's {winter:.3} m for the height the legs give ({height_m:.3} m)"
            ));
            winter
        })
    };
    let lengths = BodyLengths {
        trunk_m: pick(m.trunk_m, table.trunk_m, "trunk_m"),
        thigh_m,
        shank_m,
        foot_m: pick(m.ankle_to_ball_m, table.foot_m, "foot_m"),
        ankle_height_m: pick(m.ankle_height_m, table.ankle_height_m, "ankle_height_m"),
        heel_behind_ankle_m: pick(
            m.heel_behind_ankle_m,
            table.heel_behind_ankle_m,
            "heel_behind_ankle_m",
        ),
    };
    Ok((lengths, assumed))
}

/// The seven clinical angles by their scenario field names, deg.
pub fn posture_deg(posture: &Posture) -> BTreeMap<String, f64> {
    let mut p = *posture;
    PostureAngle::ALL
        .iter()
        .map(|&a| {
            let name = a.field().to_string();
            (name, p.angle_mut(a).to_degrees())
        })
        .collect()
}

/// The mass: the argument, the file, the plates, in that order.
fn subject_mass(
    trial: &Trial,
    plates: &[PlateSeries],
    search: &StrikeSearch,
    settings: &TrialSettings,
) -> Result<(f64, MassSource, String)> {
    if let Some(m) = settings.mass_kg {
        return Ok((m, MassSource::Argument, "--mass".into()));
    }
    if let Some(m) = trial.body_mass_kg {
        return Ok((m, MassSource::File, "PROCESSING:Bodymass".into()));
    }
    match body_mass_from_plates(trial, plates, search) {
        Some((m, how)) => Ok((m, MassSource::Plates, how)),
        None => Err(trial_error(
            &trial.file,
            "PROCESSING:Bodymass",
            "no body mass in the file and none from the plates (no whole stance on them): give --mass",
        )),
    }
}

/// The model's lengths as [`BodyLengths`].
fn model_lengths(model: &Model) -> BodyLengths {
    BodyLengths {
        trunk_m: model.trunk.length_m,
        thigh_m: model.thigh.length_m,
        shank_m: model.shank.length_m,
        foot_m: model.foot.length_m,
        ankle_height_m: model.foot.ankle_height_m,
        heel_behind_ankle_m: model.foot.heel_behind_ankle_m,
    }
}

/// Steps per minute: 60 over the mean interval between successive strikes of alternate feet.
fn cadence(strikes: &[Strike]) -> Option<f64> {
    let steps: Vec<f64> = strikes
        .windows(2)
        .filter(|w| w[0].foot != w[1].foot)
        .map(|w| w[1].time_s - w[0].time_s)
        .collect();
    if steps.is_empty() {
        return None;
    }
    Some(60.0 * steps.len() as f64 / steps.iter().sum::<f64>())
}

fn trial_error(file: &Path, field: &str, reason: &str) -> Error {
    Error::Trial {
        file: file.to_path_buf(),
        what: field.into(),
        reason: reason.into(),
    }
}
