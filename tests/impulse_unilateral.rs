//! The `unilateral` impact law (floating body, unilateral Coulomb contacts, joint limits, the
//! engine's inelastic stage, restitution pass and settle stage) held to its defining conditions.
//!
//! Invariants pinned here, on the default posture, Winter postures and random ones over the
//! model's joint ranges with random velocity fields:
//! - inelastic stage: 0 ≤ λ_n ⊥ v_n ≥ 0, |λ_t| ≤ μ λ_n, a slipping contact on the cone with its
//!   friction opposing the slip, limits 0 ≤ λ ⊥ rate ≥ 0; the reported residual vanishes;
//! - after all stages: every normal impulse and limit impulse ≥ 0, no contact or limit
//!   approaching, the bouncy heel leaving at −e·v_n⁻ when nothing needed settling;
//! - momentum: the body's linear momentum change is the sum of the contact impulses, its angular
//!   momentum change about a point the sum of their moments; both internal routes agree;
//! - energy never increases (e ≤ 1, one bouncy contact);
//! - the pinned support with the chain's velocity field reproduces `Law::Engine` of
//!   `FastSystem` (heel impulse, every internal impulse, energies) to 1e-12 relative, on the
//!   ground and on driven and inertial belts;
//! - limiting cases: a heel alone (free-floating body) is `Law::Engine` on the floating body's
//!   own 2×2 heel Delassus matrix; μ = 0 gives no tangential impulse; e = 0 no restitution;
//!   a limit that the impact does not push into changes nothing; a driven belt is Galilean;
//! - the inelastic stage's two solvers: the pivoting search and the full enumeration agree where
//!   the problem has one solution (μ = 0), and each solution meets every condition otherwise;
//! - bad input is an error, never a panic.

use heelstrike::error::Error;
use heelstrike::impulse::laws::external_impulse;
use heelstrike::impulse::unilateral::body::{FloatingBody, TRUNK_ANGLE, TRUNK_X};
use heelstrike::impulse::unilateral::constraint::Rows;
use heelstrike::impulse::unilateral::lcp;
use heelstrike::impulse::unilateral::{
    Contact, ContactMode, Coordinates, FloatingJoint, FloatingState, Limit, Options,
    PinsInRestitution, Stop, Unilateral, unilateral,
};
use heelstrike::impulse::{FastSystem, Law, Regime, Role};
use heelstrike::model::{Model, SegmentKind};
use heelstrike::posture::{Posture, PostureAngle, close_posture};
use heelstrike::scenario::{Scenario, Surface};
use heelstrike::tree::{cross, rotation};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::Path;

const TOL: f64 = 1e-12;

fn model() -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/so2008.toml"))
        .expect("the so2008 model loads")
}

/// Winter's heel-strike angles (trunk lean, front hip, knee, ankle, support hip, knee, ankle), deg.
const WINTER: [f64; 7] = [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20];

fn posture_deg(deg: [f64; 7]) -> Posture {
    let r = deg.map(f64::to_radians);
    Posture::from_radians(r)
}

/// The default strike posture and Winter postures around it, closed on the surface.
fn postures(model: &Model) -> Vec<Posture> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("gaits/default_strike.toml");
    let default = Scenario::load(&file)
        .expect("the default scenario loads")
        .posture;
    let offsets: [([f64; 7], PostureAngle); 3] = [
        (
            [0.0, 8.0, 6.0, -5.0, -4.0, 5.0, 3.0],
            PostureAngle::TrunkLean,
        ),
        (
            [0.0, -6.0, 0.0, 8.0, 5.0, -6.0, -4.0],
            PostureAngle::TrunkLean,
        ),
        (
            [3.0, 10.0, 10.0, 0.0, 0.0, 0.0, 0.0],
            PostureAngle::SupportAnkle,
        ),
    ];
    let mut all = vec![default];
    for (o, solve) in offsets {
        let deg = std::array::from_fn(|i| WINTER[i] + o[i]);
        all.push(close_posture(model, posture_deg(deg), Some(solve)).expect("closes"));
    }
    all
}

/// Largest |a − b| relative to the largest |value| of the set.
fn difference(a: &[Vector2<f64>], b: &[Vector2<f64>]) -> f64 {
    let (mut diff, mut scale) = (0.0_f64, 0.0_f64);
    for (x, y) in a.iter().zip(b) {
        diff = diff.max((x - y).amax());
        scale = scale.max(x.amax()).max(y.amax());
    }
    if scale == 0.0 { diff } else { diff / scale }
}

fn heel(model: &Model, mu: f64, e: f64) -> Contact {
    Contact::unilateral(Role::FrontFoot, model.heel_local(), mu, e, true)
}

fn support_ball(model: &Model, mu: f64, e: f64) -> Contact {
    Contact::unilateral(Role::SupportFoot, model.ball_local(), mu, e, false)
}

fn support_heel(model: &Model, mu: f64, e: f64) -> Contact {
    Contact::unilateral(Role::SupportFoot, model.heel_local(), mu, e, false)
}

/// The support-pinned chain's state for heel velocity `v_rel` (surface frame).
fn pinned_state(
    model: &Model,
    posture: &Posture,
    system: &FastSystem,
    v: Vector2<f64>,
) -> FloatingState {
    let qd = system.pre_impact_velocity(v);
    FloatingState::pinned(model, posture, qd.as_slice()).expect("7 or 8 chain rates")
}

#[test]
fn pinned_support_is_the_engine_law() {
    let model = model();
    let surfaces = [
        Surface::Ground,
        Surface::BeltKinematic,
        Surface::BeltInertial { mass_kg: 5.0 },
        Surface::BeltInertial { mass_kg: 20.0 },
        Surface::BeltInertial { mass_kg: 200.0 },
    ];
    // Sliding (the paper's velocity), sticking, and a steep landing.
    let velocities = [
        Vector2::new(1.2, -0.15),
        Vector2::new(0.3, -0.15),
        Vector2::new(0.1, -0.6),
    ];
    let mut checked = [0usize; 2];
    for posture in postures(&model) {
        for surface in surfaces {
            let system = FastSystem::new(&model, &posture, surface);
            for v in velocities {
                for (mu, e) in [(0.8, 0.8), (0.3, 0.0), (5.0, 0.5), (0.0, 0.8)] {
                    let law = system.strike_law(Law::Engine, v, e, mu);
                    if law.routes.external.regime == Regime::IllPosed {
                        continue;
                    }
                    let state = pinned_state(&model, &posture, &system, v);
                    let contacts = [
                        heel(&model, mu, e),
                        Contact::pinned(Role::SupportFoot, model.ball_local()),
                    ];
                    let out = unilateral(&model, &state, &contacts, &[], &Options::on(surface))
                        .expect("the pinned impact resolves");
                    let heel_out = out.contacts()[0];
                    let r = &law.routes;
                    let what = format!("{surface:?} v {v:?} μ {mu} e {e}");
                    assert!(
                        difference(&[heel_out.impulse], &[r.external.vector]) < TOL,
                        "heel {what}: {} vs {}",
                        heel_out.impulse,
                        r.external.vector
                    );
                    assert!(
                        heel_out.velocity_before.metric_distance(&v) < TOL,
                        "heel velocity before {what}"
                    );
                    assert!(
                        difference(&out.internal, &r.internal) < TOL,
                        "internal (S) {what}"
                    );
                    assert!(
                        difference(&out.internal, &r.internal_newton_euler) < TOL,
                        "internal (NE) {what}"
                    );
                    assert!(
                        difference(&out.internal_from_support, &r.internal) < TOL,
                        "internal from support {what}"
                    );
                    // Against the internal set it belongs to (a small impulse carries its set's rounding).
                    let mut ours = out.internal.to_vec();
                    ours[0] = out.support_contact;
                    assert!(difference(&ours, &r.internal) < TOL, "support {what}");
                    let energy = law.kinetic_energy_before.max(1e-300);
                    assert!(
                        (out.kinetic_energy_before - law.kinetic_energy_before).abs()
                            < TOL * energy,
                        "{what}"
                    );
                    assert!(
                        (out.kinetic_energy_after - law.kinetic_energy_after).abs() < TOL * energy,
                        "{what}"
                    );
                    assert!(
                        out.settle_mode.is_none(),
                        "nothing to settle with the pin held {what}"
                    );
                    let stuck = heel_out.mode == ContactMode::Stick;
                    if mu == 0.0 {
                        assert_eq!(heel_out.mode, ContactMode::Frictionless, "{what}");
                    } else {
                        assert_eq!(
                            stuck,
                            r.external.regime == Regime::Stick,
                            "{what}: {:?}",
                            heel_out.mode
                        );
                    }
                    checked[usize::from(stuck)] += 1;
                }
            }
        }
    }
    assert!(
        checked[0] > 20 && checked[1] > 20,
        "both regimes checked: {checked:?}"
    );
}

/// A heel alone: the free-floating body, whose law is `engine` on its own heel Delassus matrix.
#[test]
fn heel_alone_is_the_engine_law_of_the_floating_body() {
    let model = model();
    for posture in postures(&model) {
        let points = posture.points(&model);
        let com =
            points.hip + rotation(-posture.trunk_lean) * model.inertial(SegmentKind::Trunk).com;
        for (k, (mu, e)) in [(0.8, 0.8), (0.3, 0.0), (0.0, 0.5), (3.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            let velocity = Coordinates::from_fn(|i, _| {
                if i == 0 {
                    0.0
                } else {
                    ((i * 7 + k * 3) % 11) as f64 * 0.2 - 1.0
                }
            });
            let state = FloatingState {
                posture,
                trunk_com: com,
                velocity,
            };
            let contacts = [heel(&model, mu, e)];
            let body = FloatingBody::new(&model, &state, Surface::Ground).expect("body");
            let rows = Rows::new(&body, &contacts, &[]);
            let w = rows.delassus;
            let k_heel = Matrix2::new(w[(1, 1)], w[(1, 0)], w[(0, 1)], w[(0, 0)]);
            let out = unilateral(
                &model,
                &state,
                &contacts,
                &[],
                &Options::on(Surface::Ground),
            )
            .expect("resolves");
            let c = out.contacts()[0];
            if c.velocity_before.y >= 0.0 {
                assert_eq!(
                    c.impulse,
                    Vector2::zeros(),
                    "a separating heel takes no impulse"
                );
                continue;
            }
            let law = external_impulse(Law::Engine, &k_heel, c.velocity_before, e, mu);
            assert!(
                difference(&[c.impulse], &[law.vector]) < TOL,
                "{} vs {}",
                c.impulse,
                law.vector
            );
        }
    }
}

/// A random impact: the heel striking, the support ball and (sometimes) heel loaded, some joints
/// at a stop.
#[derive(Debug, Clone)]
struct Case {
    posture: Posture,
    velocity: Coordinates,
    mu: [f64; 3],
    e: f64,
    support_heel: bool,
    limits: Vec<Limit>,
    /// Standing impulses of the support ball and heel: normal (N·s) and tangential as a
    /// fraction of the cone, μ·normal.
    preload: [(f64, f64); 2],
}

fn case_strategy() -> impl Strategy<Value = Case> {
    let m = model();
    let l = m.joint_limits;
    let range = |r: [f64; 2]| (r[0].to_radians())..(r[1].to_radians());
    let posture = (
        -0.3..0.3_f64,
        range(l.hip_deg),
        range(l.knee_deg),
        range(l.ankle_deg),
        range(l.hip_deg),
        range(l.knee_deg),
        range(l.ankle_deg),
    )
        .prop_map(|(a, b, c, d, e, f, g)| Posture {
            trunk_lean: a,
            front_hip: b,
            front_knee: c,
            front_ankle: d,
            support_hip: e,
            support_knee: f,
            support_ankle: g,
        });
    let velocity = proptest::collection::vec(-2.0..2.0_f64, 9)
        .prop_map(|v| Coordinates::from_fn(|i, _| if i == 0 { 0.0 } else { v[i - 1] }));
    let limit = (0..6usize, any::<bool>()).prop_map(|(j, upper)| Limit {
        joint: FloatingJoint::ALL[j],
        stop: if upper { Stop::Upper } else { Stop::Lower },
    });
    (
        posture,
        velocity,
        [0.0..2.0_f64, 0.0..2.0_f64, 0.0..2.0_f64],
        0.0..1.0_f64,
        any::<bool>(),
        proptest::collection::vec(limit, 0..3),
        std::array::from_fn::<_, 2, _>(|_| (prop_oneof![Just(0.0), 0.0..0.5_f64], -1.0..1.0_f64)),
    )
        .prop_map(
            |(posture, velocity, mu, e, support_heel, mut limits, preload)| {
                limits.sort_by_key(|l| l.joint as usize);
                limits.dedup_by_key(|l| l.joint);
                Case {
                    posture,
                    velocity,
                    mu,
                    e,
                    support_heel,
                    limits,
                    preload,
                }
            },
        )
}

fn contacts_of(model: &Model, case: &Case) -> Vec<Contact> {
    let standing = |k: usize| {
        let (n, t) = case.preload[k];
        Vector2::new(t * case.mu[k + 1] * n, n)
    };
    let mut c = vec![
        heel(model, case.mu[0], case.e),
        support_ball(model, case.mu[1], case.e).with_preload(standing(0)),
    ];
    if case.support_heel {
        c.push(support_heel(model, case.mu[2], case.e).with_preload(standing(1)));
    }
    c
}

/// The random case without standing impulses.
fn rigid(case: &Case) -> Case {
    Case {
        preload: [(0.0, 0.0); 2],
        ..case.clone()
    }
}

fn resolve(
    model: &Model,
    case: &Case,
    contacts: &[Contact],
    limits: &[Limit],
) -> (FloatingState, Unilateral) {
    let state = FloatingState {
        posture: case.posture,
        trunk_com: Vector2::new(0.1, 0.9),
        velocity: case.velocity,
    };
    let out = unilateral(
        model,
        &state,
        contacts,
        limits,
        &Options::on(Surface::Ground),
    )
    .expect("every random impact resolves");
    (state, out)
}

/// The inelastic stage's conditions and the post-impact ones.
fn check_conditions(out: &Unilateral, contacts: &[Contact]) -> Result<(), TestCaseError> {
    let p = out.contacts().iter().fold(1e-9_f64, |m, c| {
        m.max(c.impulse.amax())
            .max(c.inelastic.amax())
            .max(c.standing.amax())
    });
    let p = out
        .limits()
        .iter()
        .fold(p, |m, l| m.max(l.impulse.abs()).max(l.inelastic.abs()));
    let v = out
        .contacts()
        .iter()
        .fold(1e-12_f64, |m, c| m.max(c.velocity_before.amax()));
    let (tp, tv) = (1e-8 * p, 1e-8 * v);
    prop_assert!(out.residual <= tp, "residual {}", out.residual);
    // The conditions hold for the totals: standing + impulsive impulse.
    for (c, contact) in out.contacts().iter().zip(contacts) {
        let (f, u) = (c.inelastic + c.standing, c.velocity_inelastic);
        prop_assert!(f.y >= -tp && u.y >= -tv, "inelastic {f} {u}");
        prop_assert!(f.y <= tp || u.y.abs() <= tv, "complementarity {f} {u}");
        prop_assert!(f.x.abs() <= contact.friction * f.y + tp, "cone {f}");
        prop_assert!(
            u.x.abs() <= tv || f.x * u.x <= 0.0,
            "friction opposes slip {f} {u}"
        );
        if u.x.abs() > tv && f.y > tp {
            prop_assert!(
                (f.x.abs() - contact.friction * f.y).abs() <= tp,
                "slip on the cone {f} {u}"
            );
        }
        prop_assert!(
            c.impulse.y + c.standing.y >= -tp,
            "pushes only {}",
            c.impulse
        );
        prop_assert!(
            c.velocity_after.y >= -tv,
            "does not approach after {}",
            c.velocity_after
        );
    }
    for l in out.limits() {
        prop_assert!(l.inelastic >= -tp && l.rate_inelastic >= -tv, "limit {l:?}");
        prop_assert!(
            l.inelastic <= tp || l.rate_inelastic.abs() <= tv,
            "limit complementarity {l:?}"
        );
        prop_assert!(
            l.impulse >= -tp && l.rate_after >= -tv,
            "limit pushes only {l:?}"
        );
    }
    let h = out.contacts()[0];
    if out.settle_mode.is_none() && h.velocity_before.y < 0.0 && h.inelastic.y > tp {
        let target = -contacts[0].restitution * h.velocity_before.y;
        prop_assert!(
            (h.velocity_after.y - target).abs() <= tv,
            "heel leaves at −e v_n: {} vs {target}",
            h.velocity_after.y
        );
    }
    Ok(())
}

/// Linear and angular momentum change of the body against the contact impulses (about `o`).
fn check_momentum(
    model: &Model,
    state: &FloatingState,
    out: &Unilateral,
) -> Result<(), TestCaseError> {
    let body = FloatingBody::new(model, state, Surface::Ground).expect("body");
    let dp = body.momentum_change(&out.velocity_jump);
    let linear: Vector2<f64> = dp.iter().sum();
    let external: Vector2<f64> = out.contacts().iter().map(|c| c.impulse).sum();
    // Limit impulses (N·m·s) over a metre of lever enter the rounding too.
    let scale = out
        .contacts()
        .iter()
        .fold(1e-12_f64, |m, c| m.max(c.impulse.amax()));
    let scale = out
        .limits()
        .iter()
        .fold(scale, |m, l| m.max(l.impulse.abs()));
    prop_assert!(
        (linear - external).amax() <= 1e-10 * scale,
        "linear {linear} vs {external}"
    );
    let o = Vector2::new(-0.3, 0.2);
    let mut angular = 0.0;
    for (i, role) in Role::ALL.into_iter().enumerate() {
        let dw = (FloatingBody::angular_jacobian(role) * out.velocity_jump)[0];
        angular += cross(body.com[i] - o, dp[i]) + body.inertia[i] * dw;
    }
    let moment: f64 = out
        .contacts()
        .iter()
        .map(|c| cross(c.point - o, c.impulse))
        .sum();
    prop_assert!(
        (angular - moment).abs() <= 1e-10 * scale,
        "angular {angular} vs {moment}"
    );
    prop_assert!(
        difference(&out.internal, &out.internal_from_support) <= 1e-10,
        "routes"
    );
    prop_assert!((out.internal[0] - out.support_contact).amax() <= 1e-10 * scale);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: RngSeed::Fixed(14),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_impacts_meet_the_law(case in case_strategy()) {
        let model = model();
        let contacts = contacts_of(&model, &case);
        let (state, out) = resolve(&model, &case, &contacts, &case.limits);
        check_conditions(&out, &contacts)?;
        check_momentum(&model, &state, &out)?;
        // A released standing impulse does work the impact does not (in a walk it balanced the
        // weight over the window): energy cannot rise only in the rigid limit.
        if case.preload.iter().all(|p| p.0 == 0.0) {
            let ke = out.kinetic_energy_before;
            prop_assert!(out.kinetic_energy_after <= ke * (1.0 + 1e-12), "energy {} → {}", ke, out.kinetic_energy_after);
        }
    }

    /// A limit acts only when the impact would drive its joint into the stop (e = 0: one stage).
    #[test]
    fn limits_only_push(case in case_strategy()) {
        let model = model();
        // Rigid contacts: with sliding friction the problem may have several solutions, and a
        // standing impulse changes which one the search meets first (each is checked above).
        let case = Case { e: 0.0, ..rigid(&case) };
        let contacts = contacts_of(&model, &case);
        let (_, free) = resolve(&model, &case, &contacts, &[]);
        let (_, held) = resolve(&model, &case, &contacts, &case.limits);
        let into_stop = case.limits.iter().any(|l| {
            l.sign() * free.velocity_after[l.joint.coordinate()] < 0.0
        });
        if !into_stop && free.inelastic_mode.contacts == held.inelastic_mode.contacts {
            let scale = free.velocity_after.amax();
            prop_assert!((free.velocity_after - held.velocity_after).amax() <= 1e-9 * scale);
            for l in held.limits() {
                prop_assert!(l.impulse.abs() <= 1e-9 * free.front_external.amax().max(1e-12), "{l:?}");
            }
        }
        for l in held.limits() {
            prop_assert!(l.impulse >= -1e-12 && l.rate_after >= -1e-9 * scale_of(&free), "{l:?}");
        }
    }
}

fn scale_of(out: &Unilateral) -> f64 {
    out.velocity_before.amax().max(1e-12)
}

/// μ = 0: no tangential impulse anywhere; e = 0: no restitution, contacts in contact stay at v_n = 0.
#[test]
fn frictionless_and_plastic_limits() {
    let model = model();
    for posture in postures(&model) {
        let system = FastSystem::new(&model, &posture, Surface::Ground);
        let state = pinned_state(&model, &posture, &system, Vector2::new(1.2, -0.15));
        for (mu, e) in [(0.0, 0.8), (0.8, 0.0), (0.0, 0.0)] {
            let contacts = [
                heel(&model, mu, e),
                support_ball(&model, mu, e),
                support_heel(&model, mu, e),
            ];
            let out = unilateral(
                &model,
                &state,
                &contacts,
                &[],
                &Options::on(Surface::Ground),
            )
            .expect("resolves");
            let scale = out.front_external.amax();
            for c in out.contacts() {
                if mu == 0.0 {
                    assert!(c.impulse.x.abs() <= 1e-14 * scale, "μ = 0: {}", c.impulse);
                }
                if e == 0.0 {
                    assert_eq!(c.restitution, 0.0);
                    if c.impulse.y > 1e-12 * scale {
                        assert!(
                            c.velocity_after.y.abs() <= 1e-12,
                            "plastic: {}",
                            c.velocity_after
                        );
                    }
                }
            }
            if mu == 0.0 {
                let h = out.contacts()[0];
                assert!(
                    (h.velocity_after.y + e * h.velocity_before.y).abs() < 1e-12
                        || out.settle_mode.is_some()
                );
            }
        }
    }
}

/// On the default posture with the support ball and heel as unilateral contacts: the support
/// contact cannot pull, unlike the pin.
#[test]
fn unilateral_support_does_not_pull() {
    let model = model();
    let posture = postures(&model)[0];
    let system = FastSystem::new(&model, &posture, Surface::Ground);
    let v = Vector2::new(1.2, -0.15);
    let pinned = system.law_routes(Law::Engine, v, 0.8, 0.8);
    assert!(
        pinned.internal[0].y < 0.0,
        "the pin pulls the ball down: {}",
        pinned.internal[0]
    );
    let state = pinned_state(&model, &posture, &system, v);
    let contacts = [heel(&model, 0.8, 0.8), support_ball(&model, 0.8, 0.8)];
    let out = unilateral(
        &model,
        &state,
        &contacts,
        &[],
        &Options::on(Surface::Ground),
    )
    .expect("resolves");
    assert!(out.support_contact.y >= 0.0, "{}", out.support_contact);
    assert_eq!(
        out.contacts()[1].mode,
        ContactMode::Separate,
        "the ball lifts"
    );
    assert!(out.contacts()[1].velocity_after.y > 0.0);
}

/// A support ball carrying a standing impulse larger than the pin's pull stays put: the law is
/// then the passive pin's (stick in the inelastic stage, passive in the restitution pass, stopped
/// by the settle stage), whatever the standing impulse; below the pull the ball either
/// unloads completely (total normal impulse 0, the impulsive part −preload) and lifts, or slides on
/// its cone.
#[test]
fn standing_impulse_holds_the_support_until_the_impact_unloads_it() {
    let model = model();
    let surfaces = [
        Surface::Ground,
        Surface::BeltKinematic,
        Surface::BeltInertial { mass_kg: 20.0 },
    ];
    let passive = |surface| Options {
        pins: PinsInRestitution::Passive,
        ..Options::on(surface)
    };
    let mut unloaded = 0;
    for posture in postures(&model) {
        for surface in surfaces {
            let system = FastSystem::new(&model, &posture, surface);
            for v in [Vector2::new(1.2, -0.15), Vector2::new(0.3, -0.4)] {
                let state = pinned_state(&model, &posture, &system, v);
                let pin = [
                    heel(&model, 0.8, 0.8),
                    Contact::pinned(Role::SupportFoot, model.ball_local()),
                ];
                let pinned =
                    unilateral(&model, &state, &pin, &[], &passive(surface)).expect("resolves");
                let pull = pinned.contacts()[1].impulse;
                // Twice and a hundred times what the pin needs, inside the cone.
                let needed = (-pull.y).max(pull.x.abs() / 0.8).max(1e-3);
                for factor in [2.0, 100.0] {
                    let standing = Vector2::new(0.0, factor * needed);
                    let ball = support_ball(&model, 0.8, 0.8).with_preload(standing);
                    let contacts = [heel(&model, 0.8, 0.8), ball];
                    let out = unilateral(&model, &state, &contacts, &[], &Options::on(surface))
                        .expect("resolves");
                    // Shifting the rows by the standing impulse costs its size in rounding.
                    let tol = 1e-13 * factor * needed / pull.amax().max(1e-3) + 1e-12;
                    let a: Vec<Vector2<f64>> = out
                        .contacts()
                        .iter()
                        .map(|c| c.impulse)
                        .chain(out.internal)
                        .collect();
                    let b: Vec<Vector2<f64>> = pinned
                        .contacts()
                        .iter()
                        .map(|c| c.impulse)
                        .chain(pinned.internal)
                        .collect();
                    let d = difference(&a, &b);
                    assert!(d <= tol, "{surface:?} {v} ×{factor}: {d:e} > {tol:e}");
                    assert!(out.contacts()[1].velocity_after.amax() <= 1e-12 * v.amax() * 10.0);
                }
                if pull.y < 0.0 {
                    // Half the pull: the ball lifts or slides.
                    let standing = Vector2::new(0.0, -0.5 * pull.y);
                    let ball = support_ball(&model, 0.8, 0.8).with_preload(standing);
                    let contacts = [heel(&model, 0.8, 0.8), ball];
                    let out = unilateral(&model, &state, &contacts, &[], &Options::on(surface))
                        .expect("resolves");
                    let c = out.contacts()[1];
                    let total = c.impulse + c.standing;
                    let tol = 1e-12 * pull.amax();
                    let lifts = total.y.abs() <= tol && c.velocity_after.y > 0.0;
                    let slides = (total.x.abs() - 0.8 * total.y).abs() <= tol
                        && c.velocity_after.x.abs() > 0.0
                        && total.x * c.velocity_after.x < 0.0;
                    assert!(lifts || slides, "{surface:?} {v}: {c:?}");
                    unloaded += 1;
                }
            }
        }
    }
    assert!(unloaded > 0, "some strike pulls on the pin");
}

/// A driven belt is the ground in the belt's frame.
#[test]
fn driven_belt_is_galilean() {
    let model = model();
    let posture = postures(&model)[1];
    let system = FastSystem::new(&model, &posture, Surface::Ground);
    let state = pinned_state(&model, &posture, &system, Vector2::new(0.9, -0.3));
    let contacts = [
        heel(&model, 0.6, 0.7),
        support_ball(&model, 0.6, 0.7),
        support_heel(&model, 0.6, 0.7),
    ];
    let ground = unilateral(
        &model,
        &state,
        &contacts,
        &[],
        &Options::on(Surface::Ground),
    )
    .expect("ground");
    let mut moving = state;
    moving.velocity[TRUNK_X] -= 1.2;
    let options = Options {
        belt_speed_m_per_s: -1.2,
        ..Options::on(Surface::BeltKinematic)
    };
    let belt = unilateral(&model, &moving, &contacts, &[], &options).expect("belt");
    let impulses = |o: &Unilateral| o.contacts().iter().map(|c| c.impulse).collect::<Vec<_>>();
    assert!(difference(&impulses(&ground), &impulses(&belt)) < 1e-13);
    assert!(difference(&ground.internal, &belt.internal) < 1e-13);
    assert!(
        (ground.kinetic_energy_after - belt.kinetic_energy_after).abs()
            < 1e-13 * ground.kinetic_energy_before
    );
}

/// rapier's own pin is passive in the restitution pass: the pass then uses the heel's free-body
/// normal Delassus entry, and the settle stage stops the pin.
#[test]
fn passive_pin_restitutes_on_the_free_body_then_settles() {
    let model = model();
    let posture = postures(&model)[0];
    let system = FastSystem::new(&model, &posture, Surface::Ground);
    let v = Vector2::new(0.3, -0.15);
    let state = pinned_state(&model, &posture, &system, v);
    let contacts = [
        heel(&model, 0.8, 0.8),
        Contact::pinned(Role::SupportFoot, model.ball_local()),
    ];
    let options = Options {
        pins: PinsInRestitution::Passive,
        ..Options::on(Surface::Ground)
    };
    let out = unilateral(&model, &state, &contacts, &[], &options).expect("resolves");
    let body = FloatingBody::new(&model, &state, Surface::Ground).expect("body");
    let w_nn = Rows::new(&body, &contacts, &[]).delassus[(0, 0)];
    let h = out.contacts()[0];
    assert!((h.restitution - (-0.8 * v.y / w_nn)).abs() < 1e-14);
    assert!(out.settle_mode.is_some(), "the pin moved in the pass");
    assert!(out.contacts()[1].velocity_after.amax() < 1e-12);
    let held = system.law_routes(Law::Engine, v, 0.8, 0.8).external.vector;
    let relative = (h.impulse - held).amax() / held.amax();
    assert!(
        relative > 1e-6 && relative < 5e-3,
        "close to the held pin, not equal: {relative}"
    );
}

/// A knee driven into its stop is stopped there, and only by a pushing impulse.
#[test]
fn knee_on_its_stop() {
    let model = model();
    let posture = postures(&model)[0];
    let system = FastSystem::new(&model, &posture, Surface::Ground);
    let mut state = pinned_state(&model, &posture, &system, Vector2::new(1.2, -0.15));
    let knee = FloatingJoint::SupportKnee;
    let contacts = [heel(&model, 0.8, 0.8), support_ball(&model, 0.8, 0.0)];
    for stop in [Stop::Upper, Stop::Lower] {
        let limit = Limit { joint: knee, stop };
        state.velocity[knee.coordinate()] = 0.0;
        let free = unilateral(
            &model,
            &state,
            &contacts,
            &[],
            &Options::on(Surface::Ground),
        )
        .expect("free");
        let held = unilateral(
            &model,
            &state,
            &contacts,
            &[limit],
            &Options::on(Surface::Ground),
        )
        .expect("held");
        let l = held.limits()[0];
        let free_rate = limit.sign() * free.velocity_after[knee.coordinate()];
        assert!(
            l.impulse >= 0.0 && l.rate_after >= -1e-12,
            "{stop:?}: {l:?}"
        );
        if free_rate < 0.0 {
            assert!(
                l.impulse > 0.0,
                "{stop:?}: driven into the stop, held there"
            );
        } else {
            assert_eq!(l.impulse, 0.0, "{stop:?}: driven away, free");
        }
    }
    assert!(state.velocity[TRUNK_ANGLE].is_finite());
}

#[test]
fn bad_input_is_an_error() {
    let model = model();
    let posture = postures(&model)[0];
    let system = FastSystem::new(&model, &posture, Surface::Ground);
    let state = pinned_state(&model, &posture, &system, Vector2::new(1.2, -0.15));
    let ground = Options::on(Surface::Ground);
    let run = |contacts: &[Contact], limits: &[Limit], s: &FloatingState, o: &Options| {
        unilateral(&model, s, contacts, limits, o)
    };
    let is_impact =
        |r: heelstrike::error::Result<Unilateral>| matches!(r, Err(Error::Impact { .. }));
    assert!(is_impact(run(
        &[heel(&model, -0.1, 0.5)],
        &[],
        &state,
        &ground
    )));
    assert!(is_impact(run(
        &[heel(&model, 0.5, 1.5)],
        &[],
        &state,
        &ground
    )));
    assert!(is_impact(run(
        &[heel(&model, f64::NAN, 0.5)],
        &[],
        &state,
        &ground
    )));
    assert!(is_impact(run(
        &[heel(&model, 0.5, 0.5); 5],
        &[],
        &state,
        &ground
    )));
    let knee = Limit {
        joint: FloatingJoint::SupportKnee,
        stop: Stop::Upper,
    };
    assert!(is_impact(run(&[], &[knee, knee], &state, &ground)));
    // Standing impulses must push, inside the cone, and only on unilateral contacts.
    for standing in [
        Vector2::new(0.0, -0.1),
        Vector2::new(0.5, 0.1),
        Vector2::new(f64::NAN, 0.1),
    ] {
        let ball = support_ball(&model, 0.8, 0.0).with_preload(standing);
        assert!(is_impact(run(&[ball], &[], &state, &ground)), "{standing}");
    }
    let pin = Contact::pinned(Role::SupportFoot, model.ball_local());
    let loaded_pin = pin.with_preload(Vector2::new(0.0, 0.1));
    assert!(is_impact(run(&[loaded_pin], &[], &state, &ground)));
    let mut nan = state;
    nan.velocity[3] = f64::NAN;
    assert!(is_impact(run(&[], &[], &nan, &ground)));
    let mut belt = state;
    belt.velocity[0] = 0.5;
    assert!(is_impact(run(&[], &[], &belt, &ground)));
    assert!(FloatingState::pinned(&model, &posture, &[0.0; 5]).is_err());
    // Two pins at one point are dependent: no mode fits, and it is said.
    let pin = Contact::pinned(Role::SupportFoot, model.ball_local());
    let err =
        run(&[heel(&model, 0.5, 0.5), pin, pin], &[], &state, &ground).expect_err("dependent pins");
    assert!(err.to_string().contains("no mode"), "{err}");
    // No contacts: nothing happens.
    let none = run(&[], &[], &state, &ground).expect("free flight");
    assert_eq!(none.velocity_jump, Coordinates::zeros());
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: RngSeed::Fixed(15),
        ..ProptestConfig::default()
    })]

    /// The two solvers of the inelastic stage: without friction the problem has one solution
    /// (W is positive definite), so the pivoting search and the enumeration agree; with friction
    /// each returns a solution meeting every condition.
    #[test]
    fn pivoting_and_enumeration_agree(case in case_strategy(), frictionless in any::<bool>()) {
        let model = model();
        let case = if frictionless { Case { mu: [0.0; 3], ..case } } else { case };
        let contacts = contacts_of(&model, &case);
        let state = FloatingState { posture: case.posture, trunk_com: Vector2::new(0.1, 0.9), velocity: case.velocity };
        let body = FloatingBody::new(&model, &state, Surface::Ground).expect("body");
        let rows = Rows::new(&body, &contacts, &case.limits);
        let v = rows.velocity(&state.velocity);
        let all = lcp::enumerate(&rows, &contacts, &v).expect("some mode fits");
        let scale = all.impulse.amax().max(1e-9);
        prop_assert!(all.residual <= 1e-8 * scale, "enumeration residual {}", all.residual);
        if let Ok(pivot) = lcp::pivoting(&rows, &contacts, &v) {
            prop_assert!(pivot.residual <= 1e-8 * scale, "pivoting residual {}", pivot.residual);
            if frictionless {
                prop_assert!((pivot.impulse - all.impulse).amax() <= 1e-8 * scale, "{} vs {}", pivot.impulse, all.impulse);
            }
        }
    }
}
