//! Internal impulses at the support contact and at every joint, and the impulse measure.
//!
//! Invariants pinned here:
//! - the paper's S-matrix route (eq 22, extended to the tree) and impulsive Newton–Euler agree to
//!   1e-12 (relative to |F|) for every law, surface and posture, random postures included;
//! - every free revolute joint transmits no moment: the library's angular residuals vanish, and,
//!   independently of any internal impulse, the angular momentum change of everything outboard of
//!   each joint, about the joint centre, equals the moment of the heel impulse (if outboard);
//! - linear momentum: the body's momentum change is the heel impulse plus the support impulse; on an
//!   inertial belt the belt takes the reactions along x and body + belt keep their x momentum;
//! - sign: a joint's impulse is the one the inner segment exerts on the outer one (the support
//!   contact's is the surface's on the support foot);
//! - eq (25): w_j = sqrt(det(S_jᵀ S_j)) = |det S_j|, and for the stack sqrt(det(Σ S_jᵀ S_j)) ≥ Σ w_j
//!   (Minkowski's determinant inequality for 2 × 2 positive semidefinite matrices).

use heelstrike::impulse::internal::{moment_residuals, newton_euler_internal};
use heelstrike::impulse::measure::{joint_measure, stack_measure};
use heelstrike::impulse::{ImpactSystem, JOINTS, Law, Role, evaluate_law};
use heelstrike::model::Model;
use heelstrike::posture::{Posture, PostureAngle, close_posture};
use heelstrike::scenario::Surface;
use heelstrike::tree::cross;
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

fn closed(model: &Model, deg: [f64; 7]) -> Option<Posture> {
    let r = deg.map(f64::to_radians);
    let p = Posture::from_radians(r);
    close_posture(model, p, Some(PostureAngle::TrunkLean)).ok()
}

const SURFACES: [Surface; 4] = [
    Surface::Ground,
    Surface::BeltKinematic,
    Surface::BeltInertial { mass_kg: 5.0 },
    Surface::BeltInertial { mass_kg: 50.0 },
];

const CASES: [([f64; 2], f64, f64); 5] = [
    ([1.2, -0.15], 0.8, 0.8),
    ([1.2, -0.15], 0.68, 0.3),
    ([0.0, -0.15], 0.0, 0.8),
    ([-0.3, -0.5], 1.0, 0.5),
    ([0.2, -1.0], 0.5, 0.0),
];

fn sample_systems() -> Vec<ImpactSystem> {
    let model = model();
    let offsets: [[f64; 7]; 3] = [
        [0.0; 7],
        [0.0, 8.0, 6.0, -5.0, -4.0, 5.0, 3.0],
        [0.0, -6.0, 0.0, 8.0, 5.0, -6.0, -4.0],
    ];
    offsets
        .iter()
        .flat_map(|o| {
            let p = closed(&model, std::array::from_fn(|i| WINTER[i] + o[i]))
                .expect("sample posture closes");
            SURFACES.map(|s| ImpactSystem::new(&model, &p, s))
        })
        .collect()
}

/// Checks every invariant of this file for one system and one heel impulse's law.
fn check_law(system: &ImpactSystem, law: Law, v: Vector2<f64>, e: f64, mu: f64) {
    let out = evaluate_law(system, law, v, e, mu);
    let f = out.external.vector;
    let dqd = &out.velocity_jump;
    let scale = f.amax();
    let what = format!("{law:?} v {v:?} e {e} mu {mu}");

    // Two routes.
    let ne = newton_euler_internal(system, dqd, f);
    for (j, (s, n)) in out.internal.iter().zip(&ne).enumerate() {
        let d = (s - n).amax() / scale;
        assert!(d <= 1e-12, "{what}: {} differs by {d:e}", JOINTS[j]);
    }
    // S map is the internal impulse per unit heel impulse.
    for (j, s) in system.internal_map.iter().enumerate() {
        assert!((s * f - out.internal[j]).amax() <= 1e-15 * scale);
    }

    // Zero moment at every free joint, the library's residual ...
    let residuals = moment_residuals(system, dqd, f, &out.internal);
    for (j, r) in residuals.iter().enumerate() {
        assert!(
            r.abs() <= 1e-12 * scale,
            "{what}: moment {r:e} at {}",
            JOINTS[j]
        );
    }
    // ... and independently: angular momentum of everything outboard of each joint, about it.
    let chain = &system.chain;
    let tree = &chain.tree;
    let k = &chain.kinematics;
    let jumps = tree.body_velocities(k, dqd);
    let heel = chain.heel_world();
    let front_foot = chain.body(Role::FrontFoot);
    let human: Vec<usize> = Role::ALL.iter().map(|&r| chain.body(r)).collect();
    for (j, role) in Role::ALL.into_iter().enumerate() {
        let b = chain.body(role);
        let a = k.anchor[b];
        let mut dh = 0.0;
        for &i in human.iter().filter(|&&i| tree.is_ancestor_or_self(b, i)) {
            let body = &tree.bodies[i];
            let c = tree.point_world(k, i, body.com);
            let (dv, dw) = jumps[i];
            dh += body.inertia * dw + cross(c - a, body.mass * dv);
        }
        let external = if tree.is_ancestor_or_self(b, front_foot) {
            cross(heel - a, f)
        } else {
            0.0
        };
        assert!(
            (dh - external).abs() <= 1e-12 * scale,
            "{what}: outboard of {} ΔH {dh} ≠ {external}",
            JOINTS[j]
        );
    }

    // Linear momentum of the body, and of the belt.
    let dp: Vector2<f64> = human
        .iter()
        .map(|&i| tree.bodies[i].mass * jumps[i].0)
        .sum();
    let support = out.internal[0];
    assert!((dp - (f + support)).amax() <= 1e-12 * scale, "{what}");
    if let Some(belt) = chain.belt {
        let db = tree.bodies[belt].mass * dqd[belt];
        assert!(
            (db + f.x + support.x).abs() <= 1e-12 * scale,
            "{what}: belt"
        );
        assert!((db + dp.x).abs() <= 1e-12 * scale, "{what}: x momentum");
    }
    // Sign of the support contact: the surface's impulse on the support foot, i.e. the support
    // foot's momentum change plus the impulse its shank exerts on it (minus support_ankle).
    let foot = chain.body(Role::SupportFoot);
    let dp_foot = tree.bodies[foot].mass * jumps[foot].0;
    assert!((support - (dp_foot + out.internal[1])).amax() <= 1e-12 * scale);
}

#[test]
fn two_routes_agree_and_free_joints_carry_no_moment() {
    for system in sample_systems() {
        for (v, e, mu) in CASES {
            for law in Law::ALL {
                check_law(&system, law, Vector2::new(v[0], v[1]), e, mu);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(12),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn two_routes_agree_on_random_postures(
        o in proptest::collection::vec(-10.0..10.0f64, 6),
        v_t in -2.0..2.0f64,
        v_n in -1.0..-0.02f64,
        e in 0.0..=1.0f64,
        mu in 0.0..1.5f64,
        s in 0..SURFACES.len(),
    ) {
        let model = model();
        let deg = std::array::from_fn(|i| WINTER[i] + if i == 0 { 0.0 } else { o[i - 1] });
        let posture = closed(&model, deg);
        prop_assume!(posture.is_some());
        let system = ImpactSystem::new(&model, &posture.expect("closed"), SURFACES[s]);
        for law in Law::ALL {
            check_law(&system, law, Vector2::new(v_t, v_n), e, mu);
        }
    }
}

#[test]
fn internal_impulses_are_linear_in_the_heel_impulse() {
    // The velocity jump, hence every internal impulse, depends on the heel impulse alone, linearly.
    let system = &sample_systems()[0];
    let f = Vector2::new(-0.4, 1.1);
    let dqd: DVector<f64> = system.velocity_jump(f);
    let once = newton_euler_internal(system, &dqd, f);
    let twice = newton_euler_internal(system, &(2.0 * &dqd), 2.0 * f);
    for (a, b) in once.iter().zip(&twice) {
        assert!((2.0 * a - b).amax() <= 1e-14 * f.amax());
    }
}

#[test]
fn impulse_measure_is_the_gram_determinant_of_s() {
    for system in sample_systems() {
        let blocks = &system.internal_map;
        let mut gram = Matrix2::zeros();
        let mut sum = 0.0;
        for s in blocks {
            let w = joint_measure(s);
            assert!((w - s.determinant().abs()).abs() <= 1e-14);
            gram += s.transpose() * s;
            sum += w;
        }
        let stack = stack_measure(blocks);
        assert!((stack - gram.determinant().sqrt()).abs() <= 1e-12 * stack);
        assert!(stack >= sum * (1.0 - 1e-12), "stack {stack} < Σ w_j {sum}");
    }
}
