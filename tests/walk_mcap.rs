//! A walk's MCAP log: finished under its final name (no `.tmp` left), every channel present, the
//! force platform and the contacts sampled once per 1 ms of simulated time and the joints once per
//! 5 ms, log times = simulated time, one `/impacts` message per strike record at its time, valid
//! against its schema.

use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::walk;
use std::collections::BTreeMap;
use std::path::Path;

#[test]
fn a_walk_writes_a_finished_log_with_every_channel() {
    let duration_s = 2.0;
    let options = walk_options(&WalkArgs {
        mcap: true,
        ..WalkArgs::new(
            Path::new("gaits/walk.toml"),
            Path::new("models/so2008.toml"),
            Surface::BeltKinematic,
            duration_s,
        )
    })
    .expect("options");
    let dir = std::env::temp_dir().join(format!("heelstrike-walk-mcap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let outcome = walk(&options, Some(&dir)).expect("walks");
    assert!(outcome.strikes.len() >= 2, "strikes in {duration_s} s");
    let fine = outcome.summary.settings.fine_time_fraction;
    assert!(fine > 0.0 && fine < 0.2, "share of 0.5 ms steps {fine}");
    // The short lead and impact steps at strikes move the clock off the dt grid by < dt.
    let dt = outcome.summary.settings.step.dt_s;
    assert!((outcome.summary.simulated_s - duration_s).abs() <= 0.5 * dt);
    let schema: serde_json::Value =
        serde_json::from_slice(heelstrike::log::Topic::Impacts.schema()).expect("schema");
    let validator = jsonschema::validator_for(&schema).expect("a valid schema");
    let mut impacts = Vec::new();
    assert!(
        !dir.join("run.mcap.tmp").exists(),
        "the log was renamed when finished"
    );
    let bytes = std::fs::read(dir.join("run.mcap")).expect("run.mcap");
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_plate_ns = 0;
    for message in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let m = message.expect("a message");
        *count.entry(m.channel.topic.clone()).or_default() += 1;
        if m.channel.topic == "/force_plate" {
            assert!(m.log_time > last_plate_ns, "log times increase");
            last_plate_ns = m.log_time;
            let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
            assert!(v["force_y_n"].as_f64().expect("typed") >= 0.0);
        }
        if m.channel.topic == "/impacts" {
            let v: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON");
            assert!(
                validator.is_valid(&v),
                "an /impacts message fits its schema: {v}"
            );
            impacts.push((m.log_time, v));
        }
    }
    assert_eq!(
        impacts.len(),
        outcome.strikes.len(),
        "one /impacts per strike"
    );
    for ((log_ns, v), record) in impacts.iter().zip(&outcome.strikes) {
        assert_eq!(
            *log_ns,
            (record.time_s * 1e9).round() as u64,
            "at the strike's time"
        );
        assert_eq!(v["strike"].as_u64(), Some(record.index as u64));
        let engine = &v["engine"]["external_n_s"];
        assert_eq!(engine["x"].as_f64(), Some(record.engine_heel_impulse[0]));
        assert_eq!(engine["y"].as_f64(), Some(record.engine_heel_impulse[1]));
        let law = &record.laws["engine"].external;
        let logged = &v["laws"]["engine"]["external_n_s"];
        assert_eq!(
            logged["x"].as_f64(),
            Some(law[0]),
            "the record's closed form"
        );
        assert_eq!(logged["y"].as_f64(), Some(law[1]));
        let error = v["cross_check"]["relative_error_fraction"]
            .as_f64()
            .expect("a number");
        assert!((error - record.engine_law_error).abs() < 1e-12);
        // The engine's joint impulses are the record's (one Newton–Euler route, in the record).
        for site in heelstrike::impulse::JOINTS {
            let logged = v["engine"]["internal_n_s"][site]["magnitude"]
                .as_f64()
                .expect("a number");
            assert!(
                (logged - record.engine_internal[site]).abs() < 1e-12,
                "{site}"
            );
        }
    }
    // The front leg's internal impulses follow the `engine` law as the heel does: the median
    // error over the strikes is within 2 % at the ankle and the knee.
    for site in ["front_ankle", "front_knee"] {
        let mut e: Vec<f64> = outcome
            .strikes
            .iter()
            .map(|r| r.engine_internal_error[site])
            .collect();
        e.sort_by(f64::total_cmp);
        assert!(e[e.len() / 2] <= 0.02, "{site}: median error {:?}", e);
    }
    for topic in ["/joints", "/contacts", "/force_plate", "/scene", "/tf"] {
        assert!(
            count.get(topic).copied().unwrap_or(0) > 0,
            "{topic}: {count:?}"
        );
    }
    let samples = (outcome.summary.simulated_s / 1e-3 + 1e-6).floor() as usize;
    assert_eq!(count["/force_plate"], samples, "one sample per ms");
    assert_eq!(count["/contacts"], samples, "one contacts sample per ms");
    let joint_samples = (outcome.summary.simulated_s / 5e-3 + 1e-6).floor() as usize;
    assert_eq!(
        count["/joints"], joint_samples,
        "one joints sample per 5 ms"
    );
    assert!(
        (last_plate_ns as f64 - 1e9 * samples as f64 * 1e-3).abs() <= 1e9 * dt,
        "the last sample at the last whole ms: {last_plate_ns} ns"
    );
}
