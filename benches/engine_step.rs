//! Cost of one engine step: the 7-link body standing on the ground (default heel-strike posture,
//! support ball and front heel on the surface, gravity on, no joint torques), after 20 steps of
//! settling, at the default settings (4 substeps, 8 relax sweeps), with 4 relax sweeps and with
//! rapier's default single relax sweep.

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use heelstrike::engine::{EngineSettings, World};
use heelstrike::scenario::Scenario;
use std::hint::black_box;
use std::path::Path;

fn standing_world(settings: &EngineSettings) -> World {
    let scenario =
        Scenario::load(Path::new("gaits/paper_ground.toml")).expect("the ground scenario loads");
    let mut world = World::from_scenario(&scenario, settings).expect("the world builds");
    for _ in 0..20 {
        world.step();
    }
    world
}

fn engine_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("engine_step");
    for (name, settings) in [
        (
            "default (4 substeps, 8 relax sweeps)",
            EngineSettings::default(),
        ),
        (
            "4 substeps, 4 relax sweeps",
            EngineSettings {
                relax_iterations: 4,
                ..Default::default()
            },
        ),
        (
            "4 substeps, 1 relax sweep",
            EngineSettings {
                relax_iterations: 1,
                ..Default::default()
            },
        ),
        (
            "1 substep, 1 relax sweep",
            EngineSettings {
                substeps: 1,
                relax_iterations: 1,
                ..Default::default()
            },
        ),
    ] {
        group.bench_function(name, |b| {
            b.iter_batched_ref(
                || standing_world(&settings),
                |world| {
                    world.step();
                    black_box(world.time_s())
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = engine_step
}
criterion_main!(benches);
