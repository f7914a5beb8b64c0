//! The single-impact cross-check targets: the engine's heel strike against the closed form on the
//! default posture (gaits/paper_ground.toml and gaits/paper_treadmill.toml: Winter's six joint
//! angles, trunk lean solved to 5.82°), at 0.5 ms unless a test says otherwise. Where a target is
//! missed at 0.5 ms, a test asserts what does hold (the dt at which the target is met, the order
//! of convergence, the cause); docs/engine.md has the measured figures of the misses.
//!
//! On this posture the paper's heel velocity (1.2, −0.15) m/s cannot stick under the engine's
//! law at any μ (the inelastic no-slip impulse would have to pull the heel down), so the sticking
//! cases give the heel (0.3, −0.15) m/s relative to its surface, where it sticks for μ ≥ 0.50.

use heelstrike::crosscheck::check::Entry;
use heelstrike::crosscheck::initial::pre_impact_velocity;
use heelstrike::crosscheck::{CrossCheckOptions, crosscheck, measure};
use heelstrike::engine::{EngineSettings, FootPoint, SegmentId, SupportHold, World};
use heelstrike::impulse::laws::{external_impulse, stick_impulse};
use heelstrike::impulse::{ImpactSystem, JOINTS, Law, Regime};
use heelstrike::scenario::{Scenario, Surface};
use nalgebra::Vector2;
use std::path::Path;

const GROUND: &str = "gaits/paper_ground.toml";
const TREADMILL: &str = "gaits/paper_treadmill.toml";

fn scenario(file: &str, friction: f64, restitution: f64, surface: Option<Surface>) -> Scenario {
    let mut s = Scenario::load(Path::new(file)).expect("scenario loads");
    s.friction = friction;
    s.restitution = restitution;
    if let Some(surface) = surface {
        s.surface = surface;
    }
    s
}

/// The heel velocity relative to the surface at which the heel sticks on the default posture.
const STICKING_HEEL: [f64; 2] = [0.3, -0.15];

/// `scenario` with the heel arriving at [`STICKING_HEEL`] relative to its surface.
fn sticking(file: &str, friction: f64, restitution: f64, surface: Option<Surface>) -> Scenario {
    let mut s = scenario(file, friction, restitution, surface);
    s.heel_velocity = s.belt_velocity + v(STICKING_HEEL);
    s
}

/// The default cross-check settings with `relax` relax sweeps.
fn with_relax(relax: usize) -> EngineSettings {
    EngineSettings {
        relax_iterations: relax,
        ..CrossCheckOptions::default().settings
    }
}

fn entries_with(sc: &Scenario, dts: &[f64], settings: Option<EngineSettings>) -> Vec<Entry> {
    let mut options = CrossCheckOptions {
        dts_s: dts.to_vec(),
        ..Default::default()
    };
    if let Some(s) = settings {
        options.settings = s;
    }
    crosscheck(sc, &options).expect("cross-check runs").entries
}

fn entry(sc: &Scenario, dt: f64) -> Entry {
    entries_with(sc, &[dt], None).remove(0)
}

fn v(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

/// |engine − closed| / |closed| of the heel impulse vector under `law`.
fn heel_error(e: &Entry, law: &str) -> f64 {
    let c = v(e.closed_form[law].external.vector);
    (v(e.engine.heel_impulse) - c).norm() / c.norm()
}

/// Signed relative error of the heel's normal impulse under `law`.
fn normal_error(e: &Entry, law: &str) -> f64 {
    let c = e.closed_form[law].external.normal;
    (e.engine.heel_impulse[1] - c) / c.abs()
}

fn internal_error(e: &Entry, joint: &str) -> f64 {
    let c = v(e.closed_form["engine"].internal[joint].vector);
    (v(e.engine.internal[joint]) - c).norm() / c.norm()
}

const FRONT_JOINTS: [&str; 3] = ["front_hip", "front_knee", "front_ankle"];

/// The three impacts most targets are checked on: frictionless, the paper's sliding case and the
/// sticking case (ground, e = 0.8), with the law each is compared with.
fn ground_cases() -> [(&'static str, Scenario, &'static str); 3] {
    [
        ("μ = 0", scenario(GROUND, 0.0, 0.8, None), "normal"),
        (
            "sliding μ = 0.8",
            scenario(GROUND, 0.8, 0.8, None),
            "engine",
        ),
        (
            "sticking μ = 0.8",
            sticking(GROUND, 0.8, 0.8, None),
            "engine",
        ),
    ]
}

#[test]
fn frictionless_heel_normal_impulse_matches_eq_10_at_0_1_ms() {
    let e = entry(&scenario(GROUND, 0.0, 0.8, None), 1e-4);
    let err = normal_error(&e, "normal");
    assert!(
        err.abs() <= 1e-3,
        "heel F_n vs eq (10) at 0.1 ms: {:.3}%",
        100.0 * err
    );
}

/// The 0.5 ms miss is a first-order time-step error: it shrinks linearly with dt, and the limit is
/// the two-stage model the engine follows, whose restitution impulse rapier computes with the
/// support free (its end-of-step restitution pass does not re-solve the support):
/// F_n → v_n/K_nn(held) + e·v_n/K_nn(free).
#[test]
fn frictionless_heel_normal_impulse_converges_at_first_order_to_the_engine_model() {
    let sc = scenario(GROUND, 0.0, 0.8, None);
    let dts = [1e-3, 5e-4, 2.5e-4, 1e-4];
    let entries = entries_with(&sc, &dts, None);
    let errors: Vec<f64> = entries.iter().map(|e| normal_error(e, "normal")).collect();
    for pair in errors.windows(2) {
        assert!(pair[1].abs() < pair[0].abs(), "not converging: {errors:?}");
    }
    // Least-squares line err = a + b·dt.
    let n = dts.len() as f64;
    let (sx, sy) = (dts.iter().sum::<f64>(), errors.iter().sum::<f64>());
    let sxx: f64 = dts.iter().map(|x| x * x).sum();
    let sxy: f64 = dts.iter().zip(&errors).map(|(x, y)| x * y).sum();
    let b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    let a = (sy - b * sx) / n;
    let worst_fit = dts
        .iter()
        .zip(&errors)
        .map(|(x, y)| (a + b * x - y).abs())
        .fold(0.0, f64::max);
    assert!(
        worst_fit < 1e-4,
        "not linear in dt: fit residual {worst_fit:e}"
    );
    // The limit: held-support inelastic stage + free-support restitution stage.
    let world = World::from_scenario(&sc, &EngineSettings::default()).expect("world");
    let j = world.point_jacobian(SegmentId::Foot(sc.front), sc.model.heel_local());
    let minv = world.mass_matrix().try_inverse().expect("M invertible");
    let k_free = (&j * minv * j.transpose())[(1, 1)];
    let k_held = ImpactSystem::new(&sc.model, &sc.posture, sc.surface).delassus[(1, 1)];
    let approach = -sc.relative_heel_velocity().y;
    let limit = approach / k_held + sc.restitution * approach / k_free;
    let eq10 = entries[0].closed_form["normal"].external.normal;
    let predicted = (limit - eq10) / eq10;
    assert!(
        (a - predicted).abs() < 2e-4,
        "dt → 0 limit {:.4}% vs the two-stage free-support model {:.4}%",
        100.0 * a,
        100.0 * predicted
    );
}

/// The impact step of a frictionless run (pinned support, gravity off) at `dt` and restitution
/// `e`: the heel's normal impulse, and the heel's normal velocity after the step as the
/// start-of-step Jacobian J(q₀) sees it; with the heel's free-support K_nn at q₀.
fn impact_step(dt: f64, e: f64) -> (f64, f64, f64) {
    let sc = scenario(GROUND, 0.0, e, None);
    let settings = EngineSettings {
        dt_s: dt,
        ..CrossCheckOptions::default().settings
    };
    let mut world = World::from_scenario(&sc, &settings).expect("world");
    let qd = pre_impact_velocity(&world, sc.relative_heel_velocity(), sc.belt_velocity)
        .expect("velocity");
    world.set_generalized_velocity(&qd).expect("set");
    let j0 = world.point_jacobian(SegmentId::Foot(sc.front), sc.model.heel_local());
    let minv = world.mass_matrix().try_inverse().expect("M invertible");
    let k_free = (&j0 * minv * j0.transpose())[(1, 1)];
    world.step();
    let impulse = world.contact_impulse(sc.front, FootPoint::Heel).on_body.y;
    let v_n = (&j0 * world.generalized_velocity())[1];
    (impulse, v_n, k_free)
}

/// Where the 0.5 ms miss comes from. Rapier keeps a multibody contact's start-of-step Jacobian
/// J(q₀) through the substeps and its end-of-step restitution pass. The pass drives J(q₀)·q̇ to
/// exactly e × approach. Before it, the inelastic substeps leave J(q₀)·q̇ slightly positive: the
/// body's non-impulsive (velocity-product) forces keep moving the heel after the first substep
/// stopped it, by an amount proportional to dt. The pass takes that drift out of the
/// restitution impulse: the e = 0.8 impulse is the e = 0 impulse plus
/// (e·approach − drift)/K_nn(free), and the drift halves with dt.
#[test]
fn the_0_5_ms_miss_is_heel_drift_taken_out_of_the_restitution_pass() {
    let approach = 0.15;
    let (inelastic, drift, k_free) = impact_step(5e-4, 0.0);
    let (bouncing, v_after, _) = impact_step(5e-4, 0.8);
    assert!(
        (v_after - 0.8 * approach).abs() < 1e-9,
        "the pass drives J(q₀)·q̇ to e·approach: {v_after}"
    );
    let predicted = inelastic + (0.8 * approach - drift) / k_free;
    assert!(
        (bouncing - predicted).abs() < 1e-4 * bouncing,
        "e = 0.8 impulse {bouncing} vs inelastic + restitution less the drift {predicted}"
    );
    // The drift is a first-order effect: 0.32 mm/s at 0.5 ms; its share of the restitution
    // impulse is −0.27 % of it here, the largest part of the −0.23 % total.
    assert!(drift > 0.0, "drift {drift}");
    let (_, drift_half, _) = impact_step(2.5e-4, 0.0);
    let ratio = drift_half / drift;
    assert!(
        (0.45..0.55).contains(&ratio),
        "drift at 0.25 ms / at 0.5 ms = {ratio}"
    );
}

/// Without restitution (e = 0) the inelastic stage alone meets 0.1 % at 0.5 ms once its substep
/// error is small (16 substeps: −0.025 %; the default 4: −0.093 %), while the e = 0.8 impact at
/// the same settings still misses — the restitution stage carries the first-order error.
#[test]
fn at_0_5_ms_the_inelastic_stage_meets_0_1_percent_and_the_restitution_stage_does_not() {
    let fine = EngineSettings {
        substeps: 16,
        ..CrossCheckOptions::default().settings
    };
    let inelastic = entries_with(&scenario(GROUND, 0.0, 0.0, None), &[5e-4], Some(fine)).remove(0);
    let err = normal_error(&inelastic, "normal");
    assert!(err.abs() <= 1e-3, "e = 0 heel F_n: {:.3}%", 100.0 * err);
    let bouncing = entries_with(&scenario(GROUND, 0.0, 0.8, None), &[5e-4], Some(fine)).remove(0);
    assert!(normal_error(&bouncing, "normal").abs() > 1e-3);
}

/// On the default posture the paper's heel velocity cannot stick under the engine's law at any
/// μ: its inelastic stage would need a no-slip impulse whose normal part pulls (−0.47 N·s), so
/// the contact slides however large μ is. At (0.3, −0.15) m/s the no-slip impulse lies inside
/// the cone for μ ≥ 0.50 (|F_t|/F_n = 0.504).
#[test]
fn the_paper_heel_velocity_cannot_stick_on_this_posture() {
    let sc = scenario(GROUND, 0.8, 0.8, None);
    let k = ImpactSystem::new(&sc.model, &sc.posture, sc.surface).delassus;
    let paper = sc.relative_heel_velocity();
    let no_slip = stick_impulse(&k, paper, 0.0);
    assert!(no_slip.y < -0.4, "inelastic no-slip impulse {no_slip:?}");
    for mu in [0.8, 20.0, 1e6] {
        assert_eq!(
            external_impulse(Law::Engine, &k, paper, 0.8, mu).regime,
            Regime::Slide,
            "μ = {mu}"
        );
    }
    let slow = stick_impulse(&k, v(STICKING_HEEL), 0.0);
    let ratio = slow.x.abs() / slow.y;
    assert!(slow.y > 0.0 && (0.45..0.55).contains(&ratio), "{slow:?}");
    assert_eq!(
        external_impulse(Law::Engine, &k, v(STICKING_HEEL), 0.8, 0.8).regime,
        Regime::Stick
    );
}

#[test]
fn sticking_heel_matches_the_engine_law_at_0_5_ms() {
    for friction in [0.8, 20.0] {
        let e = entry(&sticking(GROUND, friction, 0.8, None), 5e-4);
        assert_eq!(e.closed_form["engine"].regime, Regime::Stick);
        let err = heel_error(&e, "engine");
        assert!(
            err <= 5e-3,
            "μ = {friction}: sticking heel impulse {:.3}%",
            100.0 * err
        );
    }
}

/// The sticking case does stick in the engine: without restitution the heel leaves the impact
/// with no tangential velocity, and with e = 0.8 its tangential velocity is the one the
/// restitution impulse gives it through the coupling (the `engine` law's).
#[test]
fn the_sticking_heel_sticks_in_the_engine() {
    for restitution in [0.0, 0.8] {
        let sc = sticking(GROUND, 0.8, restitution, None);
        let e = entry(&sc, 5e-4);
        let want = e.closed_form["engine"].heel_velocity_after_relative[0];
        let got = e.engine.heel_velocity_after_relative[0];
        let approach = sc.relative_heel_velocity().y.abs();
        assert!(
            (got - want).abs() <= 5e-3 * approach,
            "e = {restitution}: heel v_t after {got} vs {want} m/s"
        );
        if restitution == 0.0 {
            assert!(want.abs() < 1e-12, "the law leaves no slip: {want}");
        }
    }
}

#[test]
fn driven_belt_agrees_as_well_as_the_ground() {
    for (name, ground, law) in ground_cases() {
        let mut belt = if name.starts_with("sticking") {
            sticking(TREADMILL, 0.8, 0.8, Some(Surface::BeltKinematic))
        } else {
            scenario(
                TREADMILL,
                ground.friction,
                0.8,
                Some(Surface::BeltKinematic),
            )
        };
        belt.restitution = ground.restitution;
        let (g, b) = (entry(&ground, 5e-4), entry(&belt, 5e-4));
        // Same relative heel velocity, so the same closed form and the same engine behaviour.
        let (g, b) = (heel_error(&g, law), heel_error(&b, law));
        assert!(
            (g - b).abs() < 5e-4,
            "{name}: ground {:.3}% vs driven belt {:.3}%",
            100.0 * g,
            100.0 * b
        );
        if name.starts_with("sticking") {
            assert!(b <= 5e-3, "sticking on the driven belt: {:.3}%", 100.0 * b);
        }
    }
}

#[test]
fn inertial_belt_of_20_kg_within_1_percent() {
    let belt = Some(Surface::BeltInertial { mass_kg: 20.0 });
    for (name, sc) in [
        ("μ = 0", scenario(TREADMILL, 0.0, 0.68, belt)),
        ("sliding μ = 0.8", scenario(TREADMILL, 0.8, 0.68, belt)),
        ("sticking μ = 0.8", sticking(TREADMILL, 0.8, 0.68, belt)),
    ] {
        let e = entry(&sc, 5e-4);
        let err = heel_error(&e, "engine");
        assert!(err <= 1e-2, "20 kg belt, {name}: {:.3}%", 100.0 * err);
    }
}

#[test]
fn front_leg_internal_impulses_within_1_percent_at_0_5_ms() {
    for (name, sc, _) in ground_cases() {
        let e = entry(&sc, 5e-4);
        for joint in FRONT_JOINTS {
            let err = internal_error(&e, joint);
            assert!(err <= 1e-2, "{name}: {joint} {:.3}%", 100.0 * err);
        }
    }
}

#[test]
fn every_internal_impulse_within_1_percent_at_0_1_ms() {
    for (name, sc, _) in ground_cases() {
        let e = entry(&sc, 1e-4);
        for joint in JOINTS {
            let err = internal_error(&e, joint);
            assert!(err <= 1e-2, "{name}: {joint} {:.3}%", 100.0 * err);
        }
    }
}

/// The support-side miss is the engine's own linear-momentum error in the impact step: with the
/// support on a contact, where both external impulses are read from the contacts, the body's
/// momentum change differs from their sum by about as much as the pinned support's impulse
/// (obtained from the momentum balance) differs from the closed form.
#[test]
fn support_side_discrepancy_is_the_engines_momentum_error() {
    let sc = scenario(GROUND, 0.0, 0.8, None);
    let e = entry(&sc, 5e-4);
    let closed = v(e.closed_form["engine"].internal["support_contact"].vector);
    let discrepancy = (v(e.engine.support_impulse) - closed).norm();
    let settings = EngineSettings {
        gravity_m_per_s2: Vector2::zeros(),
        support: SupportHold::Surface,
        ..Default::default()
    };
    let contact = measure(&sc, &settings, 2).expect("runs");
    let residual = v(contact.momentum_residual.expect("contact support")).norm();
    assert!(
        discrepancy <= 1.25 * residual + 0.01 * closed.norm(),
        "support discrepancy {discrepancy:e} N·s vs engine momentum error {residual:e} N·s"
    );
    assert!(
        discrepancy > 0.5 * residual,
        "the discrepancy {discrepancy:e} N·s has another cause than the momentum error {residual:e}"
    );
}

#[test]
fn heel_rebounds_at_e_times_approach_at_0_5_ms() {
    for (name, sc, _) in ground_cases() {
        let e = entry(&sc, 5e-4);
        let want = -sc.restitution * sc.relative_heel_velocity().y;
        let got = e.engine.heel_velocity_after_relative[1];
        let err = (got - want) / want;
        assert!(err.abs() <= 5e-3, "{name}: v_n after {got} vs {want}");
    }
}

/// The paper's ground case slides (|v_t| ≫ |v_n|, μ = 0.8). The engine follows the two-stage
/// model (inelastic Coulomb slide, then a frictionless restitution impulse), not a one-stage
/// Coulomb impact with restitution and not the paper's uncoupled law.
#[test]
fn sliding_paper_case_follows_the_engine_law_not_coulomb_or_paper() {
    let e = entry(&scenario(GROUND, 0.8, 0.8, None), 5e-4);
    assert_eq!(e.closed_form["engine"].regime, Regime::Slide);
    let err = heel_error(&e, "engine");
    assert!(err <= 5e-3, "sliding vs engine law: {:.3}%", 100.0 * err);
    assert!(
        heel_error(&e, "coulomb") > 0.1,
        "no match with one-stage Coulomb claimed"
    );
    assert!(
        heel_error(&e, "paper") > 0.1,
        "no match with the paper's law claimed"
    );
}

/// Why 8 relax sweeps: on a sliding heel rapier's normal-then-friction sweep converges by the
/// factor μ·|K_nt|/K_nn = 0.62 per sweep on this posture (0.41 on the earlier upright-trunk
/// one). With 4 sweeps the sliding case is 1.5 % off at every time step — a solver error, not a
/// time-step error — and from 8 sweeps on the count no longer matters and the error converges
/// with dt.
#[test]
fn sliding_error_at_4_relax_sweeps_is_the_solver_not_the_time_step() {
    let sc = scenario(GROUND, 0.8, 0.8, None);
    let check = crosscheck(
        &sc,
        &CrossCheckOptions {
            dts_s: vec![5e-4],
            ..Default::default()
        },
    )
    .expect("runs");
    assert!(
        (check.friction_sweep_ratio - 0.616).abs() < 1e-3,
        "μ·|K_nt|/K_nn = {}",
        check.friction_sweep_ratio
    );
    let four = entries_with(&sc, &[1e-3, 1e-4], Some(with_relax(4)));
    let (coarse, fine) = (
        heel_error(&four[0], "engine"),
        heel_error(&four[1], "engine"),
    );
    assert!(coarse > 1e-2 && fine > 1e-2, "4 sweeps: {coarse}, {fine}");
    assert!(
        (coarse - fine).abs() < 1e-3,
        "4 sweeps: 1 ms {:.3}% vs 0.1 ms {:.3}%: not dt-independent",
        100.0 * coarse,
        100.0 * fine
    );
    let eight = heel_error(
        &entries_with(&sc, &[5e-4], Some(with_relax(8)))[0],
        "engine",
    );
    let sixteen = heel_error(
        &entries_with(&sc, &[5e-4], Some(with_relax(16)))[0],
        "engine",
    );
    assert!(
        (eight - sixteen).abs() < 2e-4 && eight < 2.5e-3,
        "8 sweeps {:.3}% vs 16 sweeps {:.3}%",
        100.0 * eight,
        100.0 * sixteen
    );
}

/// Rapier's default of one relax sweep per substep does not converge this contact: the friction
/// impulse of the sliding paper case ends far from every law.
#[test]
fn one_relax_sweep_leaves_the_sliding_impact_unconverged() {
    let sc = scenario(GROUND, 0.8, 0.8, None);
    let e = entries_with(&sc, &[5e-4], Some(with_relax(1))).remove(0);
    assert!(heel_error(&e, "engine") > 0.05);
}

/// Above μ = K_nn/|K_nt| (1.30 on this posture) the normal-then-friction sweep diverges on the
/// sliding heel: with an even sweep count the impact step ends with no heel impulse at all (the
/// heel sinks into the surface), with an odd one with the inelastic normal impulse and far too
/// much friction. Just below it the impact is resolved. The cross-check says why.
#[test]
fn above_k_nn_over_k_nt_friction_the_engine_cannot_resolve_the_sliding_heel() {
    let base = scenario(GROUND, 0.8, 0.8, None);
    let k = ImpactSystem::new(&base.model, &base.posture, base.surface).delassus;
    let critical = k[(1, 1)] / k[(1, 0)].abs();
    assert!((critical - 1.2987).abs() < 1e-3, "K_nn/|K_nt| = {critical}");
    let at = |mu: f64, relax: usize| {
        let sc = scenario(GROUND, mu, 0.8, None);
        crosscheck(
            &sc,
            &CrossCheckOptions {
                dts_s: vec![5e-4],
                settings: with_relax(relax),
                ..Default::default()
            },
        )
    };
    for relax in [4, 8, 16] {
        let lost = at(1.02 * critical, relax).expect_err("the heel impact is lost");
        let message = lost.to_string();
        assert!(
            message.contains("no impact") && message.contains("diverges"),
            "{relax} sweeps: {message}"
        );
        assert!(at(0.9 * critical, relax).is_ok(), "{relax} sweeps below");
    }
    let odd = at(20.0, 9).expect("an odd sweep count leaves an impulse");
    assert!(heel_error(&odd.entries[0], "engine") > 0.2);
}

#[test]
fn support_pull_is_detected_and_a_unilateral_ball_is_not_held() {
    for (name, sc, _) in ground_cases() {
        let check = crosscheck(
            &sc,
            &CrossCheckOptions {
                dts_s: vec![5e-4],
                ..Default::default()
            },
        )
        .expect("runs");
        assert!(check.closed_form_support_pulls, "the pinned support pulls");
        let e = &check.entries[0];
        let u = e.unilateral_support.as_ref().expect("side experiment");
        // On this posture the unilateral ball carries no impulse: it lifts and slides back.
        assert!(u.lifts && u.slides, "{name}: unilateral ball held: {u:?}");
        assert!(v(u.support_impulse).norm() < 1e-9, "{name}: {u:?}");
        // The pin holds it.
        let ball = v(e.engine.support_ball_velocity_after_relative).norm();
        assert!(
            ball < 1e-3 * sc.relative_heel_velocity().y.abs(),
            "{name}: pinned ball moves {ball}"
        );
    }
}
