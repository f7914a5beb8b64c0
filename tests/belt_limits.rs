//! The belt models against each other.
//!
//! Invariants pinned here:
//! - Galilean invariance: fixed ground and a driven belt (any speed) with the same e and the same
//!   heel velocity relative to the surface give identical impulses, internal impulses, relative
//!   post-impact velocities and surface-frame kinetic energies; world velocities differ by the belt's;
//!   so the paper's ground and treadmill cases differ only through e;
//! - a free (inertial) belt only adds mobility: K(m_B) − K_driven is positive semidefinite and of rank
//!   one (one added DoF), so the frictionless impulse is lower and grows with m_B;
//! - m_B → ∞ tends to the driven belt, with an error ∝ 1/m_B in the Delassus matrix, every law's
//!   external impulse and every internal impulse; the belt's momentum change tends to the horizontal
//!   impulse a driven belt must supply, −(F_x + λ_x).

use heelstrike::impulse::{ImpactSystem, Law, analyse, evaluate_law};
use heelstrike::model::Model;
use heelstrike::posture::{Posture, PostureAngle, Side, close_posture};
use heelstrike::scenario::{Scenario, Surface};
use nalgebra::{Matrix2, Vector2};
use std::path::{Path, PathBuf};

fn model() -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/so2008.toml"))
        .expect("the so2008 model loads")
}

/// Winter's heel-strike posture, trunk lean solved.
fn winter(model: &Model) -> Posture {
    let r = [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20].map(f64::to_radians);
    let p = Posture::from_radians(r);
    close_posture(model, p, Some(PostureAngle::TrunkLean)).expect("Winter posture closes")
}

fn scenario(surface: Surface, heel: [f64; 2], belt: [f64; 2], e: f64) -> Scenario {
    let model = model();
    let posture = winter(&model);
    let s = Scenario {
        file: PathBuf::from("<test>"),
        model,
        front: Side::Right,
        posture,
        solved: Some(PostureAngle::TrunkLean),
        surface,
        heel_velocity: Vector2::new(heel[0], heel[1]),
        belt_velocity: Vector2::new(belt[0], belt[1]),
        restitution: e,
        friction: 0.8,
        laws: Law::ALL.to_vec(),
    };
    s.validate().expect("valid scenario");
    s
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn ground_and_driven_belt_are_galilean_equivalent() {
    for e in [0.0, 0.68, 0.8] {
        for relative in [[1.2, -0.15], [0.2, -0.4]] {
            let ground = analyse(&scenario(Surface::Ground, relative, [0.0, 0.0], e));
            for belt in [-0.5, -1.2, -2.0] {
                let heel = [relative[0] + belt, relative[1]];
                let tread = analyse(&scenario(Surface::BeltKinematic, heel, [belt, 0.0], e));
                assert_eq!(ground.laws.len(), tread.laws.len());
                for (law, g) in &ground.laws {
                    let t = &tread.laws[law];
                    let tol = 1e-12 * g.external.magnitude;
                    assert!(
                        max_diff(&g.external.vector, &t.external.vector) <= tol,
                        "{law}"
                    );
                    assert_eq!(g.regime, t.regime);
                    for (joint, gi) in &g.internal {
                        let ti = &t.internal[joint];
                        assert!(max_diff(&gi.vector, &ti.vector) <= tol, "{law} {joint}");
                    }
                    assert!(
                        max_diff(
                            &g.heel_velocity_after_relative,
                            &t.heel_velocity_after_relative
                        ) <= 1e-12
                    );
                    let shifted = [g.heel_velocity_after[0] + belt, g.heel_velocity_after[1]];
                    assert!(max_diff(&shifted, &t.heel_velocity_after) <= 1e-12, "{law}");
                    let ke = g.kinetic_energy_before;
                    assert!((ke - t.kinetic_energy_before).abs() <= 1e-12 * ke);
                    assert!((g.kinetic_energy_after - t.kinetic_energy_after).abs() <= 1e-12 * ke);
                }
            }
        }
    }
}

#[test]
fn paper_ground_and_treadmill_cases_differ_only_through_restitution() {
    // The paper's treadmill case: heel (0, −0.15), belt (−1.2, 0), e = 0.68, relative (1.2, −0.15).
    let tread = analyse(&scenario(
        Surface::BeltKinematic,
        [0.0, -0.15],
        [-1.2, 0.0],
        0.68,
    ));
    let ground_same_e = analyse(&scenario(Surface::Ground, [1.2, -0.15], [0.0, 0.0], 0.68));
    let ground_paper = analyse(&scenario(Surface::Ground, [1.2, -0.15], [0.0, 0.0], 0.8));
    for (law, t) in &tread.laws {
        let g = &ground_same_e.laws[law];
        assert!(max_diff(&g.external.vector, &t.external.vector) <= 1e-12 * g.external.magnitude);
        // With the paper's own e values the cases differ; the normal law scales with 1 + e.
        if law == "normal" {
            let ratio = ground_paper.laws[law].external.normal / t.external.normal;
            assert!((ratio - 1.8 / 1.68).abs() <= 1e-12);
        }
    }
}

fn delassus(surface: Surface) -> Matrix2<f64> {
    let model = model();
    ImpactSystem::new(&model, &winter(&model), surface).delassus
}

#[test]
fn free_belt_only_adds_mobility() {
    let driven = delassus(Surface::BeltKinematic);
    let v = Vector2::new(1.2, -0.15);
    let mut previous = 0.0;
    for mass_kg in [1.0, 5.0, 20.0, 50.0, 200.0, 1000.0] {
        let k = delassus(Surface::BeltInertial { mass_kg });
        let dk = k - driven;
        let eig = dk.symmetric_eigenvalues();
        assert!(
            eig.min() >= -1e-14 * k.amax(),
            "m_B {mass_kg}: eigenvalues {eig:?}"
        );
        assert!(eig.max() > 0.0);
        // Rank one: one added degree of freedom.
        assert!(
            dk.determinant().abs() <= 1e-12 * dk.amax().powi(2),
            "m_B {mass_kg}"
        );
        let f = heelstrike::impulse::laws::normal_impulse(&k, v, 0.8);
        let f_driven = heelstrike::impulse::laws::normal_impulse(&driven, v, 0.8);
        assert!(f < f_driven && f > previous, "m_B {mass_kg}: F_n {f}");
        previous = f;
    }
}

#[test]
fn heavy_inertial_belt_tends_to_the_driven_belt_as_one_over_mass() {
    let model = model();
    let posture = winter(&model);
    let v = Vector2::new(1.2, -0.15);
    let (e, mu) = (0.8, 0.8);
    let driven = ImpactSystem::new(&model, &posture, Surface::BeltKinematic);
    let masses = [1e2, 1e3, 1e4, 1e5, 1e6];
    for law in Law::ALL {
        let reference = evaluate_law(&driven, law, v, e, mu);
        let scale = reference.external.vector.amax();
        let mut errors = Vec::new();
        let mut belt_impulse = Vec::new();
        for mass_kg in masses {
            let system = ImpactSystem::new(&model, &posture, Surface::BeltInertial { mass_kg });
            let out = evaluate_law(&system, law, v, e, mu);
            assert_eq!(out.external.regime, reference.external.regime);
            let mut err = (system.delassus - driven.delassus).amax() / driven.delassus.amax();
            err = err.max((out.external.vector - reference.external.vector).amax() / scale);
            for (a, b) in out.internal.iter().zip(&reference.internal) {
                err = err.max((a - b).amax() / scale);
            }
            errors.push(err);
            let belt = system.chain.belt.expect("inertial belt has a body");
            belt_impulse.push(mass_kg * out.velocity_jump[belt]);
        }
        // error × m_B settles: each tenfold mass divides the error by ten.
        for w in errors.windows(2) {
            let ratio = w[0] / w[1];
            assert!((ratio - 10.0).abs() <= 0.5, "{law:?}: errors {errors:?}");
        }
        assert!(errors[errors.len() - 1] <= 1e-5, "{law:?}: {errors:?}");
        // The belt's momentum change tends to what the driven belt supplies along x.
        let f = reference.external.vector;
        let supplied = -(f.x + reference.internal[0].x);
        let last = belt_impulse[belt_impulse.len() - 1];
        assert!(
            (last - supplied).abs() <= 1e-5 * scale,
            "{law:?}: {last} vs {supplied}"
        );
        eprintln!("{law:?}: error × m_B = {:?}", {
            let m: Vec<String> = errors
                .iter()
                .zip(masses)
                .map(|(e, m)| format!("{:.4}", e * m))
                .collect();
            m
        });
    }
}
