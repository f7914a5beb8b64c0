//! Impulse per site against speed (the paper's Fig 8): the external heel impulse and the internal
//! impulse at every joint, on the ground and on the treadmill, for each law.
//!
//! The paper's convention: on the ground the heel arrives at (v, v_y) with v the walking speed; on
//! the treadmill it arrives at (0, v_y) in the earth frame while the belt runs at (−v, 0). v_y is
//! the scenario's own normal heel velocity (−0.15 m/s in the paper's cases).

use crate::error::Result;
use crate::impulse::{JOINTS, Law, analyse};
use crate::scenario::{Scenario, Surface};
use nalgebra::Vector2;

/// The sites of a sweep: the external impulse at the front heel, then every joint in `JOINTS`
/// order.
pub const SITES: [&str; 8] = crate::impulse::site::SITE_NAMES;

/// The scenario moved to walking speed `speed` (m/s) by the paper's convention; the posture, e,
/// friction and the normal heel velocity are kept.
pub fn at_speed(scenario: &Scenario, speed: f64) -> Result<Scenario> {
    let mut s = scenario.clone();
    let v_y = scenario.heel_velocity.y;
    match scenario.surface {
        Surface::Ground => {
            s.heel_velocity = Vector2::new(speed, v_y);
            s.belt_velocity = Vector2::zeros();
        }
        Surface::BeltKinematic | Surface::BeltInertial { .. } => {
            s.heel_velocity = Vector2::new(0.0, v_y);
            s.belt_velocity = Vector2::new(-speed, 0.0);
        }
    }
    s.validate()?;
    Ok(s)
}

/// Impulse magnitudes of one scenario over a range of speeds.
#[derive(Debug, Clone)]
pub struct SpeedSweep {
    /// Walking (ground) or belt (treadmill) speed, m/s.
    pub speeds_m_per_s: Vec<f64>,
    /// By law, then by site ([`SITES`] order), then by speed: impulse magnitude, N·s.
    pub magnitude: Vec<(Law, [Vec<f64>; 8])>,
}

impl SpeedSweep {
    /// The magnitudes of one law at one site, N·s, one per speed.
    pub fn series(&self, law: Law, site: &str) -> Option<&[f64]> {
        let j = SITES.iter().position(|&s| s == site)?;
        self.magnitude
            .iter()
            .find(|(l, _)| *l == law)
            .map(|(_, by_site)| by_site[j].as_slice())
    }
}

/// Runs the closed-form analysis of `scenario` at every speed, for `laws`.
pub fn speed_sweep(
    scenario: &Scenario,
    speeds_m_per_s: &[f64],
    laws: &[Law],
) -> Result<SpeedSweep> {
    let mut s = scenario.clone();
    s.laws = laws.to_vec();
    let mut magnitude: Vec<(Law, [Vec<f64>; 8])> = laws
        .iter()
        .map(|&l| (l, std::array::from_fn(|_| Vec::new())))
        .collect();
    for &speed in speeds_m_per_s {
        let a = analyse(&at_speed(&s, speed)?);
        for (law, by_site) in &mut magnitude {
            let r = &a.laws[law.name()];
            by_site[0].push(r.external.magnitude);
            for (k, joint) in JOINTS.iter().enumerate() {
                by_site[k + 1].push(r.internal[*joint].magnitude);
            }
        }
    }
    Ok(SpeedSweep {
        speeds_m_per_s: speeds_m_per_s.to_vec(),
        magnitude,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sites_are_the_heel_then_the_joints() {
        assert_eq!(SITES[0], "front_heel");
        assert_eq!(&SITES[1..], &JOINTS);
    }
}
