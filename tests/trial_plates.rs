//! The C3D reader and the plate computation held against physics on the three shipped trials
//! (`gaits/trials/`: two type-2 plates in `gait-raw.c3d` and `gait-pig.c3d`, two type-4
//! plates in `Walk1.c3d`), and bad files turned into errors that name the file.

use std::path::{Path, PathBuf};

use heelstrike::Error;
use heelstrike::trial::{self, PlateKind, PlateSeries, Trial};

const G: f64 = 9.81;
/// The contact threshold of issue 13, N.
const CONTACT_N: f64 = 20.0;

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/trials/")).join(name)
}

fn load(name: &str) -> (Trial, Vec<PlateSeries>) {
    let t = trial::read(&data(name)).unwrap_or_else(|e| panic!("{e}"));
    let s = (0..t.plates.len())
        .map(|i| trial::plate_series(&t, i))
        .collect();
    (t, s)
}

/// The one contact of a plate over the threshold, in seconds.
fn contact(t: &Trial, s: &PlateSeries) -> (usize, usize) {
    let c = s.contacts(CONTACT_N);
    assert_eq!(c.len(), 1, "plate {}: one stance, got {c:?}", s.plate);
    let (a, b) = c[0];
    let stance = t.analog_time_s(b) - t.analog_time_s(a);
    assert!(
        (0.45..1.0).contains(&stance),
        "plate {}: a walking stance lasts 0.45–1 s, got {stance:.3} s",
        s.plate
    );
    (a, b)
}

/// Body weight from two successive stances on two plates: over a stride each foot carries half
/// the weight × the stride time, so W ≈ ∫F_z over one stance / the step time (strike to strike).
fn weights(t: &Trial, s: &[PlateSeries]) -> [f64; 2] {
    let (a0, b0) = contact(t, &s[0]);
    let (a1, b1) = contact(t, &s[1]);
    let step_s = (t.analog_time_s(a1) - t.analog_time_s(a0)).abs();
    let impulse = |s: &PlateSeries, a: usize, b: usize| {
        s.force_n[a..b].iter().map(|f| f[2]).sum::<f64>() / t.analog_rate_hz
    };
    [
        impulse(&s[0], a0, b0) / step_s,
        impulse(&s[1], a1, b1) / step_s,
    ]
}

/// Walk1 stores its event names (LHS, RTO) in `EVENT:CONTEXTS` and leaves `EVENT:LABELS` blank.
fn names(e: &trial::Event, name: &str) -> bool {
    e.label == name || (e.label.is_empty() && e.context == name)
}

fn inside(corners: &[[f64; 3]; 4], p: [f64; 3], margin_m: f64) -> bool {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for c in corners {
        for i in 0..2 {
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    // The shipped plates are rectangles nearly aligned with the lab (rotated at most ~4°).
    (0..2).all(|i| p[i] >= lo[i] - margin_m && p[i] <= hi[i] + margin_m)
}

#[test]
fn the_analog_rate_is_an_integer_multiple_of_the_marker_rate() {
    for name in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, _) = load(name);
        assert!(t.analog_per_frame >= 1, "{name}");
        assert_eq!(
            t.analog_rate_hz,
            t.marker_rate_hz * t.analog_per_frame as f64,
            "{name}"
        );
        assert_eq!(
            t.analog_samples(),
            t.frames() * t.analog_per_frame,
            "{name}"
        );
    }
}

#[test]
fn the_plates_are_read_with_their_types() {
    let kinds = |name| {
        load(name)
            .0
            .plates
            .iter()
            .map(|p| p.kind)
            .collect::<Vec<_>>()
    };
    assert_eq!(kinds("gait-raw.c3d"), [PlateKind::Type2, PlateKind::Type2]);
    assert_eq!(kinds("gait-pig.c3d"), [PlateKind::Type2, PlateKind::Type2]);
    assert_eq!(kinds("Walk1.c3d"), [PlateKind::Type4, PlateKind::Type4]);
    let (walk, _) = load("Walk1.c3d");
    for p in &walk.plates {
        let cal = p.cal_matrix.expect("type 4 has its calibration matrix");
        // A calibration matrix is dominated by its diagonal.
        for (r, row) in cal.iter().enumerate() {
            let off: f64 = (0..6).filter(|&c| c != r).map(|c| row[c].abs()).sum();
            assert!(off < 0.1 * row[r].abs(), "row {r}: {row:?}");
        }
    }
}

#[test]
fn a_stance_carries_the_body_weight_on_either_plate_type() {
    let mut masses = Vec::new();
    for name in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, s) = load(name);
        let w = weights(&t, &s);
        // Left and right stances carry the same weight, to the asymmetry of a normal gait.
        assert!((w[0] - w[1]).abs() < 0.10 * w[0], "{name}: {w:?}");
        let weight = 0.5 * (w[0] + w[1]);
        if let Some(m) = t.body_mass_kg {
            assert!(
                (weight / G - m).abs() < 0.1 * m,
                "{name}: {weight} N vs {m} kg"
            );
        }
        masses.push(weight / G);
        for si in &s {
            // The first peak of walking's vertical force is 1–1.4 body weights.
            let (peak, _) = si.peak_vertical();
            let ratio = peak / weight;
            assert!(
                (1.0..1.4).contains(&ratio),
                "{name} plate {}: {ratio}",
                si.plate
            );
        }
    }
    // Both type-2 files are one trial (before and after processing): the same subject.
    assert!(
        (masses[0] - masses[1]).abs() < 0.02 * masses[0],
        "{masses:?}"
    );
    // Adults: both plate types give a plausible mass, in kg (c3dio's type 4 gives ~1/6 of it).
    for m in &masses {
        assert!((45.0..120.0).contains(m), "{masses:?}");
    }
}

#[test]
fn a_single_stance_carries_a_little_less_than_the_body_weight() {
    // Walk1: the right toe-off event to the right heel strike on plate 1 is the left foot's
    // single stance on plate 0.
    let (t, s) = load("Walk1.c3d");
    let w = weights(&t, &s);
    let weight = 0.5 * (w[0] + w[1]);
    let rto = t
        .events
        .iter()
        .find(|e| names(e, "RTO"))
        .expect("Walk1 has RTO events")
        .time_s;
    let (a1, _) = contact(&t, &s[1]);
    let a = (rto * t.analog_rate_hz).ceil() as usize;
    let mean = s[0].force_n[a..a1].iter().map(|f| f[2]).sum::<f64>() / (a1 - a) as f64;
    // The centre of mass rises after the other foot's toe-off and falls before its heel strike:
    // the vertical momentum drops over the single stance, so its mean force is below the weight,
    // by no more than the dip of the force's valley.
    assert!(mean < weight && mean > 0.85 * weight, "{mean} vs {weight}");
}

#[test]
fn off_contact_a_plate_reads_about_zero() {
    for name in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, s) = load(name);
        for si in &s {
            let (a, b) = contact(&t, si);
            // 50 ms clear of the contact; no baseline (FORCE_PLATFORM:ZERO) is subtracted.
            let guard = (0.05 * t.analog_rate_hz) as usize;
            for (k, f) in si.force_n.iter().enumerate() {
                if k + guard < a || k > b + guard {
                    let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
                    assert!(norm < 15.0, "{name} plate {} sample {k}: {f:?}", si.plate);
                }
            }
        }
    }
}

#[test]
fn the_centre_of_pressure_lies_on_the_plate_while_loaded() {
    for name in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, s) = load(name);
        for si in &s {
            let corners = t.plates[si.plate].corners_m;
            let mut loaded = 0;
            for (f, cop) in si.force_n.iter().zip(&si.cop_m) {
                if f[2] > 100.0 {
                    let p = cop.expect("defined while loaded");
                    assert!(
                        inside(&corners, p, 0.01),
                        "{name} plate {}: {p:?}",
                        si.plate
                    );
                    assert!(p[2].abs() < 1e-6, "on the surface: {p:?}");
                    loaded += 1;
                }
            }
            assert!(loaded > 100, "{name} plate {}", si.plate);
        }
    }
}

#[test]
fn events_fall_within_the_trial_and_foot_strikes_meet_the_plates() {
    for (name, strikes) in [
        ("gait-pig.c3d", ["Foot Strike", "Foot Strike"]),
        ("Walk1.c3d", ["LHS", "RHS"]),
    ] {
        let (t, s) = load(name);
        assert!(!t.events.is_empty(), "{name}");
        for e in &t.events {
            assert!(
                (0.0..=t.duration_s()).contains(&e.time_s),
                "{name}: {e:?} outside 0..{}",
                t.duration_s()
            );
        }
        // Each plate's contact starts within one marker frame of a foot-strike event.
        for (si, label) in s.iter().zip(strikes) {
            let (a, _) = contact(&t, si);
            let start = t.analog_time_s(a);
            let nearest = t
                .events
                .iter()
                .filter(|e| names(e, label))
                .map(|e| (e.time_s - start).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= 1.0 / t.marker_rate_hz,
                "{name} plate {}: {nearest}",
                si.plate
            );
        }
    }
}

#[test]
fn markers_are_in_metres_and_empty_ones_are_found() {
    let (raw, _) = load("gait-raw.c3d");
    for label in ["LHEE", "RHEE", "LSHO", "RSHO"] {
        assert!(raw.marker(label).expect(label).is_empty(), "{label}");
    }
    let (pig, _) = load("gait-pig.c3d");
    for (t, knee) in [(&raw, "RKNE"), (&pig, "RKNE")] {
        let m = t.marker(knee).expect("the knee marker, prefix or not");
        assert!(!m.is_empty());
        for p in m.positions_m.iter().flatten() {
            assert!((0.2..0.8).contains(&p[2]), "a knee is 0.2–0.8 m up: {p:?}");
        }
    }
    assert_eq!(pig.marker("RKNE").unwrap().label, "A22:RKNE");
    // Walk1 labels RKNE twice; the second copy is empty, the first holds the knee.
    let (walk, _) = load("Walk1.c3d");
    assert_eq!(walk.markers.iter().filter(|m| m.label == "RKNE").count(), 2);
    assert!(!walk.marker("RKNE").unwrap().is_empty());
}

#[test]
fn the_clock_starts_at_the_first_stored_frame() {
    for name in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, _) = load(name);
        assert_eq!(t.frame_time_s(0), 0.0);
        assert!((t.duration_s() - t.frames() as f64 / t.marker_rate_hz).abs() < 1e-12);
        assert!(t.first_frame >= 1, "{name}");
    }
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("heelstrike-trial-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn expect_error(file: &Path, what: &str) -> String {
    let Err(e) = trial::read(file) else {
        panic!("{what}: read as a trial");
    };
    let message = e.to_string();
    assert!(
        message.contains(&file.display().to_string()),
        "{what}: the message names the file: {message}"
    );
    assert!(
        matches!(e, Error::Parse { .. } | Error::Invalid { .. }),
        "{what}: {e:?}"
    );
    message
}

/// The byte offset of the data of parameter `name` of group `group` in a C3D file.
fn parameter_data(bytes: &[u8], group: &str, name: &str) -> usize {
    let start = (bytes[0] as usize - 1) * 512 + 4;
    let mut ids = std::collections::HashMap::new();
    let mut at = start;
    loop {
        let len = (bytes[at] as i8).unsigned_abs() as usize;
        let id = bytes[at + 1] as i8;
        assert!(len > 0, "{group}:{name} not found");
        let n = String::from_utf8_lossy(&bytes[at + 2..at + 2 + len]).to_string();
        let next = i16::from_le_bytes([bytes[at + 2 + len], bytes[at + 3 + len]]) as usize;
        if id < 0 {
            ids.insert(-id, n);
        } else if n == name && ids.get(&id).is_some_and(|g| g == group) {
            let ndims = bytes[at + 5 + len] as usize;
            return at + 6 + len + ndims;
        }
        at += 2 + len + next;
    }
}

#[test]
fn bad_files_are_errors_that_name_the_file() {
    let dir = temp_dir("bad");
    let text = dir.join("notes.c3d");
    std::fs::write(
        &text,
        "this is a text file, not motion capture\n".repeat(40),
    )
    .unwrap();
    expect_error(&text, "a text file");

    let whole = std::fs::read(data("gait-raw.c3d")).unwrap();
    let cut = dir.join("truncated.c3d");
    std::fs::write(&cut, &whole[..whole.len() / 2]).unwrap();
    expect_error(&cut, "a truncated file");
    let pig = std::fs::read(data("gait-pig.c3d")).unwrap();
    let cut_pig = dir.join("truncated-pig.c3d");
    std::fs::write(&cut_pig, &pig[..pig.len() * 2 / 3]).unwrap();
    expect_error(&cut_pig, "a truncated file with TRIAL fields");
    let header_only = dir.join("header-only.c3d");
    std::fs::write(&header_only, &whole[..512]).unwrap();
    expect_error(&header_only, "a header alone");

    let mut no_plates = whole.clone();
    let used = parameter_data(&no_plates, "FORCE_PLATFORM", "USED");
    no_plates[used..used + 2].copy_from_slice(&0i16.to_le_bytes());
    let file = dir.join("no-plates.c3d");
    std::fs::write(&file, &no_plates).unwrap();
    let m = expect_error(&file, "no plates");
    assert!(m.contains("no force plates"), "{m}");

    let mut bad_channel = whole.clone();
    let channel = parameter_data(&bad_channel, "FORCE_PLATFORM", "CHANNEL");
    bad_channel[channel..channel + 2].copy_from_slice(&99i16.to_le_bytes());
    let file = dir.join("bad-channel.c3d");
    std::fs::write(&file, &bad_channel).unwrap();
    let m = expect_error(&file, "a channel out of range");
    assert!(m.contains("CHANNEL") && m.contains("99"), "{m}");

    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn events_move_to_the_clock_of_the_first_stored_frame() {
    // The same trial stored as frames 11..=152 of a longer recording: the events, on the file's
    // clock, come 10 frames earlier on the trial's, and nothing else changes.
    let (t, _) = load("gait-pig.c3d");
    let mut bytes = std::fs::read(data("gait-pig.c3d")).unwrap();
    let word = |b: &[u8], i: usize| u16::from_le_bytes([b[2 * i], b[2 * i + 1]]);
    let (first, last) = (word(&bytes, 3), word(&bytes, 4));
    bytes[6..8].copy_from_slice(&(first + 10).to_le_bytes());
    bytes[8..10].copy_from_slice(&(last + 10).to_le_bytes());
    // The file also has TRIAL:ACTUAL_START_FIELD and _END_FIELD (low word first), which rule.
    for name in ["ACTUAL_START_FIELD", "ACTUAL_END_FIELD"] {
        let at = parameter_data(&bytes, "TRIAL", name);
        let low = word(&bytes[at..], 0);
        bytes[at..at + 2].copy_from_slice(&(low + 10).to_le_bytes());
    }
    let dir = temp_dir("clock");
    let file = dir.join("later.c3d");
    std::fs::write(&file, &bytes).unwrap();
    let later = trial::read(&file).unwrap_or_else(|e| panic!("{e}"));
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(later.first_frame, t.first_frame + 10);
    assert_eq!(later.frames(), t.frames());
    let shift = 10.0 / t.marker_rate_hz;
    for (a, b) in t.events.iter().zip(&later.events) {
        assert!((a.time_s - shift - b.time_s).abs() < 1e-9, "{a:?} vs {b:?}");
    }
}
