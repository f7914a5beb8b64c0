//! Cost of the heel-strike optimiser (`heelstrike optimise`, docs/optimise.md) on the default
//! problem (`gaits/paper_ground.toml`, every joint, the `engine` law, heel velocity held):
//!
//! - `search/4_angles`: the default `--vary` (trunk lean solved, front hip, knee and ankle free):
//!   four seeded particle swarms of 24 particles × 60 iterations, each best point and the
//!   scenario's posture refined by projected Newton, and the first-order check;
//! - `search/6_angles`: the same with the support hip and knee varied too;
//! - `objective`: one evaluation (closing solve, feasibility, the closed form at the sites).

use criterion::{Criterion, criterion_group, criterion_main};
use heelstrike::jobs::optimise::{OptimiseOptions, problem_of};
use heelstrike::optimise::{Problem, SearchSettings, search};
use heelstrike::scenario::Scenario;
use std::hint::black_box;
use std::path::Path;

fn problem(vary: &str) -> Problem {
    let o = OptimiseOptions {
        vary: vary.into(),
        ..OptimiseOptions::default()
    };
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("gaits/paper_ground.toml");
    problem_of(&o, Scenario::load(&file).expect("scenario")).expect("problem")
}

fn benches(c: &mut Criterion) {
    let settings = SearchSettings::default();
    let mut group = c.benchmark_group("search");
    group.sample_size(20);
    for (name, vary) in [
        ("4_angles", "trunk_lean,front_hip,front_knee,front_ankle"),
        (
            "6_angles",
            "trunk_lean,front_hip,front_knee,front_ankle,support_hip,support_knee",
        ),
    ] {
        let p = problem(vary);
        group.bench_function(name, |b| b.iter(|| search(black_box(&p), &settings)));
    }
    group.finish();
    let p = problem("trunk_lean,front_hip,front_knee,front_ankle");
    let x = p.free_values(&p.scenario.posture);
    c.bench_function("objective", |b| b.iter(|| p.feasible_value(black_box(&x))));
}

criterion_group!(optimise, benches);
criterion_main!(optimise);
