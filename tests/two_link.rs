//! Small pinned linkages built with `tree::Tree`, checked against hand derivations.
//!
//! Invariants pinned here: the tree's mass matrix and tip Jacobian equal the closed forms below; the
//! tip Delassus matrix K = J M⁻¹ Jᵀ equals the hand one; every law's impulse computed by the library
//! from K equals the hand formula; for the square (two-link) case the no-slip impulse is the
//! operational-space inertia times the velocity change, Λ Δv with Λ = J⁻ᵀ M J⁻¹, and a plastic
//! no-slip impact stops the arm dead. For the single pendulum the frictionless impulse is the
//! textbook (1 + e) I_O |v_n| / r_x².

use heelstrike::impulse::Law;
use heelstrike::impulse::laws::external_impulse;
use heelstrike::tree::{JointKind, Tree, TreeBody};
use nalgebra::{DVector, Matrix2, Vector2};

/// Link parameters: length, COM distance from the proximal joint (along the link), mass, inertia.
struct Link {
    l: f64,
    c: f64,
    m: f64,
    i: f64,
}

const L1: Link = Link {
    l: 0.45,
    c: 0.2,
    m: 4.0,
    i: 0.07,
};
const L2: Link = Link {
    l: 0.4,
    c: 0.18,
    m: 3.0,
    i: 0.05,
};

/// Links lie along their local x axis; joint 1 at the world origin, joint 2 at the end of link 1.
fn two_link() -> Tree {
    Tree {
        bodies: vec![
            TreeBody {
                name: "link1".into(),
                parent: None,
                joint: JointKind::Revolute,
                parent_anchor: Vector2::zeros(),
                child_anchor: Vector2::zeros(),
                mass: L1.m,
                inertia: L1.i,
                com: Vector2::new(L1.c, 0.0),
            },
            TreeBody {
                name: "link2".into(),
                parent: Some(0),
                joint: JointKind::Revolute,
                parent_anchor: Vector2::new(L1.l, 0.0),
                child_anchor: Vector2::zeros(),
                mass: L2.m,
                inertia: L2.i,
                com: Vector2::new(L2.c, 0.0),
            },
        ],
    }
}

/// Hand derivation. With θ₁ = q₁, θ₂ = q₁ + q₂ (absolute link angles):
///   c₁ = c₁(cos θ₁, sin θ₁),  c₂ = l₁(cos θ₁, sin θ₁) + c₂(cos θ₂, sin θ₂),
///   T = ½(I₁ + m₁c₁²) q̇₁² + ½ m₂ |ċ₂|² + ½ I₂ (q̇₁ + q̇₂)²,
///   |ċ₂|² = l₁² q̇₁² + c₂² (q̇₁ + q̇₂)² + 2 l₁ c₂ cos q₂ q̇₁ (q̇₁ + q̇₂),
/// so  M₁₁ = I₁ + m₁c₁² + I₂ + m₂(l₁² + c₂² + 2 l₁ c₂ cos q₂),
///     M₁₂ = I₂ + m₂(c₂² + l₁ c₂ cos q₂),   M₂₂ = I₂ + m₂ c₂².
/// Tip p = l₁(cos θ₁, sin θ₁) + l₂(cos θ₂, sin θ₂):
///   J = [[−l₁ sin θ₁ − l₂ sin θ₂, −l₂ sin θ₂], [l₁ cos θ₁ + l₂ cos θ₂, l₂ cos θ₂]],
///   det J = l₁ l₂ sin q₂.
/// K = J M⁻¹ Jᵀ with M⁻¹ = [[M₂₂, −M₁₂], [−M₁₂, M₁₁]] / (M₁₁M₂₂ − M₁₂²).
fn hand(q1: f64, q2: f64) -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
    let (a, b) = (&L1, &L2);
    let m11 =
        a.i + a.m * a.c * a.c + b.i + b.m * (a.l * a.l + b.c * b.c + 2.0 * a.l * b.c * q2.cos());
    let m12 = b.i + b.m * (b.c * b.c + a.l * b.c * q2.cos());
    let m22 = b.i + b.m * b.c * b.c;
    let (t1, t2) = (q1, q1 + q2);
    let j = [
        [-a.l * t1.sin() - b.l * t2.sin(), -b.l * t2.sin()],
        [a.l * t1.cos() + b.l * t2.cos(), b.l * t2.cos()],
    ];
    let d = m11 * m22 - m12 * m12;
    let inv = [[m22 / d, -m12 / d], [-m12 / d, m11 / d]];
    // K_rs = Σ_ab J_ra inv_ab J_sb, written out.
    let k = |r: usize, s: usize| {
        let mut sum = 0.0;
        for (x, row) in inv.iter().enumerate() {
            for (y, value) in row.iter().enumerate() {
                sum += j[r][x] * value * j[s][y];
            }
        }
        sum
    };
    (
        Matrix2::new(m11, m12, m12, m22),
        Matrix2::new(j[0][0], j[0][1], j[1][0], j[1][1]),
        Matrix2::new(k(0, 0), k(0, 1), k(1, 0), k(1, 1)),
    )
}

const Q: [f64; 2] = [-1.2, 0.7];

/// Tree quantities at Q: (M, J, K).
fn from_tree() -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
    let tree = two_link();
    let q = DVector::from_column_slice(&Q);
    let k = tree.kinematics(&q);
    let m = tree.mass_matrix(&k);
    let j = tree.point_jacobian(&k, 1, Vector2::new(L2.l, 0.0));
    let m = Matrix2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let j = Matrix2::new(j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
    let inv = m.try_inverse().expect("regular");
    (m, j, j * inv * j.transpose())
}

#[test]
fn tree_matrices_match_the_hand_derivation() {
    let (m, j, k) = from_tree();
    let (mh, jh, kh) = hand(Q[0], Q[1]);
    assert!((m - mh).amax() <= 1e-14 * mh.amax(), "M {m} vs {mh}");
    assert!((j - jh).amax() <= 1e-14, "J {j} vs {jh}");
    assert!((k - kh).amax() <= 1e-12 * kh.amax(), "K {k} vs {kh}");
    assert!((j.determinant() - L1.l * L2.l * Q[1].sin()).abs() <= 1e-14);
    // Tip position from the tree's forward kinematics.
    let tree = two_link();
    let kin = tree.kinematics(&DVector::from_column_slice(&Q));
    let tip = tree.point_world(&kin, 1, Vector2::new(L2.l, 0.0));
    let (t1, t2) = (Q[0], Q[0] + Q[1]);
    let expected = Vector2::new(
        L1.l * t1.cos() + L2.l * t2.cos(),
        L1.l * t1.sin() + L2.l * t2.sin(),
    );
    assert!((tip - expected).amax() <= 1e-15);
}

/// The hand formulas of every law, from a hand K and, for stick, Λ = J⁻ᵀ M J⁻¹.
fn hand_law(law: Law, v: Vector2<f64>, e: f64, mu: f64) -> Vector2<f64> {
    let (m, j, k) = hand(Q[0], Q[1]);
    let (ktt, ktn, knn) = (k[(0, 0)], k[(0, 1)], k[(1, 1)]);
    let normal = -(1.0 + e) * v.y / knn;
    let j_inv = Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]) / j.determinant();
    let lambda = j_inv.transpose() * m * j_inv;
    let stick = |e: f64| lambda * Vector2::new(-v.x, -(1.0 + e) * v.y);
    let coulomb = |e: f64| {
        let s = stick(e);
        if s.x.abs() <= mu * s.y {
            return s;
        }
        let sigma = s.x.signum();
        let f_n = -(1.0 + e) * v.y / (knn + sigma * mu * ktn);
        Vector2::new(sigma * mu * f_n, f_n)
    };
    match law {
        Law::Paper => Vector2::new(-(1.0 + e) * v.x / ktt, normal),
        Law::Normal => Vector2::new(0.0, normal),
        Law::Stick => stick(e),
        Law::Coulomb => coulomb(e),
        Law::Engine => coulomb(0.0) + Vector2::new(0.0, -e * v.y / knn),
    }
}

#[test]
fn every_law_matches_its_hand_formula() {
    let (_, _, k) = from_tree();
    for v in [[0.8, -0.5], [-0.3, -1.0], [0.05, -0.2], [2.0, -0.1]] {
        let v = Vector2::new(v[0], v[1]);
        for e in [0.0, 0.5, 1.0] {
            for mu in [0.0, 0.2, 0.6, 2.0] {
                for law in Law::ALL {
                    let lib = external_impulse(law, &k, v, e, mu).vector;
                    let expected = hand_law(law, v, e, mu);
                    assert!(
                        (lib - expected).amax() <= 1e-11 * expected.amax(),
                        "{law:?} v {v:?} e {e} mu {mu}: {lib:?} vs {expected:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn plastic_no_slip_impact_stops_a_two_link_arm() {
    // J is square and regular: zero tip velocity after means zero joint velocity after.
    let (m, j, k) = from_tree();
    let qd = Vector2::new(-1.5, 2.0);
    let v = j * qd;
    assert!(v.y < 0.0, "the tip approaches: {v:?}");
    let f = external_impulse(Law::Stick, &k, v, 0.0, 0.0).vector;
    let after = qd + m.try_inverse().expect("regular") * j.transpose() * f;
    assert!(after.amax() <= 1e-12 * qd.amax(), "q̇ after {after:?}");
    // All the kinetic energy is lost: ½ vᵀ K⁻¹ v.
    let ke = 0.5 * qd.dot(&(m * qd));
    let loss = 0.5 * v.dot(&(k.try_inverse().expect("regular") * v));
    assert!((ke - loss).abs() <= 1e-12 * ke);
}

#[test]
fn single_pendulum_strike_matches_the_textbook_impulse() {
    // One rigid link pivoted at the origin, tip r = l (cos q, sin q); I_O = I + m c².
    // Only the joint moves: K = perp(r) perp(r)ᵀ / I_O with perp(r) = (−r_y, r_x), so
    // K_nn = r_x² / I_O and the frictionless impulse is (1 + e) I_O |v_n| / r_x².
    let link = &L1;
    let tree = Tree {
        bodies: vec![TreeBody {
            name: "pendulum".into(),
            parent: None,
            joint: JointKind::Revolute,
            parent_anchor: Vector2::zeros(),
            child_anchor: Vector2::zeros(),
            mass: link.m,
            inertia: link.i,
            com: Vector2::new(link.c, 0.0),
        }],
    };
    let q = -1.1;
    let omega = -3.0;
    let kin = tree.kinematics(&DVector::from_element(1, q));
    let tip_local = Vector2::new(link.l, 0.0);
    let m = tree.mass_matrix(&kin)[(0, 0)];
    let i_o = link.i + link.m * link.c * link.c;
    assert!((m - i_o).abs() <= 1e-15);
    let j = tree.point_jacobian(&kin, 0, tip_local);
    let r = Vector2::new(link.l * q.cos(), link.l * q.sin());
    let k = Matrix2::new(
        j[(0, 0)] * j[(0, 0)],
        j[(0, 0)] * j[(1, 0)],
        j[(1, 0)] * j[(0, 0)],
        j[(1, 0)] * j[(1, 0)],
    ) / m;
    assert!((k[(1, 1)] - r.x * r.x / i_o).abs() <= 1e-15);
    assert!((k[(0, 1)] + r.y * r.x / i_o).abs() <= 1e-15);
    let v = Vector2::new(-r.y * omega, r.x * omega);
    assert!(v.y < 0.0);
    for e in [0.0, 0.6, 1.0] {
        let f = external_impulse(Law::Normal, &k, v, e, 0.0).vector;
        let textbook = (1.0 + e) * i_o * v.y.abs() / (r.x * r.x);
        assert!((f.y - textbook).abs() <= 1e-13 * textbook);
        // The pendulum rebounds with ω' = −e ω (the tip's normal velocity reverses).
        let omega_after = omega + r.x * f.y / i_o;
        assert!((omega_after + e * omega).abs() <= 1e-12);
    }
}
