//! The impact system of one posture on one surface: inertia matrix, heel Jacobian, Delassus matrix,
//! the map from heel impulse to joint velocity jump (eq 5/19) and the paper's S matrix (eq 22).
//! Everything here depends on the configuration only, not on the contact law.

use super::chain::{PinnedChain, Role};
use super::fast::{ChainSystem, FastSystem};
use crate::model::Model;
use crate::posture::Posture;
use crate::scenario::Surface;
use crate::tree::{Tree, perp};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};

/// Configuration-dependent matrices of a heel strike.
#[derive(Debug, Clone)]
pub struct ImpactSystem {
    /// The support-pinned chain.
    pub chain: PinnedChain,
    /// Joint-space inertia matrix M (n × n).
    pub mass_matrix: DMatrix<f64>,
    /// Jacobian of the heel velocity relative to the surface at the heel (2 × n).
    pub heel_jacobian: DMatrix<f64>,
    /// Jacobian of the heel's world velocity (2 × n); equals `heel_jacobian` without a belt body.
    pub heel_jacobian_world: DMatrix<f64>,
    /// M⁻¹ Jᵀ (n × 2): the joint velocity jump per unit heel impulse, eq (5)/(19).
    pub mobility: DMatrix<f64>,
    /// K = J M⁻¹ Jᵀ (2 × 2, 1/kg): heel relative-velocity change per unit heel impulse;
    /// the denominator of eqs (10) and (12).
    pub delassus: Matrix2<f64>,
    /// COM velocity Jacobian (2 × n) of each human segment, [`Role`] order.
    pub com_jacobian: [DMatrix<f64>; 7],
    /// Angular velocity Jacobian (1 × n) of each human segment, [`Role`] order.
    pub angular_jacobian: [DMatrix<f64>; 7],
    /// The paper's S matrix, eq (22), by joint (`JOINTS` order): internal impulse = S_j · heel impulse.
    pub internal_map: [Matrix2<f64>; 7],
    /// The same system on fixed-size matrices, which [`super::evaluate_law`] and
    /// [`super::analyse`] use.
    pub fast: FastSystem,
}

impl ImpactSystem {
    /// Assembles the system for a closed posture on the fixed-size route ([`FastSystem`]); the
    /// dynamic-size fields are copies of its matrices.
    pub fn new(model: &Model, posture: &Posture, surface: Surface) -> ImpactSystem {
        let fast = FastSystem::new(model, posture, surface);
        let chain = PinnedChain::new(model, posture, surface);
        match &fast {
            FastSystem::Joints(s) => ImpactSystem::copied(chain, s, fast),
            FastSystem::Belted(s) => ImpactSystem::copied(chain, s, fast),
        }
    }

    /// The dynamic-size fields from a fixed-size system.
    fn copied<const N: usize>(
        chain: PinnedChain,
        s: &ChainSystem<N>,
        fast: FastSystem,
    ) -> ImpactSystem {
        let dynamic = |rows, columns, data: &[f64]| DMatrix::from_column_slice(rows, columns, data);
        let com_jacobian = std::array::from_fn(|i| {
            let mut jac = DMatrix::zeros(2, N);
            if N == 8 {
                jac[(0, 0)] = 1.0;
            }
            for j in 0..=i {
                let column = perp(s.com[i] - s.anchor[j]);
                jac.fixed_view_mut::<2, 1>(0, N - 7 + j).copy_from(&column);
            }
            jac
        });
        let angular_jacobian = std::array::from_fn(|i| {
            DMatrix::from_fn(1, N, |_, c| {
                if c + 7 >= N && c + 7 - N <= i {
                    1.0
                } else {
                    0.0
                }
            })
        });
        ImpactSystem {
            chain,
            mass_matrix: dynamic(N, N, s.mass_matrix.as_slice()),
            heel_jacobian: dynamic(2, N, s.heel_jacobian.as_slice()),
            heel_jacobian_world: dynamic(2, N, s.heel_jacobian_world.as_slice()),
            mobility: dynamic(N, 2, s.mobility.as_slice()),
            delassus: s.delassus,
            com_jacobian,
            angular_jacobian,
            internal_map: s.internal_map,
            fast,
        }
    }

    /// Assembles the system on the dynamic-size route through the kinematic tree (the reference
    /// the fixed-size route is tested against); `fast` is still the fixed-size system.
    pub fn reference(model: &Model, posture: &Posture, surface: Surface) -> ImpactSystem {
        let chain = PinnedChain::new(model, posture, surface);
        let tree = &chain.tree;
        let k = &chain.kinematics;
        let mass_matrix = tree.mass_matrix(k);
        let front_foot = chain.body(Role::FrontFoot);
        let heel_jacobian_world = tree.point_jacobian(k, front_foot, chain.heel_local);
        let mut heel_jacobian = heel_jacobian_world.clone();
        if let Some(belt) = chain.belt {
            // The belt surface under the heel moves with the belt coordinate along x.
            heel_jacobian[(0, belt)] -= 1.0;
        }
        let cholesky = mass_matrix
            .clone()
            .cholesky()
            .expect("the inertia matrix of a body with positive masses is positive definite");
        let mobility = cholesky.solve(&heel_jacobian.transpose());
        let delassus_dyn = &heel_jacobian * &mobility;
        let delassus = Matrix2::new(
            delassus_dyn[(0, 0)],
            delassus_dyn[(0, 1)],
            delassus_dyn[(1, 0)],
            delassus_dyn[(1, 1)],
        );
        let com_jacobian = Role::ALL.map(|r| {
            let i = chain.body(r);
            tree.point_jacobian(k, i, tree.bodies[i].com)
        });
        let angular_jacobian = Role::ALL.map(|r| tree.angular_jacobian(chain.body(r)));
        let internal_map = paper_internal_map(tree, &chain, &com_jacobian, &mobility);
        ImpactSystem {
            chain,
            mass_matrix,
            heel_jacobian,
            heel_jacobian_world,
            mobility,
            delassus,
            com_jacobian,
            angular_jacobian,
            internal_map,
            fast: FastSystem::new(model, posture, surface),
        }
    }

    /// Number of joint coordinates.
    pub fn dof(&self) -> usize {
        self.mass_matrix.nrows()
    }

    /// Joint velocity jump for a heel impulse, eq (5): Δq̇ = M⁻¹ Jᵀ F̃.
    pub fn velocity_jump(&self, heel_impulse: Vector2<f64>) -> DVector<f64> {
        &self.mobility * heel_impulse
    }

    /// The minimum-kinetic-energy joint velocity, in the surface's frame, whose heel velocity
    /// relative to the surface is `v_rel` with the support ball at rest on it and (on an inertial
    /// belt) the belt at its set speed: q̇ = M_h⁻¹ J_hᵀ (J_h M_h⁻¹ J_hᵀ)⁻¹ v_rel over the human
    /// coordinates.
    pub fn pre_impact_velocity(&self, v_rel: Vector2<f64>) -> DVector<f64> {
        self.fast.pre_impact_velocity(v_rel)
    }

    /// [`ImpactSystem::pre_impact_velocity`] on the dynamic-size matrices (the reference route).
    pub fn pre_impact_velocity_reference(&self, v_rel: Vector2<f64>) -> DVector<f64> {
        let n = self.dof();
        let human: Vec<usize> = (0..n).filter(|&i| Some(i) != self.chain.belt).collect();
        let m_h = self.mass_matrix.select_rows(&human).select_columns(&human);
        let j_h = self.heel_jacobian.select_columns(&human);
        let b = DVector::from_column_slice(v_rel.as_slice());
        let qd_h = min_energy_velocity(m_h, &j_h, &b)
            .expect("a positive definite inertia matrix and a full-rank heel Jacobian");
        let mut qd = DVector::zeros(n);
        for (slot, &i) in human.iter().enumerate() {
            qd[i] = qd_h[slot];
        }
        qd
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ of body and belt, J.
    pub fn kinetic_energy(&self, qd: &DVector<f64>) -> f64 {
        Tree::kinetic_energy(&self.mass_matrix, qd)
    }
}

/// Why [`min_energy_velocity`] has no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MinEnergyFailure {
    /// The inertia matrix is not positive definite.
    NotPositiveDefinite,
    /// The constraints are not independent (A M⁻¹ Aᵀ is singular).
    Singular,
}

/// The minimum-kinetic-energy velocity meeting the constraints A q̇ = b:
/// q̇ = M⁻¹Aᵀ(AM⁻¹Aᵀ)⁻¹b, with `mass` M (n × n) and `a` A (k × n). The closed form's pre-impact
/// velocity and the engine's (`crosscheck::initial`) are this one.
pub fn min_energy_velocity(
    mass: DMatrix<f64>,
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> Result<DVector<f64>, MinEnergyFailure> {
    let minv_at = mass
        .cholesky()
        .ok_or(MinEnergyFailure::NotPositiveDefinite)?
        .solve(&a.transpose());
    let lambda = (a * &minv_at)
        .lu()
        .solve(b)
        .ok_or(MinEnergyFailure::Singular)?;
    Ok(minv_at * lambda)
}

/// The paper's route to the internal impulses, eqs (14)–(22) extended to a tree: the translational
/// impulse–momentum equation of every human segment i,
///   mᵢ Δvᵢ = F̃ᵢ − Σ_{c child of i} F̃_c + [i = front foot] F̃_ext,
/// stacked as D F̃_ext = A F̃_int + B F̃_ext with Dᵢ = mᵢ J_Cᵢ M⁻¹ Jᵀ (eq 20), so S = A⁻¹ (D − B).
/// Here F̃ᵢ is the impulse the inner segment exerts on segment i through its inboard joint.
fn paper_internal_map(
    tree: &Tree,
    chain: &PinnedChain,
    com_jacobian: &[DMatrix<f64>; 7],
    mobility: &DMatrix<f64>,
) -> [Matrix2<f64>; 7] {
    let n = Role::ALL.len();
    let mut a = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let mut d_minus_b = DMatrix::<f64>::zeros(2 * n, 2);
    let slot_of = |body: usize| Role::ALL.iter().position(|&r| chain.body(r) == body);
    for (i, role) in Role::ALL.into_iter().enumerate() {
        let body = chain.body(role);
        a.fixed_view_mut::<2, 2>(2 * i, 2 * i)
            .copy_from(&Matrix2::identity());
        for (c, child) in tree.bodies.iter().enumerate() {
            if child.parent == Some(body)
                && let Some(j) = slot_of(c)
            {
                a.fixed_view_mut::<2, 2>(2 * i, 2 * j)
                    .copy_from(&(-Matrix2::identity()));
            }
        }
        let d = tree.bodies[body].mass * &com_jacobian[i] * mobility;
        d_minus_b.view_mut((2 * i, 0), (2, 2)).copy_from(&d);
        if role == Role::FrontFoot {
            let mut block = d_minus_b.view_mut((2 * i, 0), (2, 2));
            block -= DMatrix::<f64>::identity(2, 2);
        }
    }
    let s = a
        .lu()
        .solve(&d_minus_b)
        .expect("the incidence matrix of a tree is invertible");
    std::array::from_fn(|j| {
        Matrix2::new(
            s[(2 * j, 0)],
            s[(2 * j, 1)],
            s[(2 * j + 1, 0)],
            s[(2 * j + 1, 1)],
        )
    })
}
