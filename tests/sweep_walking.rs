//! A sweep of walking runs: every run ends with a status (a fall is a row with its cause and time,
//! not a failure) and each run folder holds the walk's own records.

use heelstrike::scenario::Surface;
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
        duration_s: 1.0,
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
    for spec in grid.runs().expect("grid") {
        let run = dir.join("runs").join(&spec.id);
        assert!(run.join("run.json").exists() && run.join("strikes.jsonl").exists());
        assert!(matches!(
            spec.surface,
            Surface::Ground | Surface::BeltKinematic
        ));
    }
}
