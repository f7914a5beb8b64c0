//! The MCAP log of a measured trial, opening in Foxglove as the walk logs do: JSON messages on
//! JSON-schema channels ([`TrialTopic`]), zstd chunks, log time = the trial's `time_s` in ns.
//!
//! At every marker frame: `/scene` (entities `markers`, spheres in frame `lab`; `body` and
//! `surface`, the fitted 7-link figure and the floor in frame `world`, the sagittal plane as in
//! the walk logs; `plates`, each loaded plate's force as an arrow at its centre of pressure, in
//! `lab`, from the analog sample nearest the frame), `/tf` (`world` placed in `lab`) and `/joints`
//! (clinical angles, deg). At every analog sample: `/plates` (force and centre of pressure of
//! every plate, full rate). At every strike: `/strikes`.
//!
//! [`write_trial_log`] checks the input first (an error names the field and the value), then
//! writes `NAME.mcap.tmp` and renames it to `NAME.mcap` only once finished, as [`super::McapLog`].

use super::foxglove::{
    ArrowPrimitive, Color, FrameTransform, FrameTransforms, Pose, Quaternion, SceneEntity,
    SceneEntityDeletion, SceneUpdate, SpherePrimitive, Vector3,
};
use super::scene::{SceneStyle, StickFigure, SurfaceView, WORLD_FRAME, scene_update};
use super::time::{Timestamp, log_time_ns};
use super::topic::TrialTopic;
use super::writer::{MESSAGE_ENCODING, SCHEMA_ENCODING, ZSTD_LEVEL, temporary_path};
use crate::error::{Error, Result};
use crate::posture::Side;
use crate::scenario::Surface;
use crate::trial::{Detection, Marker, PlateSeries};
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The lab frame of the markers and plates (C3D lab axes, z up).
pub const LAB_FRAME: &str = "lab";
/// Diameter of a marker sphere, m.
pub const MARKER_DIAMETER_M: f64 = 0.02;

/// The sagittal plane in the lab: sagittal (forward, up) = (x, y) is the lab point
/// `origin_m + x·forward + y·ẑ`. Logged as the frame `world` (x forward, z up, as the walk logs'
/// `world`) on `/tf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagittalPlane {
    /// The plane's origin in the lab, m (its z is the floor, sagittal up = 0).
    pub origin_m: [f64; 3],
    /// The progression direction in the lab: its horizontal part (x, y; z is ignored), any
    /// length > 0.
    pub forward: [f64; 3],
}

impl SagittalPlane {
    /// The heading of `forward`, rad, CCW about lab z from lab x.
    pub fn heading_rad(&self) -> f64 {
        self.forward[1].atan2(self.forward[0])
    }

    /// The sagittal (forward, up) coordinates of the lab point `p` (m), projected on the plane.
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let h = self.heading_rad();
        let d = [p[0] - self.origin_m[0], p[1] - self.origin_m[1]];
        [d[0] * h.cos() + d[1] * h.sin(), p[2] - self.origin_m[2]]
    }

    /// The lab point (m) of the sagittal point `s` (m).
    pub fn to_lab(&self, s: [f64; 2]) -> [f64; 3] {
        let h = self.heading_rad();
        [
            self.origin_m[0] + s[0] * h.cos(),
            self.origin_m[1] + s[0] * h.sin(),
            self.origin_m[2] + s[1],
        ]
    }
}

/// The clinical angles of one marker frame, degrees (hip flexion +, knee flexion +, ankle
/// dorsiflexion +, trunk forward lean +; `crate::posture`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrialAngles {
    pub hip_r_deg: f64,
    pub knee_r_deg: f64,
    pub ankle_r_deg: f64,
    pub hip_l_deg: f64,
    pub knee_l_deg: f64,
    pub ankle_l_deg: f64,
    pub trunk_lean_deg: f64,
}

/// One heel strike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrikeEvent {
    /// Time of contact, s from the first stored frame.
    pub time_s: f64,
    pub foot: Side,
    pub detected_by: Detection,
    /// The plate struck (index in the file), `None` off the plates.
    pub plate: Option<usize>,
}

/// Everything a trial log shows; every per-frame vector has one entry per marker frame, every
/// plate one entry per analog sample (sample `k` at `k / analog_rate_hz` s).
#[derive(Debug, Clone)]
pub struct TrialLogInput {
    /// The trial's file, named by error messages.
    pub file: PathBuf,
    /// Time of each marker frame, s from the first stored frame, increasing.
    pub frame_times_s: Vec<f64>,
    /// The markers, lab frame, m (`None` where a marker is missing at a frame).
    pub markers: Vec<Marker>,
    /// Where the sagittal figure stands in the lab.
    pub plane: SagittalPlane,
    /// The fitted 7-link figure per frame, sagittal m; `None` where there is no fit.
    pub figures: Vec<Option<StickFigure>>,
    /// The clinical angles per frame; `None` where there is no fit.
    pub angles: Vec<Option<TrialAngles>>,
    /// Analog sample rate, Hz.
    pub analog_rate_hz: f64,
    /// Each plate's force and centre of pressure at the analog rate (`trial::plate_series`).
    pub plates: Vec<PlateSeries>,
    /// The heel strikes.
    pub strikes: Vec<StrikeEvent>,
}

/// `/joints` of a trial: one key per joint with its clinical angle, as the walk logs' `/joints`
/// (so `/joints.knee_r.angle_deg` plots either), without the rates and torques not measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrialJointsMessage {
    pub hip_r: AngleDeg,
    pub knee_r: AngleDeg,
    pub ankle_r: AngleDeg,
    pub hip_l: AngleDeg,
    pub knee_l: AngleDeg,
    pub ankle_l: AngleDeg,
    /// Trunk forward lean, degrees.
    pub trunk_lean_deg: f64,
}

/// One joint's clinical angle, degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AngleDeg {
    pub angle_deg: f64,
}

/// `/plates`: every plate at one analog sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlatesMessage {
    pub plates: Vec<PlateSample>,
}

/// One plate at one analog sample, lab frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlateSample {
    /// Index of the plate in the file.
    pub plate: usize,
    /// Ground reaction force on the subject, N.
    pub force_n: Vector3,
    /// Centre of pressure, m; `None` (null) while unloaded.
    pub cop_m: Option<Vector3>,
}

/// `/strikes`: one heel strike.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrikeMessage {
    pub time_s: f64,
    /// `left` or `right`.
    pub foot: String,
    pub detected_by: Detection,
    pub plate: Option<usize>,
}

fn invalid(input: &TrialLogInput, field: String, value: String, reason: &str) -> Error {
    Error::Invalid {
        file: input.file.clone(),
        field,
        value,
        reason: reason.into(),
    }
}

fn finite<const N: usize>(v: &[f64; N]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The ten points of a figure, sagittal m: trunk top, hip, then knee, ankle, heel and ball of
/// the right and the left leg.
pub fn figure_points(f: &StickFigure) -> [[f64; 2]; 10] {
    let (r, l) = (&f.right, &f.left);
    [
        f.trunk_top,
        f.hip,
        r.knee,
        r.ankle,
        r.heel,
        r.ball,
        l.knee,
        l.ankle,
        l.heel,
        l.ball,
    ]
}

fn angle_values(a: &TrialAngles) -> [f64; 7] {
    [
        a.hip_r_deg,
        a.knee_r_deg,
        a.ankle_r_deg,
        a.hip_l_deg,
        a.knee_l_deg,
        a.ankle_l_deg,
        a.trunk_lean_deg,
    ]
}

impl TrialLogInput {
    /// Checks lengths, times and values; the error names the field (`markers[LHEE].positions_m[12]`)
    /// and the value.
    pub fn validate(&self) -> Result<()> {
        self.validate_frames()?;
        self.validate_plates()?;
        for (k, s) in self.strikes.iter().enumerate() {
            if !s.time_s.is_finite() || s.time_s < 0.0 {
                let field = format!("strikes[{k}].time_s");
                return Err(invalid(self, field, s.time_s.to_string(), "finite, ≥ 0 s"));
            }
            if let Some(p) = s.plate.filter(|&p| p >= self.plates.len()) {
                let field = format!("strikes[{k}].plate");
                let reason = format!("the input has {} plates", self.plates.len());
                return Err(invalid(self, field, p.to_string(), &reason));
            }
        }
        Ok(())
    }

    fn validate_frames(&self) -> Result<()> {
        let frames = self.frame_times_s.len();
        let mut last = f64::NEG_INFINITY;
        for (i, &t) in self.frame_times_s.iter().enumerate() {
            if !t.is_finite() || t < 0.0 || t <= last {
                let field = format!("frame_times_s[{i}]");
                return Err(invalid(
                    self,
                    field,
                    t.to_string(),
                    "finite, ≥ 0 s, increasing",
                ));
            }
            last = t;
        }
        let length = |field: String, n: usize| -> Result<()> {
            if n == frames {
                return Ok(());
            }
            let reason = format!("one entry per marker frame ({frames})");
            Err(invalid(self, field, format!("{n} entries"), &reason))
        };
        length("figures".into(), self.figures.len())?;
        length("angles".into(), self.angles.len())?;
        for m in &self.markers {
            let field = format!("markers[{}].positions_m", m.label);
            length(field.clone(), m.positions_m.len())?;
            if let Some(i) = m
                .positions_m
                .iter()
                .position(|p| p.is_some_and(|p| !finite(&p)))
            {
                let value = format!("{:?}", m.positions_m[i]);
                return Err(invalid(self, format!("{field}[{i}]"), value, "finite, m"));
            }
        }
        let bad_figure = self.figures.iter().position(|f| {
            f.as_ref()
                .is_some_and(|f| !figure_points(f).iter().all(finite))
        });
        if let Some(i) = bad_figure {
            let value = format!("{:?}", self.figures[i]);
            return Err(invalid(self, format!("figures[{i}]"), value, "finite, m"));
        }
        let bad_angles = self
            .angles
            .iter()
            .position(|a| a.as_ref().is_some_and(|a| !finite(&angle_values(a))));
        if let Some(i) = bad_angles {
            let value = format!("{:?}", self.angles[i]);
            return Err(invalid(self, format!("angles[{i}]"), value, "finite, deg"));
        }
        let plane = &self.plane;
        let horizontal = plane.forward[0].hypot(plane.forward[1]);
        if !finite(&plane.origin_m) || !finite(&plane.forward) || horizontal <= 0.0 {
            let value = format!("{plane:?}");
            return Err(invalid(
                self,
                "plane".into(),
                value,
                "finite, forward horizontal",
            ));
        }
        Ok(())
    }

    fn validate_plates(&self) -> Result<()> {
        if !self.analog_rate_hz.is_finite() || self.analog_rate_hz <= 0.0 {
            let value = self.analog_rate_hz.to_string();
            return Err(invalid(
                self,
                "analog_rate_hz".into(),
                value,
                "finite, > 0 Hz",
            ));
        }
        let samples = self.analog_samples();
        for (k, p) in self.plates.iter().enumerate() {
            for (field, n) in [("force_n", p.force_n.len()), ("cop_m", p.cop_m.len())] {
                if n != samples {
                    let reason = format!("one entry per analog sample ({samples}, plate 0)");
                    let field = format!("plates[{k}].{field}");
                    return Err(invalid(self, field, format!("{n} entries"), &reason));
                }
            }
            if let Some(i) = p.force_n.iter().position(|f| !finite(f)) {
                let field = format!("plates[{k}].force_n[{i}]");
                let value = format!("{:?}", p.force_n[i]);
                return Err(invalid(self, field, value, "finite, N"));
            }
            if let Some(i) = p.cop_m.iter().position(|c| c.is_some_and(|c| !finite(&c))) {
                let field = format!("plates[{k}].cop_m[{i}]");
                let value = format!("{:?}", p.cop_m[i]);
                return Err(invalid(self, field, value, "finite, m"));
            }
        }
        Ok(())
    }

    /// Analog samples per plate (those of the first plate; 0 without plates).
    pub fn analog_samples(&self) -> usize {
        self.plates.first().map_or(0, |p| p.force_n.len())
    }

    /// Time of analog sample `k`, s.
    pub fn analog_time_s(&self, k: usize) -> f64 {
        k as f64 / self.analog_rate_hz
    }
}

fn v3(p: [f64; 3]) -> Vector3 {
    Vector3 {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// The rotation taking +x to the unit vector `d` (the shortest arc).
fn rotation_from_x(d: [f64; 3]) -> Quaternion {
    let w = 1.0 + d[0];
    if w < 1e-9 {
        return Quaternion {
            x: 0.0,
            y: 0.0,
            z: 1.0,
            w: 0.0,
        };
    }
    let n = (w * w + d[2] * d[2] + d[1] * d[1]).sqrt();
    Quaternion {
        x: 0.0,
        y: -d[2] / n,
        z: d[1] / n,
        w: w / n,
    }
}

/// A 3-D arrow of `vector` (m) from `tail` (m), lab frame; `None` if too short to draw.
fn arrow_3d(tail: [f64; 3], vector: [f64; 3], color: Color) -> Option<ArrowPrimitive> {
    let length = (vector[0].powi(2) + vector[1].powi(2) + vector[2].powi(2)).sqrt();
    if length < 1e-6 {
        return None;
    }
    let head_length = (0.25 * length).min(0.05);
    Some(ArrowPrimitive {
        pose: Pose {
            position: v3(tail),
            orientation: rotation_from_x(vector.map(|c| c / length)),
        },
        shaft_length: length - head_length,
        shaft_diameter: 0.012,
        head_length,
        head_diameter: 0.035,
        color,
    })
}

const MARKER: Color = Color::rgb8(20, 20, 20);
const REACTION: Color = Color::rgb8(30, 150, 60);

/// The `/scene` message of frame `i`, at `t_s` (s).
fn frame_scene(input: &TrialLogInput, i: usize, t_s: f64) -> Result<SceneUpdate> {
    let stamp = Timestamp::from_ns(log_time_ns(t_s)?);
    let style = SceneStyle::default();
    let mut update = match &input.figures[i] {
        Some(figure) => {
            let xs = figure_points(figure).map(|p| p[0]);
            let lo = xs.iter().copied().fold(f64::INFINITY, f64::min) - 0.5;
            let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.5;
            let surface = SurfaceView {
                surface: Surface::Ground,
                x_range: [lo, hi],
                belt_position: 0.0,
            };
            let mut update = scene_update(t_s, figure, &surface, &[], &style)?;
            update.entities.retain(|e| e.id != "arrows");
            update
        }
        None => SceneUpdate {
            deletions: ["body", "surface"]
                .map(|id| SceneEntityDeletion {
                    timestamp: stamp,
                    kind: 0,
                    id: id.into(),
                })
                .to_vec(),
            entities: Vec::new(),
        },
    };
    let mut markers = SceneEntity::new(stamp, LAB_FRAME, "markers");
    markers.spheres = input
        .markers
        .iter()
        .filter_map(|m| m.positions_m[i])
        .map(|p| SpherePrimitive {
            pose: Pose {
                position: v3(p),
                orientation: Quaternion::IDENTITY,
            },
            size: v3([MARKER_DIAMETER_M; 3]),
            color: MARKER,
        })
        .collect();
    let mut plates = SceneEntity::new(stamp, LAB_FRAME, "plates");
    let k = (t_s * input.analog_rate_hz).round() as usize;
    plates.arrows = input
        .plates
        .iter()
        .filter(|p| k < p.force_n.len())
        .filter_map(|p| {
            let scaled = p.force_n[k].map(|f| f * style.force_m_per_n);
            arrow_3d(p.cop_m[k]?, scaled, REACTION)
        })
        .collect();
    update.entities.extend([markers, plates]);
    Ok(update)
}

/// The `/tf` message at `t_s`: the sagittal frame `world` in `lab`.
fn plane_transform(plane: &SagittalPlane, t_s: f64) -> Result<FrameTransforms> {
    let half = 0.5 * plane.heading_rad();
    Ok(FrameTransforms {
        transforms: vec![FrameTransform {
            timestamp: Timestamp::from_ns(log_time_ns(t_s)?),
            parent_frame_id: LAB_FRAME.into(),
            child_frame_id: WORLD_FRAME.into(),
            translation: v3(plane.origin_m),
            rotation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: half.sin(),
                w: half.cos(),
            },
        }],
    })
}

fn joints_message(a: &TrialAngles) -> TrialJointsMessage {
    let angle = |angle_deg| AngleDeg { angle_deg };
    TrialJointsMessage {
        hip_r: angle(a.hip_r_deg),
        knee_r: angle(a.knee_r_deg),
        ankle_r: angle(a.ankle_r_deg),
        hip_l: angle(a.hip_l_deg),
        knee_l: angle(a.knee_l_deg),
        ankle_l: angle(a.ankle_l_deg),
        trunk_lean_deg: a.trunk_lean_deg,
    }
}

/// One serialised message waiting to be written.
struct Queued {
    time_ns: u64,
    topic: TrialTopic,
    data: Vec<u8>,
}

fn queue(
    out: &mut Vec<Queued>,
    file: &Path,
    t_s: f64,
    topic: TrialTopic,
    message: &impl Serialize,
) -> Result<()> {
    let data = serde_json::to_vec(message).map_err(|e| failed(file, e))?;
    out.push(Queued {
        time_ns: log_time_ns(t_s)?,
        topic,
        data,
    });
    Ok(())
}

/// Every message of the trial, in time order (at equal times, in the order queued).
fn messages(input: &TrialLogInput, file: &Path) -> Result<Vec<Queued>> {
    let mut out = Vec::new();
    for (i, &t) in input.frame_times_s.iter().enumerate() {
        queue(
            &mut out,
            file,
            t,
            TrialTopic::Tf,
            &plane_transform(&input.plane, t)?,
        )?;
        queue(
            &mut out,
            file,
            t,
            TrialTopic::Scene,
            &frame_scene(input, i, t)?,
        )?;
        if let Some(a) = &input.angles[i] {
            queue(&mut out, file, t, TrialTopic::Joints, &joints_message(a))?;
        }
    }
    for k in 0..input.analog_samples() {
        let plates = input
            .plates
            .iter()
            .map(|p| PlateSample {
                plate: p.plate,
                force_n: v3(p.force_n[k]),
                cop_m: p.cop_m[k].map(v3),
            })
            .collect();
        let t = input.analog_time_s(k);
        queue(
            &mut out,
            file,
            t,
            TrialTopic::Plates,
            &PlatesMessage { plates },
        )?;
    }
    for s in &input.strikes {
        let message = StrikeMessage {
            time_s: s.time_s,
            foot: match s.foot {
                Side::Left => "left".into(),
                Side::Right => "right".into(),
            },
            detected_by: s.detected_by,
            plate: s.plate,
        };
        queue(&mut out, file, s.time_s, TrialTopic::Strikes, &message)?;
    }
    out.sort_by_key(|q| q.time_ns);
    Ok(out)
}

fn failed(file: &Path, e: impl std::fmt::Display) -> Error {
    Error::Log {
        file: file.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Checks `input` and writes its log to `path` (e.g. `out/trial.mcap`; its folder must exist)
/// through `path.tmp`, renamed when finished; returns `path`.
pub fn write_trial_log(input: &TrialLogInput, path: &Path) -> Result<PathBuf> {
    input.validate()?;
    let temporary = temporary_path(path);
    let queued = messages(input, &temporary)?;
    let file = File::create(&temporary).map_err(|source| Error::Write {
        file: temporary.clone(),
        source,
    })?;
    let mut writer = WriteOptions::new()
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL as u32)
        .compression_threads(0)
        .profile("")
        .library(concat!("heelstrike ", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::new(file))
        .map_err(|e| failed(&temporary, e))?;
    let mut channels = BTreeMap::new();
    for topic in TrialTopic::ALL {
        let schema = writer
            .add_schema(topic.schema_name(), SCHEMA_ENCODING, topic.schema())
            .map_err(|e| failed(&temporary, e))?;
        let id = writer
            .add_channel(schema, topic.name(), MESSAGE_ENCODING, &BTreeMap::new())
            .map_err(|e| failed(&temporary, e))?;
        channels.insert(topic.index(), id);
    }
    let mut sequence = [0u32; TrialTopic::ALL.len()];
    for q in &queued {
        let k = q.topic.index();
        let header = MessageHeader {
            channel_id: channels[&k],
            sequence: sequence[k],
            log_time: q.time_ns,
            publish_time: q.time_ns,
        };
        sequence[k] += 1;
        writer
            .write_to_known_channel(&header, &q.data)
            .map_err(|e| failed(&temporary, e))?;
    }
    writer.finish().map_err(|e| failed(&temporary, e))?;
    let out = writer
        .into_inner()
        .into_inner()
        .map_err(|e| failed(&temporary, e.error()))?;
    out.sync_all().map_err(|source| Error::Write {
        file: temporary.clone(),
        source,
    })?;
    std::fs::rename(&temporary, path).map_err(|source| Error::Write {
        file: path.to_path_buf(),
        source,
    })?;
    Ok(path.to_path_buf())
}
