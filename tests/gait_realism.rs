//! The gait files' stance/swing curves are validated, the vertical-GRF summary follows a stance
//! to its lift-off through brief losses of contact, and the realism gait walks like Winter's
//! subjects.

use heelstrike::gait::Gait;
use heelstrike::realism::grf_shape;
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::{Status, walk};
use std::path::Path;

/// The realism targets on the ground at 1.2 and 1.4 m/s for `gaits/walk_realism.toml`,
/// on the contacts it was tuned on (`--contact-hz 60`, its header): over a 14 s walk from rest (8 or more right-heel cycles after the summary's start-up of 4 s)
/// every joint's mean cycle
/// is within 7° RMS of Winter's with a correlation of at least 0.85, and the first vertical-GRF
/// peak of a stance lies at 1.0–1.3 body weights, with two humps in every stance.
#[test]
fn the_realism_gait_follows_winters_curves_at_1_2_and_1_4_m_per_s() {
    for speed in [1.2, 1.4] {
        let mut a = WalkArgs::new(
            Path::new("gaits/walk_realism.toml"),
            Path::new("models/so2008.toml"),
            Surface::Ground,
            14.0,
        );
        a.speed_m_per_s = Some(speed);
        a.step.contact_frequency_hz = 60.0;
        let outcome = walk(&walk_options(&a).expect("options"), None).expect("runs");
        let s = &outcome.summary;
        assert_eq!(s.status, Status::Completed, "{speed} m/s: {:?}", s.status);
        assert!((s.mean_speed_m_per_s - speed).abs() <= 0.03 * speed);
        let realism = s.realism.as_ref().expect("full cycles");
        assert!(
            realism.cycles >= 8,
            "{speed} m/s: {} cycles",
            realism.cycles
        );
        for joint in ["hip", "knee", "ankle"] {
            let j = &realism.joints[joint];
            assert!(
                j.rms <= 7.0 && j.correlation >= 0.85,
                "{speed} m/s, {joint}: RMS {:.2}°, r {:.3}",
                j.rms,
                j.correlation
            );
        }
        let grf = s.vertical_grf.as_ref().expect("stances");
        assert!(
            (1.0..=1.3).contains(&grf.first_peak_bw),
            "{speed} m/s: first peak {:.3} BW",
            grf.first_peak_bw
        );
        assert_eq!(grf.two_humped, grf.stances, "{speed} m/s: {grf:?}");
    }
}

#[test]
fn every_shipped_gait_loads() {
    for entry in std::fs::read_dir("gaits").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml")
            && path
                .file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("walk"))
        {
            Gait::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}

#[test]
fn a_curve_that_does_not_start_at_zero_seconds_is_rejected_by_name() {
    let text = std::fs::read_to_string("gaits/walk_curves.toml").unwrap();
    assert!(
        text.contains("stance_knee_deg = [[0.0,"),
        "the gait has stance curves"
    );
    let bad = text.replace("stance_knee_deg = [[0.0,", "stance_knee_deg = [[0.1,");
    let dir = std::env::temp_dir().join(format!("heelstrike-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, bad).unwrap();
    let err = Gait::load(&file).expect_err("must be rejected").to_string();
    assert!(err.contains("states.curves.stance_knee_deg[0][0]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A synthetic stance of 0.6 s: two humps of 1.1 BW and a 0.8 BW valley, a 7 ms loss of contact
/// at 0.25 s and a one-step 20 BW spike at 0.4 s, then a swing.
#[test]
fn grf_shape_spans_the_stance_through_a_bounce_and_averages_a_spike() {
    let w = 800.0;
    let dt = 5e-4;
    let trace: Vec<(f64, f64)> = (0..2400)
        .map(|k| {
            let t = k as f64 * dt;
            let f = if t >= 0.6 || (0.25..0.257).contains(&t) {
                0.0
            } else if (t - 0.4).abs() < dt / 2.0 {
                20.0 * w
            } else {
                let x = t / 0.6;
                w * (0.8 + 0.3 * (2.0 * std::f64::consts::PI * x).sin().powi(2))
            };
            (t, f)
        })
        .collect();
    let g = grf_shape(&trace, &[0.0], &[0.0], w).expect("one stance");
    assert_eq!(g.stances, 1);
    assert!((g.stance_s - 0.6).abs() < 2e-3, "stance {} s", g.stance_s);
    assert!((g.first_peak_bw - 1.1).abs() < 0.02, "{g:?}");
    // The spike adds its impulse over a 10 ms bin: 20 BW × 0.5 ms / 10 ms = 1 BW at most.
    assert!(g.second_peak_bw < 2.2, "{g:?}");
    assert!(g.valley_bw < 0.85, "{g:?}");
}
