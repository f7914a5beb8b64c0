//! MCAP round trip: a short synthetic run log on every channel is written, finished and read back
//! with the mcap crate; channels, schemas, counts, log times and compression are checked, and
//! every message is validated against its channel's schema (the vendored Foxglove ones for
//! `/scene` and `/tf`, ours for the rest). Also: an unfinished log never takes the final name.

use heelstrike::impulse::ImpactSystem;
use heelstrike::log::impact::{CrossCheck, EngineImpulses, Vec2};
use heelstrike::log::scene::SurfaceView;
use heelstrike::log::tf::posture_frames;
use heelstrike::log::writer::temporary_path;
use heelstrike::log::{
    ArrowKind, ContactPoint, ContactsMessage, ForcePlateMessage, ImpactLaws, ImpactMessage,
    JointState, JointsMessage, McapLog, SceneArrow, SceneStyle, StickFigure, Topic,
    frame_transforms, scene_update,
};
use heelstrike::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn scenario() -> Scenario {
    Scenario::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("gaits/paper_treadmill.toml"))
        .expect("scenario")
}

/// Expected log times (ns) per topic of the synthetic run.
type Expected = BTreeMap<&'static str, Vec<u64>>;

/// Two simulated seconds: joints and contacts every 10 ms, the force plate every 5 ms, the scene
/// and tf every 20 ms, a heel strike every 0.55 s.
fn write_synthetic(path: &Path) -> (PathBuf, Expected) {
    let s = scenario();
    let points = s.posture.points(&s.model);
    let system = ImpactSystem::new(&s.model, &s.posture, s.surface);
    let laws = ImpactLaws::evaluate(
        &system,
        s.relative_heel_velocity(),
        s.restitution,
        s.friction,
    );
    let mut log = McapLog::create(path).expect("create");
    assert!(log.temporary().exists(), "writes to the temporary name");
    assert!(
        !path.exists(),
        "the final name does not exist while writing"
    );
    let mut expected: Expected = BTreeMap::new();
    let mut strike = 0;
    for step in 0..=2000u64 {
        let t = step as f64 * 1e-3;
        let ns = step * 1_000_000;
        let phase = (t * std::f64::consts::TAU).sin();
        if step % 10 == 0 {
            let joint = |a: f64| JointState {
                angle: a * phase,
                velocity: a * std::f64::consts::TAU * (t * std::f64::consts::TAU).cos(),
                torque: 10.0 * phase,
            };
            let j = JointsMessage {
                hip_r: joint(20.0),
                knee_r: joint(40.0),
                ankle_r: joint(10.0),
                hip_l: joint(-20.0),
                knee_l: joint(-40.0),
                ankle_l: joint(-10.0),
                trunk_lean: 2.0,
            };
            log.write(t, &j).unwrap();
            expected.entry("/joints").or_default().push(ns);
            let point = |on: bool| ContactPoint {
                active: on,
                force_x: if on { 50.0 * phase } else { 0.0 },
                force_y: if on { 400.0 } else { 0.0 },
            };
            let c = ContactsMessage {
                heel_r: point(phase > 0.0),
                ball_r: point(phase > 0.5),
                heel_l: point(phase < 0.0),
                ball_l: point(true),
            };
            log.write(t, &c).unwrap();
            expected.entry("/contacts").or_default().push(ns);
        }
        if step % 5 == 0 {
            let f = ForcePlateMessage {
                force_x: 30.0 * phase,
                force_y: 800.0 + 100.0 * phase,
                loaded: true,
                cop_x: 0.1 * phase,
                sample_period: 5e-3,
            };
            log.write(t, &f).unwrap();
            expected.entry("/force_plate").or_default().push(ns);
        }
        if step % 20 == 0 {
            let offset = [1.2 * t, 0.0];
            let figure = StickFigure::from_posture(&points, s.front, offset);
            let surface = SurfaceView {
                surface: s.surface,
                x_range: [-1.0, 4.0],
                belt_position: -1.2 * t,
            };
            let heel = figure.right.heel;
            let arrows = [
                SceneArrow {
                    kind: ArrowKind::ExternalImpulse,
                    tail: heel,
                    value: [laws.paper.external.x, laws.paper.external.y],
                },
                SceneArrow {
                    kind: ArrowKind::InternalImpulse,
                    tail: figure.right.knee,
                    value: [
                        laws.paper.internal.front_knee.x,
                        laws.paper.internal.front_knee.y,
                    ],
                },
                SceneArrow {
                    kind: ArrowKind::GroundReaction,
                    tail: figure.left.ball,
                    value: [30.0 * phase, 800.0],
                },
            ];
            let scene =
                scene_update(t, &figure, &surface, &arrows, &SceneStyle::default()).unwrap();
            log.write(t, &scene).unwrap();
            expected.entry("/scene").or_default().push(ns);
            let tf = frame_transforms(t, &posture_frames(&s.model, &s.posture, s.front, offset))
                .unwrap();
            log.write(t, &tf).unwrap();
            expected.entry("/tf").or_default().push(ns);
        }
        if step > 0 && step % 550 == 0 {
            let m = ImpactMessage {
                strike,
                time: t,
                foot: if strike % 2 == 0 { "right" } else { "left" }.into(),
                surface: s.surface.name().into(),
                belt_mass_kg: 0.0,
                restitution: s.restitution,
                friction: s.friction,
                heel_velocity_relative: Vec2::from(s.relative_heel_velocity()),
                laws,
                engine: EngineImpulses {
                    external: laws.engine.external,
                    internal: laws.engine.internal,
                    window: 2e-3,
                },
                cross_check: CrossCheck {
                    law: "engine".into(),
                    relative_error: 0.001,
                },
            };
            log.write(t, &m).unwrap();
            expected.entry("/impacts").or_default().push(ns);
            strike += 1;
        }
    }
    let total: usize = expected.values().map(Vec::len).sum();
    assert_eq!(log.messages(), total as u64);
    let finished = log.finish().expect("finish");
    (finished, expected)
}

fn schema_value(topic: Topic) -> serde_json::Value {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(topic.schema_file());
    let text = std::fs::read(&file).unwrap();
    assert_eq!(
        text,
        topic.schema(),
        "{}: compiled-in schema is the file",
        file.display()
    );
    serde_json::from_slice(&text).unwrap()
}

#[test]
fn synthetic_run_log_reads_back_with_its_channels_counts_times_and_schemas() {
    let dir = scratch("mcap_roundtrip");
    let path = dir.join("run.mcap");
    let (finished, expected) = write_synthetic(&path);
    assert_eq!(finished, path);
    assert!(path.exists(), "finished log has its final name");
    assert!(!temporary_path(&path).exists(), "no temporary file is left");
    let bytes = std::fs::read(&path).unwrap();

    // Summary: statistics, channels, schemas, zstd chunks with indexes.
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    let total: usize = expected.values().map(Vec::len).sum();
    assert_eq!(stats.message_count, total as u64);
    assert_eq!(stats.channel_count, 6);
    assert_eq!(stats.schema_count, 6);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 2_000_000_000);
    assert!(!summary.chunk_indexes.is_empty());
    for chunk in &summary.chunk_indexes {
        assert_eq!(chunk.compression, "zstd");
        assert!(!chunk.message_index_offsets.is_empty(), "message indexes");
    }
    let mut topics: Vec<&str> = summary
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .collect();
    topics.sort();
    let mut want: Vec<&str> = Topic::ALL.iter().map(|t| t.name()).collect();
    want.sort();
    assert_eq!(topics, want);
    let mut validators = BTreeMap::new();
    for channel in summary.channels.values() {
        let topic = *Topic::ALL
            .iter()
            .find(|t| t.name() == channel.topic)
            .unwrap();
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(channel.message_encoding, "json");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(schema.name, topic.schema_name());
        assert_eq!(&*schema.data, topic.schema());
        let value = schema_value(topic);
        assert_eq!(
            value["title"],
            topic.schema_name(),
            "schema title is its name"
        );
        assert!(
            jsonschema::meta::is_valid(&value),
            "{} is a valid JSON schema",
            topic.name()
        );
        validators.insert(topic.name(), jsonschema::validator_for(&value).unwrap());
        assert_eq!(
            stats.channel_message_counts[&channel.id],
            expected[topic.name()].len() as u64,
            "{} count",
            topic.name()
        );
    }

    // Messages: per-topic log times and sequence numbers, and each validates against its schema.
    let mut seen: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let topic = message.channel.topic.clone();
        let times = seen.entry(topic.clone()).or_default();
        assert_eq!(message.sequence as usize, times.len(), "{topic} sequence");
        assert_eq!(message.publish_time, message.log_time);
        times.push(message.log_time);
        let value: serde_json::Value = serde_json::from_slice(&message.data).unwrap();
        let errors: Vec<String> = validators[topic.as_str()]
            .iter_errors(&value)
            .map(|e| format!("{} at {}", e, e.instance_path()))
            .collect();
        assert!(
            errors.is_empty(),
            "{topic} at {} ns: {errors:?}",
            message.log_time
        );
    }
    for (topic, times) in &expected {
        assert_eq!(&seen[*topic], times, "{topic} log times");
    }
}

#[test]
fn scene_messages_carry_the_body_surface_and_arrows() {
    let s = scenario();
    let points = s.posture.points(&s.model);
    let figure = StickFigure::from_posture(&points, s.front, [0.0, 0.0]);
    let surface = SurfaceView {
        surface: s.surface,
        x_range: [-1.0, 1.0],
        belt_position: 0.37,
    };
    let arrows = [SceneArrow {
        kind: ArrowKind::ExternalImpulse,
        tail: figure.right.heel,
        value: [0.0, 1.0],
    }];
    let value = heelstrike::log::scene::scene_update_json(
        1.5,
        &figure,
        &surface,
        &arrows,
        &SceneStyle::default(),
    )
    .unwrap();
    let ids: Vec<&str> = value["entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["body", "surface", "arrows"]);
    assert_eq!(value["entities"][0]["timestamp"]["sec"], 1);
    assert_eq!(value["entities"][0]["timestamp"]["nsec"], 500_000_000);
    // An upward impulse of 1 N·s at the default 0.1 m per N·s: a 0.1 m arrow pointing along +z.
    let arrow = &value["entities"][2]["arrows"][0];
    let length = arrow["shaft_length"].as_f64().unwrap() + arrow["head_length"].as_f64().unwrap();
    assert!((length - 0.1).abs() < 1e-12);
    let q = &arrow["pose"]["orientation"];
    let (y, w) = (q["y"].as_f64().unwrap(), q["w"].as_f64().unwrap());
    // Rotating +x by this quaternion (about y) gives (1 − 2y², 0, −2wy): +z for an upward arrow.
    assert!((1.0 - 2.0 * y * y).abs() < 1e-12 && (-2.0 * w * y - 1.0).abs() < 1e-12);
    let validator = jsonschema::validator_for(&schema_value(Topic::Scene)).unwrap();
    assert!(validator.is_valid(&value));
    // The vendored schema is strict enough to catch a missing field or a mistyped one.
    let mut broken = value.clone();
    broken["entities"][0]
        .as_object_mut()
        .unwrap()
        .remove("lifetime");
    assert!(!validator.is_valid(&broken));
    let mut broken = value;
    broken["entities"][2]["arrows"][0]["shaft_length"] = "long".into();
    assert!(!validator.is_valid(&broken));
}

#[test]
fn our_schemas_reject_missing_extra_and_mistyped_fields() {
    let validator = jsonschema::validator_for(&schema_value(Topic::Joints)).unwrap();
    let good = serde_json::to_value(JointsMessage::default()).unwrap();
    assert!(validator.is_valid(&good));
    let mut extra = good.clone();
    extra["knee_r"]["stiffness"] = 1.0.into();
    assert!(!validator.is_valid(&extra));
    let mut missing = good.clone();
    missing["knee_r"]
        .as_object_mut()
        .unwrap()
        .remove("torque_n_m");
    assert!(!validator.is_valid(&missing));
    let mut null = good;
    null["knee_r"]["angle_deg"] = serde_json::Value::Null;
    assert!(!validator.is_valid(&null), "no field may be null");
}

#[test]
fn an_unfinished_log_never_takes_the_final_name() {
    let dir = scratch("mcap_unfinished");
    let path = dir.join("killed.mcap");
    {
        let mut log = McapLog::create(&path).unwrap();
        log.write(0.0, &ForcePlateMessage::default()).unwrap();
        // Dropped without finish(), as when a run fails.
    }
    assert!(!path.exists());
    assert!(temporary_path(&path).exists());
}

#[test]
fn bad_times_and_folders_are_errors() {
    let dir = scratch("mcap_errors");
    let mut log = McapLog::create(dir.join("t.mcap")).unwrap();
    assert!(log.write(-1.0, &ForcePlateMessage::default()).is_err());
    assert!(log.write(f64::NAN, &ForcePlateMessage::default()).is_err());
    assert!(McapLog::create(dir.join("no/such/folder/x.mcap")).is_err());
}

/// Every number in our schemas names its unit: its own key ends in a unit (`angle_deg`,
/// `force_y_n`, `time_s`), or it is a component (`x`, `y`, `magnitude`) of an object whose key
/// does (`external_n_s`, `heel_velocity_relative_m_per_s`), or a dimensionless coefficient.
#[test]
fn every_number_of_our_schemas_names_its_unit() {
    const UNITS: [&str; 10] = [
        "_deg",
        "_deg_per_s",
        "_n",
        "_n_m",
        "_n_s",
        "_m",
        "_m_per_s",
        "_s",
        "_kg",
        "_fraction",
    ];
    const COMPONENTS: [&str; 3] = ["x", "y", "magnitude"];
    const DIMENSIONLESS: [&str; 2] = ["restitution", "friction"];
    fn has_unit(key: &str) -> bool {
        UNITS.iter().any(|u| key.ends_with(u))
    }
    fn walk(path: &str, unit_above: bool, schema: &serde_json::Value) {
        let Some(properties) = schema.get("properties").and_then(|p| p.as_object()) else {
            return;
        };
        for (field, sub) in properties {
            let here = format!("{path}.{field}");
            let key = field.as_str();
            if sub["type"] == "number" {
                assert!(
                    has_unit(key)
                        || (unit_above && COMPONENTS.contains(&key))
                        || DIMENSIONLESS.contains(&key),
                    "{here}: no unit in the name"
                );
            }
            walk(&here, unit_above || has_unit(key), sub);
        }
    }
    for topic in [
        Topic::Joints,
        Topic::Contacts,
        Topic::ForcePlate,
        Topic::Impacts,
    ] {
        walk(topic.name(), false, &schema_value(topic));
    }
}

/// Every property of our hand-written schemas has a concrete type (Foxglove's Plot panel needs
/// it): never missing, never `null`.
#[test]
fn every_field_of_our_schemas_is_typed() {
    fn walk(name: &str, schema: &serde_json::Value) {
        let Some(properties) = schema.get("properties").and_then(|p| p.as_object()) else {
            return;
        };
        for (field, sub) in properties {
            let kind = sub["type"]
                .as_str()
                .unwrap_or_else(|| panic!("{name}.{field}: no type"));
            assert!(
                ["number", "integer", "boolean", "string", "object", "array"].contains(&kind),
                "{name}.{field}: type {kind}"
            );
            walk(&format!("{name}.{field}"), sub);
        }
    }
    for topic in [
        Topic::Joints,
        Topic::Contacts,
        Topic::ForcePlate,
        Topic::Impacts,
    ] {
        walk(topic.name(), &schema_value(topic));
    }
}
