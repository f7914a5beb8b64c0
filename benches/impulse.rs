//! Cost of the closed-form heel-strike analysis on the default scenario (gaits/default_strike.toml).
//!
//! - `strike_one_law/<name>`: posture → assembled fixed-size system (`FastSystem::new`) → one law's
//!   external impulse, internal impulses by both routes (S matrix and Newton–Euler) and the impulse
//!   measures (every joint and the stack): the "one strike, one law";
//! - `strike_all_laws`: posture → system → all five laws with both routes, the pre-impact velocity,
//!   energies before and after, and the measures;
//! - `system_new`: `ImpactSystem::new` (the fixed-size system plus its dynamic-size copies and the
//!   kinematic tree), and `system_reference`: the dynamic-size reference route,
//!   `ImpactSystem::reference`;
//! - `law/<name>`: one law's external impulse, velocity jump and S-route internal impulses
//!   (`evaluate_law`);
//! - `law_full/<name>`: the same plus the Newton–Euler route and the impulse measures
//!   (every joint and the stack) on an assembled `ImpactSystem`;
//! - `analyse`: the whole analysis of the scenario (all laws, both routes, energies, measures,
//!   ellipsoids, report maps), and `heel_ellipsoid` (eq 24, 72 points) on its own.

use criterion::{Criterion, criterion_group, criterion_main};
use heelstrike::impulse::internal::newton_euler_internal;
use heelstrike::impulse::measure::{heel_ellipsoid, joint_measure, stack_measure};
use heelstrike::impulse::{FastSystem, ImpactSystem, Law, analyse, evaluate_law};
use heelstrike::scenario::Scenario;
use std::hint::black_box;
use std::path::Path;

fn scenario() -> Scenario {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("gaits/default_strike.toml");
    Scenario::load(&file).expect("the default scenario loads")
}

fn strikes(c: &mut Criterion, s: &Scenario) {
    let v = s.relative_heel_velocity();
    let (e, mu) = (s.restitution, s.friction);
    for law in Law::ALL {
        c.bench_function(&format!("strike_one_law/{}", law.name()), |b| {
            b.iter(|| {
                let system = FastSystem::new(black_box(&s.model), black_box(&s.posture), s.surface);
                let routes = system.law_routes(law, black_box(v), e, mu);
                black_box((routes, system.measures()))
            })
        });
    }
    c.bench_function("strike_all_laws", |b| {
        b.iter(|| {
            let system = FastSystem::new(black_box(&s.model), black_box(&s.posture), s.surface);
            let laws = system.strike_all_laws(black_box(v), e, mu);
            black_box((laws, system.measures()))
        })
    });
}

fn benches(c: &mut Criterion) {
    let s = scenario();
    let v = s.relative_heel_velocity();
    let (e, mu) = (s.restitution, s.friction);

    strikes(c, &s);
    c.bench_function("system_new", |b| {
        b.iter(|| ImpactSystem::new(black_box(&s.model), black_box(&s.posture), s.surface))
    });
    c.bench_function("system_reference", |b| {
        b.iter(|| ImpactSystem::reference(black_box(&s.model), black_box(&s.posture), s.surface))
    });

    let system = ImpactSystem::new(&s.model, &s.posture, s.surface);
    for law in Law::ALL {
        c.bench_function(&format!("law/{}", law.name()), |b| {
            b.iter(|| evaluate_law(black_box(&system), law, black_box(v), e, mu))
        });
        c.bench_function(&format!("law_full/{}", law.name()), |b| {
            b.iter(|| {
                let out = evaluate_law(black_box(&system), law, black_box(v), e, mu);
                let ne = newton_euler_internal(&system, &out.velocity_jump, out.external.vector);
                let joints = system.internal_map.map(|m| joint_measure(&m));
                let stack = stack_measure(&system.internal_map);
                black_box((out, ne, joints, stack))
            })
        });
    }

    c.bench_function("analyse", |b| b.iter(|| analyse(black_box(&s))));
    c.bench_function("heel_ellipsoid", |b| {
        b.iter(|| heel_ellipsoid(black_box(&system.delassus), e, 72))
    });
}

criterion_group!(impulse, benches);
criterion_main!(impulse);
