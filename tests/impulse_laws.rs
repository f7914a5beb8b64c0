//! The external heel impulse of every contact law, held to the conditions that define it.
//!
//! Invariants pinned here (K = J M⁻¹ Jᵀ the heel Delassus matrix, v the heel velocity relative to
//! the surface before impact, v' after, F the impulse on the heel, ρ² = K_tn² / (K_tt K_nn)):
//! - eq (4)/(5): M Δq̇ = Jᵀ F to 1e-12 (relative) for every law on ground, driven and inertial belts;
//! - post-impact velocity, measured through the joint velocities (v' = J (q̇ + Δq̇)):
//!   v'_n = −e v_n for normal, stick, coulomb and engine; v'_t = 0 for stick (and coulomb sticking);
//! - coulomb: sticking only inside the cone; sliding on it (|F_t| = μ F_n, F_n > 0) with the slip
//!   left after impact opposing the friction impulse (friction never drives the slip past zero);
//!   continuous at the cone boundary;
//! - engine = inelastic coulomb + normal restitution e·|v_n| / K_nn; with μ = 0 it is the normal law;
//! - e = 0 is plastic (v'_n = 0) for the physical laws; the paper law is exactly the uncoupled
//!   eqs (10) and (12), so its v'_n misses −e v_n by exactly K_nt F_t;
//! - energy, ΔKE = ½ F·(v + v') from ½ q̇ᵀ M q̇ with random joint velocities:
//!   normal: ΔKE = −½ (1 − e²) v_n² / K_nn exactly; engine: ΔKE ≤ that ≤ 0 for every e ∈ [0, 1];
//!   stick and coulomb: ΔKE ≤ 0 whenever e² ≤ 1 − ρ² (proof below); this bound is sharp: with
//!   e² > 1 − ρ² the no-slip law with Newton restitution adds energy for some v_t, shown here;
//!   paper: ΔKE has a closed form that rises in the paper's own ground case.

use heelstrike::impulse::laws::{ExternalImpulse, external_impulse};
use heelstrike::impulse::{ImpactSystem, Law, Regime, evaluate_law};
use heelstrike::model::Model;
use heelstrike::posture::{Posture, PostureAngle, close_posture};
use heelstrike::scenario::Surface;
use nalgebra::{DVector, Matrix2, Vector2};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::Path;

fn model() -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/so2008.toml"))
        .expect("the so2008 model loads")
}

/// Winter's heel-strike angles (trunk lean, front hip, knee, ankle, support hip, knee, ankle), deg.
const WINTER: [f64; 7] = [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20];

/// A posture from clinical degrees, closed by solving `solve`.
fn closed(model: &Model, deg: [f64; 7], solve: PostureAngle) -> Option<Posture> {
    let r = deg.map(f64::to_radians);
    let p = Posture::from_radians(r);
    close_posture(model, p, Some(solve)).ok()
}

/// The default posture and a few others around it (every one closes).
fn postures(model: &Model) -> Vec<Posture> {
    let offsets: [[f64; 7]; 5] = [
        [0.0; 7],
        [0.0, 8.0, 6.0, -5.0, -4.0, 5.0, 3.0],
        [0.0, -6.0, 0.0, 8.0, 5.0, -6.0, -4.0],
        [0.0, 4.0, 12.0, 0.0, -8.0, 10.0, 6.0],
        [0.0, -3.0, 2.0, -8.0, 6.0, -3.0, 9.0],
    ];
    offsets
        .iter()
        .map(|o| {
            let deg = std::array::from_fn(|i| WINTER[i] + o[i]);
            closed(model, deg, PostureAngle::TrunkLean).expect("sample posture closes")
        })
        .collect()
}

const SURFACES: [Surface; 5] = [
    Surface::Ground,
    Surface::BeltKinematic,
    Surface::BeltInertial { mass_kg: 5.0 },
    Surface::BeltInertial { mass_kg: 20.0 },
    Surface::BeltInertial { mass_kg: 200.0 },
];

const PHYSICAL: [Law; 4] = [Law::Normal, Law::Stick, Law::Coulomb, Law::Engine];

/// Heel velocities relative to the surface: the paper's (1.2, −0.15) and others.
const VELOCITIES: [[f64; 2]; 6] = [
    [1.2, -0.15],
    [0.0, -0.15],
    [0.1, -0.15],
    [-0.4, -0.6],
    [2.0, -0.05],
    [0.3, -1.0],
];

fn v2(a: [f64; 2]) -> Vector2<f64> {
    Vector2::new(a[0], a[1])
}

fn inf_norm(v: &DVector<f64>) -> f64 {
    v.amax()
}

/// Heel velocity relative to the surface for joint rates `qd`, 2-vector.
fn heel(system: &ImpactSystem, qd: &DVector<f64>) -> Vector2<f64> {
    let v = &system.heel_jacobian * qd;
    Vector2::new(v[0], v[1])
}

/// Every (posture, surface) system of the sample set.
fn systems() -> Vec<ImpactSystem> {
    let model = model();
    postures(&model)
        .iter()
        .flat_map(|p| SURFACES.map(|s| ImpactSystem::new(&model, p, s)))
        .collect()
}

#[test]
fn momentum_residual_is_round_off_for_every_law_and_surface() {
    let mut worst: f64 = 0.0;
    for system in systems() {
        for v in VELOCITIES.map(v2) {
            for e in [0.0, 0.5, 0.8, 1.0] {
                for mu in [0.0, 0.3, 0.8, 2.0] {
                    for law in Law::ALL {
                        let out = evaluate_law(&system, law, v, e, mu);
                        let jt_f = system.heel_jacobian.transpose() * out.external.vector;
                        let residual = &system.mass_matrix * &out.velocity_jump - &jt_f;
                        let r = inf_norm(&residual) / inf_norm(&jt_f);
                        assert!(r <= 1e-12, "{law:?} residual {r:e}");
                        worst = worst.max(r);
                    }
                }
            }
        }
    }
    eprintln!("largest relative residual of M Δq̇ = Jᵀ F: {worst:.1e}");
}

#[test]
fn post_impact_normal_velocity_is_minus_e_times_approach() {
    for system in systems() {
        for v in VELOCITIES.map(v2) {
            let qd = system.pre_impact_velocity(v);
            assert!((heel(&system, &qd) - v).amax() <= 1e-12 * v.amax());
            for e in [0.0, 0.3, 0.8, 1.0] {
                for mu in [0.0, 0.5, 0.8, 1.2] {
                    for law in PHYSICAL {
                        let out = evaluate_law(&system, law, v, e, mu);
                        let after = heel(&system, &(&qd + &out.velocity_jump));
                        let scale = v.amax();
                        assert!(
                            (after.y + e * v.y).abs() <= 1e-12 * scale,
                            "{law:?} e {e} mu {mu} v {v:?}: v'_n {} ≠ {}",
                            after.y,
                            -e * v.y
                        );
                        let sticks = law == Law::Stick
                            || (law == Law::Coulomb && out.external.regime == Regime::Stick);
                        if sticks {
                            assert!(
                                after.x.abs() <= 1e-12 * scale,
                                "{law:?} v'_t = {} after a no-slip impact",
                                after.x
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn coulomb_sticks_inside_the_cone_and_slides_on_it() {
    let (mut sticks, mut slides, mut ill) = (0, 0, 0);
    for system in systems() {
        let k = system.delassus;
        for v in VELOCITIES.map(v2) {
            let qd = system.pre_impact_velocity(v);
            for e in [0.0, 0.4, 0.8] {
                for mu in [0.0, 0.1, 0.3, 0.5, 0.8, 1.0, 1.5, 3.0] {
                    let stick = external_impulse(Law::Stick, &k, v, e, mu).vector;
                    let out = evaluate_law(&system, Law::Coulomb, v, e, mu);
                    let f = out.external.vector;
                    let after = heel(&system, &(&qd + &out.velocity_jump));
                    let scale = stick.amax();
                    match out.external.regime {
                        Regime::Stick => {
                            sticks += 1;
                            assert!(stick.x.abs() <= mu * stick.y);
                            assert!((f - stick).amax() <= 1e-14 * scale);
                        }
                        Regime::Slide => {
                            slides += 1;
                            // The no-slip impulse was outside the cone.
                            assert!(stick.x.abs() > mu * stick.y);
                            assert!(f.y > 0.0, "sliding normal impulse {} must push", f.y);
                            assert!(
                                (f.x.abs() - mu * f.y).abs() <= 1e-12 * f.y,
                                "|F_t| = {} ≠ μ F_n = {}",
                                f.x.abs(),
                                mu * f.y
                            );
                            // Friction acts on the side the no-slip impulse needed ...
                            assert!(mu == 0.0 || f.x.signum() == stick.x.signum());
                            // ... and the slip left after impact opposes it (or is zero): the
                            // friction impulse never carries the slip through zero.
                            assert!(
                                f.x * after.x <= 1e-12 * scale * v.amax(),
                                "slip after {} has the sign of the friction impulse {}",
                                after.x,
                                f.x
                            );
                            assert!(mu * f.y <= stick.x.abs() * (1.0 + 1e-12));
                        }
                        Regime::IllPosed => {
                            ill += 1;
                            let sigma = stick.x.signum();
                            assert!(k[(1, 1)] + sigma * mu * k[(1, 0)] <= 0.0);
                            assert_eq!(f, stick);
                        }
                        Regime::NotApplicable => panic!("coulomb reports no regime"),
                    }
                }
            }
        }
    }
    assert!(sticks > 0 && slides > 0, "{sticks} stick, {slides} slide");
    eprintln!("coulomb: {sticks} stick, {slides} slide, {ill} ill-posed (Painlevé) cases");
}

#[test]
fn coulomb_is_continuous_at_the_cone_boundary() {
    for system in systems() {
        let k = system.delassus;
        for v in VELOCITIES.map(v2) {
            let e = 0.6;
            let stick = external_impulse(Law::Stick, &k, v, e, 0.0).vector;
            if stick.y <= 0.0 {
                continue;
            }
            let mu_star = stick.x.abs() / stick.y;
            let inside = external_impulse(Law::Coulomb, &k, v, e, mu_star * (1.0 + 1e-9));
            let outside = external_impulse(Law::Coulomb, &k, v, e, mu_star * (1.0 - 1e-9));
            assert_eq!(inside.regime, Regime::Stick);
            if outside.regime == Regime::Slide {
                let gap = (inside.vector - outside.vector).amax() / stick.amax();
                assert!(gap <= 1e-7, "jump {gap:e} across the cone boundary");
            }
        }
    }
}

#[test]
fn engine_is_inelastic_coulomb_plus_normal_restitution() {
    for system in systems() {
        let k = system.delassus;
        for v in VELOCITIES.map(v2) {
            for e in [0.0, 0.5, 0.8, 1.0] {
                for mu in [0.0, 0.3, 0.8, 1.5] {
                    let engine = external_impulse(Law::Engine, &k, v, e, mu);
                    let inelastic = external_impulse(Law::Coulomb, &k, v, 0.0, mu);
                    let restitution = Vector2::new(0.0, -e * v.y / k[(1, 1)]);
                    let expected = inelastic.vector + restitution;
                    assert!((engine.vector - expected).amax() <= 1e-14 * expected.amax());
                    assert_eq!(engine.regime, inelastic.regime);
                    if e == 0.0 {
                        assert_eq!(engine.vector, inelastic.vector);
                    }
                }
                // μ = 0: the engine's model is the frictionless normal law.
                let engine = external_impulse(Law::Engine, &k, v, e, 0.0).vector;
                let normal = external_impulse(Law::Normal, &k, v, e, 0.0).vector;
                assert!(engine.x.abs() <= 1e-15 * normal.y);
                assert!((engine.y - normal.y).abs() <= 1e-14 * normal.y);
            }
        }
    }
}

#[test]
fn zero_restitution_is_plastic() {
    for system in systems() {
        let k = system.delassus;
        for v in VELOCITIES.map(v2) {
            let qd = system.pre_impact_velocity(v);
            for mu in [0.0, 0.5, 1.0] {
                for law in PHYSICAL {
                    let out = evaluate_law(&system, law, v, 0.0, mu);
                    let after = heel(&system, &(&qd + &out.velocity_jump));
                    assert!(
                        after.y.abs() <= 1e-12 * v.amax(),
                        "{law:?}: v'_n = {}",
                        after.y
                    );
                }
            }
            // The paper's law is eqs (10) and (12) solved apart: its normal component is the
            // normal law's, so its v'_n is off −e v_n by the coupling term K_nt F_t.
            for e in [0.0, 0.8] {
                let f = external_impulse(Law::Paper, &k, v, e, 0.0).vector;
                assert_eq!(f.y, -(1.0 + e) * v.y / k[(1, 1)]);
                assert_eq!(f.x, -(1.0 + e) * v.x / k[(0, 0)]);
                let out = evaluate_law(&system, Law::Paper, v, e, 0.0);
                let after = heel(&system, &(&qd + &out.velocity_jump));
                let expected = -e * v.y + k[(1, 0)] * f.x;
                assert!((after.y - expected).abs() <= 1e-12 * v.amax());
            }
        }
    }
}

/// Kinetic energy change of one law from random joint rates: (ΔKE from ½ q̇ᵀ M q̇, v, v', F).
fn energy_change(
    system: &ImpactSystem,
    qd: &DVector<f64>,
    law: Law,
    e: f64,
    mu: f64,
) -> (f64, Vector2<f64>, Vector2<f64>, ExternalImpulse) {
    let v = heel(system, qd);
    let out = evaluate_law(system, law, v, e, mu);
    let after = qd + &out.velocity_jump;
    let de = system.kinetic_energy(&after) - system.kinetic_energy(qd);
    (de, v, heel(system, &after), out.external)
}

/// ρ² = K_tn² / (K_tt K_nn) of a heel Delassus matrix.
fn coupling(k: &Matrix2<f64>) -> f64 {
    k[(0, 1)] * k[(1, 0)] / (k[(0, 0)] * k[(1, 1)])
}

/// Random closed postures around Winter's, random joint rates, e, μ and surface.
fn random_case() -> impl Strategy<Value = ([f64; 7], Vec<f64>, f64, f64, usize)> {
    (
        (
            -12.0..12.0f64,
            0.0..15.0f64,
            -10.0..10.0f64,
            -10.0..10.0f64,
            -8.0..10.0f64,
            -8.0..8.0f64,
        ),
        proptest::collection::vec(-3.0..3.0f64, 8),
        0.0..=1.0f64,
        0.0..2.0f64,
        0..SURFACES.len(),
    )
        .prop_map(|((fh, fk, fa, sh, sk, sa), qd, e, mu, s)| {
            let o = [0.0, fh, fk, fa, sh, sk, sa];
            (std::array::from_fn(|i| WINTER[i] + o[i]), qd, e, mu, s)
        })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 96,
        rng_seed: RngSeed::Fixed(11),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn kinetic_energy_never_rises_for_the_physical_laws(
        (deg, rates, e, mu, s) in random_case()
    ) {
        let model = model();
        let posture = closed(&model, deg, PostureAngle::TrunkLean);
        prop_assume!(posture.is_some());
        let system = ImpactSystem::new(&model, &posture.unwrap(), SURFACES[s]);
        let n = system.dof();
        let mut qd = DVector::from_iterator(n, rates.iter().copied().cycle().take(n));
        let v_n = heel(&system, &qd).y;
        prop_assume!(v_n.abs() > 1e-3);
        if v_n > 0.0 {
            qd = -qd; // the heel must approach
        }
        let ke = system.kinetic_energy(&qd);
        let k = system.delassus;
        let rho2 = coupling(&k);
        let mut results = Vec::new();
        for law in Law::ALL {
            let (de, v, after, f) = energy_change(&system, &qd, law, e, mu);
            // Energy identity: the work of the impulse at the mean heel velocity.
            let identity = 0.5 * f.vector.dot(&(v + after));
            prop_assert!((de - identity).abs() <= 1e-9 * ke.max(1e-3),
                "{:?}: ΔKE {} vs ½F·(v+v') {}", law, de, identity);
            results.push((law, de, v, f));
        }
        let tol = 1e-10 * ke.max(1e-3);
        let (_, de_normal, v, _) = results[Law::Normal as usize];
        let exact = -0.5 * (1.0 - e * e) * v.y * v.y / k[(1, 1)];
        prop_assert!((de_normal - exact).abs() <= tol, "normal ΔKE {} ≠ {}", de_normal, exact);
        prop_assert!(de_normal <= tol);
        let (_, de_engine, _, _) = results[Law::Engine as usize];
        prop_assert!(de_engine <= de_normal + tol,
            "engine ΔKE {} above the frictionless loss {}", de_engine, de_normal);
        if e * e <= 1.0 - rho2 {
            for law in [Law::Stick, Law::Coulomb] {
                let (_, de, _, f) = results[law as usize];
                prop_assert!(de <= tol, "{:?} ({:?}) adds {} J with e² = {} ≤ 1 − ρ² = {}",
                    law, f.regime, de, e * e, 1.0 - rho2);
            }
        }
        // The paper law's energy change in closed form (see `paper_law_energy`).
        let (_, de_paper, _, _) = results[Law::Paper as usize];
        let paper = paper_law_energy(&k, v, e);
        prop_assert!((de_paper - paper).abs() <= 1e-9 * ke.max(1e-3));
    }
}

/// ΔKE of the paper's law: with F_t = −(1+e) v_t / K_tt and F_n = −(1+e) v_n / K_nn applied together,
/// ½ F·(v + v') = −½ (1 − e²)(v_t²/K_tt + v_n²/K_nn) + (1 + e)² K_tn v_t v_n / (K_tt K_nn).
/// The second term, from the coupling the printed law ignores, can exceed the first.
fn paper_law_energy(k: &Matrix2<f64>, v: Vector2<f64>, e: f64) -> f64 {
    let (ktt, knn, ktn) = (k[(0, 0)], k[(1, 1)], k[(0, 1)]);
    -0.5 * (1.0 - e * e) * (v.x * v.x / ktt + v.y * v.y / knn)
        + (1.0 + e).powi(2) * ktn * v.x * v.y / (ktt * knn)
}

/// Why stick and coulomb cannot add energy when e² ≤ 1 − ρ², and can when not.
///
/// Both satisfy (K F)_n = −(1 + e) v_n and F_t v'_t ≤ 0 (zero for stick). With F = F_n (s, 1),
/// ΔKE = F·v' − ½ Fᵀ K F = F_t v'_t + e F_n |v_n| − ½ Fᵀ K F, and F_n = (1 + e)|v_n| / (K_nn + s K_nt),
/// so ΔKE ≤ −½ F_n |v_n| / (K_nn + s K_nt) · f(s) with
/// f(s) = (1 + e) K_tt s² + 2 K_nt s + (1 − e) K_nn, which is ≥ 0 for every s iff
/// K_nt² ≤ (1 − e²) K_tt K_nn, i.e. e² ≤ 1 − ρ². For stick the largest gain over v_t is at
/// v_t* = K_tn v_n / K_nn and equals ½ v_n² / K_nn · (e² / (1 − ρ²) − 1).
#[test]
fn no_slip_with_newton_restitution_adds_energy_beyond_the_coupling_bound() {
    let model = model();
    let posture = postures(&model)[0];
    for surface in SURFACES {
        let system = ImpactSystem::new(&model, &posture, surface);
        let k = system.delassus;
        let rho2 = coupling(&k);
        assert!(rho2 > 0.0 && rho2 < 1.0, "ρ² = {rho2}");
        let v_n = -0.15;
        let v_t = k[(0, 1)] / k[(1, 1)] * v_n;
        let qd = system.pre_impact_velocity(Vector2::new(v_t, v_n));
        for e in [0.8, (1.0 - rho2).sqrt(), 1.0] {
            let (de, _, _, _) = energy_change(&system, &qd, Law::Stick, e, 0.0);
            let bound = 0.5 * v_n * v_n / k[(1, 1)] * (e * e / (1.0 - rho2) - 1.0);
            assert!((de - bound).abs() <= 1e-12, "ΔKE {de} vs the bound {bound}");
            // The bound is the maximum over v_t.
            for dv in [-0.05, -0.01, 0.01, 0.05] {
                let qd = system.pre_impact_velocity(Vector2::new(v_t + dv, v_n));
                let (other, _, _, _) = energy_change(&system, &qd, Law::Stick, e, 0.0);
                assert!(other < bound);
            }
        }
        let qd = system.pre_impact_velocity(Vector2::new(v_t, v_n));
        let (gain, _, _, _) = energy_change(&system, &qd, Law::Stick, 1.0, 0.0);
        assert!(gain > 0.0);
        // The realistic e = 0.8 is inside the bound for this body (ρ² ≈ 0.1–0.2).
        assert!(0.8f64.powi(2) <= 1.0 - rho2);
        eprintln!(
            "{}: ρ² = {rho2:.4}; stick adds {gain:.3e} J at e = 1, v = ({v_t:.4}, {v_n})",
            surface.name()
        );
    }
}

#[test]
fn paper_law_adds_energy_in_the_papers_ground_case() {
    // Identified property of the printed law: in the paper's own ground case (v = (1.2, −0.15),
    // e = 0.8) the coupling term of `paper_law_energy` outweighs the restitution loss.
    let model = model();
    let posture = postures(&model)[0];
    let system = ImpactSystem::new(&model, &posture, Surface::Ground);
    let v = Vector2::new(1.2, -0.15);
    let qd = system.pre_impact_velocity(v);
    let (de, _, after, _) = energy_change(&system, &qd, Law::Paper, 0.8, 0.8);
    let k = system.delassus;
    assert!((de - paper_law_energy(&k, v, 0.8)).abs() <= 1e-12);
    assert!(de > 0.0, "paper law ΔKE = {de}");
    // The heel is thrown backwards: (1 + e) on the no-slip tangential impulse.
    assert!(after.x < 0.0);
    eprintln!(
        "paper law, paper ground case: KE {:.4} → {:.4} J, heel after ({:.3}, {:.3}) m/s",
        system.kinetic_energy(&qd),
        system.kinetic_energy(&qd) + de,
        after.x,
        after.y
    );
}

#[test]
fn normal_law_with_e_one_conserves_energy() {
    for system in systems() {
        for v in VELOCITIES.map(v2) {
            let qd = system.pre_impact_velocity(v);
            let (de, _, _, _) = energy_change(&system, &qd, Law::Normal, 1.0, 0.0);
            assert!(de.abs() <= 1e-12 * system.kinetic_energy(&qd));
        }
    }
}
