//! What the engine refuses to build: settings it cannot run and postures it cannot place.

use super::settings::EngineSettings;
use super::support_hold::SupportHold;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::posture::{Posture, SURFACE_TOLERANCE_M};

/// Time step, sweeps, contact radius, gravity and support friction must be usable.
pub fn check_settings(settings: &EngineSettings) -> Result<()> {
    if !settings.dt_s.is_finite() || settings.dt_s <= 0.0 {
        return Err(Error::Engine(format!(
            "time step {} s must be a finite number > 0",
            settings.dt_s
        )));
    }
    if settings.substeps == 0 || settings.pgs_iterations == 0 {
        return Err(Error::Engine(
            "at least one solver substep and one PGS sweep are needed".into(),
        ));
    }
    if !settings.contact_radius_m.is_finite() || settings.contact_radius_m <= 0.0 {
        return Err(Error::Engine(format!(
            "contact sphere radius {} m must be a finite number > 0",
            settings.contact_radius_m
        )));
    }
    if !settings.contact_frequency_hz.is_finite() || settings.contact_frequency_hz <= 0.0 {
        return Err(Error::Engine(format!(
            "contact frequency {} Hz must be a finite number > 0",
            settings.contact_frequency_hz
        )));
    }
    if !settings.gravity_m_per_s2.iter().all(|g| g.is_finite()) {
        return Err(Error::Engine("gravity must be finite".into()));
    }
    if let SupportHold::Friction(mu) = settings.support
        && (!mu.is_finite() || mu < 0.0)
    {
        return Err(Error::Engine(format!(
            "support friction μ = {mu} must be a finite number ≥ 0"
        )));
    }
    Ok(())
}

/// Every posture point above the surface (within [`SURFACE_TOLERANCE_M`]) and every joint inside
/// its anatomical range.
pub fn check_posture(model: &Model, posture: &Posture) -> Result<()> {
    for (name, p) in posture.points(model).named() {
        if !p.iter().all(|v| v.is_finite()) {
            return Err(Error::Engine(format!("posture: {name} is not finite")));
        }
        if p.y < -SURFACE_TOLERANCE_M {
            return Err(Error::Engine(format!(
                "posture puts {name} {:.4} m below the surface: a segment would start inside it",
                -p.y
            )));
        }
    }
    let limits = model.joint_limits;
    let checks = [
        ("front_hip_deg", posture.front_hip, limits.hip_deg),
        ("support_hip_deg", posture.support_hip, limits.hip_deg),
        ("front_knee_deg", posture.front_knee, limits.knee_deg),
        ("support_knee_deg", posture.support_knee, limits.knee_deg),
        ("front_ankle_deg", posture.front_ankle, limits.ankle_deg),
        ("support_ankle_deg", posture.support_ankle, limits.ankle_deg),
    ];
    for (field, angle, [lo, hi]) in checks {
        let deg = angle.to_degrees();
        if deg < lo || deg > hi {
            return Err(Error::Engine(format!(
                "posture: {field} = {deg:.2}° is outside the model's range [{lo}°, {hi}°]"
            )));
        }
    }
    Ok(())
}
