//! A C3D file read into a [`Trial`]: markers in metres, analog channels in their units (ANALOG
//! OFFSET, SCALE and GEN_SCALE applied, as `c3dio` does on parsing), the `FORCE_PLATFORM`
//! parameters in metres and events on the trial's clock.

use std::path::{Path, PathBuf};

use super::params;
use crate::error::{Error, Result};

/// One marker: its label and its position at every stored frame.
#[derive(Debug, Clone)]
pub struct Marker {
    /// The label as stored (a subject prefix such as `A22:` kept).
    pub label: String,
    /// Position in the lab frame, m, one per marker frame; `None` where the file marks the
    /// sample invalid (negative residual) or stores the all-zero point.
    pub positions_m: Vec<Option<[f64; 3]>>,
}

impl Marker {
    /// True if the marker is labelled but holds no valid sample at all.
    pub fn is_empty(&self) -> bool {
        self.positions_m.iter().all(Option::is_none)
    }
}

/// The plate types of the C3D format that this reader computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlateKind {
    /// Type 2: six channels Fx Fy Fz Mx My Mz (N, N·m about the plate's origin, plate frame).
    Type2,
    /// Type 3: eight channels fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4 (Kistler); ORIGIN holds the
    /// sensor offsets a, b and the depth az0.
    Type3,
    /// Type 4: six channels through the 6×6 calibration matrix to Fx Fy Fz Mx My Mz.
    Type4,
}

/// One force plate's parameters.
#[derive(Debug, Clone)]
pub struct Plate {
    /// The plate's type.
    pub kind: PlateKind,
    /// 0-based analog channel indices, in the order of the type (6 or 8).
    pub channels: Vec<usize>,
    /// `FORCE_PLATFORM:ORIGIN`, m, in the plate frame (for type 3: a, b, az0).
    pub origin_m: [f64; 3],
    /// `FORCE_PLATFORM:CORNERS`, m, in the lab frame, in the file's order (corner 1 in the
    /// plate's +x +y quadrant, then −x +y, −x −y, +x −y).
    pub corners_m: [[f64; 3]; 4],
    /// The calibration matrix of a type 4 plate, `cal[row][col]`, row = output (Fx … Mz),
    /// col = channel; `None` for other types.
    pub cal_matrix: Option<[[f64; 6]; 6]>,
    /// Metres per length unit of the moment channels (that of `POINT:UNITS`: N·mm for mm).
    pub moment_scale: f64,
}

/// One event of the file.
#[derive(Debug, Clone)]
pub struct Event {
    /// `EVENT:LABELS` (e.g. `Foot Strike`), trimmed; some files leave it blank and put the
    /// name in the context (`Walk1.c3d`: label empty, context `LHS`).
    pub label: String,
    /// `EVENT:CONTEXTS` (e.g. `Left`), trimmed; empty if the file has none.
    pub context: String,
    /// Seconds from the first stored frame (the file's time less the first frame's).
    pub time_s: f64,
}

/// A trial as read from a C3D file.
#[derive(Debug, Clone)]
pub struct Trial {
    /// The file it was read from.
    pub file: PathBuf,
    /// Marker frames per second.
    pub marker_rate_hz: f64,
    /// Analog samples per second per channel.
    pub analog_rate_hz: f64,
    /// Analog samples per marker frame (the analog rate is this multiple of the marker rate).
    pub analog_per_frame: usize,
    /// The file's number of the first stored frame (1 if the clock starts at the file's start;
    /// `TRIAL:ACTUAL_START_FIELD` where present, else the header's first frame).
    pub first_frame: u64,
    /// Every labelled marker, in the file's order.
    pub markers: Vec<Marker>,
    /// Analog channel labels.
    pub analog_labels: Vec<String>,
    /// Analog channel units (as stored; may be empty strings).
    pub analog_units: Vec<String>,
    /// Analog samples, `analog[channel][sample]`, scaled to the channel's units.
    pub analog: Vec<Vec<f64>>,
    /// Force plates, in the file's order.
    pub plates: Vec<Plate>,
    /// Events, sorted by time.
    pub events: Vec<Event>,
    /// `PROCESSING:Bodymass`, kg, where the file has it.
    pub body_mass_kg: Option<f64>,
}

impl Trial {
    /// Number of marker frames.
    pub fn frames(&self) -> usize {
        self.markers.first().map_or(0, |m| m.positions_m.len())
    }

    /// Number of analog samples per channel.
    pub fn analog_samples(&self) -> usize {
        self.analog.first().map_or(0, Vec::len)
    }

    /// Time of marker frame `i`, s.
    pub fn frame_time_s(&self, i: usize) -> f64 {
        i as f64 / self.marker_rate_hz
    }

    /// Time of analog sample `k`, s.
    pub fn analog_time_s(&self, k: usize) -> f64 {
        k as f64 / self.analog_rate_hz
    }

    /// Duration from the first stored frame to the end of the last, s.
    pub fn duration_s(&self) -> f64 {
        self.frames() as f64 / self.marker_rate_hz
    }

    /// The marker whose label is `label` or ends in `:label` (a subject prefix); where a label
    /// is stored twice (`Walk1.c3d` has an empty second `RKNE`), the first that holds data.
    pub fn marker(&self, label: &str) -> Option<&Marker> {
        let mut matching = self.markers.iter().filter(|m| {
            m.label == label
                || m.label
                    .rsplit_once(':')
                    .is_some_and(|(_, bare)| bare == label)
        });
        let first = matching.next()?;
        if first.is_empty() {
            Some(matching.find(|m| !m.is_empty()).unwrap_or(first))
        } else {
            Some(first)
        }
    }
}

fn parse(file: &Path, message: impl Into<String>) -> Error {
    Error::Parse {
        file: file.to_path_buf(),
        message: message.into(),
    }
}

/// Metres per unit of `POINT:UNITS`.
fn length_scale(units: &str) -> Option<f64> {
    match units.trim().to_lowercase().as_str() {
        "mm" => Some(1e-3),
        "cm" => Some(1e-2),
        "m" => Some(1.0),
        _ => None,
    }
}

/// Reads a C3D file: markers, analog channels, force plates and events, on the clock of the first
/// stored frame. Errors ([`Error::Read`], [`Error::Parse`], [`Error::Invalid`]) name the file and
/// what is wrong: not a C3D, cut short, no force plates, a plate's channel out of range.
pub fn read(file: &Path) -> Result<Trial> {
    // A shipped trial's path reads as built in where the file is absent (`crate::builtin`).
    let (bytes, _) = crate::builtin::read_bytes(file)?;
    if bytes.len() < 512 || bytes[1] != 0x50 {
        return Err(parse(
            file,
            "not a C3D file (no C3D header: byte 2 is not 0x50)",
        ));
    }
    let raw = params::read(&bytes)
        .ok_or_else(|| parse(file, "C3D parameter section is missing or cut short"))?;
    let c3d = c3dio::C3d::from_bytes(&bytes).map_err(|e| match e {
        c3dio::C3dParseError::InsufficientBlocks(part) => parse(
            file,
            format!(
                "the file is cut short: its {part} section is incomplete ({} bytes)",
                bytes.len()
            ),
        ),
        e => parse(file, format!("not a readable C3D file: {e:?}")),
    })?;

    let marker_rate_hz = c3d.points.frame_rate as f64;
    let analog_rate_hz = c3d.analog.rate as f64;
    if !marker_rate_hz.is_finite() || marker_rate_hz <= 0.0 {
        return Err(Error::invalid(
            file,
            "POINT:RATE",
            marker_rate_hz,
            "must be > 0",
        ));
    }
    let analog_per_frame = c3d.analog.samples_per_channel_per_frame as usize;
    let (first, frames) = stored_frames(file, &c3d, &raw)?;
    let units: String = c3d.points.units.iter().collect();
    let scale = length_scale(&units)
        .ok_or_else(|| Error::invalid(file, "POINT:UNITS", units.trim(), "expected mm, cm or m"))?;
    let markers = read_markers(&c3d, frames, scale);
    let analog = read_analog(file, &c3d, frames, analog_per_frame)?;
    let plates = read_plates(file, &c3d, &raw, scale, analog.len())?;
    let first_frame = first as u64;
    let events = read_events(&raw, marker_rate_hz, first_frame);
    let body_mass_kg = params::numbers(&raw, "PROCESSING:BODYMASS")
        .and_then(|v| v.first().copied())
        .filter(|m| *m > 0.0);

    Ok(Trial {
        file: file.to_path_buf(),
        marker_rate_hz,
        analog_rate_hz,
        analog_per_frame,
        first_frame,
        markers,
        analog_labels: c3d.analog.labels.clone(),
        analog_units: c3d.analog.units.clone(),
        analog,
        plates,
        events,
        body_mass_kg,
    })
}

/// The first stored frame and the number of frames, checked against the data: from
/// `TRIAL:ACTUAL_START_FIELD` / `_END_FIELD` where present (they hold frame numbers past 65535),
/// else the header's.
fn stored_frames(
    file: &Path,
    c3d: &c3dio::C3d,
    raw: &params::Parameters,
) -> Result<(usize, usize)> {
    let frames = c3d.points.rows();
    let first = first_frame(raw, c3d.points.first_frame as u64) as usize;
    let last = params::numbers(raw, "TRIAL:ACTUAL_END_FIELD")
        .and_then(frame_words)
        .unwrap_or(c3d.points.last_frame as u64) as usize;
    let stored = if last >= first {
        last - first + 1
    } else {
        frames
    };
    if frames != stored {
        return Err(parse(
            file,
            format!(
                "{frames} frames of data where the header declares {stored} (frames {first}..={last}): the data section is cut short"
            ),
        ));
    }
    Ok((first, frames))
}

/// Every labelled marker, positions in m (`None` where the residual is negative or the point is
/// all zeros: no data).
fn read_markers(c3d: &c3dio::C3d, frames: usize, scale: f64) -> Vec<Marker> {
    (0..c3d.points.cols())
        .map(|j| Marker {
            label: c3d.points.labels.get(j).cloned().unwrap_or_default(),
            positions_m: (0..frames)
                .map(|i| {
                    let p = &c3d.points[i][j];
                    let valid = p.residual >= 0.0 && p.point.iter().any(|&x| x != 0.0);
                    valid.then(|| p.point.map(|x| x as f64 * scale))
                })
                .collect(),
        })
        .collect()
}

/// The analog channels (`[channel][sample]`, scaled as the file says), checked to hold
/// `analog_per_frame` samples for every frame.
fn read_analog(
    file: &Path,
    c3d: &c3dio::C3d,
    frames: usize,
    analog_per_frame: usize,
) -> Result<Vec<Vec<f64>>> {
    let analog: Vec<Vec<f64>> = (0..c3d.analog.cols())
        .map(|c| (0..c3d.analog.rows()).map(|k| c3d.analog[k][c]).collect())
        .collect();
    let samples = analog.first().map_or(0, Vec::len);
    if samples != frames * analog_per_frame {
        return Err(parse(
            file,
            format!(
                "{samples} analog samples per channel for {frames} frames × {analog_per_frame}: the data section is cut short"
            ),
        ));
    }
    Ok(analog)
}

/// `TRIAL:ACTUAL_START_FIELD` (two 16-bit words, low first) where present, else the header's.
fn first_frame(raw: &params::Parameters, header: u64) -> u64 {
    params::numbers(raw, "TRIAL:ACTUAL_START_FIELD")
        .and_then(frame_words)
        .unwrap_or(header)
}

/// A frame number stored as two 16-bit words, low first; `None` if absent or 0.
fn frame_words(words: &[f64]) -> Option<u64> {
    let word = |x: f64| (x as i64 as u16) as u64;
    match words {
        [low, high, ..] => Some(word(*low) + (word(*high) << 16)).filter(|&f| f > 0),
        _ => None,
    }
}

/// Events from `EVENT:TIMES` (minutes, seconds pairs on the file's clock, in which frame `f` is at
/// `(f − 1) / rate`), converted to seconds from the first stored frame.
fn read_events(raw: &params::Parameters, rate_hz: f64, first_frame: u64) -> Vec<Event> {
    let used = params::numbers(raw, "EVENT:USED")
        .and_then(|v| v.first().copied())
        .unwrap_or(0.0)
        .max(0.0) as usize;
    let times = params::numbers(raw, "EVENT:TIMES").unwrap_or(&[]);
    let labels = params::strings(raw, "EVENT:LABELS");
    let contexts = params::strings(raw, "EVENT:CONTEXTS");
    let start_s = (first_frame.max(1) - 1) as f64 / rate_hz;
    let mut events: Vec<Event> = (0..used.min(times.len() / 2))
        .map(|i| Event {
            label: labels.get(i).cloned().unwrap_or_default(),
            context: contexts.get(i).cloned().unwrap_or_default(),
            time_s: times[2 * i] * 60.0 + times[2 * i + 1] - start_s,
        })
        .collect();
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    events
}

fn read_plates(
    file: &Path,
    c3d: &c3dio::C3d,
    raw: &params::Parameters,
    scale: f64,
    channels: usize,
) -> Result<Vec<Plate>> {
    let fps = &c3d.forces.force_platforms;
    if fps.is_empty() {
        return Err(parse(
            file,
            "no force plates (FORCE_PLATFORM:USED is 0 or absent)",
        ));
    }
    let cal = params::numbers(raw, "FORCE_PLATFORM:CAL_MATRIX").unwrap_or(&[]);
    let mut type4_seen = 0;
    let mut plates = Vec::with_capacity(fps.len());
    for (p, fp) in fps.iter().enumerate() {
        let (kind, n) = match fp.plate_type {
            c3dio::forces::ForcePlatformType::Type2 => (PlateKind::Type2, 6),
            c3dio::forces::ForcePlatformType::Type3 => (PlateKind::Type3, 8),
            c3dio::forces::ForcePlatformType::Type4 => (PlateKind::Type4, 6),
            c3dio::forces::ForcePlatformType::Type1 => {
                return Err(Error::invalid(
                    file,
                    format!("FORCE_PLATFORM:TYPE[{}]", p + 1),
                    1,
                    "type 1 plates (force and COP channels) are not supported",
                ));
            }
        };
        let chans = plate_channels(file, &fp.channels, p, n, channels)?;
        let cal_matrix = if kind == PlateKind::Type4 {
            type4_seen += 1;
            Some(calibration_matrix(file, cal, type4_seen - 1, p)?)
        } else {
            None
        };
        let origin = fp.origin.map(|x| x as f64 * scale);
        let mut corners_m = [[0.0; 3]; 4];
        for (i, c) in corners_m.iter_mut().enumerate() {
            *c = fp.corners[i].map(|x| x as f64 * scale);
        }
        let moment_scale = moment_scale(kind, scale);
        plates.push(Plate {
            kind,
            moment_scale,
            channels: chans,
            origin_m: origin,
            corners_m,
            cal_matrix,
        });
    }
    Ok(plates)
}

/// Plate `p`'s first `n` analog channels, 0-based, each checked to exist.
fn plate_channels(
    file: &Path,
    listed: &[u8],
    p: usize,
    n: usize,
    channels: usize,
) -> Result<Vec<usize>> {
    let mut chans = Vec::with_capacity(n);
    for (k, &ch) in listed.iter().take(n).enumerate() {
        if ch == 0 || ch as usize > channels {
            return Err(Error::invalid(
                file,
                format!("FORCE_PLATFORM:CHANNEL[{}][{}]", k + 1, p + 1),
                ch,
                format!("the file has analog channels 1..={channels}"),
            ));
        }
        chans.push(ch as usize - 1);
    }
    Ok(chans)
}

/// The 6×6 calibration matrix of the `index`-th type-4 plate (plate `p`): the file's (6, 6, n)
/// array, first index fastest, cal[row][col] = data[col·6 + row]; only the type-4 plates'
/// matrices are stored, in order.
fn calibration_matrix(file: &Path, cal: &[f64], index: usize, p: usize) -> Result<[[f64; 6]; 6]> {
    let base = index * 36;
    if cal.len() < base + 36 {
        return Err(Error::invalid(
            file,
            "FORCE_PLATFORM:CAL_MATRIX",
            format!("{} values", cal.len()),
            format!("plate {} is of type 4 and needs a 6×6 matrix", p + 1),
        ));
    }
    let mut m = [[0.0; 6]; 6];
    for (r, row) in m.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = cal[base + c * 6 + r];
        }
    }
    Ok(m)
}

/// Metres per length unit of a plate's moment channels (see [`Plate::moment_scale`]): the
/// length unit of `POINT:UNITS`, in which ORIGIN and CORNERS are given too. `ANALOG:UNITS` is not
/// trusted for it: `gait-raw.c3d` labels its moment channels `Nm` and stores N·mm.
fn moment_scale(kind: PlateKind, point_scale: f64) -> f64 {
    match kind {
        PlateKind::Type3 => 1.0, // eight force channels; the moments come from ORIGIN, already in m
        PlateKind::Type2 | PlateKind::Type4 => point_scale,
    }
}
