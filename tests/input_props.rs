//! Generated inputs: any number (finite, huge, tiny, negative, NaN, ±inf) in any numeric field
//! of a scenario, a model or a gait gives either a valid input whose results are finite, or an
//! error naming the file and that field — never a panic.

use heelstrike::gait::Gait;
use heelstrike::impulse::analyse;
use heelstrike::model::Model;
use heelstrike::scenario::Scenario;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Numbers a user might type, from the plausible to the absurd, as TOML.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-3.0f64..3.0).prop_map(|v| format!("{v:?}")),
        any::<f64>().prop_map(|v| if v.is_finite() {
            format!("{v:e}")
        } else {
            "nan".into()
        }),
        prop::sample::select(vec![
            "0.0", "-0.0", "nan", "inf", "-inf", "1e300", "-1e300", "1e-300", "1e9", "175.0",
        ])
        .prop_map(String::from),
    ]
}

/// `text` with the number after `key = ` on the `nth` line holding it replaced by `value`.
fn replace_value(text: &str, key: &str, nth: usize, value: &str) -> String {
    let mut seen = 0;
    text.lines()
        .map(|line| {
            let trimmed = line.trim_start();
            if trimmed.starts_with(&format!("{key} = ")) {
                seen += 1;
                if seen == nth + 1 {
                    return format!("{key} = {value}");
                }
            }
            line.to_string()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-props-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join(name);
    std::fs::write(&file, text).expect("write");
    file
}

/// An error message must name the file and the field (its last dotted part, or the TOML key).
fn assert_names(message: &str, file: &Path, key: &str) {
    assert!(
        message.contains(&file.display().to_string()),
        "no file: {message}"
    );
    assert!(message.contains(key), "no field `{key}`: {message}");
}

const SCENARIO_KEYS: [(&str, usize); 8] = [
    ("front_hip_deg", 0),
    ("front_knee_deg", 0),
    ("front_ankle_deg", 0),
    ("support_hip_deg", 0),
    ("support_knee_deg", 0),
    ("support_ankle_deg", 0),
    ("restitution", 0),
    ("friction", 0),
];

const MODEL_KEYS: [(&str, usize); 10] = [
    ("height_m", 0),
    ("length_m", 0),
    ("mass_kg", 1),
    ("inertia_kg_m2", 2),
    ("com_fraction", 0),
    ("length_m", 3),
    ("mass_kg", 3),
    ("ankle_height_m", 0),
    ("heel_behind_ankle_m", 0),
    ("inertia_kg_m2", 3),
];

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: RngSeed::Fixed(13),
        ..ProptestConfig::default()
    })]

    #[test]
    fn scenario_numbers(which in 0..SCENARIO_KEYS.len() + 2, value in number()) {
        let text = std::fs::read_to_string(repo("gaits/paper_treadmill.toml")).unwrap();
        let text = text.replace("\"../models/", &format!("\"{}/", repo("models").display()));
        let (text, key) = match which {
            i if i < SCENARIO_KEYS.len() => {
                let (key, nth) = SCENARIO_KEYS[i];
                (replace_value(&text, key, nth, &value), key)
            }
            i if i == SCENARIO_KEYS.len() => (
                replace_value(&text, "heel_velocity_m_per_s", 0, &format!("[{value}, -0.15]")),
                "heel_velocity_m_per_s",
            ),
            _ => (
                replace_value(&text, "belt_velocity_m_per_s", 0, &format!("[{value}, 0.0]")),
                "velocity_m_per_s",
            ),
        };
        let file = write(&format!("scenario-{which}.toml"), &text);
        match Scenario::load(&file) {
            Ok(s) => {
                let a = analyse(&s);
                for (law, r) in &a.laws {
                    prop_assert!(r.external.magnitude.is_finite(), "{law}: {value} in {key}");
                    prop_assert!(r.kinetic_energy_after.is_finite());
                    for j in heelstrike::impulse::JOINTS {
                        prop_assert!(r.internal[j].magnitude.is_finite());
                    }
                }
            }
            Err(e) => {
                let m = e.to_string();
                // A changed posture angle may instead leave the posture unclosable or move the
                // solved angle out of its range: those messages name the posture.
                if !(m.contains("posture") && key.ends_with("_deg")) {
                    assert_names(&m, &file, key);
                }
            }
        }
    }

    #[test]
    fn model_numbers(which in 0..MODEL_KEYS.len(), value in number()) {
        let text = std::fs::read_to_string(repo("models/so2008.toml")).unwrap();
        let (key, nth) = MODEL_KEYS[which];
        let file = write(&format!("model-{which}.toml"), &replace_value(&text, key, nth, &value));
        match Model::load(&file) {
            Ok(m) => {
                prop_assert!(m.total_mass().is_finite() && m.total_mass() > 0.0);
                prop_assert!(m.ball_local().iter().all(|x| x.is_finite()));
            }
            // A changed segment may also break a rule joining two fields (mass sum, length
            // under height): those messages name a field of the same kind.
            Err(e) => {
                let m = e.to_string();
                let kind = key.rsplit('_').next().unwrap_or(key);
                prop_assert!(m.contains(&file.display().to_string()), "{m}");
                prop_assert!(m.contains(key) || m.contains(kind), "{m}");
            }
        }
    }

    #[test]
    fn gait_numbers(line in 0usize..400, value in number()) {
        let text = std::fs::read_to_string(repo("gaits/walk.toml")).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        let numeric: Vec<usize> = (0..lines.len())
            .filter(|&i| {
                let l = lines[i].trim_start();
                !l.starts_with('#')
                    && l.split_once(" = ").is_some_and(|(_, v)| {
                        v.split('#').next().unwrap().trim().parse::<f64>().is_ok()
                    })
            })
            .collect();
        let i = numeric[line % numeric.len()];
        let key = lines[i].trim_start().split(" = ").next().unwrap().to_string();
        let edited: Vec<String> = lines
            .iter()
            .enumerate()
            .map(|(k, l)| if k == i { format!("{key} = {value}") } else { l.to_string() })
            .collect();
        let file = write(&format!("gait-{line}.toml"), &edited.join("\n"));
        if let Err(e) = Gait::load(&file) {
            assert_names(&e.to_string(), &file, &key);
        }
    }
}
