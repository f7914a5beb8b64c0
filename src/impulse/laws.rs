//! External heel impulse under each contact law, from the 2×2 heel Delassus matrix.
//!
//! Frames: the surface is horizontal, so tangent t = x̂ and normal n = ŷ; vectors are (t, n) = (x, y)
//! in the world frame. `k` is the heel's relative-velocity Delassus matrix K = J M⁻¹ Jᵀ (1/kg):
//! the change of the heel's velocity relative to the surface per unit impulse on the heel.
//! `v` is that relative velocity just before impact (v.y < 0: approaching). Impulses are on the body.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// A heel contact law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Law {
    /// The paper as printed: eq (10) normal, eq (12) tangential with (1 + e), eq (13) magnitude.
    /// Uncoupled and not physically consistent (docs/decisions.md): neither condition holds afterwards.
    Paper,
    /// Eq (10) alone: frictionless, normal restitution e.
    Normal,
    /// Coupled 2×2 no-slip law: normal velocity −e·v_n and zero tangential velocity after.
    Stick,
    /// `Stick` if inside the friction cone, else sliding with |F_t| = μ F_n and normal restitution e.
    Coulomb,
    /// The engine's two-stage model: an inelastic Coulomb impulse, then a normal-only restitution
    /// impulse −e·v_n / K_nn.
    Engine,
}

impl Law {
    /// Every law, in report order.
    pub const ALL: [Law; 5] = [
        Law::Paper,
        Law::Normal,
        Law::Stick,
        Law::Coulomb,
        Law::Engine,
    ];

    /// File and report name.
    pub fn name(self) -> &'static str {
        match self {
            Law::Paper => "paper",
            Law::Normal => "normal",
            Law::Stick => "stick",
            Law::Coulomb => "coulomb",
            Law::Engine => "engine",
        }
    }

    /// Parses a file name of a law.
    pub fn from_name(name: &str) -> Option<Law> {
        Law::ALL.into_iter().find(|l| l.name() == name)
    }

    /// True for the laws that are physically consistent (each imposes its own post-impact
    /// conditions exactly). `normal` and `engine` never add kinetic energy; `stick` and `coulomb`,
    /// with Newton's kinematic restitution on a coupled contact, do not either while
    /// e² ≤ 1 − ρ², ρ² = K_tn² / (K_tt K_nn) (0.149 on the default posture, so e ≤ 0.92); above
    /// that they can, a known property of kinematic restitution. `paper` can at any e.
    pub fn is_physical(self) -> bool {
        self != Law::Paper
    }
}

/// Whether the contact stuck or slid (laws with friction), or neither applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// The law does not distinguish (paper, normal, stick).
    NotApplicable,
    /// The no-slip impulse lies inside the friction cone.
    Stick,
    /// The contact slides on the friction cone.
    Slide,
    /// Sliding would need K_nn ± μ K_nt ≤ 0 (impact Painlevé case): no consistent sliding impulse;
    /// the no-slip impulse is reported instead, outside the cone.
    IllPosed,
}

/// The external heel impulse of one law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalImpulse {
    /// Impulse on the body at the heel, world frame (x tangential, y normal), N·s.
    pub vector: Vector2<f64>,
    /// Stick or slide, for the friction laws.
    pub regime: Regime,
}

/// Eq (10): the frictionless normal impulse −(1 + e) v_n / (nᵀ K n), N·s.
pub fn normal_impulse(k: &Matrix2<f64>, v: Vector2<f64>, e: f64) -> f64 {
    -(1.0 + e) * v.y / k[(1, 1)]
}

/// Eq (12) as printed: −(1 + e) v_t / (sᵀ K s), N·s.
pub fn paper_tangential_impulse(k: &Matrix2<f64>, v: Vector2<f64>, e: f64) -> f64 {
    -(1.0 + e) * v.x / k[(0, 0)]
}

/// The impulse that leaves the heel with normal velocity −e·v_n and zero tangential velocity:
/// K F = (−v_t, −(1 + e) v_n).
pub fn stick_impulse(k: &Matrix2<f64>, v: Vector2<f64>, e: f64) -> Vector2<f64> {
    let target = Vector2::new(-v.x, -(1.0 + e) * v.y);
    k.lu()
        .solve(&target)
        .expect("the heel Delassus matrix is positive definite")
}

/// Coulomb impulse: stick if inside the cone |F_t| ≤ μ F_n, else slide on the cone against the
/// direction the no-slip impulse pushes, with normal velocity −e·v_n after.
pub fn coulomb_impulse(k: &Matrix2<f64>, v: Vector2<f64>, e: f64, mu: f64) -> ExternalImpulse {
    let stick = stick_impulse(k, v, e);
    if stick.x.abs() <= mu * stick.y {
        return ExternalImpulse {
            vector: stick,
            regime: Regime::Stick,
        };
    }
    let sigma = stick.x.signum();
    // v_n + (K F)_n = −e v_n with F = F_n (σμ, 1).
    let denominator = k[(1, 1)] + sigma * mu * k[(1, 0)];
    if denominator <= 0.0 {
        return ExternalImpulse {
            vector: stick,
            regime: Regime::IllPosed,
        };
    }
    let f_n = -(1.0 + e) * v.y / denominator;
    ExternalImpulse {
        vector: Vector2::new(sigma * mu * f_n, f_n),
        regime: Regime::Slide,
    }
}

/// The impulse of one law (`mu` is used by `coulomb` and `engine`).
pub fn external_impulse(
    law: Law,
    k: &Matrix2<f64>,
    v: Vector2<f64>,
    e: f64,
    mu: f64,
) -> ExternalImpulse {
    let plain = |vector| ExternalImpulse {
        vector,
        regime: Regime::NotApplicable,
    };
    match law {
        Law::Paper => plain(Vector2::new(
            paper_tangential_impulse(k, v, e),
            normal_impulse(k, v, e),
        )),
        Law::Normal => plain(Vector2::new(0.0, normal_impulse(k, v, e))),
        Law::Stick => plain(stick_impulse(k, v, e)),
        Law::Coulomb => coulomb_impulse(k, v, e, mu),
        Law::Engine => {
            let inelastic = coulomb_impulse(k, v, 0.0, mu);
            let restitution = Vector2::new(0.0, -e * v.y / k[(1, 1)]);
            ExternalImpulse {
                vector: inelastic.vector + restitution,
                regime: inelastic.regime,
            }
        }
    }
}
