//! How the engine world is set up: time step, solver, contact geometry, gravity, how the support
//! foot is held, and the belt drive.

use super::drive::DriveSettings;
use super::support_hold::SupportHold;
use nalgebra::Vector2;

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
