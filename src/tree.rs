//! A planar kinematic tree as data, spatial_v2 style: one joint (one DoF) per body, parents before
//! children. Forward kinematics, point Jacobians and the joint-space inertia matrix.
//!
//! Body `i` is attached to its parent (or to the world) by joint `i`, whose coordinate is `q[i]`:
//! - `Revolute`: the body's angle is the parent's angle plus `q[i]` (rad, CCW +), about the anchor;
//! - `Prismatic(axis)`: the body slides by `q[i]` (m) along `axis` (unit, parent frame), no rotation.
//!
//! The joint anchor is `parent_anchor` in the parent frame (world frame for a root) and
//! `child_anchor` in the body's own frame; at `q[i] = 0` for a prismatic joint the two coincide.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

/// The kind of the joint that attaches a body to its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// One rotation about the anchor, rad.
    Revolute,
    /// One translation along a unit axis given in the parent frame, m.
    Prismatic(Vector2<f64>),
}

/// One body of the tree with the joint that attaches it.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeBody {
    /// Name, for reports.
    pub name: String,
    /// Index of the parent body, `None` for a body attached to the world.
    pub parent: Option<usize>,
    /// Joint kind.
    pub joint: JointKind,
    /// Joint anchor in the parent frame (world frame for a root), m.
    pub parent_anchor: Vector2<f64>,
    /// Joint anchor in this body's frame, m.
    pub child_anchor: Vector2<f64>,
    /// Mass, kg (0 allowed for a massless coordinate body).
    pub mass: f64,
    /// Inertia about the COM, kg·m².
    pub inertia: f64,
    /// Centre of mass in this body's frame, m.
    pub com: Vector2<f64>,
}

/// A planar tree: bodies in topological order (every parent index is smaller than its child's).
#[derive(Debug, Clone, PartialEq)]
pub struct Tree {
    pub bodies: Vec<TreeBody>,
}

/// World pose of every body and the world position of every joint anchor, for one `q`.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// Body angle, rad.
    pub angle: Vec<f64>,
    /// Body frame origin in the world, m.
    pub origin: Vec<Vector2<f64>>,
    /// Joint anchor in the world, m.
    pub anchor: Vec<Vector2<f64>>,
    /// For prismatic joints: the joint axis in the world, unit.
    pub axis: Vec<Vector2<f64>>,
}

/// Rotation matrix of a planar angle.
pub fn rotation(angle: f64) -> Matrix2<f64> {
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// The planar cross product of the unit z axis with `r`: ẑ × r = (−r_y, r_x).
pub fn perp(r: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-r.y, r.x)
}

/// The scalar planar cross product a × b.
pub fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl Tree {
    /// Number of degrees of freedom (= number of bodies).
    pub fn dof(&self) -> usize {
        self.bodies.len()
    }

    /// Index of a body by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    /// Ancestors of body `i`, itself included, from `i` towards the root.
    pub fn path_to_root(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        std::iter::successors(Some(i), move |&j| self.bodies[j].parent)
    }

    /// True if body `j` is `i` or one of its ancestors.
    pub fn is_ancestor_or_self(&self, j: usize, i: usize) -> bool {
        self.path_to_root(i).any(|k| k == j)
    }

    /// Forward kinematics for joint coordinates `q`.
    pub fn kinematics(&self, q: &DVector<f64>) -> Kinematics {
        let n = self.dof();
        assert_eq!(
            q.len(),
            n,
            "q has {} entries for a tree of {} DoF",
            q.len(),
            n
        );
        let mut k = Kinematics {
            angle: vec![0.0; n],
            origin: vec![Vector2::zeros(); n],
            anchor: vec![Vector2::zeros(); n],
            axis: vec![Vector2::zeros(); n],
        };
        for (i, body) in self.bodies.iter().enumerate() {
            let (parent_angle, parent_anchor_world) = match body.parent {
                Some(p) => {
                    debug_assert!(p < i, "parents precede children");
                    (
                        k.angle[p],
                        k.origin[p] + rotation(k.angle[p]) * body.parent_anchor,
                    )
                }
                None => (0.0, body.parent_anchor),
            };
            let (angle, anchor) = match body.joint {
                JointKind::Revolute => (parent_angle + q[i], parent_anchor_world),
                JointKind::Prismatic(axis) => {
                    let axis_world = rotation(parent_angle) * axis;
                    k.axis[i] = axis_world;
                    (parent_angle, parent_anchor_world + axis_world * q[i])
                }
            };
            k.angle[i] = angle;
            k.anchor[i] = anchor;
            k.origin[i] = anchor - rotation(angle) * body.child_anchor;
        }
        k
    }

    /// World position of a point given in the frame of body `i`, m.
    pub fn point_world(&self, k: &Kinematics, i: usize, local: Vector2<f64>) -> Vector2<f64> {
        k.origin[i] + rotation(k.angle[i]) * local
    }

    /// Linear velocity Jacobian (2 × dof) of a point given in the frame of body `i`:
    /// ṗ = J q̇, in the world frame.
    pub fn point_jacobian(&self, k: &Kinematics, i: usize, local: Vector2<f64>) -> DMatrix<f64> {
        let p = self.point_world(k, i, local);
        let mut jac = DMatrix::zeros(2, self.dof());
        for j in self.path_to_root(i) {
            let column = match self.bodies[j].joint {
                JointKind::Revolute => perp(p - k.anchor[j]),
                JointKind::Prismatic(_) => k.axis[j],
            };
            jac.fixed_view_mut::<2, 1>(0, j).copy_from(&column);
        }
        jac
    }

    /// Angular velocity Jacobian (1 × dof) of body `i`: ω = J q̇.
    pub fn angular_jacobian(&self, i: usize) -> DMatrix<f64> {
        let mut jac = DMatrix::zeros(1, self.dof());
        for j in self.path_to_root(i) {
            if self.bodies[j].joint == JointKind::Revolute {
                jac[(0, j)] = 1.0;
            }
        }
        jac
    }

    /// Joint-space inertia matrix M(q) = Σᵢ mᵢ Jᵢᵀ Jᵢ + Iᵢ Jωᵢᵀ Jωᵢ (kg, kg·m, kg·m²),
    /// with Jᵢ the Jacobian of body i's COM. Equivalent to CRBA for a tree; the sum form
    /// is also how the engine's matrix is assembled, which makes the two directly comparable.
    pub fn mass_matrix(&self, k: &Kinematics) -> DMatrix<f64> {
        let n = self.dof();
        let mut m = DMatrix::zeros(n, n);
        for (i, body) in self.bodies.iter().enumerate() {
            if body.mass == 0.0 && body.inertia == 0.0 {
                continue;
            }
            let jc = self.point_jacobian(k, i, body.com);
            let jw = self.angular_jacobian(i);
            m += body.mass * jc.transpose() * &jc + body.inertia * jw.transpose() * &jw;
        }
        m
    }

    /// COM velocity (m/s) and angular velocity (rad/s) of every body for joint rates `qd`.
    pub fn body_velocities(&self, k: &Kinematics, qd: &DVector<f64>) -> Vec<(Vector2<f64>, f64)> {
        (0..self.dof())
            .map(|i| {
                let v = self.point_jacobian(k, i, self.bodies[i].com) * qd;
                let w = (self.angular_jacobian(i) * qd)[0];
                (Vector2::new(v[0], v[1]), w)
            })
            .collect()
    }

    /// Kinetic energy ½ q̇ᵀ M q̇, J.
    pub fn kinetic_energy(m: &DMatrix<f64>, qd: &DVector<f64>) -> f64 {
        0.5 * qd.dot(&(m * qd))
    }
}
