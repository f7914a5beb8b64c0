//! A walk's start (`[start]` in a gait, `gait::start`): a walk whose speed is outside the gait's
//! start band starts at the band's nearer end and its target speed ramps to its own. Checked
//! where it matters: a body that falls when started at its speed walks when started in the
//! band, at the speed asked; and inside the band the start changes nothing, to the bit.

use heelstrike::gait::Gait;
use heelstrike::model::{Model, winter_model};
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{WalkArgs, walk_options_on};
use heelstrike::sim::walk::walk;
use heelstrike::sim::{Status, WalkOutcome};
use std::path::Path;

/// A walk of `model` on the ground at `speed` (m/s) for `duration_s`, with the default gait
/// or, with `start: false`, the default gait without its `[start]`.
fn walk_of(model: Model, speed: f64, duration_s: f64, start: bool) -> WalkOutcome {
    let args = WalkArgs::default_walk(Surface::Ground, duration_s, speed);
    let mut options = walk_options_on(&args, model, "a test body").expect("options");
    assert!(
        options.gait.start.is_some(),
        "the default gait has a [start]"
    );
    if !start {
        options.gait.start = None;
    }
    walk(&options, None).expect("walks")
}

fn so2008() -> Model {
    Model::load(Path::new("models/so2008.toml")).expect("model")
}

/// A 1.5 m, 56 kg Winter body at 1.6 m/s: started at 1.6 m/s the default gait falls within
/// 2 s; started at the band's 1.2 m/s and ramped over 2 s it walks, and its speed over the
/// second half of 12 s is the one asked, within 2 %.
#[test]
fn a_body_that_falls_started_at_its_speed_walks_when_started_in_the_band() {
    let body = || winter_model(1.5, 56.25).expect("body");
    let unramped = walk_of(body(), 1.6, 4.0, false);
    match unramped.summary.status {
        Status::Fell { time_s, .. } => assert!(time_s < 2.0, "fell at {time_s} s"),
        Status::Completed => panic!("the body was expected to fall started at 1.6 m/s"),
    }
    let ramped = walk_of(body(), 1.6, 12.0, true);
    let s = &ramped.summary;
    assert_eq!(s.status, Status::Completed);
    let gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
    let start = gait.start.expect("start");
    assert_eq!(s.settings.start_speed_m_per_s, start.speeds_m_per_s[1]);
    assert_eq!(s.settings.start_ramp_s, start.ramp_s);
    let speed = s.mean_speed_m_per_s;
    assert!((speed - 1.6).abs() < 0.02 * 1.6, "walked {speed} m/s");
}

/// Inside the band the walk with `[start]` is the walk without it, strike for strike to the
/// bit; outside, the start changes the walk from its first strike.
#[test]
fn inside_the_band_the_start_changes_nothing() {
    let gait = Gait::load(Path::new("gaits/walk.toml")).expect("gait");
    let [slowest, fastest] = gait.start.expect("start").speeds_m_per_s;
    let inside = 0.5 * (slowest + fastest);
    let (with, without) = (
        walk_of(so2008(), inside, 3.0, true),
        walk_of(so2008(), inside, 3.0, false),
    );
    assert!(with.strikes.len() >= 4);
    assert_eq!(with.summary.settings.start_ramp_s, 0.0);
    assert_eq!(with.summary.settings.start_speed_m_per_s, inside);
    let json = |o: &WalkOutcome| serde_json::to_string(&o.strikes).expect("strikes");
    assert_eq!(json(&with), json(&without));
    let outside = fastest + 0.3;
    let (with, without) = (
        walk_of(so2008(), outside, 1.5, true),
        walk_of(so2008(), outside, 1.5, false),
    );
    let (a, b) = (&with.strikes[0], &without.strikes[0]);
    assert_ne!(a.time_s, b.time_s);
    assert_ne!(a.heel_velocity_m_per_s, b.heel_velocity_m_per_s);
}

/// A gait whose `[start]` is impossible is refused by `simulate` before any walk, naming the
/// file, the field and the value, with a non-zero exit and no panic.
#[test]
fn a_bad_start_is_refused_by_name() {
    let text = std::fs::read_to_string("gaits/walk.toml").expect("gait");
    let dir = std::env::temp_dir().join(format!("heelstrike-start-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (from, to, field, value) in [
        ("ramp_s = 2.0", "ramp_s = 3.0", "start.ramp_s", "3"),
        (
            "speeds_m_per_s = [0.9, 1.05]",
            "speeds_m_per_s = [1.05, 0.9]",
            "start.speeds_m_per_s[1]",
            "0.9",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let file = dir.join("gait.toml");
        std::fs::write(&file, text.replace(from, to)).expect("write");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_heelstrike"))
            .args(["simulate", "--duration", "1", "--no-mcap", "--gait"])
            .arg(&file)
            .arg("--out")
            .arg(dir.join("run"))
            .output()
            .expect("binary runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        for part in [&file.display().to_string(), field, value] {
            assert!(stderr.contains(part), "{part} not in: {stderr}");
        }
    }
}
