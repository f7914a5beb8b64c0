//! The body with a floating base: the trunk free in the plane (x, y of its COM, its angle), the
//! six leg joints as the engine counts them (child angle − parent angle, rad: hip flexion +,
//! knee flexion −, ankle dorsiflexion +), and the belt's x on an inertial belt.
//!
//! Coordinates ([`DOF`] = 10, [`Coordinates`] order): belt x (m; inert on ground and driven
//! belts), trunk COM x and y (m), trunk angle (rad), then the joints of [`FloatingJoint::ALL`].

use crate::error::{Error, Result};
use crate::impulse::Role;
use crate::model::{Model, SegmentKind};
use crate::posture::Posture;
use crate::scenario::Surface;
use crate::tree::{perp, rotation};
use nalgebra::{RowSVector, SMatrix, SVector, Vector2};

/// Number of generalised coordinates of the floating body (belt coordinate included).
pub const DOF: usize = 10;
/// A generalised velocity or impulse of the floating body, [`DOF`] entries.
pub type Coordinates = SVector<f64, DOF>;
/// Index of the belt's x.
pub const BELT_X: usize = 0;
/// Index of the trunk COM's x.
pub const TRUNK_X: usize = 1;
/// Index of the trunk COM's y.
pub const TRUNK_Y: usize = 2;
/// Index of the trunk angle.
pub const TRUNK_ANGLE: usize = 3;

/// A leg joint of the floating body (the coordinate is child angle − parent angle, rad).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FloatingJoint {
    FrontHip,
    FrontKnee,
    FrontAnkle,
    SupportHip,
    SupportKnee,
    SupportAnkle,
}

impl FloatingJoint {
    /// Each joint's coordinate of `posture` (child − parent angle, rad), [`FloatingJoint::ALL`]
    /// order: hip flexion +, knee flexion −, ankle dorsiflexion +.
    pub fn angles(posture: &Posture) -> [f64; 6] {
        let p = posture;
        [
            p.front_hip,
            -p.front_knee,
            p.front_ankle,
            p.support_hip,
            -p.support_knee,
            p.support_ankle,
        ]
    }

    /// The six joints in coordinate order.
    pub const ALL: [FloatingJoint; 6] = [
        FloatingJoint::FrontHip,
        FloatingJoint::FrontKnee,
        FloatingJoint::FrontAnkle,
        FloatingJoint::SupportHip,
        FloatingJoint::SupportKnee,
        FloatingJoint::SupportAnkle,
    ];

    /// Index of the joint's coordinate.
    pub fn coordinate(self) -> usize {
        4 + self as usize
    }

    /// The segment the joint carries (its child).
    pub fn child(self) -> Role {
        match self {
            FloatingJoint::FrontHip => Role::FrontThigh,
            FloatingJoint::FrontKnee => Role::FrontShank,
            FloatingJoint::FrontAnkle => Role::FrontFoot,
            FloatingJoint::SupportHip => Role::SupportThigh,
            FloatingJoint::SupportKnee => Role::SupportShank,
            FloatingJoint::SupportAnkle => Role::SupportFoot,
        }
    }

    /// Report name: `front_hip`, … `support_ankle`.
    pub fn name(self) -> &'static str {
        match self {
            FloatingJoint::FrontHip => "front_hip",
            FloatingJoint::FrontKnee => "front_knee",
            FloatingJoint::FrontAnkle => "front_ankle",
            FloatingJoint::SupportHip => "support_hip",
            FloatingJoint::SupportKnee => "support_knee",
            FloatingJoint::SupportAnkle => "support_ankle",
        }
    }

    /// The joint's anatomical range in its coordinate (child − parent), rad, from the model's
    /// clinical range (the knee's sign is flipped: flexion is negative here).
    pub fn range(self, model: &Model) -> [f64; 2] {
        let l = model.joint_limits;
        let [lo, hi] = match self.child().kind() {
            SegmentKind::Thigh => l.hip_deg,
            SegmentKind::Shank => [-l.knee_deg[1], -l.knee_deg[0]],
            _ => l.ankle_deg,
        };
        [lo.to_radians(), hi.to_radians()]
    }
}

/// The joints between the trunk and a segment, trunk side first.
pub fn path(role: Role) -> &'static [FloatingJoint] {
    use FloatingJoint::*;
    match role {
        Role::Trunk => &[],
        Role::FrontThigh => &[FrontHip],
        Role::FrontShank => &[FrontHip, FrontKnee],
        Role::FrontFoot => &[FrontHip, FrontKnee, FrontAnkle],
        Role::SupportThigh => &[SupportHip],
        Role::SupportShank => &[SupportHip, SupportKnee],
        Role::SupportFoot => &[SupportHip, SupportKnee, SupportAnkle],
    }
}

/// The pose and velocity of the floating body just before the impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingState {
    /// Clinical joint angles; the trunk lean gives the trunk's angle.
    pub posture: Posture,
    /// World position of the trunk COM, m.
    pub trunk_com: Vector2<f64>,
    /// Generalised velocity, world frame ([`Coordinates`] order; m/s, rad/s).
    pub velocity: Coordinates,
}

impl FloatingState {
    /// The state of a support-pinned chain ([`crate::impulse::PinnedChain`], support ball at the
    /// origin) with chain joint rates `chain_velocity` (7 entries, or 8 with the belt's x first;
    /// rad/s, m/s), in the frame of those rates: the ball moves with the belt, the trunk's COM
    /// velocity and the joint rates follow from the chain.
    pub fn pinned(model: &Model, posture: &Posture, chain_velocity: &[f64]) -> Result<Self> {
        let (belt, rates) = match chain_velocity.len() {
            7 => (0.0, chain_velocity),
            8 => (chain_velocity[0], &chain_velocity[1..]),
            n => {
                return Err(Error::Impact {
                    what: "pinned chain velocity".into(),
                    reason: format!("has {n} entries; a support-pinned chain has 7 or 8"),
                });
            }
        };
        let a = posture.segment_angles();
        let points = posture.points(model);
        let trunk_com = points.hip + rotation(a.trunk) * model.inertial(SegmentKind::Trunk).com;
        // Chain joints 0..=3 (ball, ankle, knee, hip) carry the trunk.
        let anchors = [
            points.support_ball,
            points.support_ankle,
            points.support_knee,
            points.hip,
        ];
        let mut velocity = Coordinates::zeros();
        velocity[BELT_X] = belt;
        let mut v = Vector2::new(belt, 0.0);
        for (anchor, rate) in anchors.iter().zip(rates) {
            v += perp(trunk_com - anchor) * *rate;
        }
        velocity[TRUNK_X] = v.x;
        velocity[TRUNK_Y] = v.y;
        velocity[TRUNK_ANGLE] = rates[..4].iter().sum();
        // The support side runs foot → hip in the chain and hip → foot here.
        let joints = [
            rates[4], rates[5], rates[6], -rates[3], -rates[2], -rates[1],
        ];
        velocity.fixed_rows_mut::<6>(4).copy_from_slice(&joints);
        Ok(FloatingState {
            posture: *posture,
            trunk_com,
            velocity,
        })
    }
}

/// One posture of the floating body: segment poses, inertia matrix and its factor.
#[derive(Debug, Clone)]
pub struct FloatingBody {
    /// World angle of each segment, rad, [`Role`] order.
    pub angle: [f64; 7],
    /// World position of each segment's frame origin (its proximal joint), m, [`Role`] order.
    pub origin: [Vector2<f64>; 7],
    /// World position of each segment's COM, m, [`Role`] order.
    pub com: [Vector2<f64>; 7],
    /// Segment masses, kg, and inertias about the COM, kg·m², [`Role`] order.
    pub mass: [f64; 7],
    pub inertia: [f64; 7],
    /// Whether the belt coordinate is a body (an inertial belt).
    pub belted: bool,
    /// Inertia matrix M (kg, kg·m, kg·m²; the belt's mass on an inertial belt, else an inert 1).
    pub mass_matrix: SMatrix<f64, DOF, DOF>,
    /// Cholesky factor of M.
    pub factor: Factor,
}

/// The Cholesky factor L of a [`DOF`] × [`DOF`] positive definite matrix (M = L Lᵀ), on plain
/// arrays: at this size nalgebra's generic factor and solve cost several times more.
#[derive(Debug, Clone)]
pub struct Factor {
    /// L by rows (lower triangle), and 1 / L_ii.
    lower: [[f64; DOF]; DOF],
    inverse_diagonal: [f64; DOF],
}

impl Factor {
    /// The factor of `m`, `None` unless `m` is positive definite.
    pub fn new(m: &SMatrix<f64, DOF, DOF>) -> Option<Factor> {
        let mut l = [[0.0; DOF]; DOF];
        let mut inverse_diagonal = [0.0; DOF];
        for j in 0..DOF {
            let rest = &mut l[j..];
            let row_j = &mut rest[0];
            let d = m[(j, j)] - dot(&row_j[..j], &row_j[..j]);
            if d.is_nan() || d <= 0.0 {
                return None;
            }
            let d = d.sqrt();
            row_j[j] = d;
            inverse_diagonal[j] = 1.0 / d;
            let row_j = *row_j;
            for (i, row_i) in rest.iter_mut().enumerate().skip(1) {
                row_i[j] = (m[(i + j, j)] - dot(&row_i[..j], &row_j[..j])) * inverse_diagonal[j];
            }
        }
        Some(Factor {
            lower: l,
            inverse_diagonal,
        })
    }

    /// x with M x = b.
    pub fn solve(&self, b: &Coordinates) -> Coordinates {
        let mut x = [0.0; DOF];
        x.copy_from_slice(b.as_slice());
        for i in 0..DOF {
            x[i] = (x[i] - dot(&self.lower[i][..i], &x[..i])) * self.inverse_diagonal[i];
        }
        // Lᵀ x = y by columns of Lᵀ, i.e. rows of L.
        for i in (0..DOF).rev() {
            x[i] *= self.inverse_diagonal[i];
            let xi = x[i];
            for (xk, lik) in x[..i].iter_mut().zip(&self.lower[i][..i]) {
                *xk -= lik * xi;
            }
        }
        Coordinates::from_column_slice(&x)
    }
}

impl Factor {
    /// L⁻¹ bᵣ for each of `b`'s rows (all rows at once, interleaved).
    pub fn forward_rows<const R: usize>(
        &self,
        b: &[Coordinates; R],
        used: usize,
    ) -> [Coordinates; R] {
        let mut g = [Coordinates::zeros(); R];
        for i in 0..DOF {
            let row = &self.lower[i][..i];
            for (gr, br) in g[..used].iter_mut().zip(b) {
                let s = br[i] - dot(row, &gr.as_slice()[..i]);
                gr[i] = s * self.inverse_diagonal[i];
            }
        }
        g
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl FloatingBody {
    /// Poses and inertia of `state`'s posture on `surface`.
    pub fn new(model: &Model, state: &FloatingState, surface: Surface) -> Result<FloatingBody> {
        let a = state.posture.segment_angles();
        let angle = [
            a.support_foot,
            a.support_shank,
            a.support_thigh,
            a.trunk,
            a.front_thigh,
            a.front_shank,
            a.front_foot,
        ];
        let inertial = Role::ALL.map(|r| model.inertial(r.kind()));
        let r = angle.map(rotation);
        let mut origin = [Vector2::zeros(); 7];
        let hip = state.trunk_com - r[3] * inertial[3].com;
        origin[3] = hip;
        let (thigh, shank) = (
            Vector2::new(0.0, -model.thigh.length_m),
            Vector2::new(0.0, -model.shank.length_m),
        );
        // Thigh at the hip, shank at the knee, foot at the ankle; support (0..3) and front (4..7).
        for (t, s, f) in [(2, 1, 0), (4, 5, 6)] {
            origin[t] = hip;
            origin[s] = hip + r[t] * thigh;
            origin[f] = origin[s] + r[s] * shank;
        }
        let com = std::array::from_fn(|i| origin[i] + r[i] * inertial[i].com);
        let mut body = FloatingBody {
            angle,
            origin,
            com,
            mass: inertial.map(|i| i.mass),
            inertia: inertial.map(|i| i.inertia),
            belted: matches!(surface, Surface::BeltInertial { .. }),
            mass_matrix: SMatrix::identity(),
            factor: Factor {
                lower: [[0.0; DOF]; DOF],
                inverse_diagonal: [1.0; DOF],
            },
        };
        body.mass_matrix = body.assemble_mass_matrix(surface.belt_mass_kg().unwrap_or(1.0));
        body.factor = Factor::new(&body.mass_matrix).ok_or_else(|| Error::Impact {
            what: "floating body".into(),
            reason: "the inertia matrix is not positive definite".into(),
        })?;
        Ok(body)
    }

    /// World position of a point given in a segment's frame, m.
    pub fn point(&self, role: Role, local: Vector2<f64>) -> Vector2<f64> {
        let i = role as usize;
        self.origin[i] + rotation(self.angle[i]) * local
    }

    /// Jacobian of a world point's world velocity, fixed to segment `role` (2 × [`DOF`]).
    pub fn point_jacobian(&self, role: Role, point: Vector2<f64>) -> SMatrix<f64, 2, DOF> {
        let mut j = SMatrix::<f64, 2, DOF>::zeros();
        j[(0, TRUNK_X)] = 1.0;
        j[(1, TRUNK_Y)] = 1.0;
        j.set_column(TRUNK_ANGLE, &perp(point - self.com[Role::Trunk as usize]));
        for joint in path(role) {
            let pivot = self.origin[joint.child() as usize];
            j.set_column(joint.coordinate(), &perp(point - pivot));
        }
        j
    }

    /// Jacobian of a segment's angular velocity (1 × [`DOF`]).
    pub fn angular_jacobian(role: Role) -> RowSVector<f64, DOF> {
        let mut j = RowSVector::<f64, DOF>::zeros();
        j[TRUNK_ANGLE] = 1.0;
        for joint in path(role) {
            j[joint.coordinate()] = 1.0;
        }
        j
    }

    /// M = Σᵢ mᵢ J_Cᵢᵀ J_Cᵢ + Iᵢ J_ωᵢᵀ J_ωᵢ over each segment's non-zero columns (the trunk's
    /// three and the joints on its path), plus `belt_mass_kg` on the belt coordinate.
    fn assemble_mass_matrix(&self, belt_mass_kg: f64) -> SMatrix<f64, DOF, DOF> {
        let mut m = SMatrix::<f64, DOF, DOF>::zeros();
        let trunk = self.com[Role::Trunk as usize];
        for role in Role::ALL {
            let i = role as usize;
            let c = self.com[i];
            // (column, COM velocity per unit rate, angular velocity per unit rate)
            let mut columns = [(0, Vector2::zeros(), 0.0); 6];
            columns[0] = (TRUNK_X, Vector2::x(), 0.0);
            columns[1] = (TRUNK_Y, Vector2::y(), 0.0);
            columns[2] = (TRUNK_ANGLE, perp(c - trunk), 1.0);
            let joints = path(role);
            for (k, joint) in joints.iter().enumerate() {
                let pivot = self.origin[joint.child() as usize];
                columns[3 + k] = (joint.coordinate(), perp(c - pivot), 1.0);
            }
            let columns = &columns[..3 + joints.len()];
            for &(a, va, wa) in columns {
                for &(b, vb, wb) in columns {
                    m[(a, b)] += self.mass[i] * va.dot(&vb) + self.inertia[i] * wa * wb;
                }
            }
        }
        m[(BELT_X, BELT_X)] = belt_mass_kg;
        m
    }

    /// Linear momentum change of each segment for a velocity jump, N·s, [`Role`] order.
    pub fn momentum_change(&self, jump: &Coordinates) -> [Vector2<f64>; 7] {
        std::array::from_fn(|i| {
            let role = Role::ALL[i];
            self.mass[i] * self.point_jacobian(role, self.com[i]) * jump
        })
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ of body and belt, J.
    pub fn kinetic_energy(&self, velocity: &Coordinates) -> f64 {
        0.5 * velocity.dot(&(self.mass_matrix * velocity))
    }
}
