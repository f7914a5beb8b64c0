//! `heelstrike trial` and `sweep --runner trial` end to end: the files the binary writes (the
//! `trial.json` contract, the comparison CSV, the lengths, the model, the MCAP), the strikes
//! against the files' own events and the walking's kinematics, the closed form of each strike
//! against `impulse::analyse` on the same inputs, the measured side against the plate's force,
//! bad input, the trial sweep and its resume, and the built-in trials.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use heelstrike::impulse::{Law, analyse};
use heelstrike::model::Model;
use heelstrike::posture::{Posture, Side};
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::trial::report::{TrialSettings, analyse_trial};
use heelstrike::trial::{self, Trial};
use nalgebra::Vector2;
use serde_json::Value;

const FILES: [&str; 3] = ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"];
const WINDOWS: [&str; 5] = ["1ms", "5ms", "10ms", "20ms", "50ms"];
const ANGLES: [&str; 7] = [
    "trunk_lean_deg",
    "front_hip_deg",
    "front_knee_deg",
    "front_ankle_deg",
    "support_hip_deg",
    "support_knee_deg",
    "support_ankle_deg",
];
const LENGTHS: [&str; 6] = [
    "trunk_m",
    "thigh_m",
    "shank_m",
    "foot_m",
    "ankle_height_m",
    "heel_behind_ankle_m",
];

fn data(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/gaits/trials/")).join(name)
}

/// A fresh empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "heelstrike-trial-job-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the binary in `dir` with `args`.
fn heelstrike(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `heelstrike trial FILE --out DIR extra…`, which must succeed; DIR.
fn run_trial(name: &str, tag: &str, extra: &[&str]) -> PathBuf {
    let dir = temp_dir(&format!("{tag}-{name}"));
    let file = data(name);
    let mut args = vec!["trial", file.to_str().unwrap(), "--out", "out"];
    args.extend_from_slice(extra);
    let o = heelstrike(&dir, &args);
    assert!(o.status.success(), "{name} {extra:?}: {}", stderr(&o));
    dir.join("out")
}

/// Each shipped trial run once through the binary with the defaults (shared by the tests).
fn default_run(name: &str) -> &'static Path {
    static RUNS: OnceLock<HashMap<&'static str, PathBuf>> = OnceLock::new();
    RUNS.get_or_init(|| {
        FILES
            .iter()
            .map(|&n| (n, run_trial(n, "default", &[])))
            .collect()
    })[name]
        .as_path()
}

fn json(file: &Path) -> Value {
    let text = std::fs::read_to_string(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    serde_json::from_str(&text).unwrap()
}

fn report(name: &str) -> Value {
    json(&default_run(name).join("trial.json"))
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn finite(v: &Value, what: &str) -> f64 {
    let x = num(v);
    assert!(x.is_finite(), "{what} = {x}");
    x
}

fn pair(v: &Value) -> [f64; 2] {
    [num(&v[0]), num(&v[1])]
}

fn plate_strikes(r: &Value) -> Vec<&Value> {
    strikes(r)
        .iter()
        .filter(|s| s["detected_by"] == "plate")
        .collect()
}

fn strikes(r: &Value) -> &Vec<Value> {
    r["strikes"].as_array().expect("strikes")
}

fn side(v: &Value) -> Side {
    match v.as_str() {
        Some("left") => Side::Left,
        Some("right") => Side::Right,
        other => panic!("foot {other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// 1. The contract.
// ---------------------------------------------------------------------------------------------

/// One strike's keys and values as the contract has them.
fn check_strike(name: &str, s: &Value) {
    let at = format!("{name} strike at {}", s["time_s"]);
    let time = finite(&s["time_s"], &at);
    assert!(matches!(s["foot"].as_str(), Some("left" | "right")), "{at}");
    let by = s["detected_by"].as_str().expect("detected_by");
    assert!(["plate", "event", "kinematics"].contains(&by), "{at}: {by}");
    assert_eq!(
        by == "plate",
        s["plate"].is_u64(),
        "{at}: plate {}",
        s["plate"]
    );
    let v = pair(&s["heel_velocity_m_per_s"]);
    assert!(v.iter().all(|x| x.is_finite()) && v[1] < 0.0, "{at}: {v:?}");
    let posture = s["posture_deg"].as_object().expect("posture_deg");
    assert_eq!(posture.len(), ANGLES.len(), "{at}: {posture:?}");
    for a in ANGLES {
        finite(&posture[a], &format!("{at} {a}"));
    }
    assert!(
        s["fallbacks"]
            .as_array()
            .unwrap()
            .iter()
            .all(Value::is_string)
    );
    let measured = &s["measured"];
    if by == "plate" {
        for w in WINDOWS {
            let j = pair(&measured["impulse_n_s"][w]);
            assert!(j.iter().all(|x| x.is_finite()), "{at} {w}: {j:?}");
        }
        assert_eq!(
            measured["impulse_n_s"].as_object().unwrap().len(),
            5,
            "{at}"
        );
        let peak = &measured["transient_peak_n"];
        let peak_time = &measured["transient_time_s"];
        assert_eq!(peak.is_null(), peak_time.is_null(), "{at}");
        if !peak.is_null() {
            assert!(finite(peak, &at) > 0.0);
            let t = finite(peak_time, &at);
            assert!(
                (time..time + 0.06 + 1e-9).contains(&t),
                "{at}: transient at {t}"
            );
        }
        assert!(
            finite(&measured["loading_rate_bw_per_s"], &at) > 0.0,
            "{at}"
        );
    } else {
        assert!(
            measured.is_null(),
            "{at}: measured off the plates: {measured}"
        );
    }
    for key in ["laws", "laws_inelastic"] {
        let laws = s[key].as_object().expect(key);
        assert_eq!(laws.len(), Law::ALL.len(), "{at} {key}");
        for law in Law::ALL {
            let l = &laws[law.name()];
            let f = pair(&l["external_n_s"]);
            assert!(
                f.iter().all(|x| x.is_finite()) && f[1] > 0.0,
                "{at} {key}: {l}"
            );
            let internal = l["internal_magnitude_n_s"].as_object().unwrap();
            assert_eq!(internal.len(), 7, "{at} {key}");
            internal
                .values()
                .for_each(|j| assert!(finite(j, &at) >= 0.0));
        }
    }
}

#[test]
fn trial_json_has_the_contract_keys_with_finite_values() {
    for name in FILES {
        let r = report(name);
        assert!(r["file"].as_str().unwrap().ends_with(name), "{}", r["file"]);
        assert!(finite(&r["marker_rate_hz"], name) > 0.0);
        assert!(finite(&r["analog_rate_hz"], name) > finite(&r["marker_rate_hz"], name));
        let f = &r["filter"];
        assert!(f["kind"].is_string(), "{name}: {f}");
        assert_eq!(f["order"], 4, "{name}: the field's default filter");
        assert_eq!(num(&f["cutoff_hz"]), 6.0, "{name}");
        let subject = &r["subject"];
        assert!(finite(&subject["mass_kg"], name) > 0.0);
        let source = subject["mass_source"].as_str().unwrap();
        assert!(["file", "argument", "plates"].contains(&source), "{name}");
        for l in LENGTHS {
            assert!(finite(&subject["lengths"][l], l) > 0.0, "{name} {l}");
        }
        finite(&r["speed_m_per_s"], name);
        finite(&r["cadence_steps_per_min"], name);
        assert!(!plate_strikes(&r).is_empty(), "{name}: no plate strike");
        strikes(&r).iter().for_each(|s| check_strike(name, s));
    }
}

/// `trial_comparison.csv`: one row per plate strike × law × restitution (e and 0), its
/// prediction the strike's law in `trial.json` and its measured columns the strike's windows.
#[test]
fn the_comparison_csv_has_one_row_per_plate_strike_law_and_restitution() {
    for name in FILES {
        let r = report(name);
        let text = std::fs::read_to_string(default_run(name).join("trial_comparison.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |k: &str| {
            header
                .iter()
                .position(|h| *h == k)
                .unwrap_or_else(|| panic!("{k}"))
        };
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
        let plate = plate_strikes(&r);
        assert_eq!(rows.len(), plate.len() * Law::ALL.len() * 2, "{name}");
        let e = num(&r["restitution"]);
        for s in &plate {
            let time = num(&s["time_s"]);
            for law in Law::ALL {
                for (restitution, key) in [(e, "laws"), (0.0, "laws_inelastic")] {
                    let row = rows
                        .iter()
                        .find(|row| {
                            row[col("law")] == law.name()
                                && row[col("time_s")].parse::<f64>().unwrap() == time
                                && row[col("restitution")].parse::<f64>().unwrap() == restitution
                        })
                        .unwrap_or_else(|| {
                            panic!("{name}: no row {time} {} {restitution}", law.name())
                        });
                    let value = |k: &str| row[col(k)].parse::<f64>().unwrap();
                    let predicted = pair(&s[key][law.name()]["external_n_s"]);
                    assert_eq!(value("predicted_forward_n_s"), predicted[0]);
                    assert_eq!(value("predicted_up_n_s"), predicted[1]);
                    let up_1ms = pair(&s["measured"]["impulse_n_s"]["1ms"])[1];
                    assert_eq!(value("measured_1ms_up_n_s"), up_1ms);
                }
            }
        }
    }
}

fn model_lengths(m: &Model) -> [f64; 6] {
    [
        m.trunk.length_m,
        m.thigh.length_m,
        m.shank.length_m,
        m.foot.length_m,
        m.foot.ankle_height_m,
        m.foot.heel_behind_ankle_m,
    ]
}

/// `lengths.toml` through `winter-model --lengths … --mass …` gives the body the analysis used:
/// the segment lengths of `model.toml` (both rounded to the same micrometre by the generator).
#[test]
fn lengths_toml_feeds_winter_model_and_gives_model_toml_lengths() {
    for name in FILES {
        let out = default_run(name);
        let r = report(name);
        let mass = format!("{}", num(&r["subject"]["mass_kg"]));
        let made = out.join("from_lengths.toml");
        let o = heelstrike(
            out,
            &[
                "winter-model",
                "--lengths",
                "lengths.toml",
                "--mass",
                &mass,
                "--out",
                made.to_str().unwrap(),
            ],
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let generated = Model::load(&made).unwrap();
        let used = Model::load(&out.join("model.toml")).unwrap();
        let (a, b) = (model_lengths(&generated), model_lengths(&used));
        for (k, l) in LENGTHS.iter().enumerate() {
            assert!(
                (a[k] - b[k]).abs() <= 1e-12,
                "{name} {l}: {} vs {}",
                a[k],
                b[k]
            );
            let reported = num(&r["subject"]["lengths"][l]);
            assert!((reported - b[k]).abs() <= 1e-12, "{name} {l}");
        }
        assert!((generated.total_mass() - used.total_mass()).abs() < 1e-4);
    }
}

/// `trial.mcap` opens with the `mcap` crate and holds the trial's channels: every strike on
/// `/strikes`, the scene and the frame transform at each marker frame, the plates at each analog
/// sample, the angles at the frames that have them.
#[test]
fn the_mcap_opens_and_holds_the_trial_channels() {
    for name in FILES {
        let bytes = std::fs::read(default_run(name).join("trial.mcap")).unwrap();
        let mut count: BTreeMap<String, usize> = BTreeMap::new();
        for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
            let m = message.expect("a message");
            *count.entry(m.channel.topic.clone()).or_default() += 1;
        }
        let t = trial::read(&data(name)).unwrap();
        for topic in heelstrike::log::TrialTopic::ALL {
            assert!(
                count.get(topic.name()).copied().unwrap_or(0) > 0,
                "{name}: {count:?}"
            );
        }
        assert_eq!(count["/strikes"], strikes(&report(name)).len(), "{name}");
        assert_eq!(
            count["/scene"],
            t.frames(),
            "{name}: a scene per marker frame"
        );
        assert_eq!(count["/tf"], t.frames(), "{name}");
        assert_eq!(
            count["/plates"],
            t.analog_samples(),
            "{name}: plates at the analog rate"
        );
        assert!(
            count["/joints"] <= t.frames(),
            "{name}: angles at the frames that have them"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 2. The foot and the time of each plate strike; speed and cadence.
// ---------------------------------------------------------------------------------------------

/// The file's own foot-strike events, read here from the labels and contexts the two systems
/// write (Vicon: `Foot Strike` in context `Left`/`Right`; Motion Analysis: an empty label in
/// context `LHS`/`RHS`, or those as the label).
fn foot_strike_events(t: &Trial) -> Vec<(Side, f64)> {
    t.events
        .iter()
        .filter_map(|e| {
            let (label, context) = (e.label.to_lowercase(), e.context.to_lowercase());
            let code = if label.is_empty() { &context } else { &label };
            let foot = if label.contains("strike") {
                match context.as_str() {
                    "left" => Side::Left,
                    "right" => Side::Right,
                    _ => return None,
                }
            } else {
                match code.as_str() {
                    "lhs" => Side::Left,
                    "rhs" => Side::Right,
                    _ => return None,
                }
            };
            Some((foot, e.time_s))
        })
        .collect()
}

#[test]
fn every_plate_strike_is_on_the_foot_and_at_the_time_of_the_files_event() {
    for name in ["gait-pig.c3d", "Walk1.c3d"] {
        let r = report(name);
        let t = trial::read(&data(name)).unwrap();
        let events = foot_strike_events(&t);
        assert!(events.len() >= 2, "{name}: {:?}", t.events);
        let frame_s = 1.0 / t.marker_rate_hz;
        for s in plate_strikes(&r) {
            let time = num(&s["time_s"]);
            let (foot, at) = events
                .iter()
                .min_by(|a, b| (a.1 - time).abs().total_cmp(&(b.1 - time).abs()))
                .copied()
                .unwrap();
            assert!(
                (at - time).abs() <= frame_s + 1e-9,
                "{name}: plate strike {time:.4} s, nearest event {at:.4} s"
            );
            assert_eq!(
                side(&s["foot"]),
                foot,
                "{name}: plate strike at {time:.4} s"
            );
        }
    }
}

/// The first label of `labels` that holds data.
fn marker_path<'a>(t: &'a Trial, labels: &[&str]) -> &'a [Option<[f64; 3]>] {
    labels
        .iter()
        .filter_map(|l| t.marker(l))
        .find(|m| !m.is_empty())
        .unwrap_or_else(|| panic!("{}: none of {labels:?}", t.file.display()))
        .positions_m
        .as_slice()
}

/// The heel (or, where the heel markers are empty, the ankle) of each foot, lab frame.
fn heel_paths(t: &Trial) -> [&[Option<[f64; 3]>]; 2] {
    [
        marker_path(t, &["LHEE", "LANK"]),
        marker_path(t, &["RHEE", "RANK"]),
    ]
}

fn forward(p: [f64; 3], progression: [f64; 3]) -> f64 {
    (0..3).map(|k| p[k] * progression[k]).sum()
}

/// Speed two ways: the pelvis's mean forward speed (`speed_m_per_s`) and the mean step length
/// (forward distance from one foot's landing to the other's: each heel, from the raw markers,
/// at its own strike) × the cadence. Steady walking makes them equal up to the step-to-step
/// variation of a short trial (steps differ by a few per cent, so within 5 %); both in the
/// range of adult walking.
#[test]
fn speed_is_step_length_times_cadence_and_plausible() {
    for name in FILES {
        let r = report(name);
        let t = trial::read(&data(name)).unwrap();
        let progression = [0, 1, 2].map(|k| num(&r["progression"][k]));
        let heels = heel_paths(&t);
        let all = strikes(&r);
        let mut steps = Vec::new();
        // Where a foot lands: its heel at its own strike (the frame nearest the contact).
        let landing = |s: &Value| {
            let frame = (num(&s["time_s"]) * t.marker_rate_hz).round() as usize;
            let foot = if side(&s["foot"]) == Side::Left { 0 } else { 1 };
            heels[foot][frame].map(|p| forward(p, progression))
        };
        for w in all.windows(2).filter(|w| w[0]["foot"] != w[1]["foot"]) {
            if let (Some(from), Some(to)) = (landing(&w[0]), landing(&w[1])) {
                steps.push(to - from);
            }
        }
        assert!(!steps.is_empty(), "{name}: no step between strikes");
        let step_m = steps.iter().sum::<f64>() / steps.len() as f64;
        let cadence = num(&r["cadence_steps_per_min"]);
        let speed = num(&r["speed_m_per_s"]);
        let from_steps = step_m * cadence / 60.0;
        assert!((0.8..=1.8).contains(&speed), "{name}: speed {speed}");
        assert!((0.8..=1.8).contains(&from_steps), "{name}: {from_steps}");
        assert!(
            (80.0..=140.0).contains(&cadence),
            "{name}: cadence {cadence}"
        );
        assert!(
            (from_steps - speed).abs() <= 0.05 * speed,
            "{name}: pelvis {speed:.3} m/s, steps {step_m:.3} m × {cadence:.1}/min = {from_steps:.3} m/s"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 3. The closed form two ways, and its limiting cases.
// ---------------------------------------------------------------------------------------------

/// The posture of `posture_deg`, rad.
fn posture_of(s: &Value) -> Posture {
    let a = |k: &str| num(&s["posture_deg"][k]).to_radians();
    Posture {
        trunk_lean: a("trunk_lean_deg"),
        front_hip: a("front_hip_deg"),
        front_knee: a("front_knee_deg"),
        front_ankle: a("front_ankle_deg"),
        support_hip: a("support_hip_deg"),
        support_knee: a("support_knee_deg"),
        support_ankle: a("support_ankle_deg"),
    }
}

/// A scenario of one trial strike: the body of `model.toml`, the strike's posture (as
/// measured, not closed), heel velocity and foot, on the ground.
fn scenario_of(model: &Model, s: &Value, restitution: f64, friction: f64) -> Scenario {
    let v = pair(&s["heel_velocity_m_per_s"]);
    Scenario {
        file: PathBuf::from("trial strike"),
        model: model.clone(),
        front: side(&s["foot"]),
        posture: posture_of(s),
        solved: None,
        surface: Surface::Ground,
        heel_velocity: Vector2::new(v[0], v[1]),
        belt_velocity: Vector2::zeros(),
        restitution,
        friction,
        laws: Law::ALL.to_vec(),
    }
}

fn relative(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn trial_laws_equal_impulse_analyse_on_the_same_strike() {
    for name in FILES {
        let r = report(name);
        let model = Model::load(&default_run(name).join("model.toml")).unwrap();
        let (e, mu) = (num(&r["restitution"]), num(&r["friction"]));
        for s in strikes(&r) {
            for (key, restitution) in [("laws", e), ("laws_inelastic", 0.0)] {
                let a = analyse(&scenario_of(&model, s, restitution, mu));
                for law in Law::ALL {
                    let at = format!("{name} {} {key} {}", s["time_s"], law.name());
                    let ours = &s[key][law.name()];
                    let theirs = &a.laws[law.name()];
                    let scale = theirs.external.magnitude;
                    let f = pair(&ours["external_n_s"]);
                    for k in 0..2 {
                        let d = relative(f[k], theirs.external.vector[k], scale);
                        assert!(d <= 1e-9, "{at}: {f:?} vs {:?}", theirs.external.vector);
                    }
                    for (joint, j) in &theirs.internal {
                        let mine = num(&ours["internal_magnitude_n_s"][joint]);
                        let d = relative(mine, j.magnitude, scale);
                        assert!(d <= 1e-9, "{at} {joint}: {mine} vs {}", j.magnitude);
                    }
                }
            }
        }
    }
}

/// Eq (10): the normal law's impulse is −(1 + e) v_n / K_nn, linear in 1 + e.
#[test]
fn the_normal_law_scales_with_one_plus_e() {
    for name in FILES {
        let r = report(name);
        let e = num(&r["restitution"]);
        assert!(
            e > 0.0,
            "{name}: the default restitution is the paper's ground e"
        );
        for s in strikes(&r) {
            let at_e = pair(&s["laws"]["normal"]["external_n_s"])[1];
            let at_0 = pair(&s["laws_inelastic"]["normal"]["external_n_s"])[1];
            assert!(
                relative(at_e, (1.0 + e) * at_0, at_e) <= 1e-12,
                "{name} {}: {at_e} vs (1 + {e}) × {at_0}",
                s["time_s"]
            );
        }
    }
}

/// The generalised mass matrix is linear in the segment masses and inertias, so at fixed
/// lengths, posture and heel velocity every law's impulse is proportional to the body mass.
/// Through the binary (`--mass m` and `--mass 2m`) within the model file's rounding of masses
/// and inertias to 1e-6 (relative ≤ 1e-4 on the 0.009 kg·m² foot); in memory exactly.
#[test]
fn twice_the_mass_doubles_every_impulse() {
    let name = "Walk1.c3d";
    let light = run_trial(
        name,
        "mass-70",
        &["--mass", "70", "--no-mcap", "--no-figures"],
    );
    let heavy = run_trial(
        name,
        "mass-140",
        &["--mass", "140", "--no-mcap", "--no-figures"],
    );
    let (a, b) = (
        json(&light.join("trial.json")),
        json(&heavy.join("trial.json")),
    );
    assert_eq!(a["subject"]["mass_source"], "argument");
    assert_eq!(a["subject"]["lengths"], b["subject"]["lengths"]);
    assert_eq!(strikes(&a).len(), strikes(&b).len());
    for (sa, sb) in strikes(&a).iter().zip(strikes(&b)) {
        assert_eq!(sa["heel_velocity_m_per_s"], sb["heel_velocity_m_per_s"]);
        for key in ["laws", "laws_inelastic"] {
            for law in Law::ALL {
                let (fa, fb) = (
                    pair(&sa[key][law.name()]["external_n_s"]),
                    pair(&sb[key][law.name()]["external_n_s"]),
                );
                let scale = fa[0].hypot(fa[1]);
                for k in 0..2 {
                    let d = relative(fb[k], 2.0 * fa[k], 2.0 * scale);
                    assert!(d <= 1e-4, "{key} {}: {fb:?} vs 2 × {fa:?}", law.name());
                }
            }
        }
    }
    let model = Model::load(&light.join("model.toml")).unwrap();
    let mut doubled = model.clone();
    for seg in [&mut doubled.trunk, &mut doubled.thigh, &mut doubled.shank] {
        seg.mass_kg *= 2.0;
        seg.inertia_kg_m2 *= 2.0;
    }
    doubled.foot.mass_kg *= 2.0;
    doubled.foot.inertia_kg_m2 *= 2.0;
    let s = &strikes(&a)[0];
    let (one, two) = (
        analyse(&scenario_of(&model, s, 0.8, 0.8)),
        analyse(&scenario_of(&doubled, s, 0.8, 0.8)),
    );
    for law in Law::ALL {
        let (f1, f2) = (
            &one.laws[law.name()].external,
            &two.laws[law.name()].external,
        );
        for k in 0..2 {
            let d = relative(f2.vector[k], 2.0 * f1.vector[k], 2.0 * f1.magnitude);
            assert!(
                d <= 1e-12,
                "{}: {:?} vs {:?}",
                law.name(),
                f2.vector,
                f1.vector
            );
        }
    }
    for dir in [light, heavy] {
        let _ = std::fs::remove_dir_all(dir.parent().unwrap());
    }
}

// ---------------------------------------------------------------------------------------------
// 4. The measured side against independent figures.
// ---------------------------------------------------------------------------------------------

/// On `Walk1.c3d` (real heel markers) the heel comes down at 0.09–0.26 m/s over the two frames
/// before each plate contact (DESIGN.md, from an independent reader); here from the raw heel
/// marker read by the library (backward difference over the last two frames before contact,
/// forward along the trial's progression), which is also `trial.json`'s value.
#[test]
fn the_heel_comes_down_as_an_independent_reading_has_it() {
    let name = "Walk1.c3d";
    let r = report(name);
    let t = trial::read(&data(name)).unwrap();
    let heels = heel_paths(&t);
    for s in plate_strikes(&r) {
        let time = num(&s["time_s"]);
        let k = (time * t.marker_rate_hz + 1e-9).floor() as usize;
        let heel = heels[if side(&s["foot"]) == Side::Left { 0 } else { 1 }];
        let (a, b) = (heel[k - 1].unwrap(), heel[k].unwrap());
        let down = -(b[2] - a[2]) * t.marker_rate_hz;
        let reported = -pair(&s["heel_velocity_m_per_s"])[1];
        // Two routes to the same backward difference: the raw marker here, the fit's there.
        let progression = [0, 1, 2].map(|k| num(&r["progression"][k]));
        let ahead = (forward(b, progression) - forward(a, progression)) * t.marker_rate_hz;
        let v = pair(&s["heel_velocity_m_per_s"]);
        assert!(
            (ahead - v[0]).abs() <= 1e-9 * v[0].abs(),
            "{ahead} vs {}",
            v[0]
        );
        assert!(
            (down - reported).abs() <= 1e-9 * down,
            "{down} vs {reported}"
        );
        for (what, v) in [("raw marker", down), ("trial.json", reported)] {
            assert!(
                (0.09..=0.26).contains(&v),
                "{name} {time:.4} s: {what} {v:.3} m/s"
            );
        }
    }
}

/// The 1 ms impulse is the force at contact × 1 ms within the interpolation error: the force
/// changes by at most its largest slope over the window × 1 ms, so the integral differs from
/// F(contact) × 1 ms by at most half of that × 1 ms.
#[test]
fn the_1ms_impulse_is_the_contact_force_times_1ms() {
    let name = "Walk1.c3d";
    let r = report(name);
    let t = trial::read(&data(name)).unwrap();
    let rate = t.analog_rate_hz;
    for s in plate_strikes(&r) {
        let series = trial::plate_series(&t, s["plate"].as_u64().unwrap() as usize);
        let fz: Vec<f64> = series.force_n.iter().map(|f| f[2]).collect();
        let time = num(&s["time_s"]);
        let x = time * rate;
        let k = x.floor() as usize;
        let at_contact = fz[k] + (fz[k + 1] - fz[k]) * (x - k as f64);
        let last = ((time + 1e-3) * rate).ceil() as usize;
        let slope = (k..last)
            .map(|i| (fz[i + 1] - fz[i]).abs() * rate)
            .fold(0.0, f64::max);
        let bound = 0.5 * slope * 1e-6;
        let measured = pair(&s["measured"]["impulse_n_s"]["1ms"])[1];
        assert!(
            (measured - at_contact * 1e-3).abs() <= bound + 1e-12,
            "{name} {time:.4} s: {measured} N·s vs {at_contact} N × 1 ms (bound {bound})"
        );
        // Contact is the threshold crossing: the force there is the threshold.
        let threshold = num(&r["threshold_n"]);
        assert!(
            (at_contact - threshold).abs() < 1e-6 * threshold,
            "{at_contact}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Bad input.
// ---------------------------------------------------------------------------------------------

/// `heelstrike trial ARGS` must fail cleanly: exit code 1 or 2 (never a panic's 101), no
/// panic message, stderr naming every one of `parts`.
fn refuses(dir: &Path, args: &[&str], parts: &[&str]) {
    let o = heelstrike(dir, args);
    let err = stderr(&o);
    let code = o.status.code();
    assert!(
        matches!(code, Some(1 | 2)),
        "{args:?}: exit {code:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for p in parts {
        assert!(err.contains(p), "{args:?}: `{p}` not in: {err}");
    }
}

#[test]
fn bad_files_and_arguments_through_the_binary_are_clear_errors() {
    let dir = temp_dir("bad-files");
    std::fs::write(dir.join("notes.c3d"), "not motion capture\n").unwrap();
    let bytes = std::fs::read(data("Walk1.c3d")).unwrap();
    std::fs::write(dir.join("cut.c3d"), &bytes[..2048]).unwrap();
    let walk = data("Walk1.c3d");
    let raw = data("gait-raw.c3d");
    let (walk, raw) = (walk.to_str().unwrap(), raw.to_str().unwrap());
    refuses(&dir, &["trial", "notes.c3d"], &["notes.c3d", "not a C3D"]);
    refuses(&dir, &["trial", "cut.c3d"], &["cut.c3d", "cut short"]);
    refuses(
        &dir,
        &["trial", walk, "--mass", "5000"],
        &["--mass", "5000"],
    );
    refuses(
        &dir,
        &["trial", raw, "--cutoff", "30", "--out", "o"],
        &["gait-raw.c3d", "cutoff_hz", "30", "25"],
    );
    assert!(
        !dir.join("o/trial.json").exists(),
        "nothing written on an error"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn builtin_map() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/markers.toml")).unwrap()
}

#[test]
fn a_bad_marker_map_names_the_landmark_labels_or_field() {
    let dir = temp_dir("bad-map");
    let walk = data("Walk1.c3d");
    let walk = walk.to_str().unwrap();
    let missing = builtin_map().replacen("knee = [\"LKNE\"]", "knee = [\"LKNEX\", \"LFEMEPI\"]", 1);
    assert_ne!(missing, builtin_map(), "the edit applies");
    std::fs::write(dir.join("missing.toml"), missing).unwrap();
    refuses(
        &dir,
        &["trial", walk, "--markers", "missing.toml", "--out", "o"],
        &["Walk1.c3d", "left.knee", "LKNEX", "LFEMEPI"],
    );
    let unknown = builtin_map().replacen("[left]\n", "[left]\nelbow = [\"LELB\"]\n", 1);
    assert_ne!(unknown, builtin_map(), "the edit applies");
    std::fs::write(dir.join("unknown.toml"), unknown).unwrap();
    refuses(
        &dir,
        &["trial", walk, "--markers", "unknown.toml", "--out", "o"],
        &["unknown.toml", "elbow"],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn settings(mass_kg: Option<f64>) -> TrialSettings {
    TrialSettings::load(None, None, mass_kg, 0.8, 0.8, 6.0).unwrap()
}

fn read(name: &str) -> Trial {
    trial::read(&data(name)).unwrap()
}

#[test]
fn a_trial_without_plates_is_a_clear_error() {
    for name in FILES {
        let mut t = read(name);
        t.plates.clear();
        let e = analyse_trial(t, &settings(Some(70.0)))
            .err()
            .expect("an error");
        let message = e.to_string();
        assert!(
            message.contains(name) && message.contains("FORCE_PLATFORM"),
            "{message}"
        );
    }
}

/// Zeroed plate channels: no plate strike, each plate skipped with its reason, no measured
/// side at all (so no zero impulse), the strikes from events and heel paths still analysed.
#[test]
fn zeroed_plates_give_no_plate_strikes_and_no_zero_impulses() {
    for name in FILES {
        let mut t = read(name);
        let plates = t.plates.len();
        for p in 0..plates {
            for c in t.plates[p].channels.clone() {
                t.analog[c].iter_mut().for_each(|x| *x = 0.0);
            }
        }
        let a = analyse_trial(t, &settings(Some(70.0))).unwrap_or_else(|e| panic!("{name}: {e}"));
        let r = &a.report;
        assert!(
            r.strikes
                .iter()
                .all(|s| s.plate.is_none() && s.measured.is_none())
        );
        assert!(
            !r.strikes.is_empty(),
            "{name}: the events and heel paths remain"
        );
        for p in 1..=plates {
            assert!(
                r.skipped
                    .iter()
                    .any(|s| s.contains(&format!("plate {p}")) && s.contains("no contact")),
                "{name}: plate {p} not said: {:?}",
                r.skipped
            );
        }
    }
}

/// The heel marker emptied over the frames around one plate strike: that strike is skipped
/// with a reason naming the marker and its own foot; the other plate strike is analysed as
/// before. (The mass is given: the plates' estimate needs both plate strikes' feet.)
#[test]
fn a_marker_gap_at_a_strike_skips_that_strike_naming_the_marker() {
    let name = "Walk1.c3d";
    let whole = analyse_trial(read(name), &settings(Some(90.0)))
        .unwrap()
        .report;
    let plate: Vec<_> = whole.strikes.iter().filter(|s| s.plate.is_some()).collect();
    let (gap, kept) = (plate[0], plate[1]);
    let label = if gap.foot == Side::Left {
        "LHEE"
    } else {
        "RHEE"
    };
    let mut t = read(name);
    let frame = (gap.time_s * t.marker_rate_hz).round() as usize;
    let marker = t.markers.iter_mut().find(|m| m.label == label).unwrap();
    for i in frame - 3..=frame + 3 {
        marker.positions_m[i] = None;
    }
    let r = analyse_trial(t, &settings(Some(90.0)))
        .unwrap_or_else(|e| panic!("{e}"))
        .report;
    assert!(
        r.strikes
            .iter()
            .all(|s| (s.time_s - gap.time_s).abs() > 0.05),
        "the strike at {:.4} s was analysed through the gap",
        gap.time_s
    );
    let reason = r
        .skipped
        .iter()
        .find(|s| s.contains(&format!("{:.4}", gap.time_s)))
        .unwrap_or_else(|| panic!("no reason for {:.4}: {:?}", gap.time_s, r.skipped));
    assert!(reason.contains(label), "the reason names {label}: {reason}");
    // The foot on the plate is still the one whose heel went missing (the file's event says
    // so, and the other heel is most of a step from the centre of pressure): one missing heel
    // marker must not hand the strike to the other foot.
    let foot = if gap.foot == Side::Left {
        "left"
    } else {
        "right"
    };
    assert!(
        reason.starts_with(&format!("{foot} strike")),
        "the skipped strike keeps its foot ({foot}): {reason}"
    );
    let same = r
        .strikes
        .iter()
        .find(|s| s.plate == kept.plate)
        .expect("the other plate strike is analysed");
    assert_eq!(same.time_s, kept.time_s);
    assert_eq!(same.heel_velocity_m_per_s, kept.heel_velocity_m_per_s);
}

// ---------------------------------------------------------------------------------------------
// 6. The trial sweep.
// ---------------------------------------------------------------------------------------------

/// The rows of `summary.csv` by column name.
fn summary_rows(file: &Path) -> Vec<BTreeMap<String, String>> {
    let text = std::fs::read_to_string(file).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .map(|line| {
            // Quoted fields (the run's note, a failure's message) may hold commas.
            let mut fields = Vec::new();
            let (mut field, mut quoted) = (String::new(), false);
            for c in line.chars() {
                match c {
                    '"' => quoted = !quoted,
                    ',' if !quoted => fields.push(std::mem::take(&mut field)),
                    _ => field.push(c),
                }
            }
            fields.push(field);
            header.iter().cloned().zip(fields).collect()
        })
        .collect()
}

#[test]
fn a_trial_sweep_reports_a_bad_file_and_resumes_the_rest() {
    let dir = temp_dir("sweep");
    std::fs::write(dir.join("broken.c3d"), "not motion capture\n").unwrap();
    let files: Vec<String> = FILES
        .iter()
        .map(|n| data(n).display().to_string())
        .collect();
    let mut args = vec!["sweep", "--runner", "trial", "--out", "sw", "--trials"];
    args.extend(files.iter().map(String::as_str));
    args.push("broken.c3d");
    let first = heelstrike(&dir, &args);
    assert_eq!(first.status.code(), Some(4), "{}", stderr(&first));
    let summary = dir.join("sw/summary.csv");
    let bytes = std::fs::read(&summary).unwrap();
    let rows = summary_rows(&summary);
    let failed: Vec<_> = rows.iter().filter(|r| r["status"] == "failed").collect();
    assert_eq!(failed.len(), 1, "{rows:?}");
    assert!(failed[0]["id"].contains("broken"), "{:?}", failed[0]);
    assert!(
        failed[0]["cause"].contains("broken.c3d") && failed[0]["cause"].contains("not a C3D"),
        "{:?}",
        failed[0]
    );
    for name in FILES {
        let stem = Path::new(name)
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .to_lowercase();
        let runs: Vec<_> = rows.iter().filter(|r| r["id"].contains(&stem)).collect();
        assert_eq!(runs.len(), Law::ALL.len(), "{name}: one row per law");
        let speed = num(&report(name)["speed_m_per_s"]);
        for r in runs {
            assert_eq!(r["status"], "completed", "{name}: {r:?}");
            let swept: f64 = r["speed_m_per_s"].parse().unwrap();
            assert!(
                relative(swept, speed, speed) <= 1e-12,
                "{name}: {swept} vs {speed}"
            );
        }
    }
    let second = heelstrike(&dir, &args);
    assert_eq!(second.status.code(), Some(4), "{}", stderr(&second));
    assert!(stderr(&second).contains("3 resumed"), "{}", stderr(&second));
    assert_eq!(
        std::fs::read(&summary).unwrap(),
        bytes,
        "summary.csv changed on resume"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn trials_without_the_trial_runner_are_an_error_naming_trials() {
    let dir = temp_dir("sweep-no-runner");
    let walk = data("Walk1.c3d");
    let o = heelstrike(
        &dir,
        &["sweep", "--trials", walk.to_str().unwrap(), "--out", "sw"],
    );
    assert!(matches!(o.status.code(), Some(1 | 2)), "{}", stderr(&o));
    assert!(stderr(&o).contains("trials") && !stderr(&o).contains("panicked"));
    assert!(!dir.join("sw/summary.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------------------------
// 7. The built-in trials.
// ---------------------------------------------------------------------------------------------

#[test]
fn a_shipped_trial_runs_from_an_empty_folder() {
    let dir = temp_dir("anywhere");
    let o = heelstrike(&dir, &["trial", "gaits/trials/gait-pig.c3d", "--out", "D"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let built_in = json(&dir.join("D/trial.json"));
    let from_disk = report("gait-pig.c3d");
    assert_eq!(
        built_in["strikes"], from_disk["strikes"],
        "the built-in copy is the file"
    );
    assert!(dir.join("D/trial.mcap").exists() && dir.join("D/figures").is_dir());
    let _ = std::fs::remove_dir_all(&dir);
}
