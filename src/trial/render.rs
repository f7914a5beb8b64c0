//! An analysed trial drawn and logged: its plate strikes against the closed form and its fitted
//! figure over the markers ([`crate::figures::trial`]), and its MCAP log ([`crate::log::trial`]).

use super::Marker;
use super::markers::FoundMarkers;
use super::report::{TrialAnalysis, TrialStrike};
use crate::error::Result;
use crate::figures::numbers;
use crate::figures::trial::{
    FitsFigure, LawPrediction, PlateStrikeTrace, PlateStrikesFigure, SagittalMarker, StrikeFit,
    WINDOWS_MS, trial_figures,
};
use crate::impulse::Law;
use crate::log::StickFigure;
use crate::log::scene::LegPoints;
use crate::log::trial::{SagittalPlane, StrikeEvent, TrialAngles, TrialLogInput, write_trial_log};
use crate::posture::Side;
use std::path::{Path, PathBuf};

/// The plate traces start this long before contact, ms.
const TRACE_BEFORE_MS: f64 = 5.0;
/// …and end this long after it, ms (the longest window, 50 ms, and a little more).
const TRACE_AFTER_MS: f64 = 60.0;

/// Draws `trial_plate_strikes` and `trial_fits` (PNG and SVG) into `dir`.
pub fn draw_figures(a: &TrialAnalysis, dir: &Path) -> Result<Vec<PathBuf>> {
    let file = &a.report.file;
    let traces = a
        .report
        .strikes
        .iter()
        .filter_map(|s| plate_trace(a, s))
        .collect();
    let strikes = PlateStrikesFigure::new(file, traces, WINDOWS_MS.to_vec())?;
    let fits = a
        .report
        .strikes
        .iter()
        .filter_map(|s| strike_fit(a, s))
        .collect();
    let fits = FitsFigure::new(file, fits)?;
    let mut files = trial_figures(&strikes, &fits, dir)?;
    files.push(numbers::record(dir, SUMMARY_STEM, summary_numbers(a))?);
    Ok(files)
}

/// The `figures.json` entry of the trial's own numbers (what the tables print), so documents can
/// cite them.
pub const SUMMARY_STEM: &str = "trial_summary";

/// The trial's numbers: subject, speed, cadence, and per strike (`strikeK.`, time order) its
/// time, heel velocity (both routes), front-leg angles and measured side.
fn summary_numbers(a: &TrialAnalysis) -> numbers::Numbers {
    let r = &a.report;
    let mut n = numbers::Numbers::default();
    n.put("mass_kg", r.subject.mass_kg);
    n.put("speed_m_per_s", r.speed_m_per_s.unwrap_or(f64::NAN));
    n.put(
        "cadence_steps_per_min",
        r.cadence_steps_per_min.unwrap_or(f64::NAN),
    );
    n.put("strikes", r.strikes.len() as f64);
    for (k, s) in r.strikes.iter().enumerate() {
        let key = |name: &str| format!("strike{k}.{name}");
        n.put(key("time_s"), s.time_s);
        n.put(key("heel_forward_m_per_s"), s.heel_velocity_m_per_s[0]);
        n.put(key("heel_up_m_per_s"), s.heel_velocity_m_per_s[1]);
        if let Some(v) = s.heel_velocity_filtered_m_per_s {
            n.put(key("heel_forward_filtered_m_per_s"), v[0]);
            n.put(key("heel_up_filtered_m_per_s"), v[1]);
        }
        for (name, deg) in &s.posture_deg {
            n.put(key(name), *deg);
        }
        n.put(key("closure_gap_m"), s.closure_gap_m);
        if let Some(m) = &s.measured {
            n.put(key("loading_rate_bw_per_s"), m.loading_rate_bw_per_s);
            n.put(key("first_peak_n"), m.first_peak_n);
        }
    }
    n
}

/// Title of a strike's panel.
fn title(a: &TrialAnalysis, s: &TrialStrike) -> String {
    let name = a
        .report
        .file
        .file_name()
        .unwrap_or_default()
        .to_string_lossy();
    let plate = s
        .plate
        .map_or(String::new(), |p| format!(", plate {}", p + 1));
    format!("{name}, {} foot{plate}, {:.3} s", s.foot.name(), s.time_s)
}

/// A plate strike's forces around contact and every law's prediction (at e and at 0).
fn plate_trace(a: &TrialAnalysis, s: &TrialStrike) -> Option<PlateStrikeTrace> {
    let series = &a.plates[s.plate?];
    let rate = a.trial.analog_rate_hz;
    let first = ((s.time_s - TRACE_BEFORE_MS / 1e3) * rate).floor().max(0.0) as usize;
    let last = (((s.time_s + TRACE_AFTER_MS / 1e3) * rate).ceil() as usize)
        .min(series.force_n.len().saturating_sub(1));
    let p = a.kinematics.progression;
    let samples = first..=last;
    let forward = |f: &[f64; 3]| f[0] * p[0] + f[1] * p[1] + f[2] * p[2];
    let mut predictions = Vec::new();
    for (e, laws) in [(a.report.restitution, &s.laws), (0.0, &s.laws_inelastic)] {
        for law in Law::ALL {
            if let Some(r) = laws.get(law.name()) {
                predictions.push(LawPrediction {
                    law,
                    restitution: e,
                    impulse_n_s: r.external,
                });
            }
        }
    }
    Some(PlateStrikeTrace {
        title: title(a, s),
        time_ms: samples
            .clone()
            .map(|k| (a.trial.analog_time_s(k) - s.time_s) * 1e3)
            .collect(),
        forward_n: samples
            .clone()
            .map(|k| forward(&series.force_n[k]))
            .collect(),
        vertical_n: samples.map(|k| series.force_n[k][2]).collect(),
        predictions,
    })
}

/// The lab → sagittal projection of the kinematics: (along the progression, up), m.
fn project(a: &TrialAnalysis, p: [f64; 3]) -> [f64; 2] {
    let (f, u) = (a.kinematics.progression, a.kinematics.vertical);
    let dot = |v: [f64; 3]| v[0] * p[0] + v[1] * p[1] + v[2] * p[2];
    [dot(f), dot(u)]
}

/// The markers of the map, projected, at a frame.
fn map_markers(a: &TrialAnalysis, frame: usize) -> Vec<SagittalMarker> {
    let Ok(found) = a.markers_found() else {
        return Vec::new();
    };
    used_markers(&found)
        .into_iter()
        .filter_map(|m| {
            let p = (*m.positions_m.get(frame)?)?;
            Some(SagittalMarker {
                label: Some(m.label.clone()),
                point_m: project(a, p),
            })
        })
        .collect()
}

/// Every marker the map found, once.
fn used_markers<'a>(found: &FoundMarkers<'a>) -> Vec<&'a Marker> {
    let mut all: Vec<&Marker> = found.sacrum.into_iter().collect();
    for side in [&found.right, &found.left] {
        all.extend([side.asis, side.knee, side.ankle, side.toe]);
        all.extend(
            [side.psis, side.thigh, side.shank, side.heel, side.shoulder]
                .into_iter()
                .flatten(),
        );
    }
    all.dedup_by(|a, b| a.label == b.label);
    all
}

/// A strike's fit: the body model posed at the measured angles, its hip on the measured hip
/// centres' midpoint, over the projected markers.
fn strike_fit(a: &TrialAnalysis, s: &TrialStrike) -> Option<StrikeFit> {
    let kin = &a.kinematics;
    let frame = kin.frame_at(s.time_s);
    let posture = kin.posture_at(s.time_s, s.foot).ok()?;
    let hip = hip_mid(a, frame)?;
    let points = posture.points(&a.model);
    let offset = [hip[0] - points.hip.x, hip[1] - points.hip.y];
    Some(StrikeFit {
        title: title(a, s),
        markers: map_markers(a, frame),
        figure: StickFigure::from_posture(&points, s.foot, offset),
    })
}

/// The hip centres' midpoint at a frame, sagittal m.
fn hip_mid(a: &TrialAnalysis, frame: usize) -> Option<[f64; 2]> {
    let kin = &a.kinematics;
    let (l, r) = ((*kin.left.hip.get(frame)?)?, (*kin.right.hip.get(frame)?)?);
    Some([(l[0] + r[0]) / 2.0, (l[1] + r[1]) / 2.0])
}

/// The measured figure at a frame: joint centres, heels and toes (as the balls) of both legs, the
/// trunk top from the shoulders (or, without them, the model's trunk length straight up: the
/// trunk fallback's lean of 0).
fn measured_figure(a: &TrialAnalysis, frame: usize) -> Option<StickFigure> {
    let kin = &a.kinematics;
    let hip = hip_mid(a, frame)?;
    let leg = |side: Side| -> Option<LegPoints> {
        let k = kin.side(side);
        Some(LegPoints {
            knee: (*k.knee.get(frame)?)?,
            ankle: (*k.ankle.get(frame)?)?,
            heel: (*k.heel.get(frame)?)?,
            ball: (*k.toe.get(frame)?)?,
        })
    };
    let trunk_top = match kin.trunk_top.get(frame).copied().flatten() {
        Some(t) => t,
        None => [hip[0], hip[1] + a.model.trunk.length_m],
    };
    Some(StickFigure {
        trunk_top,
        hip,
        right: leg(Side::Right)?,
        left: leg(Side::Left)?,
    })
}

/// The clinical angles at a frame (the hip relative to the trunk, as the model has it).
fn angles(a: &TrialAnalysis, frame: usize) -> Option<TrialAngles> {
    let kin = &a.kinematics;
    let at = |v: &[Option<f64>]| v.get(frame).copied().flatten();
    Some(TrialAngles {
        hip_r_deg: at(&kin.right.hip_deg)?,
        knee_r_deg: at(&kin.right.knee_deg)?,
        ankle_r_deg: at(&kin.right.ankle_deg)?,
        hip_l_deg: at(&kin.left.hip_deg)?,
        knee_l_deg: at(&kin.left.knee_deg)?,
        ankle_l_deg: at(&kin.left.ankle_deg)?,
        trunk_lean_deg: at(&kin.trunk_lean_deg)?,
    })
}

/// Writes the trial's MCAP log to `path`.
pub fn write_log(a: &TrialAnalysis, path: &Path) -> Result<PathBuf> {
    let frames = a.trial.frames();
    let markers = match a.markers_found() {
        Ok(found) => used_markers(&found).into_iter().cloned().collect(),
        Err(_) => Vec::new(),
    };
    let input = TrialLogInput {
        file: a.report.file.clone(),
        frame_times_s: (0..frames).map(|i| a.trial.frame_time_s(i)).collect(),
        markers,
        plane: SagittalPlane {
            origin_m: [0.0; 3],
            forward: a.kinematics.progression,
        },
        figures: (0..frames).map(|i| measured_figure(a, i)).collect(),
        angles: (0..frames).map(|i| angles(a, i)).collect(),
        analog_rate_hz: a.trial.analog_rate_hz,
        plates: a.plates.clone(),
        strikes: a
            .report
            .strikes
            .iter()
            .map(|s| StrikeEvent {
                time_s: s.time_s,
                foot: s.foot,
                detected_by: s.detected_by,
                plate: s.plate,
            })
            .collect(),
    };
    write_trial_log(&input, path)
}
