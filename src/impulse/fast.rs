//! The closed form on stack-allocated, fixed-size matrices: the production path.
//!
//! Why fixed-size nalgebra matrices rather than an O(n) recursive (articulated-body) formulation:
//! the body is always the same serial chain of seven revolute joints, with one prismatic belt
//! coordinate in front of it on an inertial belt, so the sizes are known (7 or 8 DoF) and every
//! matrix fits on the stack. At n = 8 a dense Cholesky is about n³/6 ≈ 85 flops, less than the
//! bookkeeping of a recursive pass, and the dense route keeps the reference's algebra
//! (M, J, K = J M⁻¹ Jᵀ, S) term for term, so the two routes agree to rounding and can be compared
//! entry by entry. The one recursion kept is the composite-inertia (CRBA) form of M, which a
//! serial chain makes O(n²) instead of the reference's O(n³) sum of Jᵀ m J over bodies.
//!
//! [`ChainSystem`] holds one posture's matrices for `N` coordinates (7: ground or driven belt;
//! 8: inertial belt, coordinate 0 the belt's x); [`FastSystem`] picks the size from the surface.
//! The dynamic-size route ([`ImpactSystem::reference`](super::ImpactSystem::reference) with
//! [`evaluate_law_reference`](super::analysis::evaluate_law_reference)) stays as the reference.

use super::chain::{Role, links};
use super::internal::{Accumulation, outboard_impulses};
use super::laws::{ExternalImpulse, Law, external_impulse};
use super::measure::{joint_measure, stack_measure};
use crate::model::Model;
use crate::posture::Posture;
use crate::scenario::Surface;
use crate::tree::{cross, perp, rotation};
use nalgebra::{DVector, Matrix2, SMatrix, SVector, Vector2};

/// Configuration-dependent matrices of a heel strike for a chain of `N` coordinates
/// (7 human joints, preceded by the belt's x on an inertial belt when `N` = 8).
#[derive(Debug, Clone, Copy)]
pub struct ChainSystem<const N: usize> {
    /// Joint coordinates (rad; the belt's in m, always 0).
    pub q: SVector<f64, N>,
    /// World angle of each segment, rad, [`Role`] order.
    pub angle: [f64; 7],
    /// World position of each segment's inboard joint, m, [`Role`] order.
    pub anchor: [Vector2<f64>; 7],
    /// World position of each segment's COM, m, [`Role`] order.
    pub com: [Vector2<f64>; 7],
    /// World position of the front heel, m.
    pub heel: Vector2<f64>,
    /// Segment masses, kg, and inertias about the COM, kg·m², [`Role`] order.
    pub mass: [f64; 7],
    pub inertia: [f64; 7],
    /// Joint-space inertia matrix M (kg, kg·m, kg·m²).
    pub mass_matrix: SMatrix<f64, N, N>,
    /// Jacobian of the heel velocity relative to the surface.
    pub heel_jacobian: SMatrix<f64, 2, N>,
    /// Jacobian of the heel's world velocity.
    pub heel_jacobian_world: SMatrix<f64, 2, N>,
    /// M⁻¹ Jᵀ: joint velocity jump per unit heel impulse, eq (5)/(19).
    pub mobility: SMatrix<f64, N, 2>,
    /// K = J M⁻¹ Jᵀ, 1/kg.
    pub delassus: Matrix2<f64>,
    /// The S matrix of eq (22) by joint (`JOINTS` order), dimensionless.
    pub internal_map: [Matrix2<f64>; 7],
}

/// One law's results on a [`ChainSystem`], no allocation.
#[derive(Debug, Clone, Copy)]
pub struct ChainOutcome<const N: usize> {
    /// The external heel impulse and its regime, N·s.
    pub external: ExternalImpulse,
    /// Joint velocity jump, eq (5) (rad/s; m/s for the belt).
    pub velocity_jump: SVector<f64, N>,
    /// Internal impulses by the S matrix, `JOINTS` order, N·s.
    pub internal: [Vector2<f64>; 7],
}

/// One law's impulses at a strike by both internal routes, independent of the chain's size.
#[derive(Debug, Clone, Copy)]
pub struct LawRoutes {
    /// The external heel impulse and its regime, N·s.
    pub external: ExternalImpulse,
    /// Internal impulses by the S matrix (eq 22), `JOINTS` order, N·s.
    pub internal: [Vector2<f64>; 7],
    /// Internal impulses by impulsive Newton–Euler, `JOINTS` order, N·s.
    pub internal_newton_euler: [Vector2<f64>; 7],
}

/// [`LawRoutes`] with the kinetic energies before and after the impact (surface frame, J).
#[derive(Debug, Clone, Copy)]
pub struct StrikeLaw {
    pub routes: LawRoutes,
    pub kinetic_energy_before: f64,
    pub kinetic_energy_after: f64,
}

/// The impulse measure of eq (25): by joint (`JOINTS` order) and for the stack, dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasureSet {
    pub joints: [f64; 7],
    pub stack: f64,
}

impl MeasureSet {
    /// The measures of an S matrix stack.
    pub fn of(internal_map: &[Matrix2<f64>; 7]) -> MeasureSet {
        MeasureSet {
            joints: internal_map.map(|s| joint_measure(&s)),
            stack: stack_measure(internal_map),
        }
    }
}

/// Segment geometry in the world: angle, inboard joint, COM, and the front heel.
struct Geometry {
    q: [f64; 7],
    angle: [f64; 7],
    anchor: [Vector2<f64>; 7],
    com: [Vector2<f64>; 7],
    heel: Vector2<f64>,
    mass: [f64; 7],
    inertia: [f64; 7],
}

/// Forward kinematics of the support-pinned chain, the support ball at the origin (the belt, if
/// any, at its coordinate 0), in the tree's order of operations.
fn geometry(model: &Model, posture: &Posture) -> Geometry {
    let links = links(model, posture);
    let mut g = Geometry {
        q: [0.0; 7],
        angle: [0.0; 7],
        anchor: [Vector2::zeros(); 7],
        com: [Vector2::zeros(); 7],
        heel: Vector2::zeros(),
        mass: [0.0; 7],
        inertia: [0.0; 7],
    };
    let mut parent_angle = 0.0;
    let mut parent_origin = Vector2::zeros();
    let mut parent_rotation = Matrix2::identity();
    for (k, link) in links.iter().enumerate() {
        let inertial = model.inertial(link.role.kind());
        let anchor = parent_origin + parent_rotation * link.parent_anchor;
        let angle = parent_angle + link.angle;
        let r = rotation(angle);
        let origin = anchor - r * link.child_anchor;
        g.q[k] = link.angle;
        g.angle[k] = angle;
        g.anchor[k] = anchor;
        g.com[k] = origin + r * inertial.com;
        g.mass[k] = inertial.mass;
        g.inertia[k] = inertial.inertia;
        if link.role == Role::FrontFoot {
            g.heel = origin + r * model.heel_local();
        }
        (parent_angle, parent_origin, parent_rotation) = (angle, origin, r);
    }
    g
}

impl<const N: usize> ChainSystem<N> {
    /// Index of the first human coordinate (1 with a belt coordinate, else 0).
    const HUMAN: usize = N - 7;

    /// Assembles the system for a closed posture; `belt_mass_kg` is the belt body's mass when
    /// `N` = 8 (ignored when `N` = 7).
    pub fn new(model: &Model, posture: &Posture, belt_mass_kg: f64) -> ChainSystem<N> {
        assert!(
            N == 7 || N == 8,
            "a heel-strike chain has 7 or 8 coordinates"
        );
        let g = geometry(model, posture);
        let h = Self::HUMAN;
        let mut q = SVector::<f64, N>::zeros();
        q.fixed_rows_mut::<7>(h).copy_from_slice(&g.q);
        let mass_matrix = composite_mass_matrix::<N>(&g, belt_mass_kg);
        let mut heel_jacobian_world = SMatrix::<f64, 2, N>::zeros();
        for j in 0..7 {
            let column = perp(g.heel - g.anchor[j]);
            heel_jacobian_world
                .fixed_view_mut::<2, 1>(0, h + j)
                .copy_from(&column);
        }
        let mut heel_jacobian = heel_jacobian_world;
        if h == 1 {
            // The belt carries the heel along x, and the surface under it as much.
            heel_jacobian_world[(0, 0)] = 1.0;
            heel_jacobian[(0, 0)] = 0.0;
        }
        let mobility = mass_matrix
            .cholesky()
            .expect("the inertia matrix of a body with positive masses is positive definite")
            .solve(&heel_jacobian.transpose());
        let delassus = heel_jacobian * mobility;
        let mut system = ChainSystem {
            q,
            angle: g.angle,
            anchor: g.anchor,
            com: g.com,
            heel: g.heel,
            mass: g.mass,
            inertia: g.inertia,
            mass_matrix,
            heel_jacobian,
            heel_jacobian_world,
            mobility,
            delassus,
            internal_map: [Matrix2::zeros(); 7],
        };
        system.internal_map = system.paper_internal_map();
        system
    }

    /// Velocity of segment `i`'s COM for joint rates `x` (each column of `x` one set of rates):
    /// J_Cᵢ x, m/s per column.
    pub fn com_rate<const C: usize>(&self, i: usize, x: &SMatrix<f64, N, C>) -> SMatrix<f64, 2, C> {
        let h = Self::HUMAN;
        let mut v = SMatrix::<f64, 2, C>::zeros();
        if h == 1 {
            v.row_mut(0).copy_from(&x.row(0));
        }
        let c = self.com[i];
        for j in 0..=i {
            let arm = perp(c - self.anchor[j]);
            v += arm * x.row(h + j);
        }
        v
    }

    /// Eqs (14)–(22) on the serial chain: segment i's translational impulse–momentum balance
    /// mᵢ Δvᵢ = F̃ᵢ − F̃ᵢ₊₁ (+ F̃_ext on the front foot), Δvᵢ = J_Cᵢ M⁻¹ Jᵀ F̃_ext, solved from the
    /// front foot inwards: Sᵢ = Dᵢ + Sᵢ₊₁, S₆ = D₆ − I, Dᵢ = mᵢ J_Cᵢ M⁻¹ Jᵀ.
    fn paper_internal_map(&self) -> [Matrix2<f64>; 7] {
        let mut s = [Matrix2::zeros(); 7];
        let mut outer = -Matrix2::identity();
        for i in (0..7).rev() {
            outer += self.mass[i] * self.com_rate(i, &self.mobility);
            s[i] = outer;
        }
        s
    }

    /// Joint velocity jump for a heel impulse, eq (5): Δq̇ = M⁻¹ Jᵀ F̃.
    pub fn velocity_jump(&self, heel_impulse: Vector2<f64>) -> SVector<f64, N> {
        self.mobility * heel_impulse
    }

    /// One law's external impulse, velocity jump and S-route internal impulses.
    pub fn evaluate(&self, law: Law, v_rel: Vector2<f64>, e: f64, mu: f64) -> ChainOutcome<N> {
        let external = external_impulse(law, &self.delassus, v_rel, e, mu);
        ChainOutcome {
            external,
            velocity_jump: self.velocity_jump(external.vector),
            internal: self.internal_map.map(|s| s * external.vector),
        }
    }

    /// Internal impulses by impulsive Newton–Euler from a velocity jump and the heel impulse,
    /// `JOINTS` order, N·s (the route of [`super::internal::newton_euler_internal`]).
    pub fn newton_euler(
        &self,
        dqd: &SVector<f64, N>,
        heel_impulse: Vector2<f64>,
    ) -> [Vector2<f64>; 7] {
        let change = std::array::from_fn(|i| self.mass[i] * self.com_rate(i, dqd));
        outboard_impulses(&change, heel_impulse, Accumulation::Inwards)
    }

    /// Angular impulse–momentum residual of each segment about its COM, N·m·s (the quantity of
    /// [`super::internal::moment_residuals`]).
    pub fn moment_residuals(
        &self,
        dqd: &SVector<f64, N>,
        heel_impulse: Vector2<f64>,
        internal: &[Vector2<f64>; 7],
    ) -> [f64; 7] {
        let h = Self::HUMAN;
        let mut omega = 0.0;
        std::array::from_fn(|i| {
            omega += dqd[h + i];
            let c = self.com[i];
            let mut moment = cross(self.anchor[i] - c, internal[i]);
            if i < 6 {
                moment -= cross(self.anchor[i + 1] - c, internal[i + 1]);
            } else {
                moment += cross(self.heel - c, heel_impulse);
            }
            self.inertia[i] * omega - moment
        })
    }

    /// The analysis's self-checks of one law: eq (4)'s residual max |M Δq̇ − Jᵀ F̃| / max |Jᵀ F̃|,
    /// the S route against Newton–Euler max |ΔF̃_int| / max |F̃_ext|, and the largest angular
    /// impulse–momentum residual, N·m·s.
    pub fn self_checks(&self, out: &ChainOutcome<N>) -> [f64; 3] {
        let f = out.external.vector;
        let jt_f = self.heel_jacobian.transpose() * f;
        let residual = self.mass_matrix * out.velocity_jump - jt_f;
        let momentum = residual.amax() / jt_f.amax().max(f64::MIN_POSITIVE);
        let ne = self.newton_euler(&out.velocity_jump, f);
        let scale = f.amax().max(f64::MIN_POSITIVE);
        let routes = out
            .internal
            .iter()
            .zip(&ne)
            .fold(0.0_f64, |w, (a, b)| w.max((a - b).amax() / scale));
        let moment = self
            .moment_residuals(&out.velocity_jump, f, &out.internal)
            .iter()
            .fold(0.0_f64, |w, r| w.max(r.abs()));
        [momentum, routes, moment]
    }

    /// The minimum-kinetic-energy pre-impact joint velocity with heel velocity `v_rel` relative to
    /// the surface, the support ball at rest and the belt at its set speed (surface frame), as
    /// [`super::ImpactSystem::pre_impact_velocity`].
    pub fn pre_impact_velocity(&self, v_rel: Vector2<f64>) -> SVector<f64, N> {
        let h = Self::HUMAN;
        let m_h = self.mass_matrix.fixed_view::<7, 7>(h, h).into_owned();
        let j_h = self.heel_jacobian.fixed_view::<2, 7>(0, h).into_owned();
        let minv_jt = m_h
            .cholesky()
            .expect("the human inertia matrix is positive definite")
            .solve(&j_h.transpose());
        let lambda = (j_h * minv_jt)
            .lu()
            .solve(&v_rel)
            .expect("a full-rank heel Jacobian");
        let mut qd = SVector::<f64, N>::zeros();
        qd.fixed_rows_mut::<7>(h).copy_from(&(minv_jt * lambda));
        qd
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ of body and belt, J.
    pub fn kinetic_energy(&self, qd: &SVector<f64, N>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix * qd))
    }

    /// One law with both internal routes, and its velocity jump.
    pub fn law_routes(
        &self,
        law: Law,
        v_rel: Vector2<f64>,
        e: f64,
        mu: f64,
    ) -> (LawRoutes, SVector<f64, N>) {
        let out = self.evaluate(law, v_rel, e, mu);
        let routes = LawRoutes {
            external: out.external,
            internal: out.internal,
            internal_newton_euler: self.newton_euler(&out.velocity_jump, out.external.vector),
        };
        (routes, out.velocity_jump)
    }

    /// One law with both internal routes and the energies, `qd_before` the pre-impact velocity.
    pub fn strike_law(
        &self,
        law: Law,
        v_rel: Vector2<f64>,
        e: f64,
        mu: f64,
        qd_before: &SVector<f64, N>,
    ) -> StrikeLaw {
        let (routes, dqd) = self.law_routes(law, v_rel, e, mu);
        StrikeLaw {
            routes,
            kinetic_energy_before: self.kinetic_energy(qd_before),
            kinetic_energy_after: self.kinetic_energy(&(qd_before + dqd)),
        }
    }
}

/// M by composite inertias about each joint (CRBA on a serial chain): for human joints j ≤ l,
/// M_jl = Σ_{i≥l} Iᵢ + mᵢ |cᵢ − a_l|² + (a_l − a_j) · Σ_{i≥l} mᵢ (cᵢ − a_l); the belt's row is
/// its mass plus the body's, and −Σ_{i≥l} mᵢ (cᵢ − a_l)_y against joint l.
fn composite_mass_matrix<const N: usize>(g: &Geometry, belt_mass_kg: f64) -> SMatrix<f64, N, N> {
    let h = N - 7;
    let mut m = SMatrix::<f64, N, N>::zeros();
    for l in 0..7 {
        let a = g.anchor[l];
        let mut first = Vector2::zeros();
        let mut second = 0.0;
        for i in l..7 {
            let r = g.com[i] - a;
            first += g.mass[i] * r;
            second += g.inertia[i] + g.mass[i] * r.norm_squared();
        }
        m[(h + l, h + l)] = second;
        for j in 0..l {
            let value = second + (a - g.anchor[j]).dot(&first);
            m[(h + j, h + l)] = value;
            m[(h + l, h + j)] = value;
        }
        if h == 1 {
            m[(0, 1 + l)] = -first.y;
            m[(1 + l, 0)] = -first.y;
        }
    }
    if h == 1 {
        m[(0, 0)] = belt_mass_kg + g.mass.iter().sum::<f64>();
    }
    m
}

/// The fast system of one posture on one surface, its size chosen by the surface.
#[derive(Debug, Clone, Copy)]
pub enum FastSystem {
    /// Ground or driven belt: the seven human joints.
    Joints(ChainSystem<7>),
    /// Inertial belt: the belt's x, then the seven joints.
    Belted(ChainSystem<8>),
}

/// Calls the same expression on either size of [`FastSystem`].
macro_rules! on_chain {
    ($fast:expr, $s:ident => $body:expr) => {
        match $fast {
            FastSystem::Joints($s) => $body,
            FastSystem::Belted($s) => $body,
        }
    };
}

impl FastSystem {
    /// Assembles the system for a closed posture on `surface`.
    pub fn new(model: &Model, posture: &Posture, surface: Surface) -> FastSystem {
        match surface {
            Surface::BeltInertial { mass_kg } => {
                FastSystem::Belted(ChainSystem::new(model, posture, mass_kg))
            }
            Surface::Ground | Surface::BeltKinematic => {
                FastSystem::Joints(ChainSystem::new(model, posture, 0.0))
            }
        }
    }

    /// Number of joint coordinates.
    pub fn dof(&self) -> usize {
        on_chain!(self, _s => _s.q.len())
    }

    /// K = J M⁻¹ Jᵀ, 1/kg.
    pub fn delassus(&self) -> Matrix2<f64> {
        on_chain!(self, s => s.delassus)
    }

    /// The S matrix of eq (22) by joint (`JOINTS` order).
    pub fn internal_map(&self) -> &[Matrix2<f64>; 7] {
        on_chain!(self, s => &s.internal_map)
    }

    /// The impulse measures of eq (25).
    pub fn measures(&self) -> MeasureSet {
        MeasureSet::of(self.internal_map())
    }

    /// One law: external impulse and regime, and the internal impulses by both routes.
    pub fn law_routes(&self, law: Law, v_rel: Vector2<f64>, e: f64, mu: f64) -> LawRoutes {
        on_chain!(self, s => s.law_routes(law, v_rel, e, mu).0)
    }

    /// One law's [`LawRoutes`] and energies (pre-impact velocity of
    /// [`ChainSystem::pre_impact_velocity`]).
    pub fn strike_law(&self, law: Law, v_rel: Vector2<f64>, e: f64, mu: f64) -> StrikeLaw {
        on_chain!(self, s => s.strike_law(law, v_rel, e, mu, &s.pre_impact_velocity(v_rel)))
    }

    /// Every law of [`Law::ALL`], the pre-impact velocity computed once.
    pub fn strike_all_laws(&self, v_rel: Vector2<f64>, e: f64, mu: f64) -> [StrikeLaw; 5] {
        on_chain!(self, s => {
            let qd = s.pre_impact_velocity(v_rel);
            Law::ALL.map(|law| s.strike_law(law, v_rel, e, mu, &qd))
        })
    }

    /// One law's external impulse and S-route internal impulses (`JOINTS` order), N·s; no
    /// allocation (what a search over postures evaluates).
    pub fn impulses(
        &self,
        law: Law,
        v_rel: Vector2<f64>,
        e: f64,
        mu: f64,
    ) -> (ExternalImpulse, [Vector2<f64>; 7]) {
        on_chain!(self, s => {
            let out = s.evaluate(law, v_rel, e, mu);
            (out.external, out.internal)
        })
    }

    /// One law's external impulse, velocity jump (as a dynamic vector) and S-route internal
    /// impulses.
    pub fn evaluate(
        &self,
        law: Law,
        v_rel: Vector2<f64>,
        e: f64,
        mu: f64,
    ) -> (ExternalImpulse, DVector<f64>, [Vector2<f64>; 7]) {
        on_chain!(self, s => {
            let out = s.evaluate(law, v_rel, e, mu);
            let dqd = DVector::from_column_slice(out.velocity_jump.as_slice());
            (out.external, dqd, out.internal)
        })
    }

    /// [`ChainSystem::self_checks`] of one law's outcome (`velocity_jump` of this system's size).
    pub fn self_checks(
        &self,
        external: ExternalImpulse,
        velocity_jump: &DVector<f64>,
        internal: [Vector2<f64>; 7],
    ) -> [f64; 3] {
        on_chain!(self, s => s.self_checks(&ChainOutcome {
            external,
            velocity_jump: SVector::from_column_slice(velocity_jump.as_slice()),
            internal,
        }))
    }

    /// Pre-impact joint velocity, surface frame, as a dynamic vector.
    pub fn pre_impact_velocity(&self, v_rel: Vector2<f64>) -> DVector<f64> {
        on_chain!(self, s => DVector::from_column_slice(s.pre_impact_velocity(v_rel).as_slice()))
    }
}
