//! A 60 s walk on the ground at 1.2 m/s, on one thread: the default gait at the default step
//! settings without and with the MCAP log, at the default's earlier coarse steps and at
//! `--fast`, and `gaits/walk_fastest.toml` at `--fastest` (docs/benchmarks.md). Ten samples of
//! one walk each.

use criterion::{Criterion, criterion_group, criterion_main};
use heelstrike::scenario::Surface;
use heelstrike::sim::setup::{Coarse, StepSettings, WalkArgs, walk_options};
use heelstrike::sim::{Status, walk};
use std::path::Path;
use std::time::Duration;

fn walk_60_s(c: &mut Criterion) {
    let mut group = c.benchmark_group("walk_60s_ground_1.2");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(40));
    let dir = std::env::temp_dir().join("heelstrike-bench-walk");
    for (name, gait, step, mcap) in [
        (
            "default, no log",
            "gaits/walk.toml",
            StepSettings::DEFAULT,
            false,
        ),
        (
            "default, MCAP log",
            "gaits/walk.toml",
            StepSettings::DEFAULT,
            true,
        ),
        (
            "default of the earlier coarse steps (2,4,4), no log",
            "gaits/walk.toml",
            StepSettings {
                coarse: Some(Coarse {
                    multiple: 2,
                    substeps: 4,
                    relax_iterations: 4,
                }),
                ..StepSettings::DEFAULT
            },
            false,
        ),
        ("fast, no log", "gaits/walk.toml", StepSettings::FAST, false),
        (
            "fastest, walk_fastest, no log",
            "gaits/walk_fastest.toml",
            StepSettings::FASTEST,
            false,
        ),
    ] {
        let options = walk_options(&WalkArgs {
            speed_m_per_s: Some(1.2),
            step,
            mcap,
            ..WalkArgs::new(
                Path::new(gait),
                Path::new("models/so2008.toml"),
                Surface::Ground,
                60.0,
            )
        })
        .expect("options");
        group.bench_function(name, |b| {
            b.iter(|| {
                let out = walk(&options, Some(&dir)).expect("walks");
                assert_eq!(out.summary.status, Status::Completed);
                out.summary.strikes
            })
        });
    }
    group.finish();
}

criterion_group!(benches, walk_60_s);
criterion_main!(benches);
