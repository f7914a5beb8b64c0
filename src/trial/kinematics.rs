//! Markers → the planar 7-link posture: joint centres, the sagittal projection, segment and
//! clinical angles at every marker frame, the subject's segment lengths, the heel's velocity.
//!
//! The stages ([`kinematics`]): find the map's markers; low-pass them (zero-lag Butterworth,
//! [`super::filter`]); take the lab's vertical and the progression from the data; hip centres by
//! Harrington et al. (2007); knee and ankle centres by Davis et al. (1991)'s chord from the
//! lateral marker and the wand (the medial offset along a joint axis perpendicular to the sagittal
//! plane would drop out of the projection, but the wand plane is turned with the limb's rotation,
//! and on `gait-pig.c3d` the offset's sagittal part shifts the knee angle by 4–8°); project on the
//! sagittal plane (forward, up); segment angles; clinical angles in the conventions of
//! [`crate::posture`]; medians of the segment lengths.

use std::path::PathBuf;

use super::c3d::{Marker, Trial};
use super::filter::{Filter, LowPass};
use super::markers::{FoundMarkers, MarkerMap, SideMarkers};
use crate::error::{Error, Result};
use crate::posture::{Posture, Side};

/// A sagittal point, [forward, up], m.
pub type Point2 = [f64; 2];
/// A lab point, m.
pub type Point3 = [f64; 3];

/// Frames whose ankle and toe both move slower than this are foot-flat, m/s (mid-stance markers
/// move a few cm/s; swing 1–5 m/s).
const FOOT_FLAT_SPEED: f64 = 0.15;

/// One leg's sagittal points and clinical angles, one entry per marker frame.
#[derive(Debug, Clone)]
pub struct SideKinematics {
    /// Hip joint centre (Harrington 2007), [forward, up] m, filtered.
    pub hip: Vec<Option<Point2>>,
    /// Knee centre (Davis 1991 chord from the knee marker and thigh wand), filtered.
    pub knee: Vec<Option<Point2>>,
    /// Ankle centre (Davis 1991 chord from the ankle marker and shank wand), filtered.
    pub ankle: Vec<Option<Point2>>,
    /// Heel: the heel marker, or the fallback's heel point on the sole; filtered.
    pub heel: Vec<Option<Point2>>,
    /// Toe marker, filtered.
    pub toe: Vec<Option<Point2>>,
    /// The heel as [`SideKinematics::heel`] but from the unfiltered markers.
    pub heel_unfiltered: Vec<Option<Point2>>,
    /// The unfiltered heel in lab coordinates, m.
    pub heel_lab_unfiltered: Vec<Option<Point3>>,
    /// Hip flexion relative to the model's trunk (hip centres → shoulders), deg.
    pub hip_deg: Vec<Option<f64>>,
    /// Hip flexion relative to the pelvis (the ASIS–PSIS line; Plug-in-Gait's), deg.
    pub hip_to_pelvis_deg: Vec<Option<f64>>,
    /// Knee flexion, deg.
    pub knee_deg: Vec<Option<f64>>,
    /// Ankle dorsiflexion (the foot line against the shank, 0 with the foot flat on the floor
    /// and the shank vertical), deg.
    pub ankle_deg: Vec<Option<f64>>,
    /// Pitch of the foot line (heel → toe, or ankle → toe) at foot-flat, deg: the offset taken
    /// off so that a flat foot reads a foot angle of 0.
    pub foot_flat_pitch_deg: f64,
    /// Hip centre → knee centre, 3-D, m, per frame (rigid: nearly constant).
    pub thigh_length_m: Vec<Option<f64>>,
    /// Knee centre → ankle centre, 3-D, m, per frame.
    pub shank_length_m: Vec<Option<f64>>,
    /// The labels used: knee, ankle, heel (empty if the fallback), toe.
    pub labels: [String; 4],
}

/// Segment lengths measured from the markers, medians over the trial (both legs pooled), m.
#[derive(Debug, Clone, Default)]
pub struct MeasuredLengths {
    /// Hip-centre midpoint → shoulder midpoint, 3-D; `None` without shoulder markers.
    pub trunk_m: Option<f64>,
    /// Hip centre → knee centre, 3-D.
    pub thigh_m: Option<f64>,
    /// Knee centre → ankle centre, 3-D.
    pub shank_m: Option<f64>,
    /// Ankle centre → toe marker, sagittal, along the sole (the foot line corrected for pitch).
    pub foot_along_sole_m: Option<f64>,
    /// Ankle centre → ball on the sole, straight: hypot(foot along the sole, ankle height), as
    /// the model's `foot.length_m`.
    pub ankle_to_ball_m: Option<f64>,
    /// Ankle centre above the floor at foot-flat (the floor: the plates' surface), m.
    pub ankle_height_m: Option<f64>,
    /// Heel behind the ankle along the sole: the heel marker less one marker radius, or the
    /// fallback geometry's fraction of the foot.
    pub heel_behind_ankle_m: Option<f64>,
    /// The lengths above that come from fallback geometry, not from markers.
    pub assumed: Vec<String>,
}

/// The kinematics of a trial.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// The trial's file.
    pub file: PathBuf,
    /// The low-pass filter applied to every marker before joint centres and angles.
    pub filter: Filter,
    /// Marker frames per second.
    pub rate_hz: f64,
    /// Unit lab vector of progression (horizontal, from the first to the last frame's ASIS
    /// midpoint).
    pub progression: Point3,
    /// Unit lab vector up (from the data: the lab axis nearest the ankle → pelvis direction).
    pub vertical: Point3,
    /// Left leg.
    pub left: SideKinematics,
    /// Right leg.
    pub right: SideKinematics,
    /// Trunk top: the shoulder markers' midpoint (`None` everywhere without shoulder markers).
    pub trunk_top: Vec<Option<Point2>>,
    /// Trunk lean from vertical, forward +, deg (0 with the trunk fallback).
    pub trunk_lean_deg: Vec<Option<f64>>,
    /// Pelvic tilt (the ASIS–PSIS line below horizontal at the front), anterior +, deg.
    pub pelvis_tilt_deg: Vec<Option<f64>>,
    /// Fallbacks used, as sentences.
    pub fallbacks: Vec<String>,
    /// Runs of marker samples too short to filter, left out, as sentences.
    pub gaps: Vec<String>,
    /// Segment lengths.
    pub lengths: MeasuredLengths,
}

/// Dot product.
fn dot(a: Point3, b: Point3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: Point3, b: Point3) -> Point3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add_scaled(a: Point3, b: Point3, s: f64) -> Point3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

fn mid(a: Point3, b: Point3) -> Point3 {
    [
        (a[0] + b[0]) / 2.0,
        (a[1] + b[1]) / 2.0,
        (a[2] + b[2]) / 2.0,
    ]
}

fn norm(a: Point3) -> f64 {
    dot(a, a).sqrt()
}

fn unit(a: Point3) -> Option<Point3> {
    let n = norm(a);
    (n > 1e-9).then(|| a.map(|x| x / n))
}

fn cross(a: Point3, b: Point3) -> Point3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Median of the values (NaN-free by construction); `None` if empty.
fn median(mut values: Vec<f64>) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Some(if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    })
}

/// The filtered and the unfiltered path of every marker the fit uses.
struct Paths {
    raw: Vec<Option<Point3>>,
    smooth: Vec<Option<Point3>>,
}

fn paths(marker: &Marker, low_pass: &LowPass, gaps: &mut Vec<String>, rate_hz: f64) -> Paths {
    let (smooth, short) = low_pass.path(&marker.positions_m);
    for run in short {
        gaps.push(format!(
            "marker {}: {} samples from frame {} ({:.3} s) are too few to filter (at least {}); left out",
            marker.label,
            run.len,
            run.start,
            run.start as f64 / rate_hz,
            low_pass.min_run()
        ));
    }
    Paths {
        raw: marker.positions_m.clone(),
        smooth,
    }
}

/// The markers of one side, filtered.
struct SidePaths {
    asis: Paths,
    psis: Option<Paths>,
    thigh: Option<Paths>,
    /// The lateral knee marker until [`joint_centres`] makes it the knee centre.
    knee: Paths,
    shank: Option<Paths>,
    /// The lateral ankle marker until [`joint_centres`] makes it the ankle centre.
    ankle: Paths,
    heel: Option<Paths>,
    toe: Paths,
    shoulder: Option<Paths>,
}

fn side_paths(m: &SideMarkers, low_pass: &LowPass, gaps: &mut Vec<String>, rate: f64) -> SidePaths {
    let mut p = |marker: &Marker| paths(marker, low_pass, gaps, rate);
    SidePaths {
        asis: p(m.asis),
        psis: m.psis.map(&mut p),
        thigh: m.thigh.map(&mut p),
        knee: p(m.knee),
        shank: m.shank.map(&mut p),
        ankle: p(m.ankle),
        heel: m.heel.map(&mut p),
        toe: p(m.toe),
        shoulder: m.shoulder.map(&mut p),
    }
}

/// The lab's vertical from the data: the signed lab axis nearest the mean direction from the
/// ankle markers up to the ASIS markers; an error if that direction is not within 30° of an axis.
fn lab_vertical(trial: &Trial, left: &SidePaths, right: &SidePaths) -> Result<Point3> {
    let mut sum = [0.0; 3];
    for i in 0..trial.frames() {
        let pts = [
            left.asis.raw[i],
            right.asis.raw[i],
            left.ankle.raw[i],
            right.ankle.raw[i],
        ];
        if let [Some(la), Some(ra), Some(lk), Some(rk)] = pts {
            let d = sub(mid(la, ra), mid(lk, rk));
            sum = add_scaled(sum, d, 1.0);
        }
    }
    let up = unit(sum).ok_or_else(|| {
        Error::invalid(
            &trial.file,
            "markers asis, ankle",
            "no frame with both ASIS and both ankle markers",
            "the lab's vertical is taken from the ankle → pelvis direction",
        )
    })?;
    let axis = (0..3)
        .max_by(|&a, &b| up[a].abs().total_cmp(&up[b].abs()))
        .unwrap_or(2);
    if up[axis].abs() < 30f64.to_radians().cos() {
        return Err(Error::invalid(
            &trial.file,
            "lab vertical",
            format!("ankle → pelvis direction {up:.3?}"),
            "not within 30° of a lab axis: the subject is not upright in the lab frame",
        ));
    }
    let mut v = [0.0; 3];
    v[axis] = up[axis].signum();
    Ok(v)
}

/// The unit horizontal progression vector from the first to the last frame holding both ASIS.
fn progression(trial: &Trial, left: &SidePaths, right: &SidePaths, up: Point3) -> Result<Point3> {
    let centre = |i: usize| Some(mid(left.asis.smooth[i]?, right.asis.smooth[i]?));
    let first = (0..trial.frames()).find_map(centre);
    let last = (0..trial.frames()).rev().find_map(centre);
    let (Some(a), Some(b)) = (first, last) else {
        return Err(Error::invalid(
            &trial.file,
            "markers left.asis, right.asis",
            "no frame with both",
            "the progression is taken from the pelvis path",
        ));
    };
    let d = sub(b, a);
    let horizontal = add_scaled(d, up, -dot(d, up));
    if norm(horizontal) < 0.2 {
        return Err(Error::invalid(
            &trial.file,
            "pelvis path",
            format!("{:.3} m", norm(horizontal)),
            "the pelvis travels less than 0.2 m: not a walking trial, no progression axis",
        ));
    }
    Ok(unit(horizontal).unwrap_or([1.0, 0.0, 0.0]))
}

/// The sagittal plane: forward (the progression) and up (the lab's vertical).
#[derive(Debug, Clone, Copy)]
struct Sagittal {
    forward: Point3,
    up: Point3,
}

impl Sagittal {
    fn project(&self, p: Point3) -> Point2 {
        [dot(p, self.forward), dot(p, self.up)]
    }
    fn path(&self, path: &[Option<Point3>]) -> Vec<Option<Point2>> {
        path.iter().map(|p| p.map(|p| self.project(p))).collect()
    }
}

/// The pelvis: the hip joint centres and the ASIS–PSIS line per frame.
struct Pelvis {
    hip_left: Vec<Option<Point3>>,
    hip_right: Vec<Option<Point3>>,
    /// PSIS midpoint → ASIS midpoint.
    forward: Vec<Option<Point3>>,
    /// Unit vector left ASIS → right ASIS.
    right_axis: Vec<Option<Point3>>,
}

/// Hip joint centres by Harrington et al. (2007, J Biomech 40:595, the regression on pelvis width
/// PW and depth PD), in the pelvis frame (origin the ASIS midpoint; x anterior, y superior, z to the
/// right; mm): x = −0.24 PD − 9.9, y = −0.30 PW − 10.9, z = ±(0.33 PW + 7.3). PW is the inter-ASIS
/// distance, PD the ASIS midpoint to the PSIS midpoint (or the sacral marker), both trial medians.
fn pelvis(frames: usize, left: &SidePaths, right: &SidePaths, sacrum: Option<&Paths>) -> Pelvis {
    let both_psis = left.psis.is_some() && right.psis.is_some();
    let psis_mid = |i: usize| -> Option<Point3> {
        match (&left.psis, &right.psis, sacrum) {
            (Some(l), Some(r), _) if both_psis => Some(mid(l.smooth[i]?, r.smooth[i]?)),
            (_, _, Some(s)) => s.smooth[i],
            _ => None,
        }
    };
    let asis = |i: usize| Some((left.asis.smooth[i]?, right.asis.smooth[i]?));
    let width: Vec<f64> = (0..frames)
        .filter_map(|i| asis(i).map(|(l, r)| norm(sub(r, l))))
        .collect();
    let depth: Vec<f64> = (0..frames)
        .filter_map(|i| Some(norm(sub(mid(asis(i)?.0, asis(i)?.1), psis_mid(i)?))))
        .collect();
    let (pw, pd) = (median(width).unwrap_or(0.0), median(depth).unwrap_or(0.0));
    let (x, y, z) = (-0.24 * pd - 0.0099, -0.30 * pw - 0.0109, 0.33 * pw + 0.0073);
    let mut out = Pelvis {
        hip_left: vec![None; frames],
        hip_right: vec![None; frames],
        forward: vec![None; frames],
        right_axis: vec![None; frames],
    };
    for i in 0..frames {
        let (Some((l, r)), Some(back)) = (asis(i), psis_mid(i)) else {
            continue;
        };
        let origin = mid(l, r);
        let Some(right_axis) = unit(sub(r, l)) else {
            continue;
        };
        let v = sub(origin, back);
        let Some(anterior) = unit(add_scaled(v, right_axis, -dot(v, right_axis))) else {
            continue;
        };
        let superior = cross(right_axis, anterior);
        let centre = |lateral: f64| {
            let p = add_scaled(origin, anterior, x);
            add_scaled(add_scaled(p, superior, y), right_axis, lateral)
        };
        out.hip_left[i] = Some(centre(-z));
        out.hip_right[i] = Some(centre(z));
        out.forward[i] = Some(v);
        out.right_axis[i] = Some(right_axis);
    }
    out
}

/// The joint centre by Davis et al. (1991)'s chord construction (Plug-in-Gait's): in the plane
/// of the proximal centre `proximal`, the wand marker `wand` and the lateral marker `lateral`, on
/// the side away from the wand, `offset` from the lateral marker, with the proximal centre → joint
/// centre line perpendicular to the joint centre → lateral marker line.
fn chord(proximal: Point3, wand: Point3, lateral: Point3, offset: f64) -> Option<Point3> {
    let to_proximal = sub(proximal, lateral);
    let reach = norm(to_proximal);
    if reach <= offset {
        return None;
    }
    let along = unit(to_proximal)?;
    let w = sub(wand, lateral);
    let across = unit(add_scaled(w, along, -dot(w, along)))?;
    let cos_b = offset / reach;
    let sin_b = (1.0 - cos_b * cos_b).sqrt();
    Some(add_scaled(
        add_scaled(lateral, along, offset * cos_b),
        across,
        -offset * sin_b,
    ))
}

/// A wand is taken only if it is lateral: the median angle between the direction from the
/// segment's axis to the wand and the pelvis's lateral axis is below this, deg (a marker on the
/// front of the shank, as `Walk1.c3d`'s `RSHA`, would turn the chord's plane by ~90°).
const WAND_LATERAL_DEG: f64 = 45.0;

/// The median angle (deg) between the direction from the axis proximal → lateral to the wand and
/// the side's lateral direction (`outward` × the pelvis's right axis).
fn wand_angle(
    proximal: &[Option<Point3>],
    wand: &Paths,
    lateral: &Paths,
    right_axis: &[Option<Point3>],
    outward: f64,
) -> Option<f64> {
    let angle = |i: usize| -> Option<f64> {
        let along = unit(sub(proximal[i]?, lateral.smooth[i]?))?;
        let w = sub(wand.smooth[i]?, lateral.smooth[i]?);
        let across = unit(add_scaled(w, along, -dot(w, along)))?;
        let cos = outward * dot(across, right_axis[i]?);
        Some(cos.clamp(-1.0, 1.0).acos().to_degrees())
    };
    median((0..proximal.len()).filter_map(angle).collect())
}

/// Replaces the lateral knee and ankle markers by the knee and ankle centres (Davis 1991 chord,
/// [`chord`]): knee from the hip centre, thigh wand and knee marker at (knee width + marker
/// diameter) / 2; ankle from the knee centre, shank wand and ankle marker likewise. The filtered
/// centres come from the filtered markers; the unfiltered ankle centre is the unfiltered marker
/// moved by the filtered offset. Without a wand the centre is the lateral marker (reported).
fn joint_centres(
    sp: &mut SidePaths,
    pelvis: &Pelvis,
    map: &MarkerMap,
    side: Side,
    fallbacks: &mut Vec<String>,
) {
    let (hip3, outward) = match side {
        Side::Left => (&pelvis.hip_left, -1.0),
        Side::Right => (&pelvis.hip_right, 1.0),
    };
    let w = map.widths;
    let knee_offset = (w.knee_width_m + w.marker_diameter_m) / 2.0;
    let ankle_offset = (w.ankle_width_m + w.marker_diameter_m) / 2.0;
    let centre = |proximal: &[Option<Point3>], wand: Option<&Paths>, lateral: &Paths, offset| {
        let wand = wand.ok_or("no wand marker with data".to_string())?;
        let angle = wand_angle(proximal, wand, lateral, &pelvis.right_axis, outward)
            .ok_or("no frame with the wand and the joint's markers".to_string())?;
        if angle > WAND_LATERAL_DEG {
            return Err(format!(
                "its wand marker lies {angle:.0}° from lateral (median over the trial), not a \
                 lateral wand"
            ));
        }
        let smooth: Vec<Option<Point3>> = (0..lateral.smooth.len())
            .map(|i| chord(proximal[i]?, wand.smooth[i]?, lateral.smooth[i]?, offset))
            .collect();
        let raw = (0..smooth.len())
            .map(|i| {
                let moved = sub(smooth[i]?, lateral.smooth[i]?);
                Some(add_scaled(lateral.raw[i]?, moved, 1.0))
            })
            .collect();
        Ok(Paths { raw, smooth })
    };
    let name = side.name();
    match centre(hip3, sp.thigh.as_ref(), &sp.knee, knee_offset) {
        Ok(knee) => sp.knee = knee,
        Err(why) => fallbacks.push(format!(
            "{name} knee: {why}; the knee centre is the lateral knee marker (its medial offset \
             drops out of the sagittal projection only as far as it is perpendicular to it)"
        )),
    }
    let knee_centre = sp.knee.smooth.clone();
    match centre(&knee_centre, sp.shank.as_ref(), &sp.ankle, ankle_offset) {
        Ok(ankle) => sp.ankle = ankle,
        Err(why) => fallbacks.push(format!(
            "{name} ankle: {why}; the ankle centre is the lateral ankle marker"
        )),
    }
}

/// Angle of a → b from straight down, CCW (thigh, shank), rad.
fn from_down(a: Point2, b: Point2) -> f64 {
    (b[0] - a[0]).atan2(-(b[1] - a[1]))
}

/// Angle of a → b from straight up, CCW (trunk), rad.
fn from_up(a: Point2, b: Point2) -> f64 {
    (-(b[0] - a[0])).atan2(b[1] - a[1])
}

/// Pitch of a → b above the forward horizontal, CCW, rad.
fn pitch(a: Point2, b: Point2) -> f64 {
    (b[1] - a[1]).atan2(b[0] - a[0])
}

/// An angle wrapped to (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// Speed of a sagittal path at frame i (central difference; one-sided at the ends), m/s.
fn speed(path: &[Option<Point2>], i: usize, rate_hz: f64) -> Option<f64> {
    let a = path[i.checked_sub(1).unwrap_or(i)]?;
    let b = path[(i + 1).min(path.len() - 1)]?;
    let frames = (i + 1).min(path.len() - 1) - i.saturating_sub(1);
    (frames > 0).then(|| (b[0] - a[0]).hypot(b[1] - a[1]) * rate_hz / frames as f64)
}

/// The foot of one side: its angle per frame and the heel (marker, or the fallback's point).
struct FootFit {
    foot_angle: Vec<Option<f64>>,
    flat_pitch: f64,
    heel: Vec<Option<Point2>>,
    heel_unfiltered: Vec<Option<Point2>>,
    heel_lab_unfiltered: Vec<Option<Point3>>,
    along_sole_m: Vec<f64>,
    ankle_height_m: Option<f64>,
    heel_behind_m: Option<f64>,
}

/// Frames in which the foot stands flat on the floor: ankle and toe both slower than
/// [`FOOT_FLAT_SPEED`]; the slowest tenth of the frames if there is none (reported).
fn foot_flat_frames(
    ankle: &[Option<Point2>],
    toe: &[Option<Point2>],
    rate_hz: f64,
    side: Side,
    fallbacks: &mut Vec<String>,
) -> Vec<usize> {
    let speeds: Vec<(usize, f64)> = (0..ankle.len())
        .filter_map(|i| Some((i, speed(ankle, i, rate_hz)?.max(speed(toe, i, rate_hz)?))))
        .collect();
    let flat: Vec<usize> = speeds
        .iter()
        .filter(|(_, s)| *s < FOOT_FLAT_SPEED)
        .map(|(i, _)| *i)
        .collect();
    if !flat.is_empty() {
        return flat;
    }
    let mut by_speed = speeds;
    by_speed.sort_by(|a, b| a.1.total_cmp(&b.1));
    let n = (by_speed.len() / 10).max(1).min(by_speed.len());
    fallbacks.push(format!(
        "{} foot: no frame with ankle and toe slower than {FOOT_FLAT_SPEED} m/s; its flat pitch \
         and ankle height are taken over the slowest {n} frames",
        side.name()
    ));
    by_speed[..n].iter().map(|(i, _)| *i).collect()
}

/// Rotates the foot-frame offset (along the sole, up from the sole) by the foot angle θ: the
/// sagittal offset R(θ)·(a, b).
fn rotate(theta: f64, a: f64, b: f64) -> Point2 {
    let (s, c) = theta.sin_cos();
    [c * a - s * b, s * a + c * b]
}

/// Context of one side's fit.
struct FitContext<'a> {
    side: Side,
    sagittal: Sagittal,
    /// Height of the floor (the plates' surface) along the vertical, m; `None` without plates.
    floor_up: Option<f64>,
    map: &'a MarkerMap,
    rate_hz: f64,
}

/// The foot: the foot line (heel → toe marker, or ankle → toe without a heel marker) less its
/// median pitch at foot-flat, so a flat foot reads 0; the measured ankle height, foot length and
/// heel. Without a heel marker the heel is the point on the sole `heel_behind_ankle_per_foot`
/// × (ankle → toe along the sole) behind the ankle and the measured ankle height below it.
fn fit_foot(cx: &FitContext, sp: &SidePaths, fallbacks: &mut Vec<String>) -> FootFit {
    let sag = cx.sagittal;
    let ankle = sag.path(&sp.ankle.smooth);
    let toe = sag.path(&sp.toe.smooth);
    let start = sp.heel.as_ref().map(|h| sag.path(&h.smooth));
    let start = start.as_ref().unwrap_or(&ankle);
    let pitch_at = |i: usize| Some(pitch(start[i]?, toe[i]?));
    let flat = foot_flat_frames(&ankle, &toe, cx.rate_hz, cx.side, fallbacks);
    let flat_pitch = median(flat.iter().filter_map(|&i| pitch_at(i)).collect()).unwrap_or(0.0);
    let foot_angle: Vec<Option<f64>> = (0..ankle.len())
        .map(|i| Some(pitch_at(i)? - flat_pitch))
        .collect();
    let ankle_height_m = median(
        flat.iter()
            .filter_map(|&i| Some(ankle[i]?[1] - cx.floor_up?))
            .collect(),
    );
    let along = |i: usize| -> Option<f64> {
        let (a, t, th) = (ankle[i]?, toe[i]?, foot_angle[i]?);
        Some((t[0] - a[0]) * th.cos() + (t[1] - a[1]) * th.sin())
    };
    let along_sole_m: Vec<f64> = (0..ankle.len()).filter_map(along).collect();
    let mut fit = FootFit {
        foot_angle,
        flat_pitch,
        heel: Vec::new(),
        heel_unfiltered: Vec::new(),
        heel_lab_unfiltered: Vec::new(),
        along_sole_m,
        ankle_height_m,
        heel_behind_m: None,
    };
    match &sp.heel {
        Some(heel) => heel_from_marker(cx, &mut fit, heel, &ankle),
        None => heel_from_foot(cx, &mut fit, sp, fallbacks),
    }
    fit
}

/// The heel marker as the heel; its distance behind the ankle along the sole less a marker
/// radius.
fn heel_from_marker(cx: &FitContext, fit: &mut FootFit, heel: &Paths, ankle: &[Option<Point2>]) {
    fit.heel = cx.sagittal.path(&heel.smooth);
    fit.heel_unfiltered = cx.sagittal.path(&heel.raw);
    fit.heel_lab_unfiltered = heel.raw.clone();
    let radius = cx.map.widths.marker_diameter_m / 2.0;
    let behind = |i: usize| -> Option<f64> {
        let (a, h, th) = (ankle[i]?, fit.heel[i]?, fit.foot_angle[i]?);
        Some((a[0] - h[0]) * th.cos() + (a[1] - h[1]) * th.sin() - radius)
    };
    fit.heel_behind_m = median((0..ankle.len()).filter_map(behind).collect());
}

/// The fallback heel: on the sole, behind the ankle by the map's fraction of the measured foot,
/// at the measured ankle height below it (or the map's fraction where not measured); from the
/// filtered and from the unfiltered ankle and toe markers.
fn heel_from_foot(cx: &FitContext, fit: &mut FootFit, sp: &SidePaths, fallbacks: &mut Vec<String>) {
    let geometry = cx.map.fallback_foot;
    let foot = median(fit.along_sole_m.clone()).unwrap_or(0.0);
    let behind = geometry.heel_behind_ankle_per_foot * foot;
    let height = fit
        .ankle_height_m
        .unwrap_or(geometry.ankle_height_per_foot * foot);
    fit.heel_behind_m = Some(behind);
    let sag = cx.sagittal;
    let heel_at = |ankle: Option<Point3>, toe: Option<Point3>| -> Option<(Point2, Point3)> {
        let (a, t) = (ankle?, toe?);
        let theta = pitch(sag.project(a), sag.project(t)) - fit.flat_pitch;
        let d = rotate(theta, -behind, -height);
        let lab = add_scaled(add_scaled(a, sag.forward, d[0]), sag.up, d[1]);
        Some((sag.project(lab), lab))
    };
    let n = sp.ankle.raw.len();
    fit.heel = (0..n)
        .map(|i| heel_at(sp.ankle.smooth[i], sp.toe.smooth[i]).map(|h| h.0))
        .collect();
    let raw: Vec<Option<(Point2, Point3)>> = (0..n)
        .map(|i| heel_at(sp.ankle.raw[i], sp.toe.raw[i]))
        .collect();
    fit.heel_unfiltered = raw.iter().map(|h| h.map(|h| h.0)).collect();
    fit.heel_lab_unfiltered = raw.iter().map(|h| h.map(|h| h.1)).collect();
    fallbacks.push(format!(
        "{} heel: no heel marker with data; the heel is the point on the sole {:.3} m behind the \
         ankle ({} × the ankle → toe distance along the sole, {:.3} m) and {:.3} m below it ({})",
        cx.side.name(),
        behind,
        geometry.heel_behind_ankle_per_foot,
        foot,
        height,
        if fit.ankle_height_m.is_some() {
            "the measured ankle height at foot-flat"
        } else {
            "the map's ankle_height_per_foot; no foot-flat height measured"
        }
    ));
}

/// Per-frame trunk and pelvis segment angles, rad.
struct TrunkFit {
    /// θ_trunk (−lean).
    trunk: Vec<Option<f64>>,
    /// Pitch of the PSIS → ASIS line.
    pelvis: Vec<Option<f64>>,
    top: Vec<Option<Point2>>,
    lengths_m: Vec<f64>,
}

/// The trunk: hip-centre midpoint → shoulder midpoint (one shoulder where only one has data);
/// without shoulder markers, upright (θ = 0) wherever the hips are known, and said so.
fn fit_trunk(
    sag: Sagittal,
    pelvis: &Pelvis,
    shoulders: [Option<&Paths>; 2],
    fallbacks: &mut Vec<String>,
) -> TrunkFit {
    let n = pelvis.forward.len();
    let hip_mid = |i: usize| Some(mid(pelvis.hip_left[i]?, pelvis.hip_right[i]?));
    let top3 = |i: usize| -> Option<Point3> {
        match shoulders {
            [Some(l), Some(r)] => Some(mid(l.smooth[i]?, r.smooth[i]?)),
            [Some(one), None] | [None, Some(one)] => one.smooth[i],
            [None, None] => None,
        }
    };
    let no_shoulders = shoulders.iter().all(Option::is_none);
    if no_shoulders {
        fallbacks.push(
            "trunk: no shoulder marker with data; the trunk is taken upright (lean 0) at every \
             frame, not from the pelvis (whose ASIS–PSIS line is tilted ~10° by anatomy, not by \
             lean), and its length is not measured"
                .into(),
        );
    }
    let trunk = (0..n)
        .map(|i| {
            let h = hip_mid(i)?;
            if no_shoulders {
                return Some(0.0);
            }
            Some(from_up(sag.project(h), sag.project(top3(i)?)))
        })
        .collect();
    let pelvis_pitch = (0..n)
        .map(|i| {
            let v = sag.project(pelvis.forward[i]?);
            Some(v[1].atan2(v[0]))
        })
        .collect();
    TrunkFit {
        trunk,
        pelvis: pelvis_pitch,
        top: (0..n).map(|i| top3(i).map(|p| sag.project(p))).collect(),
        lengths_m: (0..n)
            .filter_map(|i| Some(norm(sub(top3(i)?, hip_mid(i)?))))
            .collect(),
    }
}

fn deg(a: Option<f64>) -> Option<f64> {
    a.map(|a| wrap(a).to_degrees())
}

/// One leg: points, clinical angles (deg) and the per-frame thigh and shank lengths.
fn fit_side(
    cx: &FitContext,
    sp: &SidePaths,
    hip3: &[Option<Point3>],
    trunk: &TrunkFit,
    labels: [String; 4],
    fallbacks: &mut Vec<String>,
) -> (SideKinematics, FootFit, Vec<f64>, Vec<f64>) {
    let sag = cx.sagittal;
    let foot = fit_foot(cx, sp, fallbacks);
    let (hip, knee, ankle) = (
        sag.path(hip3),
        sag.path(&sp.knee.smooth),
        sag.path(&sp.ankle.smooth),
    );
    let n = hip.len();
    let thigh = |i: usize| Some(from_down(hip[i]?, knee[i]?));
    let shank = |i: usize| Some(from_down(knee[i]?, ankle[i]?));
    let angle = |f: &dyn Fn(usize) -> Option<f64>| (0..n).map(|i| deg(f(i))).collect();
    let thigh_length_m: Vec<Option<f64>> = (0..n)
        .map(|i| Some(norm(sub(sp.knee.smooth[i]?, hip3[i]?))))
        .collect();
    let shank_length_m: Vec<Option<f64>> = (0..n)
        .map(|i| Some(norm(sub(sp.ankle.smooth[i]?, sp.knee.smooth[i]?))))
        .collect();
    let side = SideKinematics {
        hip_deg: angle(&|i| Some(thigh(i)? - trunk.trunk[i]?)),
        hip_to_pelvis_deg: angle(&|i| Some(thigh(i)? - trunk.pelvis[i]?)),
        knee_deg: angle(&|i| Some(thigh(i)? - shank(i)?)),
        ankle_deg: angle(&|i| Some(foot.foot_angle[i]? - shank(i)?)),
        foot_flat_pitch_deg: foot.flat_pitch.to_degrees(),
        toe: sag.path(&sp.toe.smooth),
        heel: foot.heel.clone(),
        heel_unfiltered: foot.heel_unfiltered.clone(),
        heel_lab_unfiltered: foot.heel_lab_unfiltered.clone(),
        hip,
        knee,
        ankle,
        thigh_length_m,
        shank_length_m,
        labels,
    };
    let thigh_m = side.thigh_length_m.iter().flatten().copied().collect();
    let shank_m = side.shank_length_m.iter().flatten().copied().collect();
    (side, foot, thigh_m, shank_m)
}

fn labels(m: &SideMarkers) -> [String; 4] {
    [
        m.knee.label.clone(),
        m.ankle.label.clone(),
        m.heel.map(|h| h.label.clone()).unwrap_or_default(),
        m.toe.label.clone(),
    ]
}

/// The floor's height along `up`: the mean of the plates' corners (plates are flush with the
/// floor); `None` without plates.
fn floor_up(trial: &Trial, up: Point3) -> Option<f64> {
    let corners: Vec<f64> = (trial.plates.iter())
        .flat_map(|p| p.corners_m.iter().map(|c| dot(*c, up)))
        .collect();
    (!corners.is_empty()).then(|| corners.iter().sum::<f64>() / corners.len() as f64)
}

/// The kinematics of a trial: the map's markers found, low-passed at `cutoff_hz` (zero-lag
/// 4th-order Butterworth), hip centres (Harrington 2007), the sagittal projection, clinical
/// angles per frame and the segment lengths. Errors name the trial, the map and the landmark.
pub fn kinematics(trial: &Trial, map: &MarkerMap, cutoff_hz: f64) -> Result<Kinematics> {
    let found: FoundMarkers = map.find(trial)?;
    let rate_hz = trial.marker_rate_hz;
    let low_pass = LowPass::new(cutoff_hz, rate_hz)
        .map_err(|reason| Error::invalid(&trial.file, "filter cutoff_hz", cutoff_hz, reason))?;
    let mut gaps = Vec::new();
    let mut left = side_paths(&found.left, &low_pass, &mut gaps, rate_hz);
    let mut right = side_paths(&found.right, &low_pass, &mut gaps, rate_hz);
    let sacrum = found
        .sacrum
        .map(|m| paths(m, &low_pass, &mut gaps, rate_hz));
    let up = lab_vertical(trial, &left, &right)?;
    let forward = progression(trial, &left, &right, up)?;
    let sagittal = Sagittal { forward, up };
    let pelvis = pelvis(trial.frames(), &left, &right, sacrum.as_ref());
    let mut fallbacks = Vec::new();
    joint_centres(&mut left, &pelvis, map, Side::Left, &mut fallbacks);
    joint_centres(&mut right, &pelvis, map, Side::Right, &mut fallbacks);
    let trunk = fit_trunk(
        sagittal,
        &pelvis,
        [left.shoulder.as_ref(), right.shoulder.as_ref()],
        &mut fallbacks,
    );
    let cx = |side| FitContext {
        side,
        sagittal,
        floor_up: floor_up(trial, up),
        map,
        rate_hz,
    };
    let (l, l_foot, l_thigh, l_shank) = fit_side(
        &cx(Side::Left),
        &left,
        &pelvis.hip_left,
        &trunk,
        labels(&found.left),
        &mut fallbacks,
    );
    let (r, r_foot, r_thigh, r_shank) = fit_side(
        &cx(Side::Right),
        &right,
        &pelvis.hip_right,
        &trunk,
        labels(&found.right),
        &mut fallbacks,
    );
    let lengths = measured_lengths(
        &trunk,
        [l_thigh, r_thigh].concat(),
        [l_shank, r_shank].concat(),
        [&l_foot, &r_foot],
        [!l.labels[2].is_empty(), !r.labels[2].is_empty()],
    );
    Ok(Kinematics {
        file: trial.file.clone(),
        filter: low_pass.filter.clone(),
        rate_hz,
        progression: forward,
        vertical: up,
        left: l,
        right: r,
        trunk_lean_deg: trunk.trunk.iter().map(|t| deg(t.map(|t| -t))).collect(),
        pelvis_tilt_deg: trunk.pelvis.iter().map(|p| deg(p.map(|p| -p))).collect(),
        trunk_top: trunk.top,
        fallbacks,
        gaps,
        lengths,
    })
}

/// The medians of the segment lengths; the heel distance is `assumed` where a side has no heel
/// marker.
fn measured_lengths(
    trunk: &TrunkFit,
    thigh: Vec<f64>,
    shank: Vec<f64>,
    feet: [&FootFit; 2],
    heel_marker: [bool; 2],
) -> MeasuredLengths {
    let mut assumed = Vec::new();
    for (side, has) in [Side::Left, Side::Right].into_iter().zip(heel_marker) {
        if !has {
            assumed.push(format!(
                "heel_behind_ankle_m ({}: the fallback geometry's fraction of the measured foot)",
                side.name()
            ));
        }
    }
    let foot_along_sole_m =
        median([feet[0].along_sole_m.clone(), feet[1].along_sole_m.clone()].concat());
    let ankle_height_m = median(feet.iter().filter_map(|f| f.ankle_height_m).collect());
    let heel_behind_ankle_m = median(feet.iter().filter_map(|f| f.heel_behind_m).collect());
    MeasuredLengths {
        trunk_m: median(trunk.lengths_m.clone()),
        thigh_m: median(thigh),
        shank_m: median(shank),
        ankle_to_ball_m: foot_along_sole_m
            .zip(ankle_height_m)
            .map(|(f, h)| f.hypot(h)),
        foot_along_sole_m,
        ankle_height_m,
        heel_behind_ankle_m,
        assumed,
    }
}

impl Kinematics {
    /// One leg.
    pub fn side(&self, side: Side) -> &SideKinematics {
        match side {
            Side::Left => &self.left,
            Side::Right => &self.right,
        }
    }

    /// Number of marker frames.
    pub fn frames(&self) -> usize {
        self.trunk_lean_deg.len()
    }

    /// The marker frame nearest `time_s` (s from the first stored frame), clamped to the trial.
    pub fn frame_at(&self, time_s: f64) -> usize {
        let last = self.frames().saturating_sub(1);
        let f = (time_s * self.rate_hz).round();
        if f.is_nan() || f <= 0.0 {
            0
        } else {
            (f as usize).min(last)
        }
    }

    /// The last marker frame at or before `time_s`; `None` before the first frame.
    fn frame_at_or_before(&self, time_s: f64) -> Option<usize> {
        // A hair of tolerance so a time computed as k / rate lands on frame k.
        let f = (time_s * self.rate_hz + 1e-9).floor();
        (f.is_finite() && f >= 0.0).then(|| (f as usize).min(self.frames().saturating_sub(1)))
    }

    /// The seven clinical angles (rad) at the frame nearest `time_s`: `front` is the striking leg,
    /// the other the support; hips relative to the model's trunk. The error names the angle, the
    /// frame and what is missing there.
    pub fn posture_at(&self, time_s: f64, front: Side) -> std::result::Result<Posture, String> {
        let i = self.frame_at(time_s);
        let at = |values: &[Option<f64>], what: &str, side: Option<Side>| {
            values[i].map(f64::to_radians).ok_or_else(|| {
                let who = side.map_or(String::new(), |s| format!("{} ", s.name()));
                format!(
                    "{who}{what} missing at frame {i} ({:.3} s): {}",
                    i as f64 / self.rate_hz,
                    self.missing_at(i, side)
                )
            })
        };
        let support = front.other();
        let (f, s) = (self.side(front), self.side(support));
        Ok(Posture {
            trunk_lean: at(&self.trunk_lean_deg, "trunk lean", None)?,
            front_hip: at(&f.hip_deg, "hip angle", Some(front))?,
            front_knee: at(&f.knee_deg, "knee angle", Some(front))?,
            front_ankle: at(&f.ankle_deg, "ankle angle", Some(front))?,
            support_hip: at(&s.hip_deg, "hip angle", Some(support))?,
            support_knee: at(&s.knee_deg, "knee angle", Some(support))?,
            support_ankle: at(&s.ankle_deg, "ankle angle", Some(support))?,
        })
    }

    /// Which points are missing at frame `i` (of one side, or of the trunk).
    fn missing_at(&self, i: usize, side: Option<Side>) -> String {
        let mut missing = Vec::new();
        let sides = side.map_or(vec![Side::Left, Side::Right], |s| vec![s]);
        for s in sides {
            let k = self.side(s);
            let name = s.name();
            let heel = if k.labels[2].is_empty() {
                "heel (fallback)"
            } else {
                &k.labels[2]
            };
            for (label, points) in [
                (format!("{name} hip centre (ASIS/PSIS or sacrum)"), &k.hip),
                (format!("knee marker {}", k.labels[0]), &k.knee),
                (format!("ankle marker {}", k.labels[1]), &k.ankle),
                (format!("heel {heel}"), &k.heel),
                (format!("toe marker {}", k.labels[3]), &k.toe),
            ] {
                if points[i].is_none() {
                    missing.push(label);
                }
            }
        }
        if side.is_none() && self.trunk_top[i].is_none() && !self.trunk_lean_is_fallback() {
            missing.push("shoulder markers".into());
        }
        if missing.is_empty() {
            "a marker sample (gap too short to filter)".into()
        } else {
            format!("no sample of {}", missing.join(", "))
        }
    }

    fn trunk_lean_is_fallback(&self) -> bool {
        self.trunk_top.iter().all(Option::is_none)
    }

    /// The heel's velocity just before contact, [forward, up] m/s, world frame: the default route,
    /// [`Kinematics::heel_velocity_unfiltered_at`].
    pub fn heel_velocity_at(&self, side: Side, time_s: f64) -> Option<[f64; 2]> {
        self.heel_velocity_unfiltered_at(side, time_s)
    }

    /// Route (a): the backward difference of the *unfiltered* heel over the two frames k − 1, k,
    /// k the last frame at or before `time_s`, [forward, up] m/s.
    pub fn heel_velocity_unfiltered_at(&self, side: Side, time_s: f64) -> Option<[f64; 2]> {
        let k = self.frame_at_or_before(time_s)?;
        let heel = &self.side(side).heel_unfiltered;
        let (a, b) = (heel[k.checked_sub(1)?]?, heel[k]?);
        Some([(b[0] - a[0]) * self.rate_hz, (b[1] - a[1]) * self.rate_hz])
    }

    /// Route (b): the central difference of the low-passed heel at frame k (frames k − 1, k + 1),
    /// k the last frame at or before `time_s`, [forward, up] m/s. The filter spreads the contact's
    /// stop over ± its impulse response (≈ 0.1 s at 6 Hz), so this reads slower than route (a).
    pub fn heel_velocity_filtered_at(&self, side: Side, time_s: f64) -> Option<[f64; 2]> {
        let k = self.frame_at_or_before(time_s)?;
        let heel = &self.side(side).heel;
        let (a, b) = (heel[k.checked_sub(1)?]?, *heel.get(k + 1)?);
        let b = b?;
        let h = 2.0 / self.rate_hz;
        Some([(b[0] - a[0]) / h, (b[1] - a[1]) / h])
    }

    /// The unfiltered heel at a marker frame in lab coordinates, m (the marker, or the fallback's
    /// point on the sole), for matching a plate's centre of pressure.
    pub fn heel_lab(&self, side: Side, frame: usize) -> Option<[f64; 3]> {
        *self.side(side).heel_lab_unfiltered.get(frame)?
    }
}
