//! The model format is general: a body generated from Winter's anthropometric table loads,
//! validates and runs through the whole analysis.
//!
//! Invariants pinned here: the generated model's segment masses sum to the given body mass and its
//! hip height is Winter's 0.530 H (to the generator's 1e-6 rounding); the shipped generated model
//! file is the generator's output; writing a model with `heelstrike winter-model` and loading the
//! file gives the same model; the analysis on it passes its own checks, from a file through the
//! binary too (JSON with the documented keys); and dimensional analysis on exactly scaled bodies:
//! for a fixed posture and heel velocity every impulse is proportional to body mass and independent
//! of size (M ∝ m L², J ∝ L, so K = J M⁻¹ Jᵀ ∝ 1/m), while the S matrices and impulse measures
//! depend on neither.

use heelstrike::impulse::{Law, analyse};
use heelstrike::model::{Model, winter_model};
use heelstrike::posture::{Posture, PostureAngle, Side, close_posture};
use heelstrike::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-winter-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn winter_posture(model: &Model) -> Posture {
    let r = [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20].map(f64::to_radians);
    let p = Posture::from_radians(r);
    close_posture(model, p, Some(PostureAngle::TrunkLean)).expect("Winter posture closes")
}

fn scenario(model: Model, surface: Surface) -> Scenario {
    let posture = winter_posture(&model);
    let belt = if surface == Surface::Ground {
        0.0
    } else {
        -1.2
    };
    Scenario {
        file: PathBuf::from("<winter>"),
        model,
        front: Side::Left,
        posture,
        solved: Some(PostureAngle::TrunkLean),
        surface,
        heel_velocity: Vector2::new(1.2 + belt, -0.15),
        belt_velocity: Vector2::new(belt, 0.0),
        restitution: 0.8,
        friction: 0.8,
        laws: Law::ALL.to_vec(),
    }
}

#[test]
fn generated_model_is_valid_and_sums_to_the_body_mass() {
    for (height, mass) in [(1.75, 70.0), (1.55, 48.0), (1.95, 110.0)] {
        let model = winter_model(height, mass).expect("generated model");
        model.validate(Path::new("<generated>")).expect("validates");
        // Seven segment masses, each rounded to 1e-6 kg by the generator.
        assert!((model.total_mass() - mass).abs() <= 7.0 * 0.5e-6 + 1e-12 * mass);
        let hip = model.thigh.length_m + model.shank.length_m + model.foot.ankle_height_m;
        assert!((hip - 0.530 * height).abs() <= 3.0 * 0.5e-6 + 1e-12);
        assert_eq!(model.height_m, height);
    }
    for (h, m) in [
        (0.0, 70.0),
        (1.75, -1.0),
        (f64::NAN, 70.0),
        (1.75, f64::INFINITY),
    ] {
        let err = winter_model(h, m).expect_err("bad arguments are rejected");
        assert!(
            err.to_string().contains("must be a finite number > 0"),
            "{err}"
        );
    }
}

#[test]
fn analysis_runs_on_the_generated_model() {
    let model = winter_model(1.75, 70.0).expect("generated model");
    for surface in [
        Surface::Ground,
        Surface::BeltKinematic,
        Surface::BeltInertial { mass_kg: 30.0 },
    ] {
        let s = scenario(model.clone(), surface);
        s.validate().expect("valid");
        let a = analyse(&s);
        assert_eq!(a.laws.len(), Law::ALL.len());
        assert!(a.checks.momentum_residual <= 1e-12, "{:?}", a.checks);
        assert!(
            a.checks.internal_routes_difference <= 1e-12,
            "{:?}",
            a.checks
        );
        assert!(a.checks.joint_moment_residual <= 1e-12, "{:?}", a.checks);
        for law in ["normal", "engine"] {
            let r = &a.laws[law];
            assert!(r.external.normal > 0.0);
            assert!(r.kinetic_energy_after <= r.kinetic_energy_before);
            assert!((r.heel_velocity_after_relative[1] - 0.8 * 0.15).abs() <= 1e-12);
        }
        let mass: f64 = a.segments.iter().map(|s| s.mass_kg).sum();
        assert!((mass - model.total_mass()).abs() <= 1e-12);
    }
}

/// The model with every mass × `k` and every length × `s` (inertias × k s²), exactly.
fn scaled(model: &Model, k: f64, s: f64) -> Model {
    let mut m = model.clone();
    for seg in [&mut m.trunk, &mut m.thigh, &mut m.shank] {
        seg.length_m *= s;
        seg.mass_kg *= k;
        seg.inertia_kg_m2 *= k * s * s;
    }
    let f = &mut m.foot;
    f.length_m *= s;
    f.mass_kg *= k;
    f.inertia_kg_m2 *= k * s * s;
    f.ankle_height_m *= s;
    f.heel_behind_ankle_m *= s;
    m.height_m *= s;
    m
}

#[test]
fn impulses_scale_with_mass_and_not_with_size() {
    let model = winter_model(1.75, 70.0).expect("model");
    let base = analyse(&scenario(model.clone(), Surface::Ground));
    for (k, s) in [(2.0, 1.0), (1.0, 0.85), (0.5, 1.15), (1.6, 1.1)] {
        let a = analyse(&scenario(scaled(&model, k, s), Surface::Ground));
        for (law, b) in &base.laws {
            let r = &a.laws[law];
            let tol = 1e-10 * b.external.magnitude * k;
            for c in 0..2 {
                assert!(
                    (r.external.vector[c] - k * b.external.vector[c]).abs() <= tol,
                    "{law} at mass × {k}, size × {s}: {:?} vs {:?}",
                    r.external.vector,
                    b.external.vector
                );
            }
            for (joint, bi) in &b.internal {
                for c in 0..2 {
                    assert!((r.internal[joint].vector[c] - k * bi.vector[c]).abs() <= tol);
                }
            }
            for c in 0..2 {
                let d = r.heel_velocity_after_relative[c] - b.heel_velocity_after_relative[c];
                assert!(d.abs() <= 1e-10);
            }
            let ke = k * b.kinetic_energy_before;
            assert!((r.kinetic_energy_before - ke).abs() <= 1e-10 * ke);
        }
        for (joint, w) in &base.impulse_measure.joints {
            assert!((a.impulse_measure.joints[joint] - w).abs() <= 1e-10);
        }
    }
}

#[test]
fn shipped_generated_model_is_the_generators_output() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/winter_1p81m_82kg.toml");
    let shipped = Model::load(&file).expect("the shipped Winter model loads");
    assert_eq!(shipped, winter_model(1.81, 82.0).expect("model"));
    let a = analyse(&scenario(shipped, Surface::BeltKinematic));
    assert!(a.checks.internal_routes_difference <= 1e-12);
}

#[test]
fn generated_model_file_round_trips_and_runs_through_the_binary() {
    let bin = env!("CARGO_BIN_EXE_heelstrike");
    let dir = temp_dir("binary");
    let model_file = dir.join("winter_175_70.toml");
    let out = Command::new(bin)
        .args(["winter-model", "--height", "1.75", "--mass", "70", "--out"])
        .arg(&model_file)
        .output()
        .expect("run heelstrike");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let loaded = Model::load(&model_file).expect("the generated file loads");
    assert_eq!(loaded, winter_model(1.75, 70.0).expect("model"));

    let scenario_file = dir.join("strike.toml");
    let text = r#"model = "winter_175_70.toml"
front = "left"

[posture]
trunk_lean_deg = "solve"
front_hip_deg = 19.33
front_knee_deg = 3.97
front_ankle_deg = 0.02
support_hip_deg = -10.61
support_knee_deg = 13.86
support_ankle_deg = 7.20

[impact]
surface = "belt_inertial"
heel_velocity_m_per_s = [0.0, -0.15]
belt_velocity_m_per_s = [-1.2, 0.0]
belt_mass_kg = 20.0
restitution = 0.68
friction = 0.8
"#;
    std::fs::write(&scenario_file, text).expect("write scenario");
    let json = dir.join("analysis.json");
    let out = Command::new(bin)
        .arg("impulse")
        .arg(&scenario_file)
        .arg("--json")
        .arg(&json)
        .output()
        .expect("run heelstrike");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).expect("json written"))
            .expect("valid JSON");
    for key in [
        "segments",
        "points_m",
        "laws",
        "impulse_measure",
        "ellipsoids",
        "checks",
    ] {
        assert!(v.get(key).is_some(), "JSON lacks `{key}`");
    }
    for point in [
        "hip",
        "front_knee",
        "front_ankle",
        "front_heel",
        "support_knee",
        "support_ankle",
        "support_ball",
    ] {
        assert!(
            v["points_m"].get(point).is_some(),
            "JSON lacks point `{point}`"
        );
    }
    for law in ["paper", "normal", "stick", "coulomb", "engine"] {
        let l = &v["laws"][law];
        for key in [
            "external",
            "internal",
            "heel_velocity_after_m_per_s",
            "kinetic_energy_before_j",
            "kinetic_energy_after_j",
        ] {
            assert!(l.get(key).is_some(), "law {law} lacks `{key}`");
        }
        for key in [
            "normal_n_s",
            "tangential_n_s",
            "vector_n_s",
            "magnitude_n_s",
        ] {
            assert!(
                l["external"].get(key).is_some(),
                "{law}.external lacks `{key}`"
            );
        }
        for joint in heelstrike::impulse::JOINTS {
            let j = &l["internal"][joint];
            assert!(j.get("vector_n_s").is_some() && j.get("magnitude_n_s").is_some());
        }
    }
    let residual = v["checks"]["momentum_residual_fraction"]
        .as_f64()
        .expect("number");
    assert!(residual <= 1e-12);
}

/// Limiting case of the measured-lengths generator: given exactly the lengths Winter's table
/// gives a height, it builds the same body as the height route (same segments and foot), and its
/// height read back from the legs is that height.
#[test]
fn measured_lengths_equal_to_the_table_give_the_table_body() {
    use heelstrike::model::{BodyLengths, winter_model_measured};
    for (height, mass) in [(1.55, 50.0), (1.81, 82.0), (1.95, 110.0)] {
        let lengths = BodyLengths::winter(height);
        assert!((lengths.winter_height_m() - height).abs() < 1e-12);
        let measured = winter_model_measured(mass, &lengths, Path::new("lengths")).expect("model");
        let table = winter_model(height, mass).expect("model");
        assert_eq!(measured.trunk, table.trunk);
        assert_eq!(measured.thigh, table.thigh);
        assert_eq!(measured.shank, table.shank);
        assert_eq!(measured.foot, table.foot);
        assert!((measured.height_m - height).abs() < 1e-12);
    }
}

/// A measured length that no human segment has is refused, naming the field and the value.
#[test]
fn implausible_measured_length_is_an_error_naming_it() {
    use heelstrike::model::{BodyLengths, winter_model_measured};
    let mut lengths = BodyLengths::winter(1.75);
    lengths.thigh_m = 4.2;
    let err = winter_model_measured(70.0, &lengths, Path::new("lengths.toml"))
        .expect_err("a 4.2 m thigh is refused")
        .to_string();
    assert!(
        err.contains("lengths.toml") && err.contains("thigh_m") && err.contains("4.2"),
        "{err}"
    );
}
