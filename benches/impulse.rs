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
//!   ellipsoids, report maps), and `heel_ellipsoid` (eq 24, 72 points) on its own;
//! - `unilateral/<case>`: the `unilateral` law from the floating state (the default posture with
//!   the chain's pre-impact velocity field): floating body and inertia matrix, constraint rows and
//!   Delassus matrix, the inelastic modes, the restitution pass (and settle stage), the outputs.
//!   `pinned`: heel and a pinned support ball (the `engine` law's case); `heel_ball`: heel and a
//!   unilateral support ball (which lifts); `walking`: heel, support ball and support heel, and
//!   the support knee on its hyperextension stop;
//! - `unilateral_walk/<law>`: both walking laws as a walk's strike takes them
//!   (`sim::support::WalkingLaws::at`, per law: the input, the support's creep taken out, the
//!   strike and the reference without the striking foot, the records), from the last strike of
//!   an 8 s ground walk at 1.2 m/s (heel and support ball with its standing impulse); and
//!   `unilateral_walk/unilateral` and `unilateral_walk/unilateral_rigid`: the law alone on that
//!   strike's input (state → every output).

use criterion::{Criterion, criterion_group, criterion_main};
use heelstrike::impulse::internal::newton_euler_internal;
use heelstrike::impulse::measure::{heel_ellipsoid, joint_measure, stack_measure};
use heelstrike::impulse::unilateral::{
    Contact, FloatingJoint, FloatingState, Limit, Options, Stop, unilateral,
};
use heelstrike::impulse::{FastSystem, ImpactSystem, Law, Role, analyse, evaluate_law};
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::sim::setup::{WalkArgs, walk_options};
use heelstrike::sim::state::posture_of;
use heelstrike::sim::support::{LawInput, SupportState, WalkingLaws};
use heelstrike::sim::walk::walk_forks;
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

fn unilateral_cases(c: &mut Criterion, s: &Scenario) {
    let v = s.relative_heel_velocity();
    let (e, mu) = (s.restitution, s.friction);
    let m = &s.model;
    let system = FastSystem::new(m, &s.posture, s.surface);
    let qd = system.pre_impact_velocity(v);
    let state = FloatingState::pinned(m, &s.posture, qd.as_slice()).expect("chain rates");
    let heel = Contact::unilateral(Role::FrontFoot, m.heel_local(), mu, e, true);
    let ball = Contact::unilateral(Role::SupportFoot, m.ball_local(), mu, e, false);
    let support_heel = Contact::unilateral(Role::SupportFoot, m.heel_local(), mu, e, false);
    let pin = Contact::pinned(Role::SupportFoot, m.ball_local());
    let knee = Limit {
        joint: FloatingJoint::SupportKnee,
        stop: Stop::Upper,
    };
    let cases: [(&str, Vec<Contact>, Vec<Limit>); 3] = [
        ("pinned", vec![heel, pin], vec![]),
        ("heel_ball", vec![heel, ball], vec![]),
        ("walking", vec![heel, ball, support_heel], vec![knee]),
    ];
    let options = Options::on(s.surface);
    let mut group = c.benchmark_group("unilateral");
    for (name, contacts, limits) in &cases {
        group.bench_function(*name, |b| {
            b.iter(|| {
                unilateral(m, black_box(&state), contacts, limits, &options).expect("resolves")
            })
        });
    }
    group.finish();
}

/// The state before a settled strike of an 8 s ground walk at 1.2 m/s, and the walk's options.
fn walk_strike() -> (heelstrike::sim::WalkOptions, SupportState) {
    let args = WalkArgs::default_walk(Surface::Ground, 8.0, 1.2);
    let o = walk_options(&args).expect("options");
    let (_, forks) = walk_forks(&o).expect("walks");
    let f = forks.last().expect("strikes");
    let posture = posture_of(&f.before, f.front);
    (o, SupportState::read(&f.before, f.front, &posture))
}

fn walking_laws(c: &mut Criterion) {
    let (o, state) = walk_strike();
    let mu_e = (o.friction, o.restitution);
    let mut group = c.benchmark_group("unilateral_walk");
    group.bench_function("both_laws", |b| {
        b.iter(|| {
            WalkingLaws::at(
                &o.model,
                black_box(&state),
                o.surface,
                mu_e,
                (1e-4, 6e-4),
                0.0,
            )
        })
    });
    for (name, window) in [("unilateral", Some(6e-4)), ("unilateral_rigid", None)] {
        let input = LawInput::new(&state, o.surface, mu_e, 1e-4, window);
        group.bench_function(name, |b| {
            b.iter(|| {
                input
                    .evaluate(&o.model, black_box(&state.state))
                    .expect("resolves")
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let s = scenario();
    unilateral_cases(c, &s);
    walking_laws(c);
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
