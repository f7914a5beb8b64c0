//! How the engine world is set up: time step, solver, contact geometry, gravity, how the support
//! foot is held, and the belt drive.

use nalgebra::Vector2;

/// How the support (rear) foot's ball is held on the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SupportHold {
    /// An ordinary unilateral contact with the surface's friction coefficient.
    Surface,
    /// An ordinary unilateral contact with its own friction coefficient (e.g. large enough that
    /// the ball cannot slide). It cannot pull: where the closed form's bilateral pin pulls the
    /// ball down, this contact lets it lift.
    Friction(f64),
    /// A revolute joint at the ball to the surface body (or to a body moving with a driven
    /// belt): bilateral, as the closed form holds it. The ball's collider is disabled, so the
    /// pin alone carries the support impulse.
    Pin,
}

/// The belt speed servo of a `belt_inertial` surface: a PI drive on the belt velocity,
/// F = c·(v_set − v) + k·∫(v_set − v) dt, with c = 2ζω·m_B and k = ω²·m_B (a critically damped
/// speed loop for ζ = 1). It is evaluated once per step from the state at the step's start and
/// applied as a constant force over the step: its impulse over a step is at most
/// c·|v_set − v|·dt, which vanishes with dt, so it cannot act impulsively.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSettings {
    /// Natural frequency of the speed loop, Hz.
    pub bandwidth_hz: f64,
    /// Damping ratio of the speed loop.
    pub damping_ratio: f64,
}

impl Default for DriveSettings {
    /// 2 Hz, critically damped: a belt speed dip recovers in roughly 0.1–0.2 s, within a stance.
    fn default() -> Self {
        DriveSettings {
            bandwidth_hz: 2.0,
            damping_ratio: 1.0,
        }
    }
}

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
    /// Rapier's `friction_in_bias_pass`: also solve friction in the biased sweeps.
    pub friction_in_bias_pass: bool,
    /// Radius of the heel and ball contact spheres, m.
    pub contact_radius_m: f64,
    /// Gravity, world frame, m/s².
    pub gravity_m_per_s2: Vector2<f64>,
    /// How the support foot's ball is held.
    pub support: SupportHold,
    /// Belt drive (used by `belt_inertial` only).
    pub drive: DriveSettings,
    /// Rapier's contact recycling (reuses contact points for small motions; freezes lever arms).
    pub contact_recycling: bool,
}

impl Default for EngineSettings {
    /// 0.5 ms, 4 substeps of 1 biased and 4 relax sweeps (rapier's default of 1 relax sweep
    /// leaves a heel impact with |v_t| ≫ |v_n| unconverged: the friction impulse ends up far from
    /// any contact law), 5 mm contact spheres, standard gravity, ordinary support contact,
    /// default drive, recycling off.
    fn default() -> Self {
        EngineSettings {
            dt_s: 5e-4,
            substeps: 4,
            pgs_iterations: 1,
            relax_iterations: 4,
            friction_in_bias_pass: false,
            contact_radius_m: 0.005,
            gravity_m_per_s2: Vector2::new(0.0, -9.81),
            support: SupportHold::Surface,
            drive: DriveSettings::default(),
            contact_recycling: false,
        }
    }
}
