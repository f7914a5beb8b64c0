//! Heel strikes found on the three shipped trials (`gaits/trials/`) and the plates'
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
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/trials/")).join(name)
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
    let file = if name == "gait-raw.c3d" {
        "gait-pig.c3d"
    } else {
        name
    };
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
        assert_eq!(
            plate.len(),
            t.plates.len(),
            "{name}: one strike per plate: {found:#?}"
        );
        assert!(found.skipped.is_empty(), "{name}: {:?}", found.skipped);
        for s in plate {
            let (foot, time) = events(name)
                .into_iter()
                .min_by(|a, b| (a.1 - s.time_s).abs().total_cmp(&(b.1 - s.time_s).abs()))
                .unwrap();
            assert!(
                (time - s.time_s).abs() < 0.05,
                "{name}: an event at {:.4}",
                s.time_s
            );
            assert_eq!(
                s.foot, foot,
                "{name}: plate {:?} at {:.4} s",
                s.plate, s.time_s
            );
        }
    }
}

#[test]
fn contact_times_are_within_one_analog_sample_of_the_threshold_crossing() {
    for name in FILES {
        let (t, s, _, found) = search(name);
        let dt = 1.0 / t.analog_rate_hz;
        for strike in plate_strikes(&found) {
            let fz: Vec<f64> = s[strike.plate.unwrap()]
                .force_n
                .iter()
                .map(|f| f[2])
                .collect();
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
            assert!(
                (f - CONTACT_THRESHOLD_N).abs() < 1e-9,
                "{name}: {f} N at the crossing"
            );
        }
    }
}

#[test]
fn events_and_plate_times_agree_within_one_marker_frame() {
    for name in ["gait-pig.c3d", "Walk1.c3d"] {
        let (t, _, _, found) = search(name);
        assert!(
            found.disagreements.is_empty(),
            "{name}: {:?}",
            found.disagreements
        );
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
                s.notes
                    .iter()
                    .any(|n| n.contains("after the plate") && n.contains("event")),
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
            println!(
                "{name}: {foot:?} event {time:.4} s, kinematic {:+.1} ms",
                nearest * 1e3
            );
            assert!(
                nearest.abs() <= 2.0 * frame,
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

/// The body weight from the plates (N), checked by its own test below.
fn weight(name: &str, t: &Trial, s: &[PlateSeries], found: &StrikeSearch) -> f64 {
    let (mass, how) = measured::body_mass_from_plates(t, s, found)
        .unwrap_or_else(|| panic!("{name}: no mass from the plates"));
    println!("{name}: {how}");
    mass * G
}

#[test]
fn windowed_impulses_grow_with_the_window_and_match_the_force() {
    for name in FILES {
        let (t, s, p, found) = search(name);
        let w = weight(name, &t, &s, &found);
        for strike in plate_strikes(&found) {
            let series = &s[strike.plate.unwrap()];
            let m = measured::measure(series, &t, strike.time_s, p.progression, w)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let up: Vec<f64> = trial::WINDOWS_MS
                .iter()
                .map(|w| m.impulse_n_s[&format!("{w}ms")][1])
                .collect();
            assert!(up.windows(2).all(|p| p[1] > p[0]), "{name}: {up:?}");
            // The force rises through the first millisecond: its 1 ms impulse lies between the
            // force at contact and the force 1 ms later, × 1 ms.
            let f = |dt: f64| {
                let x = (strike.time_s + dt) * t.analog_rate_hz;
                let k = x.floor() as usize;
                let fz = &series.force_n;
                fz[k][2] + (fz[k + 1][2] - fz[k][2]) * (x - k as f64)
            };
            let (lo, hi) = (f(0.0) * 1e-3, f(1e-3) * 1e-3);
            assert!(
                lo <= up[0] && up[0] <= hi,
                "{name}: {lo} ≤ {} ≤ {hi}",
                up[0]
            );
            // A second route to the 50 ms impulse: the samples inside the window by the
            // rectangle rule, plus the partial intervals at each end at the nearest sample's
            // force; they differ by less than one sample interval of the largest force.
            let dt = 1.0 / t.analog_rate_hz;
            let (a, b) = (strike.time_s, strike.time_s + 0.05);
            let (ka, kb) = ((a / dt).ceil() as usize, (b / dt).floor() as usize);
            let fz = |k: usize| series.force_n[k][2];
            let inside: f64 = (ka..kb).map(|k| fz(k) * dt).sum();
            let route = inside + fz(ka) * (ka as f64 * dt - a) + fz(kb) * (b - kb as f64 * dt);
            assert!(
                (route - up[4]).abs() < fz(kb) * dt,
                "{name}: {route} vs {} N·s",
                up[4]
            );
            // Additivity: [0, 20] + [20, 50] ms = [0, 50] ms.
            let part = |a: f64, b: f64| {
                impulse_n_s(series, &t, strike.time_s + a, strike.time_s + b).unwrap()[2]
            };
            let sum = part(0.0, 0.02) + part(0.02, 0.05);
            assert!(
                (sum - up[4]).abs() < 1e-9 * up[4],
                "{name}: {sum} vs {}",
                up[4]
            );
        }
    }
}

#[test]
fn a_whole_stance_integrates_like_the_sample_sum() {
    for name in FILES {
        let (t, s, _, found) = search(name);
        for strike in plate_strikes(&found) {
            let series = &s[strike.plate.unwrap()];
            let (start, end_s) = measured::contact_span(series, &t, strike.time_s).unwrap();
            let trapezoid = impulse_n_s(series, &t, strike.time_s, end_s).unwrap()[2];
            let end = (end_s * t.analog_rate_hz).ceil() as usize;
            let rectangles: f64 =
                series.force_n[start..end].iter().map(|f| f[2]).sum::<f64>() / t.analog_rate_hz;
            // The two rules differ by about half a sample at each end (threshold-level forces).
            let tolerance = 2.0 * CONTACT_THRESHOLD_N / t.analog_rate_hz;
            assert!(
                (trapezoid - rectangles).abs() <= tolerance,
                "{name}: {trapezoid} vs {rectangles} N·s"
            );
        }
    }
}

#[test]
fn the_weight_over_a_stride_is_the_mean_of_the_two_plates_per_step() {
    for name in FILES {
        let (t, s, _, found) = search(name);
        let w = weight(name, &t, &s, &found);
        let plates = plate_strikes(&found);
        let (a, b) = (plates[0], plates[1]);
        let step = b.time_s - a.time_s;
        let per_plate: Vec<f64> = [a, b]
            .iter()
            .map(|st| {
                let series = &s[st.plate.unwrap()];
                let (_, end_s) = measured::contact_span(series, &t, st.time_s).unwrap();
                impulse_n_s(series, &t, st.time_s, end_s).unwrap()[2] / step
            })
            .collect();
        // Two routes: the stride time from the next strike vs twice the step (equal steps).
        let equal_steps = 0.5 * (per_plate[0] + per_plate[1]);
        assert!(
            (w / equal_steps - 1.0).abs() < 0.05,
            "{name}: {w} vs {equal_steps} N"
        );
        assert!((45.0..120.0).contains(&(w / G)), "{name}: {} kg", w / G);
        // The heaviest loading in walking is 1.0–1.4 body weights.
        let peak = s.iter().map(|x| x.peak_vertical().0).fold(0.0, f64::max);
        assert!(
            (1.0..1.4).contains(&(peak / w)),
            "{name}: peak {} weights",
            peak / w
        );
    }
}

#[test]
fn the_loading_rate_is_the_slope_to_the_first_peak() {
    for name in FILES {
        let (t, s, p, found) = search(name);
        let w = weight(name, &t, &s, &found);
        for strike in plate_strikes(&found) {
            let series = &s[strike.plate.unwrap()];
            let m = measured::measure(series, &t, strike.time_s, p.progression, w).unwrap();
            if let Some(peak) = m.transient_peak_n {
                assert_eq!(Some(m.first_peak_time_s), m.transient_time_s, "{name}");
                assert_eq!(peak, m.first_peak_n, "{name}");
            }
            // The first peak is a local maximum reached after contact, and no later than the
            // largest force of the stance.
            let k = (m.first_peak_time_s * t.analog_rate_hz).round() as usize;
            let fz = |k: usize| series.force_n[k][2];
            assert!(fz(k) >= fz(k - 1) && fz(k) > fz(k + 1), "{name}");
            assert!(m.first_peak_time_s > strike.time_s, "{name}");
            // The mean slope is below the steepest sample-to-sample rise on the way up.
            let start = strike.contact_sample.unwrap();
            let steepest = (start..k)
                .map(|j| (fz(j + 1) - fz(j)) * t.analog_rate_hz / w)
                .fold(0.0, f64::max);
            assert!(
                m.loading_rate_bw_per_s > 0.0 && m.loading_rate_bw_per_s <= steepest,
                "{name}: {} vs steepest {steepest} BW/s",
                m.loading_rate_bw_per_s
            );
        }
    }
}

/// Plate `index`'s channels multiplied by `factor` (0 unloads the plate).
fn scale_plate(t: &mut Trial, index: usize, factor: f64) {
    for c in t.plates[index].channels.clone() {
        t.analog[c].iter_mut().for_each(|x| *x *= factor);
    }
}

#[test]
fn zeroed_plates_give_no_plate_strikes_and_say_so() {
    for name in FILES {
        let (mut t, _) = load(name);
        for i in 0..t.plates.len() {
            scale_plate(&mut t, i, 0.0);
        }
        let s: Vec<PlateSeries> = (0..t.plates.len())
            .map(|i| trial::plate_series(&t, i))
            .collect();
        let found = trial::find_strikes(&t, &s, &paths(&t), CONTACT_THRESHOLD_N);
        assert!(plate_strikes(&found).is_empty(), "{name}");
        assert_eq!(
            found.skipped.len(),
            t.plates.len(),
            "{name}: {:?}",
            found.skipped
        );
        assert!(
            found.skipped.iter().all(|r| r.contains("no contact")),
            "{name}"
        );
        // The strikes remain, from the events and the heel paths.
        assert!(found.strikes.len() >= 4, "{name}: {found:#?}");
        assert!(
            measured::body_mass_from_plates(&t, &s, &found).is_none(),
            "{name}"
        );
    }
}

#[test]
fn a_plate_loaded_from_the_start_or_a_spike_is_skipped_with_the_reason() {
    let (mut t, s) = load("gait-pig.c3d");
    let start = s[0].contacts(CONTACT_THRESHOLD_N)[0].0;
    // Plate 1 starts mid-stance; plate 2 keeps only the first 30 ms of its contact.
    for c in t.plates[0].channels.clone() {
        let baseline = t.analog[c][0];
        let channel = &mut t.analog[c];
        channel.drain(..start + 40);
        channel.resize(channel.len() + start + 40, baseline);
    }
    let (a, _) = s[1].contacts(CONTACT_THRESHOLD_N)[0];
    let spike_end = a + (0.03 * t.analog_rate_hz) as usize;
    for c in t.plates[1].channels.clone() {
        let baseline = t.analog[c][0];
        t.analog[c][spike_end..]
            .iter_mut()
            .for_each(|x| *x = baseline);
    }
    let s: Vec<PlateSeries> = (0..2).map(|i| trial::plate_series(&t, i)).collect();
    let found = trial::find_strikes(&t, &s, &paths(&t), CONTACT_THRESHOLD_N);
    assert!(plate_strikes(&found).is_empty(), "{found:#?}");
    let skipped = &found.skipped;
    assert_eq!(skipped.len(), 2, "{skipped:?}");
    assert!(
        skipped[0].contains("plate 1") && skipped[0].contains("first sample"),
        "{skipped:?}"
    );
    assert!(
        skipped[1].contains("plate 2") && skipped[1].contains("spike"),
        "{skipped:?}"
    );
}

#[test]
fn a_window_past_the_data_or_the_contact_is_an_error_naming_it() {
    let (t, s, p, found) = search("gait-pig.c3d");
    let strike = plate_strikes(&found)[0];
    let mut short = s[strike.plate.unwrap()].clone();
    let keep = strike.contact_sample.unwrap() + (0.03 * t.analog_rate_hz) as usize;
    short.force_n.truncate(keep);
    let e = measured::measure(&short, &t, strike.time_s, p.progression, 600.0).unwrap_err();
    assert!(e.contains("50ms") && e.contains("plate 1"), "{e}");
    // A contact that ends 6–9 ms after it starts: the 5 ms window fits, the 10 ms does not.
    let mut brief = s[strike.plate.unwrap()].clone();
    let end = strike.contact_sample.unwrap() + (0.008 * t.analog_rate_hz) as usize;
    brief.force_n[end..].iter_mut().for_each(|f| *f = [0.0; 3]);
    let e = measured::measure(&brief, &t, strike.time_s, p.progression, 600.0).unwrap_err();
    assert!(
        e.contains("10ms") && e.contains("end of the contact"),
        "{e}"
    );
    let e = measured::measure(&s[0], &t, 0.1, p.progression, 600.0).unwrap_err();
    assert!(e.contains("no contact"), "{e}");
    let series = &s[strike.plate.unwrap()];
    let e = measured::measure(series, &t, strike.time_s, [f64::NAN, 0.0, 0.0], 600.0).unwrap_err();
    assert!(e.contains("progression"), "{e}");
    let e = measured::measure(series, &t, strike.time_s, p.progression, 0.0).unwrap_err();
    assert!(e.contains("body weight"), "{e}");
}

#[test]
fn strike_events_are_recognised_in_the_usual_spellings() {
    let event = |label: &str, context: &str| trial::Event {
        label: label.into(),
        context: context.into(),
        time_s: 0.0,
    };
    let cases = [
        ("Foot Strike", "Left", Some(Side::Left)),
        ("Foot Strike", "Right", Some(Side::Right)),
        ("", "LHS", Some(Side::Left)),
        ("", "RHS", Some(Side::Right)),
        ("RHS", "", Some(Side::Right)),
        ("heel strike", "right", Some(Side::Right)),
        ("Left Foot Strike", "General", Some(Side::Left)),
        ("L_HS", "", Some(Side::Left)),
        ("Foot Contact", "Left", Some(Side::Left)),
        ("Foot Off", "Left", None),
        ("", "LTO", None),
        ("Foot Strike", "", None),
        ("Event", "General", None),
    ];
    for (label, context, foot) in cases {
        assert_eq!(
            strikes::strike_event_foot(&event(label, context)),
            foot,
            "{label:?} {context:?}"
        );
    }
    assert_eq!(side_index(Side::Right), 0);
}

/// The figures of docs/trials.md ("Figures on the shipped files") (`-- --nocapture` prints them as table rows).
#[test]
fn report() {
    for name in FILES {
        let (t, s, p, found) = search(name);
        let w = weight(name, &t, &s, &found);
        for strike in &found.strikes {
            let Some(i) = strike.plate else {
                println!(
                    "{name} {:?} {:?} {:.4} {:?}",
                    strike.foot, strike.detected_by, strike.time_s, strike.notes
                );
                continue;
            };
            let m = measured::measure(&s[i], &t, strike.time_s, p.progression, w).unwrap();
            let event = strike
                .also_found
                .iter()
                .find(|o| o.detected_by == Detection::Event);
            let kinematic = strike
                .also_found
                .iter()
                .find(|o| o.detected_by == Detection::Kinematics);
            let cell = |o: Option<&strikes::SourceTime>| {
                o.map_or("–".to_string(), |o| {
                    format!("{:.4} ({:+.1})", o.time_s, (o.time_s - strike.time_s) * 1e3)
                })
            };
            let up: Vec<String> = trial::WINDOWS_MS
                .iter()
                .map(|x| format!("{:.3}", m.impulse_n_s[&format!("{x}ms")][1]))
                .collect();
            let fwd: Vec<String> = trial::WINDOWS_MS
                .iter()
                .map(|x| format!("{:.3}", m.impulse_n_s[&format!("{x}ms")][0]))
                .collect();
            println!(
                "| `{name}` | {} | {:?} | {:.4} | {} | {} | {} | {} | {} | {:.0} N at {:.4} | {:.2} |",
                i + 1,
                strike.foot,
                strike.time_s,
                cell(event),
                cell(kinematic),
                up.join(" / "),
                fwd.join(" / "),
                m.transient_peak_n
                    .map_or("none".into(), |x| format!("{x:.0} N")),
                m.first_peak_n,
                m.first_peak_time_s,
                m.loading_rate_bw_per_s
            );
            println!("   {:?}", strike.notes);
        }
        println!(
            "   disagreements {:?} skipped {:?}",
            found.disagreements, found.skipped
        );
    }
}

#[test]
fn the_same_trial_before_and_after_processing_gives_the_same_mass() {
    // gait-raw times its stride by the heel path, gait-pig by its events: two routes.
    let mass = |name: &str| {
        let (t, s, _, found) = search(name);
        measured::body_mass_from_plates(&t, &s, &found).unwrap().0
    };
    let (raw, pig) = (mass("gait-raw.c3d"), mass("gait-pig.c3d"));
    assert!((raw / pig - 1.0).abs() < 0.03, "{raw} vs {pig} kg");
}

/// A plate series on gait-pig's clock whose vertical force is piecewise linear through
/// `(time after contact s, N)` breakpoints, 20 N at `contact_s`, with forward force −0.1 × the
/// vertical; 0 more than 2 ms before contact (so the samples bracketing it lie on the ramp).
fn synthetic(t: &Trial, contact_s: f64, points: &[(f64, f64)]) -> PlateSeries {
    let mut series = trial::plate_series(t, 0);
    let value = |dt: f64| {
        if dt < -0.002 {
            return 0.0;
        }
        let mut previous = (0.0, CONTACT_THRESHOLD_N);
        for &(x, y) in points {
            if dt <= x {
                return previous.1 + (y - previous.1) * (dt - previous.0) / (x - previous.0);
            }
            previous = (x, y);
        }
        0.0
    };
    for (k, f) in series.force_n.iter_mut().enumerate() {
        let fz = value(t.analog_time_s(k) - contact_s).max(0.0);
        *f = [-0.1 * fz, 0.0, fz];
    }
    series
}

#[test]
fn a_piecewise_linear_force_integrates_exactly_and_its_impact_peak_is_found() {
    let (t, _) = load("gait-pig.c3d");
    let dt = 1.0 / t.analog_rate_hz;
    // Contact 0.3 of a sample after sample 400; the impact peak on sample 413, the dip on 425.
    let contact_s = 400.3 * dt;
    let (peak_s, dip_s) = (12.7 * dt, 24.7 * dt);
    let slope = 400.0 / peak_s;
    let points = [
        (-0.002, 20.0 - 0.002 * slope),
        (peak_s, 420.0),
        (dip_s, 320.0),
        (0.15, 700.0),
        (0.6, 0.0),
    ];
    let series = synthetic(&t, contact_s, &points);
    let weight = 600.0;
    let m = measured::measure(&series, &t, contact_s, [1.0, 0.0, 0.0], weight).unwrap();
    for w in [1.0, 5.0, 10.0] {
        let window = w * 1e-3;
        let exact = 20.0 * window + 0.5 * slope * window * window;
        let [forward, up] = m.impulse_n_s[&format!("{w}ms")];
        assert!((up - exact).abs() < 1e-9, "{w} ms: {up} vs {exact} N·s");
        assert!(
            (forward + 0.1 * exact).abs() < 1e-9,
            "{w} ms forward: {forward}"
        );
    }
    assert!((m.transient_peak_n.unwrap() - 420.0).abs() < 1e-9, "{m:?}");
    assert!(
        (m.transient_time_s.unwrap() - 413.0 * dt).abs() < 1e-12,
        "{m:?}"
    );
    // 20–80 % of the peak lies on the ramp: the mean slope is the ramp's.
    let expected = slope / weight;
    assert!(
        (m.loading_rate_bw_per_s - expected).abs() < 1e-9 * expected,
        "{m:?}"
    );
}

#[test]
fn a_force_without_an_impact_peak_has_no_transient_and_a_loading_rate_to_its_first_peak() {
    let (t, _) = load("gait-pig.c3d");
    let dt = 1.0 / t.analog_rate_hz;
    let contact_s = 500.6 * dt;
    let peak_s = 120.4 * dt;
    let slope = 680.0 / peak_s;
    let points = [
        (-0.002, 20.0 - 0.002 * slope),
        (peak_s, 700.0),
        (0.3, 500.0),
        (0.45, 690.0),
        (0.6, 0.0),
    ];
    let series = synthetic(&t, contact_s, &points);
    let m = measured::measure(&series, &t, contact_s, [1.0, 0.0, 0.0], 650.0).unwrap();
    assert!(
        m.transient_peak_n.is_none() && m.transient_time_s.is_none(),
        "{m:?}"
    );
    assert!((m.first_peak_n - 700.0).abs() < 1e-9, "{m:?}");
    let expected = slope / 650.0;
    assert!(
        (m.loading_rate_bw_per_s - expected).abs() < 1e-9 * expected,
        "{m:?}"
    );
}

#[test]
fn a_second_contact_on_a_plate_is_a_second_strike_and_says_so() {
    let (mut t, s) = load("gait-pig.c3d");
    let (start, end) = s[0].contacts(CONTACT_THRESHOLD_N)[0];
    // Plate 1's stance repeated 0.75 s later, after it has unloaded.
    let shift = (0.75 * t.analog_rate_hz) as usize;
    assert!(start + shift > end + 10);
    for c in t.plates[0].channels.clone() {
        let copy: Vec<f64> = t.analog[c][start - 10..end + 10].to_vec();
        t.analog[c][start - 10 + shift..end + 10 + shift].copy_from_slice(&copy);
    }
    let s: Vec<PlateSeries> = (0..2).map(|i| trial::plate_series(&t, i)).collect();
    let found = trial::find_strikes(&t, &s, &paths(&t), CONTACT_THRESHOLD_N);
    let on_plate_1: Vec<_> = plate_strikes(&found)
        .into_iter()
        .filter(|x| x.plate == Some(0))
        .collect();
    assert_eq!(on_plate_1.len(), 2, "{found:#?}");
    let gap = on_plate_1[1].time_s - on_plate_1[0].time_s;
    assert!(
        (gap - shift as f64 / t.analog_rate_hz).abs() < 1e-9,
        "{gap}"
    );
    assert!(
        on_plate_1[1]
            .notes
            .iter()
            .any(|n| n.contains("second contact on plate 1")),
        "{found:#?}"
    );
}

#[test]
fn an_event_off_by_more_than_a_frame_or_on_the_other_foot_is_a_disagreement() {
    let (mut t, s) = load("gait-pig.c3d");
    for e in &mut t.events {
        if e.label == "Foot Strike" && (e.time_s - 0.57).abs() < 1e-3 {
            e.time_s += 0.05;
        }
        if e.label == "Foot Strike" && (e.time_s - 1.0362).abs() < 1e-3 {
            e.context = "Left".into();
        }
    }
    let found = trial::find_strikes(&t, &s, &paths(&t), CONTACT_THRESHOLD_N);
    let d = &found.disagreements;
    assert_eq!(d.len(), 2, "{d:?}");
    assert!(
        d.iter()
            .any(|x| x.contains("+50.7 ms") && x.contains("more than one")),
        "{d:?}"
    );
    assert!(d.iter().any(|x| x.contains("names the left foot")), "{d:?}");
    // Never merged: the plate strikes keep their own time and side.
    let plate = plate_strikes(&found);
    assert_eq!(plate.len(), 2);
    assert_eq!((plate[0].foot, plate[1].foot), (Side::Left, Side::Right));
    assert!(plate.iter().all(|p| {
        p.also_found
            .iter()
            .all(|o| o.detected_by != Detection::Event)
    }));
}
