//! A walk's MCAP log: finished under its final name (no `.tmp` left), every channel present, the
//! force platform sampled every 1 ms of simulated time, log times = simulated time.

use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::walk;
use std::collections::BTreeMap;
use std::path::Path;

#[test]
fn a_walk_writes_a_finished_log_with_every_channel() {
    let duration_s = 1.0;
    let options = walk_options(&WalkArgs {
        gait: Path::new("gaits/walk.toml"),
        model: Path::new("models/so2008.toml"),
        surface: Surface::BeltKinematic,
        speed_m_per_s: None,
        duration_s,
        restitution: None,
        friction: 0.8,
        dt_s: 5e-4,
        substeps: 4,
        window_steps: 1,
        trace: false,
        mcap: true,
    })
    .expect("options");
    let dir = std::env::temp_dir().join(format!("heelstrike-walk-mcap-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    walk(&options, Some(&dir)).expect("walks");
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
            assert!(v["force_y"].as_f64().expect("typed") >= 0.0);
        }
    }
    for topic in ["/joints", "/contacts", "/force_plate", "/scene", "/tf"] {
        assert!(
            count.get(topic).copied().unwrap_or(0) > 0,
            "{topic}: {count:?}"
        );
    }
    let samples = (duration_s / 1e-3).round() as usize;
    assert_eq!(count["/force_plate"], samples, "one sample per ms");
    assert_eq!(
        last_plate_ns, 1_000_000_000,
        "the last sample at the end of the walk"
    );
}
