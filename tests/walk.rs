//! Walking runs end with a status (completed or fell, never a panic), every heel strike the run
//! records carries the closed form of every law next to the engine's impulse, and bad arguments
//! are errors naming the argument.

use heelstrike::gait::params::Pd;
use heelstrike::impulse::{JOINTS, Law, Regime};
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{StepSettings, WalkArgs, walk_options};
use heelstrike::sim::{FirstContact, JointValues, Status, walk};
use std::path::Path;

fn args(surface: Surface, duration_s: f64) -> WalkArgs<'static> {
    WalkArgs::new(
        Path::new("gaits/walk.toml"),
        Path::new("models/so2008.toml"),
        surface,
        duration_s,
    )
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("heelstrike-walk-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn zero_gains_are_reported_as_a_fall_with_time_and_cause() {
    let mut options = walk_options(&args(Surface::Ground, 5.0)).expect("options");
    let zero = Pd { kp: 0.0, kd: 0.0 };
    options.gait.gains.torso = zero;
    options.gait.gains.swing_hip = zero;
    options.gait.gains.knee = zero;
    options.gait.gains.ankle = zero;
    // The default gives some gains over speed: its tables would be read in their place.
    let tables = options.gait.states.by_speed.as_mut().expect("speed tables");
    tables.fields.retain(|f| !f.path.starts_with("gains."));
    let dir = out_dir("fall");
    let outcome = walk(&options, Some(&dir)).expect("a fall is a result");
    match &outcome.summary.status {
        Status::Fell { time_s, cause } => {
            assert!(*time_s > 0.0 && *time_s < 5.0, "fell at {time_s} s");
            assert!(!cause.is_empty());
        }
        Status::Completed => panic!("a body without joint torques cannot stay up for 5 s"),
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "fell");
    assert!(run["fall_time_s"].as_f64().unwrap() > 0.0);
    assert!(dir.join("strikes.jsonl").exists());
}

#[test]
fn every_recorded_strike_is_complete() {
    for surface in [Surface::Ground, Surface::BeltKinematic] {
        let options = walk_options(&args(surface, 2.0)).expect("options");
        let dir = out_dir(surface.name());
        let outcome = walk(&options, Some(&dir)).expect("runs");
        assert!(
            !outcome.strikes.is_empty(),
            "{}: no heel strike in 2 s",
            surface.name()
        );
        let lines = std::fs::read_to_string(dir.join("strikes.jsonl")).unwrap();
        assert_eq!(lines.lines().count(), outcome.strikes.len());
        for s in &outcome.strikes {
            // The run's pinned laws and the two walking laws (`unilateral`, `unilateral_rigid`).
            assert_eq!(s.laws.len(), Law::ALL.len() + 2);
            for (law, r) in &s.laws {
                assert!(r.magnitude.is_finite() && r.magnitude > 0.0, "{law}");
                for j in JOINTS {
                    assert!(r.internal[j].is_finite(), "{law} {j}");
                }
            }
            assert!(s.window_steps >= 1);
            assert!(s.impact_step_s > 0.0 && s.impact_step_s <= 5e-4);
            assert!(["heel", "ball", "both"].contains(&s.first_contact.name()));
            if s.first_contact != FirstContact::Ball {
                assert!(
                    s.heel_velocity_m_per_s[1] < 0.0,
                    "the heel approaches the surface"
                );
                assert!(
                    s.engine_heel_impulse[1] > 0.0,
                    "the engine pushed the heel up"
                );
                assert!(s.engine_law_error.is_finite());
            }
        }
    }
}

#[test]
fn bad_walk_arguments_name_the_argument() {
    use heelstrike::error::Error;
    let cases: [(&str, WalkArgs); 4] = [
        (
            "speed",
            WalkArgs {
                speed_m_per_s: Some(-1.0),
                ..args(Surface::Ground, 1.0)
            },
        ),
        ("duration", args(Surface::Ground, 0.0)),
        (
            "restitution",
            WalkArgs {
                restitution: Some(1.5),
                ..args(Surface::Ground, 1.0)
            },
        ),
        (
            "dt",
            WalkArgs {
                step: StepSettings {
                    dt_s: 0.1,
                    ..StepSettings::DEFAULT
                },
                ..args(Surface::Ground, 1.0)
            },
        ),
    ];
    for (name, a) in cases {
        match walk_options(&a) {
            Err(Error::Argument { argument, .. }) => assert_eq!(argument, name),
            other => panic!("{name}: expected an argument error, got {other:?}"),
        }
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_heelstrike"))
        .args(["simulate", "--surface", "lava", "--duration", "1"])
        .output()
        .expect("binary runs");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("surface") && stderr.contains("lava"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}

/// Steps per minute from a run's strike times (first to last strike).
fn cadence(times: &[f64]) -> f64 {
    60.0 * (times.len() - 1) as f64 / (times[times.len() - 1] - times[0])
}

/// Ten simulated seconds at the default gait and settings (1.2 m/s; 0.5 ms steps of 4 substeps
/// at strikes, 1 ms steps elsewhere; the paper's restitution): no fall; heel strikes alternate left/right; the cadence is that of
/// human walking — between 80 and 150 steps/min (slow to fast walking; the reference gait at
/// 1.2–1.4 m/s is 105–120, running starts near 160); the heel (or heel and ball together) lands
/// first on at least 90 % of strikes; the speed is held within 3 % and the belt walker stays on
/// its deck.
#[test]
fn walks_ten_seconds_on_the_ground_and_the_driven_belt() {
    for surface in [Surface::Ground, Surface::BeltKinematic] {
        let name = surface.name();
        let options = walk_options(&args(surface, 10.0)).expect("options");
        let outcome = walk(&options, None).expect("runs");
        let s = &outcome.summary;
        assert_eq!(s.status, Status::Completed, "{name}: {:?}", s.status);
        // The short steps that align impacts move the clock off the dt grid by less than dt.
        assert!((s.simulated_s - 10.0).abs() <= 0.5 * 5e-4, "{name}");
        let strikes = &outcome.strikes;
        assert!(strikes.len() >= 10, "{name}: {} strikes", strikes.len());
        for w in strikes.windows(2) {
            assert_ne!(w[0].foot, w[1].foot, "{name}: strikes alternate");
        }
        let times: Vec<f64> = strikes.iter().map(|s| s.time_s).collect();
        let c = cadence(&times);
        assert!((80.0..=150.0).contains(&c), "{name}: cadence {c:.0}");
        let heel_first = strikes
            .iter()
            .filter(|s| s.first_contact != FirstContact::Ball)
            .count();
        assert!(
            heel_first * 10 >= strikes.len() * 9,
            "{name}: {heel_first} of {} strikes heel first",
            strikes.len()
        );
        // The targets: speed within 3 % of the target (here over the second half of the
        // run) and, on the belt, the walker's mean position within 0.3 m of where it started.
        let target = options.speed_m_per_s;
        assert!(
            (s.mean_speed_m_per_s - target).abs() <= 0.03 * target,
            "{name}: mean speed {:.3} m/s for {target} m/s",
            s.mean_speed_m_per_s
        );
        if surface != Surface::Ground {
            let drift = s.com_displacement_world_m;
            assert!(drift.abs() <= 0.3, "{name}: drift {drift:.3} m");
            // Along the driven belt the walker covers its drift plus the belt's travel: speed
            // times the time up to the last COM sample, one within the run's last 20 ms.
            let walked = s.com_displacement_relative_m - drift;
            let travel = target * s.simulated_s;
            assert!(
                walked <= travel + 1e-9 && walked >= travel - target * 0.02,
                "{name}: walked {walked:.4} m along the belt beyond the drift, belt {travel:.4} m"
            );
        } else {
            assert_eq!(s.com_displacement_relative_m, s.com_displacement_world_m);
        }
        within_torque_limits(&options.gait, &s.peak_joint_torque_n_m, name);
    }
}

/// Explicit torques are clamped at the gait's limits, and an implicit damper is asked for only
/// where its PD is inside the limit: every torque applied (damper included) is within the limit.
fn within_torque_limits(gait: &heelstrike::gait::params::Gait, peak: &JointValues, name: &str) {
    let lim = &gait.torque_limits;
    for (joint, p, l) in [
        ("hip", peak.hip, lim.hip_n_m),
        ("knee", peak.knee, lim.knee_n_m),
        ("ankle", peak.ankle, lim.ankle_n_m),
    ] {
        assert!(
            p > 0.0 && p <= l + 1e-9,
            "{name}: {joint} peak {p} N·m, limit {l}"
        );
    }
}

/// A 10 s walk of `gait` at the step preset `step` on `surface`: no fall, at least ten strikes,
/// every strike's heel impulse within 2 % of the `engine` law, the speed within 3 % and the
/// applied joint torques (implicit dampers included) within the gait's limits.
fn walks_at_preset(gait: &str, step: StepSettings, surface: Surface) {
    let name = surface.name();
    let mut a = WalkArgs::new(
        Path::new(gait),
        Path::new("models/so2008.toml"),
        surface,
        10.0,
    );
    a.step = step;
    let options = walk_options(&a).expect("options");
    let outcome = walk(&options, None).expect("runs");
    let s = &outcome.summary;
    assert_eq!(
        s.status,
        Status::Completed,
        "{gait}, {name}: {:?}",
        s.status
    );
    assert!(s.strikes >= 10, "{gait}, {name}: {} strikes", s.strikes);
    assert_eq!(
        s.strikes_within_2_percent, s.strikes,
        "{gait}, {name}: {:?}",
        s.strikes_outside_2_percent
    );
    let target = options.speed_m_per_s;
    assert!(
        (s.mean_speed_m_per_s - target).abs() <= 0.03 * target,
        "{gait}, {name}: {:.3} m/s",
        s.mean_speed_m_per_s
    );
    within_torque_limits(&options.gait, &s.peak_joint_torque_n_m, name);
}

/// `--fast` (1.5 ms steps of 2 substeps away from strikes, 1 ms over the first second, the knee
/// and swing-ankle damping as the engine's implicit dampers there; explicit, 1 ms steps need 3
/// substeps) with the default gait, on the ground (the impact steps are the default's).
#[test]
fn fast_preset_walks_with_implicit_dampers() {
    walks_at_preset("gaits/walk.toml", StepSettings::FAST, Surface::Ground);
}

/// `--fastest` (4 ms steps of 1 substep away from strikes) with the gait tuned for it,
/// `gaits/walk_fastest.toml`, on the ground and the driven belt.
#[test]
fn fastest_preset_walks_its_gait_within_the_torque_limits() {
    for surface in [Surface::Ground, Surface::BeltKinematic] {
        walks_at_preset("gaits/walk_fastest.toml", StepSettings::FASTEST, surface);
    }
}

/// `gaits/walk_double_support.toml` (the README's gait with a push-off phase) at the default
/// steps on the contacts it was tuned on (`--contact-hz 60`, its header), on the ground and the
/// driven belt.
#[test]
fn double_support_gait_walks_at_the_default_steps() {
    let step = StepSettings {
        contact_frequency_hz: 60.0,
        ..StepSettings::DEFAULT
    };
    for surface in [Surface::Ground, Surface::BeltKinematic] {
        walks_at_preset("gaits/walk_double_support.toml", step, surface);
    }
}

/// Where in a step the engine's heel contact begins decides how well rapier resolves the impact:
/// with 4 substeps, a heel that reaches the surface in the last substep (more than ~3/4 into the
/// step) gets its friction impulse cut short, and the engine's heel impulse departs from the
/// `engine` law by 2–5 %; contacts that begin early in the step agree within 2 %. The walk
/// therefore brings a falling heel to the surface with a short step first (event location), and
/// then every strike agrees.
#[test]
fn impacts_aligned_with_the_step_agree_with_the_engine_law() {
    let touch_fraction = |s: &heelstrike::sim::StrikeRecord| {
        s.heel_gap_m / (-s.heel_velocity_m_per_s[1] * s.impact_step_s)
    };
    let mut options = walk_options(&args(Surface::Ground, 10.0)).expect("options");
    let aligned = walk(&options, None).expect("runs");
    let heel_strikes: Vec<_> = aligned
        .strikes
        .iter()
        .filter(|s| s.first_contact != FirstContact::Ball)
        .collect();
    assert!(heel_strikes.len() >= 10);
    for s in &heel_strikes {
        assert!(
            touch_fraction(s) <= 0.2,
            "strike {} begins {:.2} into its step",
            s.index,
            touch_fraction(s)
        );
    }
    let within = heel_strikes
        .iter()
        .filter(|s| s.engine_law_error <= 0.02)
        .count();
    assert!(
        within * 100 >= heel_strikes.len() * 95,
        "aligned: {within} of {} strikes within 2 %",
        heel_strikes.len()
    );

    options.step.align_impacts = false;
    let grid = walk(&options, None).expect("runs");
    let outside = &grid.summary.strikes_outside_2_percent;
    assert_eq!(
        outside.len(),
        grid.summary.strikes - grid.summary.strikes_within_2_percent
    );
    for d in outside {
        assert_ne!(d.cause, "not identified", "strike {}", d.index);
    }
    let sticking = |s: &&heelstrike::sim::StrikeRecord| s.laws["engine"].regime == Regime::Stick;
    for s in grid
        .strikes
        .iter()
        .filter(|s| s.first_contact != FirstContact::Ball)
        .filter(sticking)
    {
        if touch_fraction(s) < 0.7 {
            assert!(
                s.engine_law_error <= 0.02,
                "strike {} begins {:.2} into its step and is {:.1} % off",
                s.index,
                touch_fraction(s),
                100.0 * s.engine_law_error
            );
        }
    }
}

/// A field given as a table over speed (`[[states.by_speed.fields]]`, beside the default's own)
/// walks as the gait with the table's value at the walk's speed written in: the same strikes,
/// bit for bit, and a different walk from the value as first written.
#[test]
fn a_field_table_walks_as_its_value_written_in() {
    use heelstrike::gait::params::FieldTable;
    let walk_on = |model: &str, edit: &dyn Fn(&mut heelstrike::gait::Gait)| {
        let mut a = args(Surface::Ground, 3.0);
        a.model = Path::new(model);
        let mut options = walk_options(&a).expect("options");
        assert_eq!(options.speed_m_per_s, 1.2);
        // Started at its speed: a ramp from another would read the tables there.
        options.gait.start = None;
        edit(&mut options.gait);
        walk(&options, None).expect("runs").strikes
    };
    let walk_with =
        |edit: &dyn Fn(&mut heelstrike::gait::Gait)| walk_on("models/so2008.toml", edit);
    let path = "states.late.swing_hip_deg";
    let written = walk_with(&|g| {
        let fields = &g.states.by_speed.as_ref().unwrap().fields;
        assert!(
            fields.iter().all(|f| f.path != path),
            "the default tables {path}"
        );
        g.states.late.swing_hip_deg = 19.0;
    });
    let tabled = walk_with(&|g| {
        g.states.by_speed.as_mut().unwrap().fields.push(FieldTable {
            path: path.into(),
            table: vec![[1.0, 25.0], [1.2, 19.0], [1.4, 13.0]],
        });
    });
    let as_first = walk_with(&|_| {});
    assert!(written.len() >= 4, "{} strikes", written.len());
    let key = |s: &heelstrike::sim::StrikeRecord| (s.time_s, s.heel_velocity_m_per_s);
    let keys = |v: &[heelstrike::sim::StrikeRecord]| v.iter().map(key).collect::<Vec<_>>();
    assert_eq!(keys(&written), keys(&tabled));
    assert_ne!(keys(&written), keys(&as_first));
    // On another body the gains scale after the table is read: a tabled swing-hip gain (one the
    // default does not table) walks as the gain written in, both scaled to the body.
    let winter = "models/winter_1p81m_82kg.toml";
    let gain = "gains.swing_hip.kp";
    let written = walk_on(winter, &|g| {
        let fields = &g.states.by_speed.as_ref().unwrap().fields;
        assert!(
            fields.iter().all(|f| f.path != gain),
            "the default tables {gain}"
        );
        g.gains.swing_hip.kp = 230.0;
    });
    let tabled = walk_on(winter, &|g| {
        g.states.by_speed.as_mut().unwrap().fields.push(FieldTable {
            path: gain.into(),
            table: vec![[1.2, 230.0]],
        });
    });
    assert!(written.len() >= 4, "{} strikes", written.len());
    assert_eq!(keys(&written), keys(&tabled));
    assert_ne!(keys(&written), keys(&walk_on(winter, &|_| {})));
}
