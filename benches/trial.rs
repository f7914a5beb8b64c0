//! Cost of analysing the shipped motion-capture trials (`gaits/trials/*.c3d`):
//!
//! - `analyse/<file>`: read the C3D, plates at the analog rate, marker fit, strikes, the closed
//!   form at each strike and the measured side (`trial::report::analyse`; no files written);
//! - `write_trial/<file>/{json,all}`: the files of one analysed trial, without and with the MCAP
//!   log and the figures (`jobs::trial::write_trial`);
//! - `sweep/jobs=<n>`: `sweep --runner trial` over the three trials with the command line's
//!   outputs (MCAP and figures) into a fresh folder, on 1 and 2 threads (`run_sweep`).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use heelstrike::jobs::trial::{TrialOutputs, write_trial};
use heelstrike::scenario::{GROUND_RESTITUTION, SurfaceKind};
use heelstrike::sweep::trial::TrialRunner;
use heelstrike::sweep::{Progress, SweepGrid, run_sweep};
use heelstrike::trial::report::{TrialSettings, analyse};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

const FILES: [&str; 3] = ["gait-raw.c3d", "gait-pig.c3d", "Walk1.c3d"];

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("gaits/trials")
        .join(name)
}

/// The command line's defaults: built-in marker map, the file's (or the plates') mass.
fn settings() -> TrialSettings {
    TrialSettings::load(None, None, None, GROUND_RESTITUTION, 0.8, 6.0).expect("defaults")
}

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!(
        "heelstrike-bench-trial-{name}-{}",
        std::process::id()
    ))
}

fn analysis_benches(c: &mut Criterion) {
    let s = settings();
    for name in FILES {
        let file = data(name);
        c.bench_function(&format!("analyse/{name}"), |b| {
            b.iter(|| analyse(black_box(&file), &s).expect("analysed"))
        });
        let a = analyse(&file, &s).expect("analysed");
        let out = scratch(name);
        for (tag, mcap_and_figures) in [("json", false), ("all", true)] {
            let outputs = TrialOutputs {
                mcap: mcap_and_figures,
                figures: mcap_and_figures,
            };
            c.bench_function(&format!("write_trial/{name}/{tag}"), |b| {
                b.iter(|| write_trial(black_box(&a), &out, outputs).expect("written"))
            });
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}

fn sweep_benches(c: &mut Criterion) {
    let grid = SweepGrid {
        speeds_m_per_s: Vec::new(),
        surfaces: vec![SurfaceKind::Ground],
        belt_masses_kg: Vec::new(),
        restitutions: None,
        duration_s: 60.0,
        trials: FILES.iter().map(|n| data(n)).collect(),
    };
    let outputs = TrialOutputs {
        mcap: true,
        figures: true,
    };
    let runner = TrialRunner::new(None, 0.8, 6.0, outputs).expect("the built-in map");
    let out = scratch("sweep");
    let mut group = c.benchmark_group("sweep");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(10));
    for jobs in [1, 2] {
        group.bench_function(format!("jobs={jobs}"), |b| {
            b.iter_batched(
                || {
                    let _ = std::fs::remove_dir_all(&out);
                },
                |()| {
                    let report = run_sweep(&grid, &runner, &out, jobs, None, Progress::Quiet)
                        .expect("the sweep runs");
                    assert_eq!(report.ran, FILES.len(), "every run is new");
                    report
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(trial, analysis_benches, sweep_benches);
criterion_main!(trial);
