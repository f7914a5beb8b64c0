//! The full closed-form analysis of one heel strike: every requested law's external impulse, the
//! internal impulses two ways, energies, measures, ellipsoids and self-checks. Serialises to the
//! JSON that `heelstrike impulse --json` writes.

use super::chain::{JOINTS, Role};
use super::laws::{ExternalImpulse, Law, Regime, external_impulse};
use super::measure::{heel_ellipsoid, joint_measure, stack_measure};
use super::site::Site;
use super::system::ImpactSystem;
use crate::posture::{PostureAngle, Side};
use crate::scenario::{Scenario, Surface};
use nalgebra::{DVector, Vector2};
use serde::Serialize;
use std::collections::BTreeMap;

/// Number of boundary points per belted ellipsoid.
pub const ELLIPSOID_SAMPLES: usize = 72;

/// A 2-vector as written to JSON, world frame.
pub type Xy = [f64; 2];

fn xy(v: Vector2<f64>) -> Xy {
    [v.x, v.y]
}

/// External heel impulse of one law.
#[derive(Debug, Clone, Serialize)]
pub struct External {
    /// Normal component (along +y, on the body), N·s.
    #[serde(rename = "normal_n_s")]
    pub normal: f64,
    /// Tangential component (along +x, on the body), N·s.
    #[serde(rename = "tangential_n_s")]
    pub tangential: f64,
    /// The impulse vector on the body, N·s.
    #[serde(rename = "vector_n_s")]
    pub vector: Xy,
    /// Eq (13), N·s.
    #[serde(rename = "magnitude_n_s")]
    pub magnitude: f64,
}

/// An internal impulse at one joint: what the inner segment exerts on the outer one.
#[derive(Debug, Clone, Serialize)]
pub struct Internal {
    /// N·s, world frame.
    #[serde(rename = "vector_n_s")]
    pub vector: Xy,
    /// N·s.
    #[serde(rename = "magnitude_n_s")]
    pub magnitude: f64,
}

/// Everything one law predicts.
#[derive(Debug, Clone, Serialize)]
pub struct LawResult {
    pub external: External,
    /// Stick or slide for the friction laws.
    pub regime: Regime,
    /// By joint name (`support_contact` … `front_ankle`), from the S matrix (eq 22).
    pub internal: BTreeMap<String, Internal>,
    /// Heel velocity just after impact, world frame, m/s.
    #[serde(rename = "heel_velocity_after_m_per_s")]
    pub heel_velocity_after: Xy,
    /// Heel velocity relative to the surface just after impact, m/s.
    #[serde(rename = "heel_velocity_after_relative_m_per_s")]
    pub heel_velocity_after_relative: Xy,
    /// Kinetic energy of body (and belt) in the frame of the surface's pre-impact velocity, J.
    #[serde(rename = "kinetic_energy_before_j")]
    pub kinetic_energy_before: f64,
    #[serde(rename = "kinetic_energy_after_j")]
    pub kinetic_energy_after: f64,
    /// Joint velocity jump, eq (5), chain coordinates (rad/s; m/s for the belt).
    pub velocity_jump: Vec<f64>,
}

/// One segment of the posture.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentReport {
    /// Role name (`support_foot` …) and anatomical name (`foot_l` …).
    pub name: String,
    pub anatomical: String,
    pub mass_kg: f64,
    pub inertia_kg_m2: f64,
    /// COM in the world, m.
    #[serde(rename = "com_m")]
    pub com: Xy,
    /// Segment angle, degrees CCW from upright.
    pub angle_deg: f64,
}

/// Self-checks of the analysis, largest over all laws.
#[derive(Debug, Clone, Serialize)]
pub struct Checks {
    /// max |M Δq̇ − Jᵀ F̃| / max |Jᵀ F̃| (eq 4 residual).
    #[serde(rename = "momentum_residual_fraction")]
    pub momentum_residual: f64,
    /// max |F̃_int(S) − F̃_int(Newton–Euler)| / max |F̃_ext|.
    #[serde(rename = "internal_routes_difference_fraction")]
    pub internal_routes_difference: f64,
    /// max |angular impulse–momentum residual| over segments, N·m·s (zero moment at free joints).
    #[serde(rename = "joint_moment_residual_n_m_s")]
    pub joint_moment_residual: f64,
}

/// The impulse measure, eq (25).
#[derive(Debug, Clone, Serialize)]
pub struct Measures {
    /// By joint.
    pub joints: BTreeMap<String, f64>,
    /// The whole stack of seven joints.
    pub stack: f64,
}

/// Belted ellipsoids, eq (24): boundary points (N·s per unit normal velocity, world frame).
#[derive(Debug, Clone, Serialize)]
pub struct Ellipsoids {
    pub samples: usize,
    /// `front_heel` (the external impulse) and every joint.
    #[serde(rename = "sites_n_s_per_m_per_s")]
    pub sites: BTreeMap<String, Vec<Xy>>,
}

/// The analysis of one heel strike.
#[derive(Debug, Clone, Serialize)]
pub struct Analysis {
    pub scenario: ScenarioEcho,
    pub segments: Vec<SegmentReport>,
    /// World positions, m; the support ball at the origin.
    #[serde(rename = "points_m")]
    pub points: BTreeMap<String, Xy>,
    /// Anatomical name of each joint role (`support_knee` → `knee_l`).
    pub joint_names: BTreeMap<String, String>,
    /// Chain coordinates q (rad; m for the belt) and pre-impact q̇ (surface frame).
    pub q: Vec<f64>,
    pub qd_before: Vec<f64>,
    /// Heel relative-velocity Delassus matrix K = J M⁻¹ Jᵀ, rows (x, y), 1/kg.
    #[serde(rename = "delassus_per_kg")]
    pub delassus: [[f64; 2]; 2],
    /// By law name.
    pub laws: BTreeMap<String, LawResult>,
    pub impulse_measure: Measures,
    pub ellipsoids: Ellipsoids,
    pub checks: Checks,
}

/// The inputs, so the analysis file can be re-checked alone.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioEcho {
    pub file: String,
    pub model: String,
    pub front: Side,
    pub surface: Surface,
    pub heel_velocity_m_per_s: Xy,
    pub belt_velocity_m_per_s: Xy,
    pub heel_velocity_relative_m_per_s: Xy,
    pub restitution: f64,
    pub friction: f64,
    /// Clinical angles, degrees.
    pub posture_deg: BTreeMap<String, f64>,
    /// Which angle was solved to close the posture.
    pub solved: Option<String>,
}

/// The result of one law on a system (no reporting), for callers that need the numbers only.
#[derive(Debug, Clone)]
pub struct LawOutcome {
    pub external: ExternalImpulse,
    pub velocity_jump: DVector<f64>,
    /// S-matrix route, `JOINTS` order, N·s.
    pub internal: [Vector2<f64>; 7],
}

/// One law's external and internal impulses on the fixed-size route (the hot path: no
/// allocation beyond Δq̇).
pub fn evaluate_law(
    system: &ImpactSystem,
    law: Law,
    v_rel: Vector2<f64>,
    restitution: f64,
    friction: f64,
) -> LawOutcome {
    let (external, velocity_jump, internal) =
        system.fast.evaluate(law, v_rel, restitution, friction);
    LawOutcome {
        external,
        velocity_jump,
        internal,
    }
}

/// [`evaluate_law`] on the system's dynamic-size matrices (the reference route, with
/// [`ImpactSystem::reference`]).
pub fn evaluate_law_reference(
    system: &ImpactSystem,
    law: Law,
    v_rel: Vector2<f64>,
    restitution: f64,
    friction: f64,
) -> LawOutcome {
    let external = external_impulse(law, &system.delassus, v_rel, restitution, friction);
    let velocity_jump = system.velocity_jump(external.vector);
    let internal = system.internal_map.map(|s| s * external.vector);
    LawOutcome {
        external,
        velocity_jump,
        internal,
    }
}

/// Runs the whole analysis of a scenario: every law on the impact system with its self-checks,
/// then the report (inputs, segments, points, measures, ellipsoids).
pub fn analyse(scenario: &Scenario) -> Analysis {
    let system = ImpactSystem::new(&scenario.model, &scenario.posture, scenario.surface);
    let v_rel = scenario.relative_heel_velocity();
    let qd_before = system.pre_impact_velocity(v_rel);
    let ke_before = system.kinetic_energy(&qd_before);
    let mut laws = BTreeMap::new();
    let mut checks = Checks {
        momentum_residual: 0.0,
        internal_routes_difference: 0.0,
        joint_moment_residual: 0.0,
    };
    for &law in &scenario.laws {
        let out = evaluate_law(&system, law, v_rel, scenario.restitution, scenario.friction);
        checks.include(&system, &out);
        let result = law_result(&system, &out, scenario, &qd_before, ke_before);
        laws.insert(law.name().to_string(), result);
    }
    let d = system.delassus;
    Analysis {
        scenario: ScenarioEcho::of(scenario),
        segments: segment_reports(&system, scenario.front),
        points: scenario
            .posture
            .points(&scenario.model)
            .named()
            .into_iter()
            .map(|(n, p)| (n.to_string(), xy(p)))
            .collect(),
        joint_names: joint_names(scenario.front),
        q: system.chain.q.iter().copied().collect(),
        qd_before: qd_before.iter().copied().collect(),
        delassus: [[d[(0, 0)], d[(0, 1)]], [d[(1, 0)], d[(1, 1)]]],
        laws,
        impulse_measure: Measures {
            joints: JOINTS
                .iter()
                .zip(&system.internal_map)
                .map(|(name, s)| (name.to_string(), joint_measure(s)))
                .collect(),
            stack: stack_measure(&system.internal_map),
        },
        ellipsoids: Ellipsoids::of(&system, scenario.restitution),
        checks,
    }
}

impl Checks {
    /// Takes one law's residuals into the maxima: eq (4)'s momentum balance, the S-matrix route
    /// against Newton–Euler, and each segment's angular impulse–momentum balance.
    fn include(&mut self, system: &ImpactSystem, out: &LawOutcome) {
        let [momentum, routes, moment] =
            system
                .fast
                .self_checks(out.external, &out.velocity_jump, out.internal);
        self.momentum_residual = self.momentum_residual.max(momentum);
        self.internal_routes_difference = self.internal_routes_difference.max(routes);
        self.joint_moment_residual = self.joint_moment_residual.max(moment);
    }
}

/// One law's report: impulses, heel velocities after the impact and energies
/// (`ke_before`, J, at `qd_before`).
fn law_result(
    system: &ImpactSystem,
    out: &LawOutcome,
    scenario: &Scenario,
    qd_before: &DVector<f64>,
    ke_before: f64,
) -> LawResult {
    let f = out.external.vector;
    let qd_after = qd_before + &out.velocity_jump;
    let dv_world = &system.heel_jacobian_world * &out.velocity_jump;
    let internal = JOINTS
        .iter()
        .zip(&out.internal)
        .map(|(name, v)| {
            (
                name.to_string(),
                Internal {
                    vector: xy(*v),
                    magnitude: v.norm(),
                },
            )
        })
        .collect();
    let heel_world_before = scenario.heel_velocity;
    LawResult {
        external: External {
            normal: f.y,
            tangential: f.x,
            vector: xy(f),
            magnitude: f.norm(),
        },
        regime: out.external.regime,
        internal,
        heel_velocity_after: [
            heel_world_before.x + dv_world[0],
            heel_world_before.y + dv_world[1],
        ],
        heel_velocity_after_relative: xy(scenario.relative_heel_velocity() + system.delassus * f),
        kinetic_energy_before: ke_before,
        kinetic_energy_after: system.kinetic_energy(&qd_after),
        velocity_jump: out.velocity_jump.iter().copied().collect(),
    }
}

impl Ellipsoids {
    /// Eq (24)'s boundary points of the heel's ellipsoid at restitution `e` and each joint's.
    fn of(system: &ImpactSystem, e: f64) -> Ellipsoids {
        let heel_points = heel_ellipsoid(&system.delassus, e, ELLIPSOID_SAMPLES);
        let mut sites = BTreeMap::new();
        for (name, s) in JOINTS.iter().zip(&system.internal_map) {
            sites.insert(
                name.to_string(),
                heel_points.iter().map(|p| xy(s * p)).collect(),
            );
        }
        sites.insert(
            Site::FrontHeel.name().to_string(),
            heel_points.iter().map(|p| xy(*p)).collect(),
        );
        Ellipsoids {
            samples: ELLIPSOID_SAMPLES,
            sites,
        }
    }
}

/// Each segment of the chain by role, with its anatomical name for `front` striking.
fn segment_reports(system: &ImpactSystem, front: Side) -> Vec<SegmentReport> {
    let chain = &system.chain;
    let tree = &chain.tree;
    let k = &chain.kinematics;
    Role::ALL
        .into_iter()
        .map(|role| {
            let i = chain.body(role);
            let b = &tree.bodies[i];
            SegmentReport {
                name: role.name().into(),
                anatomical: role.anatomical(front),
                mass_kg: b.mass,
                inertia_kg_m2: b.inertia,
                com: xy(tree.point_world(k, i, b.com)),
                angle_deg: k.angle[i].to_degrees(),
            }
        })
        .collect()
}

/// The anatomical name of each joint role for `front` striking (`support_knee` → `knee_l`).
fn joint_names(front: Side) -> BTreeMap<String, String> {
    let support = front.other();
    Site::JOINTS
        .into_iter()
        .map(|site| {
            let (joint, side) = match site {
                Site::SupportContact => ("ball", support),
                Site::SupportAnkle => ("ankle", support),
                Site::SupportKnee => ("knee", support),
                Site::SupportHip => ("hip", support),
                Site::FrontHip => ("hip", front),
                Site::FrontKnee => ("knee", front),
                Site::FrontAnkle | Site::FrontHeel => ("ankle", front),
            };
            (site.name().to_string(), format!("{joint}{}", side.suffix()))
        })
        .collect()
}

impl ScenarioEcho {
    /// The inputs of `scenario`, angles in degrees.
    fn of(scenario: &Scenario) -> ScenarioEcho {
        let mut posture_deg = BTreeMap::new();
        let mut p = scenario.posture;
        for which in PostureAngle::ALL {
            posture_deg.insert(which.field().to_string(), p.angle_mut(which).to_degrees());
        }
        ScenarioEcho {
            file: scenario.file.display().to_string(),
            model: scenario.model.name.clone(),
            front: scenario.front,
            surface: scenario.surface,
            heel_velocity_m_per_s: xy(scenario.heel_velocity),
            belt_velocity_m_per_s: xy(scenario.belt_velocity),
            heel_velocity_relative_m_per_s: xy(scenario.relative_heel_velocity()),
            restitution: scenario.restitution,
            friction: scenario.friction,
            posture_deg,
            solved: scenario.solved.map(|a| a.field().to_string()),
        }
    }
}
