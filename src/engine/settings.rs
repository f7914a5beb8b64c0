//! How the engine world is set up: time step, solver, contact geometry, gravity, how the support
//! foot is held, and the belt drive.

use super::drive::DriveSettings;
use super::support_hold::SupportHold;
use nalgebra::Vector2;

/// Under [`EngineSettings::limits_near_only`], the angle beyond |q̇|·step from a joint limit
/// within which the limit is enabled, rad (about 3°: a joint would need to gain 33 rad/s within a
/// 1.5 ms step to cross it unseen).
pub const LIMIT_SAFETY_RAD: f64 = 0.05;

/// Engine parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineSettings {
    /// Time step, s.
    pub dt_s: f64,
    /// Solver substeps per step (rapier's `num_solver_iterations`).
    pub substeps: usize,
    /// Projected Gauss–Seidel sweeps per substep (rapier's `num_internal_pgs_iterations`).
    pub pgs_iterations: usize,
    /// Unbiased (relax) sweeps per substep (rapier's `num_internal_stabilization_iterations`);
    /// friction is solved only in these unless `friction_in_bias_pass`.
    pub relax_iterations: usize,
    /// Relax sweeps of an impact step taken by `World::step_impact` (a walk's heel strikes). A
    /// sliding heel on a light belt (r = μ·|K_nt|/K_nn ≈ 0.9) is 3–6 % off its law after 8
    /// sweeps and 32 (20 kg belt, 1.2 m/s: 34 of 141 strikes outside 2 % with 8, none with 32;
    /// at 0.8 m/s 21 of 48 with 32, 1 of 49 with 128). One step per strike: the cost is small.
    pub impact_relax_iterations: usize,
    /// Rapier's `friction_in_bias_pass`: also solve friction in the biased sweeps.
    pub friction_in_bias_pass: bool,
    /// Radius of the heel and ball contact spheres, m.
    pub contact_radius_m: f64,
    /// Where each contact sphere sits in its foot.
    pub sphere_centre: SphereCentre,
    /// Natural frequency of every contact's softness, Hz (rapier's soft-constraint spring, at
    /// its damping ratio ζ = 10), between a foot and any surface alike.
    pub contact_frequency_hz: f64,
    /// Gravity, world frame, m/s².
    pub gravity_m_per_s2: Vector2<f64>,
    /// How the support foot's ball is held.
    pub support: SupportHold,
    /// Belt drive (used by `belt_inertial` only).
    pub drive: DriveSettings,
    /// Rapier's contact recycling (reuses contact points for small motions; freezes lever arms).
    pub contact_recycling: bool,
    /// Rapier's continuous collision detection (`max_ccd_substeps` 1, its default; off: 0). A
    /// walk's feet move ≤ 3 mm a step against 20 mm of predictive contact distance, and turning
    /// it off changes no bit of the 14 `--fast` runs in docs/benchmarks.md.
    pub ccd: bool,
    /// Each joint-limit constraint only while its joint is near the limit: before every step a
    /// hip, knee or ankle limit is enabled while the joint is within
    /// [`LIMIT_SAFETY_RAD`] + |q̇|·step of either end of its range, and
    /// disabled otherwise (off: every limit in every substep, rapier's way). Rapier's multibody
    /// limit row has zero impulse bounds while its joint is inside the range at the substep's
    /// start, so a disabled limit changes nothing unless the joint would cross its limit within
    /// the step from farther than the margin. The rows' build and sweeps are 11.6 % of a `--fast`
    /// walk's instructions, and no bit of its 14 benchmark runs changes (docs/benchmarks.md).
    pub limits_near_only: bool,
}

/// Where a contact sphere is centred in its foot's frame, `radius` above its model point (heel
/// or ball). A sphere's lowest point, where it touches a flat surface, lies at
/// r·(sin θ₀ − sin θ, cos θ₀ − cos θ) from the model point in the foot's frame (about r·(θ₀ − θ)
/// along the sole) when the foot is at θ, θ₀ being the angle at which it sits on its model point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SphereCentre {
    /// Along the world vertical of the start placement: the lowest point is the model point at
    /// the start posture (θ₀ = the foot's angle there), exact for a single impact from it. Each
    /// foot has its own θ₀, so in a walk the two feet touch at different points.
    StartPlacement,
    /// Along the foot's sole normal: the lowest point is the model point whenever the foot is
    /// flat (θ₀ = 0), in both feet alike (walks).
    Sole,
}

/// [`EngineSettings::contact_frequency_hz`] of the engine's default settings (the single-impact
/// cross-check's), Hz: rapier's own `static_contact_softness`, its softness against a fixed body.
pub const RAPIER_CONTACT_FREQUENCY_HZ: f64 = 60.0;

/// [`EngineSettings::contact_frequency_hz`] of every walk's step presets, Hz. At rapier's 60 Hz
/// the support foot took 0.0014–0.0024 N·s more normal impulse at a strike than the rigid law,
/// 4–6 % of a slow walk's support impulse; at 120 Hz the support contact's median error falls
/// about tenfold (docs/engine.md, "Contact stiffness").
pub const WALK_CONTACT_FREQUENCY_HZ: f64 = 120.0;

/// Standard gravity used everywhere (the engine's world and every body weight), m/s².
pub const GRAVITY_M_PER_S2: f64 = 9.81;

impl Default for EngineSettings {
    /// 0.5 ms, 4 substeps of 1 biased and 8 relax sweeps (128 in impact steps), 5 mm contact
    /// spheres, standard gravity, ordinary support contact, default drive, recycling off.
    ///
    /// The relax sweeps decide a sliding heel impact: rapier solves the normal row, then the
    /// friction row against the normal impulse just found, and on a sliding contact that
    /// Gauss–Seidel pair contracts by r = μ·|K_nt|/K_nn per sweep, alternating (K: the heel's
    /// Delassus matrix). On the default heel-strike posture at μ = 0.8, r = 0.62: 4 sweeps leave
    /// the paper's sliding case 1.5 % off its law, 5 sweeps 3.8 %, 8 or more 0.2 % (rapier's
    /// default of 1 sweep is far off). For r ≥ 1 (μ ≥ K_nn/|K_nt|, 1.30 there) the pair diverges
    /// and no sweep count resolves the impact (docs/engine.md).
    fn default() -> Self {
        EngineSettings {
            dt_s: 5e-4,
            substeps: 4,
            pgs_iterations: 1,
            relax_iterations: 8,
            impact_relax_iterations: 128,
            friction_in_bias_pass: false,
            contact_radius_m: 0.005,
            sphere_centre: SphereCentre::StartPlacement,
            contact_frequency_hz: RAPIER_CONTACT_FREQUENCY_HZ,
            gravity_m_per_s2: Vector2::new(0.0, -GRAVITY_M_PER_S2),
            support: SupportHold::Surface,
            drive: DriveSettings::default(),
            contact_recycling: false,
            ccd: true,
            limits_near_only: false,
        }
    }
}
