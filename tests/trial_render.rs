//! A measured trial's figures and MCAP log, on a made-up two-strike trial whose forces and
//! positions are known in closed form: the measured impulse and the window a law's impulse is
//! reached at agree with the analytic integral; both figures render to PNG and SVG with the
//! law labels; the log reads back with every channel, one message per frame or sample, monotone
//! times, positions and forces unchanged, frames that put the figure on its markers, and every
//! message valid against its schema; bad input is an error naming the field, with nothing written.

use heelstrike::figures::trial::{
    FitsFigure, LawPrediction, PlateStrikeTrace, PlateStrikesFigure, SagittalMarker, StrikeFit,
    WINDOWS_MS, crossing_ms, cumulative_impulse, impulse_at_ms, trial_figures,
};
use heelstrike::impulse::Law;
use heelstrike::log::TrialTopic;
use heelstrike::log::scene::{LegPoints, StickFigure};
use heelstrike::log::trial::{
    SagittalPlane, StrikeEvent, TrialAngles, TrialLogInput, write_trial_log,
};
use heelstrike::log::writer::temporary_path;
use heelstrike::posture::Side;
use heelstrike::trial::{self, Marker, PlateSeries};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const MARKER_HZ: f64 = 100.0;
const ANALOG_HZ: f64 = 1000.0;
const FRAMES: usize = 100;
const SAMPLES: usize = 1000;
/// Peak vertical force and stance time of the half-sine plate force, N and s.
const PEAK_N: f64 = 800.0;
const STANCE_S: f64 = 0.25;
/// Constant lateral force while loaded, N.
const LATERAL_N: f64 = 5.0;
/// Lateral offset of the markers from the sagittal plane, m (right −, left +).
const MARKER_OFFSET_M: f64 = 0.1;
/// The strikes: foot, plate, contact time (s, on an analog sample).
const STRIKES: [(Side, usize, f64); 2] = [(Side::Right, 0, 0.3), (Side::Left, 1, 0.8)];

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn plane() -> SagittalPlane {
    // Progression along lab +y, not lab x, and a forward vector that is not unit length.
    SagittalPlane {
        origin_m: [0.5, 0.2, 0.0],
        forward: [0.0, 2.0, 0.0],
    }
}

/// The horizontal unit vector to the subject's left of the progression.
fn left_unit(p: &SagittalPlane) -> [f64; 3] {
    let h = p.heading_rad();
    [-h.sin(), h.cos(), 0.0]
}

fn forward_unit(p: &SagittalPlane) -> [f64; 3] {
    let h = p.heading_rad();
    [h.cos(), h.sin(), 0.0]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn leg(hip: [f64; 2], thigh: f64) -> LegPoints {
    let knee = add(hip, [0.45 * thigh.sin(), -0.45 * thigh.cos()]);
    let shank = thigh - 0.1;
    let ankle = add(knee, [0.43 * shank.sin(), -0.43 * shank.cos()]);
    LegPoints {
        knee,
        ankle,
        heel: add(ankle, [-0.05, -0.07]),
        ball: add(ankle, [0.14, -0.07]),
    }
}

/// The walker at `t_s`: hip moving forward at 1.2 m/s, legs swinging in opposition.
fn figure(t_s: f64) -> StickFigure {
    let hip = [1.2 * t_s, 0.9];
    let swing = 0.3 * (2.0 * PI * t_s).sin();
    StickFigure {
        trunk_top: add(hip, [0.05, 0.5]),
        hip,
        right: leg(hip, swing),
        left: leg(hip, -swing),
    }
}

/// Marker labels and where they sit on the figure, with their side (−1 right, +1 left, 0 mid).
fn marker_points(f: &StickFigure) -> Vec<(&'static str, [f64; 2], f64)> {
    vec![
        ("C7", f.trunk_top, 0.0),
        ("SACR", f.hip, 0.0),
        ("RKNE", f.right.knee, -1.0),
        ("RANK", f.right.ankle, -1.0),
        ("RHEE", f.right.heel, -1.0),
        ("RTOE", f.right.ball, -1.0),
        ("LKNE", f.left.knee, 1.0),
        ("LANK", f.left.ankle, 1.0),
        ("LHEE", f.left.heel, 1.0),
        ("LTOE", f.left.ball, 1.0),
    ]
}

fn frame_time(i: usize) -> f64 {
    i as f64 / MARKER_HZ
}

fn markers() -> Vec<Marker> {
    let p = plane();
    let left = left_unit(&p);
    let labels: Vec<&str> = marker_points(&figure(0.0)).iter().map(|m| m.0).collect();
    labels
        .iter()
        .enumerate()
        .map(|(j, label)| Marker {
            label: label.to_string(),
            positions_m: (0..FRAMES)
                .map(|i| {
                    // RTOE is missing over frames 40–44: a gap, not an error.
                    if *label == "RTOE" && (40..45).contains(&i) {
                        return None;
                    }
                    let (_, s, side) = marker_points(&figure(frame_time(i)))[j];
                    let lab = p.to_lab(s);
                    Some([0, 1, 2].map(|c| lab[c] + side * MARKER_OFFSET_M * left[c]))
                })
                .collect(),
        })
        .collect()
}

/// The plate force components while loaded `tau_s` after contact: forward (braking then
/// propulsion), vertical (half sine), N.
fn plate_force(tau_s: f64) -> (f64, f64) {
    if !(0.0..=STANCE_S).contains(&tau_s) {
        return (0.0, 0.0);
    }
    let vertical = PEAK_N * (PI * tau_s / STANCE_S).sin();
    let forward = -0.2 * PEAK_N * (2.0 * PI * tau_s / STANCE_S).sin();
    (forward, vertical)
}

/// ∫₀ᵗ of [`plate_force`], N·s, in closed form: (forward, vertical).
fn plate_impulse(t_s: f64) -> (f64, f64) {
    let vertical = PEAK_N * STANCE_S / PI * (1.0 - (PI * t_s / STANCE_S).cos());
    let forward = -0.2 * PEAK_N * STANCE_S / (2.0 * PI) * (1.0 - (2.0 * PI * t_s / STANCE_S).cos());
    (forward, vertical)
}

fn plates() -> Vec<PlateSeries> {
    let p = plane();
    let (fwd, left) = (forward_unit(&p), left_unit(&p));
    STRIKES
        .iter()
        .map(|&(_, plate, t0)| {
            let mut force_n = Vec::new();
            let mut cop_m = Vec::new();
            for k in 0..SAMPLES {
                let tau = k as f64 / ANALOG_HZ - t0;
                let (f, v) = plate_force(tau);
                let lateral = if v > 0.0 { LATERAL_N } else { 0.0 };
                force_n.push([0, 1, 2].map(|c| f * fwd[c] + lateral * left[c] + [0.0, 0.0, v][c]));
                let heel = figure(t0).right.heel[0];
                cop_m.push((v > 10.0).then(|| p.to_lab([heel + 0.5 * tau, 0.0])));
            }
            PlateSeries {
                plate,
                force_n,
                moment_n_m: vec![[0.0; 3]; SAMPLES],
                cop_m,
                free_moment_n_m: vec![0.0; SAMPLES],
            }
        })
        .collect()
}

fn angles(i: usize) -> Option<TrialAngles> {
    // No fit over frames 10–12.
    (!(10..13).contains(&i)).then(|| TrialAngles {
        hip_r_deg: 20.0 * (2.0 * PI * frame_time(i)).sin(),
        knee_r_deg: 10.0,
        ankle_r_deg: -3.0,
        hip_l_deg: -20.0 * (2.0 * PI * frame_time(i)).sin(),
        knee_l_deg: 15.0,
        ankle_l_deg: 2.0,
        trunk_lean_deg: 4.0,
    })
}

fn log_input() -> TrialLogInput {
    let frames: Vec<usize> = (0..FRAMES).collect();
    TrialLogInput {
        file: PathBuf::from("synthetic.c3d"),
        frame_times_s: frames.iter().map(|&i| frame_time(i)).collect(),
        markers: markers(),
        plane: plane(),
        figures: frames
            .iter()
            .map(|&i| angles(i).map(|_| figure(frame_time(i))))
            .collect(),
        angles: frames.iter().map(|&i| angles(i)).collect(),
        analog_rate_hz: ANALOG_HZ,
        plates: plates(),
        strikes: STRIKES
            .iter()
            .map(|&(foot, plate, time_s)| StrikeEvent {
                time_s,
                foot,
                detected_by: heelstrike::trial::Detection::Plate,
                plate: Some(plate),
            })
            .collect(),
    }
}

fn predictions() -> Vec<LawPrediction> {
    let law = |law, restitution, impulse_n_s| LawPrediction {
        law,
        restitution,
        impulse_n_s,
    };
    vec![
        law(Law::Stick, 0.0, [-0.4, 2.0]),
        law(Law::Paper, 0.3, [-1.0, 8.0]),
        // Beyond what the plate carries in the first 60 ms: never reached.
        law(Law::Normal, 0.3, [0.0, 40.0]),
    ]
}

/// The plate trace of each strike from 20 ms before to 60 ms after contact, as the integrator
/// would cut it from the plate series: forward along the progression, vertical up.
fn plate_traces(input: &TrialLogInput) -> Vec<PlateStrikeTrace> {
    let fwd = forward_unit(&input.plane);
    STRIKES
        .iter()
        .map(|&(foot, plate, t0)| {
            let contact = (t0 * ANALOG_HZ).round() as usize;
            let samples = contact - 20..=contact + 60;
            let force = &input.plates[plate].force_n;
            PlateStrikeTrace {
                title: format!("synthetic.c3d, {foot:?} foot, plate {plate}, {t0:.3} s"),
                time_ms: samples.clone().map(|k| k as f64 - contact as f64).collect(),
                forward_n: samples
                    .clone()
                    .map(|k| (0..3).map(|c| force[k][c] * fwd[c]).sum())
                    .collect(),
                vertical_n: samples.map(|k| force[k][2]).collect(),
                predictions: predictions(),
            }
        })
        .collect()
}

fn fits() -> Vec<StrikeFit> {
    let p = plane();
    let all = markers();
    STRIKES
        .iter()
        .map(|&(foot, _, t0)| {
            let i = (t0 * MARKER_HZ).round() as usize;
            StrikeFit {
                title: format!("{foot:?} strike, {t0:.2} s"),
                markers: all
                    .iter()
                    .filter_map(|m| {
                        m.positions_m[i].map(|q| SagittalMarker {
                            label: Some(m.label.clone()),
                            point_m: p.project(q),
                        })
                    })
                    .collect(),
                figure: figure(t0),
            }
        })
        .collect()
}

#[test]
fn measured_impulse_and_the_window_a_law_is_reached_at_match_the_closed_form_integral() {
    let input = log_input();
    let traces = plate_traces(&input);
    let figure = PlateStrikesFigure::new(
        Path::new("synthetic.c3d"),
        traces.clone(),
        WINDOWS_MS.to_vec(),
    )
    .unwrap();
    for (k, trace) in traces.iter().enumerate() {
        let [forward, up] = trace.impulse_curves();
        for &w in &WINDOWS_MS {
            let (f, v) = plate_impulse(w * 1e-3);
            // Trapezoids of 1 ms on a 250 ms half sine: relative error ≈ (π h / T)² / 12 ≈ 1e-5.
            let up_at = impulse_at_ms(&up, w).unwrap();
            assert!(
                (up_at - v).abs() <= 1e-4 * v.abs().max(1e-3),
                "{w} ms: {up_at} vs {v}"
            );
            let fwd_at = impulse_at_ms(&forward, w).unwrap();
            assert!(
                (fwd_at - f).abs() <= 1e-4 * f.abs().max(1e-3),
                "{w} ms: {fwd_at} vs {f}"
            );
        }
        for (p, crossing) in trace.predictions.iter().zip(figure.crossings_ms(k)) {
            // The vertical impulse reaches J at t = (T/π) acos(1 − πJ / (A T)) if J < 2AT/π·(…).
            let x = 1.0 - PI * p.impulse_n_s[1] / (PEAK_N * STANCE_S);
            let analytic = STANCE_S / PI * x.acos() * 1e3;
            match crossing[1] {
                Some(t) => assert!(
                    (t - analytic).abs() < 0.01,
                    "{}: {t} vs {analytic} ms",
                    p.label()
                ),
                None => assert!(
                    plate_impulse(0.060).1 < p.impulse_n_s[1],
                    "{} is reached within 60 ms",
                    p.label()
                ),
            }
        }
    }
    // A linear force F = 100 t + 200 (N, t ms) integrates exactly by trapezoids, also across
    // contact between two samples: J = (50 t² + 200 t)·1e-3 N·s.
    let time_ms: Vec<f64> = (-5..=30).map(|i| f64::from(i) - 0.5).collect();
    let force: Vec<f64> = time_ms.iter().map(|&t| 100.0 * t + 200.0).collect();
    let curve = cumulative_impulse(&time_ms, &force);
    assert_eq!(curve[0], (0.0, 0.0));
    for &(t, j) in &curve {
        assert!(
            (j - (50.0 * t * t + 200.0 * t) * 1e-3).abs() < 1e-12,
            "{t} ms: {j}"
        );
    }
    // J = 10 N·s at t = (√(200² + 4·50·10⁴) − 200) / 100 ms; interpolating J linearly over 1 ms
    // is off by at most J''/8 ÷ J' ≈ 0.1/8 / 1.43 ≈ 0.009 ms there.
    let analytic = ((200.0f64.powi(2) + 4.0 * 50.0 * 1e4).sqrt() - 200.0) / 100.0;
    let t = crossing_ms(&curve, 10.0).unwrap();
    assert!((t - analytic).abs() < 0.009, "{t} vs {analytic}");
}

#[test]
fn both_figures_render_to_png_and_svg_with_the_law_labels() {
    let dir = scratch("trial-figures");
    let input = log_input();
    let strikes = PlateStrikesFigure::new(
        Path::new("synthetic.c3d"),
        plate_traces(&input),
        WINDOWS_MS.to_vec(),
    )
    .unwrap();
    let fits = FitsFigure::new(Path::new("synthetic.c3d"), fits()).unwrap();
    let files = trial_figures(&strikes, &fits, &dir).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(
        names,
        [
            "trial_plate_strikes.png",
            "trial_plate_strikes.svg",
            "trial_fits.png",
            "trial_fits.svg"
        ]
    );
    for f in &files {
        let bytes = std::fs::metadata(f).unwrap().len();
        println!("{}: {bytes} bytes", f.display());
        assert!(
            bytes > 20_000,
            "{} holds a drawing: {bytes} bytes",
            f.display()
        );
    }
    let svg = std::fs::read_to_string(dir.join("trial_plate_strikes.svg")).unwrap();
    for p in predictions() {
        assert!(svg.contains(&p.label()), "the SVG names {}", p.label());
    }
    assert!(
        svg.contains("not reached"),
        "a law beyond the plate's impulse is said to be"
    );
    let fits_svg = std::fs::read_to_string(dir.join("trial_fits.svg")).unwrap();
    assert!(fits_svg.contains("RHEE") && fits_svg.contains("markers (projected)"));
    let numbers = heelstrike::figures::numbers::read(&dir).unwrap();
    let n = &numbers["trial_plate_strikes"].key;
    let (_, v) = plate_impulse(0.010);
    assert!((n["strike0.up_n_s_at_10ms"] - v).abs() < 1e-4 * v);
    assert!(
        !n.contains_key("strike0.normal_e0.3.up_reached_ms"),
        "never reached: no number"
    );
}

fn validators() -> BTreeMap<&'static str, jsonschema::Validator> {
    TrialTopic::ALL
        .iter()
        .map(|t| {
            let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(t.schema_file());
            let text = std::fs::read(&file).unwrap();
            assert_eq!(
                text,
                t.schema(),
                "{}: compiled in is the file",
                file.display()
            );
            let value: serde_json::Value = serde_json::from_slice(&text).unwrap();
            assert_eq!(value["title"], t.schema_name());
            assert!(
                jsonschema::meta::is_valid(&value),
                "{} is a JSON schema",
                t.name()
            );
            (t.name(), jsonschema::validator_for(&value).unwrap())
        })
        .collect()
}

/// Rotates `v` by the unit quaternion `q` (JSON `{x, y, z, w}`).
fn rotate(q: &serde_json::Value, v: [f64; 3]) -> [f64; 3] {
    let [x, y, z, w] = ["x", "y", "z", "w"].map(|k| q[k].as_f64().unwrap());
    let u = [x, y, z];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    [0, 1, 2].map(|c| v[c] + w * t[c] + ut[c])
}

fn xyz(v: &serde_json::Value) -> [f64; 3] {
    ["x", "y", "z"].map(|k| v[k].as_f64().unwrap())
}

fn entity<'a>(scene: &'a serde_json::Value, id: &str) -> Option<&'a serde_json::Value> {
    scene["entities"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["id"] == id)
}

/// Checks one message against the input; returns nothing, panics with what differs.
fn check_message(input: &TrialLogInput, topic: &str, log_time: u64, v: &serde_json::Value) {
    match topic {
        "/plates" => {
            let k = (log_time as f64 * 1e-9 * ANALOG_HZ).round() as usize;
            for (j, p) in input.plates.iter().enumerate() {
                assert_eq!(xyz(&v["plates"][j]["force_n"]), p.force_n[k], "sample {k}");
                match p.cop_m[k] {
                    Some(c) => assert_eq!(xyz(&v["plates"][j]["cop_m"]), c),
                    None => assert!(v["plates"][j]["cop_m"].is_null()),
                }
            }
        }
        "/scene" => {
            let i = (log_time as f64 * 1e-9 * MARKER_HZ).round() as usize;
            let spheres = entity(v, "markers").unwrap()["spheres"].as_array().unwrap();
            let present: Vec<[f64; 3]> = input
                .markers
                .iter()
                .filter_map(|m| m.positions_m[i])
                .collect();
            assert_eq!(
                spheres.len(),
                present.len(),
                "frame {i}: one sphere per marker present"
            );
            for (s, p) in spheres.iter().zip(&present) {
                assert_eq!(xyz(&s["pose"]["position"]), *p, "frame {i}");
            }
            assert_eq!(
                entity(v, "body").is_some(),
                input.figures[i].is_some(),
                "frame {i}"
            );
            check_plate_arrows(input, i, entity(v, "plates").unwrap());
        }
        _ => {}
    }
}

/// The plate arrows of frame `i` start at the centre of pressure of the nearest analog sample
/// and point along its force.
fn check_plate_arrows(input: &TrialLogInput, i: usize, plates: &serde_json::Value) {
    let k = (frame_time(i) * ANALOG_HZ).round() as usize;
    let loaded: Vec<&PlateSeries> = input
        .plates
        .iter()
        .filter(|p| p.cop_m[k].is_some())
        .collect();
    let arrows = plates["arrows"].as_array().unwrap();
    assert_eq!(
        arrows.len(),
        loaded.len(),
        "frame {i}: an arrow per loaded plate"
    );
    for (a, p) in arrows.iter().zip(loaded) {
        assert_eq!(xyz(&a["pose"]["position"]), p.cop_m[k].unwrap());
        let f = p.force_n[k];
        let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        let along = rotate(&a["pose"]["orientation"], [1.0, 0.0, 0.0]);
        for c in 0..3 {
            assert!(
                (along[c] - f[c] / norm).abs() < 1e-12,
                "frame {i}: {along:?} vs {f:?}"
            );
        }
    }
}

#[test]
fn the_trial_log_reads_back_with_every_channel_count_time_value_and_schema() {
    let dir = scratch("trial-log");
    let path = dir.join("trial.mcap");
    let input = log_input();
    assert_eq!(write_trial_log(&input, &path).unwrap(), path);
    assert!(
        !temporary_path(&path).exists(),
        "the temporary file was renamed"
    );
    let bytes = std::fs::read(&path).unwrap();
    println!(
        "trial.mcap: {} bytes for {FRAMES} frames, {SAMPLES} analog samples",
        bytes.len()
    );
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let mut topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    topics.sort();
    let mut want: Vec<&str> = TrialTopic::ALL.iter().map(|t| t.name()).collect();
    want.sort();
    assert_eq!(topics, want);
    let validators = validators();
    let fitted = input.angles.iter().filter(|a| a.is_some()).count();
    let expected = BTreeMap::from([
        ("/scene", FRAMES),
        ("/tf", FRAMES),
        ("/joints", fitted),
        ("/plates", SAMPLES),
        ("/strikes", STRIKES.len()),
    ]);
    let mut times: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut last = 0;
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let m = message.unwrap();
        let topic = m.channel.topic.clone();
        assert!(m.log_time >= last, "{topic}: the file is in time order");
        last = m.log_time;
        assert_eq!(
            m.channel.schema.as_ref().unwrap().name,
            TrialTopic::ALL
                .iter()
                .find(|t| t.name() == topic)
                .unwrap()
                .schema_name()
        );
        let seen = times.entry(topic.clone()).or_default();
        assert_eq!(m.sequence as usize, seen.len(), "{topic} sequence");
        seen.push(m.log_time);
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        let errors: Vec<String> = validators[topic.as_str()]
            .iter_errors(&v)
            .map(|e| format!("{e} at {}", e.instance_path()))
            .collect();
        assert!(
            errors.is_empty(),
            "{topic} at {} ns: {errors:?}",
            m.log_time
        );
        check_message(&input, &topic, m.log_time, &v);
    }
    for (topic, n) in &expected {
        let t = &times[*topic];
        assert_eq!(t.len(), *n, "{topic} count");
        assert!(t.windows(2).all(|w| w[1] > w[0]), "{topic}: times increase");
    }
    assert_eq!(
        times["/plates"][1] - times["/plates"][0],
        1_000_000,
        "1 ms analog samples"
    );
    assert_eq!(times["/strikes"], [300_000_000, 800_000_000]);
}

#[test]
fn the_tf_frame_puts_the_fitted_figure_on_its_markers() {
    let dir = scratch("trial-tf");
    let path = dir.join("trial.mcap");
    let input = log_input();
    write_trial_log(&input, &path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let (mut tf, mut checked) = (None, 0);
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let m = message.unwrap();
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        if m.channel.topic == "/tf" {
            let t = &v["transforms"][0];
            assert_eq!(
                (t["parent_frame_id"].as_str(), t["child_frame_id"].as_str()),
                (Some("lab"), Some("world"))
            );
            tf = Some(t.clone());
        }
        let Some(body) = (m.channel.topic == "/scene")
            .then(|| entity(&v, "body"))
            .flatten()
        else {
            continue;
        };
        let t = tf.as_ref().expect("/tf before /scene at each frame");
        assert_eq!(body["frame_id"], "world");
        // The hip sphere in `world`, through /tf into the lab, is the sacrum marker.
        let hip = xyz(&body["spheres"][0]["pose"]["position"]);
        let turned = rotate(&t["rotation"], hip);
        let origin = xyz(&t["translation"]);
        let lab = [0, 1, 2].map(|c| origin[c] + turned[c]);
        let i = (m.log_time as f64 * 1e-9 * MARKER_HZ).round() as usize;
        let sacrum = input.markers[1].positions_m[i].unwrap();
        for c in 0..3 {
            assert!(
                (lab[c] - sacrum[c]).abs() < 1e-12,
                "frame {i}: {lab:?} vs {sacrum:?}"
            );
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        input.figures.iter().filter(|f| f.is_some()).count()
    );
}

fn error_of(input: &TrialLogInput, name: &str) -> String {
    let dir = scratch(name);
    let path = dir.join("trial.mcap");
    let message = write_trial_log(input, &path).unwrap_err().to_string();
    assert!(
        !path.exists() && !temporary_path(&path).exists(),
        "nothing written: {message}"
    );
    message
}

#[test]
fn bad_input_is_an_error_naming_the_field_and_nothing_is_written() {
    let mut short = log_input();
    short.figures.pop();
    let e = error_of(&short, "trial-bad-figures");
    assert!(
        e.contains("synthetic.c3d") && e.contains("`figures`") && e.contains("99"),
        "{e}"
    );

    let mut nan = log_input();
    nan.markers[2].positions_m[5] = Some([f64::NAN, 0.0, 0.0]);
    let e = error_of(&nan, "trial-bad-marker");
    assert!(
        e.contains("markers[RKNE].positions_m[5]") && e.contains("NaN"),
        "{e}"
    );

    let mut plate = log_input();
    plate.plates[1].cop_m.truncate(10);
    let e = error_of(&plate, "trial-bad-plate");
    assert!(
        e.contains("plates[1].cop_m") && e.contains("10 entries"),
        "{e}"
    );

    let mut force = log_input();
    force.plates[0].force_n[7][2] = f64::INFINITY;
    assert!(error_of(&force, "trial-bad-force").contains("plates[0].force_n[7]"));

    let mut strike = log_input();
    strike.strikes[1].plate = Some(5);
    assert!(error_of(&strike, "trial-bad-strike").contains("strikes[1].plate"));

    let file = Path::new("synthetic.c3d");
    let mut traces = plate_traces(&log_input());
    traces[1].vertical_n[3] = f64::NAN;
    let e = PlateStrikesFigure::new(file, traces, WINDOWS_MS.to_vec())
        .unwrap_err()
        .to_string();
    assert!(e.contains("plate_strikes[1].vertical_n[3]"), "{e}");
    let mut traces = plate_traces(&log_input());
    traces[0].forward_n.pop();
    let e = PlateStrikesFigure::new(file, traces, WINDOWS_MS.to_vec())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("plate_strikes[0].forward_n") && e.contains("80 entries"),
        "{e}"
    );
    let mut late = plate_traces(&log_input());
    late[0].time_ms = late[0].time_ms.iter().map(|t| t + 100.0).collect();
    let e = PlateStrikesFigure::new(file, late, WINDOWS_MS.to_vec())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("plate_strikes[0].time_ms") && e.contains("contact"),
        "{e}"
    );
    let mut fits = fits();
    let heel = fits[0]
        .markers
        .iter_mut()
        .find(|m| m.label.as_deref() == Some("RHEE"))
        .unwrap();
    heel.point_m[1] = f64::NAN;
    let e = FitsFigure::new(file, fits).unwrap_err().to_string();
    assert!(e.contains("fits[0].markers[RHEE]"), "{e}");
}

#[test]
fn a_shipped_trial_logs_every_plate_sample_and_stays_small() {
    let file = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/gaits/trials/gait-raw.c3d"
    ));
    let t = trial::read(&file).unwrap();
    let frames = t.frames();
    let input = TrialLogInput {
        file: file.clone(),
        frame_times_s: (0..frames).map(|i| t.frame_time_s(i)).collect(),
        markers: t.markers.clone(),
        plane: plane(),
        figures: vec![None; frames],
        angles: vec![None; frames],
        analog_rate_hz: t.analog_rate_hz,
        plates: (0..t.plates.len())
            .map(|i| trial::plate_series(&t, i))
            .collect(),
        strikes: Vec::new(),
    };
    let dir = scratch("trial-shipped");
    let path = write_trial_log(&input, &dir.join("trial.mcap")).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    let c3d = std::fs::metadata(&file).unwrap().len();
    let bytes = std::fs::read(&path).unwrap();
    let stats = mcap::Summary::read(&bytes).unwrap().unwrap().stats.unwrap();
    println!(
        "gait-raw.c3d ({c3d} bytes, {frames} frames, {} analog samples): trial.mcap {size} bytes, {} messages",
        t.analog_samples(),
        stats.message_count
    );
    assert_eq!(
        stats.message_count as usize,
        2 * frames + t.analog_samples()
    );
    let mut json: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        *json.entry(m.channel.topic.clone()).or_default() += m.data.len();
    }
    println!("JSON bytes per channel before compression: {json:?}");
    // The C3D holds every analog channel and marker in binary; the log's JSON is compressed.
    assert!(size < 2 * c3d, "{size} bytes against the C3D's {c3d}");
}

/// The horizontal direction of travel of a trial: the mean marker's displacement over the trial.
fn progression(t: &trial::Trial) -> [f64; 3] {
    let mut d = [0.0; 3];
    for m in &t.markers {
        let valid: Vec<[f64; 3]> = m.positions_m.iter().flatten().copied().collect();
        if let (Some(a), Some(b)) = (valid.first(), valid.last()) {
            d[0] += b[0] - a[0];
            d[1] += b[1] - a[1];
        }
    }
    d
}

#[test]
fn the_shipped_trials_plate_strikes_draw_with_the_plate_impulse() {
    for name in ["gait-raw.c3d", "Walk1.c3d"] {
        let file = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/trials/")).join(name);
        let t = trial::read(&file).unwrap();
        let forward = progression(&t);
        let norm = forward[0].hypot(forward[1]);
        let mut traces = Vec::new();
        for p in 0..t.plates.len() {
            let s = trial::plate_series(&t, p);
            let Some(&(contact, _)) = s.contacts(20.0).first() else {
                continue;
            };
            let dt_ms = 1e3 / t.analog_rate_hz;
            let before = (20.0 / dt_ms).round() as usize;
            let after = ((60.0 / dt_ms).round() as usize).min(s.force_n.len() - 1 - contact);
            let samples = contact.saturating_sub(before)..=contact + after;
            let along = |f: &[f64; 3]| (f[0] * forward[0] + f[1] * forward[1]) / norm;
            traces.push(PlateStrikeTrace {
                title: format!("{name}, plate {p}, {:.3} s", t.analog_time_s(contact)),
                time_ms: samples
                    .clone()
                    .map(|k| (k as f64 - contact as f64) * dt_ms)
                    .collect(),
                forward_n: samples.clone().map(|k| along(&s.force_n[k])).collect(),
                vertical_n: samples.clone().map(|k| s.force_n[k][2]).collect(),
                predictions: Vec::new(),
            });
            // Trapezoids from a sample at contact = the left-rectangle sum plus half the change
            // of force over the window, dt (F(end) − F(0)) / 2: the same impulse two ways.
            let trace = traces.last().unwrap();
            let [_, up] = trace.impulse_curves();
            let from = before.min(contact);
            let rectangles: f64 = trace.vertical_n[from..trace.vertical_n.len() - 1]
                .iter()
                .sum::<f64>()
                * dt_ms
                * 1e-3;
            let end = trace.vertical_n.last().unwrap() - trace.vertical_n[from];
            let trapezoids = rectangles + 0.5 * end * dt_ms * 1e-3;
            let measured = up.last().unwrap().1;
            assert!(
                (measured - trapezoids).abs() < 1e-9 * trapezoids.abs(),
                "{name} plate {p}: {measured} vs {trapezoids} N·s"
            );
            println!(
                "{name} plate {p}: up impulse over 1/10/50 ms {:.3} / {:.3} / {:.3} N·s",
                impulse_at_ms(&up, 1.0).unwrap_or(f64::NAN),
                impulse_at_ms(&up, 10.0).unwrap_or(f64::NAN),
                impulse_at_ms(&up, 50.0).unwrap_or(f64::NAN)
            );
        }
        assert_eq!(traces.len(), 2, "{name}: both plates struck");
        let figure = PlateStrikesFigure::new(&file, traces, WINDOWS_MS.to_vec()).unwrap();
        let dir = scratch(&format!("trial-shipped-figure-{name}"));
        let files = heelstrike::figures::render(&figure, &dir).unwrap();
        assert!(files.iter().all(|f| f.is_file()));
    }
}
