//! Markers → the sagittal 7-link posture, held against independent references: the zero-lag
//! Butterworth against its transfer function; the fitted hip and knee angles of `gait-pig.c3d`
//! against the file's own Plug-in-Gait outputs; rigid segments keeping their length; a heel on a
//! plate standing still; the progression against the order of the plates; bad marker maps turned
//! into errors that name the landmark, the label or the field.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use heelstrike::posture::Side;
use heelstrike::trial::filter::{DEFAULT_CUTOFF_HZ, LowPass};
use heelstrike::trial::{self, Kinematics, MarkerMap, Trial, kinematics};

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/trials/")).join(name)
}

fn load(name: &str) -> (Trial, Kinematics) {
    let t = trial::read(&data(name)).unwrap_or_else(|e| panic!("{e}"));
    let k =
        kinematics(&t, &MarkerMap::builtin(), DEFAULT_CUTOFF_HZ).unwrap_or_else(|e| panic!("{e}"));
    (t, k)
}

/// Amplitude and phase (rad) of the `f_hz` component of `x` over samples `from..to`
/// (least squares on sin and cos over whole periods).
fn sine_fit(x: &[f64], rate_hz: f64, f_hz: f64, from: usize, to: usize) -> (f64, f64) {
    let (mut s, mut c) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate().take(to).skip(from) {
        let w = 2.0 * PI * f_hz * i as f64 / rate_hz;
        s += v * w.sin();
        c += v * w.cos();
    }
    let n = (to - from) as f64;
    let (a, b) = (2.0 * s / n, 2.0 * c / n);
    (a.hypot(b), b.atan2(a))
}

/// The zero-lag gain of a 2nd-order bilinear Butterworth run twice: 1 / (1 + (Ω/Ωc)⁴),
/// Ω = tan(π f / fs).
fn theory_gain(f_hz: f64, cutoff_hz: f64, rate_hz: f64) -> f64 {
    let ratio = (PI * f_hz / rate_hz).tan() / (PI * cutoff_hz / rate_hz).tan();
    1.0 / (1.0 + ratio.powi(4))
}

fn filtered_sine(f_hz: f64, rate_hz: f64) -> (Vec<f64>, Vec<f64>) {
    let n = (rate_hz * 10.0) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| (2.0 * PI * f_hz * i as f64 / rate_hz).sin())
        .collect();
    let lp = LowPass::new(DEFAULT_CUTOFF_HZ, rate_hz).unwrap();
    let y = lp.run(&x).unwrap();
    (x, y)
}

/// Well below the cut-off a sinusoid passes unchanged (< 1 %) and without phase lag.
#[test]
fn low_frequencies_pass_without_lag() {
    let rate = 100.0;
    let (x, y) = filtered_sine(1.0, rate);
    let (ax, px) = sine_fit(&x, rate, 1.0, 200, 800);
    let (ay, py) = sine_fit(&y, rate, 1.0, 200, 800);
    assert!((ay / ax - 1.0).abs() < 0.01, "gain {}", ay / ax);
    assert!((py - px).abs() < 1e-3, "phase lag {} rad", px - py);
}

/// At the cut-off the zero-lag filter halves the amplitude (−6 dB: −3 dB per pass); above it the
/// gain follows the 4th-order Butterworth's 1 / (1 + (Ω/Ωc)⁴), falling 80 dB/decade.
#[test]
fn attenuation_follows_the_butterworth_magnitude() {
    let rate = 100.0;
    for f in [DEFAULT_CUTOFF_HZ, 12.0, 20.0] {
        let (x, y) = filtered_sine(f, rate);
        let gain = sine_fit(&y, rate, f, 200, 800).0 / sine_fit(&x, rate, f, 200, 800).0;
        let theory = theory_gain(f, DEFAULT_CUTOFF_HZ, rate);
        assert!(
            (gain / theory - 1.0).abs() < 0.02,
            "{f} Hz: gain {gain:.5}, theory {theory:.5}"
        );
    }
    assert!((theory_gain(DEFAULT_CUTOFF_HZ, DEFAULT_CUTOFF_HZ, rate) - 0.5).abs() < 1e-12);
    let lp = LowPass::new(DEFAULT_CUTOFF_HZ, rate).unwrap();
    assert_eq!(
        (lp.filter.order, lp.filter.cutoff_hz),
        (4, DEFAULT_CUTOFF_HZ)
    );
    assert!(LowPass::new(60.0, rate).is_err(), "a cut-off above Nyquist");
}

/// Gaps are not bridged: each run is filtered on its own (a constant stays constant in each),
/// and a run shorter than the padding is left out and reported.
#[test]
fn gaps_split_the_signal_into_runs() {
    let lp = LowPass::new(DEFAULT_CUTOFF_HZ, 100.0).unwrap();
    let mut x: Vec<Option<f64>> = vec![Some(1.0); 30];
    x.extend(vec![None; 5]);
    x.extend(vec![Some(3.0); lp.min_run() - 1]);
    x.push(None);
    x.extend(vec![Some(5.0); 40]);
    let (y, short) = lp.with_gaps(&x);
    assert_eq!(short.len(), 1);
    assert_eq!((short[0].start, short[0].len), (35, lp.min_run() - 1));
    for (i, (a, b)) in x.iter().zip(&y).enumerate() {
        match (a, b) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "sample {i}: {a} → {b}"),
            (_, None) => assert!(a.is_none() || (35..35 + lp.min_run()).contains(&i)),
            (None, Some(_)) => panic!("sample {i} invented in a gap"),
        }
    }
}

/// Pearson r and RMS difference over the frames where both are defined.
fn agreement(ours: &[Option<f64>], reference: &[Option<f64>]) -> (f64, f64, usize) {
    let pairs: Vec<(f64, f64)> = ours
        .iter()
        .zip(reference)
        .filter_map(|(a, b)| Some(((*a)?, (*b)?)))
        .collect();
    let n = pairs.len() as f64;
    let (ma, mb) = (
        pairs.iter().map(|p| p.0).sum::<f64>() / n,
        pairs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let cov: f64 = pairs.iter().map(|p| (p.0 - ma) * (p.1 - mb)).sum();
    let va: f64 = pairs.iter().map(|p| (p.0 - ma).powi(2)).sum();
    let vb: f64 = pairs.iter().map(|p| (p.1 - mb).powi(2)).sum();
    let rms = (pairs.iter().map(|p| (p.0 - p.1).powi(2)).sum::<f64>() / n).sqrt();
    (cov / (va * vb).sqrt(), rms, pairs.len())
}

/// The file's Plug-in-Gait angle: a point whose x is the sagittal angle in degrees, stored in
/// `POINT:UNITS` (mm), so the reader's mm → m scaling is undone.
fn pig_sagittal(t: &Trial, label: &str) -> Vec<Option<f64>> {
    let m = t.marker(label).unwrap_or_else(|| panic!("{label}"));
    m.positions_m
        .iter()
        .map(|p| p.map(|p| p[0] * 1000.0))
        .collect()
}

/// The issue's numbers: hip (to the pelvis) and knee against Plug-in-Gait, r ≥ 0.95 and
/// RMS ≤ 5° on each side, over every frame Plug-in-Gait computed; the ankle is reported.
#[test]
fn hip_and_knee_agree_with_plug_in_gait() {
    let (t, k) = load("gait-pig.c3d");
    for (side, s) in [("L", &k.left), ("R", &k.right)] {
        let hip = agreement(
            &s.hip_to_pelvis_deg,
            &pig_sagittal(&t, &format!("{side}HipAngles")),
        );
        let knee = agreement(&s.knee_deg, &pig_sagittal(&t, &format!("{side}KneeAngles")));
        let ankle = agreement(
            &s.ankle_deg,
            &pig_sagittal(&t, &format!("{side}AnkleAngles")),
        );
        for (name, (r, rms, n)) in [("hip", hip), ("knee", knee), ("ankle", ankle)] {
            println!("{side} {name}: r = {r:.4}, RMS = {rms:.2}° over {n} frames");
        }
        for (name, (r, rms, n)) in [("hip", hip), ("knee", knee)] {
            assert!(n > 100, "{side} {name}: {n} frames compared");
            assert!(
                r >= 0.95 && rms <= 5.0,
                "{side} {name}: r {r:.4}, RMS {rms:.2}°"
            );
        }
    }
}

/// The p5–p95 spread of a per-frame length, as a fraction of its median.
fn spread(lengths: &[Option<f64>]) -> f64 {
    let mut v: Vec<f64> = lengths.iter().flatten().copied().collect();
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    (q(0.95) - q(0.05)) / q(0.5)
}

/// Thigh and shank are rigid: their joint-centre distances stay within 10 % (p5–p95) over the
/// trial. The bound: skin markers move against the bone by up to 2–3 cm at the lateral knee (most
/// in flexion) and 1–2 cm at the pelvis and the malleoli in walking (Leardini et al. 2005, Gait
/// Posture 21:212), i.e. up to ~4 cm over a 0.4 m segment. The lateral knee and ankle markers'
/// own distance, which no fit touches, spreads 4–8 % on these files.
#[test]
fn rigid_segments_keep_their_length() {
    for file in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (_, k) = load(file);
        for side in [Side::Left, Side::Right] {
            let s = k.side(side);
            let (thigh, shank) = (spread(&s.thigh_length_m), spread(&s.shank_length_m));
            println!("{file} {side:?}: thigh spread {thigh:.3}, shank spread {shank:.3}");
            assert!(thigh < 0.10 && shank < 0.10, "{file} {side:?}");
        }
        let l = &k.lengths;
        let (thigh, shank) = (l.thigh_m.unwrap(), l.shank_m.unwrap());
        // Winter's thigh 0.245 H and shank 0.246 H for adults of 1.5–2.0 m.
        assert!((0.36..0.50).contains(&thigh), "{file}: thigh {thigh}");
        assert!((0.36..0.50).contains(&shank), "{file}: shank {shank}");
    }
}

/// Each plate's contact (vertical force > 20 N): the first and last analog sample, s.
fn plate_contacts(t: &Trial) -> Vec<(f64, f64, [f64; 3])> {
    (0..t.plates.len())
        .map(|p| {
            let s = trial::plate_series(t, p);
            let (a, b) = s.contacts(20.0)[0];
            let c = t.plates[p].corners_m;
            let centre = [0, 1, 2].map(|k| c.iter().map(|c| c[k]).sum::<f64>() / 4.0);
            (t.analog_time_s(a), t.analog_time_s(b), centre)
        })
        .collect()
}

/// The foot on a plate: the side whose heel is nearest the plate's centre at `time_s` (early in
/// the contact: at mid-stance the swinging foot passes over the plate).
fn foot_on(k: &Kinematics, time_s: f64, centre: [f64; 3]) -> Side {
    let i = k.frame_at(time_s);
    let d = |s: Side| {
        let h = k.heel_lab(s, i).unwrap();
        (h[0] - centre[0]).hypot(h[1] - centre[1])
    };
    if d(Side::Left) < d(Side::Right) {
        Side::Left
    } else {
        Side::Right
    }
}

/// The progression found from the pelvis points from the first-loaded plate to the second.
#[test]
fn progression_points_from_the_first_plate_to_the_second() {
    for file in ["gait-raw.c3d", "Walk1.c3d"] {
        let (t, k) = load(file);
        let mut c = plate_contacts(&t);
        c.sort_by(|a, b| a.0.total_cmp(&b.0));
        let d = [0, 1].map(|j| c[1].2[j] - c[0].2[j]);
        let cos = (d[0] * k.progression[0] + d[1] * k.progression[1]) / d[0].hypot(d[1]);
        assert!(cos > 0.95, "{file}: progression {:?}", k.progression);
        assert_eq!(k.vertical, [0.0, 0.0, 1.0], "{file}: these labs are z up");
    }
}

/// In mid-stance (30–45 % of the plate contact) the foot on the plate stands still: the heel
/// moves a few cm/s at most, by either route.
#[test]
fn heel_stands_still_in_mid_stance() {
    for file in ["gait-pig.c3d", "Walk1.c3d"] {
        let (t, k) = load(file);
        for (on, off, centre) in plate_contacts(&t) {
            let side = foot_on(&k, on + 0.15 * (off - on), centre);
            for f in [0.30, 0.35, 0.40, 0.45] {
                let time = on + f * (off - on);
                for v in [
                    k.heel_velocity_unfiltered_at(side, time).unwrap(),
                    k.heel_velocity_filtered_at(side, time).unwrap(),
                ] {
                    let speed = v[0].hypot(v[1]);
                    assert!(speed < 0.08, "{file} {side:?} at {time:.3} s: {v:?}");
                }
            }
        }
    }
}

/// At the plate strikes of `Walk1.c3d` (heel markers) the heel marker comes down at 0.05–0.3 m/s
/// over the two frames before contact (an independent reading of these files: 0.09–0.26 m/s);
/// both routes are printed with what the filter takes off.
#[test]
fn heel_comes_down_at_the_plate_strikes() {
    for file in ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"] {
        let (t, k) = load(file);
        for (on, off, centre) in plate_contacts(&t) {
            let side = foot_on(&k, on + 0.15 * (off - on), centre);
            let a = k.heel_velocity_at(side, on).unwrap();
            let b = k.heel_velocity_filtered_at(side, on).unwrap();
            println!(
                "{file} {side:?} strike {on:.4} s: unfiltered [{:.3}, {:.3}] m/s, filtered [{:.3}, {:.3}] m/s",
                a[0], a[1], b[0], b[1]
            );
            if file == "Walk1.c3d" {
                assert!((-0.3..-0.05).contains(&a[1]), "{file} {side:?}: {a:?}");
            }
            let p = k.posture_at(on, side).unwrap_or_else(|e| panic!("{e}"));
            println!(
                "  posture (deg): lean {:.1}, front hip {:.1} knee {:.1} ankle {:.1}, support hip {:.1} knee {:.1} ankle {:.1}",
                p.trunk_lean.to_degrees(),
                p.front_hip.to_degrees(),
                p.front_knee.to_degrees(),
                p.front_ankle.to_degrees(),
                p.support_hip.to_degrees(),
                p.support_knee.to_degrees(),
                p.support_ankle.to_degrees()
            );
        }
    }
}

/// `gait-raw.c3d` has empty heel and shoulder markers: it goes through with the fallbacks said.
#[test]
fn raw_trial_goes_through_with_fallbacks() {
    let (_, k) = load("gait-raw.c3d");
    let said = |what: &str| k.fallbacks.iter().any(|f| f.starts_with(what));
    assert!(
        said("left heel") && said("right heel") && said("trunk"),
        "{:#?}",
        k.fallbacks
    );
    assert!(k.lengths.trunk_m.is_none());
    assert_eq!(k.lengths.assumed.len(), 2);
    assert!(k.trunk_lean_deg.iter().flatten().all(|&lean| lean == 0.0));
    let heel = k.left.heel.iter().flatten().count();
    assert!(heel > 100, "the fallback heel exists at {heel} frames");
}

/// `Walk1.c3d`: Helen Hayes names (`L.TO`, `VSAC`), duplicate labels, heel and shoulder markers
/// present: no heel or trunk fallback, the heel behind the ankle and the trunk measured.
#[test]
fn helen_hayes_trial_goes_through() {
    let (t, k) = load("Walk1.c3d");
    println!("{:#?}", k.fallbacks);
    let heel_or_trunk = |f: &&String| f.contains("heel") || f.starts_with("trunk");
    assert!(
        !k.fallbacks.iter().any(|f| heel_or_trunk(&f)),
        "{:#?}",
        k.fallbacks
    );
    assert_eq!(k.left.labels[3], "L.TO");
    assert_eq!(k.right.labels[0], "RKNE");
    let heel = k.lengths.heel_behind_ankle_m.unwrap();
    assert!((0.02..0.10).contains(&heel), "heel {heel}");
    let trunk = k.lengths.trunk_m.unwrap();
    assert!((0.4..0.7).contains(&trunk), "trunk {trunk}");
    assert_eq!(k.frames(), t.frames());
}

fn map_with(old: &str, new: &str) -> (PathBuf, String) {
    let text = heelstrike::builtin::MARKERS.replacen(old, new, 1);
    assert_ne!(
        text,
        heelstrike::builtin::MARKERS,
        "{old} is in the default map"
    );
    (PathBuf::from("custom/markers.toml"), text)
}

/// A map naming only labels the file does not have: the error names the trial, the map, the
/// landmark and the labels tried.
#[test]
fn absent_label_is_named() {
    let t = trial::read(&data("Walk1.c3d")).unwrap();
    let (file, text) = map_with(r#"ankle = ["LANK"]"#, r#"ankle = ["LMAL", "LLM"]"#);
    let map = MarkerMap::from_toml(&text, &file).unwrap();
    let err = kinematics(&t, &map, 6.0).unwrap_err().to_string();
    for part in [
        "Walk1.c3d",
        "left.ankle",
        "custom/markers.toml",
        "LMAL, LLM",
    ] {
        assert!(err.contains(part), "{part} not in: {err}");
    }
}

/// A map file with an unknown field: the error names the file and the field.
#[test]
fn unknown_field_is_named() {
    let (file, text) = map_with("[left]\n", "[left]\nkneee = [\"LKNE\"]\n");
    let err = MarkerMap::from_toml(&text, &file).unwrap_err().to_string();
    assert!(
        err.contains("kneee") && err.contains("custom/markers.toml"),
        "{err}"
    );
}

/// The built-in map is `models/markers.toml` and loads; `load` reads a file the same way.
#[test]
fn builtin_map_is_the_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/markers.toml");
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        heelstrike::builtin::MARKERS
    );
    let map = MarkerMap::load(&path).unwrap();
    assert_eq!(map.left.toe, MarkerMap::builtin().left.toe);
    assert!(MarkerMap::load(Path::new("no/such/map.toml")).is_err());
}

/// Where a marker is missing at the frame asked for, the posture's error names the angle, the
/// frame and the marker (`gait-raw.c3d` loses its knee markers near the end).
#[test]
fn missing_marker_at_a_frame_is_named() {
    let (_, k) = load("gait-raw.c3d");
    let frame = (0..k.frames())
        .rev()
        .find(|&i| k.right.knee[i].is_none())
        .expect("a frame without the right knee");
    let err = k
        .posture_at(frame as f64 / k.rate_hz, Side::Right)
        .unwrap_err();
    assert!(err.contains(&format!("frame {frame}")), "{err}");
    assert!(err.contains("knee"), "{err}");
}
