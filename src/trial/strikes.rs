//! Heel strikes of a trial, from three sources, merged into one strike per foot contact:
//!
//! - **plate**: a plate's vertical force rising through a threshold; the contact time is the
//!   crossing, interpolated between the two analog samples that bracket it; the foot is the one
//!   whose heel is nearest the centre of pressure just after contact;
//! - **event**: the file's foot-strike events (`Foot Strike` + `Left`/`Right`, `LHS`/`RHS`, …);
//! - **kinematics**: off the plates, the heel's most forward position relative to the pelvis
//!   (Zeni, Richards & Higginson 2008, *Gait & Posture* 27:710–714, "coordinate-based" method).
//!
//! A plate strike wins its time and side; events and kinematic estimates of the same contact are
//! kept as notes on it, and an event that disagrees with the plate by more than one marker frame
//! (or names the other foot) is reported in [`StrikeSearch::disagreements`], never merged.

use serde::Serialize;

use super::c3d::{Event, Trial};
use super::plates::PlateSeries;
use crate::posture::Side;

/// The contact threshold on the vertical force, N: above the few newtons an unloaded plate reads
/// (up to 8.5 N of baseline on the shipped files) with margin, and small against the 100–300 N
/// the force gains in the first 10 ms of a heel strike, so the crossing is within about a
/// millisecond of the force's true onset.
pub const CONTACT_THRESHOLD_N: f64 = 20.0;

/// A contact shorter than this is a spike (a tap, a dropped object, noise), not a stance, s;
/// a walking stance lasts 0.45–1 s and a running one about 0.2 s.
pub const MIN_STANCE_S: f64 = 0.1;

/// The interval after contact over which the centre of pressure is compared with the heels,
/// s: it starts once the force is well above the threshold (where the centre of pressure is
/// steady) and ends before it moves forward under the foot in the loading response.
pub const COP_WINDOW_S: (f64, f64) = (0.005, 0.050);

/// An event or kinematic strike this close to a plate strike belongs to that contact, s:
/// under half the shortest step of walking, so it cannot be the next contact.
pub const SAME_CONTACT_S: f64 = 0.1;

/// A kinematic strike this many marker frames from an event strike of the same foot is the
/// same strike (the coordinate method's errors are typically 1–3 frames at 50–120 Hz).
pub const KINEMATIC_MATCH_FRAMES: f64 = 4.0;

/// Half-width of the window in which a kinematic strike must be the most forward heel
/// position, s: half the shortest stride of walking, so one peak is found per stride.
pub const KINEMATIC_PEAK_HALF_WINDOW_S: f64 = 0.3;

/// Lab-frame paths the strike search needs, per marker frame (m): filled by the caller.
#[derive(Debug, Clone)]
pub struct FootPaths {
    /// The direction of progression: unit, horizontal (lab z is up).
    pub progression: [f64; 3],
    /// The heel of each foot, `[right, left]` (index with [`side_index`]); `None` where missing.
    pub heel: [Vec<Option<[f64; 3]>>; 2],
    /// A pelvis point (sacrum, or the midpoint of the ASIS); `None` where missing.
    pub pelvis: Vec<Option<[f64; 3]>>,
}

impl FootPaths {
    /// The heel path of one foot, m.
    pub fn heel_of(&self, foot: Side) -> &[Option<[f64; 3]>] {
        &self.heel[side_index(foot)]
    }
}

/// The index of a foot in `[right, left]` arrays.
pub fn side_index(foot: Side) -> usize {
    match foot {
        Side::Right => 0,
        Side::Left => 1,
    }
}

/// Which source found a strike.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Detection {
    /// A force plate's vertical force crossing [`CONTACT_THRESHOLD_N`].
    Plate,
    /// A foot-strike event stored in the file.
    Event,
    /// The heel path (Zeni et al. 2008).
    Kinematics,
}

impl Detection {
    /// The name written in `trial.json` (`plate`, `event`, `kinematics`).
    pub fn name(self) -> &'static str {
        match self {
            Detection::Plate => "plate",
            Detection::Event => "event",
            Detection::Kinematics => "kinematics",
        }
    }
}

/// One heel strike.
#[derive(Debug, Clone, Serialize)]
pub struct Strike {
    /// The foot that struck.
    pub foot: Side,
    /// Contact time, s from the first stored frame.
    pub time_s: f64,
    /// The source that set the time and side.
    pub detected_by: Detection,
    /// The plate's index in `Trial::plates` (plate strikes only).
    pub plate: Option<usize>,
    /// The first analog sample above the threshold on that plate (plate strikes only).
    pub contact_sample: Option<usize>,
    /// What else was found for this contact (other sources and their time differences).
    pub notes: Vec<String>,
    /// The times other sources found for this same contact (merged into it), s.
    pub also_found: Vec<SourceTime>,
}

/// A time another source found for a strike's contact.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SourceTime {
    /// The other source.
    pub detected_by: Detection,
    /// Its time, s from the first stored frame.
    pub time_s: f64,
}

/// Everything the strike search found.
#[derive(Debug, Clone, Default, Serialize)]
pub struct StrikeSearch {
    /// One strike per foot contact, in time order.
    pub strikes: Vec<Strike>,
    /// Events and plate strikes that disagree (time or foot), with both values.
    pub disagreements: Vec<String>,
    /// Plates or contacts that gave no strike, with the reason.
    pub skipped: Vec<String>,
}

/// The time at which the vertical force rises through `threshold_n` between analog samples
/// `above − 1` (at or below) and `above` (above), linearly interpolated, s; 0 for
/// `above = 0` (no sample before it: the plate is loaded from the start).
fn crossing_time_s(
    series: &PlateSeries,
    analog_rate_hz: f64,
    above: usize,
    threshold_n: f64,
) -> f64 {
    let after = series.force_n[above][2];
    let Some(before) = above.checked_sub(1).map(|k| series.force_n[k][2]) else {
        return 0.0;
    };
    let fraction = ((threshold_n - before) / (after - before)).clamp(0.0, 1.0);
    (above as f64 - 1.0 + fraction) / analog_rate_hz
}

/// All strikes of a trial: plate strikes on every plate, the file's strike events and the
/// kinematic strikes, merged (see the module's doc). `threshold_n`: the plate contact threshold
/// (normally [`CONTACT_THRESHOLD_N`]).
pub fn find_strikes(
    trial: &Trial,
    plates: &[PlateSeries],
    paths: &FootPaths,
    threshold_n: f64,
) -> StrikeSearch {
    let mut search = StrikeSearch::default();
    for series in plates {
        let found = plate_strikes(trial, series, paths, threshold_n, &mut search.skipped);
        search.strikes.extend(found);
    }
    let events = event_strikes(trial);
    let events = merge_into_plates(trial, events, &mut search);
    let kinematic = if is_unit_horizontal(paths.progression) {
        kinematic_strikes(trial, paths)
    } else {
        search.skipped.push(format!(
            "kinematic strikes: progression {:?} is not a unit horizontal vector",
            paths.progression
        ));
        Vec::new()
    };
    let (events, kinematic) = merge_kinematics(trial, events, kinematic, &mut search);
    search.strikes.extend(events);
    search.strikes.extend(kinematic);
    search.strikes.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    search
}

/// Whether `v` is a unit vector in the horizontal plane (lab z up), to 1e-6.
pub fn is_unit_horizontal(v: [f64; 3]) -> bool {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (norm - 1.0).abs() < 1e-6 && v[2].abs() < 1e-6
}

/// The strikes on one plate: every contact that starts after the first sample and lasts at
/// least [`MIN_STANCE_S`]; what is ignored goes to `skipped` with the reason.
pub fn plate_strikes(
    trial: &Trial,
    series: &PlateSeries,
    paths: &FootPaths,
    threshold_n: f64,
    skipped: &mut Vec<String>,
) -> Vec<Strike> {
    let plate = series.plate + 1;
    let contacts = series.contacts(threshold_n);
    if contacts.is_empty() {
        skipped.push(format!(
            "plate {plate}: no contact (vertical force never above {threshold_n} N)"
        ));
    }
    let mut strikes: Vec<Strike> = Vec::new();
    for (start, end) in contacts {
        let (t0, t1) = (trial.analog_time_s(start), trial.analog_time_s(end));
        if start == 0 {
            skipped.push(format!(
                "plate {plate}: loaded from the first sample to {t1:.4} s (no strike seen)"
            ));
            continue;
        }
        if t1 - t0 < MIN_STANCE_S {
            skipped.push(format!(
                "plate {plate}: contact {t0:.4}–{t1:.4} s is a spike, shorter than a stance \
                 ({:.0} ms)",
                MIN_STANCE_S * 1e3
            ));
            continue;
        }
        let time_s = crossing_time_s(series, trial.analog_rate_hz, start, threshold_n);
        let (foot, mut notes) = match foot_at_contact(trial, series, paths, start) {
            Ok(found) => found,
            Err(reason) => {
                skipped.push(format!("plate {plate}: contact at {time_s:.4} s: {reason}"));
                continue;
            }
        };
        if let Some(previous) = strikes.last() {
            notes.push(format!(
                "second contact on plate {plate}: the {} foot struck it first at {:.4} s",
                previous.foot.name(),
                previous.time_s
            ));
        }
        strikes.push(Strike {
            foot,
            time_s,
            detected_by: Detection::Plate,
            plate: Some(series.plate),
            contact_sample: Some(start),
            notes,
            also_found: Vec::new(),
        });
    }
    strikes
}

/// With one heel's position missing, the other foot is taken only if its heel is this close to
/// the centre of pressure, m: a foot's length (the centre of pressure runs from the heel to the
/// toes); farther, that heel is the swing foot's and the struck foot cannot be told.
pub const ONE_HEEL_ON_COP_M: f64 = 0.3;

/// The foot whose heel is nearest the centre of pressure over [`COP_WINDOW_S`] after contact
/// sample `start`: the mean horizontal distance, over the analog samples where the centre of
/// pressure is defined, to each heel at the marker frame nearest each sample.
fn foot_at_contact(
    trial: &Trial,
    series: &PlateSeries,
    paths: &FootPaths,
    start: usize,
) -> Result<(Side, Vec<String>), String> {
    let rate = trial.analog_rate_hz;
    let from = start + (COP_WINDOW_S.0 * rate).round() as usize;
    let to = (start + (COP_WINDOW_S.1 * rate).round() as usize).min(series.cop_m.len());
    let mut distance = [(0.0, 0usize); 2];
    for k in from..to {
        let Some(cop) = series.cop_m[k] else { continue };
        let frame = (k as f64 / trial.analog_per_frame as f64).round() as usize;
        for (side, sum) in distance.iter_mut().enumerate() {
            if let Some(Some(heel)) = paths.heel[side].get(frame) {
                sum.0 += (heel[0] - cop[0]).hypot(heel[1] - cop[1]);
                sum.1 += 1;
            }
        }
    }
    let mean = distance.map(|(sum, n)| (n > 0).then(|| sum / n as f64));
    let window = format!(
        "{:.0}–{:.0} ms after contact",
        COP_WINDOW_S.0 * 1e3,
        COP_WINDOW_S.1 * 1e3
    );
    let (foot, note) = match mean {
        [None, None] => return Err(format!("neither heel has a position {window}")),
        [Some(d), None] | [None, Some(d)] => {
            let (seen, missing) = match mean[0] {
                Some(_) => (Side::Right, Side::Left),
                None => (Side::Left, Side::Right),
            };
            let (seen_name, missing_name) = (seen.name(), missing.name());
            if d > ONE_HEEL_ON_COP_M {
                return Err(format!(
                    "the {missing_name} heel has no position {window} and the {seen_name} heel \
                     is {:.0} mm from the centre of pressure, farther than a foot: which foot \
                     struck cannot be told",
                    d * 1e3
                ));
            }
            let note = format!(
                "{missing_name} heel missing {window}: {seen_name}, whose heel is {:.0} mm from \
                 the centre of pressure",
                d * 1e3
            );
            (seen, note)
        }
        [Some(r), Some(l)] => {
            let foot = if r <= l { Side::Right } else { Side::Left };
            let note = format!(
                "centre of pressure {window}: {:.0} mm from the right heel, {:.0} mm from the left",
                r * 1e3,
                l * 1e3
            );
            (foot, note)
        }
    };
    Ok((foot, vec![note]))
}

/// The foot of a foot-strike event, or `None` if the event is not a foot strike or names no
/// side. Strike events: label or context containing "strike" (`Foot Strike`, `Heel Strike`),
/// "contact" (`Foot Contact`, `Initial Contact`) or the token `HS`/`IC`, optionally with a side
/// prefix (`LHS`, `R_HS`, `Left HS`); the side from a context `Left`/`Right` (or `L`/`R`), else
/// from the name's prefix. Case-insensitive.
pub fn strike_event_foot(event: &Event) -> Option<Side> {
    let label = event.label.to_lowercase();
    let context = event.context.to_lowercase();
    let is_strike = |s: &str| {
        s.contains("strike")
            || (s.contains("contact") && !s.contains("off"))
            || tokens(s).any(|t| {
                let bare = t
                    .strip_prefix("left")
                    .or_else(|| t.strip_prefix("right"))
                    .or_else(|| t.strip_prefix('l'))
                    .or_else(|| t.strip_prefix('r'))
                    .unwrap_or(t);
                bare == "hs" || bare == "ic" || t == "hs" || t == "ic"
            })
    };
    if !is_strike(&label) && !is_strike(&context) {
        return None;
    }
    side_of(&context).or_else(|| side_of(&label))
}

fn tokens(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|t| !t.is_empty())
}

/// The side a name starts with: `left…`/`right…`, or `l`/`r` followed by a separator or an
/// event abbreviation (`LHS`, `R_FS`).
fn side_of(name: &str) -> Option<Side> {
    let first = tokens(name).next()?;
    if first.starts_with("left") {
        return Some(Side::Left);
    }
    if first.starts_with("right") {
        return Some(Side::Right);
    }
    let short = ["", "hs", "ic", "fs", "fc"];
    match first.split_at_checked(1)? {
        ("l", rest) if short.contains(&rest) => Some(Side::Left),
        ("r", rest) if short.contains(&rest) => Some(Side::Right),
        _ => None,
    }
}

/// The file's foot-strike events as strikes (see [`strike_event_foot`]).
pub fn event_strikes(trial: &Trial) -> Vec<Strike> {
    trial
        .events
        .iter()
        .filter_map(|event| {
            let foot = strike_event_foot(event)?;
            Some(Strike {
                foot,
                time_s: event.time_s,
                detected_by: Detection::Event,
                plate: None,
                contact_sample: None,
                notes: vec![format!("event {}", event_name(event))],
                also_found: Vec::new(),
            })
        })
        .collect()
}

fn event_name(event: &Event) -> String {
    [event.label.as_str(), event.context.as_str()]
        .iter()
        .filter(|s| !s.is_empty())
        .copied()
        .collect::<Vec<_>>()
        .join(" ")
}

/// The heel's position forward of the pelvis along the progression, per frame, m.
fn heel_ahead_of_pelvis(paths: &FootPaths, foot: Side) -> Vec<Option<f64>> {
    let p = paths.progression;
    paths
        .heel_of(foot)
        .iter()
        .zip(&paths.pelvis)
        .map(|(heel, pelvis)| {
            let (h, q) = ((*heel)?, (*pelvis)?);
            Some((h[0] - q[0]) * p[0] + (h[1] - q[1]) * p[1] + (h[2] - q[2]) * p[2])
        })
        .collect()
}

/// Kinematic strikes (Zeni et al. 2008): frames where the heel is furthest ahead of the pelvis
/// along the progression, the largest within ±[`KINEMATIC_PEAK_HALF_WINDOW_S`] and ahead of
/// the pelvis, refined to a sub-frame time by the vertex of the parabola through the peak
/// frame and its two neighbours.
pub fn kinematic_strikes(trial: &Trial, paths: &FootPaths) -> Vec<Strike> {
    let half = (KINEMATIC_PEAK_HALF_WINDOW_S * trial.marker_rate_hz).round() as usize;
    let mut out = Vec::new();
    for foot in [Side::Right, Side::Left] {
        let ahead = heel_ahead_of_pelvis(paths, foot);
        for i in 1..ahead.len().saturating_sub(1) {
            let (Some(before), Some(x), Some(after)) = (ahead[i - 1], ahead[i], ahead[i + 1])
            else {
                continue;
            };
            let window = &ahead[i.saturating_sub(half)..(i + half + 1).min(ahead.len())];
            let highest = window.iter().flatten().all(|&y| y <= x);
            if x <= 0.0 || !highest || x <= before || x < after {
                continue;
            }
            let curvature = before - 2.0 * x + after;
            let shift = if curvature < 0.0 {
                (0.5 * (before - after) / curvature).clamp(-0.5, 0.5)
            } else {
                0.0
            };
            out.push(Strike {
                foot,
                time_s: (i as f64 + shift) / trial.marker_rate_hz,
                detected_by: Detection::Kinematics,
                plate: None,
                contact_sample: None,
                notes: vec![format!(
                    "heel {:.0} mm ahead of the pelvis (Zeni et al. 2008)",
                    x * 1e3
                )],
                also_found: Vec::new(),
            });
        }
    }
    out.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    out
}

/// The plate strike nearest `time_s` within `within_s`, of `foot` (or of either foot).
fn nearest_plate_strike(
    strikes: &mut [Strike],
    time_s: f64,
    foot: Option<Side>,
    within_s: f64,
) -> Option<&mut Strike> {
    strikes
        .iter_mut()
        .filter(|s| s.detected_by == Detection::Plate && foot.is_none_or(|f| f == s.foot))
        .filter(|s| (s.time_s - time_s).abs() <= within_s)
        .min_by(|a, b| {
            (a.time_s - time_s)
                .abs()
                .total_cmp(&(b.time_s - time_s).abs())
        })
}

/// Events at a plate contact become notes on the plate strike (same foot, within one marker
/// frame) or disagreements (more than a frame apart, or the other foot); the events at no plate
/// contact are returned.
fn merge_into_plates(trial: &Trial, events: Vec<Strike>, search: &mut StrikeSearch) -> Vec<Strike> {
    // A hair over one frame so that an event on the frame next to the crossing counts.
    let frame_s = 1.0 / trial.marker_rate_hz + 1e-9;
    let mut unmatched = Vec::new();
    for event in events {
        let Some(plate) =
            nearest_plate_strike(&mut search.strikes, event.time_s, None, SAME_CONTACT_S)
        else {
            unmatched.push(event);
            continue;
        };
        let delta_ms = (event.time_s - plate.time_s) * 1e3;
        let name = &event.notes[0];
        let plate_name = format!(
            "plate {} strike ({}) at {:.4} s",
            plate.plate.map_or(0, |p| p + 1),
            plate.foot.name(),
            plate.time_s
        );
        if event.foot != plate.foot {
            search.disagreements.push(format!(
                "{name} at {:.4} s names the {} foot, {delta_ms:+.1} ms from the {plate_name}",
                event.time_s,
                event.foot.name()
            ));
        } else if delta_ms.abs() <= frame_s * 1e3 {
            plate.also_found.push(SourceTime {
                detected_by: Detection::Event,
                time_s: event.time_s,
            });
            plate.notes.push(format!(
                "{name} at {:.4} s, {delta_ms:+.1} ms after the plate",
                event.time_s
            ));
        } else {
            search.disagreements.push(format!(
                "{name} at {:.4} s is {delta_ms:+.1} ms from the {plate_name}: more than one \
                 marker frame ({:.1} ms)",
                event.time_s,
                1e3 / trial.marker_rate_hz
            ));
            plate.notes.push(format!(
                "{name} at {:.4} s disagrees ({delta_ms:+.1} ms): see disagreements",
                event.time_s
            ));
        }
    }
    unmatched
}

/// Kinematic strikes at a plate contact become notes on the plate strike (a kinematic strike on
/// the other foot within a frame of it is a disagreement); those within
/// [`KINEMATIC_MATCH_FRAMES`] of an event strike of the same foot become notes on the event.
/// Returns the event strikes and the kinematic strikes left standing.
fn merge_kinematics(
    trial: &Trial,
    mut events: Vec<Strike>,
    kinematic: Vec<Strike>,
    search: &mut StrikeSearch,
) -> (Vec<Strike>, Vec<Strike>) {
    let frame_s = 1.0 / trial.marker_rate_hz;
    let mut standing = Vec::new();
    for strike in kinematic {
        let t = strike.time_s;
        let found = SourceTime {
            detected_by: Detection::Kinematics,
            time_s: t,
        };
        let describe = |to: &Strike| {
            format!(
                "kinematic strike (Zeni et al. 2008) at {t:.4} s, {:+.1} ms after the {}",
                (t - to.time_s) * 1e3,
                if to.detected_by == Detection::Plate {
                    "plate"
                } else {
                    "event"
                }
            )
        };
        let strikes = &mut search.strikes;
        if let Some(plate) = nearest_plate_strike(strikes, t, Some(strike.foot), SAME_CONTACT_S) {
            plate.notes.push(describe(plate));
            plate.also_found.push(found);
            continue;
        }
        let other = Some(strike.foot.other());
        if let Some(plate) = nearest_plate_strike(strikes, t, other, frame_s) {
            let disagreement = format!(
                "{} names the {} foot, the plate the {}",
                describe(plate),
                strike.foot.name(),
                plate.foot.name()
            );
            search.disagreements.push(disagreement);
            continue;
        }
        let event = events
            .iter_mut()
            .filter(|e| {
                e.foot == strike.foot && (e.time_s - t).abs() <= KINEMATIC_MATCH_FRAMES * frame_s
            })
            .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()));
        match event {
            Some(event) => {
                event.notes.push(describe(event));
                event.also_found.push(found);
            }
            None => standing.push(strike),
        }
    }
    (events, standing)
}
