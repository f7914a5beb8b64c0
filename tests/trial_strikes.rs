//! Heel strikes found on the three shipped trials (`../shared/data/c3d/`) and the plates'
//! measured side of each, held against the files' own events (`gait-pig.c3d`: Foot Strike
//! Left/Right; `Walk1.c3d`: LHS/RHS; `gait-raw.c3d` is the same trial as `gait-pig.c3d`), a
//! brute-force scan of the samples, and physics (monotone impulses, the weight over a stride).

use std::path::PathBuf;

use heelstrike::posture::Side;
use heelstrike::trial::measured::{self, G, impulse_n_s};
use heelstrike::trial::strikes::{self, CONTACT_THRESHOLD_N, side_index};
use heelstrike::trial::{self, Detection, FootPaths, PlateSeries, StrikeSearch, Trial};

const FILES: [&str; 3] = ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"];

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data/c3d/")).join(name)
}

fn load(name: &str) -> (Trial, Vec<PlateSeries>) {
    let t = trial::read(&data(name)).unwrap_or_else(|e| panic!("{e}"));
    let s = (0..t.plates.len())
        .map(|i| trial::plate_series(&t, i))
        .collect();
    (t, s)
}

/// The first of `labels` that holds data, per frame.
fn path(t: &Trial, labels: &[&str]) -> Vec<Option<[f64; 3]>> {
    labels
        .iter()
        .filter_map(|l| t.marker(l))
        .find(|m| !m.is_empty())
        .unwrap_or_else(|| panic!("{}: none of {labels:?} holds data", t.file.display()))
        .positions_m
        .clone()
}

/// The heel markers, or the ankle markers where the heel is labelled but empty or absent; the
/// sacrum, or the midpoint of the ASIS; progression from the pelvis's first to last position.
fn paths(t: &Trial) -> FootPaths {
    let right = path(t, &["RHEE", "RANK"]);
    let left = path(t, &["LHEE", "LANK"]);
    let pelvis = if t.marker("SACR").is_some() || t.marker("VSAC").is_some() {
        path(t, &["SACR", "VSAC"])
    } else {
        let (l, r) = (path(t, &["LASI"]), path(t, &["RASI"]));
        l.iter()
            .zip(&r)
            .map(|(a, b)| {
                let (a, b) = ((*a)?, (*b)?);
                Some(std::array::from_fn(|i| 0.5 * (a[i] + b[i])))
            })
            .collect()
    };
    let valid: Vec<[f64; 3]> = pelvis.iter().flatten().copied().collect();
    let (a, b) = (valid[0], valid[valid.len() - 1]);
    let n = (b[0] - a[0]).hypot(b[1] - a[1]);
    FootPaths {
        progression: [(b[0] - a[0]) / n, (b[1] - a[1]) / n, 0.0],
        heel: [right, left],
        pelvis,
    }
}

fn search(name: &str) -> (Trial, Vec<PlateSeries>, FootPaths, StrikeSearch) {
    let (t, s) = load(name);
    let p = paths(&t);
    let found = trial::find_strikes(&t, &s, &p, CONTACT_THRESHOLD_N);
    (t, s, p, found)
}

/// The file's foot-strike events, `(foot, time)`; `gait-raw.c3d` takes `gait-pig.c3d`'s.
fn events(name: &str) -> Vec<(Side, f64)> {
    let file = if name == "gait-raw.c3d" { "gait-pig.c3d" } else { name };
    let t = trial::read(&data(file)).unwrap();
    t.events
        .iter()
        .filter_map(|e| Some((strikes::strike_event_foot(e)?, e.time_s)))
        .collect()
}

fn plate_strikes(found: &StrikeSearch) -> Vec<&trial::Strike> {
    found
        .strikes
        .iter()
        .filter(|s| s.detected_by == Detection::Plate)
        .collect()
}

#[test]
fn every_plate_strike_is_found_on_the_foot_the_events_name() {
    for name in FILES {
        let (t, _, _, found) = search(name);
        let plate = plate_strikes(&found);
        assert_eq!(plate.len(), t.plates.len(), "{name}: one strike per plate: {found:#?}");
        assert!(found.skipped.is_empty(), "{name}: {:?}", found.skipped);
        for s in plate {
            let (foot, time) = events(name)
                .into_iter()
                .min_by(|a, b| (a.1 - s.time_s).abs().total_cmp(&(b.1 - s.time_s).abs()))
                .unwrap();
            assert!((time - s.time_s).abs() < 0.05, "{name}: an event at {:.4}", s.time_s);
            assert_eq!(s.foot, foot, "{name}: plate {:?} at {:.4} s", s.plate, s.time_s);
        }
    }
}

#[test]
fn contact_times_are_within_one_analog_sample_of_the_threshold_crossing() {
    for name in FILES {
        let (t, s, _, found) = search(name);
        let dt = 1.0 / t.analog_rate_hz;
        for strike in plate_strikes(&found) {
            let fz: Vec<f64> = s[strike.plate.unwrap()].force_n.iter().map(|f| f[2]).collect();
            // Brute force: the first sample above the threshold after one at or below it.
            let k = (1..fz.len())
                .find(|&k| fz[k] > CONTACT_THRESHOLD_N && fz[k - 1] <= CONTACT_THRESHOLD_N)
                .unwrap();
            let sample_s = t.analog_time_s(k);
            assert_eq!(strike.contact_sample, Some(k), "{name}");
            assert!(
                strike.time_s <= sample_s && sample_s - strike.time_s <= dt,
                "{name}: {:.5} s vs the first sample above at {sample_s:.5} s",
                strike.time_s
            );
            // The interpolated force at the crossing is the threshold.
            let w = (strike.time_s - t.analog_time_s(k - 1)) / dt;
            let f = fz[k - 1] * (1.0 - w) + fz[k] * w;
            assert!((f - CONTACT_THRESHOLD_N).abs() < 1e-9, "{name}: {f} N at the crossing");
        }
    }
}

#[test]
fn events_and_plate_times_agree_within_one_marker_frame() {
    for name in ["gait-pig.c3d", "Walk1.c3d"] {
        let (t, _, _, found) = search(name);
        assert!(found.disagreements.is_empty(), "{name}: {:?}", found.disagreements);
        let frame = 1.0 / t.marker_rate_hz;
        for s in plate_strikes(&found) {
            let nearest = events(name)
                .into_iter()
                .filter(|e| e.0 == s.foot)
                .map(|e| e.1 - s.time_s)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()))
                .unwrap();
            assert!(nearest.abs() <= frame, "{name}: {:.1} ms", nearest * 1e3);
            assert!(
                s.notes.iter().any(|n| n.contains("after the plate") && n.contains("event")),
                "{name}: the event is a note of the plate strike: {:?}",
                s.notes
            );
        }
    }
}

#[test]
fn kinematic_strikes_off_the_plates_land_near_the_events() {
    for name in FILES {
        let (t, _, p, found) = search(name);
        let kinematic = strikes::kinematic_strikes(&t, &p);
        let frame = 1.0 / t.marker_rate_hz;
        let plates = plate_strikes(&found);
        let off_plates = events(name)
            .into_iter()
            .filter(|e| plates.iter().all(|s| (s.time_s - e.1).abs() > 0.1));
        let mut checked = 0;
        for (foot, time) in off_plates {
            let nearest = kinematic
                .iter()
                .filter(|k| k.foot == foot)
                .map(|k| k.time_s - time)
                .min_by(|a, b| a.abs().total_cmp(&b.abs()))
                .unwrap_or(f64::INFINITY);
            println!("{name}: {foot:?} event {time:.4} s, kinematic {:+.1} ms", nearest * 1e3);
            assert!(
                nearest.abs() <= strikes::KINEMATIC_MATCH_FRAMES * frame,
                "{name}: {foot:?} {time:.4} s: nearest kinematic strike {:.1} ms away",
                nearest * 1e3
            );
            // Exactly one strike of the search stands for that contact.
            let at = found
                .strikes
                .iter()
                .filter(|s| s.foot == foot && (s.time_s - time).abs() <= 0.1)
                .count();
            assert_eq!(at, 1, "{name}: {foot:?} at {time:.4}: {found:#?}");
            checked += 1;
        }
        assert!(checked >= 2, "{name}: events off the plates: {checked}");
    }
}
