//! The support-pinned chain (the paper's formulation, the library's) against a floating-base model
//! with a bilateral point constraint at the support ball, built here independently from the public
//! `tree::Tree` API and solved as a KKT system (as Pinocchio's `impulseDynamics` does):
//!
//!   [ M   −J_cᵀ ] [Δq̇]   [J_hᵀ F]
//!   [ J_c   0   ] [ λ ] = [  0   ]
//!
//! Floating tree: massless prismatic x, prismatic y, then the trunk (revolute) as root; both thighs
//! children of the trunk at the hip; shanks; feet. On an inertial belt a belt body (mass m_B,
//! prismatic x) is added and both the support constraint and the heel contact are relative to it.
//!
//! Invariants pinned (all to 1e-10 relative): the heel Delassus matrix restricted to the constraint
//! manifold equals `ImpactSystem::delassus`; each law's external impulse from it; λ equals the
//! chain's `support_contact`; every segment's COM and angular velocity jump; the belt's; the
//! kinetic energy before and after; Newton–Euler internal impulses of the floating tree equal the
//! chain's (with the support leg's signs flipped: the chain runs foot → hip there). Also: the
//! floating tree's point Jacobians match finite differences of its forward kinematics.

use heelstrike::impulse::laws::external_impulse;
use heelstrike::impulse::{ImpactSystem, Law, Role, evaluate_law};
use heelstrike::model::{Model, SegmentKind};
use heelstrike::posture::{Posture, PostureAngle, close_posture};
use heelstrike::scenario::Surface;
use heelstrike::tree::{JointKind, Kinematics, Tree, TreeBody};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use std::path::Path;

fn model() -> Model {
    Model::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("models/so2008.toml"))
        .expect("the so2008 model loads")
}

/// Winter's heel-strike angles (trunk lean, front hip, knee, ankle, support hip, knee, ankle), deg.
const WINTER: [f64; 7] = [0.0, 19.33, 3.97, 0.02, -10.61, 13.86, 7.20];

fn postures(model: &Model) -> Vec<Posture> {
    let offsets: [([f64; 7], PostureAngle); 4] = [
        ([0.0; 7], PostureAngle::TrunkLean),
        (
            [0.0, 8.0, 6.0, -5.0, -4.0, 5.0, 3.0],
            PostureAngle::TrunkLean,
        ),
        (
            [0.0, -6.0, 0.0, 8.0, 5.0, -6.0, -4.0],
            PostureAngle::TrunkLean,
        ),
        (
            [3.0, 10.0, 10.0, 0.0, 0.0, 0.0, 0.0],
            PostureAngle::SupportAnkle,
        ),
    ];
    offsets
        .iter()
        .map(|(o, solve)| {
            let r: [f64; 7] = std::array::from_fn(|i| (WINTER[i] + o[i]).to_radians());
            let p = Posture::from_radians(r);
            close_posture(model, p, Some(*solve)).expect("sample posture closes")
        })
        .collect()
}

const SURFACES: [Surface; 5] = [
    Surface::Ground,
    Surface::BeltKinematic,
    Surface::BeltInertial { mass_kg: 5.0 },
    Surface::BeltInertial { mass_kg: 20.0 },
    Surface::BeltInertial { mass_kg: 200.0 },
];

/// The floating-base model of one posture.
struct Floating {
    tree: Tree,
    q: DVector<f64>,
    k: Kinematics,
    belt: Option<usize>,
    /// Tree index of the massless base bodies (prismatic x, prismatic y).
    base: [usize; 2],
    /// Tree index of each human segment, in `Role` order.
    seg: [usize; 7],
    ball: Vector2<f64>,
    heel: Vector2<f64>,
}

fn body(
    name: &str,
    parent: Option<usize>,
    joint: JointKind,
    parent_anchor: Vector2<f64>,
    inertial: Option<(f64, f64, Vector2<f64>)>,
) -> TreeBody {
    let (mass, inertia, com) = inertial.unwrap_or((0.0, 0.0, Vector2::zeros()));
    TreeBody {
        name: name.into(),
        parent,
        joint,
        parent_anchor,
        child_anchor: Vector2::zeros(),
        mass,
        inertia,
        com,
    }
}

impl Floating {
    fn new(model: &Model, posture: &Posture, surface: Surface) -> Floating {
        let a = posture.segment_angles();
        let hip = posture.points(model).hip;
        let seg_inertial = |kind| {
            let i = model.inertial(kind);
            Some((i.mass, i.inertia, i.com))
        };
        let mut bodies = Vec::new();
        let mut q = Vec::new();
        let belt = match surface {
            Surface::BeltInertial { mass_kg } => {
                bodies.push(body(
                    "belt",
                    None,
                    JointKind::Prismatic(Vector2::x()),
                    Vector2::zeros(),
                    Some((mass_kg, 0.0, Vector2::zeros())),
                ));
                q.push(0.0);
                Some(0)
            }
            _ => None,
        };
        let mut push = |b: TreeBody, value: f64| {
            bodies.push(b);
            q.push(value);
            bodies.len() - 1
        };
        let zero = Vector2::zeros();
        let px = push(
            body(
                "base_x",
                None,
                JointKind::Prismatic(Vector2::x()),
                zero,
                None,
            ),
            hip.x,
        );
        let py = push(
            body(
                "base_y",
                Some(px),
                JointKind::Prismatic(Vector2::y()),
                zero,
                None,
            ),
            hip.y,
        );
        let trunk = push(
            body(
                "trunk",
                Some(py),
                JointKind::Revolute,
                zero,
                seg_inertial(SegmentKind::Trunk),
            ),
            a.trunk,
        );
        let down = |l: f64| Vector2::new(0.0, -l);
        let (lt, ls) = (model.thigh.length_m, model.shank.length_m);
        let mut leg = |thigh: f64, shank: f64, foot: f64| {
            let t = push(
                body(
                    "thigh",
                    Some(trunk),
                    JointKind::Revolute,
                    zero,
                    seg_inertial(SegmentKind::Thigh),
                ),
                thigh - a.trunk,
            );
            let s = push(
                body(
                    "shank",
                    Some(t),
                    JointKind::Revolute,
                    down(lt),
                    seg_inertial(SegmentKind::Shank),
                ),
                shank - thigh,
            );
            let f = push(
                body(
                    "foot",
                    Some(s),
                    JointKind::Revolute,
                    down(ls),
                    seg_inertial(SegmentKind::Foot),
                ),
                foot - shank,
            );
            [t, s, f]
        };
        let [st, ss, sf] = leg(a.support_thigh, a.support_shank, a.support_foot);
        let [ft, fs, ff] = leg(a.front_thigh, a.front_shank, a.front_foot);
        let tree = Tree { bodies };
        let q = DVector::from_vec(q);
        let k = tree.kinematics(&q);
        Floating {
            tree,
            q,
            k,
            belt,
            base: [px, py],
            seg: [sf, ss, st, trunk, ft, fs, ff],
            ball: model.ball_local(),
            heel: model.heel_local(),
        }
    }

    fn body(&self, role: Role) -> usize {
        self.seg[role as usize]
    }

    /// Jacobian of a point of body `i` relative to the surface under it.
    fn relative_jacobian(&self, i: usize, local: Vector2<f64>) -> DMatrix<f64> {
        let mut j = self.tree.point_jacobian(&self.k, i, local);
        if let Some(belt) = self.belt {
            j -= self.tree.point_jacobian(&self.k, belt, Vector2::zeros());
        }
        j
    }

    fn constraint(&self) -> DMatrix<f64> {
        self.relative_jacobian(self.body(Role::SupportFoot), self.ball)
    }

    fn heel_jacobian(&self) -> DMatrix<f64> {
        self.relative_jacobian(self.body(Role::FrontFoot), self.heel)
    }

    /// Solves the KKT system for a heel impulse: (Δq̇, λ).
    fn impact(&self, f: Vector2<f64>) -> (DVector<f64>, Vector2<f64>) {
        let m = self.tree.mass_matrix(&self.k);
        let jc = self.constraint();
        let jh = self.heel_jacobian();
        let n = m.nrows();
        let mut a = DMatrix::zeros(n + 2, n + 2);
        a.view_mut((0, 0), (n, n)).copy_from(&m);
        a.view_mut((0, n), (n, 2)).copy_from(&(-jc.transpose()));
        a.view_mut((n, 0), (2, n)).copy_from(&jc);
        let mut b = DVector::zeros(n + 2);
        b.rows_mut(0, n).copy_from(&(jh.transpose() * f));
        let x = a.lu().solve(&b).expect("KKT system is regular");
        (x.rows(0, n).into_owned(), Vector2::new(x[n], x[n + 1]))
    }

    /// Heel Delassus matrix on the constraint manifold, by the Schur complement:
    /// J_h (M⁻¹ − M⁻¹ J_cᵀ (J_c M⁻¹ J_cᵀ)⁻¹ J_c M⁻¹) J_hᵀ.
    fn delassus(&self) -> Matrix2<f64> {
        let m_inv = self
            .tree
            .mass_matrix(&self.k)
            .try_inverse()
            .expect("M is regular");
        let jc = self.constraint();
        let jh = self.heel_jacobian();
        let kc = &jc * &m_inv * jc.transpose();
        let kc_inv = kc.try_inverse().expect("support constraint has full rank");
        let p = &m_inv - &m_inv * jc.transpose() * kc_inv * &jc * &m_inv;
        let k = &jh * p * jh.transpose();
        Matrix2::new(k[(0, 0)], k[(0, 1)], k[(1, 0)], k[(1, 1)])
    }

    /// Newton–Euler through every floating body's inboard joint (impulse from its parent on it).
    fn through(
        &self,
        dqd: &DVector<f64>,
        f: Vector2<f64>,
        lambda: Vector2<f64>,
    ) -> Vec<Vector2<f64>> {
        let n = self.tree.dof();
        let jumps = self.tree.body_velocities(&self.k, dqd);
        let mut external = vec![Vector2::zeros(); n];
        external[self.body(Role::FrontFoot)] += f;
        external[self.body(Role::SupportFoot)] += lambda;
        if let Some(belt) = self.belt {
            external[belt] -= f + lambda;
        }
        let mut through = vec![Vector2::zeros(); n];
        for i in (0..n).rev() {
            let mut t = self.tree.bodies[i].mass * jumps[i].0 - external[i];
            for (c, child) in self.tree.bodies.iter().enumerate().skip(i + 1) {
                if child.parent == Some(i) {
                    t += through[c];
                }
            }
            through[i] = t;
        }
        through
    }
}

fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale
}

#[test]
fn floating_tree_reproduces_the_posture_and_its_jacobians_are_derivatives() {
    let model = model();
    for posture in postures(&model) {
        for surface in [Surface::Ground, Surface::BeltInertial { mass_kg: 20.0 }] {
            let fl = Floating::new(&model, &posture, surface);
            let pts = posture.points(&model);
            let world = |role, local| fl.tree.point_world(&fl.k, fl.body(role), local);
            let zero = Vector2::zeros();
            let checks = [
                (world(Role::SupportFoot, fl.ball), pts.support_ball),
                (world(Role::FrontFoot, fl.heel), pts.front_heel),
                (world(Role::SupportFoot, zero), pts.support_ankle),
                (world(Role::SupportShank, zero), pts.support_knee),
                (world(Role::FrontShank, zero), pts.front_knee),
                (world(Role::FrontFoot, zero), pts.front_ankle),
                (world(Role::Trunk, zero), pts.hip),
            ];
            for (a, b) in checks {
                assert!((a - b).amax() <= 1e-12, "{a:?} vs {b:?}");
            }
            assert!(pts.support_ball.amax() <= 1e-12 && pts.front_heel.y.abs() <= 1e-9);
            // Jacobians vs central differences of forward kinematics.
            let h = 1e-6;
            for role in Role::ALL {
                let i = fl.body(role);
                let local = fl.tree.bodies[i].com + Vector2::new(0.03, -0.02);
                let jac = fl.tree.point_jacobian(&fl.k, i, local);
                for c in 0..fl.tree.dof() {
                    let mut qp = fl.q.clone();
                    let mut qm = fl.q.clone();
                    qp[c] += h;
                    qm[c] -= h;
                    let p = fl.tree.point_world(&fl.tree.kinematics(&qp), i, local);
                    let m = fl.tree.point_world(&fl.tree.kinematics(&qm), i, local);
                    let fd = (p - m) / (2.0 * h);
                    assert!((fd.x - jac[(0, c)]).abs() <= 1e-8);
                    assert!((fd.y - jac[(1, c)]).abs() <= 1e-8);
                }
            }
        }
    }
}

#[test]
fn pinned_chain_equals_floating_base_kkt() {
    let model = model();
    let cases: [([f64; 2], f64, f64); 5] = [
        ([1.2, -0.15], 0.8, 0.8),
        ([1.2, -0.15], 0.68, 0.2),
        ([0.1, -0.15], 0.5, 1.0),
        ([-0.5, -0.4], 0.0, 0.5),
        ([0.3, -1.0], 1.0, 0.0),
    ];
    let mut worst: f64 = 0.0;
    for posture in postures(&model) {
        for surface in SURFACES {
            let fl = Floating::new(&model, &posture, surface);
            let system = ImpactSystem::new(&model, &posture, surface);
            let chain = &system.chain;

            // Delassus on the constraint manifold, two ways, against the chain's.
            let k_schur = fl.delassus();
            let k_kkt = {
                let jh = fl.heel_jacobian();
                let cx = &jh * fl.impact(Vector2::x()).0;
                let cy = &jh * fl.impact(Vector2::y()).0;
                Matrix2::new(cx[0], cy[0], cx[1], cy[1])
            };
            let k = system.delassus;
            let dk = (k_schur - k).amax().max((k_kkt - k).amax()) / k.amax();
            assert!(
                dk <= 1e-10,
                "{}: Delassus differs by {dk:e}",
                surface.name()
            );
            worst = worst.max(dk);

            // Pre-impact state mapped to floating coordinates: same energy, same heel velocity.
            let chain_tree = &chain.tree;
            let chain_k = &chain.kinematics;
            let to_floating = |qd: &DVector<f64>| {
                let omega = |r: Role| (chain_tree.angular_jacobian(chain.body(r)) * qd)[0];
                let hip =
                    chain_tree.point_jacobian(chain_k, chain.body(Role::Trunk), Vector2::zeros())
                        * qd;
                let mut out = DVector::zeros(fl.tree.dof());
                out[fl.base[0]] = hip[0];
                out[fl.base[1]] = hip[1];
                out[fl.body(Role::Trunk)] = omega(Role::Trunk);
                for (r, parent) in [
                    (Role::SupportThigh, Role::Trunk),
                    (Role::SupportShank, Role::SupportThigh),
                    (Role::SupportFoot, Role::SupportShank),
                    (Role::FrontThigh, Role::Trunk),
                    (Role::FrontShank, Role::FrontThigh),
                    (Role::FrontFoot, Role::FrontShank),
                ] {
                    out[fl.body(r)] = omega(r) - omega(parent);
                }
                if let (Some(b), Some(cb)) = (fl.belt, chain.belt) {
                    out[b] = qd[cb];
                }
                out
            };
            let m_f = fl.tree.mass_matrix(&fl.k);
            let ke = |m: &DMatrix<f64>, qd: &DVector<f64>| 0.5 * qd.dot(&(m * qd));

            for (v, e, mu) in cases {
                let v = Vector2::new(v[0], v[1]);
                let qd_c = system.pre_impact_velocity(v);
                let qd_f = to_floating(&qd_c);
                let ke0 = system.kinetic_energy(&qd_c);
                assert!(close(ke(&m_f, &qd_f), ke0, ke0, 1e-10));
                assert!(
                    ((fl.heel_jacobian() * &qd_f) - DVector::from_column_slice(v.as_slice()))
                        .amax()
                        <= 1e-10
                );
                assert!((fl.constraint() * &qd_f).amax() <= 1e-10);

                for law in Law::ALL {
                    let what = format!("{} {law:?} v {v:?} e {e} mu {mu}", surface.name());
                    let from_kkt = external_impulse(law, &k_kkt, v, e, mu);
                    let out = evaluate_law(&system, law, v, e, mu);
                    let f = out.external.vector;
                    let scale = f.amax();
                    assert_eq!(from_kkt.regime, out.external.regime, "{what}");
                    let df = (from_kkt.vector - f).amax() / scale;
                    assert!(df <= 1e-10, "{what}: external impulse differs by {df:e}");
                    worst = worst.max(df);

                    let (dqd_f, lambda) = fl.impact(f);
                    let dqd_c = &out.velocity_jump;
                    assert!((fl.constraint() * &dqd_f).amax() <= 1e-12 * scale);
                    // Support impulse = the chain's support_contact internal impulse.
                    let dl = (lambda - out.internal[0]).amax() / scale;
                    assert!(dl <= 1e-10, "{what}: λ {lambda:?} vs {:?}", out.internal[0]);
                    worst = worst.max(dl);
                    // Every segment's velocity jump.
                    let jf = fl.tree.body_velocities(&fl.k, &dqd_f);
                    let jc = chain_tree.body_velocities(chain_k, dqd_c);
                    for r in Role::ALL {
                        let (vf, wf) = jf[fl.body(r)];
                        let (vc, wc) = jc[chain.body(r)];
                        let dv = (vf - vc).amax().max((wf - wc).abs()) / scale;
                        assert!(dv <= 1e-10, "{what}: {} jump differs by {dv:e}", r.name());
                        worst = worst.max(dv);
                    }
                    if let (Some(b), Some(cb)) = (fl.belt, chain.belt) {
                        assert!(
                            (dqd_f[b] - dqd_c[cb]).abs() <= 1e-10 * scale,
                            "{what}: belt"
                        );
                    }
                    // Energy after.
                    let ke1 = system.kinetic_energy(&(&qd_c + dqd_c));
                    assert!(
                        close(ke(&m_f, &(&qd_f + &dqd_f)), ke1, ke0, 1e-10),
                        "{what}"
                    );
                    // Newton–Euler in the floating tree against the chain's internal impulses.
                    let through = fl.through(&dqd_f, f, lambda);
                    let b = |r: Role| through[fl.body(r)];
                    let expected = [
                        lambda,
                        -b(Role::SupportFoot),
                        -b(Role::SupportShank),
                        -b(Role::SupportThigh),
                        b(Role::FrontThigh),
                        b(Role::FrontShank),
                        b(Role::FrontFoot),
                    ];
                    for (j, (x, y)) in expected.iter().zip(&out.internal).enumerate() {
                        let d = (x - y).amax() / scale;
                        assert!(d <= 1e-10, "{what}: joint {j} differs by {d:e}");
                        worst = worst.max(d);
                    }
                    // The floating base is free: nothing passes from the massless base joints,
                    // and the frictionless belt rail takes no x impulse.
                    assert!(b(Role::Trunk).amax() <= 1e-10 * scale, "{what}: base");
                    if let Some(belt) = fl.belt {
                        assert!(through[belt].x.abs() <= 1e-10 * scale, "{what}: belt rail");
                    }
                }
            }
        }
    }
    eprintln!("largest relative difference, pinned chain vs floating-base KKT: {worst:.1e}");
}
