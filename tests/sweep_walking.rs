//! A sweep of walking runs: every run ends with a status (a fall is a row with its cause and time,
//! not a failure) and each run folder holds the walk's own records.

use heelstrike::scenario::Surface;
use heelstrike::sim::summary::StartUp;
use heelstrike::sweep::walking::WalkRunner;
use heelstrike::sweep::{Progress, SurfaceKind, SweepGrid, run_sweep};
use std::path::Path;

#[test]
fn walking_runs_land_in_the_summary_with_their_status() {
    let grid = SweepGrid {
        speeds_m_per_s: vec![1.2],
        surfaces: vec![SurfaceKind::Ground, SurfaceKind::BeltKinematic],
        belt_masses_kg: vec![],
        restitutions: None,
        // Past the start-up (StartUp::DEFAULT: 4 s), so that settled strikes are summarised.
        duration_s: 6.0,
        trials: Vec::new(),
    };
    let dir = std::env::temp_dir().join(format!("heelstrike-sweep-walk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let runner = WalkRunner::new(
        Path::new("gaits/walk.toml"),
        Path::new("models/so2008.toml"),
    );
    let report = run_sweep(&grid, &runner, &dir, 2, None, Progress::Quiet).expect("sweep runs");
    assert_eq!(report.runs, 2);
    assert!(report.failed.is_empty(), "{:?}", report.failed);
    let csv = std::fs::read_to_string(dir.join("summary.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(!rows.is_empty());
    for row in &rows {
        assert!(
            row.contains(",completed,") || row.contains(",fell,"),
            "a walking row is completed or fell: {row}"
        );
    }
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let mut checked = 0;
    for spec in grid.runs().expect("grid") {
        let run = dir.join("runs").join(&spec.id);
        assert!(run.join("run.json").exists() && run.join("strikes.jsonl").exists());
        // The `measured` row is the engine's own: its mean heel impulse and support-knee impulse
        // are the means over the run's settled heel strikes of the records' engine values.
        let settled = |r: &serde_json::Value| {
            let index = r["index"].as_u64().unwrap() as usize;
            StartUp::DEFAULT.is_settled(index, r["time_s"].as_f64().unwrap())
        };
        let text = std::fs::read_to_string(run.join("strikes.jsonl")).unwrap();
        let records: Vec<serde_json::Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .filter(|r: &serde_json::Value| r["first_contact"] != "ball" && settled(r))
            .collect();
        if records.is_empty() {
            continue;
        }
        let mean = |f: &dyn Fn(&serde_json::Value) -> f64| {
            records.iter().map(f).sum::<f64>() / records.len() as f64
        };
        let heel = mean(&|r| {
            let v = &r["engine_heel_impulse_n_s"];
            v[0].as_f64().unwrap().hypot(v[1].as_f64().unwrap())
        });
        let knee = mean(&|r| {
            r["engine_internal_magnitude_n_s"]["support_knee"]
                .as_f64()
                .unwrap()
        });
        let row: Vec<&str> = rows
            .iter()
            .map(|r| r.split(',').collect::<Vec<_>>())
            .find(|r| r[0] == spec.id && r[col("law")] == "measured")
            .expect("a measured row per run");
        let cell = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert!((cell("external_mean_n_s") - heel).abs() < 1e-9 * heel.max(1.0));
        assert!((cell("support_knee_mean_n_s") - knee).abs() < 1e-9 * knee.max(1.0));
        checked += 1;
        assert!(matches!(
            spec.surface,
            Surface::Ground | Surface::BeltKinematic
        ));
    }
    assert!(checked >= 1, "no run had a heel strike");
}

/// A sweep resumes only with the inputs it started with: the walking runner's description
/// changes with the gait file's contents, the coarse steps, the damping, CCD, the limit mode,
/// impact alignment and where the contact spheres sit.
#[test]
fn runner_description_follows_inputs_and_step_settings() {
    use heelstrike::sim::setup::StepSettings;
    use heelstrike::sweep::Runner;
    use heelstrike::sweep::walking::WalkRunner;
    let dir = std::env::temp_dir().join(format!("heelstrike-describe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let gait = dir.join("gait.toml");
    std::fs::copy("gaits/walk.toml", &gait).unwrap();
    let model = std::path::Path::new("models/so2008.toml");
    let default = WalkRunner::new(&gait, model).describe();
    assert_eq!(default, WalkRunner::new(&gait, model).describe());
    let fast = WalkRunner::new(&gait, model)
        .with_step(StepSettings::FAST)
        .describe();
    assert_ne!(default, fast, "--fast is another sweep");
    let other = |step: StepSettings| WalkRunner::new(&gait, model).with_step(step).describe();
    let d = StepSettings::DEFAULT;
    let f = StepSettings::FAST;
    assert_ne!(default, other(StepSettings { ccd: false, ..d }), "CCD");
    assert_ne!(fast, other(StepSettings { ccd: true, ..f }), "CCD");
    let near = StepSettings {
        limits_near_only: true,
        ..d
    };
    assert_ne!(default, other(near), "limits near their stops");
    let always = StepSettings {
        limits_near_only: false,
        ..f
    };
    assert_ne!(fast, other(always), "limits always on");
    let grid = StepSettings {
        align_impacts: false,
        ..d
    };
    assert_ne!(default, other(grid), "impact alignment");
    let spheres = StepSettings {
        spheres_at_start_placement: true,
        ..d
    };
    assert_ne!(default, other(spheres), "the contact spheres");
    let mut text = std::fs::read_to_string(&gait).unwrap();
    text.push_str("\n# edited\n");
    std::fs::write(&gait, text).unwrap();
    assert_ne!(default, WalkRunner::new(&gait, model).describe());
    let _ = std::fs::remove_dir_all(&dir);
}
