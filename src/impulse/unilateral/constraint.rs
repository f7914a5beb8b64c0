//! The constraints of one impact: contact points on the horizontal surface (normal ŷ, tangent x̂)
//! and joints at a stop, as rows of a relative-velocity Jacobian, and their Delassus matrix.
//!
//! Rows: contact `c` has its normal at row 2c and its tangent at 2c + 1; limit `l` is row
//! 2·(number of contacts) + l. A contact row's velocity is the point's velocity relative to the
//! surface (m/s); a limit row's is the joint rate away from its stop (rad/s), so every unilateral
//! row must end non-negative and every unilateral impulse (N·s, N·m·s) is non-negative.

use super::body::{BELT_X, Coordinates, Factor, FloatingBody, FloatingJoint};
use crate::impulse::Role;
use nalgebra::{SMatrix, SVector, Vector2};

/// Most contacts in one impact (the heel and ball of both feet).
pub const MAX_CONTACTS: usize = 4;
/// Most joint limits in one impact (every leg joint).
pub const MAX_LIMITS: usize = 6;
/// Most constraint rows.
pub const MAX_ROWS: usize = 2 * MAX_CONTACTS + MAX_LIMITS;
/// A value per constraint row.
pub type RowVector = SVector<f64, MAX_ROWS>;

/// How a contact holds the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hold {
    /// Unilateral Coulomb contact: it only pushes, and slides on the cone.
    Unilateral,
    /// Bilateral pin: the point's relative velocity is held at zero in both directions, the
    /// impulse may pull (the paper's support).
    Pinned,
}

/// A contact point on a segment, touching the horizontal surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The segment the point is fixed to.
    pub segment: Role,
    /// The point in the segment's frame, m.
    pub point_local: Vector2<f64>,
    /// Coulomb friction coefficient μ ≥ 0 (unused when pinned).
    pub friction: f64,
    /// Restitution e in [0, 1].
    pub restitution: f64,
    /// Touching since this step (rapier restitutes only new contacts while e < 1).
    pub new: bool,
    /// Unilateral or pinned.
    pub hold: Hold,
    /// The standing impulse the contact carries over the impact's duration without the impact
    /// (x tangential, y normal, on the body, N·s): the weight-bearing force × the window. Its
    /// conditions (pushing, the cone, complementarity) then hold for standing + impulsive
    /// impulse, as in a time-stepping engine; zero is the rigid-impact limit. Unilateral only.
    pub preload: Vector2<f64>,
}

impl Contact {
    /// A unilateral contact with friction μ and restitution e.
    pub fn unilateral(
        segment: Role,
        point_local: Vector2<f64>,
        mu: f64,
        e: f64,
        new: bool,
    ) -> Self {
        Contact {
            segment,
            point_local,
            friction: mu,
            restitution: e,
            new,
            hold: Hold::Unilateral,
            preload: Vector2::zeros(),
        }
    }

    /// The same contact carrying `preload` (x tangential, y normal, N·s) over the impact.
    pub fn with_preload(self, preload: Vector2<f64>) -> Self {
        Contact { preload, ..self }
    }

    /// A bilateral pin (no restitution).
    pub fn pinned(segment: Role, point_local: Vector2<f64>) -> Self {
        Contact {
            segment,
            point_local,
            friction: 0.0,
            restitution: 0.0,
            new: false,
            hold: Hold::Pinned,
            preload: Vector2::zeros(),
        }
    }

    /// Whether the restitution pass drives this contact (rapier's `is_bouncy`): e > 0 on a new
    /// contact, or e ≥ 1 on any.
    pub fn bouncy(&self) -> bool {
        self.hold == Hold::Unilateral
            && self.restitution > 0.0
            && (self.new || self.restitution >= 1.0)
    }

    /// Whether the contact carries a standing impulse.
    pub fn preloaded(&self) -> bool {
        self.preload != Vector2::zeros()
    }
}

/// The contacts' standing impulses as row impulses (normal at 2c, tangent at 2c + 1).
pub fn preload_rows(contacts: &[Contact]) -> RowVector {
    let mut p = RowVector::zeros();
    for (c, contact) in contacts.iter().enumerate() {
        p[2 * c] = contact.preload.y;
        p[2 * c + 1] = contact.preload.x;
    }
    p
}

/// Which stop of its range a joint is at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The lower end of the coordinate's range: the limit impulse can only raise the rate.
    Lower,
    /// The upper end: the limit impulse can only lower the rate.
    Upper,
}

/// A joint at one of its stops, a unilateral limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    pub joint: FloatingJoint,
    pub stop: Stop,
}

impl Limit {
    /// +1 at the lower stop, −1 at the upper: the row is `sign` × the joint rate.
    pub fn sign(&self) -> f64 {
        match self.stop {
            Stop::Lower => 1.0,
            Stop::Upper => -1.0,
        }
    }
}

/// Jacobian, mobility and Delassus matrix of an impact's constraint rows (plain arrays for the
/// rows: only the used ones are computed).
#[derive(Debug, Clone)]
pub struct Rows<'a> {
    /// Number of contacts and limits; rows in use: 2·contacts + limits.
    pub contacts: usize,
    pub limits: usize,
    /// Relative-velocity Jacobian, by row (rows beyond the used ones are zero).
    pub jacobian: [Coordinates; MAX_ROWS],
    /// The body's factor, for velocity jumps M⁻¹ Jᵀ λ.
    factor: &'a Factor,
    /// W = J M⁻¹ Jᵀ (1/kg, 1/(kg·m), 1/(kg·m²)).
    pub delassus: SMatrix<f64, MAX_ROWS, MAX_ROWS>,
    /// World position of each contact point, m.
    pub points: [Vector2<f64>; MAX_CONTACTS],
}

impl<'a> Rows<'a> {
    /// The rows of `contacts` and `limits` on `body` (lengths already checked).
    pub fn new(body: &'a FloatingBody, contacts: &[Contact], limits: &[Limit]) -> Rows<'a> {
        let mut jacobian = [Coordinates::zeros(); MAX_ROWS];
        let mut points = [Vector2::zeros(); MAX_CONTACTS];
        for (c, contact) in contacts.iter().enumerate() {
            let p = body.point(contact.segment, contact.point_local);
            points[c] = p;
            let mut j = body.point_jacobian(contact.segment, p);
            if body.belted {
                // The belt's surface under the point moves with the belt's x.
                j[(0, BELT_X)] = -1.0;
            }
            jacobian[2 * c] = j.row(1).transpose();
            jacobian[2 * c + 1] = j.row(0).transpose();
        }
        for (l, limit) in limits.iter().enumerate() {
            jacobian[2 * contacts.len() + l][limit.joint.coordinate()] = limit.sign();
        }
        let used = 2 * contacts.len() + limits.len();
        // W = Gᵀ G with G = L⁻¹ Jᵀ (M = L Lᵀ): one forward substitution per row.
        let g = body.factor.forward_rows(&jacobian, used);
        let mut delassus = SMatrix::<f64, MAX_ROWS, MAX_ROWS>::zeros();
        for r in 0..used {
            for s in r..used {
                let w = g[r].dot(&g[s]);
                delassus[(r, s)] = w;
                delassus[(s, r)] = w;
            }
        }
        Rows {
            contacts: contacts.len(),
            limits: limits.len(),
            jacobian,
            factor: &body.factor,
            delassus,
            points,
        }
    }

    /// Number of rows in use.
    pub fn used(&self) -> usize {
        2 * self.contacts + self.limits
    }

    /// Row velocities of a generalised velocity (surface frame).
    pub fn velocity(&self, qd: &Coordinates) -> RowVector {
        let mut v = RowVector::zeros();
        for r in 0..self.used() {
            v[r] = self.jacobian[r].dot(qd);
        }
        v
    }

    /// Row velocity change of row impulses: W λ.
    pub fn response(&self, impulse: &RowVector) -> RowVector {
        let used = self.used();
        let mut v = RowVector::zeros();
        for r in 0..used {
            v[r] = (0..used).map(|s| self.delassus[(r, s)] * impulse[s]).sum();
        }
        v
    }

    /// Generalised velocity jump of row impulses: M⁻¹ Jᵀ λ.
    pub fn jump(&self, impulse: &RowVector) -> Coordinates {
        let generalised: Coordinates = (0..self.used())
            .map(|r| self.jacobian[r] * impulse[r])
            .sum();
        self.factor.solve(&generalised)
    }
}
