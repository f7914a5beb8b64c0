//! The fixed-size closed form (`impulse::fast`, the production path) against the dynamic-size
//! reference (`ImpactSystem::reference`: the kinematic tree, M as Σ Jᵀ m J, LU on the incidence
//! matrix for S), on a seeded sweep of postures over the model's joint ranges, every law, and the
//! ground, the driven belt and inertial belts from light to heavy.
//!
//! Every output the analysis reports is compared: K, S (eq 22), the external impulse and its
//! regime, the internal impulses by both routes (S and Newton–Euler), M, the heel Jacobians (the
//! heel's velocity after), the COM and angular Jacobians, the velocity jump, the
//! pre-impact velocity, the energies before and after, the impulse measures (eq 25) and the
//! moment residuals. Tolerance: 1e-12 relative to the size of the output compared (the largest
//! entry of the same matrix or vector set: a component that is small by cancellation, such as the
//! support knee's vertical impulse, carries the rounding of the set it came from, in both routes;
//! a joint's measure |det Sⱼ| relative to ‖Sⱼ‖ times S's largest entry, what S's own tolerance
//! moves it by).

use heelstrike::impulse::fast::{ChainSystem, FastSystem, MeasureSet};
use heelstrike::impulse::internal::{moment_residuals, newton_euler_internal};
use heelstrike::impulse::{ImpactSystem, Law, Regime, evaluate_law, evaluate_law_reference};
use heelstrike::model::Model;
use heelstrike::posture::{Posture, PostureAngle, close_posture};
use heelstrike::scenario::Surface;
use nalgebra::{DVector, Matrix2, Vector2};
use proptest::prelude::*;
use std::path::Path;

const TOL: f64 = 1e-12;

const SURFACES: [Surface; 5] = [
    Surface::Ground,
    Surface::BeltKinematic,
    Surface::BeltInertial { mass_kg: 2.0 },
    Surface::BeltInertial { mass_kg: 20.0 },
    Surface::BeltInertial { mass_kg: 2000.0 },
];

fn model() -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/so2008.toml"))
        .expect("the so2008 model loads")
}

/// Largest |a − b| over the pairs, relative to the largest |value| among them (absolute when all
/// are zero).
fn difference<'a>(pairs: impl IntoIterator<Item = (&'a f64, &'a f64)>) -> f64 {
    let (mut diff, mut scale) = (0.0_f64, 0.0_f64);
    for (a, b) in pairs {
        diff = diff.max((a - b).abs());
        scale = scale.max(a.abs()).max(b.abs());
    }
    if scale == 0.0 { diff } else { diff / scale }
}

fn flat(vectors: &[Vector2<f64>]) -> Vec<f64> {
    vectors.iter().flat_map(|v| [v.x, v.y]).collect()
}

fn flat_maps(maps: &[Matrix2<f64>; 7]) -> Vec<f64> {
    maps.iter().flat_map(|m| m.iter().copied()).collect()
}

/// Worst relative difference per output, with the name of the output.
#[derive(Default)]
struct Worst(Vec<(&'static str, f64)>);

impl Worst {
    fn note(&mut self, name: &'static str, d: f64) {
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some(entry) => entry.1 = entry.1.max(d),
            None => self.0.push((name, d)),
        }
    }

    fn pairs(&mut self, name: &'static str, a: &[f64], b: &[f64]) {
        assert_eq!(a.len(), b.len(), "{name}: lengths");
        self.note(name, difference(a.iter().zip(b)));
    }

    fn largest(&self) -> (&'static str, f64) {
        self.0
            .iter()
            .copied()
            .fold(("none", 0.0), |w, x| if x.1 > w.1 { x } else { w })
    }
}

/// The two routes' configuration matrices: K, S, the measures, M and the mobility.
fn compare_system(worst: &mut Worst, fast: &ImpactSystem, reference: &ImpactSystem) {
    let (k_fast, k_ref) = (fast.fast.delassus(), reference.delassus);
    worst.pairs("delassus", k_fast.as_slice(), k_ref.as_slice());
    let s_fast = flat_maps(fast.fast.internal_map());
    worst.pairs("internal_map", &s_fast, &flat_maps(&reference.internal_map));
    let (m_fast, m_ref) = (
        fast.fast.measures(),
        MeasureSet::of(&reference.internal_map),
    );
    // |det Sⱼ| moves by at most ‖Sⱼ‖ ‖δSⱼ‖ when Sⱼ moves by δSⱼ, and S is held relative to its
    // largest entry σ: the measure is held relative to ‖Sⱼ‖ σ (not to a nearly singular
    // block's small determinant).
    let sigma = s_fast.iter().fold(0.0_f64, |w, x| w.max(x.abs()));
    for ((a, b), s) in m_fast
        .joints
        .iter()
        .zip(&m_ref.joints)
        .zip(&reference.internal_map)
    {
        let scale = a.max(*b).max(s.norm() * sigma);
        worst.note("measure_joint", (a - b).abs() / scale);
    }
    worst.note("measure_stack", difference([(&m_fast.stack, &m_ref.stack)]));
    worst.pairs(
        "mass_matrix",
        fast.mass_matrix.as_slice(),
        reference.mass_matrix.as_slice(),
    );
    worst.pairs(
        "heel_jacobian",
        fast.heel_jacobian.as_slice(),
        reference.heel_jacobian.as_slice(),
    );
    worst.pairs(
        "heel_jacobian_world",
        fast.heel_jacobian_world.as_slice(),
        reference.heel_jacobian_world.as_slice(),
    );
    worst.pairs(
        "mobility",
        fast.mobility.as_slice(),
        reference.mobility.as_slice(),
    );
    for i in 0..7 {
        worst.pairs(
            "com_jacobian",
            fast.com_jacobian[i].as_slice(),
            reference.com_jacobian[i].as_slice(),
        );
        worst.pairs(
            "angular_jacobian",
            fast.angular_jacobian[i].as_slice(),
            reference.angular_jacobian[i].as_slice(),
        );
    }
}

/// One law on both routes: impulses, regime, both internal routes, energies, residuals.
fn compare_law(
    worst: &mut Worst,
    (fast, reference): (&ImpactSystem, &ImpactSystem),
    law: Law,
    (v, e, mu): (Vector2<f64>, f64, f64),
    (qd_fast, qd_ref): (&DVector<f64>, &DVector<f64>),
) {
    let a = evaluate_law(fast, law, v, e, mu);
    let b = evaluate_law_reference(reference, law, v, e, mu);
    let (fa, fb) = (a.external.vector, b.external.vector);
    worst.pairs("external", fa.as_slice(), fb.as_slice());
    if a.external.regime != b.external.regime {
        // Only a strike on the cone's edge may fall either side by rounding.
        let stick = heelstrike::impulse::laws::stick_impulse(&reference.delassus, v, e);
        let edge = (stick.x.abs() - mu * stick.y).abs();
        assert!(
            edge <= 1e-9 * stick.norm(),
            "{law:?}: regime {a:?} vs {b:?}"
        );
    }
    assert!(matches!(
        a.external.regime,
        Regime::NotApplicable | Regime::Stick | Regime::Slide | Regime::IllPosed
    ));
    worst.pairs(
        "velocity_jump",
        a.velocity_jump.as_slice(),
        b.velocity_jump.as_slice(),
    );
    worst.pairs("internal", &flat(&a.internal), &flat(&b.internal));
    let routes = fast.fast.law_routes(law, v, e, mu);
    worst.pairs(
        "law_routes.internal",
        &flat(&routes.internal),
        &flat(&a.internal),
    );
    let ne_ref = newton_euler_internal(reference, &b.velocity_jump, fb);
    worst.pairs(
        "internal_newton_euler",
        &flat(&routes.internal_newton_euler),
        &flat(&ne_ref),
    );
    let strike = fast.fast.strike_law(law, v, e, mu);
    let ke_before = reference.kinetic_energy(qd_ref);
    let ke_after = reference.kinetic_energy(&(qd_ref + &b.velocity_jump));
    worst.note(
        "kinetic_energy",
        difference([(&strike.kinetic_energy_before, &ke_before)]),
    );
    worst.note(
        "kinetic_energy",
        difference([(&strike.kinetic_energy_after, &ke_after)]),
    );
    let ke_fast = fast.kinetic_energy(&(qd_fast + &a.velocity_jump));
    worst.note("kinetic_energy", difference([(&ke_fast, &ke_after)]));
    // The residuals are rounding-sized on both routes: held to the impulses' scale.
    let residual = |s: &ImpactSystem, o: &heelstrike::impulse::analysis::LawOutcome| {
        moment_residuals(s, &o.velocity_jump, o.external.vector, &o.internal)
    };
    let (ra, rb) = (residual(fast, &a), residual(reference, &b));
    let scale = fb.norm().max(f64::MIN_POSITIVE);
    let worst_residual = ra.iter().chain(&rb).fold(0.0_f64, |w, r| w.max(r.abs()));
    worst.note("moment_residual", worst_residual / scale);
    let chain = match fast.fast {
        FastSystem::Joints(s) => chain_residual(&s, &a),
        FastSystem::Belted(s) => chain_residual(&s, &a),
    };
    worst.note("moment_residual", chain / scale);
}

/// Largest moment residual of the fixed-size route's own residual function, N·m·s.
fn chain_residual<const N: usize>(
    s: &ChainSystem<N>,
    o: &heelstrike::impulse::analysis::LawOutcome,
) -> f64 {
    let dqd = nalgebra::SVector::<f64, N>::from_column_slice(o.velocity_jump.as_slice());
    s.moment_residuals(&dqd, o.external.vector, &o.internal)
        .iter()
        .fold(0.0, |w, r| w.max(r.abs()))
}

/// Every output of one posture on one surface, both routes.
fn compare(model: &Model, posture: &Posture, surface: Surface, strike: (Vector2<f64>, f64, f64)) {
    let fast = ImpactSystem::new(model, posture, surface);
    let reference = ImpactSystem::reference(model, posture, surface);
    assert_eq!(fast.dof(), reference.dof());
    assert_eq!(fast.fast.dof(), reference.dof());
    let mut worst = Worst::default();
    compare_system(&mut worst, &fast, &reference);
    let qd_fast = fast.pre_impact_velocity(strike.0);
    let qd_ref = reference.pre_impact_velocity_reference(strike.0);
    worst.pairs("qd_before", qd_fast.as_slice(), qd_ref.as_slice());
    for law in Law::ALL {
        compare_law(
            &mut worst,
            (&fast, &reference),
            law,
            strike,
            (&qd_fast, &qd_ref),
        );
    }
    let (name, d) = worst.largest();
    assert!(
        d <= TOL,
        "{surface:?} at {posture:?}: {name} differs by {d:e} (relative)"
    );
}

/// A posture from clinical degrees (trunk lean, front hip, knee, ankle, support hip, knee, ankle),
/// closed by solving the trunk lean when it can be, else as given (the algebra needs no closure).
fn posture(model: &Model, deg: [f64; 7]) -> Posture {
    let r = deg.map(f64::to_radians);
    let p = Posture::from_radians(r);
    close_posture(model, p, Some(PostureAngle::TrunkLean)).unwrap_or(p)
}

#[test]
fn winter_posture_every_surface() {
    let model = model();
    let p = posture(&model, [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20]);
    for surface in SURFACES {
        compare(&model, &p, surface, (Vector2::new(1.2, -0.15), 0.8, 0.8));
    }
}

fn in_range(limits: [f64; 2]) -> std::ops::RangeInclusive<f64> {
    limits[0]..=limits[1]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(16),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn sweep_over_the_joint_ranges(
        (hip, knee, ankle) in {
            let l = model().joint_limits;
            (
                proptest::array::uniform2(in_range(l.hip_deg)),
                proptest::array::uniform2(in_range(l.knee_deg)),
                proptest::array::uniform2(in_range(l.ankle_deg)),
            )
        },
        lean in -20.0..30.0_f64,
        v in (-1.0..2.5_f64, -1.5..-0.02_f64),
        e in 0.0..=1.0_f64,
        mu in 0.0..1.5_f64,
        surface in proptest::sample::select(SURFACES.to_vec()),
    ) {
        let model = model();
        let p = posture(&model, [lean, hip[0], knee[0], ankle[0], hip[1], knee[1], ankle[1]]);
        compare(&model, &p, surface, (Vector2::new(v.0, v.1), e, mu));
    }
}
